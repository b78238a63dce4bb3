"""Trust on the wire (issue 16), with real processes on DDS: the plant's command policy
(unlisted sources, impersonation by another writer, ghosts in lockstep), a plant
restarted under a live controller, and `upfc-ros launch` stopped by SIGTERM."""
from __future__ import annotations

import math
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from test_graph import Listener, in_process

from upfc_ros.orchestration import readiness
from upfc_ros.orchestration.readiness import plant_ready

pytestmark = pytest.mark.ros

IMPOSTOR_M_SR = 0.17  # what an impostor sends as the damper: never applied


def test_lockstep_rejects_ghosts_and_an_impostor_and_keeps_the_in_process_trajectory(ros_procs, ros_node, tmp_path):
    """20 ghost sources (one command each, unlisted names) and a writer sending as the
    listed damper with a value of its own, every few steps: all rejected, counted by
    kind, the run steps on to its end and equals the in-process run."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from upfc_ros_msgs.msg import DeviceCommand, UpfcCommand
    from upfc_ros.grid.trajectory import Trajectory
    scenario, duration = "two_machine_leadlag", 1.5
    lis = Listener(ros_node)
    pub = ros_node.node.create_publisher(UpfcCommand, "/upfc/command",
                                         QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    for n, t in (("regulator", "ac_dc_regulator"), ("damper", "lead_lag_damper")):
        ros_procs.start(t, "--scenario", scenario, "--controller", n)
    npz = tmp_path / "run.npz"
    plant = ros_procs.start("plant", "--scenario", scenario, "--mode", "lockstep", "--duration", str(duration),
                            "--expect", "regulator,damper", "--min-subscribers", "3", "--trajectory-out", str(npz))
    alive = lambda: ros_procs.check_alive(plant)  # noqa: E731
    ros_node.wait_matched(pub, 30, procs=alive)

    def cmd(source, step, value):
        c = UpfcCommand(source=source, answers_step=step)
        c.devices = [DeviceCommand(device="UPFC1", channel_mask=DeviceCommand.M_SR, m_sr=value)]
        return c
    ros_node.spin_until(lambda: lis.last_step >= 50, 60, "the run to start", alive)
    ghosts = impostor = 0
    while plant.poll() is None and lis.last_step < 1400:
        k = lis.last_step
        pub.publish(cmd("damper", k, IMPOSTOR_M_SR))
        impostor += 1
        if ghosts < 20:
            pub.publish(cmd(f"ghost{ghosts}", k, 0.08))
            pub.publish(UpfcCommand(source=f"ghost{ghosts}", answers_step=k))
            ghosts += 1
        ros_node.spin_for(0.02)
    ros_node.spin_until(lambda: plant.poll() is not None, 120, "the run to end")
    assert plant.returncode == 0
    log = ros_procs.log(plant)
    assert ghosts == 20 and impostor > 20
    assert "rejected command from 'ghost0': source 'ghost0' is not allowed to command" in log
    assert "rejected command from 'damper': impersonation" in log
    assert "dropped" not in log and "joined" in log and "ghost0 joined" not in log
    tr = Trajectory.load(npz)
    assert tr.meta["rejected_commands"] >= 20  # the empty ghost commands are rejected too (unlisted)
    ref = in_process(scenario, duration)
    assert len(tr) == len(ref) == int(round(duration / 1e-3)) + 1
    assert not np.any(tr.m_sr == IMPOSTOR_M_SR)
    assert np.abs(tr.m_sr - ref.m_sr).max() < 1e-9 and np.abs(tr.delta - ref.delta).max() < 1e-9


def test_realtime_binds_each_source_to_its_writer_and_rejects_an_impostor(ros_procs, ros_node, tmp_path):
    """Writer binding in real time too (the plant takes its commands with their
    MessageInfo in both modes): a second writer sending as the live lead-lag damper,
    every 10 ms for 1.5 s, is rejected as impersonation and counted, its value never
    applied; the damper keeps its channels (a hold of 2 s, so that a slow machine's
    late answers cannot make the damper look silent and let the impostor re-bind)."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from upfc_ros_msgs.msg import DeviceCommand, UpfcCommand
    from upfc_ros.grid.trajectory import Trajectory
    scenario = "two_machine_leadlag"
    lis = Listener(ros_node)
    pub = ros_node.node.create_publisher(UpfcCommand, "/upfc/command",
                                         QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    for n, t in (("regulator", "ac_dc_regulator"), ("damper", "lead_lag_damper")):
        ros_procs.start(t, "--scenario", scenario, "--controller", n, "--state-reliability", "best_effort")
    npz = tmp_path / "run.npz"
    plant = ros_procs.start("plant", "--scenario", scenario, "--mode", "realtime", "--duration", "10.0",
                            "--hold-time", "2.0", "--min-subscribers", "3", "--trajectory-out", str(npz))
    alive = lambda: ros_procs.check_alive(plant)  # noqa: E731
    ros_node.wait_matched(pub, 30, procs=alive)
    ros_node.spin_until(lambda: "damper joined" in ros_procs.log(plant) and lis.last_step >= 0, 60,
                        "the damper to join", alive)
    sent = 0
    t_end = time.monotonic() + 1.5
    while plant.poll() is None and time.monotonic() < t_end:
        c = UpfcCommand(source="damper", answers_step=max(lis.last_step, 0))
        c.devices = [DeviceCommand(device="UPFC1", channel_mask=DeviceCommand.M_SR, m_sr=IMPOSTOR_M_SR)]
        pub.publish(c)
        sent += 1
        ros_node.spin_for(0.01)
    ros_node.spin_until(lambda: plant.poll() is not None, 60, "the run to end")
    assert plant.returncode == 0
    log = ros_procs.log(plant)
    assert sent > 50
    assert "rejected command from 'damper': impersonation" in log
    assert "re-bound" not in log and "fail-safe" not in log
    assert "UPFC1.m_sr owner - -> damper" in log
    tr = Trajectory.load(npz)
    assert tr.meta["rejected_commands"] >= sent // 2  # best effort on the plant's side: a few may be lost
    assert not np.any(tr.m_sr == IMPOSTOR_M_SR)
    assert np.abs(tr.m_sr).max() > 1e-3  # the damper acted on the fault


def test_a_plant_restarted_under_a_live_controller_is_taken_without_a_bump(ros_procs, ros_node, tmp_path):
    """A lead-lag damper outlives its plant: the first plant runs the fault (the
    damper's filter far from rest), is killed 0.4 s after clearing; an undisturbed new
    plant starts. The damper sees the new run id and starts over from the new plant's
    applied command: m_SR stays at the operating point (before the fix it answered the
    new plant with its old state once the step passed the last one seen)."""
    from upfc_ros.grid import Simulator
    from upfc_ros.grid.kernel import M_SR
    from upfc_ros.grid.trajectory import Trajectory
    cmd0 = Simulator("two_machine").cmd0[0, M_SR]
    lis = Listener(ros_node)
    damper = ros_procs.start("lead_lag_damper", "--case", "two_machine", "--name", "lead_lag",
                             "--preset", "hand_tuned_two_machine")
    first = ros_procs.start("plant", "--scenario", "two_machine_fault", "--command-sources", "lead_lag",
                            "--mode", "realtime", "--min-subscribers", "2")
    alive = lambda: ros_procs.check_alive(first, damper)  # noqa: E731
    ros_node.spin_until(lambda: lis.last_step >= 1050, 60, "0.4 s after clearing", alive)
    _, m = lis.series("m_sr")
    assert np.abs(m - cmd0).max() > 5e-3, "the damper did not act on the fault"
    assert ros_procs.kill(first) == -9
    npz = tmp_path / "second.npz"
    second = ros_procs.start("plant", "--case", "two_machine", "--mode", "realtime", "--duration", "2.0",
                             "--min-subscribers", "2", "--trajectory-out", str(npz))
    ros_node.spin_until(lambda: second.poll() is not None, 90, "the second run", lambda: ros_procs.check_alive(damper))
    assert second.returncode == 0
    assert re.search(r"new plant run \(run id [0-9a-f]{16} -> [0-9a-f]{16}\)", ros_procs.log(damper))
    assert "UPFC1.m_sr owner - -> lead_lag" in ros_procs.log(second)
    tr = Trajectory.load(npz)
    assert len(tr) > 1900 and np.all(np.isfinite(tr.delta))
    assert np.abs(tr.m_sr - cmd0).max() < 1e-3  # a bump is the old filter state: 1e-2 and more


def test_sigterm_to_launch_stops_every_process_it_started(tmp_path):
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    log = tmp_path / "launch.log"
    with open(log, "w") as f:
        p = subprocess.Popen([sys.executable, "-m", "upfc_ros.cli", "launch", "two_machine_leadlag", "--mode",
                              "realtime", "--duration", "60", "--out", str(tmp_path)],
                             stdout=f, stderr=subprocess.STDOUT, env=env)
    try:
        deadline = time.monotonic() + 60
        while "logs in " not in log.read_text() or not _children(p.pid):
            assert time.monotonic() < deadline and p.poll() is None, log.read_text()
            time.sleep(0.2)
        with readiness.GraphWatcher() as w:   # the plant (its service answers) and both controllers are up
            w.wait(plant_ready(), *(readiness.subscribes(c, "/grid/state") for c in ("regulator", "damper")),
                   timeout=max(1.0, deadline - time.monotonic()), procs={"launch": p})
        started = _descendants(p.pid)
        assert len(started) >= 3  # plant and two controllers, each under ros2 run
        p.send_signal(signal.SIGTERM)
        assert p.wait(30) == 128 + signal.SIGTERM
        time.sleep(0.5)
        assert [pid for pid in started if _alive(pid)] == []
        assert "SIGTERM, stopping the graph" in log.read_text()
    finally:
        if p.poll() is None:
            p.kill()


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(x) for x in out.split()]


def _descendants(pid: int) -> list[int]:
    found, todo = [], [pid]
    while todo:
        kids = _children(todo.pop())
        found += kids
        todo += kids
    return found


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(") ")[-1][0] != "Z"
    except FileNotFoundError:
        return False


def _quiet_step(ros_node, lis, quiet: float = 0.3, timeout: float = 30.0) -> int:
    """The last step received once no new state has come for ``quiet`` s."""
    deadline = time.monotonic() + timeout
    last, since = lis.last_step, time.monotonic()
    while time.monotonic() - since < quiet:
        assert time.monotonic() < deadline, "the states never stopped"
        ros_node.spin_for(0.05)
        if lis.last_step != last:
            last, since = lis.last_step, time.monotonic()
    return last


def _call(ros_node, client, request, what, retry: bool = False):
    """Call a service; with ``retry``, again every 2 s until answered (a reply sent
    before the server's writer matched this client's reader is lost: DDS discovery)."""
    ros_node.spin_until(lambda: client.wait_for_service(timeout_sec=0.0), 30, f"the {what} service")
    deadline = time.monotonic() + 30
    while True:
        future = client.call_async(request)
        end = time.monotonic() + (2.0 if retry else 30.0)
        while not future.done() and time.monotonic() < end:
            ros_node.spin_for(0.05)
        if future.done():
            return future.result()
        assert retry and time.monotonic() < deadline, f"no answer from the {what} service"


def test_a_diverged_live_plant_refuses_events_until_reset_and_then_runs_again(ros_procs, ros_node):
    """A live plant (no duration) driven to divergence by a step of G1's Pm to 50 pu (within
    the event contract's [0, 100] pu; it diverges 61 ms later in-process) publishes
    the event, stops stepping, answers events "refused: diverged", and /grid/reset starts
    it over from the operating point under a new run id."""
    from upfc_ros_msgs.msg import GridEvent
    from upfc_ros_msgs.srv import ApplyEvent, ResetRun
    from upfc_ros.grid import Simulator
    lis = Listener(ros_node)
    executed = []
    ros_node.node.create_subscription(GridEvent, "/grid/executed_events", executed.append, 100)
    apply = ros_node.node.create_client(ApplyEvent, "/grid/apply_event")
    reset = ros_node.node.create_client(ResetRun, "/grid/reset")
    plant = ros_procs.start("plant", "--case", "two_machine", "--mode", "realtime", "--min-subscribers", "1")
    alive = lambda: ros_procs.check_alive(plant)  # noqa: E731
    ros_node.spin_until(lambda: lis.last_step >= 100, 60, "the run to start", alive)
    refused = _call(ros_node, reset, ResetRun.Request(), "reset", retry=True)  # also: discovery done
    assert not refused.ok and refused.message == "refused: the run has not diverged"
    step = GridEvent(kind="pm_step", time=-1.0, machine="G1", value=50.0, p=math.nan, q=math.nan, scale=math.nan)
    assert _call(ros_node, apply, ApplyEvent.Request(event=ApplyEvent.Request().event), "apply_event",
                 retry=True).message  # an empty event, refused: discovery done
    assert _call(ros_node, apply, ApplyEvent.Request(event=step), "apply_event").accepted
    ros_node.spin_until(lambda: any(e.kind == "diverged" for e in executed), 60, "the divergence", alive)
    first_run = lis.states[lis.last_step].run_id
    answer = _call(ros_node, apply, ApplyEvent.Request(event=step), "apply_event")
    assert not answer.accepted and answer.message.startswith("refused: diverged (")
    # this process's reader may be behind the plant: the stream ends where it goes quiet,
    # at the step of the divergence
    stuck = _quiet_step(ros_node, lis)
    t_div = next(e.time for e in executed if e.kind == "diverged")
    assert abs(stuck - t_div / 1e-3) <= 2, (stuck, t_div)
    ros_node.spin_for(0.5)
    assert lis.last_step == stuck and plant.poll() is None  # no stepping, still up
    done = _call(ros_node, reset, ResetRun.Request(), "reset")
    assert done.ok and re.fullmatch(r"[0-9a-f]{16}", done.run_id) and done.run_id != first_run
    new = {}
    ros_node.node.create_subscription(type(lis.states[stuck]), "/grid/state",
                                      lambda m: new.setdefault(m.step, m) if m.run_id == done.run_id else None, 5000)
    ros_node.spin_until(lambda: len(new) > 0 and max(new) >= 300, 60, "300 steps of the new run", alive)
    delta0 = Simulator("two_machine").snapshot().delta
    assert all(np.abs(np.asarray(m.delta) - delta0).max() < 1e-6 for m in new.values())  # at rest
    assert "start it over from the operating point" in ros_procs.log(plant)


def test_the_switch_service_deactivates_and_reactivates_a_source_on_the_wire(ros_procs, ros_node, tmp_path):
    """Real time, --takeover switch: a source sending as the scenario's damper owns m_SR;
    /upfc/switch deactivates it (m_SR back to its operating point, its values rejected),
    then activates it again (it takes m_SR at its next value)."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from upfc_ros_msgs.msg import DeviceCommand, UpfcCommand
    from upfc_ros_msgs.srv import SwitchSource
    from upfc_ros.grid import Simulator
    from upfc_ros.grid.kernel import M_SR
    cmd0 = Simulator("two_machine").cmd0[0, M_SR]
    lis = Listener(ros_node)
    pub = ros_node.node.create_publisher(UpfcCommand, "/upfc/command",
                                         QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    switch = ros_node.node.create_client(SwitchSource, "/upfc/switch")
    # states every 10 steps: this process answers with the newest step it has, and a test
    # process on a slow machine falls seconds behind 1000 states/s (its answers then stale)
    plant = ros_procs.start("plant", "--scenario", "two_machine_leadlag", "--takeover", "switch",
                            "--mode", "realtime", "--hold-time", "1000", "--min-subscribers", "1",
                            "--decimation", "10")
    alive = lambda: ros_procs.check_alive(plant)  # noqa: E731

    def send_until(value, what):
        def applied():
            c = UpfcCommand(source="damper", answers_step=max(lis.last_step, 0))
            c.devices = [DeviceCommand(device="UPFC1", channel_mask=DeviceCommand.M_SR, m_sr=value)]
            pub.publish(c)
            return lis.last_step >= 0 and lis.states[lis.last_step].m_sr[0] == value
        ros_node.spin_until(applied, 30, what, alive)
    send_until(0.05, "the damper's value applied")
    bad = _call(ros_node, switch, SwitchSource.Request(source="damper", channels=["UPFC9.m_sr"], activate=False),
                "switch", retry=True)
    assert not bad.ok and bad.message.startswith("refused: unknown channel(s) UPFC9.m_sr")
    off = _call(ros_node, switch, SwitchSource.Request(source="damper", channels=["UPFC1.m_sr"], activate=False),
                "switch")
    assert off.ok and off.message == "UPFC1.m_sr: damper deactivated, operating-point value"
    k_off = int(re.search(r"step (\d+): switch: UPFC1\.m_sr: damper deactivated", ros_procs.log(plant)).group(1))
    for _ in range(20):
        c = UpfcCommand(source="damper", answers_step=lis.last_step)
        c.devices = [DeviceCommand(device="UPFC1", channel_mask=DeviceCommand.M_SR, m_sr=0.06)]
        pub.publish(c)
        ros_node.spin_for(0.02)
    # this process's reader may be behind the plant: judge every state after the switch up
    # to the step of a diagnostics message that counts the 20 rejections
    ros_node.spin_until(lambda: lis.diags and lis.diags[-1].rejected_commands >= 20, 30,
                        "the 20 rejections counted", alive)
    k_counted = lis.diags[-1].step
    ros_node.spin_until(lambda: lis.last_step >= k_counted, 30, "the states up to the count", alive)
    steps, m_sr = lis.series("m_sr")
    after = (steps > k_off + 1) & (steps <= k_counted)
    assert after.sum() >= 0.5 * (k_counted - k_off) / 10 and np.all(m_sr[after] == cmd0)
    assert "rejected command from 'damper': source 'damper' may not own UPFC1.m_sr" in ros_procs.log(plant)
    on = _call(ros_node, switch, SwitchSource.Request(source="damper", channels=["UPFC1.m_sr"], activate=True),
               "switch")
    assert on.ok and on.message == "UPFC1.m_sr: damper takes it at its next value (owner - until then)"
    send_until(0.07, "the reactivated damper's value applied")
