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
    return set_stamp(Time(), t)


def set_stamp(msg: Time, t: float) -> Time:
    """Write sim time ``t`` (s) into the ``builtin_interfaces/Time`` ``msg`` (a message
    reused at every step); return it."""
    sec = int(math.floor(t))
    msg.sec, msg.nanosec = sec, min(int(round((t - sec) * 1e9)), 999_999_999)
    return msg


def _floats(values: np.ndarray) -> array.array:
    a = array.array("d")
    a.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return a


class StateMessage:
    """One reusable ``GridState`` for a publisher of one case's snapshots (the plant's
    1 ms path allocates no message).

    The name lists are set once. Each float array field holds one ``array.array('d')``
    for the life of the message, and :meth:`fill` copies a snapshot's values into it
    through a NumPy view of its buffer (no per-element Python; rclpy's C conversion
    reads an ``array.array`` field by its buffer, one ``memcpy``). The fault and branch
    lists are assigned only when they change (rarely: an event)."""

    def __init__(self, s: GridSnapshot) -> None:
        self.msg = GridState()
        self.msg.case_name = s.case_name
        self.msg.bus_names = list(s.bus_names)
        self.msg.machine_names = list(s.machine_names)
        self.msg.upfc_names = list(s.upfc_names)
        self._views = []
        for f in SERIES:
            setattr(self.msg, f, _floats(getattr(s, f)))  # the setter stores a copy: view the message's own
            self._views.append((f, np.frombuffer(getattr(self.msg, f), dtype=np.float64)))  # never resized
        self._lists: tuple[tuple[str, ...], tuple[str, ...]] | None = None

    def fill(self, s: GridSnapshot) -> GridState:
        msg = self.msg
        set_stamp(msg.stamp, s.t)
        msg.step = s.step
        msg.sim_time = s.t
        msg.topology_version = s.topology_version
        for f, view in self._views:
            view[:] = getattr(s, f)
        lists = (tuple(s.active_faults), tuple(s.open_branches))
        if lists != self._lists:
            self._lists = lists
            msg.active_faults, msg.open_branches = list(lists[0]), list(lists[1])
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


def update_to_msg(update: CommandUpdate, source: str, step: int, t: float, next_step: int = 0) -> UpfcCommand:
    """A controller's channel values as one ``UpfcCommand`` answering ``step``, declaring
    ``next_step`` (the next step the source answers; 0: the next step)."""
    return CommandMessage(source).fill(update, step, t, next_step)


class CommandMessage:
    """One reusable ``UpfcCommand`` of one source (a controller's per-state path
    allocates no message): the ``DeviceCommand`` entries of each set of channels are
    built once, :meth:`fill` writes the values, the stamp and the steps into them."""

    def __init__(self, source: str) -> None:
        self.msg = UpfcCommand()
        self.msg.source = source
        self._layouts: dict[tuple, tuple[list[DeviceCommand], list[tuple[DeviceCommand, str]]]] = {}

    def fill(self, update: CommandUpdate, step: int, t: float, next_step: int = 0) -> UpfcCommand:
        msg = self.msg
        set_stamp(msg.stamp, t)
        msg.answers_step = step
        msg.next_step = next_step
        keys = tuple(update)
        layout = self._layouts.get(keys)
        if layout is None:
            per_device: dict[str, DeviceCommand] = {}
            slots = []
            for device, ch in keys:
                d = per_device.setdefault(device, DeviceCommand(device=device, channel_mask=0))
                d.channel_mask |= MASK_BITS[ch]
                slots.append((d, ch))
            layout = self._layouts[keys] = (list(per_device.values()), slots)
        msg.devices = layout[0]
        for (d, ch), value in zip(layout[1], update.values()):
            setattr(d, ch, float(value))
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
