"""AC/DC regulator (MODEL.md 9.1): the thesis's reference steps (Figs. 6.3, 6.5)."""

import dataclasses

import numpy as np
import pytest

from upfc_ros.analysis.metrics import settling_time
from upfc_ros.control.registry import run_scenario
from upfc_ros.scenario import load_scenario


@pytest.fixture(scope="module")
def vref_step():
    return run_scenario("two_machine_vref_step")


@pytest.fixture(scope="module")
def vdc_step():
    return run_scenario("two_machine_vdc_step")


def test_v_ref_step_settles_in_50_ms_without_overshoot(vref_step):
    tr = vref_step.trajectory
    v, vdc = tr.bus_voltage[:, 0], tr.vdc[:, 0]
    assert not vref_step.diverged
    assert v[tr.t <= 0.5][-1] == pytest.approx(1.018, abs=1e-5)  # the pre-step reference held
    # 2 % band of the 0.018 pu step around the new reference: measured 34 ms
    assert settling_time(tr.t, v, 0.5, band=0.02, final=1.0) < 0.05
    after = v[tr.t >= 0.5]
    assert (1.0 - after.min()) / 0.018 < 0.01  # overshoot below 1 % of the step (measured 0.03 %)
    assert np.abs(vdc - 10.0).max() < 1e-3  # the DC loop stays within +-0.001 pu


def test_vdc_ref_step_settles_in_300_ms(vdc_step):
    tr = vdc_step.trajectory
    v, vdc = tr.bus_voltage[:, 0], tr.vdc[:, 0]
    assert not vdc_step.diverged
    assert settling_time(tr.t, vdc, 0.5, band=0.02, final=11.25) < 0.3  # measured 0.222 s
    assert (vdc.max() - 11.25) / 1.25 < 0.15  # overshoot, measured 13.0 %
    assert np.abs(v - 1.01767).max() < 0.025  # the AC loop's bus voltage: measured +0.0208 pu
    assert abs(v[-1] - 1.01767) < 1e-4


def test_thesis_gains_diverge_on_this_model():
    """C_P[0,0] = 9.4 with dV/dm_SH = 3.1 and one sample of delay: a discrete pole near -29."""
    sc = load_scenario("two_machine_vref_step")
    ctrl = dataclasses.replace(sc.controllers[0], preset="thesis")
    r = run_scenario(dataclasses.replace(sc, controllers=(ctrl,), duration=0.2))
    assert r.diverged
