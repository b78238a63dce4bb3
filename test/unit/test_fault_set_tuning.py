"""Nonlinear fault-set tuning (upfc_ros/control/fault_set_tuning.py): spec validation,
the fault-set members, the mapper seam, a real (tiny) tuning run whose preset and history
load back and reproduce its metrics, and the shipped presets: their set metrics on the
report's reduced set, and none at a bound of its spec's box."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from upfc_ros.cli import main
import dataclasses

from upfc_ros.control.fault_set_tuning import (POPSIZE, FaultSetObjective, at_bounds, evaluate_population,
                                               first_swing_injection, history_path, load_spec, member_metrics,
                                               member_scenario, pareto_front, parse_spec, read_history,
                                               set_metrics, tune_fault_set, write_preset, FaultSetResult)
from upfc_ros.control.presets import load_preset, preset_path
from upfc_ros.config import ConfigError
from upfc_ros.grid.simulator import Simulator

FAULT = {"name": "L1 near B4", "events": [{"time": 0.5, "kind": "fault", "line": "L1", "fraction": 0.95},
                                          {"time": 0.65, "kind": "clear", "line": "L1", "open_line": True}]}
TINY = {"scenario": "two_machine_hybrid", "controller": "damper", "starts": {"damper": "clearing"},
        "parameters": {"Kd": [0.5, 3.0]}, "operating_points": {"machine": "G1", "p": [0.5]},
        "faults": [FAULT], "duration": 3.0, "budget": 5, "seed": 1, "preset": "test_tiny"}


def _write(tmp_path, data, name="spec.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return p


@pytest.mark.parametrize("change, key, fix", [
    ({"parameters": {"Kd": [2.0, 2.0]}}, "parameters.Kd", "give LO < HI"),
    ({"parameters": {"Kd": [3.0, 1.0]}}, "parameters.Kd", "give LO < HI"),
    ({"parameters": {"K_d": [0.1, 1.0]}}, "parameters.K_d", "allowed: Kd, KT, KS"),
    ({"parameters": {}}, "parameters", "at least one parameter"),
    ({"controller": "pss"}, "controller", "its controllers: regulator, estimator, damper"),
    ({"starts": {"damper": "late"}}, "starts.damper", "expected a finite number"),
    ({"faults": [{"name": "x", "events": [{"time": 0.5, "kind": "fault", "line": "L9", "fraction": 0.5}]}]},
     "faults[0].events[0].line", "no line 'L9'"),
    ({"objective": {"settle": {}}}, "objective.settle", "known: settling_s"),
    ({"x0": "default"}, "x0", "Kd = 0.1, outside parameters.Kd [0.5, 3]"),
    ({"x0": "no_such"}, "x0", "no usable backstepping_damper preset 'no_such'"),
    ({"popsize": 0}, "popsize", "integer >= 1"),
    ({"held": {"Kd": 1.0}}, "held.Kd", "both tuned (parameters.Kd) and held; keep one"),
    ({"held": {"K_s": 1.0}}, "held.K_s", "allowed: Kd, KT, KS"),
    ({"held": {"KS": "fast"}}, "held.KS", "expected a finite number"),
    ({"held": [1.0]}, "held", "expected a mapping NAME: VALUE"),
])
def test_bad_spec_names_file_key_and_fix(tmp_path, capsys, change, key, fix):
    path = _write(tmp_path, {**TINY, **change})
    with pytest.raises(ConfigError) as exc:
        load_spec(path)
    assert exc.value.source == str(path) and exc.value.key == key and fix in exc.value.reason
    assert main(["tune", "--spec", str(path)]) == 2  # the CLI: one line, exit status 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(path) in err and key in err


def test_tune_needs_a_case_or_a_spec(capsys):
    assert main(["tune"]) == 2
    assert "either CASE" in capsys.readouterr().err


def test_shipped_specs_cover_three_faults_and_four_operating_points():
    for name in ("backstepping_two_machine", "backstepping_two_machine_t0", "lead_lag_two_machine"):
        spec = load_spec(name)
        assert len(spec.faults) >= 3 and spec.p_values == (0.2, 0.5, 1.0, 1.2)
        assert len(spec.members) == 12


def test_member_scenario_sets_the_operating_point_and_starts_at_clearing():
    spec = load_spec("backstepping_two_machine")
    fault = spec.faults[2]  # the 4-cycle bus fault, cleared at 0.5667 s
    sc = member_scenario(spec, fault, 1.2, {"Kd": 2.0})
    damper = next(c for c in sc.controllers if c.name == "damper")
    assert damper.start == pytest.approx(0.5667) and damper.params["Kd"] == 2.0
    assert sc.events == fault.events and sc.duration == spec.duration
    sim = Simulator(sc.case)
    lay = sim.layout
    d12 = math.degrees(sim.x0[lay.delta][0] - sim.x0[lay.delta][1])
    assert d12 == pytest.approx(46.15, abs=0.01)  # docs/controllers.md: delta12_0 at P1 = 1.2


def test_held_parameters_reach_every_member_and_the_written_preset(tmp_path):
    """``held``: the lead-lag spec holds the washout (config/tuning/lead_lag_two_machine.yaml)."""
    spec = load_spec("lead_lag_two_machine")
    assert "Tw" not in spec.ranges
    damper = next(c for c in member_scenario(spec, spec.faults[0], 0.5, {"K": -4.0}).controllers if c.name == "damper")
    assert damper.params["Tw"] == 10.0 and damper.params["K"] == -4.0
    res = FaultSetResult(spec=spec, params={"K": -4.0, "T1": 0.5, "T2": 0.2}, cost=1.0, evaluations=1,
                         baseline_cost=float("nan"), baseline_rows=None,
                         rows=[{"settling_s": 1.0, "first_swing_deg": 1.0, "peak_m_sr": 0.1, "lost": 0.0}])
    written = yaml.safe_load(write_preset(res, tmp_path / "ll.yaml").read_text())
    assert written["Tw"] == 10.0 and written["K"] == -4.0 and written["TD"] == 0.01  # TD: the base preset's


def test_population_goes_through_the_mapper():
    spec = parse_spec({**TINY, "duration": 1.0})
    seen = []

    def recording_map(f, xs):
        xs = list(xs)
        seen.extend(xs)
        return map(f, xs)

    costs = evaluate_population(FaultSetObjective(spec), [np.array([0.5]), np.array([2.5])], recording_map)
    assert len(seen) == 2 and len(costs) == 2 and costs[0] != costs[1]


def test_tiny_tuning_improves_and_its_preset_and_history_reproduce(tmp_path):
    spec = parse_spec(TINY, "tiny.yaml")
    calls = []

    def counting_map(f, xs):
        xs = list(xs)
        calls.append(len(xs))
        return map(f, xs)

    res = tune_fault_set(spec, mapper=counting_map, progress=False)
    # one generation (scipy's population is at least 5), then the baseline, all through the mapper
    assert calls == [max(5, POPSIZE), 1] and res.evaluations == calls[0] and res.generations == 0
    assert 0.5 <= res.params["Kd"] <= 3.0
    # thesis Kd = 0.1 leaves the slow creep; any Kd in [0.5, 3] shortens the first swing (measured
    # 18.21 deg at Kd = 0.1, 15.6 deg at Kd = 2.6)
    assert res.cost < res.baseline_cost
    assert res.rows[0]["first_swing_deg"] < res.baseline_rows[0]["first_swing_deg"] - 1.0
    assert res.baseline_rows[0]["first_swing_deg"] == pytest.approx(18.21, abs=0.01)
    # the history: one row per evaluation, its best is the returned optimum, its metrics are the rows'
    assert len(res.history) == res.evaluations and [h["evaluation"] for h in res.history] == [1, 2, 3, 4, 5]
    best = min(res.history, key=lambda h: h["cost"])
    assert best["Kd"] == res.params["Kd"] and best["cost"] == res.cost
    for m in ("settling_s", "first_swing_deg", "peak_m_sr"):
        assert best[f"mean_{m}"] == res.rows[0][m]
    assert len({h["Kd"] for h in res.history}) == 5  # five distinct candidates, none run twice
    path = write_preset(res, tmp_path / "tuned.yaml")
    data = yaml.safe_load(path.read_text())
    assert data["Kd"] == pytest.approx(res.params["Kd"], abs=1e-6) and data["KS"] == 90.0
    assert "ran 1 complete generations, 5 evaluations" in data["source"]
    assert ("at a bound: none" in data["source"]) == (not res.at_bounds())
    assert path.read_text().startswith("# ") and "final cost" in path.read_text().splitlines()[0] + \
        path.read_text().splitlines()[1]
    back = read_history(history_path(path))
    assert len(back) == 5 and min(back, key=lambda h: h["cost"])["Kd"] == pytest.approx(res.params["Kd"], rel=1e-5)
    # the preset, loaded by the registry through a scenario's params, gives the same metrics
    params = {k: v for k, v in data.items() if k not in ("source", "notes")}
    again = member_metrics(spec, member_scenario(spec, spec.faults[0], 0.5, params))
    assert again == pytest.approx(res.rows[0], rel=1e-6)  # the preset rounds to 6 decimals


def test_pareto_front_and_bounds():
    h = [{"a": 1.0, "b": 3.0, "lost": 0.0}, {"a": 2.0, "b": 2.0, "lost": 0.0}, {"a": 2.0, "b": 3.0, "lost": 0.0},
         {"a": 0.5, "b": 0.5, "lost": 1.0}, {"a": 1.0, "b": 3.0, "lost": 0.0}]
    front = pareto_front(h, ("a", "b"))
    assert front == [h[0], h[1], h[4]]  # h[2] is dominated; a lost run is never on the front; ties stay
    spec = parse_spec(TINY)  # Kd in [0.5, 3.0]: 5 % of the width is 0.125
    assert at_bounds(spec, {"Kd": 0.62}) == {"Kd": "lower"} and at_bounds(spec, {"Kd": 2.88}) == {"Kd": "upper"}
    assert at_bounds(spec, {"Kd": 0.63}) == {} and at_bounds(spec, {"Kd": 2.87}) == {}


TUNED = ("backstepping_two_machine", "lead_lag_two_machine")  # re-tuned on the widened boxes (issue 15)


def _reduced(spec):
    """The quick report's set (upfc_ros/report/nonlinear.py, _candidates): F1, P1 0.5 and 1.2 pu, 4 s."""
    return dataclasses.replace(spec, faults=spec.faults[:1], p_values=(0.5, 1.2), duration=4.0)


@pytest.mark.parametrize("name", [*TUNED, pytest.param("backstepping_two_machine_t0", marks=pytest.mark.xfail(
    strict=True, reason="nonlinear_two_machine_t0: every candidate loses F1 at P1 = 1.2 pu (the damper's model "
                        "has no fault and it acts from t = 0); KS = 4.662 lies in the lower 5 % of [0.5, 1000] 1/s"))])
def test_no_shipped_preset_sits_at_a_bound_of_its_spec(name):
    spec = load_spec(name)
    preset = load_preset(spec.controller_type, spec.preset)
    assert at_bounds(spec, preset) == {}
    assert history_path(preset_path(spec.controller_type, spec.preset)).exists()


# (settling s, |first swing| deg, peak |m_SR|, lost) of each member of the reduced set, measured on the
# shipped presets: a re-tuned or edited preset, or a changed model, fails here
SHIPPED = {  # measured 2026-12-20 on the shipped presets (docs/controllers.md, Tuning on the nonlinear fault set)
    "backstepping_two_machine": [(0.92, 15.7367, 0.11634, 0), (0.92, 26.5187, 0.21602, 0)],
    # loses F1 at 1.2 pu: a lost run's swing and |m_SR| are whatever it reached before, not pinned
    "backstepping_two_machine_t0": [(0.84, 2.0556, 0.23854, 0), (3.5, None, None, 1)],
    "lead_lag_two_machine": [(2.83, 15.6671, 0.04292, 0), (1.37, 31.6851, 0.07218, 0)],
}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(SHIPPED))
def test_shipped_preset_metrics_on_the_reduced_set(name):
    spec = _reduced(load_spec(name))
    rows = set_metrics(spec, load_preset(spec.controller_type, spec.preset))
    got = [(r["settling_s"], r["first_swing_deg"], r["peak_m_sr"], r["lost"]) for r in rows]
    for g, want in zip(got, SHIPPED[name], strict=True):  # settling to one 10 ms sample, 0.01 deg, 1e-4
        assert g[0] == pytest.approx(want[0], abs=0.011) and g[3] == want[3], got
        if not want[3]:
            assert g[1] == pytest.approx(want[1], abs=0.01) and g[2] == pytest.approx(want[2], abs=1e-4), got


def test_first_swing_injection_opposes_the_swing():
    """TINY's member (L1 near B4, P1 = 0.5 pu: a backward swing of delta12), Kd = 2: damper on
    against off, to the first-swing peak 0.24 s after the fault (measured 2026-12-20)."""
    spec = parse_spec(TINY)
    got = first_swing_injection(spec, {"Kd": 2.0}, spec.faults[0], 0.5)
    assert got["first_swing_deg"] == pytest.approx(15.942, abs=0.01)
    assert got["first_swing_off_deg"] == pytest.approx(22.079, abs=0.01)  # the damper removes 6.1 deg
    assert got["first_swing_time_s"] == pytest.approx(0.24, abs=1e-9)
    # positive: less Pe on a backward swing, i.e. against it; 2.43 pu of G1 power per unit m_SR
    assert got["impulse_pu_s"] == pytest.approx(0.012217, rel=1e-3)
    assert got["effort_s"] == pytest.approx(0.0050206, rel=1e-3)
    assert got["pu_per_m_sr"] == pytest.approx(2.4334, rel=1e-3)
    assert got["effort_share"] == pytest.approx(0.11395, rel=1e-3)  # 89 % of the effort comes after the peak
    assert got["peak_m_sr"] == pytest.approx(0.110805, rel=1e-4)


def test_processes_pool_and_time_limit(tmp_path):
    """``--processes 2`` writes the serial run's preset; ``--time-limit`` cuts the search
    after the first candidate that outlasts it (the best evaluated stands, baseline not run)."""
    path = _write(tmp_path, {**TINY, "duration": 1.0})
    data = {}
    for label, extra in (("serial", []), ("pool", ["--processes", "2"])):
        out = tmp_path / f"{label}.yaml"
        assert main(["tune", "--spec", str(path), "--no-progress", "--output", str(out)] + extra) == 0
        data[label] = yaml.safe_load(out.read_text())
    assert data["pool"] == data["serial"]
    res = tune_fault_set(parse_spec({**TINY, "duration": 1.0}), progress=False, time_limit_s=1e-3)
    assert res.evaluations == 1 and res.generations == -1 and res.baseline_rows is None
    assert len(res.history) == 1 and res.cost == res.history[0]["cost"]
