"""The shipped scenarios that no other test runs, each run once in-process and shortened
(``dataclasses.replace`` of ``duration``; the SMIB ones at 10 ms records, as
``upfc-ros thesis --quick`` runs them), with their measured figures asserted: thesis
ch. 3-6 (``config/scenarios/ch*``) and the plain disturbances of the two-machine, WSCC 9
and Kundur cases. docs/thesis.md has the full-length runs; the docstrings give our
figures and the thesis's.

Tolerances: 0.01 deg on angles, 0.02 s on settling times (two 10 ms samples), 1e-3 on
the estimates, 0.01 pu on Vdc, 1e-3 on fitted damping ratios and frequencies; looser
ones say why where they are used."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from upfc_ros.analysis.run_metrics import run_metrics
from upfc_ros.control.registry import run_scenario
from upfc_ros.grid.linear import analyse, linearise
from upfc_ros.scenario import load_scenario

SMIB_PSI3 = 1.0 - 0.3  # pu, Xd - X'd of Table 4.1
SMIB = "G1-infinite bus"


@dataclasses.dataclass(frozen=True)
class Run:
    """A shortened run: the result, :func:`run_metrics`, the angle of G1 (deg) and the
    first reported loss of the run (``(kind, time s)`` of ``diverged``/``out_of_step``)."""

    result: object
    metrics: dict
    delta: np.ndarray
    lost: tuple[str, float] | None

    @property
    def tr(self):
        return self.result.trajectory

    def angle(self, key: str) -> dict:
        return self.metrics["angles"][key]

    @property
    def upfc(self) -> dict:
        return next(iter(self.metrics["upfcs"].values()))

    @property
    def psi(self) -> tuple[float, float]:
        """The last (psi2_hat 1/s, psi3_hat pu) of the estimator."""
        e = self.result.estimates[-1][1]
        return e.psi2_hat, e.psi3_hat


def _run(name: str, duration: float, decimation: int | None = None) -> Run:
    sc = load_scenario(name)
    r = run_scenario(dataclasses.replace(sc, duration=duration, decimation=decimation or sc.decimation))
    tr = r.trajectory
    lost = next(((e["kind"], float(e["time"])) for e in tr.events if e["kind"] in ("diverged", "out_of_step")), None)
    assert r.diverged == (lost is not None and lost[0] == "diverged")
    return Run(r, run_metrics(tr), np.degrees(tr.delta[:, 0]), lost)


# --- chapter 4: the SMIB of Table 4.1, adaptive backstepping (psi2, psi3 from 0) ---

@pytest.fixture(scope="module")
def smib():
    runs = {n: _run(n, 2.5, 10) for n in ("ch4_smib_adaptive_p01", "ch4_smib_adaptive_line_kept",
                                          "ch4_smib_midline_4cycle", "ch4_smib_adaptive_from_clearing",
                                          "ch4_smib_input_phi_sh")}
    runs["ch4_smib_input_m_sh"] = _run("ch4_smib_input_m_sh", 5.0, 10)  # the report's 5 s: it loses step
    return runs


def test_ch4_light_load_p01(smib):
    """Figs. 4.13-4.14, P = 0.1 pu (thesis: no appreciable difference from P = 1.2 pu):
    delta0 = 5.44 deg, the swing peaks 0.16 deg above it (5.60 deg, against 64.16 at
    1.2 pu) and settles (2 %) 0.47 s after clearing. psi3 is identified through Id: at
    this load Id = 0.008 pu, so it stays at 0 until the fault, learns 0.18 pu (of Xd - X'd
    = 0.7 pu) during the fault's 150 ms of large Id and then hardly moves (0.182 pu at 5 s;
    the description says it hardly moves from 0). psi2 = -D/2H = 0 (D = 0) within 1e-3 1/s."""
    r = smib["ch4_smib_adaptive_p01"]
    psi3 = {round(t, 3): e.psi3_hat for t, e in r.result.estimates}
    assert psi3[0.199] < 1e-4 and psi3[0.35] == pytest.approx(0.1795, abs=1e-3)
    a = r.angle(SMIB)
    assert r.lost is None and a["initial_deg"] == pytest.approx(5.436, abs=0.01)
    assert r.delta.max() == pytest.approx(5.600, abs=0.01) and a["first_swing_deg"] == pytest.approx(0.164, abs=0.01)
    assert a["settled"] and a["settling_time_s"] == pytest.approx(0.47, abs=0.02)
    assert a["equilibrium_deg"] == pytest.approx(a["initial_deg"], abs=0.01)  # back to delta0
    psi2, psi3 = r.psi
    assert psi2 == pytest.approx(-0.0006, abs=1e-3) and psi3 == pytest.approx(0.182, abs=1e-3)
    assert r.upfc["vdc_excursion_pu"] == pytest.approx(0.520, abs=0.01)


def test_ch4_line_kept_and_mid_line_four_cycle_fault(smib):
    """Fig. 4.15 (fault cleared with L1 kept; thesis: not much difference from opening
    it) and Fig. 4.16 (mid-line fault, 4 cycles; thesis: robust damping). Line kept:
    peak 57.55 deg (0.66 deg above delta0 = 56.69, during the fault; opened: 64.16 deg),
    settled 0.54 s after clearing (opened: 1.41 s, docs/thesis.md); the DC link swings as
    with the line opened (Vdc peak 15.45 pu: the fault period is the same). Mid-line:
    peak 57.31 deg, settled 0.79 s after clearing, Vdc peak 10.79 pu. Both estimates
    reach psi3 = Xd - X'd = 0.7 pu."""
    kept, mid = smib["ch4_smib_adaptive_line_kept"], smib["ch4_smib_midline_4cycle"]
    for r, peak, ts, vdc in ((kept, 57.546, 0.54, 15.449), (mid, 57.313, 0.793, 10.790)):
        a = r.angle(SMIB)
        assert r.lost is None and a["initial_deg"] == pytest.approx(56.69, abs=0.01)
        assert r.delta.max() == pytest.approx(peak, abs=0.01)
        assert a["settled"] and a["settling_time_s"] == pytest.approx(ts, abs=0.02)
        assert a["equilibrium_deg"] == pytest.approx(56.69, abs=0.01)  # the topology is the pre-fault one
        assert r.tr.vdc[:, 0].max() == pytest.approx(vdc, abs=0.01)
        assert r.psi[1] == pytest.approx(SMIB_PSI3, abs=1e-3)
    assert kept.angle(SMIB)["first_swing_time_s"] == pytest.approx(0.26, abs=0.02)  # during the fault (0.2-0.35 s)


def test_ch4_adaptive_started_at_clearing(smib):
    """Figs. 4.5-4.6 with the damper started at clearing (0.35 s). Thesis: peak 84.58 deg
    from 56.69, settled within 1.25 s. Ours: the angle is already at 85.94 deg at clearing
    (the first swing is made during the fault, which the damper does not see), peaks at
    111.60 deg and settles (2 %) 0.98 s after clearing; the damper's m_SR is at its limit
    0.1."""
    r = smib["ch4_smib_adaptive_from_clearing"]
    a = r.angle(SMIB)
    assert r.lost is None
    assert float(np.interp(0.35, r.tr.t, r.delta)) == pytest.approx(85.936, abs=0.01)
    assert r.delta.max() == pytest.approx(111.601, abs=0.01)
    assert a["settled"] and a["settling_time_s"] == pytest.approx(0.98, abs=0.02)
    assert a["equilibrium_deg"] == pytest.approx(56.80, abs=0.02)  # fitted on 2.15 s: 0.1 deg above delta0
    assert r.upfc["control_effort"]["m_sr"]["peak"] == pytest.approx(0.1, abs=1e-9)
    assert r.psi[1] == pytest.approx(SMIB_PSI3, abs=1e-3)


def test_ch4_choice_of_input_m_sh_and_phi_sh(smib):
    """Fig. 4.17 (thesis: m_SR damps best). On m_SH the damper bangs the shunt index
    between its limits 0 and 1 (phi_SH held at 0 by the regulator: reactive injection
    only, Vdc unchanged) and drives G1 out of step within the report's 5 s, where the UPFC
    frozen (ch4_smib_fault) keeps it in step: the m_SR law applied to m_SH destabilises.
    When it loses step is not a property of the model: the bang-bang switching amplifies
    round-off (the kernel's factorised network solution, within 3.6e-13 of the per-stage
    LU, moved it from 3.718 to 3.971 s), so only the loss within the run is asserted. On
    phi_SH the angle settles (0.89 s, peak 57.98 deg) but the DC link runs away: 23.50 pu
    at 2.5 s (135 % of Vdc0, over the report's 100 % limit; the shipped 5 s run diverges at
    4.798 s at 1149 %, docs/thesis.md)."""
    m_sh, phi_sh = smib["ch4_smib_input_m_sh"], smib["ch4_smib_input_phi_sh"]
    assert m_sh.lost is not None and m_sh.lost[0] == "out_of_step" and 3.0 < m_sh.lost[1] < 5.0
    assert (m_sh.tr.m_sh[:, 0].min(), m_sh.tr.m_sh[:, 0].max()) == (0.0, 1.0)
    assert m_sh.upfc["vdc_excursion_pu"] < 1e-9 and np.abs(m_sh.tr.phi_sh).max() < 1e-9
    assert m_sh.delta[0] == pytest.approx(56.69, abs=0.01) and m_sh.delta.max() > 180.0
    a = phi_sh.angle(SMIB)
    assert phi_sh.lost is None and phi_sh.delta.max() == pytest.approx(57.978, abs=0.01)
    assert a["settled"] and a["settling_time_s"] == pytest.approx(0.89, abs=0.02)
    assert phi_sh.tr.vdc[-1, 0] == pytest.approx(23.501, abs=0.01)
    assert phi_sh.upfc["vdc_excursion_percent"] == pytest.approx(135.01, abs=0.1)
    v = phi_sh.tr.vdc[:, 0]
    assert np.all(np.diff(v[phi_sh.tr.t > 1.0]) > 0)  # still rising at the end: runaway, not a swing


# --- chapter 3 and 5, and the estimator on two machines ---

@pytest.fixture(scope="module")
def two_machine():
    runs = {"ch3_leadlag_printed": _run("ch3_leadlag_printed", 1.0),
            "ch5_backstepping_line_open": _run("ch5_backstepping_line_open", 1.5)}
    runs.update({n: _run(n, 1.5) for n in ("ch6a_damping_d2_fixed", "ch6a_damping_d2_adaptive")})
    runs.update({n: _run(n, 5.0) for n in ("two_machine_line_open", "two_machine_load_shed",
                                           "two_machine_pm_minus10", "two_machine_pm_minus20")})
    return runs


def test_ch3_printed_lead_lag_diverges(two_machine):
    """Figs. 3.4-3.9 with the GA lead-lag as printed (K = 15.1, from clearing). Thesis:
    it damps the swing. Ours: m_SR saturates at 1, delta12 runs from -8.27 deg to
    +131.76 deg, the DC link collapses (Vdc 12.91 pu from its 10 pu) and the network
    has no solution at 0.930 s (docs/thesis.md)."""
    r = two_machine["ch3_leadlag_printed"]
    assert r.lost == ("diverged", pytest.approx(0.930, abs=1e-3))
    assert r.upfc["control_effort"]["m_sr"]["peak"] == pytest.approx(1.0, abs=1e-6)
    assert r.angle("G1-G2")["final_deg"] == pytest.approx(131.760, abs=0.01)
    assert r.upfc["vdc_excursion_pu"] == pytest.approx(12.910, abs=0.01)


def test_ch5_backstepping_line_open(two_machine):
    """Ch. 5 constants (K_delta = 0.1, K_T = 0.2, K_S = 90) on the fault with L1 opened:
    the same run as two_machine_backstepping (same case, events and controllers). First
    swing -18.22 deg at 0.85 s (delta12 from -8.27 deg), Vdc within 0.031 pu, peak
    |P_SR| 0.050 pu; the 1.5 s run stops before the -0.163 1/s creep the description
    gives (10 s record; test_control_metrics measures it on the default scenario)."""
    ch5, tm = load_scenario("ch5_backstepping_line_open"), load_scenario("two_machine_backstepping")
    assert (ch5.case, ch5.events, ch5.controllers, ch5.duration) == (tm.case, tm.events, tm.controllers, tm.duration)
    r = two_machine["ch5_backstepping_line_open"]
    a = r.angle("G1-G2")
    assert r.lost is None and a["initial_deg"] == pytest.approx(-8.274, abs=1e-3)
    assert a["first_swing_deg"] == pytest.approx(-18.216, abs=0.01)
    assert a["first_swing_time_s"] == pytest.approx(0.85, abs=0.01)
    assert r.upfc["vdc_excursion_pu"] == pytest.approx(0.0306, abs=5e-4)
    assert r.upfc["peak_p_sr_pu"] == pytest.approx(0.0500, abs=5e-4)


def test_ch6a_estimator_finds_the_damping_of_d1_2pu(two_machine):
    """D1 = 2 pu (psi2 = -0.2 1/s in the damper's frame), the hybrid fault: the estimator
    reaches psi2_hat = -0.1996 1/s within 1.5 s (from 0), and the first swings of the
    fixed and the adaptive scheme (the tuned backstepping preset nonlinear_two_machine,
    the scenarios' choice) differ by 0.007 deg (-15.951 / -15.959 deg): the damper starts
    at clearing, when the estimate has barely moved."""
    fixed, ad = two_machine["ch6a_damping_d2_fixed"], two_machine["ch6a_damping_d2_adaptive"]
    assert not fixed.result.estimates and ad.psi[0] == pytest.approx(-0.2, abs=1e-3) and math.isnan(ad.psi[1])
    assert ad.result.estimates[0][1].psi2_hat == 0.0
    assert fixed.angle("G1-G2")["first_swing_deg"] == pytest.approx(-15.951, abs=0.01)
    assert ad.angle("G1-G2")["first_swing_deg"] == pytest.approx(-15.959, abs=0.01)


def test_two_machine_disturbances_with_the_upfc_frozen(two_machine):
    """Frozen UPFC, 5 s: the swing is the undamped electromechanical mode. A -10 % step of
    G1's Pm rings at 1.2770 Hz, zeta 0.0220, between the linearised mode at the
    pre-step point (1.2780 Hz, zeta 0.0222) and the post-step one (1.2761 Hz, 0.0218);
    -20 %: 1.2758 Hz, 0.0218. Opening L1 weakens the tie: 1.163 Hz, zeta 0.021 (the
    report's 'regulator only' after the fault, 1.163 Hz). The load shed at B3 swings
    +1.67 deg. First swings: Pm -10 %: -3.45, -20 %: -6.90, line opened: +5.21 deg."""
    lin = analyse(linearise(load_scenario("two_machine_pm_minus10").case)).electromechanical[0]
    assert lin.freq_hz == pytest.approx(1.2780, abs=1e-4) and lin.zeta == pytest.approx(0.0222, abs=1e-4)
    for name, swing, f, zeta in (("two_machine_pm_minus10", -3.445, 1.2770, 0.0220),
                                 ("two_machine_pm_minus20", -6.900, 1.2758, 0.0218),
                                 ("two_machine_line_open", 5.211, 1.1633, 0.0207),
                                 ("two_machine_load_shed", 1.669, 1.2379, 0.0158)):
        r = two_machine[name]
        a = r.angle("G1-G2")
        assert r.lost is None and a["initial_deg"] == pytest.approx(-8.274, abs=1e-3), name
        assert a["first_swing_deg"] == pytest.approx(swing, abs=0.01), name
        assert not a["settled"], name  # zeta ~ 0.02: still ringing after 4.5 s
        assert a["mode_freq_hz"] == pytest.approx(f, abs=1e-3), name
        assert a["damping_ratio"] == pytest.approx(zeta, abs=1e-3), name
        assert r.upfc["vdc_excursion_pu"] < 1e-9 and r.upfc["peak_p_sr_pu"] == 0.0, name
    pm10 = two_machine["two_machine_pm_minus10"].angle("G1-G2")
    assert lin.freq_hz - 2e-3 < pm10["mode_freq_hz"] < lin.freq_hz  # within 0.15 % of the linear mode


# --- chapters 6B and 6C: WSCC 9 and Kundur two-area ---

@pytest.fixture(scope="module")
def multimachine():
    runs = {n: _run(n, 3.0) for n in ("ch6b_wscc9_leadlag", "ch6c_kundur_none", "ch6c_kundur_leadlag")}
    runs.update({n: _run(n, 5.0) for n in ("wscc9_fault", "kundur_fault")})
    sc = load_scenario("ch6b_wscc9_leadlag")  # the same gains on G2's speed (w2 - w3): the description's claim
    on_g2 = dataclasses.replace(sc.controllers[1], machine="G2")
    r = run_scenario(dataclasses.replace(sc, name="ch6b_wscc9_leadlag_on_G2", duration=3.0,
                                         controllers=(sc.controllers[0], on_g2)))
    runs["on G2"] = Run(r, run_metrics(r.trajectory), np.degrees(r.trajectory.delta[:, 0]), None)
    return runs


def test_ch6b_wscc9_lead_lag_against_the_frozen_upfc(multimachine):
    """WSCC 9, fault on L4-5 near B4 opened after 83 ms. UPFC frozen (5 s): G2-G3 swings
    -15.46 deg, G1-G3 -14.26 deg, at 1.006 Hz with zeta 0.028-0.032. The lead-lag
    tuned_wscc9 (3 s) cuts the first swings to -9.32 (G2-G3) and -8.07 deg (G1-G3) and
    damps G1-G3 at zeta 0.449 (0.806 Hz), with Vdc within 0.165 pu and peak |P_SR|
    0.250 pu. The same gains on G2's speed (w2 - w3), as the description says, destabilise
    the swing: zeta -0.090 (G1-G3) and -0.082 (G2-G3) at 0.98 Hz. (The thesis gives no
    lead-lag data for this system; its claims are on the hybrid, test_thesis_ch5_ch6.)"""
    ll, fr = multimachine["ch6b_wscc9_leadlag"], multimachine["wscc9_fault"]
    for r, (s13, s23) in ((ll, (-8.073, -9.325)), (fr, (-14.255, -15.460))):
        assert r.lost is None
        assert r.angle("G1-G3")["first_swing_deg"] == pytest.approx(s13, abs=0.01)
        assert r.angle("G2-G3")["first_swing_deg"] == pytest.approx(s23, abs=0.01)
    a = ll.angle("G1-G3")
    assert a["damping_ratio"] == pytest.approx(0.449, abs=1e-3) and a["mode_freq_hz"] == pytest.approx(0.806, abs=1e-3)
    assert ll.upfc["vdc_excursion_pu"] == pytest.approx(0.165, abs=0.005)
    assert ll.upfc["peak_p_sr_pu"] == pytest.approx(0.250, abs=0.005)
    for k, zeta in (("G1-G3", 0.0281), ("G2-G3", 0.0315)):
        b = fr.angle(k)
        assert b["mode_freq_hz"] == pytest.approx(1.006, abs=1e-3) and b["damping_ratio"] == pytest.approx(zeta, abs=1e-3)
    g2 = multimachine["on G2"]
    assert not g2.result.diverged
    for k, zeta, f in (("G1-G3", -0.0896, 0.9806), ("G2-G3", -0.0824, 0.9795)):
        assert g2.angle(k)["damping_ratio"] == pytest.approx(zeta, abs=1e-3)
        assert g2.angle(k)["mode_freq_hz"] == pytest.approx(f, abs=1e-3)


def test_ch6c_kundur_lead_lag_none_and_frozen(multimachine):
    """Kundur, fault at B9 for 100 ms, circuit 8-9a opened (3 s runs; the frozen UPFC 5 s).
    Regulator only: G1-G4 first swing -21.22 deg, inter-area swing 0.527 Hz at zeta
    0.025. The lead-lag tuned_kundur_two_area swings further at first (-22.59 deg) and
    damps it at zeta 0.142 (0.610 Hz) with m_SR up to 0.149 and Vdc within 0.039 pu. UPFC
    frozen: -18.62 deg, 0.461 Hz, zeta 0.045 (the inter-area mode of the tie weakened by
    the opened circuit)."""
    none, ll, fr = (multimachine[k] for k in ("ch6c_kundur_none", "ch6c_kundur_leadlag", "kundur_fault"))
    for r, swing, zeta, f in ((none, -21.223, 0.0248, 0.5268), (ll, -22.593, 0.1417, 0.6098),
                             (fr, -18.617, 0.0455, 0.4610)):
        a = r.angle("G1-G4")
        assert r.lost is None and a["initial_deg"] == pytest.approx(42.261, abs=1e-3)
        assert a["first_swing_deg"] == pytest.approx(swing, abs=0.01)
        assert a["damping_ratio"] == pytest.approx(zeta, abs=1e-3)
        assert a["mode_freq_hz"] == pytest.approx(f, abs=1e-3)
        assert not a["settled"]
    assert ll.upfc["control_effort"]["m_sr"]["peak"] == pytest.approx(0.149, abs=1e-3)
    assert ll.upfc["vdc_excursion_pu"] == pytest.approx(0.0388, abs=5e-4)
    assert none.upfc["control_effort"]["m_sr"]["peak"] == 0.0 and fr.upfc["vdc_excursion_pu"] < 1e-9
