"""Small-signal modes of the hybrid scheme (thesis Sec. 6.3A): the plant closed by the
AC/DC PI regulator and the backstepping damper, linearised numerically.

The backstepping law (docs/controllers.md, Backstepping damper, thesis 5.9-5.19) is a
static nonlinear feedback of the measured state plus the damper's integrated input ``u``
(dynamic extension, ``du/dt = r3``), so :func:`upfc_ros.grid.linear.closed_loop` (linear
blocks on the plant's outputs) cannot append it. Instead the closed-loop vector field

    X = [x (the plant's dynamic states), z (the regulator's two integrals), u],
    dX/dt = [f(x, cmd), e, r3],   cmd = [u0 + C_P e + C_I z (m_SH, phi_SH), u (signed m_SR)]

is evaluated with the controllers' own code (``AcDcRegulator.error`` and its gains, the
damper's ``update`` for ``r3``) and differentiated by central differences about the
operating point of the scenario's case. The proportional path ``C_P e`` is algebraic in
``m_SH`` (``|V_s|`` depends on it directly): it is solved by fixed-point iteration (the
loop gain is ``C_P dV/dm_SH``, 0.16 with the ``default`` preset). The continuous field
leaves out the 1 ms sampling of the controllers.

The estimator is held at its estimate: ``psi2_hat`` enters ``r3`` multiplied by ``x2``
or ``dx2/dt`` and moves at a rate quadratic in ``x2`` (thesis 4.24), so at the
equilibrium (``x2 = 0``) its row and column of the Jacobian vanish (a decoupled zero
mode). Regulator limits are not modelled (the operating point must lie inside them).

Step (``H_REL``): the damper differentiates its model itself (``h_u = h_t = 1e-6``), so
``r3`` carries about 1e-8 of relative noise and the outer step must stay well above it.
Measured on ``two_machine_hybrid`` (thesis constants), the slowest eigenvalue is
-0.162776 1/s at ``h = 1e-3``, -0.163035 at 3e-4, -0.163056 at 1e-4, -0.163059 at 3e-5
and -0.163131 at 1e-5 (noise): 1e-4 is converged to about 3e-6 1/s
(``test_thesis_two_machine.py`` asserts the 1e-4/3e-5 agreement).
"""

from __future__ import annotations

import numpy as np

from .backstepping import BackstepperDamper
from .registry import build_entries
from .regulator import AcDcRegulator
from ..grid import kernel as K
from ..grid.linear import EM_MIN_PARTICIPATION, LinearSystem, Mode, ModeSet, jacobian, rotor_positions
from ..grid.simulator import Simulator
from ..scenario import Scenario

H_REL = 1e-4  # relative central-difference step (module docstring)
FIXED_POINT_TOL = 1e-15  # pu/rad: the regulator's algebraic loop is iterated to this change
FIXED_POINT_MAX = 60


def hybrid_linearise(sc: Scenario, h_rel: float = H_REL) -> LinearSystem:
    """The Jacobian of the closed-loop field of ``sc`` (an ``ac_dc_regulator`` and a
    ``backstepping_damper`` on ``m_SR``; an estimator is held, module docstring) at the
    case's operating point, with the damper acting, as a :class:`LinearSystem` without
    inputs or outputs (for :func:`upfc_ros.grid.linear.analyse`)."""
    ctrls = [e.controller for e in build_entries(sc)]
    reg = next(c for c in ctrls if isinstance(c, AcDcRegulator))
    dmp = next(c for c in ctrls if isinstance(c, BackstepperDamper))
    if dmp.input != "m_sr":
        raise ValueError(f"hybrid_linearise needs the damper on m_sr (got {dmp.input!r})")
    sim = Simulator(sc.case)
    snap0 = sim.snapshot()
    reg.reset(sim.cmd.copy(), snap0)
    dmp.reset(sim.cmd.copy(), snap0)
    lay = sim.layout
    idx = np.flatnonzero(lay.dynamic)
    x0, c0, j = sim.x0.copy(), sim.cmd0.copy(), dmp.j
    ch = [K.M_SH, K.PHI_SH]
    if np.any(c0[j, ch] < reg.lo) or np.any(c0[j, ch] > reg.hi):
        raise ValueError(f"the operating point's shunt command {c0[j, ch]} lies outside the regulator's limits")

    def field(xx: np.ndarray) -> np.ndarray:
        x = x0.copy()
        x[idx] = xx[:idx.size]
        z, u = xx[idx.size:idx.size + 2], float(xx[-1])
        cmd = dmp.command_with(c0, u)
        for _ in range(FIXED_POINT_MAX):
            sim.x, sim.cmd = x.copy(), cmd.copy()
            snap = sim.snapshot()
            e = reg.error(snap)
            new = reg.u0 + reg.cp @ e + reg.ci @ z
            change = float(np.max(np.abs(new - cmd[j, ch])))
            cmd[j, ch] = new
            if change < FIXED_POINT_TOL:
                break
        sim.x, sim.cmd = x.copy(), cmd.copy()
        snap = sim.snapshot()
        e = reg.error(snap)
        dmp.u = u
        dmp.update(0.0, snap)
        return np.concatenate([sim.f(x, cmd)[idx], e, [dmp.last["r3"]]])

    xe = np.concatenate([x0[idx], np.zeros(2), [dmp.u]])
    a = jacobian(field, xe, h_rel)
    names = lay.names(sim.machine_names, sim.upfc_names)
    states = tuple(names[k] for k in idx) + (f"{reg.name}.int_ev", f"{reg.name}.int_edc", f"{dmp.name}.u")
    angles, speeds = rotor_positions(lay, idx)
    n = xe.size
    return LinearSystem(
        a=a, b=np.zeros((n, 0)), c=np.zeros((0, n)), d=np.zeros((0, 0)), states=states, inputs=(), outputs=(),
        machines=tuple(sim.machine_names), angle_states=angles, speed_states=speeds,
        reference_free=not any(g.model == "infinite" for g in sc.case.generators),
        f0_hz=sc.case.f0_hz, case_name=sc.case.name, operating_point={"x0": x0, "cmd": c0})


def rotor_modes(ms: ModeSet) -> tuple[Mode, ...]:
    """The non-zero modes of ``ms`` whose participation lies at least
    ``EM_MIN_PARTICIPATION`` in the rotor angles and speeds, slowest first: the
    electromechanical modes whatever their frequency (the backstepping law can leave
    them real, outside the 0.1-2.5 Hz band of the open-loop definition)."""
    sys = ms.system
    mech = list(sys.angle_states) + list(sys.speed_states)
    return tuple(m for m in ms.modes if m.kind != "zero" and m.participation[mech].sum() >= EM_MIN_PARTICIPATION)
