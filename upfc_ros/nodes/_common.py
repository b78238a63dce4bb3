"""Helpers shared by the nodes: argument parsing before rclpy, guarded callbacks, spin."""
from __future__ import annotations

import argparse
import functools
import sys
import traceback
from typing import Callable, Sequence


def parse_node_args(parser: argparse.ArgumentParser, argv: Sequence[str] | None = None):
    """Parse the node's own options; return ``(options, ros_argv)``.

    Runs before ``rclpy.init`` so that ``--help`` works without ROS. Everything from
    ``--ros-args`` on is left for rclpy (remappings, ``-p name:=value``, ...).
    """
    argv = list(sys.argv if argv is None else argv)
    prog, rest = argv[0], argv[1:]
    if '--ros-args' in rest:
        i = rest.index('--ros-args')
        own, ros = rest[:i], rest[i:]
    else:
        own, ros = rest, []
    parser.epilog = (parser.epilog + '\n\n' if parser.epilog else '') + (
        'ROS arguments follow --ros-args, e.g. '
        '--ros-args -r __ns:=/grid2 -r /grid/state:=/other/state -p use_sim_time:=true')
    options = parser.parse_args(own)
    return options, [prog] + ros


def guarded(func: Callable) -> Callable:
    """Wrap a callback so that an exception is logged and never reaches the executor."""
    @functools.wraps(func)
    def wrapper(self, *args, **kwargs):
        try:
            return func(self, *args, **kwargs)
        except Exception:  # noqa: BLE001 - a callback must never kill the executor
            self.callback_errors = getattr(self, 'callback_errors', 0) + 1
            try:
                self.get_logger().error(
                    f'{func.__name__} failed:\n{traceback.format_exc()}')
            except Exception:  # noqa: BLE001
                traceback.print_exc()
    return wrapper


def spin_node(make_node: Callable, ros_argv: Sequence[str]) -> int:
    """Init rclpy, build the node, spin until SIGINT/SIGTERM; return an exit status."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.experimental import EventsExecutor
    from rclpy.signals import SignalHandlerOptions

    rclpy.init(args=list(ros_argv), signal_handler_options=SignalHandlerOptions.ALL)
    node = None
    status = 0
    try:
        node = make_node()
        # The EventsExecutor halves the DDS round trip (DESIGN.md: 0.22 vs 0.35 ms) but
        # hangs if a callback raises: every callback of our nodes is @guarded.
        # Its spin() also does not return when a signal shuts the context down, so spin
        # in short slices and look.
        executor = EventsExecutor()
        executor.add_node(node)
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.05)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:  # noqa: BLE001
        if rclpy.ok():        # not a shutdown racing the executor: a real failure
            traceback.print_exc()
            status = 1
    finally:
        if node is not None:
            try:
                node.destroy_node()
            except Exception:  # noqa: BLE001
                pass
        rclpy.try_shutdown()
    return status


def realtime_priority(priority: int) -> str:
    """Run the calling thread under SCHED_FIFO at ``priority`` (0: leave it alone), so
    that it wakes on time when every core is busy (the plant's stepping thread; giving
    the controllers' threads FIFO too was measured worse: they then starve the plant's
    command-handling thread). Returns a warning text when the
    privilege is missing (the thread then keeps normal scheduling), else ``""``."""
    import os
    if priority <= 0:
        return ""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (PermissionError, OSError, AttributeError) as exc:
        return f"no SCHED_FIFO priority {priority} ({exc}); normal scheduling"
    return ""
