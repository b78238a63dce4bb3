#!/usr/bin/env python3
"""Speed of the live graph: lockstep steps per second and real-time overruns/latency.

Runs real processes (``ros2 run upfc_ros ...``) on a private ROS domain:

1. lockstep, ``two_machine_leadlag`` (plant + AC/DC regulator + lead-lag damper, all at
   1 ms) for ``--lockstep-seconds`` of sim time, and as the baseline in the same run the
   plant alone in lockstep (publishing every step, nobody to wait for); prints the
   steps per second from the plant's closing line, repeated ``--repeats`` times, medians;
2. real time, the same plant and controllers at 1 kHz for ``--realtime-seconds`` of wall
   time; prints overruns (share of steps) and the command latency p50/p99 from the last
   ``/grid/diagnostics`` (publication of a state to the arrival of the command answering it).

Usage: ``. .venv/bin/activate && python bench/bench_graph.py [--realtime-seconds 60]``.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

CLOSING = re.compile(r"(\d+) steps .* after step 0: (\d+) steps/s, real-time factor ([\d.]+), (\d+) overruns")


def start(args: list[str], log: Path) -> subprocess.Popen:
    return subprocess.Popen(["ros2", "run", "upfc_ros", *args], stdout=open(log, "w"),
                            stderr=subprocess.STDOUT, start_new_session=True)


def stop(procs: list[subprocess.Popen]) -> None:
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
    for p in procs:
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)


def lockstep(tmp: Path, seconds: float, controllers: bool) -> int:
    procs = []
    extra = []
    if controllers:
        for exe, name in (("ac_dc_regulator", "regulator"), ("lead_lag_damper", "damper")):
            procs.append(start([exe, "--scenario", "two_machine_leadlag", "--controller", name],
                               tmp / f"{name}.log"))
        extra = ["--expect", "regulator,damper", "--min-subscribers", "2"]
    plant = start(["plant", "--scenario", "two_machine_leadlag", "--mode", "lockstep",
                   "--duration", str(seconds), *extra], tmp / "plant.log")
    plant.wait(600)
    stop(procs)
    m = CLOSING.search((tmp / "plant.log").read_text())
    if not m:
        raise RuntimeError(f"no closing line in {tmp / 'plant.log'}")
    return int(m.group(2))


def realtime(tmp: Path, seconds: float) -> dict:
    import rclpy
    from upfc_ros_msgs.msg import PlantDiagnostics
    procs = [start([exe, "--scenario", "two_machine_leadlag", "--controller", name], tmp / f"rt_{name}.log")
             for exe, name in (("ac_dc_regulator", "regulator"), ("lead_lag_damper", "damper"))]
    procs.append(start(["plant", "--scenario", "two_machine_leadlag", "--mode", "realtime",
                        "--min-subscribers", "2"], tmp / "rt_plant.log"))
    rclpy.init()
    node = rclpy.create_node("bench_graph")
    diags = []
    node.create_subscription(PlantDiagnostics, "/grid/diagnostics", diags.append, 10)
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds + 5:
        rclpy.spin_once(node, timeout_sec=0.1)
    node.destroy_node()
    rclpy.shutdown()
    stop(procs)
    d = [x for x in diags if x.steps > 0]
    if len(d) < 2:
        raise RuntimeError("no diagnostics received")
    last = d[-1]
    return {"steps": last.steps, "overruns": last.overruns, "p50": last.command_latency_p50,
            "p99": last.command_latency_p99, "rtf": statistics.median(x.real_time_factor for x in d[1:])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lockstep-seconds", type=float, default=5.0, help="sim s per lockstep run (default 5)")
    ap.add_argument("--realtime-seconds", type=float, default=60.0, help="wall s of the real-time run (default 60)")
    ap.add_argument("--repeats", type=int, default=3, help="lockstep repeats, median reported (default 3)")
    args = ap.parse_args()
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))
    tmp = Path(tempfile.mkdtemp(prefix="bench-graph-"))
    alone = [lockstep(tmp, args.lockstep_seconds, False) for _ in range(args.repeats)]
    graph = [lockstep(tmp, args.lockstep_seconds, True) for _ in range(args.repeats)]
    a, g = statistics.median(alone), statistics.median(graph)
    print(f"lockstep, plant alone (baseline):       {a:7.0f} steps/s ({a / 1000:.2f}x real time)  runs {alone}")
    print(f"lockstep, plant + regulator + lead-lag: {g:7.0f} steps/s ({g / 1000:.2f}x real time)  runs {graph}")
    print(f"ratio graph/baseline: {g / a:.3f}")
    if args.realtime_seconds > 0:
        r = realtime(tmp, args.realtime_seconds)
        print(f"real time {args.realtime_seconds:g} s at 1 kHz, plant + regulator + lead-lag: "
              f"{r['steps']} steps, {r['overruns']} overruns ({100 * r['overruns'] / r['steps']:.2f} %), "
              f"median RTF {r['rtf']:.3f}, command latency p50 {r['p50'] * 1e3:.2f} ms, p99 {r['p99'] * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
