"""The per-step rules of a closed loop, in one ROS-free place: when each controller runs
(:class:`Window`) and who owns each UPFC command channel (:class:`ChannelArbiter`).

The in-process loop (:mod:`upfc_ros.control.loop`), the plant node and the controller
nodes all call these, so the lockstep graph equals the in-process run by construction
(docs/graph.md, "The graph").

When a controller runs (:class:`Window`): it activates at the first step whose time is
``>= start`` (``reset`` from the applied command first: bumpless start, docs/model.md),
updates at that step and every ``sample_period`` after it (counted from the activation
step), and stops for good at the first step ``>= stop``.

Command rules (:class:`ChannelArbiter`):

* validation: a command for an unknown device, with an empty or unknown channel mask,
  with more ``devices[]`` entries than the case has UPFCs, with a non-finite value, an
  ``m`` outside ``[0, m_max]``, a phase outside ``[-2 pi, 2 pi]`` (``grid.simulator.PHASE_BOUND``), answering a step that has
  not been published yet or one older than ``max_age_steps`` is *rejected*: counted,
  its reason kept, and nothing of it reaches the integrator (all or nothing per
  message); with the hold enforced (real time), so is one answering a step more than
  ``hold_time`` old: the hold would fail it safe at the next step, and accepting it
  would re-join a lagging controller only to drop it again, every step;
* admission (the command policy, :class:`CommandPolicy`): the sources allowed on each
  channel (the scenario's controllers on their channels by default, or any source in
  ``open`` mode); a command from another source, or on a channel its source may not
  own or was deactivated on, is rejected (``unlisted``). A source is bound at its join
  to the writer that sent it (the DDS publisher GUID; ``None`` in-process): a command
  under its name from another writer is rejected (``impersonation``) until the bound
  one has been silent for ``hold_time`` or dropped (a restarted controller re-binds).
  Joins are rate-limited (``join_rate`` per s of wall time, ``join_burst`` at once:
  ``join_rate``); in ``open`` mode a source joins only with its first value, so one that
  never sends a value never makes lockstep wait for it;
* ownership: each channel has at most one owner; with ``takeover = "newest"`` a source
  that starts sending on a channel takes it over (the newest claim wins: make-before-break
  swaps, and in a loop the controller activated last); with ``"switch"`` an owned channel
  moves only by :meth:`ChannelArbiter.switch` (make-before-break: the activated source
  takes it at its next value). Values from a source on a channel it does not own are
  ignored; a channel without owner goes to the first allowed source that sends on it;
* hold and fail-safe: a channel whose owner has been silent for ``hold_time`` s of sim
  time returns to its operating-point value and has no owner;
* lockstep: each command declares the next step its source will answer (``next_step``:
  the next step its :class:`Window` may update or activate at, :meth:`Window.next_step`;
  by default the next step); at step ``k`` the plant waits until every joined, not
  dropped source that declared a step ``<= k`` has answered ``k``, so a controller sampled
  every 10 ms costs one exchange in ten; a source silent past the wall-clock timeout is
  dropped and its channels fail safe at once; a source joins with its first valid command.
  In real time a source is silent when it has not answered for ``hold_time`` after the
  step it declared.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..grid.case import Case
from ..grid.simulator import command_value_error
from .base import CHANNEL_INDEX, Channel, CommandUpdate

NEVER = 2**64 - 1  # a ``next_step`` that never comes: the source will not answer again (``uint64`` max)


@dataclass
class Window:
    """When one controller runs: from the first step at or after ``start`` (s of sim time)
    to the first at or after ``stop``, every ``sample_period`` counted from its
    activation step."""

    start: float = 0.0
    stop: float = math.inf
    sample_period: float = 1e-3  # s
    active: bool = False
    start_step: int = -1  # the activation step; -1 until then
    period_steps: int = 1

    def advance(self, k: int, t: float, dt: float) -> tuple[bool, bool]:
        """Move to step ``k`` at ``t = k dt``; return ``(starts, due)``: whether the
        controller activates now (the caller resets it from the applied command before
        its update) and whether it updates at ``k``. A stopped controller never
        restarts."""
        eps = 1e-9 * dt
        if self.active and t >= self.stop - eps:
            self.active = False
        starts = not self.active and self.start_step < 0 and t >= self.start - eps
        if starts:
            self.active, self.start_step = True, k
            self.period_steps = max(1, int(round(self.sample_period / dt)))
        return starts, self.active and (k - self.start_step) % self.period_steps == 0

    def would_run(self, k: int, t: float, dt: float) -> bool:
        """Whether :meth:`advance` to step ``k`` would return ``starts`` or ``due``,
        without moving there."""
        eps = 1e-9 * dt
        if self.active:
            return t < self.stop - eps and (k - self.start_step) % self.period_steps == 0
        return self.start_step < 0 and t >= self.start - eps

    def next_step(self, k: int, dt: float) -> int:
        """After :meth:`advance` to ``k``: the first step after ``k`` at which it may
        return ``starts`` or ``due`` (the step a lockstep plant must wait for this
        controller's answer). Never later than that step: a not yet active window
        names the step of ``start`` rounded down (a step too early is answered with an
        empty command and a new ``next_step``); :data:`NEVER` once stopped."""
        if self.active:
            return k + self.period_steps - (k - self.start_step) % self.period_steps
        if self.start_step >= 0 or math.isinf(self.start):
            return NEVER
        return max(k + 1, int(self.start / dt))


@dataclass
class Verdict:
    accepted: bool
    reason: str = ""
    kind: str = ""  # of a rejection: mask, future, stale, late, device, finite, range, unlisted, impersonation, join_rate
    repeat: bool = False  # accepted, and the source had answered this step already (a re-published state)


@dataclass
class Source:
    name: str
    last_step: int = -1  # last plant step it answered
    next_step: int = 0  # the next step it will answer (declared with its last command)
    dropped: bool = False
    claimed: set[Channel] = field(default_factory=set)  # channels it has sent on
    writer: bytes | None = None  # the writer it is bound to (DDS publisher GUID), from its join


@dataclass
class CommandPolicy:
    """Who may command which channel (see the module docstring): ``allowed`` maps each
    source to the channels it may own (``None``: ``open``, any source on any channel);
    ``takeover`` is ``"newest"`` (a new claim takes an owned channel) or ``"switch"``
    (only :meth:`ChannelArbiter.switch` moves one)."""

    allowed: dict[str, set[Channel]] | None = None
    takeover: str = "newest"
    join_rate: float = 2.0  # joins per s of wall time, sustained
    join_burst: float = 8.0  # joins at once (a scenario's controllers at start)

    def __post_init__(self) -> None:
        if self.takeover not in ("newest", "switch"):
            raise ValueError(f"takeover must be newest or switch, not {self.takeover!r}")


@dataclass
class ChannelArbiter:
    """Validation, ownership, hold and fail-safe of the UPFC command channels."""

    case: Case
    cmd0: np.ndarray  # operating-point command (n_upfc x 4)
    dt: float
    hold_time: float = 0.1  # s of sim time
    max_age_steps: int = 1000
    hold: bool = True  # enforce the hold (real time); lockstep drops silent sources instead
    policy: CommandPolicy = field(default_factory=CommandPolicy)
    cmd: np.ndarray = field(init=False)
    owners: dict[Channel, str] = field(default_factory=dict)
    sources: dict[str, Source] = field(default_factory=dict)
    rejected: int = 0
    last_rejection: str = ""
    log: list[str] = field(default_factory=list)  # ownership changes, drops, fail-safes
    rejected_by_kind: dict[str, int] = field(default_factory=dict)
    armed: dict[Channel, str] = field(default_factory=dict)  # switch: channel -> source taking it at its next value
    blocked: set[tuple[str, Channel]] = field(default_factory=set)  # deactivated (source, channel)
    revision: int = 0  # counts the writes to ``cmd`` (the plant applies it to the simulator only when it moved)

    def __post_init__(self) -> None:
        self.cmd = self.cmd0.copy()
        self._devices = {u.name: (j, u) for j, u in enumerate(self.case.upfcs)}
        self._tokens, self._token_time = self.policy.join_burst, -math.inf

    def channels(self) -> list[Channel]:
        """Every channel of every device, in the case's order."""
        return [(u.name, ch) for u in self.case.upfcs for ch in CHANNEL_INDEX]

    def _admit(self, source: str, update: CommandUpdate) -> Verdict | None:
        """The command policy's rejection of ``source`` sending ``update``, or None."""
        allowed = self.policy.allowed
        if allowed is not None and source not in allowed:
            return Verdict(False, f"source {source[:40]!r} is not allowed to command (command policy: "
                                  f"{', '.join(sorted(allowed)) or 'nobody'})", "unlisted")
        for ch in update:
            if (source, ch) in self.blocked or (allowed is not None and ch not in allowed[source]):
                return Verdict(False, f"source {source[:40]!r} may not own {ch[0]}.{ch[1]}", "unlisted")
        return None

    def _join_allowed(self, now: float | None) -> bool:
        """Take a join token (wall time ``now``; None: no limit, in-process)."""
        if now is None:
            return True
        p = self.policy
        self._tokens = min(p.join_burst, self._tokens + (now - self._token_time) * p.join_rate) \
            if math.isfinite(self._token_time) else p.join_burst
        self._token_time = now
        if self._tokens < 1.0:
            return False
        self._tokens -= 1.0
        return True

    def _reject(self, source: str, verdict: Verdict) -> Verdict:
        self.rejected += 1
        self.rejected_by_kind[verdict.kind] = self.rejected_by_kind.get(verdict.kind, 0) + 1
        self.last_rejection = f"{source[:40]}: {verdict.reason}"
        return verdict

    @property
    def max_entries(self) -> int:
        """The most ``devices[]`` entries a command may have: one per UPFC of the case."""
        return len(self._devices)

    def validate(self, update: CommandUpdate, answers_step: int, step: int,
                 mask_ok: bool = True, n_entries: int = 0) -> Verdict:
        """The rules of the module docstring, per message; ``n_entries`` is the length of
        its ``devices[]`` (checked first: a long list is refused before it is read)."""
        if n_entries > self.max_entries:
            return Verdict(False, f"{n_entries} devices[] entries, more than the case's "
                                  f"{self.max_entries} UPFC(s)", "devices")
        if not mask_ok:
            return Verdict(False, "channel mask is empty or has unknown bits", "mask")
        if answers_step > step:
            return Verdict(False, f"answers step {answers_step}, which is not published yet (now {step})", "future")
        if answers_step < step - self.max_age_steps:
            return Verdict(False, f"stale: answers step {answers_step}, now {step}", "stale")
        if self.hold and step - answers_step > self.hold_steps:
            return Verdict(False, f"late: answers step {answers_step}, more than the hold time "
                                  f"{self.hold_time:g} s before now (step {step})", "late")
        for (device, ch), v in update.items():
            if device not in self._devices:
                return Verdict(False, f"unknown device {device!r}", "device")
            reason = command_value_error(self._devices[device][1], ch, v)
            if reason:
                return Verdict(False, reason, "range" if math.isfinite(v) else "finite")
        return Verdict(True)

    @property
    def hold_steps(self) -> int:
        """``hold_time`` in steps."""
        return int(round(self.hold_time / self.dt))

    def silent_steps(self, src: Source, step: int) -> int:
        """Steps ``src`` has been silent at ``step``: since its last answer or, if it
        declared a later ``next_step``, since the step before that one (one that declared
        :data:`NEVER`, a stopped controller, is silent from its last answer)."""
        expected = src.last_step if src.next_step == NEVER else max(src.last_step, src.next_step - 1)
        return step - expected

    def offer(self, source: str, update: CommandUpdate, answers_step: int, step: int,
              mask_ok: bool = True, writer: bytes | None = None, now: float | None = None,
              n_entries: int = 0, next_step: int = 0) -> Verdict:
        """Take a command from ``source``, sent by ``writer`` (its publisher's GUID) at
        wall time ``now`` (for the join rate), declaring the next step it will answer
        (``next_step``; 0 or not after ``answers_step``: the next step); returns whether
        it was accepted."""
        verdict = self.validate(update, answers_step, step, mask_ok, n_entries)
        if verdict.accepted:
            verdict = self._admit(source, update) or verdict
        if not verdict.accepted:
            return self._reject(source, verdict)
        src = self.sources.get(source)
        if src is not None and not src.dropped and writer != src.writer:
            if self.silent_steps(src, step) <= self.hold_steps:
                return self._reject(source, Verdict(
                    False, f"impersonation: a command as {source[:40]!r} from another writer than the "
                           f"one it joined with", "impersonation"))
            self.log.append(f"step {step}: {source} re-bound to a new writer (the old one silent)")
            src.writer = writer
        if src is None or src.dropped:
            if self.policy.allowed is None and not update:
                return verdict  # open mode: joins with its first value (an empty command never makes lockstep wait)
            if not self._join_allowed(now):
                return self._reject(source, Verdict(False, "joins rate-limited: too many new sources",
                                                    "join_rate"))
            src = self.sources[source] = Source(source, writer=writer)
            self.log.append(f"step {step}: {source} joined")
        if src.last_step >= answers_step:
            verdict = Verdict(True, repeat=True)
        else:
            src.last_step = answers_step
            src.next_step = max(answers_step + 1, next_step)
        for ch, v in update.items():
            owner = self.owners.get(ch)
            if owner != source:
                armed = self.armed.get(ch) == source
                if owner is not None and not armed and (self.policy.takeover == "switch" or ch in src.claimed):
                    continue  # a newer claim owns it, or only a switch moves it
                self.armed.pop(ch, None)
                self.owners[ch] = source
                self.log.append(f"step {step}: {ch[0]}.{ch[1]} owner {owner or '-'} -> {source}")
            src.claimed.add(ch)
            j = self._devices[ch[0]][0]
            self.cmd[j, CHANNEL_INDEX[ch[1]]] = v
            self.revision += 1
        return verdict

    def switch(self, source: str, channels: list[Channel], activate: bool, step: int) -> tuple[bool, str]:
        """Activate (allow, and make owner at its next value: make-before-break) or
        deactivate (disallow, and fail safe what it owned) ``source`` on ``channels``
        (empty: all). Returns ``(ok, message)``; nothing changes when not ok."""
        channels = list(channels) or self.channels()
        unknown = [f"{d}.{c}" for d, c in channels if d not in self._devices or c not in CHANNEL_INDEX]
        if not source or unknown:
            return False, (f"refused: unknown channel(s) {', '.join(unknown)[:200]}; known: "
                           f"{', '.join(f'{d}.{c}' for d, c in self.channels())}") if unknown \
                else "refused: empty source name"
        done = []
        for ch in channels:
            name = f"{ch[0]}.{ch[1]}"
            if activate:
                self.blocked.discard((source, ch))
                if self.policy.allowed is not None:
                    self.policy.allowed.setdefault(source, set()).add(ch)
                if self.owners.get(ch) == source:
                    done.append(f"{name}: {source} already owner")
                else:
                    self.armed[ch] = source
                    done.append(f"{name}: {source} takes it at its next value "
                                f"(owner {self.owners.get(ch) or '-'} until then)")
            else:
                self.blocked.add((source, ch))
                if self.armed.get(ch) == source:
                    del self.armed[ch]
                if self.owners.get(ch) == source:
                    self._fail_safe(ch, step, f"{source} deactivated")
                    done.append(f"{name}: {source} deactivated, operating-point value")
                else:
                    done.append(f"{name}: {source} deactivated")
        self.log.append(f"step {step}: switch: " + "; ".join(done))
        return True, "; ".join(done)

    def release(self, source: str, step: int, why: str) -> None:
        """Drop ``source``: its channels return to the operating point now."""
        src = self.sources.get(source)
        if src is not None:
            src.dropped = True
        for ch in [c for c, o in self.owners.items() if o == source]:
            self._fail_safe(ch, step, why)

    def _fail_safe(self, ch: Channel, step: int, why: str) -> None:
        """``ch`` back to its operating-point value, without owner."""
        del self.owners[ch]
        j = self._devices[ch[0]][0]
        k = CHANNEL_INDEX[ch[1]]
        self.cmd[j, k] = self.cmd0[j, k]
        self.revision += 1
        self.log.append(f"step {step}: {ch[0]}.{ch[1]} fail-safe to {self.cmd0[j, k]:.6g} ({why})")

    def enforce_hold(self, step: int) -> None:
        """Fail safe every channel whose owner has been silent for ``hold_time`` (when
        the hold is enforced)."""
        if not self.hold:
            return
        for name in {o for o in self.owners.values()}:
            if self.silent_steps(self.sources[name], step) > self.hold_steps:
                self.release(name, step, f"{name} silent for {self.hold_time:g} s")

    def waiting_for(self, step: int) -> list[str]:
        """Lockstep: joined, not dropped sources that declared a step ``<= step`` as
        their next and have not answered ``step``."""
        return [s.name for s in self.sources.values()
                if not s.dropped and s.last_step < step and s.next_step <= step]

    def owner_table(self) -> tuple[list[str], list[str]]:
        names, owners = [], []
        for u in self.case.upfcs:
            for ch in CHANNEL_INDEX:
                names.append(f"{u.name}.{ch}")
                owners.append(self.owners.get((u.name, ch), ""))
        return names, owners
