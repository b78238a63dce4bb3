"""The controller node (:class:`ControllerNode`): one controller of :mod:`upfc_ros.control`
on DDS, behind the executables ``ac_dc_regulator``, ``lead_lag_damper``,
``backstepping_damper`` and ``parameter_estimator`` (:mod:`upfc_ros.nodes.controller_node`).

It wraps the same controller class the in-process runs use, built by
:func:`upfc_ros.control.registry.make_controller` from a scenario entry
(``--scenario S --controller NAME``) or from options (``--case``, ``--preset``, ...).
It subscribes ``/grid/state`` and answers the states at its sample instants with one
``UpfcCommand`` each, answering that step with the controller's channel values and
declaring the next step it will answer (``next_step``,
:meth:`~upfc_ros.control.schedule.Window.next_step`): a lockstep plant waits for it only
then, so a controller sampled every 10 ms costs one exchange in ten. A state at a step
it declared but where it does not run (the first state, a start rounded down) is
answered with an empty command and a new ``next_step``. When it is active and due is
decided by :class:`~upfc_ros.control.schedule.Window` from the state's step and sim
time, as in-process: it starts bumplessly at ``start_time`` by ``reset`` from the
applied command in the state, stops answering with values after ``stop_time``.
A state from another plant run (``run_id`` changed, the step or the topology version
going backwards: the plant restarted under it) makes it start over the same way, from
the new run's applied command (no bump from its old internal state).

Estimates travel on ``/upfc/estimate``; references on ``/upfc/reference``. A damper
applies the estimate that answered a state just before it processes the next one (the
order of :mod:`upfc_ros.control.loop`); with ``--wait-estimate``, before a state at
which it runs, it waits for the estimate answering the step before (up to ``ESTIMATE_WAIT``), and holds its first state until it has heard the
estimator at all (up to ``FIRST_ESTIMATE_WAIT``; exact lockstep equivalence). A
re-published state (the lockstep plant repeats state 0 until every controller has
answered) is answered again with the same messages: what went out before a reader
matched is lost.

A user's class (``upfc_ros.api.run_node``, scenario type ``python:pkg.module:Class``)
runs in the same node, its constructor's parameters declared as ROS parameters
(``--ros-args -p gain:=-5.0``; defaults: the scenario entry's ``params``). Every update
is checked against the contract (:func:`upfc_ros.control.user.check_update`): one that
raises, sets a channel the controller did not declare or a non-finite value is logged in
one line (then at most once a second, with a count) and replaced by NaN on the
controller's channels, a command the plant rejects by its own rule (non-finite), so that
its rejection count, diagnostics, hold and fail-safe apply unchanged
(docs/your_controller.md).
"""

from __future__ import annotations

import argparse
import math
import os
import time
import traceback
from dataclasses import replace

from rclpy.node import Node
from upfc_ros_msgs.msg import GridState, ParameterEstimate, RegulatorReference, UpfcCommand

from upfc_ros import convert
from upfc_ros import topics as T
from upfc_ros.control import user
from upfc_ros.control.base import Estimate
from upfc_ros.control.registry import make_controller
from upfc_ros.control.schedule import Window
from upfc_ros.nodes import controller_node
from upfc_ros.nodes._common import ParameterError, ThrottledLog, declare_options, guarded, rt_priority

SLOW_UPDATE = 0.05  # s: an update slower than this is logged (it stalls a lockstep graph)
# With --wait-estimate: how long a state waits for the estimate answering the previous
# one (an estimator that died), and how long the first state waits for the estimator to
# be heard at all. The first is longer than DDS's late matches: a reader here matched a
# writer up to 2 s after the writer had matched it, and a 0.5 s first wait once let the
# damper run on psi2_hat = 0 through ROS (a CI run 5e-5 rad off the in-process run).
ESTIMATE_WAIT, FIRST_ESTIMATE_WAIT = 0.5, 5.0  # s of wall time


def node_name(o: argparse.Namespace) -> str:
    """The ROS node name: the controller's name (its scenario entry's, with ``--scenario``)."""
    return ((o.controller or o.name) if o.scenario else o.name).replace("-", "_")


class ControllerNode(Node):
    """Thin wrapper: messages in, the controller's update, messages out."""

    def __init__(self, kind: str, options: argparse.Namespace, prog: str = "") -> None:
        super().__init__(node_name(options))
        o = declare_options(self, controller_node.options(kind, prog), options)
        self.kind = kind
        self.case, self.spec = controller_node.spec_of(kind, o)
        # a user's class is built from its ROS parameters (user.ros_parameters)
        self.ctrl = (self._user_controller(o.scenario) if user.is_user_type(kind)
                     else make_controller(self.spec, self.case, o.scenario))
        self.bad_updates = ThrottledLog(self.get_logger())
        self.window = Window(self.spec.start, self.spec.stop, self.ctrl.sample_period)
        self.wait_estimate = bool(o.wait_estimate)
        self.last_step = -1
        self.run: tuple[str, int, int] | None = None  # (run id, step, topology version) of the last state
        self.early_estimates: list[tuple[int, Estimate]] = []
        self.last_estimate_step = -1
        self.heard_estimator = False  # an estimate from another node came (or waiting was given up)
        self.last_answer: list[tuple] = []  # (publisher, message) that answered last_step
        self.promised = 0  # the step this node declared it answers next (the plant may wait for it)
        self.cmd_msg = convert.CommandMessage(self.spec.name)  # reused for every answer
        self.states_in = self.answers = 0
        self.cpu = (math.nan, math.nan)  # CPU s of this (the main) thread at the first and the last state
        self.pending = []  # states waiting for the previous step's estimate
        self.pending_since = 0.0
        self.cmd_pub = self.create_publisher(UpfcCommand, T.COMMAND.name, T.COMMAND.qos())
        self.est_pub = self.create_publisher(ParameterEstimate, T.ESTIMATE.name, T.ESTIMATE.qos())
        # Only the newest state matters: in real time a controller that falls behind
        # acts on the freshest measurement instead of working through a backlog; in
        # lockstep the plant publishes the next state only after every answer (and
        # needs every one delivered: reliable). Best effort in real time halved the
        # DDS wake-ups per state (no acknowledgements) and cut the command latency's
        # p99 (docs/graph.md, "Measured").
        reliability = str(o.state_reliability)
        if reliability not in ("reliable", "best_effort"):
            raise ParameterError(f"parameter state_reliability must be reliable or best_effort, not {reliability!r}")
        self.create_subscription(GridState, T.STATE.name, self.on_state,
                                 T.STATE.qos(reader=True, best_effort=reliability == "best_effort"))
        self.rt_priority = rt_priority(o.rt_priority)  # spin_node applies it
        self.create_subscription(ParameterEstimate, T.ESTIMATE.name, self.on_estimate, T.ESTIMATE.qos(reader=True))
        self.create_subscription(RegulatorReference, T.REFERENCE.name, self.on_reference, T.REFERENCE.qos(reader=True))
        self.create_timer(0.05, self.on_watchdog)
        self.get_logger().info(
            f"{self.kind} {self.spec.name!r} up on case {self.case.name}: channels "
            f"{[f'{d}.{c}' for d, c in self.ctrl.channels] or 'none'}, period "
            f"{self.ctrl.sample_period * 1e3:g} ms, start at {self.spec.start:g} s")

    @guarded
    def on_estimate(self, msg) -> None:
        if msg.source == self.spec.name:
            return
        self.heard_estimator = True
        step = int(msg.answers_step)
        if step <= self.last_estimate_step or any(s == step for s, _ in self.early_estimates):
            self._drain()
            return  # sent again for a re-published state: already taken
        est = Estimate(machine=msg.machine, psi2_hat=msg.psi2_hat, damping_d=msg.damping_d,
                       excitation=msg.excitation, psi3_hat=msg.psi3_hat)
        if step <= self.last_step:
            self.ctrl.on_estimate(est)  # it answers a step already processed: for the next
            self.last_estimate_step = max(self.last_estimate_step, step)
        else:
            self.early_estimates.append((step, est))
        self._drain()

    @guarded
    def on_reference(self, msg) -> None:
        if msg.device and self.ctrl.channels and msg.device not in {d for d, _ in self.ctrl.channels}:
            return
        refs = {k: v for k, v in (("v_bus_ref", msg.v_bus_ref), ("vdc_ref", msg.vdc_ref)) if math.isfinite(v)}
        if refs:
            self.ctrl.set_reference(**refs)

    def _new_run(self, msg) -> str:
        """Why ``msg`` comes from another plant run than the last state (a new
        ``run_id``, a step going backwards, the topology version going backwards), or ""."""
        run = (msg.run_id, int(msg.step), int(msg.topology_version))
        last, self.run = self.run, run
        if last is None:
            return ""
        if run[0] != last[0]:
            return f"run id {last[0] or '-'} -> {run[0] or '-'}"
        if run[1] < last[1] and run[1] != 0:  # step 0 is re-published by a lockstep plant
            return f"step {last[1]} -> {run[1]}"
        if run[2] < last[2]:
            return f"topology version {last[2]} -> {run[2]}"
        return ""

    def _restart(self, why: str) -> None:
        """Start over for a new plant run: a fresh window (so the controller activates,
        and resets bumplessly from the new run's applied command, by the new run's
        clock) and no state or estimate of the old run."""
        self.get_logger().warning(f"new plant run ({why}): starting over from its applied command")
        self.window = Window(self.spec.start, self.spec.stop, self.ctrl.sample_period)
        self.last_step = self.last_estimate_step = -1
        self.promised = 0
        self.early_estimates, self.pending, self.last_answer = [], [], []

    @guarded
    def on_state(self, msg) -> None:
        self.states_in += 1
        now = time.thread_time()
        self.cpu = (now if self.states_in == 1 else self.cpu[0], now)
        why = self._new_run(msg)
        if why:
            self._restart(why)
        if int(msg.step) <= self.last_step and not self.pending:
            # A re-published state (the lockstep plant repeats state 0 until every
            # controller has answered): answer it again with the same messages, which
            # may have gone out before a reader matched (DDS drops those samples).
            if int(msg.step) == self.last_step:
                for pub, sent in self.last_answer:
                    pub.publish(sent)
            return
        if self.last_step < 0 and self.pending:
            self.pending[0] = msg  # the first state waits for the estimator: only the newest waits
        else:
            self.pending.append(msg)
            if len(self.pending) == 1:
                self.pending_since = time.monotonic()
        self._drain()

    @guarded
    def on_watchdog(self) -> None:
        first = self.last_step < 0
        wait = FIRST_ESTIMATE_WAIT if first else ESTIMATE_WAIT
        if self.pending and time.monotonic() - self.pending_since > wait:
            what = "no estimator heard" if first else "estimate for the previous state missing"
            self.get_logger().warning(f"{what} after {wait:g} s; going on")
            self.last_estimate_step = self.last_step if first else int(self.pending[0].step) - 1
            self.heard_estimator = True
            self._drain()

    def _drain(self) -> None:
        while self.pending:
            msg = self.pending[0]
            k = int(msg.step)
            for item in sorted((e for e in self.early_estimates if e[0] < k), key=lambda e: e[0]):
                self.ctrl.on_estimate(item[1])
                self.last_estimate_step = max(self.last_estimate_step, item[0])
            self.early_estimates = [e for e in self.early_estimates if e[0] >= k]
            if self.wait_estimate and (not self.heard_estimator if self.last_step < 0
                                       else 0 <= self.last_estimate_step < k - 1
                                       and self.window.would_run(k, float(msg.sim_time), self._dt(msg))):
                # it runs at k and the estimate answering k - 1 is still on its way; the
                # first state waits until the estimator is heard at all, so that a
                # subscription matched late cannot lose the first estimates (a
                # damper then ran on psi2_hat = 0 through ROS and not in-process)
                return
            self.pending.pop(0)
            self.pending_since = time.monotonic()
            if k > self.last_step:
                self._answer(msg, k)

    def _dt(self, msg) -> float:
        """The plant's step (s), from the state's sim time and step."""
        k = int(msg.step)
        return float(msg.sim_time) / k if k else self.case.dt

    def _answer(self, msg, k: int) -> None:
        """Run the controller on the state of step ``k`` if it is due, and answer when it
        ran or the plant waits for it (``k`` at or past the step it declared)."""
        self.last_step = k
        t, dt = float(msg.sim_time), self._dt(msg)
        starts, due = self.window.advance(k, t, dt)
        self.last_answer = []
        if not due and k < self.promised:
            return  # not a sample instant, and the plant does not wait for this node at k
        snap = convert.msg_to_snapshot(msg)
        update = {}
        if starts:
            self.ctrl.reset(snap.command, snap)
        if due:
            t0, c0 = time.monotonic(), time.thread_time()
            update = self._checked_update(k, t, snap)
            took = time.monotonic() - t0
            if took > SLOW_UPDATE:  # CPU time far below wall time: the process was starved
                self.get_logger().warning(f"update of step {k} took {took * 1e3:.0f} ms "
                                          f"({(time.thread_time() - c0) * 1e3:.0f} ms of CPU time)")
            est = self.ctrl.estimate()
            if est is not None:
                pe = ParameterEstimate(answers_step=k, machine=est.machine, psi2_hat=est.psi2_hat,
                                       damping_d=est.damping_d, excitation=est.excitation, psi3_hat=est.psi3_hat,
                                       source=self.spec.name)
                pe.stamp = convert.stamp(t)
                self.last_answer.append((self.est_pub, pe))
        self.promised = self.window.next_step(k, dt)
        self.last_answer.append((self.cmd_pub, self.cmd_msg.fill(update, k, t, self.promised)))
        self.answers += 1
        for pub, sent in self.last_answer:
            pub.publish(sent)

    def destroy_node(self) -> None:
        """Log the states taken and answered, and the main thread's CPU time per state
        (from the first state to the last: the executor's wake-ups, the messages and the
        controller's updates; docs/graph.md, "Measured")."""
        if self.states_in > 1:
            self.get_logger().info(f"{self.states_in} states in, {self.answers} answered, main thread "
                                   f"{(self.cpu[1] - self.cpu[0]) / (self.states_in - 1) * 1e3:.3f} ms "
                                   "of CPU per state")
        super().destroy_node()

    def _user_controller(self, scenario: str):
        """A user's class built from its ROS parameters (:func:`controller_node.user_options`)."""
        source = scenario or "command line"
        params = controller_node.user_options(self.kind, self.spec, source)
        values = declare_options(self, params, argparse.Namespace(**{o.param: o.spec["default"] for o in params}))
        return make_controller(replace(self.spec, params={**self.spec.params, **vars(values)}), self.case, source)

    def _checked_update(self, k: int, t: float, snap) -> dict:
        """The controller's update, or NaN on its channels (rejected by the plant) when
        it raises or breaks the contract; the cause is logged in one line."""
        try:
            update = self.ctrl.update(t, snap)
            why = user.check_update(update, self.ctrl.channels)
        except Exception as exc:  # noqa: BLE001 - a user's bug must not stop the node
            frame = traceback.extract_tb(exc.__traceback__)[-1]
            why = (f"update raised {type(exc).__name__}: {exc} "
                   f"({os.path.basename(frame.filename)}:{frame.lineno})")
        if not why:
            return update
        self.bad_updates.warn(why.split(":")[0], f"{self.spec.name}: step {k} (t = {t:.3f} s): {why}; "
                              "sent NaN on its channels instead", "bad updates")
        return {ch: math.nan for ch in self.ctrl.channels}
