"""The public API for writing your own controller (docs/your_controller.md).

A controller is a class derived from :class:`Controller`, discrete-time at its own
``sample_period`` (s of sim time), that reads a :class:`GridSnapshot` (the content of
``/grid/state``) and sets the command channels it declares in ``channels``:

* ``channels``: ``(device, channel)`` pairs it owns, a channel being one of
  :data:`CHANNELS` (``m_sh``, ``phi_sh``, ``m_sr``, ``phi_sr``; docs/model.md, UPFC);
* ``reset(applied, measurement)``: called once when it activates, with the command the
  plant applies now (``n_upfc x 4``, columns in the order of :data:`CHANNELS`); set the
  states so that the first output equals it (bumpless start, docs/model.md 9);
* ``update(t, measurement) -> {channel: value}``: every ``sample_period``; only the
  declared channels, finite values, ``0 <= m <= m_max`` (else the plant rejects it);
* optional: ``set_reference(**refs)`` (``v_bus_ref``, ``vdc_ref`` in pu) and
  ``on_estimate(estimate)`` (an :class:`Estimate` from a parameter estimator).

Signed series injection (docs/controllers.md): a damper computes a signed amplitude
``u`` along the case's ``phi_SR0`` and sends ``m_SR = |u|``, ``phi_SR = phi_SR0`` or
``phi_SR0 + pi`` (:func:`signed_to_command`; :func:`command_to_signed` reads an applied
command back).

The same class runs

* in-process in a scenario, ``type: python:pkg.module:Class`` (``upfc-ros simulate``):
  the entry's ``params`` go to the constructor as keyword arguments, with ``name``,
  ``device``, ``machine`` and ``case`` when its signature names them
  (:mod:`upfc_ros.control.user`);
* as a ROS 2 node, :func:`run_node` (``ros2 run PKG PKG``): the machinery of the
  shipped controller nodes (:mod:`upfc_ros.nodes.controller_node`); or, for any class,
  ``python -m upfc_ros.api python:pkg.module:Class [node options]``, which is how
  ``upfc-ros launch`` starts a scenario's ``python:`` entries.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Sequence

from .control.base import CHANNELS, Channel, CommandUpdate, Controller, Estimate
from .control.lead_lag import command_to_signed, signed_to_command
from .control.user import load_class, type_name
from .grid.case import Case
from .grid.snapshot import GridSnapshot

__all__ = ["CHANNELS", "Case", "Channel", "CommandUpdate", "Controller", "Estimate", "GridSnapshot",
           "command_to_signed", "run_node", "signed_to_command", "type_name"]


def run_node(cls: type[Controller], argv: Sequence[str] | None = None, prog: str = "") -> int:
    """Run ``cls`` as a ROS 2 controller node until SIGINT/SIGTERM; return the exit status.

    The node is the one the shipped controllers run in: options ``--case``,
    ``--scenario S --controller NAME`` (the entry's params, device, machine and start
    time), ``--start-time``, ``--stop-time``, ``--sample-period`` and the rest
    (``--help``), and the constructor's plain parameters as ROS parameters
    (``--ros-args -p gain:=-5.0``); it subscribes ``/grid/state``, resets ``cls`` from the applied command
    at its start time (bumpless), answers its sample instants on ``/upfc/command``, each
    answer declaring the next step it answers (``next_step``: a lockstep plant waits for it
    then), logs and replaces a bad update by a command
    the plant rejects, and shuts down cleanly. ``prog`` is the executable's name and the
    default node name (default: the top-level package of ``cls``, which is the package
    and executable name ``upfc-ros new-controller`` generates)."""
    from .nodes.controller_node import _main

    argv = list(sys.argv if argv is None else argv)
    if not prog:
        prog = cls.__module__.split(".")[0] if cls.__module__ != "__main__" else Path(argv[0]).stem
    return _main(type_name(cls), argv, prog)


def _main(argv: Sequence[str]) -> int:
    """``python -m upfc_ros.api python:pkg.module:Class [node options]``."""
    from .config import ConfigError

    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print("usage: python -m upfc_ros.api python:pkg.module:Class [controller node options, --help]",
              file=sys.stderr)
        return 2
    try:
        cls = load_class(argv[1], "python -m upfc_ros.api", "TYPE")
    except ConfigError as exc:
        print(f"upfc_ros.api: {exc}", file=sys.stderr)
        return 2
    return run_node(cls, [argv[1], *argv[2:]])


if __name__ == "__main__":
    sys.exit(_main(sys.argv))
