"""The per-step rules: controller windows and command validation, ownership, hold and fail-safe (upfc_ros/control/schedule.py)."""

import math

import numpy as np
import pytest

from upfc_ros.control.base import Controller
from upfc_ros.control.loop import Entry, run_closed_loop
from upfc_ros.control.schedule import NEVER, ChannelArbiter, Window
from upfc_ros.grid.case import load_case
from upfc_ros.grid.simulator import CommandError, Simulator

M_SR, PHI_SR = ("UPFC1", "m_sr"), ("UPFC1", "phi_sr")


@pytest.fixture
def arb():
    case = load_case("two_machine")
    return ChannelArbiter(case, Simulator(case).cmd0, 1e-3, hold_time=0.1, max_age_steps=1000)


@pytest.mark.parametrize("update, answers, mask_ok, kind", [
    ({M_SR: math.nan}, 500, True, "finite"),
    ({M_SR: 1.5}, 500, True, "range"),
    ({("UPFC9", "m_sr"): 0.1}, 500, True, "device"),
    ({M_SR: 0.1}, 501, True, "future"),
    ({M_SR: 0.1}, 500 - 1001, True, "stale"),
    ({M_SR: 0.1}, 500 - 101, True, "late"),   # older than the 0.1 s hold
    ({M_SR: 0.1}, 500, False, "mask"),
])
def test_a_bad_command_is_rejected_counted_and_changes_nothing(arb, update, answers, mask_ok, kind):
    before = arb.cmd.copy()
    v = arb.offer("rogue", update, answers, 500, mask_ok)
    assert not v.accepted and v.kind == kind and v.reason
    assert arb.rejected == 1 and "rogue" not in arb.sources and not arb.owners
    assert np.array_equal(arb.cmd, before)


def test_the_newest_claim_owns_a_channel_and_the_old_owner_is_ignored(arb):
    assert arb.offer("lead_lag", {M_SR: 0.02, PHI_SR: 1.5}, 10, 10).accepted
    assert arb.offer("damper", {M_SR: 0.03, PHI_SR: 1.6}, 11, 11).accepted
    assert arb.owners[M_SR] == "damper"
    arb.offer("lead_lag", {M_SR: 0.05, PHI_SR: 1.4}, 12, 12)  # accepted, but it owns nothing now
    assert arb.cmd[0, 2] == 0.03 and arb.cmd[0, 3] == 1.6
    assert "step 11: UPFC1.m_sr owner lead_lag -> damper" in arb.log


def test_a_silent_owner_fails_safe_after_the_hold_time_in_real_time(arb):
    arb.offer("lead_lag", {M_SR: 0.02}, 10, 10)
    arb.enforce_hold(110)  # 100 steps = 0.1 s: still held
    assert arb.owners[M_SR] == "lead_lag" and arb.cmd[0, 2] == 0.02
    arb.enforce_hold(111)
    assert M_SR not in arb.owners and arb.cmd[0, 2] == arb.cmd0[0, 2]
    assert arb.log[-1].startswith("step 111: UPFC1.m_sr fail-safe to 0")


def test_a_lagging_controller_is_rejected_not_rejoined_and_dropped_every_step(arb):
    arb.offer("lead_lag", {M_SR: 0.02}, 10, 10)
    for step in range(111, 131):  # its answers arrive 101 steps late
        arb.enforce_hold(step)
        assert not arb.offer("lead_lag", {M_SR: 0.02}, step - 101, step).accepted
    joins = [line for line in arb.log if "joined" in line]
    assert len(joins) == 1 and arb.rejected == 20 and M_SR not in arb.owners


def test_lockstep_has_no_hold_and_accepts_late_answers(arb):
    arb.hold = False
    arb.offer("lead_lag", {M_SR: 0.02}, 10, 10)
    arb.enforce_hold(5000)
    assert arb.owners[M_SR] == "lead_lag"
    assert arb.offer("lead_lag", {M_SR: 0.03}, 500, 700).accepted


def test_an_answer_repeated_for_a_re_published_state_is_accepted_and_marked(arb):
    first = arb.offer("damper", {M_SR: 0.02}, 0, 0)
    again = arb.offer("damper", {M_SR: 0.02}, 0, 0)
    assert first.accepted and not first.repeat
    assert again.accepted and again.repeat and arb.rejected == 0 and arb.cmd[0, 2] == 0.02
    assert not arb.offer("damper", {M_SR: 0.02}, 1, 1).repeat


def test_a_window_activates_once_updates_every_period_from_its_start_and_never_restarts():
    dt = 1e-3
    w = Window(start=0.005, stop=0.0125, sample_period=3e-3)
    ticks = [w.advance(k, k * dt, dt) for k in range(30)]
    assert [k for k, (starts, _) in enumerate(ticks) if starts] == [5]
    assert [k for k, (_, due) in enumerate(ticks) if due] == [5, 8, 11]  # stopped at 13
    assert w.start_step == 5 and w.period_steps == 3 and not w.active


class _Constant(Controller):
    """Sets UPFC1.m_sr to a constant from its activation on."""

    def __init__(self, name: str, value: float) -> None:
        self.name, self.value = name, value
        self.channels = (M_SR,)

    def reset(self, applied, measurement) -> None:
        pass

    def update(self, t, measurement):
        return {M_SR: self.value}


def test_in_process_the_controller_activated_last_owns_its_channel_until_the_end():
    """The loop offers updates to the same arbiter as the plant: the newest claim wins and
    the older controller's values are ignored, also after the newer one stopped."""
    case = load_case("two_machine")
    sim = Simulator(case)
    m0 = sim.cmd[0, 2]
    entries = [Entry(_Constant("early", 0.03)), Entry(_Constant("late", 0.05), start=0.01, stop=0.02)]
    r = run_closed_loop(sim, entries, duration=0.03, decimation=1)
    m_sr = r.trajectory.series["m_sr"][:, 0]
    assert m_sr[0] == m0  # the snapshot at k shows the command applied during k-1 -> k
    assert np.all(m_sr[1:11] == 0.03) and np.all(m_sr[11:] == 0.05)
    assert r.activation_jumps == {"early": pytest.approx(abs(0.03 - m0)), "late": pytest.approx(0.02)}


def test_in_process_an_out_of_range_command_stops_the_run_with_the_arbiter_reason():
    sim = Simulator(load_case("two_machine"))
    with pytest.raises(CommandError, match=r"bad: UPFC1.m_sr = 1.5 outside \[0, "):
        run_closed_loop(sim, [Entry(_Constant("bad", 1.5))], duration=0.01)


@pytest.mark.parametrize("start, period, dt", [(0.0, 1e-3, 1e-3), (0.0, 10e-3, 1e-3), (0.65, 1e-3, 1e-3),
                                               (0.0123, 7e-3, 1e-3), (0.65, 4e-3, 0.5e-3)])
def test_a_window_names_every_step_it_runs_at_before_that_step(start, period, dt):
    """The "next step I need" contract: stepping only from each declared step to the
    next (every other step skipped, as a lockstep plant that waits only at the declared
    steps lets a controller skip them), the window runs at exactly the steps of the
    window stepped through every step, and declares each of them."""
    every, declared, runs, n = Window(start, 1.0, period), Window(start, 1.0, period), [], int(round(1.2 / dt))
    expected = [k for k in range(n) if any(every.advance(k, k * dt, dt))]
    k = 0
    while k < n:
        assert declared.would_run(k, k * dt, dt) == (k in expected)
        starts, due = declared.advance(k, k * dt, dt)
        if starts or due:
            runs.append(k)
        nxt = declared.next_step(k, dt)
        assert nxt > k and not any(j in expected for j in range(k + 1, min(nxt, n)))
        k = nxt
    assert runs == expected and len(expected) > 10
    assert declared.next_step(k, dt) == NEVER  # stopped at 1.0 s: never again


def test_lockstep_waits_for_a_source_only_at_the_step_it_declared(arb):
    assert arb.offer("damper", {PHI_SR: 1.5}, 0, 0, next_step=650).accepted  # joins; next runs at step 650
    assert arb.offer("regulator", {M_SR: 0.01}, 0, 0).accepted  # every step (next_step 0: the next)
    assert arb.waiting_for(1) == ["regulator"]
    arb.offer("regulator", {M_SR: 0.01}, 1, 1)
    assert arb.waiting_for(1) == [] and arb.waiting_for(649) == ["regulator"]
    assert arb.waiting_for(650) == ["damper", "regulator"]
    arb.offer("damper", {PHI_SR: 0.5}, 650, 650, next_step=660)
    assert arb.waiting_for(655) == ["regulator"] and "damper" in arb.waiting_for(660)


def test_a_source_is_silent_in_real_time_from_the_step_it_declared(arb):
    arb.offer("damper", {M_SR: 0.02}, 10, 10, next_step=60)  # a 50 ms controller
    arb.enforce_hold(159)  # 100 steps after the step before 60: still held
    assert arb.owners[M_SR] == "damper"
    arb.enforce_hold(160)
    assert M_SR not in arb.owners
    arb.offer("lead_lag", {PHI_SR: 1.5}, 200, 200, next_step=NEVER)  # stopped: silent from its last answer
    arb.enforce_hold(300)
    assert arb.owners[PHI_SR] == "lead_lag"
    arb.enforce_hold(301)
    assert PHI_SR not in arb.owners
