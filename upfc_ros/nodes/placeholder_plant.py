"""PLACEHOLDER plant node, executable ``plant``, until the real plant (issue 6) replaces it.

It integrates nothing. It exists so that the package, the interfaces, ``ros2 run`` and
the two-process integration test stand up before the grid model lands:

- a 1 ms wall-clock timer advances a step counter (``sim_time = step * dt``);
- every ``decimation`` steps it publishes ``/clock`` and ``/grid/state``
  (``upfc_ros_msgs/GridState``) with the step, the simulated time and one fake UPFC
  ``upfc1`` whose applied ``m_sr`` is the last value commanded;
- it subscribes ``/upfc/command`` (``upfc_ros_msgs/UpfcCommand``) and applies the
  ``m_sr`` of a finite, in-range command for its device whose mask has ``M_SR``,
  remembering the plant step that command answered; others are rejected and counted.
"""
from __future__ import annotations

import argparse
import math
import sys

from upfc_ros.nodes._common import guarded, parse_node_args, spin_node

NODE_NAME = 'placeholder_plant'


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog='plant',
        description='PLACEHOLDER plant (until issue 6 lands the real grid model): steps a '
                    'counter at 1 ms, publishes /clock and /grid/state every DECIMATION '
                    'steps with one fake UPFC "upfc1", and applies the m_sr received on '
                    '/upfc/command. Options set the defaults of the ROS parameters of '
                    'the same name (override with --ros-args -p name:=value).')
    p.add_argument('--decimation', type=int, default=10,
                   help='publish /grid/state every N steps (default 10, i.e. 100 Hz)')
    p.add_argument('--dt', type=float, default=1e-3,
                   help='step period in s, simulated and wall clock (default 0.001)')
    p.add_argument('--device', default='upfc1', help='name of the fake UPFC (default upfc1)')
    p.add_argument('--case-name', default='placeholder', help='case name to report')
    return p


def make_node(options):
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy
    from rosgraph_msgs.msg import Clock
    from upfc_ros_msgs.msg import DeviceCommand, GridState, UpfcCommand

    class PlaceholderPlant(Node):
        """Placeholder for the real plant of issue 6 (see the module docstring)."""

        def __init__(self):
            super().__init__(NODE_NAME)
            self.decimation = int(self.declare_parameter('decimation', options.decimation).value)
            self.dt = float(self.declare_parameter('dt', options.dt).value)
            self.device = str(self.declare_parameter('device', options.device).value)
            self.case_name = str(self.declare_parameter('case_name', options.case_name).value)
            if self.decimation < 1 or not (self.dt > 0):
                raise ValueError(f'decimation must be >= 1 and dt > 0, got '
                                 f'{self.decimation} and {self.dt}')
            self.step = 0
            self.m_sr = 0.0
            self.answered_step = -1          # plant step the applied m_sr answered
            self.rejected = 0
            qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                             history=HistoryPolicy.KEEP_LAST)
            self.clock_pub = self.create_publisher(Clock, '/clock', qos)
            self.state_pub = self.create_publisher(GridState, '/grid/state', qos)
            self.create_subscription(UpfcCommand, '/upfc/command', self.on_command, qos)
            self._Clock, self._GridState, self._M_SR = Clock, GridState, DeviceCommand.M_SR
            self.timer = self.create_timer(self.dt, self.on_tick)
            self.get_logger().info(
                f'PLACEHOLDER plant up (real plant: issue 6): dt={self.dt} s, '
                f'publishing /grid/state every {self.decimation} steps')

        @guarded
        def on_tick(self):
            self.step += 1
            if self.step % self.decimation:
                return
            t = self.step * self.dt
            sec = int(t)
            nsec = int(round((t - sec) * 1e9))
            clock = self._Clock()
            clock.clock.sec, clock.clock.nanosec = sec, nsec
            self.clock_pub.publish(clock)
            s = self._GridState()
            s.stamp.sec, s.stamp.nanosec = sec, nsec
            s.step = self.step
            s.sim_time = t
            s.topology_version = 0
            s.case_name = self.case_name
            s.upfc_names = [self.device]
            s.vdc = [1.0]
            s.m_sh = [0.0]
            s.phi_sh = [0.0]
            s.m_sr = [self.m_sr]
            s.phi_sr = [0.0]
            for name in ('p_sh', 'p_sr', 'q_sh', 'p_line', 'q_line'):
                setattr(s, name, [0.0])
            self.state_pub.publish(s)

        @guarded
        def on_command(self, msg):
            for dev in msg.devices:
                if dev.device != self.device:
                    self._reject(msg, f'unknown device {dev.device!r}')
                elif not dev.channel_mask & self._M_SR:
                    continue
                elif not math.isfinite(dev.m_sr) or not 0.0 <= dev.m_sr <= 1.0:
                    self._reject(msg, f'm_sr={dev.m_sr} is not finite or not in [0, 1]')
                elif msg.answers_step > self.step:
                    self._reject(msg, f'answers step {msg.answers_step} from the future '
                                      f'(now {self.step})')
                else:
                    self.m_sr = float(dev.m_sr)
                    self.answered_step = int(msg.answers_step)

        def _reject(self, msg, why):
            self.rejected += 1
            self.get_logger().warning(f'rejected command from {msg.source!r}: {why}',
                                      throttle_duration_sec=1.0)

    return PlaceholderPlant()


def main(argv=None) -> int:
    options, ros_argv = parse_node_args(build_parser(), argv)
    return spin_node(lambda: make_node(options), ros_argv)


if __name__ == '__main__':
    sys.exit(main())
