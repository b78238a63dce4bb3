"""Helpers shared by the nodes: argument parsing before rclpy, guarded callbacks, spin."""
from __future__ import annotations

import argparse
import functools
import gc
import math
import os
import sys
import time
import traceback
from dataclasses import dataclass
from typing import Callable, Sequence


# SCHED_FIFO priorities of a real-time graph's processes (every thread, see process_priority):
# when the two cores are short, the plant's schedule goes first, then the controllers
# (which act on the freshest state when they fall behind).
PLANT_PRIORITY = 50
CONTROLLER_PRIORITY = 10


@dataclass(frozen=True)
class Option:
    """One node option, defined once: the command-line option ``--flag`` (``argparse``
    keywords in ``spec``) and the ROS parameter of the same name with underscores, whose
    default is the option's value (so ``--ros-args -p name:=value`` overrides it)."""

    flag: str
    spec: dict
    any_type: bool = False  # the parameter takes any type (-p gain:=-5 for a float default)

    @property
    def param(self) -> str:
        return self.flag.removeprefix("--").replace("-", "_")


def option(flag: str, **spec) -> Option:
    return Option(flag, spec)


def options_parser(prog: str, description: str, options: Sequence[Option]) -> argparse.ArgumentParser:
    """The ``argparse`` parser of a node's options."""
    p = argparse.ArgumentParser(prog=prog, description=description)
    for o in options:
        p.add_argument(o.flag, **o.spec)
    return p


def declare_options(node, options: Sequence[Option], values: argparse.Namespace) -> argparse.Namespace:
    """Declare every option of ``node`` as a ROS parameter defaulting to its parsed value;
    return the parameters' values (what the node runs with)."""
    from rcl_interfaces.msg import ParameterDescriptor
    return argparse.Namespace(**{o.param: node.declare_parameter(o.param, getattr(values, o.param),
                                                                 ParameterDescriptor(dynamic_typing=o.any_type)).value
                                 for o in options})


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


class ThrottledLog:
    """Warnings of one kind at most once per ``period`` s of wall time, each with the
    number left out since the last (a lagging or broken source repeats its fault every
    step, 1000 times a second; every one is still counted by the caller)."""

    def __init__(self, logger, period: float = 1.0) -> None:
        self.logger, self.period = logger, period
        self.last: dict = {}  # key: (wall s of the last line, repeats not logged)

    def warn(self, key, text: str, what: str = "of this kind") -> None:
        now = time.monotonic()
        last, unlogged = self.last.get(key, (-math.inf, 0))
        if now - last < self.period:
            self.last[key] = (last, unlogged + 1)
            return
        self.logger.warning(text + (f" ({unlogged} more {what} not logged)" if unlogged else ""))
        self.last[key] = (now, 0)


class StopSignals:
    """SIGINT and SIGTERM as a request to stop, not an exception.

    rclpy's own handlers raise ``KeyboardInterrupt`` wherever the main thread happens to
    be: inside a callback (the EventsExecutor then logs FATAL), or halfway through writing
    an MCAP chunk (a recorder once left a chunk its index did not describe, and indexed
    readers lost 8 messages). These handlers only set :attr:`requested`, which the loops
    look at between callbacks (they spin in slices of at most ``SLICE`` s); a second
    signal raises ``KeyboardInterrupt`` to get out of a stuck process."""

    SLICE = 0.05  # s

    def __init__(self) -> None:
        self.requested = False

    def install(self) -> None:
        import signal
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._handle)

    def _handle(self, signum, frame) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True


STOP = StopSignals()


def init_ros(ros_argv: Sequence[str]) -> None:
    """``rclpy.init`` with :data:`STOP` handling SIGINT/SIGTERM instead of rclpy.

    The transports are the middleware's: with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``
    (what ``upfc-ros launch``, the tests and the benchmarks set) rmw_fastrtps configures
    shared memory plus UDP on loopback itself and ignores ``FASTDDS_BUILTIN_TRANSPORTS``
    and XML transport profiles (measured: its ``dds.shm`` receive threads carry the
    data). A UDP-only override applied only outside LOCALHOST, so it was dropped: one
    transport set everywhere. The kill test SIGKILLs every controller in turn on shared
    memory and the others keep their schedule (docs/graph.md)."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    STOP.install()
    rclpy.init(args=list(ros_argv), signal_handler_options=SignalHandlerOptions.NO)


def running(context=None) -> bool:
    """Neither a stop signal nor a shutdown of ``context`` (default: rclpy's default
    context, looked up at each call; the plant's 1 ms loop passes its node's)."""
    if context is not None:
        return not STOP.requested and context.ok()
    import rclpy
    return not STOP.requested and rclpy.ok()


def spin_node(make_node: Callable, ros_argv: Sequence[str]) -> int:
    """Init rclpy, build the node (or the list of nodes ``make_node`` returns: a composed
    process), put the process under the first node's ``rt_priority``
    (:func:`process_priority`; 0 or none: normal scheduling), spin until SIGINT/SIGTERM;
    return an exit status.

    All nodes share one executor. A first node with a ``drive(executor)`` method is
    handed the executor and runs it from its own loop (the plant: its stepping loop
    and every callback of the process then share one thread, with no hand-over between
    threads on the 1 ms path)."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.experimental import EventsExecutor

    from upfc_ros.config import ConfigError

    init_ros(ros_argv)
    nodes: list = []
    status = 0
    try:
        try:
            made = make_node()
        except (ParameterError, ConfigError) as exc:  # a bad value, not a bug: the message says it all
            print(f"{os.path.basename(ros_argv[0]) if ros_argv else 'node'}: {exc}", file=sys.stderr)
            return 2
        nodes = list(made) if isinstance(made, (list, tuple)) else [made]
        node = nodes[0]
        warning = process_priority(getattr(node, "rt_priority", 0))
        if warning:
            node.get_logger().warning(warning)
        # Everything built so far (modules, the model, the node) lives as long as the
        # process: move it out of the collector's view, so that a full collection does
        # not walk ~70 000 objects (20 ms measured) inside a 1 ms loop.
        gc.collect()
        gc.freeze()
        # The EventsExecutor halves the DDS round trip (measured: 0.22 vs 0.35 ms) but
        # hangs if a callback raises: every callback of our nodes is @guarded. Spin in
        # short slices and look for a stop signal in between. (It cannot call a callback
        # that takes the MessageInfo, SystemError in rclpy 9: the plant takes its
        # commands with their MessageInfo itself, outside the executor.)
        executor = EventsExecutor()
        for n in nodes:
            executor.add_node(n)
        drive = getattr(node, "drive", None)
        if drive is not None:
            drive(executor)  # the node runs the executor from its own loop (the plant)
        while running():
            executor.spin_once(timeout_sec=STOP.SLICE)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:  # noqa: BLE001
        if rclpy.ok():        # not a shutdown racing the executor: a real failure
            traceback.print_exc()
            status = 1
    finally:
        for n in nodes:
            try:
                n.destroy_node()
            except Exception:  # noqa: BLE001
                pass
        rclpy.try_shutdown()
    return status


class Spinner:
    """Runs an executor's callbacks for a bounded time, every ready entity in turn.

    rclpy 9 starts a new wait whenever ``spin_once``'s timeout differs from the previous
    call's and drops the rest of the last wait's ready list: with a timeout that shrinks
    towards a deadline, an entity that is always ready (a 1 kHz topic the process is
    behind on) is served at every call and the entities after it in the node's list
    (services, diagnostics, a reader created later) never are. One ``TimeoutObject``,
    updated in place, keeps the ready list across calls, as rclpy's own
    ``spin_until_future_complete`` does. (The EventsExecutor has no wait set and takes
    a float.)"""

    def __init__(self, executor) -> None:
        from rclpy.executors import Executor, TimeoutObject
        self.executor = executor
        self._timeout = TimeoutObject(0.0) if isinstance(executor, Executor) else None

    def once(self, seconds: float) -> None:
        """Run one ready callback, waiting up to ``seconds`` (>= 0) for one."""
        if self._timeout is None:
            self.executor.spin_once(timeout_sec=max(seconds, 0.0))
        else:
            self._timeout.timeout = max(seconds, 0.0)
            self.executor.spin_once(self._timeout)

    def until(self, deadline: float, slice_s: float = math.inf) -> None:
        """Run callbacks until ``time.monotonic()`` reaches ``deadline``, waiting at most
        ``slice_s`` at a time."""
        while (left := deadline - time.monotonic()) > 0:
            self.once(min(left, slice_s))


class ParameterError(ValueError):
    """A node's option or ROS parameter has a value it cannot run with; the message names
    the parameter, the value and what it may be. :func:`spin_node` prints it (and a
    ``ConfigError``: a case or scenario file, its key, the fix) in one line and exits with
    status 2."""


class PriorityError(ParameterError, argparse.ArgumentTypeError):
    """A real-time priority out of range (argparse prints its message for an option)."""


def rt_priority(value) -> int:
    """A real-time priority option or parameter: 0 (normal scheduling) or a SCHED_FIFO
    priority 1-99 (Linux's range); anything else raises :class:`PriorityError` naming
    the range."""
    try:
        priority = int(value)
    except (TypeError, ValueError):
        priority = None
    if priority is None or not 0 <= priority <= 99:
        raise PriorityError(f"rt_priority must be 0 (normal scheduling) or a SCHED_FIFO priority 1-99, "
                            f"not {value!r}")
    return priority


def process_priority(priority: int) -> str:
    """Run every thread of this process under SCHED_FIFO at ``priority``, or, for 0, under
    normal scheduling.

    Called once the node exists, so the middleware's threads (the DDS receive and event
    threads, started by ``rclpy.init`` and the node) are there to be set; threads
    started later inherit their creator's policy (glibc's default
    ``PTHREAD_INHERIT_SCHED``). A real-time graph runs all its threads under the
    real-time scheduler, the plant's above the controllers' (docs/graph.md, "How the
    processes run"). Returns a warning text when the privilege
    is missing (the threads keep normal scheduling), else ``""``."""
    policy = os.SCHED_FIFO if priority > 0 else os.SCHED_OTHER
    for tid in os.listdir("/proc/self/task"):
        try:
            os.sched_setscheduler(int(tid), policy, os.sched_param(max(priority, 0)))
        except ProcessLookupError:
            continue  # a thread that ended meanwhile
        except OSError as exc:  # PermissionError: no CAP_SYS_NICE / RLIMIT_RTPRIO
            return f"no SCHED_FIFO priority {priority} ({exc}); normal scheduling"
    return ""
