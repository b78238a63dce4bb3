"""``upfc-ros``: the umbrella command of upfc_ros.

Sub-commands (more arrive with later issues: simulate, modes, launch, analyze, replay):

    upfc-ros demo     start a plant and a controller as ROS 2 processes and print what
                      they exchange
"""
from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def _executable_command(exe: str) -> list[str]:
    """How to start ``upfc_ros``'s executable ``exe``: through ``ros2 run`` if there is one."""
    if shutil.which('ros2'):
        return ['ros2', 'run', 'upfc_ros', exe]
    modules = {'plant': 'upfc_ros.nodes.placeholder_plant',
               'probe_controller': 'upfc_ros.nodes.probe_controller'}
    return [sys.executable, '-m', modules[exe]]


def _stop(procs, timeout=5.0):
    for p in procs:
        if p.poll() is None:
            try:
                os.killpg(p.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
    deadline = time.monotonic() + timeout
    for p in procs:
        try:
            p.wait(max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    return [p.returncode for p in procs]


def cmd_demo(args) -> int:
    """Start the plant and the probe controller, print ``args.lines`` exchanges, stop them."""
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from upfc_ros_msgs.msg import GridState, UpfcCommand

    logdir = tempfile.mkdtemp(prefix='upfc-ros-demo-')
    procs, logs = [], {}
    print(f'upfc-ros demo: starting the PLACEHOLDER plant (issue 6 brings the grid model) '
          f'and the probe controller (ROS_DOMAIN_ID={os.environ.get("ROS_DOMAIN_ID", "0")}, '
          f'logs in {logdir})', flush=True)
    for exe, extra in (('plant', ['--decimation', str(args.decimation)]),
                       ('probe_controller', [])):
        logs[exe] = os.path.join(logdir, exe + '.log')
        with open(logs[exe], 'w') as log:
            procs.append(subprocess.Popen(_executable_command(exe) + extra, stdout=log,
                                          stderr=subprocess.STDOUT, start_new_session=True))
    rclpy.init()
    node = rclpy.create_node('upfc_ros_demo_observer')
    states, commands = {}, {}
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    node.create_subscription(GridState, '/grid/state',
                             lambda m: states.setdefault(m.step, m), qos)
    node.create_subscription(UpfcCommand, '/upfc/command',
                             lambda m: commands.setdefault(m.answers_step, m), qos)
    status = 0
    try:
        deadline = time.monotonic() + args.timeout
        printed = 0
        steps_seen = []
        header = False
        while printed < args.lines:
            if time.monotonic() > deadline:
                raise TimeoutError(f'no exchange within {args.timeout:.0f} s')
            for p, exe in zip(procs, ('plant', 'probe_controller')):
                if p.poll() is not None:
                    raise RuntimeError(f'{exe} exited with status {p.returncode}')
            rclpy.spin_once(node, timeout_sec=0.05)
            # Print a state once the command answering it and the state showing it applied
            # have both arrived.
            for step in sorted(s for s in states if s in commands and s not in steps_seen):
                cmd = commands[step].devices[0].m_sr
                later = [s for s in sorted(states) if s > step
                         and abs(states[s].m_sr[0] - cmd) < 1e-12]
                if not later:
                    continue
                if not header:
                    print(f'{"state step":>10} {"sim time":>9}  {"probe answered m_sr":>19}  '
                          f'{"plant applied it at step":>24}  {"applied m_sr":>12}')
                    header = True
                applied = states[later[0]]
                print(f'{step:>10} {states[step].sim_time:>8.3f}s  {cmd:>19.4f}  '
                      f'{applied.step:>24}  {applied.m_sr[0]:>12.4f}', flush=True)
                steps_seen.append(step)
                printed += 1
                if printed >= args.lines:
                    break
        lag = [min(s for s in states if s > k and abs(states[s].m_sr[0]
                                                       - commands[k].devices[0].m_sr) < 1e-12) - k
               for k in steps_seen]
        print(f'{printed} exchanges: each command answered the step it saw; the plant '
              f'applied it {min(lag)}..{max(lag)} steps later ({args.decimation} steps between '
              f'states).')
    except (TimeoutError, RuntimeError) as e:
        print(f'upfc-ros demo: error: {e}. Process logs:', file=sys.stderr)
        for exe, path in logs.items():
            with open(path) as f:
                print(f'--- {exe} ({path}) ---\n' + f.read()[-2000:], file=sys.stderr)
        status = 1
    except KeyboardInterrupt:
        status = 130
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        codes = _stop(procs)
        print(f'stopped plant and probe_controller (exit status {codes[0]}, {codes[1]})')
    return status


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog='upfc-ros',
        description='upfc_ros: a power grid with a UPFC simulated as a ROS 2 node graph.')
    sub = p.add_subparsers(dest='command', metavar='COMMAND')
    d = sub.add_parser('demo', help='start a plant and a controller and print what they exchange',
                       description='Start the plant and the probe controller as ROS 2 '
                                   'processes, print the first LINES exchanges (state step, '
                                   'commanded m_sr, applied m_sr), then stop both.')
    d.add_argument('--lines', type=int, default=10, help='exchanges to print (default 10)')
    d.add_argument('--decimation', type=int, default=10,
                   help='plant steps between published states (default 10)')
    d.add_argument('--timeout', type=float, default=60.0,
                   help='give up after this many seconds (default 60)')
    d.set_defaults(func=cmd_demo)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, 'func', None):
        parser.print_help()
        return 2
    return args.func(args)


if __name__ == '__main__':
    sys.exit(main())
