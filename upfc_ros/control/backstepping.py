"""Backstepping damper on the series converter's amplitude (docs/controllers.md, Backstepping damper, thesis 5.9-5.19).

The damped machine (``machine``, "machine 1") is written in the thesis's strict-feedback
form with ``K = omega0/M1`` (1/s^2 per pu power):

    dx1/dt = x2,   dx2/dt = K*(Pm1 - x3) + psi2*x2,   dx3/dt = f_T(x) + L3(x)*r3

``r3 = du/dt`` with ``u`` the signed series injection along ``phi_SR0`` (docs/model.md, UPFC),
integrated by the controller (dynamic extension). With ``z1 = x2 + Kd*x1``,
``x3s = Pm1 + ((1 + KT*Kd)*x1 + (Kd + psi2_hat + KT)*x2)/K``, ``z2 = x3 - x3s``:

    r3 = (K*z1 - KS*z2 - f_T + dx3s/dt)/L3,
    dx3s/dt = ((1 + KT*Kd)*x2 + (Kd + psi2_hat + KT)*(K*(Pm1 - x3) + psi2_hat*x2))/K

which gives ``V = (x1^2 + z1^2 + z2^2)/2`` the derivative
``-Kd*x1^2 - KT*z1^2 - KS*z2^2`` when ``psi2_hat = psi2`` (:meth:`lyapunov`).

Frame and anchor. ``frame = "absolute"`` is the thesis's: ``x1 = delta1 - delta1_0``,
``x2 = omega0*w1``, ``x3 = Pe1``; it is right when the case has an infinite bus. The
two-machine case has none and no governor: after the line opens, the constant-admittance
loads draw less power and the whole system accelerates (frozen commands: ``w`` drifts
to +0.028 pu in 20 s), so an absolute-speed damper fights a common-mode drift it cannot
remove. ``frame = "coi"`` (the default, ``auto``, whenever no infinite bus exists) uses
the centre of inertia ``delta_c = sum(M_i*delta_i)/M_T``:

    x1 = (delta1 - delta_c) - (delta1 - delta_c)_0,   x2 = omega0*(w1 - w_c),
    x3 = Pe1 + (M1/M_T)*sum_i(Pm_i - Pe_i)

which has exactly the form above (with ``psi2 = -D/M`` when ``D_i/M_i`` is uniform).
The anchor ``(...)_0`` is the pre-fault operating point of the controller's own model
(``Simulator(case).x0``), not re-computed after the topology change: the UPFC can hold
the pre-fault angle with a small steady ``m_SR`` (about 0.02 after ``L1`` opens), so the
closed loop has an equilibrium there, and the anchor needs no solve of the unknown
post-fault equilibrium.

``f_T`` and ``L3`` come from the model at the measured state
(``Simulator.state_from_snapshot``, which adopts the measured open branches and ``Pm``):
``L3 = dx3/du`` by a central difference of ``h_u`` in ``u``; ``f_T`` the central difference
of ``x3`` along ``f(x, cmd)`` with ``u`` held, step ``h_t`` (s). Active faults are not in
the model: start the damper at clearing. ``|L3| < l3_min`` holds ``u`` (``r3 = 0``);
``|u| <= m_max`` with the integration stopped at the limit.

Uncertain ``psi3 = Xd - X'd`` (thesis 4.19, chapter 4; :mod:`.estimator`). ``f_T`` is
computed with the model's ``Xd = X'd + psi3``: ``psi3_model`` (pu, default the case's
value) until an estimate carrying ``psi3_hat`` arrives, then the estimate (the thesis
starts it from 0). ``psi3_model`` is how a scenario gives the damper a wrong model.

Input (thesis Fig. 4.17). ``input = "m_sr"`` (default) drives the series amplitude as
above; ``"m_sh"`` and ``"phi_sh"`` drive the shunt converter's modulation index or phase
instead (``u`` is then the channel's value, ``L3 = dx3/du`` by the same central
difference): limits ``0 <= m_SH <= 1`` and ``|phi_SH| <= pi/6``. The shunt inputs take
the channels the AC/DC regulator owns: run them without it.
"""

from __future__ import annotations

import math

import numpy as np

from ..grid import kernel as K_
from ..grid.case import Case
from ..grid.simulator import Simulator
from ..grid.snapshot import GridSnapshot
from .base import Channel, CommandUpdate, Controller, Estimate
from .lead_lag import SHUNT_INPUTS as _SHUNT, command_to_signed, signed_to_command

FRAMES = ("auto", "absolute", "coi")
INPUTS = ("m_sr", "m_sh", "phi_sh")


class BackstepperDamper(Controller):
    """docs/controllers.md, Backstepping damper on ``(device, m_sr)``/``(device, phi_sr)`` for ``machine``."""

    def __init__(self, case: Case, device: str, machine: str, Kd: float = 0.1, KT: float = 0.2,
                 KS: float = 90.0, m_max: float = 1.0, l3_min: float = 1e-3, frame: str = "auto",
                 h_u: float = 1e-6, h_t: float = 1e-6, psi3_model: float | None = None,
                 input: str = "m_sr", name: str = "backstepping_damper", sample_period: float = 1e-3):
        if frame not in FRAMES:
            raise ValueError(f"backstepping frame must be one of {', '.join(FRAMES)} (got {frame!r})")
        if input not in INPUTS:
            raise ValueError(f"backstepping input must be one of {', '.join(INPUTS)} (got {input!r})")
        self.name = name
        self.sample_period = float(sample_period)
        self.device, self.machine = device, machine
        self.Kd, self.KT, self.KS = float(Kd), float(KT), float(KS)
        self.m_max, self.l3_min, self.h_u, self.h_t = float(m_max), float(l3_min), float(h_u), float(h_t)
        self.model = Simulator(case)
        has_inf = any(g.model == "infinite" for g in case.generators)
        self.frame = ("absolute" if has_inf else "coi") if frame == "auto" else frame
        self.i = self.model.machine_names.index(machine)
        self.j = self.model.upfc_names.index(device)
        self.phi0 = math.radians(case.upfcs[self.j].phi_sr0_deg)
        self.M = self.model.mp[:, K_.MP_M].copy()  # s, M = 2H
        self.K = case.omega0 / self.M[self.i]  # 1/s^2 per pu
        self.input = input
        self.channels: tuple[Channel, ...] = (((device, "m_sr"), (device, "phi_sr")) if input == "m_sr"
                                              else ((device, input),))
        self.psi3_hat = float(self.model.mp[self.i, K_.MP_XD] - self.model.mp[self.i, K_.MP_XDP])
        if psi3_model is not None:  # else the case's Xd, untouched (bit for bit)
            self._set_psi3(float(psi3_model))
        lay = self.model.layout
        self.anchor = self._angle(self.model.x0[lay.delta])
        self.psi2_hat = 0.0
        self.u = 0.0
        self._u0: np.ndarray | None = None  # converter phases measured at the last update
        self.phi_hold = self.phi0
        self.last: dict[str, float] = {}
        self.model.load_kernels()  # not in the first update: it stalled a lockstep graph

    # ----------------------------------------------------------- the measured states
    def _angle(self, delta: np.ndarray) -> float:
        if self.frame == "absolute":
            return float(delta[self.i])
        return float(delta[self.i] - self.M @ delta / self.M.sum())

    def _speed(self, w: np.ndarray) -> float:
        if self.frame == "absolute":
            return float(self.model.case.omega0 * w[self.i])
        return float(self.model.case.omega0 * (w[self.i] - self.M @ w / self.M.sum()))

    def _x3(self, pe: np.ndarray, pm: np.ndarray) -> float:
        if self.frame == "absolute":
            return float(pe[self.i])
        return float(pe[self.i] + self.M[self.i] / self.M.sum() * np.sum(pm - pe))

    def _x3_model(self, x: np.ndarray, cmd: np.ndarray) -> float:
        return self._x3(self.model.electrical_power(x, cmd, self._u0), self.model.mp[:, K_.MP_PM])

    def _set_psi3(self, psi3: float) -> None:
        """The model's ``Xd = X'd + psi3`` (only ``f_T`` uses it, through dE'q/dt)."""
        self.psi3_hat = psi3
        self.model.mp[self.i, K_.MP_XD] = self.model.mp[self.i, K_.MP_XDP] + psi3

    def command_with(self, cmd: np.ndarray, u: float) -> np.ndarray:
        """A copy of ``cmd`` with the damper's channel at the integrated input ``u``
        (signed along ``phi_SR0`` for ``m_SR``)."""
        c = cmd.copy()
        if self.input == "m_sr":
            c[self.j, 2], c[self.j, 3] = signed_to_command(u, self.phi0, self.phi0)
        else:
            c[self.j, _SHUNT[self.input][0]] = u
        return c

    def _output(self) -> CommandUpdate:
        """The channel values for the integrated input ``u``."""
        if self.input != "m_sr":
            return {(self.device, self.input): self.u}
        m, phi = signed_to_command(self.u, self.phi0, self.phi_hold)
        self.phi_hold = phi
        return {(self.device, "m_sr"): m, (self.device, "phi_sr"): phi}

    def _limit(self, u: float) -> float:
        lo, hi = (-self.m_max, self.m_max) if self.input == "m_sr" else _SHUNT[self.input][1:]
        return min(max(u, lo), hi)

    def states(self, s: GridSnapshot) -> tuple[float, float, float]:
        """``(x1 rad, x2 rad/s, x3 pu)`` from a measurement."""
        return (self._angle(s.delta) - self.anchor, self._speed(s.omega - 1.0), self._x3(s.pe, s.pm))

    def lyapunov(self, s: GridSnapshot, psi2_hat: float | None = None) -> float:
        """``V = (x1^2 + z1^2 + z2^2)/2`` at a measurement (docs/controllers.md, Backstepping damper)."""
        x1, x2, x3 = self.states(s)
        z1, z2 = self._z(x1, x2, x3, float(s.pm[self.i]), self.psi2_hat if psi2_hat is None else psi2_hat)
        return 0.5 * (x1 * x1 + z1 * z1 + z2 * z2)

    def _z(self, x1: float, x2: float, x3: float, pm1: float, psi: float) -> tuple[float, float]:
        z1 = x2 + self.Kd * x1
        x3s = pm1 + ((1.0 + self.KT * self.Kd) * x1 + (self.Kd + psi + self.KT) * x2) / self.K
        return z1, x3 - x3s

    # ----------------------------------------------------------- the contract
    def on_estimate(self, estimate: Estimate) -> None:
        if estimate.machine == self.machine:
            self.psi2_hat = float(estimate.psi2_hat)
            if math.isfinite(estimate.psi3_hat):
                self._set_psi3(float(estimate.psi3_hat))

    def reset(self, applied: np.ndarray, measurement: GridSnapshot) -> None:
        if self.input == "m_sr":
            self.u = command_to_signed(float(applied[self.j, K_.M_SR]), float(applied[self.j, K_.PHI_SR]), self.phi0)
        else:
            self.u = float(applied[self.j, _SHUNT[self.input][0]])
        self.phi_hold = float(applied[self.j, K_.PHI_SR])

    def update(self, t: float, measurement: GridSnapshot) -> CommandUpdate:
        out = self._output()
        x, cmd = self.model.state_from_snapshot(measurement)
        self._u0 = self.model.phase_guess(measurement)
        cmd = self.command_with(cmd, self.u)
        x1, x2, x3 = self.states(measurement)
        pm1 = float(measurement.pm[self.i])
        psi = self.psi2_hat
        z1, z2 = self._z(x1, x2, x3, pm1, psi)
        l3 = (self._x3_model(x, self.command_with(cmd, self.u + self.h_u))
              - self._x3_model(x, self.command_with(cmd, self.u - self.h_u))) / (2.0 * self.h_u)
        fx = self.model.f(x, cmd, self._u0)
        f_t = (self._x3_model(x + self.h_t * fx, cmd) - self._x3_model(x - self.h_t * fx, cmd)) / (2.0 * self.h_t)
        dx2 = self.K * (pm1 - x3) + psi * x2
        dx3s = ((1.0 + self.KT * self.Kd) * x2 + (self.Kd + psi + self.KT) * dx2) / self.K
        r3 = 0.0 if abs(l3) < self.l3_min else (self.K * z1 - self.KS * z2 - f_t + dx3s) / l3
        self.last = dict(x1=x1, x2=x2, x3=x3, z1=z1, z2=z2, l3=l3, f_t=f_t, r3=r3)
        # the output of this sample is the integrated value; r3 moves the next one
        self.u = self._limit(self.u + self.sample_period * r3)
        return out
