#!/usr/bin/env python3
"""Speed of the live graph: lockstep steps per second and real-time overruns/latency.

Runs real processes (``ros2 run upfc_ros ...``) on a private ROS domain:

1. lockstep, ``two_machine_leadlag`` (plant + AC/DC regulator + lead-lag damper, all at
   1 ms) for ``--lockstep-seconds`` of sim time, and as the baseline in the same run the
   plant alone in lockstep (publishing every step, nobody to wait for); prints the
   steps per second from the plant's closing line, repeated ``--repeats`` times, medians;
   and the same graph composed in one process (``plant --compose``: the controllers as
   nodes of the plant's process, one executor, one thread);
2. real time, the same plant and controllers at 1 kHz for ``--realtime-seconds`` of sim
   time; prints the real-time factor, the overruns (share of steps) and the command
   latency p50/p99 over the whole run (publication of a state to the plant taking in the
   command answering it) from the plant's closing line;
3. the baselines of that real-time figure, in the same command: the plant alone in real
   time (no subscriber, nothing to wait for) for ``--alone-seconds``, whose overruns are
   what this machine's wake-ups cost a 1 ms loop doing nothing but its own step; and how
   late this machine wakes a thread that sleeps to the same absolute 1 ms schedule as
   the plant (under SCHED_FIFO where permitted, as the plant). A command's round trip
   crosses four such wake-ups (the DDS receive thread and the executor, in the
   controller and back in the plant), so their tail bounds the latency's.

Usage: ``. .venv/bin/activate && python bench/bench_graph.py [--realtime-seconds 60]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from upfc_ros.orchestration import processes
from upfc_ros.orchestration.graph import graph_commands, ros2_run
from upfc_ros.nodes.plant import parse_closing_line
from upfc_ros.scenario import load_scenario

SCENARIO = "two_machine_leadlag"  # plant + AC/DC regulator + lead-lag damper, all at 1 ms


def run_graph(tmp: Path, mode: str, seconds: float, controllers: bool, compose: bool = False) -> dict[str, float]:
    """Run ``two_machine_leadlag``'s plant (and its regulator and lead-lag, composed in the
    plant's process with ``compose``) for ``seconds`` of sim time in ``mode``, started as
    ``upfc-ros launch`` starts them (:func:`~upfc_ros.orchestration.graph.graph_commands`);
    return the figures of the plant's closing line."""
    sc = load_scenario(SCENARIO)
    if not controllers:
        sc = dataclasses.replace(sc, controllers=())
    procs = {name: processes.start(ros2_run(exe) + args, tmp / f"{mode}_{name}.log")
             for name, exe, args in graph_commands(sc, mode, seconds, decimation=1, compose=compose)}
    plant = procs.pop("plant")
    plant.wait(600)
    processes.stop_all(procs.values())
    log = tmp / f"{mode}_plant.log"
    figures = parse_closing_line(log.read_text())
    if figures is None:
        raise RuntimeError(f"no closing line in {log}")
    return figures


def wake_lateness(seconds: float, period: float = 1e-3) -> np.ndarray:
    """Lateness (s) of each wake-up of this process's thread sleeping to the absolute
    schedule ``t0 + k * period`` for ``seconds``, as the plant's loop does in real time
    (under the plant's SCHED_FIFO priority when the privilege exists, else normal
    scheduling)."""
    from upfc_ros.nodes._common import PLANT_PRIORITY, process_priority
    process_priority(PLANT_PRIORITY)
    n = int(round(seconds / period))
    late = np.empty(n)
    t0 = time.monotonic()
    for k in range(n):
        target = t0 + (k + 1) * period
        delay = target - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        late[k] = time.monotonic() - target
    process_priority(0)
    return late


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lockstep-seconds", type=float, default=5.0, help="sim s per lockstep run (default 5)")
    ap.add_argument("--realtime-seconds", type=float, default=60.0, help="s of the real-time run (default 60)")
    ap.add_argument("--alone-seconds", type=float, default=20.0,
                    help="s of the real-time run of the plant alone after the graph's (default 20, 0: skip)")
    ap.add_argument("--wake-seconds", type=float, default=20.0,
                    help="s of the wake-up lateness baseline after the real-time run (default 20, 0: skip)")
    ap.add_argument("--repeats", type=int, default=3, help="lockstep repeats, median reported (default 3)")
    args = ap.parse_args()
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))
    tmp = Path(tempfile.mkdtemp(prefix="bench-graph-"))
    alone = [int(run_graph(tmp, "lockstep", args.lockstep_seconds, False)["steps_per_s"]) for _ in range(args.repeats)]
    graph = [int(run_graph(tmp, "lockstep", args.lockstep_seconds, True)["steps_per_s"]) for _ in range(args.repeats)]
    composed = [int(run_graph(tmp, "lockstep", args.lockstep_seconds, True, compose=True)["steps_per_s"])
                for _ in range(args.repeats)]
    a, g, c = statistics.median(alone), statistics.median(graph), statistics.median(composed)
    print(f"lockstep, plant alone (baseline):       {a:7.0f} steps/s ({a / 1000:.2f}x real time)  runs {alone}")
    print(f"lockstep, plant + regulator + lead-lag: {g:7.0f} steps/s ({g / 1000:.2f}x real time)  runs {graph}")
    print(f"  the same, composed in one process:    {c:7.0f} steps/s ({c / 1000:.2f}x real time)  runs {composed}")
    print(f"ratio to the baseline: {g / a:.3f} (processes), {c / a:.3f} (composed)")
    if args.realtime_seconds > 0:
        f = run_graph(tmp, "realtime", args.realtime_seconds, True)
        steps, overruns = int(f["steps"]), int(f["overruns"])
        print(f"real time {args.realtime_seconds:g} s at 1 kHz, plant + regulator + lead-lag: "
              f"{steps} steps, {overruns} overruns ({100 * overruns / steps:.2f} %), RTF {f['rtf']:.3f}, "
              f"command latency p50 {f['p50_ms']:.2f} ms, p99 {f['p99_ms']:.2f} ms")
    if args.alone_seconds > 0:
        f = run_graph(tmp, "realtime", args.alone_seconds, False)
        steps, overruns = int(f["steps"]), int(f["overruns"])
        print(f"baseline, the plant alone in real time for {args.alone_seconds:g} s: {steps} steps, "
              f"{overruns} overruns ({100 * overruns / steps:.2f} %), RTF {f['rtf']:.3f}")
    if args.wake_seconds > 0:
        late = wake_lateness(args.wake_seconds) * 1e3
        p50, p99, p999 = np.percentile(late, [50, 99, 99.9])
        print(f"baseline, one thread sleeping to a 1 ms schedule for {args.wake_seconds:g} s: wakes late by "
              f"p50 {p50:.3f} ms, p99 {p99:.3f} ms, p99.9 {p999:.3f} ms, max {late.max():.3f} ms; "
              f"{100 * np.mean(late > 0.5):.2f} % of wake-ups later than 0.5 ms")


if __name__ == "__main__":
    main()
