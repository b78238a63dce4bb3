"""The plant node's executable (``ros2 run upfc_ros plant``): its options and ``main``.

The node itself is :class:`upfc_ros.nodes.plant_node.Plant`; ``main`` parses the
options first and imports rclpy only then, so that ``--help`` and a bad option need no
ROS. Each option is also a ROS parameter of the same name with underscores
(:class:`~upfc_ros.nodes._common.Option`).
"""

from __future__ import annotations

import re
import sys

from upfc_ros.nodes._common import PLANT_PRIORITY, option, options_parser, parse_node_args, rt_priority, spin_node

NODE_NAME = "plant"
POLL_STEPS = 10  # lockstep: serve callbacks at least every this many steps
VDC_DRIFT = 0.05  # a DC link this far (relative) from its operating point, unregulated, is warned about
REJECTION_LOG_PERIOD = 1.0  # s: rejected commands of one source and kind are logged at most this often
CLOSING_LINE = re.compile(  # what Plant._summary logs
    r"(?P<steps>\d+) steps \([\d.]+ s of sim time\) in (?P<wall_s>[\d.]+) s of wall time after step 0: "
    r"(?P<steps_per_s>\d+) steps/s, real-time factor (?P<rtf>[\d.]+), (?P<overruns>\d+) overruns, "
    r"(?P<rejected>\d+) rejected commands, command latency p50 (?P<p50_ms>[\d.]+|nan) ms "
    r"p99 (?P<p99_ms>[\d.]+|nan) ms over (?P<commands>\d+) commands"
    r"(?:, main thread (?P<cpu_ms>[\d.]+) ms of CPU per step)?")

OPTIONS = (
    option("--case", default="two_machine", help="case name or YAML path (default two_machine)"),
    option("--scenario", default="", help="scenario name or path: its case and events (overrides --case)"),
    option("--mode", choices=("realtime", "lockstep"), default="realtime",
           help="realtime: 1 step per dt of wall time; lockstep: wait for every controller"),
    option("--decimation", type=int, default=1, help="publish /grid/state every N steps (default 1)"),
    option("--hold-time", type=float, default=0.1,
           help="s of sim time a silent owner's channel holds before failing safe (default 0.1)"),
    option("--lockstep-timeout", type=float, default=1.0,
           help="wall s a lockstep controller may be silent before it is dropped (default 1.0)"),
    option("--startup-timeout", type=float, default=60.0,
           help="wall s step 0 waits for the --expect controllers (default 60)"),
    option("--expect", default="", help="comma-separated controller names step 0 waits for (lockstep)"),
    option("--min-subscribers", type=int, default=0,
           help="before step 1, wait until /grid/state has this many subscribers (default 0)"),
    option("--duration", type=float, default=0.0, help="stop after this many s of sim time (0: run until stopped)"),
    option("--max-age-steps", type=int, default=1000,
           help="reject commands answering a step older than this (default 1000)"),
    option("--command-sources", default="scenario",
           help="who may command (docs/graph.md, command policy): 'scenario' (default: the scenario's "
                "controllers, each on its channels; with --case and no scenario: open), 'open' (any "
                "source, for experiments) or comma-separated source names (each on every channel)"),
    option("--takeover", choices=("newest", "switch"), default="newest",
           help="how an owned channel changes owner among the allowed sources: newest (a new claim "
                "takes it: the scenario's sequence of windows) or switch (only the /upfc/switch service)"),
    option("--max-lag", type=float, default=0.1,
           help="realtime: re-anchor the schedule when this many s behind (default 0.1)"),
    option("--rt-priority", type=rt_priority, default=PLANT_PRIORITY,
           help="realtime: SCHED_FIFO priority of every thread of the process, the DDS threads "
                f"included, 0 = normal scheduling (default {PLANT_PRIORITY}; lockstep: normal scheduling)"),
    option("--trajectory-out", default="", help="write the published snapshots to this .npz at the end"),
    option("--no-clock", action="store_true", help="do not publish /clock"),
    option("--compose", action="store_true",
           help="run the scenario's controllers as nodes of this process (needs --scenario), as "
                "a component container does: one executor and one thread, messages delivered "
                "within the process, no hand-over between processes (lockstep about twice as "
                "fast, docs/graph.md); a controller that crashes the process takes the plant "
                "with it, and it cannot be killed or swapped on its own"),
)


def parse_closing_line(log: str) -> dict[str, float] | None:
    """The figures of the last closing line in a plant's log text, or None if it has none."""
    found = list(CLOSING_LINE.finditer(log))
    return {k: float(v) for k, v in found[-1].groupdict().items() if v is not None} if found else None


def build_parser():
    return options_parser(
        "plant", "The upfc_ros plant: integrates a case (or a scenario's case and events) "
                 "at dt with RK4, publishes /clock and /grid/state, applies UPFC commands from "
                 "/upfc/command with per-channel ownership, executes events from /grid/events "
                 "and /grid/apply_event. Options set the defaults of the ROS parameters of the "
                 "same name (underscores), e.g. --ros-args -p mode:=lockstep.", OPTIONS)


def main(argv=None) -> int:
    options, ros_argv = parse_node_args(build_parser(), argv)
    from upfc_ros.nodes.plant_node import make_nodes
    return spin_node(lambda: make_nodes(options), ros_argv)


if __name__ == "__main__":
    sys.exit(main())
