"""How `upfc-ros launch` turns a scenario into processes (no ROS needed)."""
from upfc_ros.commands.launch import graph_commands
from upfc_ros.scenario import load_scenario


def _controllers(mode: str):
    sc = load_scenario("two_machine_leadlag")
    return [(name, args) for name, exe, args in graph_commands(sc, mode, 1.0, 1) if exe != "plant"]


def test_realtime_controllers_take_the_state_best_effort():
    ctrl = _controllers("realtime")
    assert {n for n, _ in ctrl} == {"regulator", "damper"}
    for _, args in ctrl:
        i = args.index("--state-reliability")
        assert args[i + 1] == "best_effort"


def test_lockstep_controllers_keep_the_reliable_default():
    for _, args in _controllers("lockstep"):
        assert "--state-reliability" not in args
