"""The report's Table 3.3, Figs. 3.9-3.14, 6.18-6.23 and 3.16-3.19 studies
(upfc_ros/report/operating_points.py) on short in-process runs (the report's quick
setting: P1 = 1.0 pu, 3 s records), and the operating-point rule they share with the
fault-set tuner."""

from __future__ import annotations

import math

import numpy as np
import pytest

from upfc_ros.control.fault_set_tuning import at_operating_point, load_spec, member_scenario
from upfc_ros.grid.case import load_case
from upfc_ros.grid.simulator import Simulator
from upfc_ros.report import operating_points as op
from upfc_ros.report.context import Context


@pytest.fixture(scope="module")
def ctx(tmp_path_factory):
    return Context(fig_dir=tmp_path_factory.mktemp("op_figs"), quick=True)


def _cells(table: str) -> list[list[str]]:
    return [[c.strip() for c in ln.split("|")[1:-1]] for ln in table.splitlines()[2:]]


def test_at_operating_point_holds_p_and_q_of_g1():
    """G1 at B3 (a PQ bus): the power flow holds P1 and Q1, and the rotor angles move with
    them (leading power factor: a larger delta12 for the same P1)."""
    case = load_case("two_machine")
    d12 = {}
    for q in (0.3, -0.3):
        c = at_operating_point(case, "G1", 1.0, q)
        g1 = next(g for g in c.generators if g.name == "G1")
        assert (g1.p, g1.q) == (1.0, q)
        s = Simulator(c).snapshot()
        d12[q] = math.degrees(s.delta[0] - s.delta[1])
    assert d12[0.3] == pytest.approx(31.04, abs=0.01) and d12[-0.3] == pytest.approx(61.15, abs=0.01)
    g1 = next(g for g in at_operating_point(case, "G1", 0.2).generators if g.name == "G1")
    assert (g1.p, g1.q) == (0.2, 0.3)  # q unchanged when not given


def test_member_scenario_uses_the_rule():
    spec = load_spec("lead_lag_two_machine")
    sc = member_scenario(spec, spec.faults[0], 1.2)
    assert sc.case == at_operating_point(spec.scenario.case, spec.machine, 1.2)


def test_table_3_3_lists_every_mode_with_its_participation(ctx):
    s = op.table_3_3(ctx)
    rows = _cells(s.table)
    assert len(rows) == 7  # 9 states, one angle reference removed, complex pair on one row
    em = [r for r in rows if r[3] == "electromechanical"]
    assert len(em) == 1 and em[0][0] == "-0.1787 +/- j8.0296" and em[0][1] == "1.278" and em[0][2] == "0.0222"
    assert em[0][5] == "0.978"
    assert [r[0] for r in rows if r[3] == "other"] == ["-1.0036", "-1.2139", "-99.4227", "-99.5574"]
    assert rows[4][4] == "eq_prime[G1] (0.919)"
    (f,) = s.findings
    assert f.verdict.kind == "reproduced" and "hold 0.978" in f.ours


def test_less_damped_uses_settling_then_the_fitted_ratio():
    a = {"settle": math.inf, "damping_ratio": None}
    b = {"settle": 3.3, "damping_ratio": 0.27}
    assert op.less_damped(a, b) and not op.less_damped(b, a)
    assert op.less_damped({"settle": math.inf, "damping_ratio": 0.2}, {"settle": math.inf, "damping_ratio": 0.3})
    assert not op.less_damped(a, {"settle": math.inf, "damping_ratio": 0.3})  # undecided: no


def test_leadlag_operating_points_quick(ctx):
    """P1 = 1.0 pu, 3 s: both in step; Q1 = -0.3 starts at 61.15 deg against 31.04 deg."""
    s = op.leadlag_operating_points(ctx)
    rows = {(r[0], r[1]): r for r in _cells(s.table)}
    lag, lead = rows[("1", "+0.3")], rows[("1", "-0.3")]
    assert (lag[2], lag[3]) == ("31.04", "-14.52") and (lead[2], lead[3]) == ("61.15", "-14.46")
    assert lag[6] == lead[6] == "no"
    stable, leading = s.findings
    assert stable.verdict.kind == "reproduced"
    # 3 s do not settle either swing; the fitted modes decide: zeta 0.285 (leading) > 0.257
    assert leading.verdict.kind == "not reproducible" and "zeta 0.285 vs 0.257" in leading.ours
    assert s.figure.read_bytes()[:4] == b"\x89PNG"


def test_hybrid_operating_points_quick(ctx):
    """The hybrid (nonlinear_two_machine) settles both 0.92 s after clearing."""
    s = op.hybrid_operating_points(ctx)
    rows = {(r[0], r[1]): r for r in _cells(s.table)}
    assert rows[("1", "+0.3")][3:5] == ["+14.22", "0.92 s"]
    assert rows[("1", "-0.3")][3:5] == ["+12.47", "0.92 s"]
    stable, leading = s.findings
    assert stable.verdict.kind == "reproduced" and stable.ours == "2 of 2 runs in step"
    assert leading.verdict.kind == "not reproducible" and "P1 = 1 pu the swing is not less damped" in \
        leading.verdict.text
    # the measured cause: the settling times do not move with the operating angle
    assert "settling spans only 0.92-0.92 s over the 2 runs that settle while delta12_0 spans 31.04 to 61.15 deg" \
        in leading.verdict.text


def test_leadlag_disturbances_quick(ctx):
    """3 s records: every swing is in step, delta12 drifts with the common frequency."""
    s = op.leadlag_disturbances(ctx)
    rows = _cells(s.table)
    assert [r[0] for r in rows] == ["Fig. 3.16", "Fig. 3.17", "Fig. 3.18", "Fig. 3.19"]
    assert [r[3] for r in rows] == ["+2.67", "-1.58", "-3.16", "-10.81"]
    assert [r[8] for r in rows] == ["no"] * 4
    drift = [float(r[7]) for r in rows]
    np.testing.assert_allclose(drift, [-0.143, 0.178, 0.361, -0.535], atol=2e-3)
    load_shed = s.findings[3]
    assert load_shed.verdict.kind == "not reproducible" and "w1 - 1 = +2.139 Hz at 3 s" in load_shed.verdict.text


def test_lead_lag_output_on_a_shunt_signal_is_bumpless_and_limited():
    """output = m_sh: the damper owns m_SH alone, starts at the applied value and clips at 0."""
    from upfc_ros.control.registry import make_controller
    from upfc_ros.scenario import ControllerSpec

    case = load_case("two_machine")
    snap = Simulator(case).snapshot()
    c = make_controller(ControllerSpec(type="lead_lag_damper", name="d", preset="tuned_two_machine",
                                       params={"output": "m_sh"}, machine="G1"), case)
    assert c.channels == (("UPFC1", "m_sh"),)
    c.reset(snap.command, snap)
    assert c.update(0.0, snap) == {("UPFC1", "m_sh"): snap.m_sh[0]}
    with pytest.raises(ValueError, match="output must be one of m_sr, m_sh, phi_sh"):
        make_controller(ControllerSpec(type="lead_lag_damper", name="d", preset="tuned_two_machine",
                                       params={"output": "phi_sr"}, machine="G1"), case)


def test_input_choice_quick(ctx):
    """Fig. 3.15, 3 s: phi_SH takes the DC-voltage channel from the regulator and the run
    is lost at 1.023 s; m_SH's swing mode is barely damped (zeta 0.025) against m_SR's 0.269."""
    s = op.input_choice(ctx)
    rows = {r[0]: r for r in _cells(s.table)}
    assert rows["m_SR"][1] == "-41.06" and rows["m_SR"][3] == "0.696 Hz, zeta 0.269" and rows["m_SR"][6] == "no"
    assert rows["m_SH"][3] == "1.008 Hz, zeta 0.025" and rows["m_SH"][4] == "0.000 to 0.223"
    assert rows["phi_SH"][6] == "yes (1.023 s)"
    (f,) = s.findings
    assert f.verdict.kind == "reproduced"


def test_the_tuned_hybrid_loses_the_light_leading_point_and_the_report_says_how(ctx):
    """P1 = 0.2, Q1 = -0.3 pu (outside the tuning set, which holds Q1): the hybrid with
    nonlinear_two_machine diverges 21 ms after clearing with m_SR at its limit
    (docs/controllers.md: L3 = dPe1/du falls to zero while u is held at +1)."""
    sc = op._hybrid_scenario()
    r = ctx.run(sc, case=op.at_operating_point(sc.case, op.MACHINE, 0.2, -0.3), duration=3.0, name="op_0.2_-0.3")
    assert r.diverged
    assert op.loss_cause(r) == "diverged at 0.671 s, 21 ms after clearing, with |m_SR| at 1.000 from 0.660 s"

