"""The in-process plant: state, command, events, RK4 stepping and snapshots.

``Simulator(case)`` solves the power flow, initialises every state (docs/model.md, Power flow and initialisation),
builds the reduced network and then advances with :meth:`Simulator.step` (one RK4
step of ``dt`` with the current command). Events apply at the start of the first step
whose time has reached theirs; a topology change rebuilds the reduced network. The
ROS plant node wraps exactly this class.
"""

from __future__ import annotations

import math
from typing import Callable, Iterable

import numpy as np

from . import kernel as K
from .case import Case, Upfc, load_case
from .events import Event, check_event
from .model import initial_state, machine_arrays, upfc_parameters
from .network import Fault, Topology, build_network
from .powerflow import solve_power_flow
from .snapshot import GridSnapshot

NEWTON_FAIL = 1e-8  # network residual above which a state counts as diverged


class CommandError(ValueError):
    """A UPFC command that must not reach the integrator."""


class Diverged(RuntimeError):
    """The state became non-finite or the network stopped solving."""

    def __init__(self, event: Event):
        self.event = event
        super().__init__(event.describe())


# A converter phase is an angle: any value is one of [-pi, pi] plus turns, but a phase
# beyond one turn either way is no controller's output (theirs wrap within (-pi, pi],
# crossing +-pi by a flip of 2 pi), so it is refused rather than wrapped: 1e300 rad has
# no meaningful remainder in float64.
PHASE_BOUND = 2.0 * math.pi  # rad


def command_value_error(u: Upfc, channel: str, value: float) -> str | None:
    """Why ``value`` may not be applied on ``channel`` of UPFC ``u`` (None if it may):
    the one range rule of a commanded value, used here and by the channel arbiter."""
    if not math.isfinite(value):
        return f"{u.name}.{channel} = {value} is not finite"
    if channel in ("m_sh", "m_sr") and not 0.0 <= value <= u.m_max:
        return f"{u.name}.{channel} = {value:.6g} outside [0, {u.m_max:g}]"
    if channel in ("phi_sh", "phi_sr") and not abs(value) <= PHASE_BOUND:
        return f"{u.name}.{channel} = {value:.6g} rad outside [-2 pi, 2 pi]"
    return None


def validate_command(case: Case, cmd: np.ndarray) -> None:
    """Raise :class:`CommandError` unless ``cmd`` (n_upfc x 4) is finite and in range."""
    if cmd.shape != (len(case.upfcs), 4):
        raise CommandError(f"command shape {cmd.shape} != ({len(case.upfcs)}, 4)")
    for j, u in enumerate(case.upfcs):
        for col, channel in enumerate(K.CHANNELS):
            reason = command_value_error(u, channel, float(cmd[j, col]))
            if reason:
                raise CommandError(reason)


class Simulator:
    """A case, its state and command, stepped by classical RK4 at ``dt``."""

    def __init__(self, case: Case | str, dt: float | None = None, events: Iterable[Event] = ()):
        self.case = load_case(case) if isinstance(case, str) else case
        self.dt = float(dt if dt is not None else self.case.dt)
        c = self.case
        self.power_flow = solve_power_flow(c)
        self.mp, self.mi, self.layout = machine_arrays(c)
        self.up = upfc_parameters(c)
        self.x0, self.cmd0 = initial_state(c, self.power_flow, self.mp, self.mi, self.layout)
        self.mp0 = self.mp.copy()
        self.x = self.x0.copy()
        self.cmd = self.cmd0.copy()
        self.machine_names = [g.name for g in c.generators if g.model != "infinite"]
        self.upfc_names = [u.name for u in c.upfcs]
        self.bus_names = [b.name for b in c.buses]
        idx = c.bus_index()
        load_s = [0j] * len(c.buses)
        for ld in c.loads:
            load_s[idx[ld.bus]] += ld.p + 1j * ld.q
        self.topology = Topology(load_s=tuple(load_s))
        self._ref_angle = math.nan  # infinite-bus angle, the out-of-step reference if present
        for g in c.generators:
            if g.model == "infinite":
                self._ref_angle = float(np.angle(self.power_flow.v[idx[g.bus]]))
        self.uguess = np.zeros(2 * len(c.upfcs))
        for j, u in enumerate(c.upfcs):
            vs = self.power_flow.v[idx[u.bus]]
            self.uguess[2 * j], self.uguess[2 * j + 1] = vs.real / abs(vs), vs.imag / abs(vs)
        self.step_index = 0
        self.pending: list[Event] = sorted(events, key=lambda e: e.time)
        self.log: list[Event] = []
        self._out_of_step = np.zeros(len(self.machine_names), np.bool_)
        self.listeners: list[Callable[[Event], None]] = []
        self._rebuild()

    # ------------------------------------------------------------------ basics
    @property
    def t(self) -> float:
        """Simulated time (s), ``step_index * dt`` exactly."""
        return self.step_index * self.dt

    def _rebuild(self) -> None:
        self.net = build_network(self.case, self.power_flow.v, self.topology)
        self.up[:, K.UP_YSE_RE] = self.net.upfc_yse.real
        self.up[:, K.UP_YSE_IM] = self.net.upfc_yse.imag
        # what the network solution keeps per topology (stator data never change)
        self.factor = K.network_factor(self.net.a0, self.net.c_fixed, self.net.machine_node, self.mp)

    def _network_args(self):
        """The arguments of the kernel's network solution after ``(x, cmd)``."""
        n = self.net
        return (*self.factor, n.machine_node, self.mp, self.mi, n.upfc_s, n.upfc_far, self.up)

    def _args(self):
        return (self.case.omega0, *self._network_args())

    def set_command(self, cmd: np.ndarray) -> None:
        """Apply a full command (n_upfc x 4); raises :class:`CommandError` if invalid."""
        cmd = np.asarray(cmd, float)
        validate_command(self.case, cmd)
        self.cmd[:] = cmd

    def derivatives(self) -> np.ndarray:
        """``dx/dt`` at the current state and command."""
        return self.f(self.x, self.cmd)

    def f(self, x: np.ndarray, cmd: np.ndarray, u0: np.ndarray | None = None) -> np.ndarray:
        """``dx/dt = f(x, cmd)`` of the model in the current topology (no side effects);
        what the linearisation and model-based controllers evaluate. The network is
        solved from no history (``x`` may be far from the plant's state), or from the
        converter phases ``u0`` (see :meth:`phase_guess`); raises :class:`Diverged` if it
        does not solve."""
        u = np.zeros_like(self.uguess) if u0 is None else u0.copy()
        dx, resid = K.derivatives(x, cmd, *self._args(), u)
        if resid > NEWTON_FAIL:
            raise Diverged(Event(kind="diverged", time=self.t, detail=f"network residual {resid:.3g} at the given state"))
        return dx

    def electrical_power(self, x: np.ndarray, cmd: np.ndarray, u0: np.ndarray | None = None) -> np.ndarray:
        """Machine electrical powers ``Pe`` (pu) at ``(x, cmd)`` in the current topology
        (network started as in :meth:`f`)."""
        u = np.zeros_like(self.uguess) if u0 is None else u0.copy()
        _, _, mach, _, resid = K.outputs(x, cmd, *self._network_args(), u)
        if resid > NEWTON_FAIL:
            raise Diverged(Event(kind="diverged", time=self.t, detail=f"network residual {resid:.3g} at the given state"))
        return mach[:, 0].copy()

    def phase_guess(self, snap: GridSnapshot) -> np.ndarray:
        """Converter reference phasors ``u = V_s/|V_s|`` from the measured sending-bus
        angles: the best start of the network iteration at a measured state (from far
        away the iteration can reach another root of the network equations)."""
        u = np.empty(2 * len(self.case.upfcs))
        for j, dev in enumerate(self.case.upfcs):
            th = float(snap.bus_angle[snap.bus(dev.bus)])
            u[2 * j], u[2 * j + 1] = math.cos(th), math.sin(th)
        return u

    def state_from_snapshot(self, snap: GridSnapshot) -> tuple[np.ndarray, np.ndarray]:
        """The model state and command a snapshot describes; adopts its open branches
        and mechanical powers (what a model-based controller can know from SCADA)."""
        if set(snap.open_branches) != set(self.topology.open_branches):
            self.topology = self.topology.changed(open_branches=frozenset(snap.open_branches))
            self._rebuild()
        self.mp[:, K.MP_PM] = snap.pm
        lay = self.layout
        x = self.x0.copy()  # states a snapshot does not carry (extra flux and control states) at x0
        x[lay.delta], x[lay.w], x[lay.eq] = snap.delta, snap.omega - 1.0, snap.eq_prime
        # the EXDC2 state is V_p = Efd / omega (docs/model.md eq. X7)
        x[lay.efd] = np.where(self.mi[:, K.MI_EXC] == K.EXC_EXDC2, snap.efd / snap.omega, snap.efd)
        x[lay.vdc] = snap.vdc
        return x, snap.command

    # ------------------------------------------------------------------ events
    def schedule(self, event: Event) -> None:
        """Queue an event for its time (one in the past applies at the next step);
        :class:`~upfc_ros.config.ConfigError` if it breaks the event contract."""
        check_event(event, self.case, f"event {event.kind}", "event")
        self.pending.append(event)
        self.pending.sort(key=lambda e: e.time)

    def apply_due_events(self) -> None:
        """Execute every pending event whose time has come."""
        t_now = self.t + 1e-9 * self.dt
        while self.pending and self.pending[0].time <= t_now:
            self.apply_event(self.pending.pop(0))

    def apply_event(self, ev: Event) -> None:
        """Execute ``ev`` now (its logged time is the current sim time)."""
        ev = ev.at(self.t)
        topo = self.topology
        check_event(ev, self.case, f"event {ev.kind}", "event", open_branches=topo.open_branches)
        k = ev.kind
        if k == "fault":
            f = Fault(bus=ev.bus, line=ev.line, fraction=ev.fraction, z=complex(ev.fault_r, ev.fault_x))
            self.topology = topo.changed(faults=topo.faults + (f,))
        elif k == "clear":
            hit = [f for f in topo.faults
                   if (ev.bus is None and ev.line is None) or f.bus == ev.bus
                   or (ev.line is not None and f.line == ev.line)]
            if not hit:
                raise ValueError(f"event clear: no active fault at {ev.target or 'any location'}")
            opened = set(topo.open_branches)
            if ev.open_line:
                opened |= {f.line for f in hit if f.line is not None}
                if ev.line is not None:
                    opened.add(ev.line)
            self.topology = topo.changed(
                faults=tuple(f for f in topo.faults if f not in hit), open_branches=frozenset(opened))
        elif k == "open_line":
            self.topology = topo.changed(open_branches=topo.open_branches | {ev.line})
        elif k == "close_line":
            self.topology = topo.changed(open_branches=topo.open_branches - {ev.line})
        elif k in ("load_step", "load_shed"):
            b = self.bus_names.index(ev.bus)
            s = list(topo.load_s)
            if k == "load_shed":
                s[b] = 0j
            elif ev.scale is not None:
                s[b] = s[b] * ev.scale
            else:
                s[b] = complex(ev.p if ev.p is not None else s[b].real,
                               ev.q if ev.q is not None else s[b].imag)
            self.topology = topo.changed(load_s=tuple(s))
        elif k in ("pm_step", "vref_step"):
            i = self.machine_names.index(ev.machine)
            col = K.MP_PM if k == "pm_step" else K.MP_VREF
            if k == "vref_step" and self.mp[i, K.MP_EXC] < 0.5:
                raise ValueError(f"event vref_step: machine {ev.machine} has no exciter")
            self.mp[i, col] = ev.value if ev.value is not None else self.mp[i, col] * ev.scale
        else:
            raise ValueError(f"unknown event kind {k!r}")
        if self.topology is not topo:
            self._rebuild()
        self._record(ev)

    def _record(self, ev: Event) -> None:
        self.log.append(ev)
        for cb in self.listeners:
            cb(ev)

    # ------------------------------------------------------------------ stepping
    def load_kernels(self) -> None:
        """Call the compiled kernels of stepping and of model evaluation once, on copies
        (no state changes): numba reads a kernel's machine code from its cache at the
        first call, 0.25-0.4 s of CPU measured in a node, which a process on the 1 ms path
        (the plant, a model-based controller) pays here rather than in a running graph."""
        K.rk4_run(self.x.copy(), self.cmd.copy(), self.dt, 1, *self._args(), self.uguess.copy(), self._ref_angle,
                  self._out_of_step.copy())
        K.out_of_step(self.x, self.mp, len(self.machine_names), self._ref_angle, self._out_of_step.copy())
        self.f(self.x, self.cmd)
        self.electrical_power(self.x, self.cmd)

    def step(self, n: int = 1) -> None:
        """Advance ``n`` steps with the current command, executing due events."""
        for _ in range(n):
            if self.pending:
                self.apply_due_events()
            xn, _, resid, stopped = K.rk4_run(self.x, self.cmd, self.dt, 1, *self._args(), self.uguess,
                                              self._ref_angle, self._out_of_step)
            self._accept(xn, resid, stopped)

    def advance_frozen(self, n: int) -> None:
        """``n`` steps with the command frozen, in compiled batches between events."""
        end = self.step_index + n
        while self.step_index < end:
            self.apply_due_events()
            todo = end - self.step_index
            if self.pending:
                todo = min(todo, max(1, math.ceil((self.pending[0].time - self.t) / self.dt - 1e-9)))
            xn, done, worst, stopped = K.rk4_run(self.x, self.cmd, self.dt, todo, *self._args(), self.uguess,
                                                  self._ref_angle, self._out_of_step)
            self.step_index += done - 1
            self._accept(xn, worst, stopped)

    def _accept(self, xn: np.ndarray, resid: float, stopped: bool) -> None:
        """Take the state ``rk4_run`` ended at; when it ``stopped`` early, report why."""
        if stopped and (resid > NEWTON_FAIL or not np.all(np.isfinite(xn))):
            ev = Event(kind="diverged", time=self.t + self.dt,
                       detail=f"non-finite state or network residual {resid:.3g}")
            self._record(ev)
            raise Diverged(ev)
        self.x = xn
        self.step_index += 1
        if stopped:
            self._check_synchronism()

    def _check_synchronism(self) -> None:
        while True:
            i = K.out_of_step(self.x, self.mp, len(self.machine_names), self._ref_angle, self._out_of_step)
            if i < 0:
                return
            self._out_of_step[i] = True
            d = self.x[self.layout.delta]
            m = self.mp[:, K.MP_M]
            ref = self._ref_angle if not math.isnan(self._ref_angle) else float(np.dot(m, d) / m.sum())
            self._record(Event(kind="out_of_step", time=self.t, machine=self.machine_names[i],
                               detail=f"angle {math.degrees(d[i] - ref):.1f} deg from the reference"))

    # ------------------------------------------------------------------ outputs
    def snapshot(self) -> GridSnapshot:
        """The measurable quantities at the current step (``/grid/state``)."""
        n = self.net
        v, u, mach, dev, _ = K.outputs(self.x, self.cmd, *self._network_args(), self.uguess.copy())
        vk = v[0::2] + 1j * v[1::2]
        vb = (n.recover @ vk + n.recover0)[: len(self.bus_names)]
        lay = self.layout
        return GridSnapshot(
            step=self.step_index, t=self.t, topology_version=self.topology.version,
            case_name=self.case.name, bus_names=self.bus_names, bus_voltage=np.abs(vb),
            bus_angle=np.angle(vb), machine_names=self.machine_names,
            delta=self.x[lay.delta].copy(), omega=1.0 + self.x[lay.w], pe=mach[:, 0].copy(),
            pm=mach[:, 4].copy(), eq_prime=self.x[lay.eq].copy(),
            efd=mach[:, 5].copy(), vt=mach[:, 1].copy(), upfc_names=self.upfc_names,
            vdc=self.x[lay.vdc].copy(), m_sh=self.cmd[:, K.M_SH].copy(),
            phi_sh=self.cmd[:, K.PHI_SH].copy(), m_sr=self.cmd[:, K.M_SR].copy(),
            phi_sr=self.cmd[:, K.PHI_SR].copy(), p_sh=dev[:, 0].copy(), p_sr=dev[:, 1].copy(),
            q_sh=dev[:, 2].copy(), p_line=dev[:, 3].copy(), q_line=dev[:, 4].copy(),
            active_faults=[f.label for f in self.topology.faults],
            open_branches=sorted(self.topology.open_branches),
        )

    def full_voltages(self) -> np.ndarray:
        """Complex voltage of every node of the full network (buses first)."""
        n = self.net
        v, _, _, _, _ = K.outputs(self.x, self.cmd, *self._network_args(), self.uguess.copy())
        return n.recover @ (v[0::2] + 1j * v[1::2]) + n.recover0

    def branch_flow(self, name: str) -> complex:
        """Complex power entering branch ``name`` at its from-bus (pu); 0 when open.

        For the UPFC's line this includes the series converter's source."""
        segs = self.net.branch_nodes.get(name)
        if not segs:
            return 0j
        vf = self.full_voltages()
        i, j, z, b, tap = segs[0]
        vi, vj = vf[i], vf[j]
        src = 0j
        for k, u in enumerate(self.case.upfcs):
            if u.line == name:
                vs = vf[i]
                kp = u.k_pwm * self.cmd[k, K.M_SR] * self.x[self.layout.vdc][k]
                src = kp * np.exp(1j * (np.angle(vs) - self.cmd[k, K.PHI_SR]))
        cur = (vi / tap + src - vj) / z / tap + 0.5j * b * vi
        return complex(vi * np.conj(cur))
