#!/usr/bin/env python3
"""Soak of the live graph (issue 16): ``--cycles`` SIGKILL + restart cycles of each
controller in one run of ``two_machine_leadlag`` (plant + AC/DC regulator + lead-lag
damper, real processes started as ``upfc-ros launch --mode MODE`` starts them; real time
by default, ``--mode lockstep`` for a run that the machine's load cannot starve).

A cycle: for each controller in turn, SIGKILL its process group and start it again (the
restarts overlap); then wait until the plant's diagnostics name each the owner of its
channels again (the channels held for ``--hold-time`` s of sim time, then failed safe to
the operating point, then taken back). Throughout, a watcher node in this process takes every ``/grid/state`` (best
effort, as the real-time controllers do; in bulk, under SCHED_FIFO ``WATCHER_PRIORITY``
below the controllers' where permitted, so that the machine's other load does not
starve the instrument) and ``/grid/diagnostics``. Reports:

- plant stalls beyond the hold time (goal 0): a gap between the source timestamps (the
  plant's wall clock when it published) of two states received in a row, less the
  nominal time of the steps between them that the watcher lost, longer than
  ``--hold-time`` (lockstep: longer than the plant's waits for the silent controllers,
  ``LOCKSTEP_TIMEOUT`` = 1 s for each in turn, plus the hold time); and the ``LONGEST``
  longest gaps with the step after each. A state published again (the lockstep plant
  repeats state 0 until the scenario's controllers joined) counts as the plant alive, so
  the start-up wait is no gap;
- non-finite states (goal 0): states with a NaN or inf in any float field, and the
  plant's ``diverged`` events on ``/grid/executed_events`` (a diverged run stops
  stepping: the soak ends there, with the cycles done);
- plant RSS growth (goal < 10 MB): VmRSS after the first cycle of every controller
  (allocations of the first join done) to the end, and from the plant's start;
- cycles whose controller did not take its channels back within ``--retake-timeout`` s,
  the retake times (median, max), commands the plant rejected.

Usage: ``. .venv/bin/activate && python bench/bench_soak.py [--cycles 200]``; a short
run (``--cycles 10``) is ``test/integration/test_soak.py``.
"""

from __future__ import annotations

import argparse
import heapq
import json
import math
import os
import signal
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

SCENARIO = "two_machine_leadlag"
LOCKSTEP_TIMEOUT = 1.0  # s: the plant's --lockstep-timeout default
LONGEST = 5  # the longest gaps reported, with the step after each
WATCHER_PRIORITY = 5  # SCHED_FIFO of this process: below the controllers' (10) and the plant's (50)
GOALS = {"stalls": 0, "non_finite_states": 0, "diverged_events": 0, "rss_growth_mb": 10.0, "not_retaken": 0}


def rss_mb(pid: int) -> float:
    """Resident set size of process ``pid`` (MB), from /proc."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError(f"no VmRSS for process {pid}")


class Watch:
    """The watcher's view: every state's source time and finiteness, the newest diagnostics."""

    def __init__(self, node, hold_time: float, dt: float) -> None:
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from rclpy.serialization import deserialize_message
        from upfc_ros_msgs.msg import GridEvent, GridState, PlantDiagnostics

        from upfc_ros import topics as T
        self.hold_ns, self.dt_ns = int(hold_time * 1e9), int(dt * 1e9)
        self.lock = threading.Lock()
        self.states = self.lost = self.stalls = self.non_finite = 0
        self.longest: list[tuple[int, int]] = []  # min-heap of the LONGEST longest (gap ns, step)
        self.last: tuple[int, int] | None = None  # (step, source time ns)
        self.diag = None
        self.diverged: list[str] = []
        self._deserialize = lambda data: deserialize_message(data, GridState)
        self.state_sub = node.create_subscription(
            GridState, T.STATE.name, self.on_state, QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT),
            raw=True)
        node.create_subscription(PlantDiagnostics, T.DIAGNOSTICS.name, self.on_diag, T.DIAGNOSTICS.qos(reader=True))
        node.create_subscription(GridEvent, T.EXECUTED_EVENTS.name, self.on_event, T.EXECUTED_EVENTS.qos(reader=True))

    def on_state(self, data: bytes, info: dict) -> None:
        from upfc_ros.graph_inspect import take
        self.add_state(data, info)
        while (got := take(self.state_sub)) is not None:  # the rest of the burst, no executor round each
            self.add_state(*got)

    def add_state(self, data: bytes, info: dict) -> None:
        msg = self._deserialize(data)
        src = int(info["source_timestamp"])
        finite = all(math.isfinite(v) for name in ("bus_voltage", "bus_angle", "delta", "omega", "pe", "pm",
                                                     "eq_prime", "efd", "vt", "vdc", "m_sh", "phi_sh", "m_sr",
                                                     "phi_sr", "p_sh", "p_sr", "q_sh", "p_line", "q_line")
                     for v in getattr(msg, name)) and math.isfinite(msg.sim_time)
        with self.lock:
            self.states += 1
            self.non_finite += not finite
            if self.last is not None and msg.step > self.last[0]:
                lost = msg.step - self.last[0] - 1
                gap = src - self.last[1] - lost * self.dt_ns  # less the steps lost by the watcher
                self.stalls += gap > self.hold_ns
                self.lost += lost
                heapq.heappush(self.longest, (gap, int(msg.step)))
                if len(self.longest) > LONGEST:
                    heapq.heappop(self.longest)
            if self.last is None or msg.step >= self.last[0]:
                # a state published again (the lockstep plant repeats state 0 until the
                # scenario's controllers joined) is the plant alive: the start-up wait is no stall
                self.last = (msg.step, src)

    @property
    def max_gap_ns(self) -> int:
        return max(self.longest)[0] if self.longest else 0

    def on_diag(self, msg) -> None:
        with self.lock:
            self.diag = msg

    def on_event(self, msg) -> None:
        if msg.kind == "diverged":
            with self.lock:
                self.diverged.append(f"{msg.time:.3f} s: {msg.detail}")

    def owners(self, after_step: int) -> tuple[dict[str, str], int] | None:
        """``({channel: owner}, rejected commands)`` of the newest diagnostics if it is of a
        step after ``after_step``, else None."""
        with self.lock:
            d = self.diag
            if d is None or d.step <= after_step:
                return None
            return dict(zip(d.channel_names, d.channel_owners)), int(d.rejected_commands)

    def step(self) -> int:
        with self.lock:
            return self.last[0] if self.last else 0


def soak(cycles: int, hold_time: float = 0.1, retake_timeout: float = 60.0, logdir: Path | None = None,
         progress=None, mode: str = "realtime") -> dict:
    """Run the soak (see the module docstring); its figures as a dict."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from upfc_ros.nodes._common import process_priority
    from upfc_ros.orchestration.graph import graph_commands
    from upfc_ros.orchestration.readiness import plant_ready
    from upfc_ros.orchestration.record_run import Processes, wait_ready
    from upfc_ros.scenario import load_scenario

    sc = load_scenario(SCENARIO)
    procs = Processes(Path(logdir or tempfile.mkdtemp(prefix="bench-soak-")))
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node(f"_upfc_ros_soak_{os.getpid()}", context=context)
    waits = LOCKSTEP_TIMEOUT * len(sc.controllers) if mode == "lockstep" else 0.0  # all killed at once
    watch = Watch(node, hold_time + waits, sc.case.dt)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    priority = process_priority(WATCHER_PRIORITY) or f"SCHED_FIFO {WATCHER_PRIORITY}"
    os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))  # this thread starts the nodes: they inherit it
    cmds = {name: (exe, args) for name, exe, args in graph_commands(sc, mode, 0.0, 1)}
    controllers = [n for n in cmds if n != "plant"]
    retakes: list[float] = []
    not_retaken: list[str] = []
    t0 = time.monotonic()
    done = 0
    # a diagnostics message names the restarted process only once it is of a step past the
    # killed one's hold (its channels failed safe by then): 1.5 hold times after the kill
    past_hold = int(1.5 * hold_time / sc.case.dt) + 10

    def start(name: str):
        exe, args = cmds[name]
        return procs.start(name, exe, *args, *(("--hold-time", str(hold_time)) if name == "plant" else ()))

    try:
        plant = start("plant")
        wait_ready(procs, "plant", plant_ready())
        rss_start = rss_mb(plant.pid)
        for name in controllers:
            start(name)

        def retaken(name: str, after_step: int) -> float:
            """Wall s until diagnostics of a step past ``after_step`` name ``name`` the owner
            of a channel (NaN: not within the retake timeout), from now."""
            since = time.monotonic()
            while time.monotonic() < since + retake_timeout:
                seen = watch.owners(after_step)
                if seen and name in seen[0].values():
                    return time.monotonic() - since
                if plant.poll() is not None:
                    raise RuntimeError(f"the plant exited with {plant.returncode}:\n{procs.log('plant')[-3000:]}")
                if watch.diverged:
                    return math.nan
                time.sleep(0.05)
            return math.nan

        for name in controllers:  # the first start: each takes its channels
            if math.isnan(retaken(name, 0)):
                raise RuntimeError(f"{name} never took its channels:\n{procs.log(name)[-3000:]}")
        rss_base = None
        for i in range(cycles):
            killed_at = {}
            for name in controllers:  # one after the other, their restarts overlapping
                procs.signal(name, signal.SIGKILL)
                killed_at[name] = watch.step()
                start(name)
            for name in controllers:
                dt = retaken(name, killed_at[name] + past_hold)
                (not_retaken.append(f"cycle {i + 1}: {name}") if math.isnan(dt) else retakes.append(dt))
            done = i + 1
            if watch.diverged:
                break
            if rss_base is None:
                rss_base = rss_mb(plant.pid)
            if progress:
                progress(i + 1, watch)
        rss_end = rss_mb(plant.pid)
        seen = watch.owners(-1)
        rejected = seen[1] if seen else -1
        plant_alive = plant.poll() is None
    finally:
        procs.stop_all()
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()
        spinner.join(5)
    with watch.lock:
        return {"cycles": done, "cycles_asked": cycles, "mode": mode, "controllers": controllers,
                "hold_time_s": hold_time, "stall_threshold_s": watch.hold_ns / 1e9,
                "wall_s": time.monotonic() - t0, "states": watch.states, "states_lost_by_watcher": watch.lost,
                "stalls": watch.stalls, "max_gap_ms": watch.max_gap_ns / 1e6,
                "longest_gaps": [{"step": k, "gap_ms": g / 1e6} for g, k in sorted(watch.longest, reverse=True)],
                "non_finite_states": watch.non_finite, "diverged_events": len(watch.diverged),
                "diverged": watch.diverged, "not_retaken": len(not_retaken), "not_retaken_cycles": not_retaken,
                "retake_median_s": statistics.median(retakes) if retakes else math.nan,
                "retake_max_s": max(retakes) if retakes else math.nan, "rejected_commands": rejected,
                "plant_alive": plant_alive, "watcher_scheduling": priority, "rss_start_mb": rss_start, "rss_after_first_cycle_mb": rss_base,
                "rss_end_mb": rss_end, "rss_growth_mb": rss_end - (rss_base if rss_base is not None else rss_start),
                "logs": str(procs.logdir)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cycles", type=int, default=200, help="kill/restart cycles of each controller (default 200)")
    ap.add_argument("--hold-time", type=float, default=0.1,
                    help="the plant's --hold-time (s of sim time, default 0.1: the plant's default)")
    ap.add_argument("--retake-timeout", type=float, default=60.0,
                    help="wall s a restarted controller may take to own its channels again (default 60)")
    ap.add_argument("--mode", choices=("realtime", "lockstep"), default="realtime",
                    help="the graph's mode (default realtime)")
    ap.add_argument("--json", metavar="PATH", help="also write the figures as JSON to PATH")
    ap.add_argument("--udp", action="store_true",
                    help="carry the graph over UDP only (discovery range SUBNET, FASTDDS_BUILTIN_TRANSPORTS=UDPv4) "
                         "instead of the LOCALHOST default, where rmw_fastrtps always adds shared memory")
    args = ap.parse_args()
    if args.udp:
        os.environ.update(ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET", FASTDDS_BUILTIN_TRANSPORTS="UDPv4")
        transport = "UDP only"
    else:
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        transport = "LOCALHOST: shared memory"
    os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))
    print(f"soak: {args.cycles} SIGKILL + restart cycles of each controller of {SCENARIO} ({args.mode}, {transport}, "
          f"hold time {args.hold_time:g} s); load average {os.getloadavg()[0]:.1f}", flush=True)
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):  # stop the graph on the way out (SIGINT
        signal.signal(sig, lambda s, _: sys.exit(128 + s))  # too: a shell ignores it in a background job)

    def progress(i: int, w: Watch) -> None:
        if i % 10 == 0 or i == args.cycles:
            print(f"  cycle {i}: {w.states} states, {w.stalls} stalls, longest gap {w.max_gap_ns / 1e6:.1f} ms, "
                  f"load average {os.getloadavg()[0]:.1f}", flush=True)

    r = soak(args.cycles, args.hold_time, args.retake_timeout, progress=progress, mode=args.mode)
    print(f"{r['cycles']} of {r['cycles_asked']} cycles of {', '.join(r['controllers'])} in {r['wall_s']:.0f} s wall; "
          f"{r['states']} states seen ({r['states_lost_by_watcher']} lost by the best-effort watcher)")
    longest = ", ".join(f"{g['gap_ms']:.0f} ms (before step {g['step']})" for g in r["longest_gaps"])
    print(f"  plant stalls beyond {r['stall_threshold_s'] * 1e3:g} ms: {r['stalls']} (goal 0); "
          f"longest gaps between states {longest}")
    print(f"  non-finite states: {r['non_finite_states']} (goal 0); diverged events: {r['diverged_events']}")
    print(f"  plant RSS: {r['rss_start_mb']:.1f} MB at start, {r['rss_after_first_cycle_mb'] or math.nan:.1f} MB after the "
          f"first cycle, {r['rss_end_mb']:.1f} MB at the end: growth {r['rss_growth_mb']:+.2f} MB (goal < 10)")
    print(f"  retakes: median {r['retake_median_s']:.2f} s, max {r['retake_max_s']:.2f} s wall; not retaken: "
          f"{r['not_retaken']} {r['not_retaken_cycles'][:5]}; rejected commands {r['rejected_commands']}; "
          f"plant alive at the end: {r['plant_alive']}; load average {os.getloadavg()[0]:.1f}")
    if args.json:
        Path(args.json).write_text(json.dumps({**r, "transport": transport}, indent=1))
    ok = r["cycles"] == r["cycles_asked"] and all(r[k] <= v if isinstance(v, float) else r[k] == v
                                                  for k, v in GOALS.items())
    print("goals met" if ok else "GOALS NOT MET", flush=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
