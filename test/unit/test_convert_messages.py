"""The reused messages of the 1 ms path (upfc_ros/convert.py): a GridState and an
UpfcCommand filled again and again carry each step's values bit for bit, through real
CDR serialization (rclpy.serialization, the bytes DDS sends)."""
import dataclasses
import math

import numpy as np
import pytest

from upfc_ros import convert
from upfc_ros.grid import Simulator
from upfc_ros.grid.snapshot import SERIES


def test_a_reused_state_message_carries_each_snapshot_exactly():
    from rclpy.serialization import deserialize_message, serialize_message
    from upfc_ros_msgs.msg import GridState
    sim = Simulator("two_machine")
    sim.set_command(sim.cmd0 + np.array([[0.01, 0.02, 0.03, 0.04]]))  # every step moves every series
    first = sim.snapshot()
    reused = convert.StateMessage(first)
    for _ in range(3):
        sim.step()
        snap = sim.snapshot()
        back = convert.msg_to_snapshot(deserialize_message(serialize_message(reused.fill(snap)), GridState))
        assert back.step == snap.step and back.t == snap.t
        for f in SERIES:
            assert np.array_equal(getattr(back, f), getattr(snap, f)), f
        assert not np.array_equal(back.delta, first.delta)
    opened = dataclasses.replace(snap, open_branches=["L1"], active_faults=["line L1 at 0.95"])
    msg = reused.fill(opened)  # lists that change are sent as they are now
    assert list(msg.open_branches) == ["L1"] and list(msg.active_faults) == ["line L1 at 0.95"]


@pytest.mark.parametrize("update", [{("UPFC1", "m_sr"): 0.05, ("UPFC1", "phi_sr"): -1.25}, {}])
def test_a_reused_command_message_equals_a_fresh_one(update):
    from rclpy.serialization import serialize_message
    reused = convert.CommandMessage("damper")
    reused.fill({("UPFC1", "m_sh"): 0.5}, 1, 0.001, 2)  # another layout first
    for k in (10, 11):
        values = {ch: v + k for ch, v in update.items()}
        got = reused.fill(values, k, k * 1e-3, k + 1)
        assert serialize_message(got) == serialize_message(convert.update_to_msg(values, "damper", k, k * 1e-3, k + 1))
        assert convert.msg_to_update(got) == values and got.next_step == k + 1
        assert got.stamp.sec == 0 and math.isclose(got.stamp.nanosec, k * 1e6)
