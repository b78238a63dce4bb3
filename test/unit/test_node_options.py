"""Node options checked before ROS starts: the real-time priority's range."""
import pytest

from upfc_ros.nodes import controller_node, plant
from upfc_ros.nodes._common import PriorityError, rt_priority


@pytest.mark.parametrize("value, expected", [(0, 0), ("1", 1), (99, 99)])
def test_rt_priority_takes_normal_scheduling_and_linux_fifo_range(value, expected):
    assert rt_priority(value) == expected


@pytest.mark.parametrize("value", [-1, 100, 200, "x", 2.5j])
def test_rt_priority_outside_0_to_99_names_the_range(value):
    with pytest.raises(PriorityError, match=r"0 \(normal scheduling\) or a SCHED_FIFO priority 1-99"):
        rt_priority(value)


@pytest.mark.parametrize("parser", [plant.build_parser(), controller_node.build_parser("lead_lag_damper")])
def test_an_out_of_range_rt_priority_option_is_refused_with_the_range(parser, capsys):
    with pytest.raises(SystemExit):
        parser.parse_args(["--rt-priority", "200"])
    assert "argument --rt-priority: rt_priority must be 0 (normal scheduling) or a SCHED_FIFO priority 1-99, " \
           "not '200'" in capsys.readouterr().err


def test_the_recorder_refuses_a_negative_depth_and_names_the_fix():
    import argparse
    from upfc_ros.nodes.recorder import _depth
    assert _depth("0") == 0 and _depth("1000") == 1000
    for bad in ("-1", "lots"):
        with pytest.raises(argparse.ArgumentTypeError, match="must be 0 \\(keep all\\) or a positive number"):
            _depth(bad)
