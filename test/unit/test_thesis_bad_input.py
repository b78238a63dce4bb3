"""Issue 15, bad input, through the CLI: a PID gain matrix ``cd`` of the wrong shape in a
scenario (``simulate``, ``launch``) and an empty parameter range in a tuning spec
(``tune --spec``) or a ``--bound`` (``tune CASE``) stop with exit status 2 and one line
on stderr naming the file (or the option), the key and the fix, before anything runs.
(The unknown controller parameter: test_thesis_ch4.)"""

from __future__ import annotations

import tempfile

import pytest
import yaml

from upfc_ros.cli import main
from upfc_ros.control.fault_set_tuning import TUNING_DIR
from upfc_ros.control.tuning import tune_lead_lag
from upfc_ros.scenario import load_scenario

CD_FIX = "cd must be a 2 x 2 matrix of finite numbers [[a, b], [c, d]]"


def _one_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


@pytest.mark.parametrize("cd, why", [([[0.0, 0.1]], "shape (1, 2)"), ([[0.0] * 3 for _ in range(2)], "shape (2, 3)"),
                                     ([0.0, 0.1], "shape (2,)"), ("0.1", "shape ()"),
                                     ([[0.0, "a"], [0.0, 0.0]], "not numeric"),
                                     ([[0.0, 0.0], [0.0, float("nan")]], "not finite")])
def test_a_pid_gain_matrix_of_the_wrong_shape_stops_simulate_and_launch(tmp_path, capsys, monkeypatch, cd, why):
    sc = yaml.safe_load(open(load_scenario("ch6c_kundur_hybrid_pid").source_file))
    assert sc["controllers"][0] == {"type": "ac_dc_regulator", "name": "regulator", "preset": "pid", "start": 0.0}
    sc["controllers"][0]["params"] = {"cd": cd}
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(sc))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))  # launch's log folder would go here
    (tmp_path / "tmp").mkdir()
    for command in ("simulate", "launch"):
        assert main([command, str(f), "--out", str(tmp_path / "out")]) == 2
        assert _one_line(capsys) == f"upfc-ros {command}: {f}: controllers[0].params: bad parameters: {CD_FIX} ({why})\n"
    assert not any((tmp_path / "tmp").iterdir()) and not (tmp_path / "out").exists()  # nothing started


@pytest.mark.parametrize("rng, fix", [([1.0, 1.0], "empty range [1, 1]; give LO < HI, or hold the value "
                                                   "(held: {{{name}: VALUE}}) instead of tuning it"),
                                      ([2, 1], "empty range [2, 1]; give LO < HI, or hold the value "
                                               "(held: {{{name}: VALUE}}) instead of tuning it"),
                                      ([], "expected a range [LO, HI], got []")],
                         ids=["lo=hi", "lo>hi", "no bounds"])
def test_an_empty_range_in_a_tuning_spec_stops_tune(tmp_path, capsys, rng, fix):
    """On each shipped spec (config/tuning), one parameter's range made empty."""
    for src in sorted(TUNING_DIR.glob("*.yaml")):
        spec = yaml.safe_load(src.read_text())
        name = next(iter(spec["parameters"]))
        spec["parameters"][name] = rng
        f = tmp_path / src.name
        f.write_text(yaml.safe_dump(spec))
        assert main(["tune", "--spec", str(f), "--no-progress"]) == 2
        assert _one_line(capsys) == f"upfc-ros tune: {f}: parameters.{name}: {fix.format(name=name)}\n"
        assert capsys.readouterr().out == ""  # stopped before the set-up line and any run


def test_an_empty_bound_stops_small_signal_tune(tmp_path, capsys):
    """``--bound K=2:1`` held K at 2 and wrote a preset (exit 0) before; ``K=1:1`` holds K
    at 1 on purpose (``NAME=VALUE``)."""
    out = tmp_path / "ll.yaml"
    assert main(["tune", "two_machine", "--bound", "K=2:1", "--output", str(out), "--no-progress"]) == 2
    assert _one_line(capsys) == ("upfc-ros tune: bound K = [2, 1] is an empty range; give LO < HI "
                                 "(--bound K=LO:HI), or K=VALUE to hold it\n")
    assert not out.exists()
    with pytest.raises(ValueError, match=r"bound T1 = \[nan, 1\] is an empty range"):
        tune_lead_lag("two_machine", bounds={"T1": (float("nan"), 1.0)})
