#!/usr/bin/env python3
"""The 1 ms path of the live graph against its targets (docs/graph.md, "Measured"), each
figure beside a baseline measured in the same command; medians and ratios.

Real processes (``ros2 run upfc_ros ...``, started as ``upfc-ros launch`` starts them)
on a private ROS domain, scenario ``two_machine_leadlag`` (plant + AC/DC regulator +
lead-lag damper, all at 1 ms):

1. lockstep, a process per node and composed (``--compose``), ``--repeats`` runs of
   ``--lockstep-seconds``; baselines: the plant alone in lockstep, and the minimal rclpy
   ping-pong (below) with two echo nodes, as fast as it goes;
2. real time ``--realtime-seconds`` at 1 kHz: late steps, command latency p50/p99, the
   plant's main-thread CPU per step and each controller's per state (from their closing
   lines); baselines: the minimal rclpy pair at 1 kHz for ``--baseline-seconds``, the
   plant alone in real time, and one thread sleeping to the same 1 ms schedule;
3. ``upfc-ros demo``-like: ``upfc-ros launch`` of the default scenario (three
   controllers, 10 s of sim time), wall time including start-up.

The minimal rclpy pair is the floor of what rclpy costs here: a node publishing a
``GridState`` of the plant's size (two_machine, filled once) on a 1 ms absolute schedule
(the plant's pacing) and taking the answers by callback, and an echo node answering each
state with one prebuilt ``UpfcCommand`` (EventsExecutor, the graph's QoS).

Usage: ``. .venv/bin/activate && python bench/bench_graph.py`` (about 4 minutes).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

SCENARIO = "two_machine_leadlag"  # plant + AC/DC regulator + lead-lag damper, all at 1 ms
CONTROLLER_LINE = re.compile(r"(?P<states>\d+) states in, (?P<answers>\d+) answered, main thread "
                             r"(?P<cpu_ms>[\d.]+) ms of CPU per state")
MINIMAL_LINE = re.compile(r"minimal (?P<role>\w+): (?P<n>\d+) messages, (?P<cpu_ms>[\d.]+) ms CPU per message, "
                          r"(?P<late>\d+) late, (?P<rate>[\d.]+) per s, round trip p50 (?P<p50_ms>[\d.na]+) ms "
                          r"p99 (?P<p99_ms>[\d.na]+) ms")


def run_graph(tmp: Path, mode: str, seconds: float, controllers: bool, compose: bool = False,
              tag: str = "") -> dict:
    """Run ``two_machine_leadlag``'s graph for ``seconds`` of sim time in ``mode``; return
    the plant's closing-line figures plus each controller's (``ctrl_cpu_ms``)."""
    from upfc_ros.nodes.plant import parse_closing_line
    from upfc_ros.orchestration import processes
    from upfc_ros.orchestration.graph import graph_commands, ros2_run
    from upfc_ros.scenario import load_scenario

    sc = load_scenario(SCENARIO)
    if not controllers:
        sc = dataclasses.replace(sc, controllers=())
    tag = tag or f"{mode}{'_composed' if compose else ''}{'' if controllers else '_alone'}"
    logs = {}
    procs = {}
    for name, exe, args in graph_commands(sc, mode, seconds, decimation=1, compose=compose):
        logs[name] = tmp / f"{tag}_{name}_{time.monotonic_ns()}.log"
        procs[name] = processes.start(ros2_run(exe) + args, logs[name])
    plant = procs.pop("plant")
    plant.wait(600)
    processes.stop_all(procs.values())
    figures = parse_closing_line(logs["plant"].read_text())
    if figures is None:
        raise RuntimeError(f"no closing line in {logs['plant']}")
    figures["ctrl_cpu_ms"] = [float(m["cpu_ms"]) for name in procs
                              for m in CONTROLLER_LINE.finditer(logs[name].read_text())]
    return figures


def wake_lateness(seconds: float, period: float = 1e-3) -> np.ndarray:
    """Lateness (s) of each wake-up of this process's thread sleeping to the absolute
    schedule ``t0 + k * period`` for ``seconds``, as the plant's loop does in real time
    (under the plant's SCHED_FIFO priority when the privilege exists)."""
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


# ------------------------------------------------------------------ the minimal rclpy pair
def minimal_main(role: str, seconds: float, mode: str, echoes: int) -> None:
    """One process of the minimal rclpy pair (``role`` ping or echo; see the module
    docstring); prints one ``minimal ...`` line at the end."""
    import rclpy
    from rclpy.experimental import EventsExecutor
    from upfc_ros_msgs.msg import DeviceCommand, GridState, UpfcCommand

    from upfc_ros import convert
    from upfc_ros import topics as T
    from upfc_ros.grid import Simulator, load_case
    from upfc_ros.nodes._common import PLANT_PRIORITY, process_priority

    rclpy.init()
    node = rclpy.create_node(f"minimal_{role}_{os.getpid()}")
    ex = EventsExecutor()
    ex.add_node(node)
    best_effort = mode == "realtime"
    n, cpu0, late, sent, rtt = 0, 0.0, 0, {}, []
    if role == "echo":
        cmd = UpfcCommand(source=node.get_name())
        cmd.devices = [DeviceCommand(device="UPFC1", channel_mask=DeviceCommand.M_SR, m_sr=0.01)]
        pub = node.create_publisher(UpfcCommand, "/minimal/command", T.COMMAND.qos())

        seen = [0.0, 0.0]  # wall s, CPU s of the last state

        def on_state(msg):
            nonlocal n, cpu0
            if n == 0:
                cpu0 = time.thread_time()
            n += 1
            cmd.answers_step = msg.step
            pub.publish(cmd)
            seen[:] = time.monotonic(), time.thread_time()
        node.create_subscription(GridState, "/minimal/state", on_state,
                                 T.STATE.qos(reader=True, best_effort=best_effort))
        end = time.monotonic() + seconds + 60
        while rclpy.ok() and time.monotonic() < end and not (n and time.monotonic() > seen[0] + 2):
            ex.spin_once(timeout_sec=0.05)
        cpu, wall = (seen[1] - cpu0) / max(n - 1, 1), 1.0
    else:
        snap = Simulator(load_case("two_machine")).snapshot()
        state = convert.StateMessage(snap).fill(snap)
        pub = node.create_publisher(GridState, T.STATE.name.replace("/grid", "/minimal"), T.STATE.qos())
        answered: dict[int, int] = {}

        def on_command(msg):
            k = int(msg.answers_step)
            answered[k] = answered.get(k, 0) + 1
            if k in sent:
                rtt.append(time.monotonic() - sent[k])
        node.create_subscription(UpfcCommand, "/minimal/command", on_command, T.COMMAND.qos(mode, reader=True))
        while rclpy.ok() and (pub.get_subscription_count() < echoes or
                              node.count_publishers("/minimal/command") < echoes):
            ex.spin_once(timeout_sec=0.05)
        time.sleep(1.0)  # the echoes' readers match the writer a little after
        if mode == "realtime":
            process_priority(PLANT_PRIORITY)
        steps, period = int(round(seconds / 1e-3)), 1e-3
        t_start, cpu0 = time.monotonic(), time.thread_time()
        for k in range(steps):
            state.step = k
            sent[k] = time.monotonic()
            pub.publish(state)
            if mode == "lockstep":
                while answered.get(k, 0) < echoes and time.monotonic() - sent[k] < 1.0:
                    ex.spin_once(timeout_sec=0.05)
            else:
                target = t_start + (k + 1) * period
                now = time.monotonic()
                if now > target:
                    late += 1
                while now < target:
                    ex.spin_once(timeout_sec=target - now)
                    now = time.monotonic()
        n = steps
        wall = time.monotonic() - t_start
        cpu = (time.thread_time() - cpu0) / steps
        for _ in range(20):
            ex.spin_once(timeout_sec=0.01)
        process_priority(0)
    p50, p99 = (np.percentile(np.array(rtt) * 1e3, [50, 99]) if rtt else (np.nan, np.nan))
    rate = n / wall if role == "ping" else 0.0
    print(f"minimal {role}: {n} messages, {cpu * 1e3:.4f} ms CPU per message, {late} late, {rate:.1f} per s, "
          f"round trip p50 {p50:.3f} ms p99 {p99:.3f} ms", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()



def run_minimal(tmp: Path, mode: str, seconds: float, echoes: int) -> dict:
    """The minimal rclpy pair in ``mode`` (``echoes`` echo processes); the ping's figures
    plus the echoes' CPU per message (``echo_cpu_ms``)."""
    me = [sys.executable, os.path.abspath(__file__)]
    args = ["--seconds", str(seconds), "--mode", mode, "--echoes", str(echoes)]
    echo_logs = [tmp / f"minimal_{mode}_echo{i}.log" for i in range(echoes)]
    echo_procs = [subprocess.Popen(me + ["--minimal", "echo"] + args, stdout=open(p, "w"), stderr=subprocess.STDOUT)
                  for p in echo_logs]
    ping = subprocess.run(me + ["--minimal", "ping"] + args, capture_output=True, text=True, timeout=300)
    for p in echo_procs:  # each ends 2 s after its last state
        try:
            p.wait(30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
    m = MINIMAL_LINE.search(ping.stdout)
    if m is None:
        raise RuntimeError(f"minimal ping failed:\n{ping.stdout}\n{ping.stderr[-2000:]}")
    out = {k: float(v) for k, v in m.groupdict().items() if k != "role"}
    out["echo_cpu_ms"] = [float(e["cpu_ms"]) for p in echo_logs for e in MINIMAL_LINE.finditer(p.read_text())]
    return out


# ------------------------------------------------------------------ the table
def med(values) -> float:
    return statistics.median(values) if values else float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lockstep-seconds", type=float, default=3.0, help="sim s per lockstep run (default 3)")
    ap.add_argument("--repeats", type=int, default=3, help="lockstep repeats, medians reported (default 3)")
    ap.add_argument("--realtime-seconds", type=float, default=60.0, help="s of the real-time graph (default 60)")
    ap.add_argument("--baseline-seconds", type=float, default=15.0,
                    help="s of each real-time baseline: minimal pair, plant alone, sleeping thread (default 15)")
    ap.add_argument("--no-demo", action="store_true", help="skip the default scenario's launch")
    ap.add_argument("--minimal", choices=("ping", "echo"), help=argparse.SUPPRESS)
    ap.add_argument("--seconds", type=float, default=5.0, help=argparse.SUPPRESS)
    ap.add_argument("--mode", default="realtime", help=argparse.SUPPRESS)
    ap.add_argument("--echoes", type=int, default=1, help=argparse.SUPPRESS)
    args = ap.parse_args()
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))
    if args.minimal:
        minimal_main(args.minimal, args.seconds, args.mode, args.echoes)
        return
    started = time.monotonic()
    tmp = Path(tempfile.mkdtemp(prefix="bench-graph-"))
    load0 = os.getloadavg()[0]
    rows = []

    def row(name, value, base="", ratio="", target=""):
        rows.append((name, value, base, ratio, target))
        print(f"  [{time.monotonic() - started:5.0f} s] {name}: {value} | {base} | {ratio}", flush=True)

    ls = args.lockstep_seconds
    alone = [run_graph(tmp, "lockstep", ls, False)["steps_per_s"] for _ in range(args.repeats)]
    graph = [run_graph(tmp, "lockstep", ls, True) for _ in range(args.repeats)]
    composed = [run_graph(tmp, "lockstep", ls, True, compose=True)["steps_per_s"] for _ in range(args.repeats)]
    pingpong = [run_minimal(tmp, "lockstep", ls, 2)["rate"] for _ in range(args.repeats)]
    g, c, a, pp = med([f["steps_per_s"] for f in graph]), med(composed), med(alone), med(pingpong)
    row("lockstep, plant + 2 controllers (processes)", f"{g:.0f} steps/s = {g / 1000:.2f}x RT",
        f"minimal ping-pong x2 {pp:.0f}/s", f"{g / pp:.2f}", ">= 1.5x RT")
    row("lockstep, the same composed", f"{c:.0f} steps/s = {c / 1000:.2f}x RT", f"plant alone {a:.0f}/s",
        f"{c / a:.2f}", "")
    row("lockstep, plant main-thread CPU per step", f"{med([f['cpu_ms'] for f in graph]):.3f} ms", "", "", "")

    rt = run_graph(tmp, "realtime", args.realtime_seconds, True)
    mini = run_minimal(tmp, "realtime", args.baseline_seconds, 1)
    alone_rt = run_graph(tmp, "realtime", args.baseline_seconds, False)
    late = wake_lateness(args.baseline_seconds)
    wake_share = 100 * float(np.mean(late > 0.5e-3))
    rt_share = 100 * rt["overruns"] / rt["steps"]
    alone_share = 100 * alone_rt["overruns"] / alone_rt["steps"]
    mini_share = 100 * mini["late"] / mini["n"]
    row("RT plant main-thread CPU per step (graph)", f"{rt['cpu_ms']:.3f} ms",
        f"minimal ping {mini['cpu_ms']:.3f} ms", f"{rt['cpu_ms'] / mini['cpu_ms']:.2f}", "<= 0.12 ms")
    row("RT plant alone, main-thread CPU per step", f"{alone_rt['cpu_ms']:.3f} ms", "", "", "")
    ctrl = rt["ctrl_cpu_ms"]
    row("RT controller CPU per state (regulator, lead-lag)", " / ".join(f"{x:.3f}" for x in ctrl) + " ms",
        f"minimal echo {med(mini['echo_cpu_ms']):.3f} ms", f"{med(ctrl) / med(mini['echo_cpu_ms']):.2f}",
        "<= 0.12 ms")
    row("RT plant alone, steps late", f"{alone_share:.2f} %", f"sleeping thread >0.5 ms late {wake_share:.2f} %",
        f"{alone_share / max(wake_share, 1e-9):.2f}", "<= 1.5x")
    row("RT graph, steps late", f"{rt_share:.2f} %", f"minimal ping {mini_share:.2f} %", "", "< 0.5 %")
    row("RT graph, command latency p50 / p99", f"{rt['p50_ms']:.2f} / {rt['p99_ms']:.2f} ms",
        f"minimal round trip {mini['p50_ms']:.2f} / {mini['p99_ms']:.2f} ms",
        f"{rt['p99_ms'] / mini['p99_ms']:.2f}", "p99 < 1.5 ms")
    if not args.no_demo:
        t0 = time.monotonic()
        demo = subprocess.run(["upfc-ros", "launch", "two_machine_hybrid"], capture_output=True, text=True,
                              timeout=600, cwd=tmp)
        wall = time.monotonic() - t0
        if demo.returncode != 0:
            raise RuntimeError(f"upfc-ros launch failed:\n{demo.stdout[-2000:]}\n{demo.stderr[-2000:]}")
        row("upfc-ros launch two_machine_hybrid (make demo), 10 s", f"{wall:.1f} s wall = {10 / wall:.2f}x RT",
            "", "", ">= 1x RT")
    load1 = os.getloadavg()[0]
    print(f"\nbench_graph: {time.monotonic() - started:.0f} s, load average {load0:.2f} at the start, "
          f"{load1:.2f} at the end ({os.cpu_count()} CPUs); lockstep runs of {ls:g} s x {args.repeats}, "
          f"medians; real time {args.realtime_seconds:g} s, baselines {args.baseline_seconds:g} s")
    w = max(len(r[0]) for r in rows)
    print(f"{'figure':{w}}  {'measured':28}  {'baseline (same command)':34}  {'ratio':6}  target")
    for name, value, base, ratio, target in rows:
        print(f"{name:{w}}  {value:28}  {base:34}  {ratio:6}  {target}")


if __name__ == "__main__":
    main()
