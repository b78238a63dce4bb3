"""The live node graph with real processes on DDS: lockstep equivalence, live swap,
kills, bad commands, real-time diagnostics (issue 6)."""
from __future__ import annotations

import dataclasses
import math
import os
import re
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

pytestmark = pytest.mark.ros

HYBRID = ("regulator", "estimator", "damper")
TYPES = {"regulator": "ac_dc_regulator", "estimator": "parameter_estimator",
         "damper": "backstepping_damper", "lead_lag": "lead_lag_damper"}


class Listener:
    """Collects /grid/state (one per step) and /grid/diagnostics. (Not /upfc/command: at
    1 kHz per controller that is more than a test process keeps up with; the plant's log
    says who joined, took a channel over or failed safe, at which step.)"""

    def __init__(self, ros_node):
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from upfc_ros_msgs.msg import GridState, PlantDiagnostics
        qos = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE)
        self.states: dict[int, object] = {}
        self.diags = []
        self.state_sub = ros_node.node.create_subscription(
            GridState, "/grid/state", lambda m: self.states.setdefault(m.step, m), qos)
        ros_node.node.create_subscription(PlantDiagnostics, "/grid/diagnostics", self.diags.append, qos)

    @property
    def last_step(self) -> int:
        return max(self.states) if self.states else -1

    def series(self, field: str, index: int = 0) -> tuple[np.ndarray, np.ndarray]:
        steps = np.array(sorted(self.states))
        return steps, np.array([getattr(self.states[k], field)[index] for k in steps])


def start_controllers(ros_procs, scenario: str, names, wait_estimate: bool = True):
    procs = {}
    for n in names:
        args = ["--scenario", scenario, "--controller", n]
        if wait_estimate and "estimator" in names and n != "estimator":
            args.append("--wait-estimate")
        procs[n] = ros_procs.start(TYPES[n], *args)
    return procs


def subscription_reliability(ros_node, topic: str, node_name: str, procs=None):
    """The QoS reliability of ``node_name``'s subscription to ``topic``, as discovered."""
    found = []

    def discovered():
        found[:] = [i.qos_profile.reliability for i in ros_node.node.get_subscriptions_info_by_topic(topic)
                    if i.node_name == node_name]
        return bool(found)
    ros_node.spin_until(discovered, 30, f"{node_name}'s subscription to {topic}", procs)
    return found[0]


def thread_scheduling(pid: int) -> set[tuple[int, int]]:
    """``(policy, priority)`` of every thread of a process (its DDS threads among them)."""
    tids = [int(t) for t in os.listdir(f"/proc/{pid}/task")]
    assert any(open(f"/proc/{pid}/task/{t}/comm").read().startswith("dds.") for t in tids)
    return {(os.sched_getscheduler(t), os.sched_getparam(t).sched_priority) for t in tids}


def may_use_fifo() -> bool:
    """Whether a process of this user may take SCHED_FIFO (the privilege the nodes ask for)."""
    probe = "import os; os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))"
    return subprocess.run([sys.executable, "-c", probe], capture_output=True).returncode == 0


def wait_exit(ros_node, proc, timeout, what):
    ros_node.spin_until(lambda: proc.poll() is not None, timeout, what)
    assert proc.returncode == 0, f"{what}: exit status {proc.returncode}"


def in_process(scenario: str, duration: float):
    from upfc_ros.control.registry import run_scenario
    from upfc_ros.scenario import load_scenario
    sc = dataclasses.replace(load_scenario(scenario), duration=duration, decimation=1)
    return run_scenario(sc).trajectory


@pytest.mark.parametrize("composed", [False, True], ids=["processes", "composed"])
def test_lockstep_run_reproduces_the_in_process_run(ros_procs, ros_node, tmp_path, composed):
    """The default scenario through ROS equals the in-process run at every published step,
    with a process per controller and with the controllers composed in the plant's process."""
    duration = 1.2  # fault at 0.5 s, clearing and damper activation at 0.65 s
    lis = Listener(ros_node)
    if not composed:
        start_controllers(ros_procs, "two_machine_hybrid", HYBRID)
    npz = tmp_path / "ros.npz"
    plant = ros_procs.start("plant", "--scenario", "two_machine_hybrid", "--mode", "lockstep",
                            "--duration", str(duration), "--expect", ",".join(HYBRID),
                            "--min-subscribers", "4", "--trajectory-out", str(npz),
                            *(["--compose"] if composed else []))
    wait_exit(ros_node, plant, 120, "the lockstep plant to finish")
    log = ros_procs.log(plant)
    assert ("composed: ['regulator', 'estimator', 'damper'] run in this process" in log) == composed
    # each controller answered its sample instants only: the regulator and the estimator
    # every step (2 x 1200), the damper step 0 (its join, declaring step 650) and 650..1199
    assert re.search(r"over 2951 commands", log)
    ros_node.spin_until(lambda: lis.last_step >= 1200, 10, "the last state")
    ip = in_process("two_machine_hybrid", duration)
    assert sorted(lis.states) == list(range(1201)) == ip.step.tolist()
    delta = np.array([lis.states[k].delta for k in range(1201)])
    m_sr = np.array([lis.states[k].m_sr for k in range(1201)])
    assert np.max(np.abs(delta - ip.delta)) <= 1e-9
    assert np.max(np.abs(m_sr - ip.m_sr)) <= 1e-9
    assert np.ptp(delta[:, 0] - delta[:, 1]) > 0.2  # a real swing, not a flat run
    assert m_sr[-1, 0] != 0.0 and m_sr[600, 0] == 0.0  # the damper acted after 0.65 s only
    kinds = [lis.states[k].active_faults for k in (400, 550, 700)]
    assert kinds == [[], ["line L1 at 0.95"], []]
    assert list(lis.states[700].open_branches) == ["L1"]


@pytest.mark.parametrize("compose", [False, True], ids=["processes", "composed"])
def test_launch_command_runs_the_default_scenario(tmp_path, compose):
    """`upfc-ros launch` (what `make demo` runs) supervises the graph and prints the summary;
    with `--compose` the controllers run inside the plant's process."""
    out = subprocess.run([sys.executable, "-m", "upfc_ros.cli", "launch", "--duration", "0.8",
                          "--out", str(tmp_path), *(["--compose"] if compose else [])],
                         capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stdout + out.stderr
    assert ("3 controller(s) composed in the plant" in out.stdout) == compose
    logdir = re.search(r"logs in (\S+)", out.stdout).group(1)
    assert sorted(os.listdir(logdir)) == (["plant.log"] if compose else
                                          ["damper.log", "estimator.log", "plant.log", "regulator.log"])
    assert "two_machine_hybrid: case two_machine, 0.800 s simulated in 800 steps of 1 ms" in out.stdout
    assert re.search(r"event at 0\.500 s: fault L1", out.stdout)
    assert re.search(r"event at 0\.650 s: clear L1", out.stdout)
    from upfc_ros.grid.trajectory import Trajectory
    tr = Trajectory.load(tmp_path / "two_machine_hybrid.lockstep.npz")
    assert np.max(np.abs(tr.delta - in_process("two_machine_hybrid", 0.8).delta)) <= 1e-9


def _write_scenario(tmp_path, fault_at: float, controllers: list[dict], duration: float = 60.0) -> str:
    path = tmp_path / "live.yaml"
    path.write_text(yaml.safe_dump({
        "name": "live", "case": "two_machine", "duration": duration, "decimation": 1,
        "events": [{"time": fault_at, "kind": "fault", "line": "L1", "fraction": 0.95},
                   {"time": fault_at + 0.15, "kind": "clear", "line": "L1", "open_line": True}],
        "controllers": controllers}))
    return str(path)


def test_live_swap_moves_ownership_bumplessly(ros_procs, ros_node, tmp_path):
    """Lockstep (deterministic on a loaded machine): the backstepping damper starts during
    the post-fault swing while the lead-lag owns m_SR, then the lead-lag is SIGKILLed."""
    scenario = _write_scenario(tmp_path, 0.5, [
        {"type": "ac_dc_regulator", "name": "regulator"},
        {"type": "lead_lag_damper", "name": "lead_lag", "preset": "hand_tuned_two_machine"},
        {"type": "backstepping_damper", "name": "damper"}])
    lis = Listener(ros_node)
    procs = start_controllers(ros_procs, scenario, ("regulator", "lead_lag"))
    plant = ros_procs.start("plant", "--scenario", scenario, "--mode", "lockstep", "--duration", "6",
                            "--expect", "regulator,lead_lag", "--min-subscribers", "3")
    ros_node.spin_until(lambda: lis.last_step >= 800, 60, "the post-fault swing")
    procs["damper"] = ros_procs.start(TYPES["damper"], "--scenario", scenario, "--controller", "damper")
    takeover = re.compile(r"step (\d+): UPFC1\.m_sr owner lead_lag -> damper")
    ros_node.spin_until(lambda: takeover.search(ros_procs.log(plant)), 60,
                        "the plant to log that the damper took m_SR over")
    swap_step = int(takeover.search(ros_procs.log(plant)).group(1))
    assert ros_procs.kill(procs["lead_lag"]) == -9
    wait_exit(ros_node, plant, 120, "the plant to finish")
    ros_node.spin_until(lambda: lis.last_step >= 6000, 10, "the last state")
    log = ros_procs.log(plant)
    drop = re.search(r"lockstep: dropped lead_lag at step (\d+)", log)
    assert drop and int(drop.group(1)) >= swap_step  # at the swap step if killed before answering it
    steps, m_sr = lis.series("m_sr")
    _, phi = lis.series("phi_sr")
    assert steps.tolist() == list(range(6001)), "the plant published every step"
    signed = m_sr * np.where(np.cos(phi - math.pi / 2) >= 0, 1.0, -1.0)  # along phi_sr0 = 90 deg
    near = (steps >= swap_step - 20) & (steps <= swap_step + 20)
    jumps = np.abs(np.diff(signed[near]))
    assert jumps.max() < 2e-3, f"applied m_SR jumped by {jumps.max():.2e} at the swap"
    d12 = np.array([lis.states[k].delta[0] - lis.states[k].delta[1] for k in steps])
    first_swing = np.ptp(d12[650:2000])
    last = np.ptp(d12[-1000:])
    assert last < 0.05 * first_swing, f"swing not damped: {last:.4f} rad peak to peak vs {first_swing:.4f}"
    assert np.all(np.isfinite(d12))
    assert "UPFC1.m_sr owner damper -> lead_lag" not in log  # the old owner never took it back


# Real time on a shared 2-core machine: a run can lose 0.5 s of controller CPU at once (seen on a
# quiet machine too: both controllers silent together, then failed safe); rerun, never loosened.
# On a machine too slow for Python controllers at 1 kHz, skipped (test/conftest.py, CPU probe).
@pytest.mark.realtime_graph
@pytest.mark.flaky(reruns=2)
def test_killed_controllers_hold_then_fail_safe_and_restart_bumplessly(ros_procs, ros_node, tmp_path):
    scenario = _write_scenario(tmp_path, 1.5, [
        {"type": "ac_dc_regulator", "name": "regulator"},
        {"type": "lead_lag_damper", "name": "lead_lag", "preset": "hand_tuned_two_machine"}])
    lis = Listener(ros_node)
    procs = start_controllers(ros_procs, scenario, ("regulator", "lead_lag"))
    plant = ros_procs.start("plant", "--scenario", scenario, "--mode", "realtime", "--hold-time", "0.5",
                            "--min-subscribers", "3")
    alive = lambda: ros_procs.check_alive(plant)  # noqa: E731
    from upfc_ros.grid import Simulator
    from upfc_ros.grid.kernel import M_SH, M_SR
    cmd0 = Simulator("two_machine").cmd0
    ros_node.spin_until(lambda: lis.last_step >= 1800, 60, "the post-fault swing", alive)
    assert "fail-safe" not in ros_procs.log(plant), "a live controller was failed safe"
    for name, field, col in (("lead_lag", "m_sr", M_SR), ("regulator", "m_sh", M_SH)):
        assert ros_procs.kill(procs[name]) == -9
        seen = len(ros_procs.log(plant))
        failsafe = re.compile(rf"step (\d+): UPFC1\.{field} fail-safe to [-\d.e]+ \({name} silent for 0.5 s\)")
        ros_node.spin_until(lambda: failsafe.search(ros_procs.log(plant), seen), 20, f"{field} to fail safe", alive)
        safe_step = int(failsafe.search(ros_procs.log(plant), seen).group(1))
        ros_node.spin_until(lambda: lis.last_step >= safe_step + 300, 20, "0.3 s after the fail-safe", alive)
        steps, v = lis.series(field)
        before = steps <= safe_step
        changes = steps[before][1:][np.diff(v[before]) != 0]
        k_last = changes[-1]  # the last value the killed controller set
        held = v[steps == k_last][0]
        assert held != cmd0[0, col], f"{field} was already at its operating point"
        # held for the hold time (500 steps after its last answer), then the operating point
        # (the hold counts from the step its last command answered, a few steps before it landed)
        assert 450 <= safe_step - k_last <= 560, f"{field} failed safe {safe_step - k_last} steps after its last change"
        assert np.all(v[(steps >= k_last) & (steps <= safe_step)] == held)
        assert np.all(v[(steps > safe_step + 1) & (steps <= safe_step + 300)] == cmd0[0, col])
        assert all(np.all(np.isfinite(lis.states[k].delta)) for k in steps[-300:])
        # restarted: takes its channels back bumplessly from the applied (operating-point) value
        seen = len(ros_procs.log(plant))
        procs[name] = ros_procs.start(TYPES[name], "--scenario", scenario, "--controller", name)
        retake = re.compile(rf"step (\d+): UPFC1\.{field} owner - -> {name}")
        ros_node.spin_until(lambda: retake.search(ros_procs.log(plant), seen), 60, f"the restarted {name}", alive)
        first = int(retake.search(ros_procs.log(plant), seen).group(1))
        ros_node.spin_until(lambda: lis.last_step >= first + 50, 10, "50 steps more", alive)
        steps, v = lis.series(field)
        k = np.flatnonzero(steps >= first)[0]
        # no bump: resumed from the applied value. 5 steps on, the control law has moved it
        # by 1e-7-3e-5 here, and once by 1.3e-3 in a repeat run of the suite (real time on
        # a noisy machine; the cause not isolated). A bump is the killed controller's
        # offset, 1.2e-2-1.7e-2 of m_sr.
        assert abs(v[k + 5] - cmd0[0, col]) < 3e-3
    diag = lis.diags[-1]
    assert diag.step > 3000 and diag.overruns <= diag.steps
    assert ros_procs.stop(plant) == 0


SENTINEL = 1234.5678


def _infinite(msg) -> bytes:
    """``msg`` serialized, with the value SENTINEL replaced by +inf: the Python message
    classes refuse to hold an infinity, a C++ or a buggy sender need not."""
    import struct
    from rclpy.serialization import serialize_message
    raw = serialize_message(msg)
    assert raw.count(struct.pack("<d", SENTINEL)) == 1
    return raw.replace(struct.pack("<d", SENTINEL), struct.pack("<d", math.inf))


def _bad_commands(step: int):
    """(description, UpfcCommand or its serialized bytes) pairs the plant must reject."""
    from upfc_ros_msgs.msg import DeviceCommand, UpfcCommand

    def cmd(answers, **dev):
        c = UpfcCommand(source="rogue", answers_step=answers)
        c.devices = [DeviceCommand(**{"device": "UPFC1", "channel_mask": DeviceCommand.M_SR, **dev})]
        return c
    return [
        ("NaN", cmd(step, m_sr=math.nan)),
        ("infinite phase", _infinite(cmd(step, channel_mask=DeviceCommand.PHI_SH, phi_sh=SENTINEL))),
        ("out of range", cmd(step, channel_mask=DeviceCommand.M_SH, m_sh=1.5)),
        ("unknown device", cmd(step, device="UPFC9", m_sr=0.01)),
        ("a step from the past", cmd(step - 200, m_sr=0.01)),  # max age 100 steps
        ("a step not yet published", cmd(step + 100_000, m_sr=0.01)),
        ("empty mask", cmd(step, channel_mask=0, m_sr=0.01)),
        ("unknown mask bit", cmd(step, channel_mask=0x10, m_sr=0.01)),
    ]


def _lockstep_run(ros_procs, ros_node, tmp_path, tag: str, rogue: bool):
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from upfc_ros_msgs.msg import UpfcCommand
    from upfc_ros.grid.trajectory import Trajectory
    lis = Listener(ros_node)
    pub = ros_node.node.create_publisher(UpfcCommand, "/upfc/command",
                                         QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    names = ("regulator", "damper")
    for n, t in (("regulator", "ac_dc_regulator"), ("damper", "lead_lag_damper")):
        ros_procs.start(t, "--scenario", "two_machine_leadlag", "--controller", n)
    npz = tmp_path / f"{tag}.npz"
    plant = ros_procs.start("plant", "--scenario", "two_machine_leadlag", "--mode", "lockstep",
                            "--duration", "5.0", "--expect", ",".join(names), "--min-subscribers", "3",
                            "--max-age-steps", "100", "--trajectory-out", str(npz))
    sent = probes = 0
    if not rogue:  # lockstep needs every state and every answer: reliable both ways
        from rclpy.qos import ReliabilityPolicy as R
        alive = lambda: ros_procs.check_alive(plant)  # noqa: E731
        assert subscription_reliability(ros_node, "/upfc/command", "plant", alive) == R.RELIABLE
        assert subscription_reliability(ros_node, "/grid/state", "damper", alive) == R.RELIABLE
    if rogue:
        ros_node.wait_matched(pub, 30)
        # The writer matching the plant's reader is not the reader matching the writer
        # (discovery on two loaded cores, measured: up to 2 s): until it has, samples are
        # lost, and every command would arrive stale anyway. Probe with a command rejected
        # at any time (it answers a step far ahead) until the plant logs it, then take
        # the number of probes it counted from a diagnostics message the plant sent 500
        # steps after the last probe. (Not the second to arrive after it: this test's
        # diagnostics reader can match late too, and then older messages, counting no
        # probe, arrive together.)
        probe = _bad_commands(10**9)[0][1]
        deadline = time.monotonic() + 30
        while "rejected command from 'rogue'" not in ros_procs.log(plant):
            assert time.monotonic() < deadline, "the plant never took the probe in"
            pub.publish(probe)
            ros_node.spin_for(0.1)
        last_probe = lis.last_step
        ros_node.spin_until(lambda: lis.diags and lis.diags[-1].step > last_probe + 500, 10,
                            "a diagnostics message 500 steps after the last probe")
        probes = lis.diags[-1].rejected_commands
        start = max(lis.last_step, 300)  # a "step from the past" answers start - 200
        assert start < 4400, "the plant took the probe in too late for the bursts"
        for at in (start, start + 200, start + 400):
            ros_node.spin_until(lambda: lis.last_step >= at, 60, f"step {at}")
            for _, c in _bad_commands(lis.last_step):
                pub.publish(c)
                sent += 1
    wait_exit(ros_node, plant, 120, f"the {tag} run")
    ros_node.node.destroy_subscription(lis.state_sub)
    return Trajectory.load(npz), sent, probes, ros_procs.log(plant)


def test_bad_commands_are_rejected_counted_and_change_nothing(ros_procs, ros_node, tmp_path):
    clean, _, _, _ = _lockstep_run(ros_procs, ros_node, tmp_path, "clean", rogue=False)
    ros_procs.stop_all()
    dirty, sent, probes, log = _lockstep_run(ros_procs, ros_node, tmp_path, "dirty", rogue=True)
    assert sent == 24 and probes >= 1
    assert dirty.meta["rejected_commands"] == probes + sent and clean.meta["rejected_commands"] == 0
    for field in ("delta", "omega", "m_sr", "m_sh", "vdc"):
        assert np.array_equal(getattr(clean, field), getattr(dirty, field)), field
    for reason in ("is not finite", "outside [0, 1]", "unknown device 'UPFC9'", "stale: answers step",
                   "which is not published yet", "channel mask is empty or has unknown bits"):
        assert reason in log, reason


def test_realtime_run_publishes_consistent_diagnostics(ros_procs, ros_node):
    from upfc_ros.nodes.plant import parse_closing_line
    from rclpy.qos import ReliabilityPolicy
    lis = Listener(ros_node)
    damper = ros_procs.start(TYPES["lead_lag"], "--case", "two_machine", "--state-reliability", "best_effort",
                             "--rt-priority", "10")
    plant = ros_procs.start("plant", "--case", "two_machine", "--mode", "realtime", "--decimation", "10",
                            "--min-subscribers", "2")
    alive = lambda: ros_procs.check_alive(plant) and ros_procs.check_alive(damper)  # noqa: E731
    # real time: the freshest state and the latest command, no acknowledgements
    assert subscription_reliability(ros_node, "/upfc/command", "plant", alive) == ReliabilityPolicy.BEST_EFFORT
    assert (subscription_reliability(ros_node, "/grid/state", "lead_lag_damper", alive)
            == ReliabilityPolicy.BEST_EFFORT)
    # every thread of each process, its DDS threads included, under SCHED_FIFO, the plant's above
    if may_use_fifo():
        assert thread_scheduling(plant.pid) == {(os.SCHED_FIFO, 50)}
        assert thread_scheduling(damper.pid) == {(os.SCHED_FIFO, 10)}
    else:
        for proc in (plant, damper):
            assert "no SCHED_FIFO priority" in ros_procs.log(proc)
    t0 = time.monotonic()
    ros_node.spin_until(lambda: time.monotonic() - t0 > 20.0, 30, "20 s of real time", alive)
    assert ros_procs.stop(plant) == 0
    d = lis.diags
    assert len(d) >= 15, f"{len(d)} diagnostics in 20 s (about 1 Hz expected)"
    steps = np.array([x.steps for x in d])
    assert np.all(np.diff(steps) > 0) and all(x.step == x.steps for x in d)
    assert all(x.mode == "realtime" and 0 <= x.overruns <= x.steps for x in d)
    rtf = np.array([x.real_time_factor for x in d[1:]])
    # each RTF is the sim time advanced over the wall time since the previous message
    span = (steps[-1] - steps[1]) * 1e-3
    assert np.all((rtf > 0) & (rtf < 3)) and span > 5.0
    # the damper answers every published state (every 10 steps): latencies are measured
    lat = np.array([(x.command_latency_p50, x.command_latency_p99) for x in d[-5:]])
    assert np.all(np.isfinite(lat)) and np.all((0 < lat[:, 0]) & (lat[:, 0] <= lat[:, 1]) & (lat[:, 1] < 0.5))
    # Rejections are counted consistently; the damper's commands are well formed, so one
    # can be rejected only for coming too late (once its process stalled 0.23 s on this
    # machine: a timing fact, not a fault of the graph).
    rejected = np.array([x.rejected_commands for x in d])
    assert np.all(np.diff(rejected) >= 0)
    assert all(x.last_rejection == "" or x.last_rejection.startswith("lead_lag_damper: late: ") for x in d)
    final = parse_closing_line(ros_procs.log(plant))
    assert final, "the plant's closing line"
    assert final["steps"] >= steps[-1] and final["overruns"] >= d[-1].overruns
    assert final["rejected"] >= rejected[-1]
    # at most one accepted command per published state, and nearly every state answered
    # (a stall of the damper costs the states it slept through)
    assert 0.9 * final["steps"] / 10 <= final["commands"] <= final["steps"] / 10 + 1
    assert final["p50_ms"] <= final["p99_ms"] < 500
    print(f"realtime 20 s: median RTF {np.median(rtf):.3f}, overruns {final['overruns']:.0f} of {final['steps']:.0f} steps")


@pytest.mark.parametrize("exe, args, message", [
    ("plant", ["--ros-args", "-p", "rt_priority:=200"],
     "plant: rt_priority must be 0 (normal scheduling) or a SCHED_FIFO priority 1-99, not 200"),
    ("plant", ["--compose"],
     "plant: parameter compose needs a scenario (--scenario NAME): the composed controllers are its entries"),
    ("plant", ["--ros-args", "-p", "mode:=fast"], "plant: parameter mode must be realtime or lockstep, not 'fast'"),
    ("plant", ["--scenario", "nope"], "plant: nope: scenario: no such scenario file; known: "),
    ("lead_lag_damper", ["--scenario", "two_machine_hybrid", "--controller", "nope"],
     "two_machine_hybrid.yaml: controllers: no lead_lag_damper entry named 'nope'; entries: regulator"),
    ("lead_lag_damper", ["--ros-args", "-p", "state_reliability:=sometimes"],
     "lead_lag_damper: parameter state_reliability must be reliable or best_effort, not 'sometimes'"),
])
def test_a_bad_parameter_value_stops_the_node_with_one_line_that_names_it(ros_procs, exe, args, message):
    proc = ros_procs.start(exe, *args)
    assert proc.wait(60) == 2
    log = ros_procs.log(proc)
    assert message in log and "Traceback" not in log


class StateSource:
    """Publishes the default scenario's state 0 (and estimates) to a controller under test,
    and collects its commands."""

    def __init__(self, ros_node):
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from upfc_ros_msgs.msg import GridState, ParameterEstimate, UpfcCommand

        from upfc_ros.grid import Simulator
        from upfc_ros import convert
        from upfc_ros.scenario import load_scenario
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        snap = Simulator(load_scenario("two_machine_hybrid").case).snapshot()
        self.state = convert.StateMessage(snap).fill(snap)
        self.dt = load_scenario("two_machine_hybrid").case.dt
        self.commands: list[tuple[float, object]] = []
        self.state_pub = ros_node.node.create_publisher(GridState, "/grid/state", qos)
        self.est_pub = ros_node.node.create_publisher(ParameterEstimate, "/upfc/estimate", qos)
        self.cmd_sub = ros_node.node.create_subscription(
            UpfcCommand, "/upfc/command", lambda m: self.commands.append((time.monotonic(), m)), qos)
        self._PE = ParameterEstimate

    def state_at(self, step: int):
        """State 0's values stamped as step ``step`` (what a controller answers is the step)."""
        import copy
        msg = copy.copy(self.state)
        msg.step, msg.sim_time = step, step * self.dt
        return msg

    def estimate(self, step: int):
        self.est_pub.publish(self._PE(answers_step=step, machine="G1", psi2_hat=0.0, source="estimator"))


def _waiting_damper(ros_procs, ros_node):
    src = StateSource(ros_node)
    proc = ros_procs.start("backstepping_damper", "--scenario", "two_machine_hybrid", "--controller", "damper",
                           "--wait-estimate")
    ros_node.wait_matched(src.state_pub, 30, procs=lambda: ros_procs.check_alive(proc))
    ros_node.wait_matched(src.est_pub, 30, procs=lambda: ros_procs.check_alive(proc))
    ros_node.wait_matched(src.cmd_sub, 30, procs=lambda: ros_procs.check_alive(proc))
    ros_node.spin_for(0.5)  # and the damper's side of each match (DDS matches each side on its own)
    return src, proc


def test_a_waiting_damper_holds_its_first_state_until_it_hears_the_estimator(ros_procs, ros_node):
    """Through DDS an estimate sent before the damper's reader matched is lost; the
    damper's first state waits for the estimator (a damper that ran on without it was
    the cause of a bag recording off the in-process run by 3e-4 deg), and a re-published
    state is answered again with the same command."""
    src, proc = _waiting_damper(ros_procs, ros_node)
    src.state_pub.publish(src.state_at(0))
    ros_node.spin_for(0.3)
    assert src.commands == [], "answered its first state before hearing the estimator"
    heard = time.monotonic()
    src.estimate(0)
    ros_node.spin_until(lambda: src.commands, 5, "the answer once the estimator is heard")
    assert src.commands[0][0] - heard < 0.3  # at once, not after the 0.5 s watchdog
    assert src.commands[0][1].answers_step == 0 and src.commands[0][1].source == "damper"
    src.state_pub.publish(src.state)  # the lockstep plant repeats state 0 until all answered
    ros_node.spin_until(lambda: len(src.commands) >= 2, 5, "the answer to the repeated state")
    assert src.commands[1][1] == src.commands[0][1]
    assert "missing" not in ros_procs.log(proc)


def test_a_waiting_damper_without_an_estimator_goes_on_after_its_waits(ros_procs, ros_node):
    """The first state waits FIRST_ESTIMATE_WAIT for the estimator (longer than DDS's late
    matches), only the newest state waits meanwhile, and once the estimator has been
    heard a state at which the damper runs (from its start, 0.65 s: step 650, the step
    its answers declared) waits ESTIMATE_WAIT for the estimate answering the step before."""
    from upfc_ros.nodes.controller import ESTIMATE_WAIT, FIRST_ESTIMATE_WAIT
    src, proc = _waiting_damper(ros_procs, ros_node)
    sent = time.monotonic()
    src.state_pub.publish(src.state_at(0))
    ros_node.spin_for(0.2)
    src.state_pub.publish(src.state_at(3))  # in real time newer states come during the wait
    ros_node.spin_until(lambda: src.commands, FIRST_ESTIMATE_WAIT + 5, "the answer after the first wait")
    assert FIRST_ESTIMATE_WAIT - 0.05 < src.commands[0][0] - sent < FIRST_ESTIMATE_WAIT + 1.0
    ros_node.spin_for(0.3)
    assert [c.answers_step for _, c in src.commands] == [3]   # the newest state, once
    assert f"no estimator heard after {FIRST_ESTIMATE_WAIT:g} s; going on" in ros_procs.log(proc)
    assert src.commands[0][1].next_step == 650
    src.estimate(649)
    ros_node.spin_for(0.2)
    src.state_pub.publish(src.state_at(650))  # the estimate answering 649 is there: at once
    ros_node.spin_until(lambda: len(src.commands) >= 2, 2, "the answer to state 650")
    assert src.commands[1][1].answers_step == 650 and src.commands[1][1].devices  # it started
    sent = time.monotonic()
    src.state_pub.publish(src.state_at(651))  # the estimate answering 650 never comes
    ros_node.spin_until(lambda: len(src.commands) >= 3, ESTIMATE_WAIT + 5, "the answer to state 651")
    assert ESTIMATE_WAIT - 0.05 < src.commands[2][0] - sent < ESTIMATE_WAIT + 1.0
    assert src.commands[2][1].answers_step == 651
    assert f"estimate for the previous state missing after {ESTIMATE_WAIT:g} s; going on" in ros_procs.log(proc)


# Real time on a shared 2-core machine: a run can lose 0.5 s of controller CPU at once (seen on a
# quiet machine too: both controllers silent together, then failed safe); rerun, never loosened.
# On a machine too slow for Python controllers at 1 kHz, skipped (test/conftest.py, CPU probe).
@pytest.mark.realtime_graph
@pytest.mark.flaky(reruns=2)
def test_a_composed_plant_in_real_time_warns_and_still_serves_its_controllers(ros_procs):
    from upfc_ros.nodes.plant import parse_closing_line
    plant = ros_procs.start("plant", "--scenario", "two_machine_leadlag", "--compose", "--mode", "realtime",
                            "--duration", "2", "--rt-priority", "0")
    assert plant.wait(60) == 0, ros_procs.log(plant)
    log = ros_procs.log(plant)
    assert "composed: ['regulator', 'damper'] run in this process" in log
    assert "composed in real time: one thread serves the plant's schedule and every controller" in log
    final = parse_closing_line(log)
    assert final and abs(final["steps"] - 2000) <= 1   # 2 s at 1 ms (timed from step 1)
    # both controllers answer within the process: about one command each per state
    assert 0.5 * 2 * 2000 <= final["commands"] <= 2 * 2000 + 2, final
