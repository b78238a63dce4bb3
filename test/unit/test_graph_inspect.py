"""The pieces of `upfc-ros topic echo|hz` that need no graph: the YAML with .msg comments
and the rate meter (issue 17)."""
from __future__ import annotations

import math
import re

import pytest
import yaml

from upfc_ros.graph_inspect import RateMeter, field_comments, format_message


def test_echo_yaml_round_trips_with_each_fields_comment():
    from upfc_ros_msgs.msg import DeviceCommand, GridEvent, UpfcCommand
    cmd = UpfcCommand(source="damper", answers_step=42, next_step=52)
    cmd.stamp.sec, cmd.stamp.nanosec = 3, 500
    cmd.devices = [DeviceCommand(device="UPFC1", channel_mask=DeviceCommand.M_SR, m_sr=0.125, phi_sr=-1.5),
                   DeviceCommand(device="UPFC2", channel_mask=3, m_sh=0.5)]
    lines = format_message(cmd, field_comments("upfc_ros_msgs/msg/UpfcCommand"))
    doc = yaml.safe_load("\n".join(lines))
    assert doc == {"stamp": {"sec": 3, "nanosec": 500}, "source": "damper", "answers_step": 42, "next_step": 52,
                   "devices": [
        {"device": "UPFC1", "channel_mask": 4, "m_sh": 0.0, "phi_sh": 0.0, "m_sr": 0.125, "phi_sr": -1.5},
        {"device": "UPFC2", "channel_mask": 3, "m_sh": 0.5, "phi_sh": 0.0, "m_sr": 0.0, "phi_sr": 0.0}]}
    assert "  phi_sr: -1.5  # rad, phase of the series converter, in [-2 pi, 2 pi]" in lines          # nested type's comment
    assert "answers_step: 42  # GridState.step this command answers" in lines
    ev = GridEvent(kind="fault", target='L1 "a"', p=math.nan, time=math.inf)
    doc = yaml.safe_load("\n".join(format_message(ev, {})))
    assert doc["target"] == 'L1 "a"' and math.isnan(doc["p"]) and doc["time"] == math.inf
    assert not any("#" in ln for ln in format_message(ev, {}))


def test_rate_meter_gives_rate_and_jitter_of_the_intervals():
    m = RateMeter(window=5)
    assert m.summary() is None
    for t_ms in (0, 1, 2, 3, 4, 7, 8, 9):          # 1 ms, then a 3 ms gap; the window keeps the last 5
        m.add(t_ms * 1_000_000)
    got = re.fullmatch(r"average rate: ([\d.]+) Hz  min ([\d.]+) ms  max ([\d.]+) ms  "
                       r"std dev \(jitter\) ([\d.]+) ms  window 5", m.summary())
    rate, lo, hi, sd = (float(x) for x in got.groups())
    assert rate == pytest.approx(4 / 6e-3) and (lo, hi) == (1.0, 3.0)               # intervals 1, 3, 1, 1 ms
    assert sd == pytest.approx(math.sqrt(0.75), abs=1e-3) and m.count == 8
