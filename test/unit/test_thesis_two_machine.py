"""Thesis Sec. 6.3A and ch. 5 on the two-machine system: the hybrid scheme's closed-loop
eigenvalues (the backstepping law linearised numerically, upfc_ros/control/hybrid_modes.py)
against the decay of a small-disturbance nonlinear run, and the measured causes the
report gives for its verdicts."""

import dataclasses

import numpy as np
import pytest

from upfc_ros.control.hybrid_modes import hybrid_linearise, rotor_modes
from upfc_ros.control.presets import load_preset
from upfc_ros.control.registry import run_scenario
from upfc_ros.grid.case import load_case
from upfc_ros.grid.linear import analyse
from upfc_ros.report.context import Context
from upfc_ros.report.nonlinear import (KICK, TUNED_PRESET, _creep_eigenvalue, _during_fault, _hybrid, ch5_backstepping,
                                      hybrid_modes, kick_decay)
from upfc_ros.scenario import load_scenario


@pytest.fixture(scope="module")
def thesis():
    return hybrid_modes(None)


@pytest.fixture(scope="module")
def tuned():
    return hybrid_modes(TUNED_PRESET)


def test_hybrid_jacobian_is_converged_in_the_step(thesis):
    """The slowest eigenvalue moves by 2.4e-6 1/s between h = 1e-4 and 3e-5 (and by
    2e-5 from 3e-4): the step sits above the damper's own finite-difference noise."""
    other = rotor_modes(analyse(hybrid_linearise(_hybrid(None), h_rel=3e-5)))
    assert other[0].eigenvalue.real == pytest.approx(thesis["rotor"][0].eigenvalue.real, abs=1e-5)
    assert abs(thesis["rotor"][0].eigenvalue.real - (-0.1630563)) < 1e-6


def test_hybrid_thesis_constants_leave_no_oscillatory_rotor_mode(thesis):
    """Thesis: -1.58 +/- j7.32 (zeta 0.211). Ours: the rotor modes are real, -0.1631 and
    -20.567 1/s; the slow one is the -0.163 1/s mode of the [x1, z1, z2] error dynamics
    (docs/controllers.md), to 1e-3 1/s."""
    assert [round(m.eigenvalue.real, 3) for m in thesis["rotor"]] == [-0.163, -20.567]
    assert not thesis["oscillatory"] and all(abs(m.eigenvalue.imag) < 1e-9 for m in thesis["rotor"])
    assert thesis["rotor"][0].zeta == 1.0
    bs = load_preset("backstepping_damper", "default")
    case = load_case("two_machine")
    k = case.omega0 / (2.0 * case.generators[0].H)
    assert thesis["rotor"][0].eigenvalue.real == pytest.approx(_creep_eigenvalue(bs["Kd"], bs["KT"], bs["KS"], k),
                                                               abs=1e-3)
    # every non-zero eigenvalue is stable; the only complex pair is the regulator's AC loop
    eig = np.array(thesis["all"])
    assert eig.real.max() < 0 and np.sort(np.abs(eig.imag))[-1] == pytest.approx(2.063, abs=1e-3)


def test_tuned_hybrid_rotor_modes(tuned):
    assert [round(m.eigenvalue.real, 3) for m in tuned["rotor"]] == [-6.382, -8.07]
    assert not tuned["oscillatory"] and all(abs(m.eigenvalue.imag) < 1e-9 for m in tuned["rotor"])


@pytest.mark.parametrize("preset, eig, measured, rel", [(None, -0.16306, -0.16341, 0.02),
                                                        (TUNED_PRESET, -6.3821, -6.6559, 0.05)])
def test_small_disturbance_run_decays_at_the_eigenvalue(preset, eig, measured, rel, thesis, tuned):
    """delta_G1 + 0.5 deg at t = 0, damper from t = 0: delta12's fitted aperiodic term
    decays at -0.1634 1/s (eigenvalue -0.1631, 0.2 %) with the thesis constants and
    -6.656 1/s with the tuned ones, whose two real rotor modes (-6.382, -8.070 1/s, residues
    of opposite sign) one term cannot separate: 4.3 % off the slower (report.nonlinear.KICK)."""
    lam = (thesis if preset is None else tuned)["rotor"][0].eigenvalue.real
    assert lam == pytest.approx(eig, abs=1e-4)
    sigma, run = kick_decay(preset, *KICK[preset])
    assert not run.diverged
    assert sigma == pytest.approx(measured, abs=2e-3 * abs(measured))
    assert sigma == pytest.approx(lam, rel=rel)


@pytest.fixture(scope="module")
def ch5(tmp_path_factory):
    return {f.claim.text: f for f in ch5_backstepping(Context(tmp_path_factory.mktemp("ch5"))).findings}


def test_ch5_verdicts_name_their_measured_causes(ch5):
    """Sec. 5.4 (6-s runs as the report): the 4-cycle fault moves delta12 by -2.46 deg
    before the damper starts at clearing (0.5667 s), the first extremum is -6.82 deg at
    0.790 s; the backstepping run then creeps back to -8.27 deg at -0.172 1/s (fitted;
    closed-loop eigenvalue -0.163 1/s, the fault leaves the topology as it was), 2.94 deg
    away at 6 s against a 2 % band of 0.14 deg (17.9 s more); the lead-lag returns at
    1.24 Hz, zeta 0.26, and settles in 2.75 s."""
    init = ch5["initial load angle delta12"].verdict.text
    assert "G2 generate 0.800 pu against G1's 0.500 pu" in init and "delta12 = -8.27 deg" in init
    swing = ch5["swing of delta12 with backstepping (19.8 - 14.6 deg)"].verdict.text
    assert "already moved -2.46 deg when the fault clears at 0.5667 s" in swing
    assert "-6.82 deg at 0.790 s, is 4.37 deg beyond" in swing
    creep = ch5["backstepping: stabilised within"].verdict.text
    for part in ("returns to -8.27 deg along a real mode decaying at -0.172 1/s", "at 6 s it is still 2.94 deg away",
                 "2 % band of 0.14 deg", "about 17.9 s more", "closed-loop eigenvalue -0.163 1/s"):
        assert part in creep
    assert ch5["lead-lag: stabilised within"].ours == "2.75 s"
    assert "oscillating at 1.24 Hz (zeta 0.26) to -8.27 deg" in ch5["backstepping settles sooner than the lead-lag"].verdict.text


def test_fault_study_first_swing_made_before_the_damper_starts():
    """The thesis fault (cleared and L1 opened at 0.65 s): by clearing, where the
    backstepping damper starts, delta12 has moved -10.51 deg of its -18.21-deg first swing
    (thesis constants; -15.74 deg with the tuned constants), against -9.27 of -15.67 deg
    under the lead-lag nonlinear_two_machine, which acts during the fault (2-s runs: the
    first swings are over by then, and the same as in the report's 10-s runs)."""
    hy, ll = load_scenario("two_machine_hybrid"), load_scenario("two_machine_leadlag")

    def run(sc, preset, name):
        ctrls = tuple(dataclasses.replace(c, preset=preset) if c.name == "damper" and preset else c
                      for c in sc.controllers)
        return name, run_scenario(dataclasses.replace(sc, controllers=ctrls, duration=2.0, name=name))

    runs = {"hybrid": run(hy, None, "h"), "tuned": run(hy, TUNED_PRESET, "t"), "lead": run(ll, TUNED_PRESET, "l")}
    text = _during_fault(runs, "hybrid", "lead")
    assert "moved -10.51 deg of its -18.21-deg first swing, against -9.27 of -15.67 deg" in text
    assert "moved -10.51 deg of its -15.74-deg first swing" in _during_fault(runs, "tuned", "lead")
