"""The multimachine studies of the thesis report (upfc_ros/report/multimachine.py) on
short runs (Context(quick=True): 3 s, the estimator 4 s): the Vdc ripple metric, the
measured causes of the verdicts and the estimator's comparison, each number of the
report asserted; and the ripple metric on a known signal."""

import re

import numpy as np
import pytest

from upfc_ros.analysis.metrics import ripple_rms
from upfc_ros.report.context import Context
from upfc_ros.report.multimachine import kundur_hybrid, two_machine_estimator, wscc9_hybrid


def _nums(text: str, pattern: str) -> list[float]:
    """The numbers that ``pattern``'s groups capture in ``text`` (first match)."""
    m = re.search(pattern, text)
    assert m, f"{pattern!r} not in {text!r}"
    return [float(g) for g in m.groups()]


def test_ripple_of_a_sinusoid_on_a_ramp_is_its_rms():
    """20 Hz, 0.01 pu on a 0.05 pu/s ramp and a 0.2 pu swing at 0.5 Hz: the ripple is the
    sinusoid's RMS A/sqrt(2) within 0.1 %; the swing alone leaks under 0.1 % of its RMS."""
    t = np.arange(0.0, 10.0, 0.01)
    a = 0.01
    swing = 0.2 * np.sin(2 * np.pi * 0.5 * t + 0.4)
    y = 10.0 + 0.05 * t + a * np.sin(2 * np.pi * 20.0 * t + 0.3) + swing
    assert ripple_rms(t, y, 1.0) == pytest.approx(a / np.sqrt(2), rel=1e-3)
    assert ripple_rms(t, 10.0 + 0.05 * t + swing, 1.0) < 1e-3 * 0.2 / np.sqrt(2)
    with pytest.raises(ValueError, match="Nyquist"):
        ripple_rms(t, y, 1.0, f_cut_hz=60.0)


@pytest.fixture(scope="module")
def studies(tmp_path_factory):
    ctx = Context(tmp_path_factory.mktemp("fig"), quick=True)
    return {s.key: s for s in (kundur_hybrid(ctx), wscc9_hybrid(ctx), two_machine_estimator(ctx))}


def _find(section, claim_start: str):
    return next(f for f in section.findings if f.claim.text.startswith(claim_start))


def test_kundur_ripple_and_the_hybrids_measured_causes(studies):
    """Kundur, 3 s: the PID regulator's Vdc ripple (RMS above 5 Hz from clearing) is 28 % of
    the PI's (2.08e-3 against 7.38e-3 pu); the hybrid holds |m_SR| at its 0.2 limit 66 % of
    the record after clearing while the ungoverned grid's frequency rises 0.091 Hz/s, and
    its 0.332 Hz swing is slower than the undamped run's 0.526 Hz inter-area mode."""
    s = studies["ch6c_kundur"]
    rip = _find(s, "the PID regulator reduces the ripple")
    pid, pi = _nums(rip.ours, r"PID ([\d.e-]+) pu, PI ([\d.e-]+) pu")
    assert pid == pytest.approx(2.08e-3, rel=0.01) and pi == pytest.approx(7.38e-3, rel=0.01)
    assert rip.verdict.kind == "reproduced"
    zeta = _find(s, "hybrid: inter-area damping ratio").verdict.text
    f_none, f_hy, rise, end, lim, held = _nums(
        zeta, r"mode is at ([\d.]+) Hz: the hybrid leaves a slower ([\d.]+) Hz swing.*?rises \+([\d.]+) Hz/s.*?"
              r"\(\+([\d.]+) Hz at the end\); \|m_SR\| is held at its limit ([\d.]+) for (\d+) %")
    assert (f_none, f_hy) == (pytest.approx(0.526, abs=1e-3), pytest.approx(0.332, abs=1e-3))
    assert rise == pytest.approx(0.091, abs=1e-3) and end == pytest.approx(0.44, abs=0.005)
    assert lim == pytest.approx(0.2) and held == 66
    assert "no governor" in zeta
    conv = _find(s, "Kundur, conventional control").verdict.text
    sigma, tau, rms = _nums(conv, r"growing real term at \+([\d.]+) 1/s \(time constant ([\d.]+) s, ([\d.]+) deg RMS\)")
    assert (sigma, tau, rms) == (pytest.approx(1.708, abs=1e-3), pytest.approx(0.6, abs=0.05), pytest.approx(2.51, abs=0.005))
    assert "in the 2.40 s of record" in conv
    assert s.figure.exists()


def test_wscc9_hybrid_creep_against_the_lead_lag(studies):
    """WSCC 9, 3 s: the lead-lag settles delta21 in 2.04 s around 48.86 deg (swing mode
    -2.369 1/s); the hybrid's fitted real term (+0.390 1/s, 4.84 deg RMS on this record)
    leaves its equilibrium unknown; the grid's frequency rises 0.137 and 0.198 Hz/s."""
    f = _find(studies["ch6b_wscc9"], "the hybrid damps delta21 faster").verdict.text
    assert f.startswith("not reproducible: hybrid not settled against lead-lag 2.04 s")
    sigma, rms, slope, rise_h = _nums(f, r"hybrid: a growing real term at \+([\d.]+) 1/s \(time constant [\d.]+ s, "
                                         r"([\d.]+) deg RMS\).*?moves (-[\d.]+) deg/s.*?rises \+([\d.]+) Hz/s")
    assert (sigma, rms, slope, rise_h) == (pytest.approx(0.390, abs=1e-3), pytest.approx(4.84, abs=0.005),
                                           pytest.approx(-1.52, abs=0.005), pytest.approx(0.137, abs=1e-3))
    ll_sigma, ll_eq, ll_ts, rise_l = _nums(f, r"lead-lag tuned_wscc9: its swing mode decays at (-[\d.]+) 1/s.*?around "
                                              r"([\d.]+) deg is reached ([\d.]+) s.*?rises \+([\d.]+) Hz/s")
    assert (ll_sigma, ll_eq, ll_ts, rise_l) == (pytest.approx(-2.369, abs=1e-3), pytest.approx(48.86, abs=0.005),
                                                pytest.approx(2.04, abs=0.005), pytest.approx(0.198, abs=1e-3))


def test_the_estimator_with_the_tuned_backstepping(studies):
    """Two machines, D1 = 2 pu, 4 s, preset nonlinear_two_machine: psi2_hat is within 10 %
    of -D1/(2 H1) = -0.2 1/s from 0.87 s and ends at -0.2000; the adaptive run settles in
    0.85 s against the fixed one's 0.86 s, each against its fitted equilibrium (-9.201,
    -9.217 deg). The largest fitted aperiodic terms (-6.20 1/s fixed, -1.37 1/s adaptive)
    are not the same term: the settling, which moves by 0.01 s, says what the estimate does."""
    s = studies["ch6a_estimator"]
    t10, end, eq_f, eq_a, gain, ap_f, ap_a = _nums(
        s.setup, r"from ([\d.]+) s and ends at (-[\d.]+) 1/s.*?fixed (-[\d.]+) deg, adaptive (-[\d.]+) deg.*?"
                 r"settling moves by ([\d.]+) s.*?term is (-[\d.]+) 1/s without and (-[\d.]+) 1/s with")
    assert t10 == pytest.approx(0.87, abs=0.005) and end == pytest.approx(-0.2, abs=1e-4)
    assert (eq_f, eq_a) == (pytest.approx(-9.217, abs=1e-3), pytest.approx(-9.201, abs=1e-3))
    assert (gain, ap_f, ap_a) == (pytest.approx(0.01, abs=0.005), pytest.approx(-6.20, abs=0.005),
                                  pytest.approx(-1.37, abs=0.005))
    first = s.findings[0]
    assert first.ours == "adaptive 0.85 s, fixed 0.86 s" and first.verdict.kind == "reproduced"
    assert s.figure.exists()
