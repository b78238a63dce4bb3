"""Messages <-> core objects: the only place that knows both sides (the nodes, the bag
tools and the replay use it).

``GridState`` <-> :class:`~upfc_ros.grid.snapshot.GridSnapshot`, ``UpfcCommand`` <->
channel updates, ``GridEvent`` <-> :class:`~upfc_ros.grid.events.Event`. Float arrays
travel as ``array.array('d')`` built from the NumPy buffers (exact float64, no
rounding), so a snapshot rebuilt from a message equals the plant's bit for bit.
"""

from __future__ import annotations

import array
import math

import numpy as np
from builtin_interfaces.msg import Time
from upfc_ros_msgs.msg import DeviceCommand, GridEvent, GridState, UpfcCommand

from .control.base import CHANNELS, CommandUpdate
from .grid.events import Event
from .grid.snapshot import SERIES, GridSnapshot

MASK_BITS = {ch: getattr(DeviceCommand, ch.upper()) for ch in CHANNELS}  # M_SH, PHI_SH, M_SR, PHI_SR
ALL_BITS = sum(MASK_BITS.values())


def stamp(t: float) -> Time:
    """Sim time (s) as ``builtin_interfaces/Time``."""
    sec = int(math.floor(t))
    return Time(sec=sec, nanosec=min(int(round((t - sec) * 1e9)), 999_999_999))


def _floats(values: np.ndarray) -> array.array:
    a = array.array("d")
    a.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return a


class StateMessage:
    """One reusable ``GridState`` for a publisher of one case's snapshots.

    The name lists are set once: rclpy type-checks a list field element by element on
    every assignment, which cost about 40 % of building the message at 1 kHz. Each
    :meth:`fill` sets the numbers, the stamp and the fault/branch lists."""

    def __init__(self, s: GridSnapshot) -> None:
        self.msg = GridState()
        self.msg.case_name = s.case_name
        self.msg.bus_names = list(s.bus_names)
        self.msg.machine_names = list(s.machine_names)
        self.msg.upfc_names = list(s.upfc_names)

    def fill(self, s: GridSnapshot) -> GridState:
        msg = self.msg
        msg.stamp = stamp(s.t)
        msg.step = s.step
        msg.sim_time = s.t
        msg.topology_version = s.topology_version
        for f in SERIES:
            setattr(msg, f, _floats(getattr(s, f)))
        msg.active_faults = list(s.active_faults)
        msg.open_branches = list(s.open_branches)
        return msg


def msg_to_snapshot(msg: GridState) -> GridSnapshot:
    """The snapshot ``msg`` holds; its arrays are views of the message's (no copy)."""
    arrays = {f: np.frombuffer(getattr(msg, f), dtype=np.float64) for f in SERIES}
    return GridSnapshot(
        step=int(msg.step), t=float(msg.sim_time), topology_version=int(msg.topology_version),
        case_name=msg.case_name, bus_names=list(msg.bus_names),
        machine_names=list(msg.machine_names), upfc_names=list(msg.upfc_names),
        active_faults=list(msg.active_faults), open_branches=list(msg.open_branches), **arrays,
    )


def update_to_msg(update: CommandUpdate, source: str, step: int, t: float) -> UpfcCommand:
    """A controller's channel values as one ``UpfcCommand`` answering ``step``."""
    msg = UpfcCommand()
    msg.stamp = stamp(t)
    msg.source = source
    msg.answers_step = step
    per_device: dict[str, DeviceCommand] = {}
    for (device, ch), value in update.items():
        d = per_device.setdefault(device, DeviceCommand(device=device, channel_mask=0))
        d.channel_mask |= MASK_BITS[ch]
        setattr(d, ch, float(value))
    msg.devices = list(per_device.values())
    return msg


def msg_to_update(msg: UpfcCommand) -> CommandUpdate:
    """The channel values a command sets (mask bits only; validation is the plant's)."""
    out: CommandUpdate = {}
    for d in msg.devices:
        for ch in CHANNELS:
            if d.channel_mask & MASK_BITS[ch]:
                out[(d.device, ch)] = float(getattr(d, ch))
    return out


def event_to_msg(ev: Event) -> GridEvent:
    msg = GridEvent()
    msg.kind = ev.kind
    msg.time = float(ev.time)
    msg.target = ev.target
    msg.bus, msg.line, msg.machine = ev.bus or "", ev.line or "", ev.machine or ""
    msg.fraction = float(ev.fraction)
    msg.fault_r, msg.fault_x = float(ev.fault_r), float(ev.fault_x)
    msg.open_line = bool(ev.open_line)
    msg.p = float("nan") if ev.p is None else ev.p
    msg.q = float("nan") if ev.q is None else ev.q
    msg.scale = float("nan") if ev.scale is None else ev.scale
    msg.value = float("nan") if ev.value is None else ev.value
    msg.detail = ev.detail
    return msg


def event_targets(msg, buses: set[str], lines: set[str], machines: set[str]) -> dict[str, str]:
    """The ``bus``/``line``/``machine`` a ``GridEvent`` names. Without them (a bag
    recorded before the explicit fields, or a sender that sets only ``target``) the one
    ``target`` is classified by the case's names, and a clear's line may be
    ``line=NAME`` in ``detail`` (the old schema's way)."""
    d = {k: getattr(msg, k) for k in ("bus", "line", "machine") if getattr(msg, k, "")}
    if d:
        return d
    tgt = msg.target
    if tgt in machines:
        d["machine"] = tgt
    elif tgt in lines:
        d["line"] = tgt
    elif tgt:
        d["bus"] = tgt  # a bus, or unknown: the event check names it
    extra_line = [w[5:] for w in msg.detail.split() if w.startswith("line=")]
    if extra_line:
        d["line"] = extra_line[0]
    return d


def msg_to_event_dict(msg: GridEvent, buses: set[str], lines: set[str], machines: set[str]) -> dict:
    """A ``GridEvent`` as the mapping :func:`~upfc_ros.grid.events.parse_event` validates.

    NaN marks an unset number; a negative ``time`` means now (the caller fills in the
    time); a NaN or infinite time is passed on for the event check to refuse."""
    d: dict = {"kind": msg.kind, **event_targets(msg, buses, lines, machines)}
    if msg.time >= 0 or not math.isfinite(msg.time):
        d["time"] = msg.time
    if msg.kind == "fault":
        d["fraction"] = msg.fraction
        d["fault_r"], d["fault_x"] = msg.fault_r, msg.fault_x if msg.fault_x or msg.fault_r else 1e-5
    for f in ("p", "q", "scale", "value"):
        v = getattr(msg, f)
        if not math.isnan(v):
            d[f] = v
    if msg.open_line:
        d["open_line"] = True
    return d


def mask_is_valid(mask: int) -> bool:
    return 0 < mask <= ALL_BITS
