"""Small-signal analysis of the network-eliminated model (docs/modes.md, Method, thesis ch. 3).

The plant's ODE ``dx/dt = f(x, u)`` (:meth:`Simulator.f`: the network is solved inside,
so this is the network-eliminated model of thesis eq. 3.25) is linearised at the
initial operating point into ``dx = A dx + B du``, ``dy = C dx + D du``:

* **Derivatives**: central differences, ``df/dx_j ~ (f(x + h_j e_j) - f(x - h_j e_j))
  / (2 h_j)`` with ``h_j = H_REL * max(1, |x_j|)`` and ``H_REL = 1e-5``. The truncation
  error falls as ``h^2`` and the rounding error (the network Newton solve leaves about
  1e-14 of noise in ``f``) grows as ``1/h``; measured on ``two_machine`` the largest
  change of any entry of ``A`` between successive steps is 3.4e-7 at ``h = 1e-4``,
  3.2e-8 at 3e-5, 3.7e-8 at 1e-5, 2.8e-7 at 1e-6 and 6.6e-6 at 1e-7 (entries up to
  400 1/s): ``1e-5`` sits at the minimum, with entries good to a few 1e-8 1/s.
* **States analysed**: states that are constant by construction are dropped (``E'q`` of a
  classical machine, ``Efd`` of a machine without exciter, bypassed blocks;
  ``StateLayout.dynamic``).
* **Inputs**: the four UPFC commands ``[m_SH, phi_SH, m_SR, phi_SR]`` per device (pu,
  rad). ``m_SR`` is differentiated as a *signed* amplitude along ``phi_SR0`` (docs/model.md, UPFC
  maps ``-u`` to ``m = |u|, phi + pi``), which is what a damping controller commands.
* **Outputs**: rotor speeds ``w`` (pu), ``delta12 = delta_1 - delta_2`` (rad), the
  sending-bus voltage magnitude ``|V_s|`` of each UPFC (pu) and ``Vdc`` (pu).

Eigen-analysis (:func:`analyse`). Without an infinite bus a uniform rotation of all
rotor angles changes nothing (``A @ 1_delta = 0``): that zero eigenvalue is removed
*exactly* by analysing relative angles ``delta_i - delta_ref`` (``delta_ref`` = the last
machine), ``A_r = P A E``; right and left eigenvectors are mapped back to the full
state so that every machine's angle keeps its own participation factor (eqs. 3.26-3.27):
``v = E v_r + 1_delta * (A[ref] E v_r)/lambda`` and ``w = w_r P`` (``w v = 1``). What
is left at ``|lambda| < ZERO_TOL`` is reported as a *zero* mode and excluded from the
damping figures: with ``D = 0`` a uniform speed change is neutral (the network is at
nominal frequency), and at the floating point the DC link of an open-loop UPFC is a pure
integrator (``P_SH = P_SR = 0`` for any ``Vdc``).

Participation ``p_ki = |v_ki w_ik| / sum_k |v_ki w_ik|`` (normalised per mode). A mode is
*electromechanical* when ``0.1 <= f <= 2.5 Hz`` and the rotor angles and speeds hold at
least half of its participation (docs/modes.md, Method). Controllability index (thesis eq. 3.30):
``K_bki = (w_i B_k) / w_i,s`` with ``w_i,s`` the left-eigenvector entry of the speed of
the machine that participates most; it is independent of how the eigenvectors are
scaled (1/s per pu of ``m``, per rad of ``phi``).

Closed loop (:func:`closed_loop`): linear controllers ``dxc = Ac xc + Bc yc``,
``uc = Cc xc + Dc yc`` (:class:`ControllerBlock`; the controllers' own blocks are built
in :mod:`upfc_ros.control.blocks`) are appended as states; feed-through from ``u`` to ``y``
(``|V_s|`` depends directly on the shunt command) is closed algebraically.

Verification (docs/modes.md, Method): :func:`upfc_ros.analysis.metrics.matrix_pencil` fitted to a
small-disturbance nonlinear run must show the dominant mode to 1 % (test_linear.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Callable, Sequence

import numpy as np
import scipy.linalg

from . import kernel as K
from .case import Case, load_case
from .model import StateLayout
from .simulator import Simulator

H_REL = 1e-5  # relative central-difference step (see the module docstring)
ZERO_TOL = 1e-6  # 1/s: eigenvalues below this magnitude are structural zeros
EM_BAND_HZ = (0.1, 2.5)  # Hz, electromechanical band (docs/modes.md, Method)
EM_MIN_PARTICIPATION = 0.5  # share of angle + speed participation for an EM mode


@dataclass(frozen=True)
class LinearSystem:
    """``dx = a dx + b du``, ``dy = c dx + d du`` with named states, inputs, outputs.

    ``angle_states``/``speed_states`` index the rotor angles (rad) and speed deviations
    (pu) of the machines (``machines`` order); ``reference_free`` is True when no
    infinite bus fixes the angle reference (the common angle is then a zero mode)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    machines: tuple[str, ...]
    angle_states: tuple[int, ...]
    speed_states: tuple[int, ...]
    reference_free: bool
    f0_hz: float
    case_name: str = ""
    operating_point: dict = field(default_factory=dict)

    def output_index(self, name: str) -> int:
        """Row of ``c`` for output ``name`` (e.g. ``w[G1]``, ``v[B3]``, ``vdc[UPFC1]``)."""
        return self.outputs.index(name)

    def input_index(self, name: str) -> int:
        """Column of ``b`` for input ``name`` (e.g. ``m_sr[UPFC1]``)."""
        return self.inputs.index(name)


def _scratch(case: Case | str | Simulator) -> Simulator:
    if isinstance(case, Simulator):
        case = case.case
    return Simulator(load_case(case) if isinstance(case, str) else case)


def _outputs(sim: Simulator, x: np.ndarray, cmd: np.ndarray) -> np.ndarray:
    """``[w (nm), delta12 (if nm >= 2), |V_s| (nu), Vdc (nu)]`` at ``(x, cmd)``, evaluated
    through the plant's own snapshot on the scratch simulator ``sim``."""
    lay = sim.layout
    sim.x, sim.cmd = x.copy(), cmd.copy()
    snap = sim.snapshot()
    vs = [snap.bus_voltage[snap.bus(u.bus)] for u in sim.case.upfcs]
    d12 = [x[lay.delta][0] - x[lay.delta][1]] if lay.nm >= 2 else []
    out = np.concatenate([x[lay.w], d12, vs, x[lay.vdc]])
    return out


def linearise(case: Case | str | Simulator, cmd: np.ndarray | None = None,
              h_rel: float = H_REL) -> LinearSystem:
    """``A, B, C, D`` of docs/modes.md, Method at the initial state ``x0`` and command ``cmd``
    (default the floating ``cmd0``) by central differences of step ``h_rel*max(1,|x|)``.

    With a ``cmd`` other than ``cmd0`` (e.g. a non-zero ``m_SR``) ``x0`` is in general no
    equilibrium; the matrices are then the Jacobians at that frozen point, which is what
    the controllability observation of docs/modes.md, Method needs (the ``phi_SR`` column scales
    with ``m_SR``)."""
    sim = _scratch(case)
    lay = sim.layout
    x0 = sim.x0.copy()
    u0 = (sim.cmd0 if cmd is None else np.asarray(cmd, float)).copy()
    names = lay.names(sim.machine_names, sim.upfc_names)
    idx = np.flatnonzero(lay.dynamic)
    out_names = ([f"w[{m}]" for m in sim.machine_names]
                 + ([f"delta12[{sim.machine_names[0]}-{sim.machine_names[1]}]"] if lay.nm >= 2 else [])
                 + [f"v[{u.bus}]" for u in sim.case.upfcs] + [f"vdc[{u}]" for u in sim.upfc_names])
    nu, nx = len(sim.upfc_names), idx.size

    def field_and_outputs(z: np.ndarray) -> np.ndarray:
        x = x0.copy()
        x[idx] = z[:nx]
        u = z[nx:].reshape(u0.shape)
        return np.concatenate([sim.f(x, u)[idx], _outputs(sim, x, u)])

    jac = jacobian(field_and_outputs, np.concatenate([x0[idx], u0.ravel()]), h_rel)
    angles, speeds = rotor_positions(lay, idx)
    return LinearSystem(
        a=jac[:nx, :nx], b=jac[:nx, nx:], c=jac[nx:, :nx], d=jac[nx:, nx:],
        states=tuple(names[k] for k in idx),
        inputs=tuple(f"{ch}[{u}]" for u in sim.upfc_names for ch in K.CHANNELS),
        outputs=tuple(out_names), machines=tuple(sim.machine_names),
        angle_states=angles, speed_states=speeds,
        reference_free=not any(g.model == "infinite" for g in sim.case.generators),
        f0_hz=sim.case.f0_hz, case_name=sim.case.name,
        operating_point={"x0": x0, "cmd": u0},
    )


def jacobian(fun: Callable[[np.ndarray], np.ndarray], z0: np.ndarray, h_rel: float) -> np.ndarray:
    """``d fun / dz`` at ``z0`` by central differences, column ``k`` with the step
    ``h_k = h_rel * max(1, |z0_k|)`` (module docstring): the one differentiation of
    :func:`linearise` and of the closed-loop fields (:mod:`upfc_ros.control.hybrid_modes`)."""
    cols = []
    for k in range(z0.size):
        h = h_rel * max(1.0, abs(float(z0[k])))
        step = np.zeros(z0.size)
        step[k] = h
        cols.append((fun(z0 + step) - fun(z0 - step)) / (2.0 * h))
    return np.array(cols).T


def rotor_positions(lay: StateLayout, idx: np.ndarray) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """Positions of the rotor angles and speeds among the analysed states ``idx``
    (:attr:`LinearSystem.angle_states`, :attr:`LinearSystem.speed_states`)."""
    pos = {int(k): i for i, k in enumerate(idx)}
    return (tuple(pos[k] for k in range(lay.delta.start, lay.delta.stop)),
            tuple(pos[k] for k in range(lay.w.start, lay.w.stop)))


# --------------------------------------------------------------------------- modes

@dataclass(frozen=True)
class Mode:
    """One eigenvalue (``Im >= 0`` of a pair) with its damping and participation."""

    index: int  # column in ModeSet.right / .left
    eigenvalue: complex  # 1/s
    kind: str  # electromechanical | zero | other
    participation: np.ndarray  # per state, sums to 1

    @property
    def zeta(self) -> float:
        """Damping ratio ``-sigma/|lambda|`` (eq. 3.32); 1 for a stable real mode, NaN for
        a zero mode."""
        lam = self.eigenvalue
        return math.nan if self.kind == "zero" else float(-lam.real / abs(lam))

    @property
    def freq_hz(self) -> float:
        """Damped frequency ``omega_d / (2 pi)`` in Hz."""
        return float(abs(self.eigenvalue.imag) / (2 * math.pi))


@dataclass(frozen=True)
class ModeSet:
    """All modes of a :class:`LinearSystem`; ``right[:, i]``/``left[i, :]`` are the full
    right and left eigenvectors (``left @ right = I`` on the non-zero modes)."""

    system: LinearSystem
    eigenvalues: np.ndarray  # 1/s, all of them (the removed angle reference excluded)
    right: np.ndarray
    left: np.ndarray
    modes: tuple[Mode, ...]
    removed: str  # what was taken out exactly before the eigen-solve

    @property
    def electromechanical(self) -> tuple[Mode, ...]:
        return tuple(m for m in self.modes if m.kind == "electromechanical")

    def dominant_states(self, mode: Mode, count: int = 3) -> list[tuple[str, float]]:
        """The ``count`` states with the largest participation in ``mode``."""
        order = np.argsort(mode.participation)[::-1][:count]
        return [(self.system.states[k], float(mode.participation[k])) for k in order]

    def min_zeta(self, electromechanical_only: bool = True) -> float:
        """Smallest damping ratio over the EM modes (or over every non-zero mode)."""
        pool = self.electromechanical if electromechanical_only else [m for m in self.modes if m.kind != "zero"]
        return min((m.zeta for m in pool), default=math.nan)


def _reduction(sys: LinearSystem) -> tuple[np.ndarray, np.ndarray, int | None]:
    """``P`` (z = P x, relative angles) and ``E`` (x = E z with delta_ref = 0)."""
    n = sys.a.shape[0]
    if not (sys.reference_free and sys.angle_states):
        return np.eye(n), np.eye(n), None
    r = sys.angle_states[-1]
    p = np.delete(np.eye(n), r, axis=0)
    p[[sys.angle_states.index(k) for k in sys.angle_states[:-1]], r] = -1.0
    return p, np.delete(np.eye(n), r, axis=1), r


def analyse(sys: LinearSystem) -> ModeSet:
    """Eigenvalues, full right/left eigenvectors, normalised participation factors and
    mode classification of ``sys`` (module docstring; thesis eqs. 3.26-3.27)."""
    p, e, r = _reduction(sys)
    lam, vr = scipy.linalg.eig(p @ sys.a @ e)
    wr = np.linalg.inv(vr)
    v = (e @ vr).astype(complex)
    if r is not None:
        big = np.abs(lam) > ZERO_TOL
        v[r, big] = (sys.a[r] @ v[:, big]) / lam[big]
        v[sys.angle_states[:-1], :] += v[r, :]  # delta_i = (delta_i - delta_ref) + delta_ref
    w = wr @ p
    part = np.abs(v * w.T)
    part /= np.maximum(part.sum(axis=0, keepdims=True), 1e-300)
    mech = np.zeros(part.shape[0], bool)
    mech[list(sys.angle_states) + list(sys.speed_states)] = True
    modes = []
    for i in np.argsort(-lam.real):
        if lam[i].imag < -1e-12 * max(1.0, abs(lam[i])):
            continue
        f = abs(lam[i].imag) / (2 * math.pi)
        if abs(lam[i]) < ZERO_TOL:
            kind = "zero"
        elif EM_BAND_HZ[0] <= f <= EM_BAND_HZ[1] and part[mech, i].sum() >= EM_MIN_PARTICIPATION:
            kind = "electromechanical"
        else:
            kind = "other"
        modes.append(Mode(index=int(i), eigenvalue=complex(lam[i]), kind=kind, participation=part[:, i]))
    removed = (f"angle reference: angles relative to {sys.states[r]} (one zero eigenvalue removed)"
               if r is not None else "nothing (an infinite bus fixes the angle reference)")
    return ModeSet(system=sys, eigenvalues=lam, right=v, left=w, modes=tuple(modes), removed=removed)


def speed_mode_shape(ms: ModeSet, mode: Mode) -> np.ndarray:
    """Rotor-speed components of the right eigenvector of ``mode``, scaled so that the
    largest is ``1 + 0j`` (complex, one per machine): magnitude and phase of each speed."""
    s = ms.right[list(ms.system.speed_states), mode.index]
    return s / s[np.argmax(np.abs(s))]


def controllability(ms: ModeSet, modes: Sequence[Mode] | None = None) -> np.ndarray:
    """``|K_bki|`` of thesis eq. 3.30 for each mode (rows; default the EM modes) and
    each input of ``ms.system`` (columns): ``|w_i B_k| / |w_i,s|`` with ``s`` the speed of
    the machine participating most in mode ``i`` (1/s per pu of m, per rad of phi)."""
    sys = ms.system
    modes = ms.electromechanical if modes is None else modes
    sp = np.array(sys.speed_states)
    out = np.zeros((len(modes), sys.b.shape[1]))
    for row, m in enumerate(modes):
        s = sp[np.argmax(m.participation[sp])]
        w = ms.left[m.index]
        out[row] = np.abs(w @ sys.b) / abs(w[s])
    return out


# --------------------------------------------------------------------------- closed loop

@dataclass(frozen=True)
class ControllerBlock:
    """A linear controller on the plant's outputs and inputs.

    ``dxc = a xc + b yc``, ``uc = c xc + d yc`` with ``yc = select_y @ y`` (plant outputs)
    and the plant input ``u[drives[k]] += uc[k]``."""

    name: str
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    select_y: np.ndarray
    drives: tuple[int, ...]
    state_names: tuple[str, ...]


def closed_loop(sys: LinearSystem, blocks: Sequence[ControllerBlock]) -> LinearSystem:
    """The plant with ``blocks`` appended as states (controller states after the plant's).

    With ``u = u_ext + S uc``, ``uc = Cc xc + Dc L y`` and ``y = C x + D u`` the algebraic
    loop gives ``u = M (S Dc L C x + S Cc xc + u_ext)``, ``M = (I - S Dc L D)^-1``;
    the remaining inputs ``u_ext`` stay inputs of the result."""
    if not blocks:
        return sys
    n, m = sys.b.shape
    ac = scipy.linalg.block_diag(*[bl.a for bl in blocks])
    bc = scipy.linalg.block_diag(*[bl.b for bl in blocks])
    cc = scipy.linalg.block_diag(*[bl.c for bl in blocks])
    dc = scipy.linalg.block_diag(*[bl.d for bl in blocks])
    sel = np.vstack([bl.select_y for bl in blocks])
    drives = [k for bl in blocks for k in bl.drives]
    s = np.zeros((m, len(drives)))
    s[drives, np.arange(len(drives))] = 1.0
    mm = np.linalg.inv(np.eye(m) - s @ dc @ sel @ sys.d)
    kx, kc = mm @ s @ dc @ sel @ sys.c, mm @ s @ cc
    cy_x, cy_c = sys.c + sys.d @ kx, sys.d @ kc
    a = np.block([[sys.a + sys.b @ kx, sys.b @ kc], [bc @ sel @ cy_x, ac + bc @ sel @ cy_c]])
    b = np.vstack([sys.b @ mm, bc @ sel @ sys.d @ mm])
    return replace(sys, a=a, b=b, c=np.hstack([cy_x, cy_c]), d=sys.d @ mm,
                   states=sys.states + tuple(nm for bl in blocks for nm in bl.state_names))
