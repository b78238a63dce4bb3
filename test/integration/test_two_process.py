"""The plant and a controller as two real ``ros2 run`` processes exchanging custom messages.

The plant (two_machine, real time, holding a silent owner's channel for the whole
test) publishes /grid/state every DECIMATION steps; the probe
controller answers each state with m_sr = SCALE * (step % 1000) and answers_step = step.
Checked: field values and step numbers of both messages, that the plant applies the
value commanded for the step it answered, and that the plant keeps running when the
controller is SIGKILLed and takes commands again from a restarted one (under a new
node name: the plant binds each source to its DDS writer, and a new writer under the
old name is an impostor until the old one has been silent for the hold time).
"""
import math
import re

import pytest

pytestmark = pytest.mark.ros

DECIMATION = 10
DT = 1e-3


SCALE = 1e-6  # m_sr up to 1e-3: a gentle series injection the undamped grid rides out


def probe_value(step):
    return SCALE * (step % 1000)


class Recorder:
    def __init__(self, ros_node):
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from upfc_ros_msgs.msg import GridState, UpfcCommand
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        self.states, self.commands = [], []
        self.state_sub = ros_node.node.create_subscription(
            GridState, '/grid/state', self.states.append, qos)
        self.command_sub = ros_node.node.create_subscription(
            UpfcCommand, '/upfc/command', self.commands.append, qos)


def check_states(states):
    steps = [s.step for s in states]
    assert all(b > a for a, b in zip(steps, steps[1:])), 'state steps must increase'
    for s in states:
        assert s.step % DECIMATION == 0
        assert s.sim_time == pytest.approx(s.step * DT, abs=1e-12)
        assert s.stamp.sec + s.stamp.nanosec * 1e-9 == pytest.approx(s.sim_time, abs=1e-9)
        assert list(s.upfc_names) == ['UPFC1']
        assert list(s.machine_names) == ['G1', 'G2'] and list(s.bus_names) == ['B3', 'B4']
        assert len(s.m_sr) == len(s.vdc) == len(s.p_line) == 1
        assert s.vdc[0] == pytest.approx(10.0, abs=0.5)


def check_commands(commands, state_steps, source='probe_controller'):
    from upfc_ros_msgs.msg import DeviceCommand
    assert commands
    for c in commands:
        assert c.source == source
        assert c.answers_step in state_steps, f'command answers step {c.answers_step}, never published'
        assert len(c.devices) == 1
        d = c.devices[0]
        assert d.device == 'UPFC1'
        assert d.channel_mask == DeviceCommand.M_SR
        assert d.m_sr == pytest.approx(probe_value(c.answers_step), abs=1e-15)
        assert d.m_sh == 0.0 and d.phi_sr == 0.0
        assert c.stamp.sec + c.stamp.nanosec * 1e-9 == pytest.approx(c.answers_step * DT, abs=1e-9)


def check_applied(states, commands, silent=None, resume=None, max_lag_steps=900):  # < the probe's period (1000)
    """Each applied m_sr is the value commanded for a step the plant published earlier.

    The probe's value identifies the step it answered (step % 1000), so this holds also
    for the few commands sent before this test's subscription matched a (re)started
    controller. Where the command was recorded, the applied value equals it exactly.
    While the controller answers, that step is at most ``max_lag_steps`` old; in the
    ``silent`` interval ``(kill_step, restart_step, held_value)`` the plant, once it
    shows ``held_value``, holds it; until ``resume`` (the first state showing a new value
    after the restart) the lag is not bounded (DDS discovery of the new process).
    Returns the number of states checked.
    """
    answered = {c.answers_step: c.devices[0].m_sr for c in commands}
    published = sorted(s.step for s in states)
    held = None
    checked = 0
    started = False
    for s in states:
        m = s.m_sr[0]
        started = started or m != 0.0
        if not started:
            continue          # operating point until the first command is applied
        cands = [a for a in published if a < s.step and probe_value(a) == m]
        assert cands, f'state {s.step} shows m_sr={m}, which answers no earlier step'
        a = max(cands)
        if a in answered:
            assert answered[a] == m
        if silent and silent[0] < s.step <= silent[1]:
            # Commands in flight at the kill land; then the last one is held.
            if held is not None:
                assert m == held, f'state {s.step}: m_sr changed to {m} while the controller was dead'
            elif m == silent[2]:
                held = m
        elif silent and resume and silent[1] < s.step < resume:
            pass
        else:
            assert 0 < s.step - a <= max_lag_steps, f'applied value answered step {a}, now {s.step}'
        checked += 1
    return checked


def test_plant_and_controller_exchange_and_survive_controller_kill(ros_procs, ros_node):
    rec = Recorder(ros_node)
    plant = ros_procs.start('plant', '--decimation', str(DECIMATION), '--hold-time', '1000')
    alive = lambda: ros_procs.check_alive(plant)  # noqa: E731
    ros_node.wait_matched(rec.state_sub, timeout=30, procs=alive)

    controller = ros_procs.start('probe_controller', '--device', 'UPFC1', '--scale', str(SCALE))
    ros_node.wait_matched(rec.command_sub, timeout=30,
                          procs=lambda: ros_procs.check_alive(plant, controller))
    # The plant shows a commanded value once it has applied one.
    ros_node.spin_until(lambda: any(s.m_sr[0] > 0 for s in rec.states), 20,
                        'the plant to apply a command', alive)
    n0 = len(rec.states)
    ros_node.spin_until(lambda: len(rec.states) >= n0 + 200, 30, '200 more states (2 s)', alive)

    state_steps = {s.step for s in rec.states}
    check_states(rec.states)
    check_commands(rec.commands, state_steps)
    # From the later of the plant's first command and this test's, the controller answers
    # the states: at least 75 % of them over 2 s (a probe answering every other state
    # fails). Not all, and not from its very first answer: on this 2-core machine a just
    # started probe process, at normal priority beside the real-time plant, has stalled
    # 0.3 s after its first answer, and its 10-deep history then kept the newest states,
    # as a real-time controller's should; and DDS matches each side of a reader-writer
    # pair on its own, so the probe's writer can reach this test's reader (or the
    # plant's) a second or more after the other. No answer may come twice.
    joined = re.search(r"step (\d+): probe_controller joined", ros_procs.log(plant))
    assert joined, ros_procs.log(plant)
    answered = [c.answers_step for c in rec.commands]
    assert len(answered) == len(set(answered)), 'a state answered twice'
    later = sorted(s for s in state_steps if s >= max(int(joined.group(1)), min(answered)))[:-5]
    missing = set(later) - set(answered)
    assert len(missing) <= 0.25 * len(later), f'no answer to {len(missing)} of {len(later)} states: {sorted(missing)[:10]}'
    assert check_applied(rec.states, rec.commands) >= 40

    # SIGKILL the controller: the plant keeps stepping and holds the last applied value.
    kill_step = rec.states[-1].step
    assert ros_procs.kill(controller) == -9
    n_cmd = len(rec.commands)
    ros_node.spin_for(0.3)            # commands already in flight may still arrive
    n_cmd = len(rec.commands)
    last_step = rec.states[-1].step
    ros_node.spin_until(lambda: rec.states[-1].step >= last_step + 30 * DECIMATION, 20,
                        'the plant to keep publishing after the controller was killed', alive)
    assert len(rec.commands) == n_cmd, 'commands arrived after the controller was killed'
    held = rec.states[-1].m_sr[0]
    tail = [s for s in rec.states if s.step > last_step]
    assert all(s.m_sr[0] == held for s in tail[-20:]), 'plant must hold the last command'
    check_states(rec.states)

    # Restart it: commands resume and answer the new steps. Under a new name, which takes
    # the held channel with its first value (takeover "newest"); under the old one it
    # would be rejected as an impostor for the hold time (1000 s here).
    controller2 = ros_procs.start('probe_controller', '--device', 'UPFC1', '--scale', str(SCALE),
                                  '--ros-args', '-r', '__node:=probe_controller_2')
    restart_step = rec.states[-1].step
    ros_node.spin_until(lambda: any(c.answers_step > restart_step for c in rec.commands[n_cmd:])
                        and rec.states[-1].m_sr[0] != held, 30,
                        'commands from the restarted controller to be applied',
                        lambda: ros_procs.check_alive(plant, controller2))
    n1 = len(rec.states)
    ros_node.spin_until(lambda: len(rec.states) >= n1 + 20, 20, '20 more states', alive)
    new = rec.commands[n_cmd:]
    check_commands(new, {s.step for s in rec.states}, source='probe_controller_2')
    assert min(c.answers_step for c in new) > last_step
    silent = (kill_step, restart_step, held)
    resume = min(s.step for s in rec.states if s.step > restart_step and s.m_sr[0] != held)
    assert check_applied(rec.states, rec.commands, silent, resume) >= 60
    assert math.isfinite(rec.states[-1].m_sr[0])

    # Both stop cleanly on SIGINT.
    assert ros_procs.stop(controller2) == 0
    assert ros_procs.stop(plant) == 0


def test_plant_rejects_bad_commands(ros_procs, ros_node):
    """Non-finite, out-of-range and unknown-device commands never reach the plant state."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from upfc_ros_msgs.msg import DeviceCommand, UpfcCommand
    rec = Recorder(ros_node)
    pub = ros_node.node.create_publisher(
        UpfcCommand, '/upfc/command', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    plant = ros_procs.start('plant', '--decimation', str(DECIMATION), '--hold-time', '1000')
    alive = lambda: ros_procs.check_alive(plant)  # noqa: E731
    ros_node.wait_matched(rec.state_sub, timeout=30, procs=alive)
    ros_node.wait_matched(pub, timeout=30, procs=alive)

    def send(device, value):
        c = UpfcCommand(source='test', answers_step=rec.states[-1].step if rec.states else 0)
        c.devices = [DeviceCommand(device=device, channel_mask=DeviceCommand.M_SR, m_sr=value)]
        pub.publish(c)

    ros_node.spin_until(lambda: rec.states, 20, 'a state', alive)
    for device, value in (('UPFC1', math.nan), ('UPFC1', 5.0), ('nope', 0.5), ('UPFC1', -0.1)):
        send(device, value)
    send('UPFC1', 0.25)          # a valid one last: it must be applied
    ros_node.spin_until(lambda: rec.states[-1].m_sr[0] == 0.25, 20, 'the valid command', alive)
    assert all(s.m_sr[0] in (0.0, 0.25) for s in rec.states)
    ros_node.spin_until(lambda: "rejected command from 'test'" in ros_procs.log(plant), 10,
                        'the plant to log the rejection', alive)
    assert ros_procs.stop(plant) == 0
