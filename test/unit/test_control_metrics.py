"""Analysis metrics (upfc_ros.analysis.metrics) on synthetic signals."""

import math

import numpy as np
import pytest

from upfc_ros.analysis.metrics import dominant_mode, first_swing_peak, matrix_pencil, settling_time


def test_damping_fit_recovers_a_damped_sinusoid_to_0_1_percent():
    t = np.arange(0.0, 10.0, 0.01)
    sigma, omega = -0.35, 7.6
    y = 0.3 * np.exp(sigma * t) * np.cos(omega * t + 0.4) + 1.2 + 0.05 * np.exp(-2.0 * t)
    m = dominant_mode(t, y)
    zeta = -sigma / math.hypot(sigma, omega)
    assert m.zeta == pytest.approx(zeta, rel=1e-3)
    assert m.omega == pytest.approx(omega, rel=1e-3)


def test_matrix_pencil_separates_two_modes():
    t = np.arange(0.0, 8.0, 0.02)
    y = np.exp(-0.2 * t) * np.cos(6.0 * t) + 0.4 * np.exp(-0.8 * t) * np.cos(13.0 * t + 1.0)
    modes = matrix_pencil(t, y)
    assert [round(m.omega, 6) for m in modes[:2]] == [6.0, 13.0]
    assert modes[1].sigma == pytest.approx(-0.8, abs=1e-6)


def test_settling_time_and_first_swing():
    t = np.arange(0.0, 20.0, 0.001)
    y = np.where(t < 1.0, 0.0, -np.exp(-(t - 1.0)) * np.sin(4.0 * (t - 1.0)))
    # envelope exp(-tau) falls to 2 % of its start after ln(50) = 3.91 s; the last exit is
    # at a crest of the oscillation just before that
    ts = settling_time(t, y, 1.0)
    assert 3.3 < ts < 3.92
    tp, dev = first_swing_peak(t, y, 1.0)
    assert tp == pytest.approx(1.0 + math.atan(4.0) / 4.0, abs=2e-3)
    assert dev == pytest.approx(-math.exp(-math.atan(4.0) / 4.0) * math.sin(math.atan(4.0)), abs=1e-5)
    assert settling_time(t, np.ones_like(t), 0.0) == 0.0
    assert settling_time(t, y, 1.0, final=1.0) == math.inf
