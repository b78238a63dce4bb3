"""The plant node (``ros2 run upfc_ros plant``): the grid core on DDS.

It owns a :class:`~upfc_ros.grid.simulator.Simulator` and a
:class:`~upfc_ros.control.schedule.ChannelArbiter`, steps at ``dt`` and talks to the
graph:

=========================  ===============================  =================================
topic / service            type                             what
=========================  ===============================  =================================
``/clock``                 rosgraph_msgs/Clock              simulated time, with each state (if subscribed)
``/grid/state``            upfc_ros_msgs/GridState          snapshot every ``decimation`` steps
``/grid/_state_preview``   upfc_ros_msgs/GridState          the same, decimated in wall time (live view)
``/upfc/command``          upfc_ros_msgs/UpfcCommand        controllers' channel values (in)
``/grid/events``           upfc_ros_msgs/GridEvent          events to execute (in)
``/grid/apply_event``      upfc_ros_msgs/srv/ApplyEvent     the same, with an answer
``/upfc/switch``           upfc_ros_msgs/srv/SwitchSource   activate/deactivate a command source
``/grid/reset``            upfc_ros_msgs/srv/ResetRun       start a diverged run over
``/grid/executed_events``  upfc_ros_msgs/GridEvent          every executed or reported event
``/grid/diagnostics``      upfc_ros_msgs/PlantDiagnostics   about 1 Hz: RTF, overruns, owners...
=========================  ===============================  =================================

Commands are admitted by the command policy of
:class:`~upfc_ros.control.schedule.ChannelArbiter` (``command_sources``, ``takeover``):
in both modes each source is bound to the DDS publisher GUID of its first accepted
command (``MessageInfo.publisher_gid``). The stepping loop takes the commands itself
(:meth:`Plant._take_commands`, ``take_message`` with the ``MessageInfo``), outside the
executor: at the start of each step in real time, while it waits for the answers in
lockstep (an rcl wait set on the one subscription, :meth:`Plant._await_commands`).
Each run has an identity (``GridState.run_id``, new at each start), from which a
controller that outlives a plant restart learns it must start over.

Recovery: a UPFC whose shunt channels have no owner while its DC link drifts more than
``VDC_DRIFT`` from the operating point is warned about (log and
``PlantDiagnostics.warnings``). A run that diverges publishes the ``diverged`` event
and stops stepping; with a ``duration`` (a batch run) the plant then ends as before,
live (no duration) it waits for ``/grid/reset``, which starts the run over from the
case's operating point under a new run id (the controllers start over bumplessly,
docs/graph.md); events are answered "refused: diverged" meanwhile.

Modes:

* ``realtime``: one step per ``dt`` of wall time on an absolute schedule
  ``t0 + k*dt`` (no drift): a late step is followed at once by the next (catch-up)
  and counted as an overrun; more than ``max_lag`` behind, the schedule is re-anchored.
  The latest accepted value of each channel is applied, so commands are taken
  best effort (a lost one is superseded 1 ms later; no acknowledgements).
* ``lockstep``: after publishing the state of step ``k`` the plant waits until every
  joined controller that declared ``k`` as its next step (``UpfcCommand.next_step``,
  :meth:`~upfc_ros.control.schedule.Window.next_step`) has answered ``k``, then applies
  the merged command and integrates. It serves the executor's callbacks (events, the
  services, diagnostics) every ``POLL_STEPS`` steps, and while a wait gets no answer. The per-step order is
  that of :mod:`upfc_ros.control.loop`, so the trajectory equals the in-process run of
  the same scenario. A controller silent for ``lockstep_timeout`` s of wall time is
  dropped and its channels fail safe. With ``expect`` set, step 0 waits (re-publishing
  its state) until those controllers have joined.

One thread does everything: the stepping loop runs the executor itself (:meth:`Plant.drive`:
the events, the services, the diagnostics timer, composed controllers) while it waits
for the next slot in real time, and takes the commands itself, so the next step starts
with no hand-over between threads and no lock; measured against a stepping thread
beside the executor's thread, it halved the overruns. The 1 ms path reuses its
messages (:class:`~upfc_ros.convert.StateMessage`, one ``Clock``), publishes ``/clock``
only while it has a subscriber, and logs nothing but throttled rejections. In real time every thread of the process, the DDS threads included, runs
under SCHED_FIFO where the privilege exists (``rt_priority``; the controllers run below
it, docs/graph.md, "How the processes run").

With ``compose`` (:func:`make_nodes`) the scenario's controllers are nodes of this
process, served by the same executor and thread: no hand-over between processes, which
doubles the lockstep speed; real time keeps a process per node (docs/graph.md).
"""

from __future__ import annotations

import argparse
import math
import time
import uuid

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from upfc_ros_msgs.msg import GridEvent, GridState, PlantDiagnostics, UpfcCommand
from upfc_ros_msgs.srv import ApplyEvent, ResetRun, SwitchSource

from upfc_ros import convert
from upfc_ros import topics as T
from upfc_ros.control.base import CHANNEL_INDEX
from upfc_ros.control.registry import check_controller_types, make_controller
from upfc_ros.control.schedule import ChannelArbiter, CommandPolicy
from upfc_ros.grid import ConfigError, Diverged, Simulator, load_case, parse_event
from upfc_ros.grid.trajectory import Trajectory
from upfc_ros.nodes import controller_node
from upfc_ros.nodes._common import STOP, ParameterError, Spinner, ThrottledLog, declare_options, guarded, rt_priority, running
from upfc_ros.nodes.controller import ControllerNode
from upfc_ros.nodes.foxglove_bridge import StatePreview
from upfc_ros.nodes.latency import LatencyHistogram
from upfc_ros.nodes.plant import NODE_NAME, OPTIONS, POLL_STEPS, REJECTION_LOG_PERIOD, VDC_DRIFT
from upfc_ros.scenario import load_scenario


class Plant(Node):
    """The plant node; see the module docstring."""


    def __init__(self, options: argparse.Namespace) -> None:
        super().__init__(NODE_NAME)
        o = declare_options(self, OPTIONS, options)
        self.mode = str(o.mode)
        if self.mode not in ("realtime", "lockstep"):
            raise ParameterError(f"parameter mode must be realtime or lockstep, not {self.mode!r}")
        scenario = str(o.scenario)
        case_name = str(o.case)
        self.decimation = int(o.decimation)
        self.hold_time = float(o.hold_time)
        self.timeout = float(o.lockstep_timeout)
        self.startup_timeout = float(o.startup_timeout)
        self.expect = {s for s in str(o.expect).split(",") if s}
        self.min_subscribers = int(o.min_subscribers)
        self.duration = float(o.duration)
        self.max_lag = float(o.max_lag)
        self.traj_out = str(o.trajectory_out)
        self.publish_clock = not bool(o.no_clock)
        self.compose = bool(o.compose)
        # the process's scheduling (spin_node applies it): real time only; declared in
        # either mode, so that the node's parameters do not depend on its mode
        priority = rt_priority(o.rt_priority)
        self.rt_priority = priority if self.mode == "realtime" else 0
        if self.decimation < 1:
            raise ParameterError("parameter decimation must be >= 1")
        if self.compose and not scenario:
            raise ParameterError("parameter compose needs a scenario (--scenario NAME): the composed "
                                 "controllers are its entries")
        self.scenario = None
        if scenario:
            sc = self.scenario = load_scenario(scenario)
            check_controller_types(sc)  # the scenario's controllers are the plant's expected sources
            self.label = f"scenario {sc.name}"
            c = sc.case
        else:
            c = load_case(case_name)
            self.label = f"case {c.name}"
        self.max_age_steps = int(o.max_age_steps)
        self.diverged = ""  # why the run diverged, until /grid/reset starts it over
        self.warnings: list[str] = []
        self.event_pub = self.create_publisher(GridEvent, T.EXECUTED_EVENTS.name, T.EXECUTED_EVENTS.qos())
        self._start_run(c, self._policy(c, str(o.command_sources), str(o.takeover)))
        self.sim.load_kernels()  # before announcing "up"
        self.rejections_logged = ThrottledLog(self.get_logger(), REJECTION_LOG_PERIOD)  # per (source, kind)
        self.names = ({b.name for b in c.buses}, {b.name for b in c.branches}, set(self.sim.machine_names))
        self.clock_pub = self.create_publisher(Clock, T.CLOCK.name, T.CLOCK.qos())
        self.clock_msg = Clock()
        self.clock_wanted = False  # /clock has a subscriber (looked up every POLL_STEPS steps)
        self.state_pub = self.create_publisher(GridState, T.STATE.name, T.STATE.qos())
        self.preview = StatePreview(self)  # /grid/_state_preview: the live view's feed (docs/foxglove.md)
        self.diag_pub = self.create_publisher(PlantDiagnostics, T.DIAGNOSTICS.name, T.DIAGNOSTICS.qos())
        # Real time applies the latest command of each channel (best effort, see
        # upfc_ros.topics); lockstep waits for every answer. The stepping loop takes
        # the commands itself with their MessageInfo (the writer's GUID, for the
        # command policy, and the DDS reception time, for the latency): the executor
        # never sees this subscription (``subscriptions`` below), whose callback is
        # never called. A callback taking the MessageInfo is not an option: rclpy 9's
        # EventsExecutor fails on it with a SystemError (measured), and the wait-set
        # executor that serves it ran the lockstep plant 20-30 % slower.
        self.cmd_sub = self.create_subscription(UpfcCommand, T.COMMAND.name, _taken_by_the_loop,
                                                T.COMMAND.qos(self.mode, reader=True))
        self._wait_set = _rclpy.WaitSet(1, 0, 0, 0, 0, 0, self.context.handle)
        self.create_service(SwitchSource, T.SWITCH[0], self.on_switch)
        self.create_service(ResetRun, T.RESET[0], self.on_reset)
        self.create_subscription(GridEvent, T.EVENTS.name, self.on_event, T.EVENTS.qos(reader=True))
        self.create_service(ApplyEvent, T.APPLY_EVENT[0], self.on_apply_event)
        self.stop = False
        self.finished = False
        self.spinner = None  # Spinner of the executor, while the stepping loop runs it (drive)
        self.overruns = 0
        self.resyncs = 0
        self.dropped: list[str] = []
        self.published_at: dict[int, int] = {}  # step -> ns of the system clock (DDS's timestamps' clock)
        self.latency = LatencyHistogram()  # since the start of the run
        self.snaps = []
        self.t_run: tuple[float, int, float] | None = None  # (wall s, step, thread CPU s) when step 0 was done
        self.t_end: tuple[float, float] | None = None  # (wall s, thread CPU s) when stepping stopped
        self._diag_prev = (time.monotonic(), 0)
        self.create_timer(1.0, self.on_diagnostics)
        allowed = self.arb.policy.allowed
        self.get_logger().info(
            f"plant up: run {self.run_id}, {self.label}, mode {self.mode}, dt {self.sim.dt * 1e3:g} ms, "
            f"command sources {'open' if allowed is None else sorted(allowed)} ({self.arb.policy.takeover}), "
            f"/grid/state every {self.decimation} steps"
            + (f", waiting for {sorted(self.expect)}" if self.expect else ""))

    def _start_run(self, case, policy: CommandPolicy) -> None:
        """A run from the case's operating point: a fresh simulator (the scenario's events
        scheduled), arbiter (keeping ``policy``) and run id."""
        self.sim = Simulator(case, events=self.scenario.events if self.scenario else ())
        self.sim.listeners.append(lambda ev: self.event_pub.publish(convert.event_to_msg(ev)))
        self.arb = ChannelArbiter(case, self.sim.cmd0, self.sim.dt, self.hold_time, self.max_age_steps,
                                  hold=self.mode == "realtime", policy=policy)
        self.vdc0 = self.sim.snapshot().vdc.copy()
        self.run_id = uuid.uuid4().hex[:16]
        self.state_msg = None
        self.applied = -1  # the arbiter's revision last applied to the simulator

    def _policy(self, case, sources: str, takeover: str) -> CommandPolicy:
        """The command policy of the options: the scenario's controllers on their
        channels, ``open``, or the named sources on every channel."""
        if takeover not in ("newest", "switch"):
            raise ParameterError(f"parameter takeover must be newest or switch, not {takeover!r}")
        if sources == "open" or (sources == "scenario" and self.scenario is None):
            if sources == "scenario":
                self.get_logger().warning("command sources open: no scenario names the controllers "
                                          "(--command-sources NAME,... restricts them)")
            return CommandPolicy(None, takeover)
        if sources == "scenario":
            return CommandPolicy({e.name: set(make_controller(e, case, self.scenario.source_file).channels)
                                  for e in self.scenario.controllers}, takeover)
        names = [n.strip() for n in sources.split(",") if n.strip()]
        every = {(u.name, ch) for u in case.upfcs for ch in CHANNEL_INDEX}
        return CommandPolicy({n: set(every) for n in names}, takeover)

    @property
    def subscriptions(self):
        """The subscriptions the executor serves: all but ``/upfc/command``, which the
        stepping loop takes itself (:meth:`_take_commands`)."""
        return (s for s in super().subscriptions if s is not self.cmd_sub)

    # ---------------------------------------------------------- stepping loop
    def drive(self, executor) -> None:
        """Step in the calling thread, running ``executor``'s callbacks while waiting."""
        self.spinner = Spinner(executor)
        self._run()

    def _running(self) -> bool:
        return not self.stop and running(self.context)

    def _idle(self, seconds: float) -> None:
        """Run callbacks for up to ``seconds`` (returns after the first one, or after
        a slice in which to look for a stop signal).

        An idle wait wakes about 0.1 ms late on this machine, even for 0 s, so with no
        time left in the schedule it is called only every ``POLL_STEPS`` steps."""
        self.spinner.once(min(seconds, STOP.SLICE))

    def _take_commands(self) -> int:
        """Offer every command waiting on ``/upfc/command`` (:meth:`on_command`), each
        with its ``MessageInfo``; return how many were taken."""
        handle, n = self.cmd_sub.handle, 0
        with handle:
            while (got := handle.take_message(UpfcCommand, False)) is not None:
                self.on_command(*got)
                n += 1
        return n

    def _await_commands(self, seconds: float) -> None:
        """Lockstep: block until a command is waiting, for up to ``seconds`` (at most a
        stop-signal slice). Composed, the controllers answer from this thread: run the
        executor instead (up to 1 ms, then look at the commands again)."""
        seconds = min(max(seconds, 0.0), STOP.SLICE)
        if self.compose:
            self.spinner.once(min(seconds, 1e-3))
            return
        ws = self._wait_set
        ws.clear_entities()
        ws.add_subscription(self.cmd_sub.handle)
        ws.wait(int(seconds * 1e9))

    def _publish(self, k: int) -> None:
        """Publish the state of step ``k`` (and ``/clock`` while it has a subscriber)."""
        snap = self.sim.snapshot()
        if self.traj_out and (not self.snaps or self.snaps[-1].step != k):
            self.snaps.append(snap)  # once per step (step 0 may be re-published)
        if self.state_msg is None:
            self.state_msg = convert.StateMessage(snap)
            self.state_msg.msg.run_id = self.run_id
        msg = self.state_msg.fill(snap)
        self.published_at[k] = time.time_ns()
        self.published_at.pop(k - 5000, None)
        self.state_pub.publish(msg)
        self.preview.offer(msg)
        if k % POLL_STEPS == 0:
            self.clock_wanted = self.publish_clock and self.clock_pub.get_subscription_count() > 0
        if self.clock_wanted:
            convert.set_stamp(self.clock_msg.clock, snap.t)
            self.clock_pub.publish(self.clock_msg)

    def _run(self) -> None:
        try:
            self._loop()
            while self.diverged and self.duration <= 0 and self._running():
                self.get_logger().error(f"the run diverged ({self.diverged}); stepping stopped: "
                                        f"call {T.RESET[0]} to start it over from the operating point")
                while self.diverged and self._running():
                    self._idle(STOP.SLICE)
                if not self.diverged:
                    self._loop()
        except ExternalShutdownException:
            pass  # lockstep: a signal shut the context down while the loop waited
        except Exception as exc:  # noqa: BLE001 - report, keep the node up
            self.get_logger().error(f"stepping stopped: {exc!r}")
        finally:
            self.t_end = (time.monotonic(), time.thread_time())
            if self.duration > 0 and not self.stop:
                self._finish()
                rclpy.try_shutdown()

    def _flush_log(self) -> None:
        """Log the arbiter's ownership changes, joins and fail-safes as they happen."""
        for line in self.arb.log:
            self.get_logger().info(line)
        self.arb.log.clear()

    def _wait_for_subscribers(self) -> None:
        start = time.monotonic()
        while self._running() and self.state_pub.get_subscription_count() < self.min_subscribers:
            if time.monotonic() - start > self.startup_timeout:
                self.get_logger().error(
                    f"startup: {self.state_pub.get_subscription_count()} of {self.min_subscribers} "
                    f"subscribers to /grid/state after {self.startup_timeout:g} s; starting anyway")
                return
            self._idle(0.05)

    def _loop(self) -> None:
        self._wait_for_subscribers()
        sim, dt = self.sim, self.sim.dt
        n_end = int(round(self.duration / dt)) if self.duration > 0 else None
        t_anchor, k_anchor = time.monotonic(), sim.step_index
        while self._running():
            k = sim.step_index
            self._take_commands()  # what came in since the last step
            sim.apply_due_events()
            self.arb.enforce_hold(k)  # real time only (the arbiter knows)
            self._flush_log()
            published = k % self.decimation == 0
            if published:
                self._publish(k)
            if n_end is not None and k >= n_end:
                return
            if self.mode == "lockstep":
                if published:
                    self._wait_answers(k)
                if k % POLL_STEPS == 0:  # the executor: events, services, diagnostics (no command waits there)
                    self._idle(0.0)
                self._flush_log()
                if not self._running():
                    return
            try:
                if self.arb.revision != self.applied:  # validated and copied only when it moved
                    sim.set_command(self.arb.cmd)
                    self.applied = self.arb.revision
                sim.step()
            except Diverged as exc:
                self.diverged = str(exc)
                if self.duration > 0:
                    self.get_logger().error(f"the simulation diverged: {exc}; stepping stopped")
                return
            if k == 0:  # the run proper starts after step 0
                self.t_run = (time.monotonic(), sim.step_index, time.thread_time())
            if self.mode == "realtime":
                t_anchor, k_anchor = self._pace(t_anchor, k_anchor, sim.step_index, dt)

    def _wait_answers(self, k: int) -> None:
        """Lockstep: take commands until every controller due at ``k`` has answered it."""
        start = time.monotonic()
        if k == 0 and self.expect:
            while self._running() and not self.expect <= {s for s, v in self.arb.sources.items()
                                                          if not v.dropped and v.last_step >= 0}:
                if time.monotonic() - start > self.startup_timeout:
                    missing = sorted(self.expect - set(self.arb.sources))
                    self.get_logger().error(f"startup: no answer from {missing} within "
                                            f"{self.startup_timeout:g} s; continuing without them")
                    break
                deadline = time.monotonic() + 0.2
                while self._running() and time.monotonic() < deadline:
                    self._idle(0.0)  # joining composed controllers, the services
                    self._await_commands(deadline - time.monotonic())
                    self._take_commands()
                self._publish(0)  # messages sent before a subscriber matched are lost
            start = time.monotonic()
        waited = False
        while self._running():
            if not self._take_commands() and waited and not self.compose:
                self._idle(0.0)  # a slice without an answer: serve the events and services meanwhile
            waiting = self.arb.waiting_for(k)
            if not waiting:
                return
            waited = True
            left = self.timeout - (time.monotonic() - start)
            if left <= 0:
                for name in waiting:
                    self.arb.release(name, k, f"{name} silent for {self.timeout:g} s (lockstep)")
                    self.dropped.append(name)
                    self.get_logger().warning(f"lockstep: dropped {name} at step {k}")
                return
            self._await_commands(left)

    def _pace(self, t_anchor: float, k_anchor: int, k: int, dt: float) -> tuple[float, int]:
        """Real time: run callbacks until step ``k`` is due at ``t_anchor + (k -
        k_anchor) dt``; a step already due is an overrun (taken at once: catch-up,
        serving callbacks every ``POLL_STEPS`` steps); more than ``max_lag`` behind,
        re-anchor the schedule."""
        target = t_anchor + (k - k_anchor) * dt
        now = time.monotonic()
        if now > target:
            self.overruns += 1
            if now - target > self.max_lag:
                self.resyncs += 1
                return now, k
            if k % POLL_STEPS == 0:
                self._idle(0.0)
            return t_anchor, k_anchor
        while self._running() and now < target:
            self._idle(target - now)
            now = time.monotonic()
        return t_anchor, k_anchor

    def _finish(self) -> None:
        if self.finished:
            return
        self.finished = True
        self._summary()
        for pub in (self.state_pub, self.event_pub):  # let slow subscribers (a recorder) catch up
            try:
                pub.wait_for_all_acked(Duration(seconds=2.0))
            except Exception:  # noqa: BLE001 - after a signal the context is gone: nothing to wait for
                break
        if self.traj_out and self.snaps:
            tr = Trajectory.from_snapshots(
                self.snaps, events=[e.to_dict() for e in self.sim.log],
                meta={"case": self.sim.case.name, "dt": self.sim.dt, "f0_hz": self.sim.case.f0_hz,
                      "mode": self.mode, "source": self.label, "overruns": self.overruns,
                      "rejected_commands": self.arb.rejected})
            tr.save(self.traj_out)
            self.get_logger().info(f"trajectory of {len(tr)} snapshots written to {self.traj_out}")
            self.snaps = []

    def _summary(self) -> None:
        """The closing line: the steps after step 0 over the wall time they took (to the
        end of stepping; the wait for subscribers' acknowledgements is not counted), and
        the CPU time of the stepping thread (the process's main thread) per step."""
        if self.t_run is None:
            return
        t_end, cpu_end = self.t_end if self.t_end is not None else (time.monotonic(), time.thread_time())
        wall = t_end - self.t_run[0]
        steps = self.sim.step_index - self.t_run[1]
        cpu = (cpu_end - self.t_run[2]) / max(steps, 1)
        p50, p99 = self.latency.percentiles()
        self.get_logger().info(
            f"{steps} steps ({steps * self.sim.dt:.3f} s of sim time) in {wall:.3f} s of wall time "
            f"after step 0: {steps / max(wall, 1e-9):.0f} steps/s, real-time factor "
            f"{steps * self.sim.dt / max(wall, 1e-9):.3f}, {self.overruns} overruns, "
            f"{self.arb.rejected} rejected commands, command latency p50 {p50 * 1e3:.2f} ms "
            f"p99 {p99 * 1e3:.2f} ms over {self.latency.count} commands, main thread {cpu * 1e3:.3f} ms "
            f"of CPU per step")

    # ---------------------------------------------------------- callbacks
    @guarded
    def on_command(self, msg, info: dict) -> None:
        """Offer one command taken with its ``MessageInfo`` (``publisher_gid``: the
        writer the source is bound to; ``received_timestamp``: ns of the system clock,
        when DDS received it, the end point of the command latency)."""
        n = len(msg.devices)
        update = convert.msg_to_update(msg) if n <= self.arb.max_entries else {}  # too long: not read
        mask_ok = all(convert.mask_is_valid(d.channel_mask) for d in msg.devices[:self.arb.max_entries])
        verdict = self.arb.offer(msg.source, update, int(msg.answers_step), self.sim.step_index, mask_ok,
                                 writer=bytes(info["publisher_gid"]["data"]), now=time.monotonic(),
                                 n_entries=n, next_step=int(msg.next_step))
        if self.arb.log:
            self._flush_log()
        if verdict.accepted:
            sent = self.published_at.get(int(msg.answers_step))
            if sent is not None and not verdict.repeat:  # an answer to a re-published state 0: once
                self.latency.add((info["received_timestamp"] - sent) * 1e-9)
        else:
            self._log_rejection(msg.source, verdict)

    def _log_rejection(self, source: str, verdict) -> None:
        """Warn about a rejected command: the first of each (source, kind) at once, then
        at most one per ``REJECTION_LOG_PERIOD`` s with the number not logged (a
        lagging controller is rejected every step; every one is counted anyway)."""
        self.rejections_logged.warn((source, verdict.kind), f"rejected command from {source!r}: {verdict.reason}",
                                    f"of this kind from {source!r}")

    def _schedule(self, msg) -> tuple[bool, str, float]:
        if self.diverged:
            return False, f"refused: diverged ({self.diverged}); {T.RESET[0]} starts the run over", math.nan
        try:
            raw = convert.msg_to_event_dict(msg, *self.names)
            now = self.sim.t
            raw.setdefault("time", now)
            ev = parse_event(raw, T.EVENTS.name, msg.kind or "event", self.sim.case, now=now,
                             open_branches=self.sim.topology.open_branches)
            self.sim.schedule(ev)
            return True, f"scheduled {ev.describe()}", ev.time
        except (ConfigError, ValueError) as exc:
            return False, str(exc), math.nan

    @guarded
    def on_event(self, msg) -> None:
        ok, text, _ = self._schedule(msg)
        (self.get_logger().info if ok else self.get_logger().error)(text)

    def on_apply_event(self, request, response):
        try:
            response.accepted, response.message, response.scheduled_time = self._schedule(request.event)
        except Exception as exc:  # noqa: BLE001 - a service must always answer
            response.accepted, response.message, response.scheduled_time = False, repr(exc), math.nan
        return response

    def on_switch(self, request, response):
        try:
            channels = [tuple(c.split(".", 1)) if "." in c else (c, "") for c in request.channels]
            response.ok, response.message = self.arb.switch(request.source, channels, request.activate,
                                                            self.sim.step_index)
            self._flush_log()
        except Exception as exc:  # noqa: BLE001 - a service must always answer
            response.ok, response.message = False, repr(exc)
        return response

    def on_reset(self, request, response):
        if not self.diverged:
            response.ok, response.message, response.run_id = False, "refused: the run has not diverged", ""
            return response
        old = self.run_id
        self._start_run(self.sim.case, self.arb.policy)
        self.snaps = []  # the trajectory holds the run after the last reset
        self.t_run = None
        self.diverged = ""
        response.ok, response.run_id = True, self.run_id
        response.message = f"run {old} diverged; run {self.run_id} starts from the operating point"
        self.get_logger().warning(response.message)
        return response

    def _dc_link_warnings(self) -> list[str]:
        """UPFCs whose DC link has no regulator (no owner of m_sh and phi_sh) and has
        drifted more than ``VDC_DRIFT`` (relative) from its operating point."""
        snap = self.sim.snapshot()
        out = []
        for j, name in enumerate(snap.upfc_names):
            owned = any((name, ch) in self.arb.owners for ch in ("m_sh", "phi_sh"))
            v0 = self.vdc0[j]
            drift = abs(snap.vdc[j] - v0) / max(abs(v0), 1e-9)
            if not owned and drift > VDC_DRIFT:
                out.append(f"{name}: DC link unregulated (m_sh, phi_sh without owner) and drifting: "
                           f"Vdc {snap.vdc[j]:.3g} pu, {drift:.0%} from {v0:.3g} pu")
        return out

    @guarded
    def on_diagnostics(self) -> None:
        now = time.monotonic()
        k = self.sim.step_index
        names, owners = self.arb.owner_table()
        d = PlantDiagnostics()
        d.stamp = convert.stamp(self.sim.t)
        d.step = k
        d.mode = self.mode
        t_prev, k_prev = self._diag_prev
        d.real_time_factor = (k - k_prev) * self.sim.dt / max(now - t_prev, 1e-9)
        d.overruns = self.overruns
        d.steps = k
        d.rejected_commands = self.arb.rejected
        d.channel_names, d.channel_owners = names, owners
        d.command_latency_p50, d.command_latency_p99 = self.latency.percentiles()
        d.dropped_controllers = list(self.dropped)
        d.last_rejection = self.arb.last_rejection
        warnings = self._dc_link_warnings() + ([f"diverged: {self.diverged}"] if self.diverged else [])
        for w in warnings:
            if w.split(":")[0] not in {x.split(":")[0] for x in self.warnings}:  # once per condition
                self.get_logger().warning(w)
        self.warnings = d.warnings = warnings
        self._diag_prev = (now, k)
        self.diag_pub.publish(d)

    def destroy_node(self) -> None:
        self.stop = True
        self._finish()
        super().destroy_node()


def _taken_by_the_loop(msg) -> None:
    """The ``/upfc/command`` subscription's callback, which no executor calls (the
    plant's loop takes the commands: :meth:`Plant._take_commands`)."""
    raise AssertionError("/upfc/command is taken by the plant's loop, not by an executor")


def make_nodes(o: argparse.Namespace) -> list:
    """The plant and, with ``compose``, its scenario's controllers as nodes of this
    process (the same :mod:`~upfc_ros.nodes.controller_node` nodes, built with the
    options ``upfc-ros launch`` gives their processes); the plant waits for them at
    step 0."""
    plant = Plant(o)
    nodes = [plant]
    if plant.compose and plant.scenario.controllers:
        for entry in plant.scenario.controllers:
            args = controller_node.scenario_args(plant.scenario, entry, plant.mode)
            options = controller_node.build_parser(entry.type).parse_args(args)
            nodes.append(ControllerNode(entry.type, options))
            plant.expect.add(entry.name)
        plant.get_logger().info(f"composed: {[n.get_name() for n in nodes[1:]]} run in this process")
        if plant.mode == "realtime":
            plant.get_logger().warning(
                "composed in real time: one thread serves the plant's schedule and every controller, "
                "measured worse than a process per node (docs/graph.md, composition)")
    return nodes
