"""Nonlinear studies of the thesis report on the two-machine system (thesis ch. 6A):
regulator steps (Figs. 6.3-6.6), the fault with hybrid vs lead-lag vs none (Figs.
6.7-6.12 and the conclusions), robustness to P1 (Figs. 6.13-6.17), and the controllers
tuned on a fault set (:mod:`upfc_ros.control.fault_set_tuning`).

Every number comes from :func:`upfc_ros.analysis.run_metrics.run_metrics` on in-process
runs (settling to 2 % around the fitted equilibrium, first swing, fitted swing mode).
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from ..analysis.metrics import settling_time, swing_fit
from ..analysis.run_metrics import run_metrics
from ..control.hybrid_modes import hybrid_linearise, rotor_modes
from ..control.fault_set_tuning import (at_operating_point, cost_of, first_swing_injection, history_path, load_spec,
                                        pareto_front, read_history, set_metrics, summarise)
from ..control.loop import run_closed_loop
from ..control.registry import build_entries
from ..grid.linear import analyse
from ..grid.simulator import Simulator
from ..control.presets import load_preset, preset_path
from ..grid.case import load_case
from ..scenario import load_scenario
from .context import Context, Section, finding, settles, sooner, time_axes
from .verdict import Claim

TUNED_PRESET = "nonlinear_two_machine"  # written by upfc-ros tune --spec (config/tuning)
ANGLE = "G1-G2"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _creep_eigenvalue(kd: float, kt: float, ks: float, k: float) -> float:
    """Slowest eigenvalue (1/s) of the backstepping error dynamics ``[x1, z1, z2]``
    linearised (docs/controllers.md): ``[[-Kd, 1, 0], [-1, -KT, -K], [0, K, -KS]]``."""
    a = np.array([[-kd, 1.0, 0.0], [-1.0, -kt, -k], [0.0, k, -ks]])
    return float(max(np.linalg.eigvals(a).real))


def _hybrid(preset: str | None, start: float | None = None):
    """``two_machine_hybrid`` with the damper's ``preset`` (None: the thesis constants of
    the scenario), started at ``start`` (None: as shipped), without its fault."""
    sc = load_scenario("two_machine_hybrid")
    ctrls = tuple(dataclasses.replace(c, **({"preset": preset} if preset else {}),
                                      start=c.start if start is None else start)
                  if c.name == "damper" else c for c in sc.controllers)
    return dataclasses.replace(sc, controllers=ctrls, events=(),
                               name=f"two_machine_hybrid[{preset or 'thesis constants'}, no event]")


@functools.lru_cache(maxsize=None)
def hybrid_modes(preset: str | None = None) -> dict:
    """The closed-loop rotor modes of the hybrid scheme at the pre-fault operating point
    (:func:`upfc_ros.control.hybrid_modes.hybrid_linearise`): ``rotor`` (slowest first),
    ``all`` (every non-zero eigenvalue, 1/s), ``oscillatory`` (rotor modes with a
    frequency)."""
    ms = analyse(hybrid_linearise(_hybrid(preset)))
    rotor = rotor_modes(ms)
    return {"rotor": rotor, "all": [m.eigenvalue for m in ms.modes if m.kind != "zero"],
            "oscillatory": [m for m in rotor if m.freq_hz > 0.0], "modes": ms}


KICK_DEG = 0.5  # deg: the small disturbance of the cross-check, delta_G1 moved at t = 0


def kick_decay(preset: str | None, duration: float, fit_from: float) -> tuple[float, object]:
    """Decay rate (1/s) of delta12 after a small disturbance (delta_G1 + KICK_DEG at
    t = 0, damper from t = 0, no fault): the aperiodic term of
    :func:`~upfc_ros.analysis.metrics.swing_fit` of the record after ``fit_from`` s."""
    sc = _hybrid(preset, start=0.0)
    sim = Simulator(sc.case)
    sim.x[sim.layout.delta.start] += math.radians(KICK_DEG)
    r = run_closed_loop(sim, build_entries(sc), duration=duration, decimation=10)
    tr = r.trajectory
    k = tr.t >= fit_from - 1e-9
    fit = swing_fit(tr.t[k], np.degrees(tr.relative_angle("G1", "G2"))[k])
    return (fit.aperiodic.sigma if fit.aperiodic is not None else math.nan), r


KICK = {None: (4.0, 0.5), TUNED_PRESET: (3.0, 0.0)}
"""(record s, fit from s) of the cross-check run: with the thesis constants the fit starts
once the fast rotor mode (-20.6 1/s) has decayed 3e4-fold. The tuned constants' two rotor
modes (-6.38, -8.07 1/s) are 1.26x apart with residues of opposite sign: the one-term fit
from t = 0 lies between them (-6.66 1/s, 4 % off the slower), and a later window does not
help the pencil (-5.29 from 0.3 s, -5.90 from 0.6 s: the deviation is then below 0.01 deg),
while the log-slope of |delta12 - delta12(3 s)| goes -6.01, -6.33, -6.44 1/s over
0.6-1.0, 1.0-1.5, 1.2-1.8 s (measured 2026-12-20)."""


def _eig(z: complex) -> str:
    return f"{z.real:.3f}" + (f" +/- j{abs(z.imag):.3f}" if abs(z.imag) > 1e-9 else "")


def _rotor_share(lin: dict) -> float:
    sys = lin["modes"].system
    return 100.0 * float(lin["mode"].participation[list(sys.angle_states) + list(sys.speed_states)].sum())


def _linear_study(preset: str | None) -> dict:
    """The hybrid's slowest rotor mode (linearised), its text, and the cross-check decay."""
    h = hybrid_modes(preset)
    mode = h["rotor"][0]
    dur, start = KICK[preset]
    kick, _ = kick_decay(preset, dur, start)
    text = ("rotor modes " + ", ".join(f"{_eig(m.eigenvalue)} 1/s" for m in h["rotor"])
            + ("" if h["oscillatory"] else ": all real, 0 Hz, no oscillatory electromechanical mode"))
    return {**h, "mode": mode, "kick": kick, "text": text}


def regulator_steps(ctx: Context) -> Section:
    """Figs. 6.3-6.6: V3 reference 1.018 -> 1.0 pu and Vdc reference +12.5 % at 0.5 s."""
    dur = 1.5 if ctx.quick else 3.0
    v_run = ctx.run(load_scenario("two_machine_vref_step"), duration=dur, name=f"vref_step_{dur:g}s")
    d_run = ctx.run(load_scenario("two_machine_vdc_step"), duration=dur, name=f"vdc_step_{dur:g}s")
    tv, v = v_run.trajectory.t, v_run.trajectory.bus_voltage[:, 0]
    td, vdc = d_run.trajectory.t, d_run.trajectory.vdc[:, 0]
    ts_v = settling_time(tv, v, 0.5, 0.02, final=1.0)
    ts_d = settling_time(td, vdc, 0.5, 0.02, final=11.25)
    over_v = 100.0 * max(0.0, 1.0 - v[tv >= 0.5].min()) / 0.018
    over_d = 100.0 * max(0.0, vdc.max() - 11.25) / 1.25
    plt = _plt()
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for col, (run, y, lab) in enumerate(((v_run, v, "V3 (pu), reference 1.018 -> 1.0 pu"),
                                         (d_run, vdc, "Vdc (pu), reference 10 -> 11.25 pu"))):
        tr = run.trajectory
        ax[0, col].plot(tr.t, y)
        ax[0, col].set_title(lab, fontsize=10)
        ax[1, col].plot(tr.t, np.degrees(tr.relative_angle("G1", "G2")))
        ax[1, col].set_title("delta12 (deg)", fontsize=10)
        ax[1, col].set_xlabel("time (s)")
        for a in ax[:, col]:
            a.axvline(0.5, color="grey", ls=":")
            a.grid(alpha=0.3)
    path = ctx.save(fig, "figs_6_3_6_6_regulator_steps",
                    "Thesis Figs. 6.3-6.6: AC/DC regulator (preset default) reference steps")
    f = [
        finding(Claim("Fig. 6.3", "V3 follows its reference step 1.018 -> 1.0 pu ('satisfactory'; no number "
                                  "printed): settles to 2 % of the step within the run", "yes"),
                math.isfinite(ts_v), f"settles in {ts_v * 1e3:.0f} ms, overshoot {over_v:.2f} % of the step",
                f"V3 is still outside the 2 % band at {dur:g} s"),
        finding(Claim("Fig. 6.5", "Vdc follows its reference step 1.0 -> 1.125 pu of Vdc0 ('satisfactory'): "
                                  "settles to 2 % of the step within the run", "yes"),
                math.isfinite(ts_d), f"settles in {ts_d * 1e3:.0f} ms, overshoot {over_d:.1f} % of the step",
                f"Vdc is still outside the 2 % band at {dur:g} s"),
    ]
    setup = (f"Scenarios `two_machine_vref_step` and `two_machine_vdc_step` ({dur:g} s, 1 ms records): the "
             "regulator preset `default` (the thesis's C_P, C_I diverge on this model's scaling, "
             "docs/controllers.md). delta12 moves by "
             f"{np.ptp(np.degrees(v_run.trajectory.relative_angle('G1', 'G2'))):.3f} deg (V step) and "
             f"{np.ptp(np.degrees(d_run.trajectory.relative_angle('G1', 'G2'))):.3f} deg (Vdc step).")
    return Section("ch6a_steps", "Chapter 6A: AC and DC voltage reference steps (Figs. 6.3-6.6)", setup, path,
                   tuple(f))


def dur_s(ctx: Context) -> float:
    """Record length (s) of the fault comparison."""
    return 4.0 if ctx.quick else 10.0


def _fault_runs(ctx: Context) -> dict[str, tuple[str, object]]:
    """The thesis fault (L1 at 95 % toward B4, 0.5 s, opened at 0.65 s) under each scheme."""
    dur = dur_s(ctx)
    ll = load_scenario("two_machine_leadlag")
    hy = load_scenario("two_machine_hybrid")
    reg_only = tuple(c for c in ll.controllers if c.type == "ac_dc_regulator")

    def with_preset(sc, preset, start=None):
        return tuple(dataclasses.replace(c, preset=preset, start=c.start if start is None else start)
                     if c.name == "damper" else c for c in sc.controllers)

    schemes = {
        "regulator only": (ll, reg_only),
        "lead-lag hand_tuned_two_machine": (ll, with_preset(ll, "hand_tuned_two_machine")),
        "hybrid, thesis constants": (hy, hy.controllers),
    }
    if preset_path("lead_lag_damper", TUNED_PRESET).exists():
        schemes[f"lead-lag {TUNED_PRESET}"] = (ll, with_preset(ll, TUNED_PRESET))
    if preset_path("backstepping_damper", TUNED_PRESET).exists():
        schemes[f"hybrid, {TUNED_PRESET}, from clearing"] = (hy, with_preset(hy, TUNED_PRESET))
    if preset_path("backstepping_damper", f"{TUNED_PRESET}_t0").exists():
        schemes[f"hybrid, {TUNED_PRESET}_t0, from t = 0"] = (hy, with_preset(hy, f"{TUNED_PRESET}_t0", 0.0))
    out = {}
    for label, (sc, ctrls) in schemes.items():
        name = f"fault[{label}, {dur:g}s]"
        out[label] = (name, ctx.run(sc, controllers=ctrls, duration=dur, name=name))
    return out


def _angle(run) -> dict:
    return run_metrics(run.trajectory)["angles"][ANGLE]


def _settle_text(a: dict) -> str:
    if a["settled"]:
        return f"{a['settling_time_s']:.2f} s"
    return "not settled" + (f" (equilibrium {a['equilibrium_deg']:.2f} deg)" if a["equilibrium_deg"] is not None else "")


def _during_fault(runs: dict, hybrid: str, lead: str) -> str:
    """The first swing made before a from-clearing damper starts: delta12's move (deg)
    from its pre-fault value at the clearing instant, in the hybrid and the lead-lag runs."""
    clear = float(next(e.time for e in load_scenario("two_machine_hybrid").events if e.kind == "clear"))
    moved = {}
    for k in (hybrid, lead):
        tr = runs[k][1].trajectory
        d = np.degrees(tr.relative_angle("G1", "G2"))
        moved[k] = float(np.interp(clear, tr.t, d) - d[0])
    fs = {k: _angle(runs[k][1])["first_swing_deg"] for k in moved}
    return (f"the damper starts at clearing ({clear:g} s; its model has no fault), by which time delta12 has moved "
            f"{moved[hybrid]:+.2f} deg of its {fs[hybrid]:+.2f}-deg first swing, against {moved[lead]:+.2f} of "
            f"{fs[lead]:+.2f} deg under the lead-lag, which acts during the fault")


def fault_comparison(ctx: Context) -> Section:
    """Figs. 6.7-6.12 and the conclusions' settling times (3.67 s -> 2.59 s) and damping
    (0.142 -> 0.211, eigenvalue -1.58 +/- j7.32)."""
    runs = _fault_runs(ctx)
    m = {label: _angle(r) for label, (_, r) in runs.items()}
    settle = {k: (a["settling_time_s"] if a["settled"] else math.inf) for k, a in m.items()}
    swing = {k: abs(a["first_swing_deg"]) for k, a in m.items()}
    lead = [k for k in m if k.startswith("lead-lag")]
    best_ll = min(lead, key=lambda k: settle[k])
    hyb = "hybrid, thesis constants"
    bs = load_preset("backstepping_damper", "default")
    case = load_case("two_machine")
    k_gain = case.omega0 / (2.0 * case.generators[0].H)
    lam = _creep_eigenvalue(bs["Kd"], bs["KT"], bs["KS"], k_gain)
    creep = (f"the thesis constants Kd = {bs['Kd']:g}, KT = {bs['KT']:g}, KS = {bs['KS']:g} leave the error "
             f"dynamics an eigenvalue at {lam:.3f} 1/s (time constant {-1 / lam:.1f} s): delta12 creeps back "
             f"to the pre-fault anchor")
    lin = {p: _linear_study(p) for p in (None, TUNED_PRESET)
           if p is None or preset_path("backstepping_damper", p).exists()}

    f = [
        finding(Claim("Conclusions", "conventional (lead-lag) control settles in", "3.67", "s", "lower"),
                settle[best_ll], f"{_settle_text(m[best_ll])} ({best_ll})",
                f"the best lead-lag here settles in {_settle_text(m[best_ll])}"),
        finding(Claim("Conclusions", "the hybrid scheme (thesis constants) settles in", "2.59", "s", "lower"),
                settle[hyb], _settle_text(m[hyb]), creep),
        finding(Claim("Sec. 6.3A", "hybrid damping ratio of the electromechanical mode (eigenvalue -1.58 +/- j7.32)",
                      "0.211", "", "higher"),
                # A real mode has zeta = 1 by definition; judged against 0.211 that would read as
                # "beaten", though -0.163 1/s decays ten times slower than -1.58: no ratio is compared.
                lin[None]["oscillatory"][0].zeta if lin[None]["oscillatory"] else math.nan,
                f"{lin[None]['mode'].zeta:.3f} ({lin[None]['text']})",
                f"no rotor mode of the linearised closed loop is oscillatory, so no damping ratio compares; its "
                f"slowest rotor mode decays at {lin[None]['mode'].eigenvalue.real:.3f} 1/s against the thesis's "
                f"-1.58 1/s"),
        finding(Claim("Sec. 6.3A", "hybrid (thesis constants): decay rate of the electromechanical mode (real part of "
                                   "-1.58 +/- j7.32)", "-1.58", "1/s", "lower"),
                lin[None]["mode"].eigenvalue.real, f"{lin[None]['mode'].eigenvalue.real:.3f} 1/s",
                f"the thesis constants Kd = {bs['Kd']:g}, KT = {bs['KT']:g}, KS = {bs['KS']:g} turn the swing into "
                f"the error dynamics' real modes: the slowest rotor mode is {lin[None]['mode'].eigenvalue.real:.3f} "
                f"1/s ({_rotor_share(lin[None]):.0f} % of its participation in the rotor angles and speeds), the "
                f"-0.163 1/s error mode of the [x1, z1, z2] dynamics ({lam:.3f} 1/s from that 3 x 3 matrix); a "
                f"{KICK_DEG:g}-deg disturbance decays at {lin[None]['kick']:.4f} 1/s in the nonlinear run"),
        finding(Claim("Sec. 6.3A", "the hybrid (thesis constants) settles faster and swings less than lead-lag",
                      "yes"),
                settle[hyb] < settle[best_ll] and swing[hyb] < swing[best_ll],
                f"settling {_settle_text(m[hyb])} vs {_settle_text(m[best_ll])}, |first swing| "
                f"{swing[hyb]:.2f} vs {swing[best_ll]:.2f} deg",
                f"{creep}; {_during_fault(runs, hyb, best_ll)}"),
    ]
    ga = ctx.run(load_scenario("ch3_leadlag_printed"), duration=dur_s(ctx), name=f"ch3_leadlag_printed_{dur_s(ctx):g}s")
    ga_bad = [e for e in ga.trajectory.events if e["kind"] in ("diverged", "out_of_step")]
    f.append(finding(Claim("Figs. 3.4-3.9", "the GA lead-lag (printed parameters, from clearing) damps the fault", "yes"),
                     not ga.diverged and not ga_bad,
                     f"{ga_bad[0]['kind'] if ga_bad else 'stable'}"
                     + (f" at {ga_bad[0]['time']:.3f} s" if ga_bad else "")
                     + f"; peak m_SR {ga.trajectory.m_sr[:, 0].max():.3f}",
                     f"m_SR reaches {ga.trajectory.m_sr[:, 0].max():.3f} and the run "
                     + (f"{ga_bad[0]['kind'].replace('_', ' ')} at {ga_bad[0]['time']:.3f} s" if ga_bad else "fails")
                     + " (scenario ch3_leadlag_printed): positive K along phi_SR0 is anti-damping here"))
    tuned_hy = [k for k in m if k.startswith(f"hybrid, {TUNED_PRESET}")]
    if TUNED_PRESET in lin:
        lt = lin[TUNED_PRESET]
        f.append(finding(Claim("Sec. 6.3A", f"hybrid ({TUNED_PRESET}): decay rate of the electromechanical mode (real "
                                            "part of -1.58 +/- j7.32)", "-1.58", "1/s", "lower"),
                         lt["mode"].eigenvalue.real, f"{lt['mode'].eigenvalue.real:.3f} 1/s ({lt['text']})",
                         "the tuned constants' slowest rotor mode decays more slowly"))
    if tuned_hy:
        tuned = min(tuned_hy, key=lambda k: settle[k])
        f.append(finding(Claim("Conclusions", f"the hybrid scheme ({tuned.split(', ', 1)[1]}) settles in", "2.59",
                               "s", "lower"),
                         settle[tuned], _settle_text(m[tuned]),
                         settles(settle[tuned])))
        f.append(finding(Claim("Sec. 6.3A", f"the hybrid ({tuned.split(', ', 1)[1]}) settles faster and swings "
                                            "less than lead-lag", "yes"),
                         settle[tuned] < settle[best_ll] and swing[tuned] < swing[best_ll],
                         f"settling {_settle_text(m[tuned])} vs {_settle_text(m[best_ll])}, |first swing| "
                         f"{swing[tuned]:.2f} vs {swing[best_ll]:.2f} deg",
                         f"settling {_settle_text(m[tuned])} vs {_settle_text(m[best_ll])}"
                         + (f"; {_during_fault(runs, tuned, best_ll)}" if "from clearing" in tuned else "")))
    rows = ["| scheme | settling to 2 % (s after clearing) | first swing (deg) | swing mode | peak m_SR |",
            "|---|---|---|---|---|"]
    for label, (_, r) in runs.items():
        a = m[label]
        mode = ("none above threshold" if a["mode_freq_hz"] is None else
                f"{a['mode_freq_hz']:.3f} Hz, zeta {a['damping_ratio']:.3f}")
        rows.append(f"| {label} | {_settle_text(a)} | {a['first_swing_deg']:+.2f} | {mode} | "
                    f"{r.trajectory.m_sr[:, 0].max():.3f} |")
    path = ctx.plot({label: r for label, (_, r) in runs.items()}, "figs_6_7_6_12_fault",
                    "Thesis Figs. 6.7-6.12: fault on L1 near B4, L1 opened")
    dur = next(iter(runs.values()))[1].trajectory.t[-1]
    setup = (f"The thesis fault on `two_machine` (three-phase on L1 at 95 % toward B4 at 0.5 s, cleared at "
             f"0.65 s by opening L1; {dur:g} s). Regulator `default` from t = 0 in every run; lead-lags from "
             "t = 0; the backstepping damper from clearing, the estimator from t = 0 (hybrid). Metrics on "
             f"delta12 ({ANGLE}, deg). Small signal: the hybrid's closed-loop field (regulator + backstepping on "
             "m_SR, estimator held) linearised by central differences at the pre-fault operating point "
             "(upfc_ros/control/hybrid_modes.py); every non-zero eigenvalue (1/s): "
             + "; ".join(f"{p or 'thesis constants'}: " + ", ".join(_eig(z) for z in v["all"]) for p, v in lin.items())
             + f". Cross-check: delta_G1 moved by {KICK_DEG:g} deg at t = 0 with the damper on, delta12's aperiodic "
             "term fitted (swing_fit): " + "; ".join(f"{p or 'thesis constants'} {v['kick']:.4f} 1/s against "
                                                    f"{v['mode'].eigenvalue.real:.4f} 1/s" for p, v in lin.items()) + ".")
    return Section("ch6a_fault", "Chapter 6A: fault, hybrid vs lead-lag vs none (Figs. 6.7-6.12)", setup, path,
                   tuple(f), "\n".join(rows))


def p1_robustness(ctx: Context) -> Section:
    """Figs. 6.13-6.17: the hybrid scheme, unchanged, at P1 from 0.2 to 1.2 pu."""
    p_values = (0.2, 1.2) if ctx.quick else (0.2, 0.5, 0.8, 1.0, 1.2)
    dur = 4.0 if ctx.quick else 8.0
    sc = load_scenario("two_machine_hybrid")
    plt = _plt()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    rows = ["| P1 (pu) | delta12_0 (deg) | first swing (deg) | w1 - w2 settles to 2 % (s) | lost |",
            "|---|---|---|---|---|"]
    lost = []
    for p in p_values:
        r = ctx.run(sc, case=at_operating_point(sc.case, "G1", p), duration=dur, name=f"hybrid_p1_{p:g}_{dur:g}s")
        tr = r.trajectory
        gone = r.diverged or any(e["kind"] in ("diverged", "out_of_step") for e in tr.events)
        lost.append(gone)
        d = np.degrees(tr.relative_angle("G1", "G2"))
        w12 = (tr.omega[:, 0] - tr.omega[:, 1]) * sc.case.f0_hz
        a = run_metrics(tr)["angles"][ANGLE]
        ax[0].plot(tr.t, w12, label=f"P1 = {p:g} pu")
        ax[1].plot(tr.t, d - d[0], label=f"P1 = {p:g} pu")
        rows.append(f"| {p:g} | {d[0]:.2f} | {a['first_swing_deg']:+.2f} | "
                    f"{settling_time(tr.t, w12, 0.65, 0.02, final=0.0):.2f} | {'yes' if gone else 'no'} |")
    ax[0].set_title("speed difference w1 - w2 (Hz)", fontsize=10)
    ax[1].set_title("delta12 - delta12_0 (deg)", fontsize=10)
    time_axes(ax)
    path = ctx.save(fig, "figs_6_13_6_17_p1", "Thesis Figs. 6.13-6.17: hybrid scheme (thesis constants) at several P1")
    f = [finding(Claim("Figs. 6.13-6.17", "the hybrid scheme, unchanged, stays stable for P1 from 0.2 to 1.2 pu",
                       "yes"), not any(lost), f"{sum(lost)} of {len(p_values)} runs lost synchronism or diverged",
                 "runs were lost at P1 = " + ", ".join(f"{p:g}" for p, g in zip(p_values, lost) if g))]
    setup = (f"`two_machine_hybrid` with G1's scheduled power set to P1 (the power flow and initial values "
             f"follow), {dur:g} s per run.")
    return Section("ch6a_p1", "Chapter 6A: robustness to the operating point P1 (Figs. 6.13-6.17)", setup, path,
                   tuple(f), "\n".join(rows))


def _candidates(quick: bool) -> list[tuple[str, object, dict | None]]:
    """(label, spec, params) of every controller compared on the fault set: the starting
    points and, where ``upfc-ros tune --spec`` has written them, the tuned presets."""
    out = []
    for name, base in (("backstepping_two_machine", "hybrid, thesis constants, from clearing"),
                       ("backstepping_two_machine_t0", "hybrid, thesis constants, from t = 0"),
                       ("lead_lag_two_machine", "lead-lag hand_tuned_two_machine")):
        spec = load_spec(name)
        if quick:  # one fault, two operating points, 4 s runs
            spec = dataclasses.replace(spec, faults=spec.faults[:1], p_values=(0.5, 1.2), duration=4.0)
        out.append((base, spec, None))
        if preset_path(spec.controller_type, spec.preset).exists():
            when = "" if spec.controller_type == "lead_lag_damper" else (
                ", from clearing" if spec.starts.get(spec.controller) == "clearing" else ", from t = 0")
            kind = "lead-lag" if spec.controller_type == "lead_lag_damper" else "hybrid"
            out.append((f"{kind} {spec.preset}{when}", spec, load_preset(spec.controller_type, spec.preset)))
    return out


def _histories(cands) -> dict[str, list[dict[str, float]]]:
    """label -> every candidate evaluated while tuning that label's preset (its history CSV,
    over the spec's full set), for the tuned presets that have one."""
    out = {}
    for label, spec, params in cands:
        if params is not None:
            path = history_path(preset_path(spec.controller_type, spec.preset))
            if path.exists():
                out[label] = read_history(path)
    return out


def _pareto_text(hist: dict[str, list[dict[str, float]]], best_hy: str, best_ll: str) -> dict[str, str]:
    """The measured trade-off behind the first-swing and |m_SR| verdicts, from the tuning
    histories of the best hybrid and the best lead-lag (or of the tuned preset of each
    kind where the best has none; empty without both)."""
    if best_hy not in hist or best_ll not in hist:
        return {}
    hy = [h for h in hist[best_hy] if not h["lost"]]
    ll = min((h for h in hist[best_ll] if not h["lost"]), key=lambda h: h["cost"])
    x, y, z = ll["mean_first_swing_deg"], ll["mean_settling_s"], ll["mean_peak_m_sr"]
    n = len(hist[best_hy])
    swing = [h for h in hy if h["mean_first_swing_deg"] < x]
    low = min(hy, key=lambda h: h["mean_first_swing_deg"])
    fast = [h for h in hy if h["mean_settling_s"] < y]
    cheap = [h for h in hy if h["mean_peak_m_sr"] < z]
    both = [h for h in fast if h["mean_peak_m_sr"] < z]
    front = pareto_front(hist[best_hy])
    out = {"first_swing_deg": (f"of {n} hybrid candidates evaluated while tuning ({len(hy)} without a lost run, "
                               f"full set), {len(swing)} swing less than the best lead-lag candidate's {x:.2f} deg; the "
                               f"lowest is {low['mean_first_swing_deg']:.2f} deg (settling "
                               f"{low['mean_settling_s']:.2f} s, |m_SR| {low['mean_peak_m_sr']:.3f})")}
    if fast:
        lean = min(fast, key=lambda h: h["mean_peak_m_sr"])
        out["peak_m_sr"] = (f"of the {len(fast)} of {n} hybrid candidates that settle sooner than that lead-lag candidate's "
                            f"{y:.2f} s, the one with the least series injection needs mean peak |m_SR| "
                            f"{lean['mean_peak_m_sr']:.3f} against its {z:.3f}; {len(cheap)} hybrid "
                            f"candidates need less than {z:.3f}, {len(both)} of them also settle sooner; "
                            f"{len(front)} are on the Pareto front")
    return out


def _injection_text(ctx: Context, cands, best_hy: str, best_ll: str, spec0) -> str:
    """The first-swing mechanism measured on one member (first fault, P1 = 1 pu or the
    set's largest): extra power drawn from G1 per unit |m_SR|, damper on against off."""
    fault = spec0.faults[0]
    p = 1.0 if 1.0 in spec0.p_values else spec0.p_values[-1]
    got = {}
    for label, spec, params in cands:
        if label in (best_hy, best_ll):
            got[label] = first_swing_injection(spec, params, fault, p)
    h, l = got[best_hy], got[best_ll]
    return (f"measured on F1 at P1 = {p:g} pu, fault to first-swing peak: the hybrid's G1 power against the swing "
            f"exceeds that without its damper by {h['impulse_pu_s']:.4f} pu s for {h['effort_s']:.4f} s of |m_SR| "
            f"({h['pu_per_m_sr']:.2f} pu per unit m_SR, {100 * h['effort_share']:.0f} % of its whole-run effort; "
            f"swing {h['first_swing_deg']:.2f} deg against {h['first_swing_off_deg']:.2f} without), the lead-lag "
            f"{l['impulse_pu_s']:.4f} pu s with {l['effort_s']:.4f} s ({l['pu_per_m_sr']:.2f} pu per unit, "
            f"{100 * l['effort_share']:.0f} %; swing {l['first_swing_deg']:.2f} against "
            f"{l['first_swing_off_deg']:.2f} deg); the hybrid's peak |m_SR| {h['peak_m_sr']:.3f} comes "
            f"{1e3 * h['peak_m_sr_after_clearing_s']:.0f} ms after clearing, the lead-lag's {l['peak_m_sr']:.3f} "
            f"{1e3 * l['peak_m_sr_after_clearing_s']:.0f} ms")


def fault_set(ctx: Context) -> Section:
    """The backstepping constants and the lead-lag tuned on the nonlinear response of a
    fault set (config/tuning): does the best hybrid beat the best lead-lag on settling,
    first swing and peak |m_SR| over the whole set?"""
    cands = _candidates(ctx.quick)
    spec0 = cands[0][1]
    sets = {label: set_metrics(spec, params) for label, spec, params in cands}
    s = {k: summarise(v) for k, v in sets.items()}
    cost = {k: cost_of(spec0, v) for k, v in sets.items()}
    best_ll = min((k for k in sets if k.startswith("lead-lag")), key=lambda k: cost[k])
    best_hy = min((k for k in sets if k.startswith("hybrid")), key=lambda k: cost[k])
    n = len(spec0.members)
    fault_no = {fa.name: i + 1 for i, fa in enumerate(spec0.faults)}
    clearing = ", ".join(f"{(f.clearing - f.events[0].time) * 1e3:.0f} ms" for f in spec0.faults)
    hy, ll = s[best_hy], s[best_ll]
    t0 = min((k for k in sets if k.startswith("hybrid") and "from t = 0" in k), key=lambda k: cost[k], default=None)
    hist = _histories(cands)
    pareto = _pareto_text(hist, *(k if k in hist else next((h for h in hist if h.startswith(kind)), k)
                                  for k, kind in ((best_hy, "hybrid"), (best_ll, "lead-lag"))))
    inject = _injection_text(ctx, cands, best_hy, best_ll, spec0)
    why = {
        "settling_s": (f"the best hybrid ({best_hy}) settles in {hy['mean_settling_s']:.2f} s on average against "
                       f"{ll['mean_settling_s']:.2f} s (worst {hy['max_settling_s']:.2f} vs {ll['max_settling_s']:.2f} s)"),
        "first_swing_deg": (f"mean |first swing| {hy['mean_first_swing_deg']:.2f} vs {ll['mean_first_swing_deg']:.2f} deg"
                            + ("; this hybrid's damper starts at clearing (its model has no fault; faults of "
                               f"{clearing}) while the lead-lag acts during the fault" if "from clearing" in best_hy
                               else "")
                            + (f"; acting during the fault ({t0}) the damper swings {s[t0]['mean_first_swing_deg']:.2f} "
                               f"deg but loses {s[t0]['lost']:.0f} of {n} runs" if t0 else "")
                            + (f"; {pareto['first_swing_deg']}" if "first_swing_deg" in pareto else "")),
        "peak_m_sr": (f"mean peak |m_SR| {hy['mean_peak_m_sr']:.3f} vs {ll['mean_peak_m_sr']:.3f} (worst "
                      f"{hy['max_peak_m_sr']:.3f} vs {ll['max_peak_m_sr']:.3f})"
                      + (f"; {pareto['peak_m_sr']}" if "peak_m_sr" in pareto else "") + f"; {inject}"),
    }
    texts = {"settling_s": "settles faster (mean settling time)", "first_swing_deg": "swings less (mean |first swing|)",
             "peak_m_sr": "needs less series injection (mean peak |m_SR|)"}
    units = {"settling_s": " s", "first_swing_deg": " deg", "peak_m_sr": ""}
    over = f"over {len(spec0.faults)} faults x {len(spec0.p_values)} operating points ({n} runs)"
    f = [finding(Claim("Ch. 6 / issue 15", f"{over}, the best hybrid {texts[k]} than the best lead-lag", "yes"),
                 hy[f"mean_{k}"] < ll[f"mean_{k}"] and hy["lost"] == 0,
                 f"{hy[f'mean_{k}']:.3f}{units[k]} vs {ll[f'mean_{k}']:.3f}{units[k]}", why[k])
         for k in ("settling_s", "first_swing_deg", "peak_m_sr")]
    rows = ["| controller | cost | settling mean / worst (s) | first swing mean / worst (deg) | "
            "peak m_SR mean / worst | lost |", "|---|---|---|---|---|---|"]
    for k in sets:
        v = s[k]
        rows.append(f"| {k} | {cost[k]:.3f} | {v['mean_settling_s']:.2f} / {v['max_settling_s']:.2f} | "
                    f"{v['mean_first_swing_deg']:.2f} / {v['max_first_swing_deg']:.2f} | "
                    f"{v['mean_peak_m_sr']:.3f} / {v['max_peak_m_sr']:.3f} | {v['lost']:.0f} |")
    plt = _plt()
    fig, ax = plt.subplots(1, 4, figsize=(18, 4.8))
    labels = [f"F{fault_no[fa.name]}\n{p:g}" for fa, p in spec0.members]
    x = np.arange(len(labels))
    w = 0.8 / len(sets)
    for j, (k, rows_k) in enumerate(sets.items()):
        for a, metric in zip(ax, ("settling_s", "first_swing_deg", "peak_m_sr")):
            a.bar(x + j * w, [r[metric] for r in rows_k], w, label=k)
    for a, t in zip(ax[:3], ("settling to 2 % (s after the last event)", "|first swing| (deg)", "peak |m_SR|")):
        a.set_title(t, fontsize=10)
        a.set_xticks(x + 0.4 - w / 2, labels, fontsize=7)
        a.set_xlabel("fault and P1 (pu)", fontsize=8)
        a.grid(alpha=0.3, axis="y")
    ax[1].legend(fontsize=7)
    for k, marker in zip(hist, "o^sv"):  # the trade-off of every candidate evaluated while tuning (full set)
        ok = [h for h in hist[k] if not h["lost"]]
        front = pareto_front(ok)
        sc = ax[3].scatter([h["mean_peak_m_sr"] for h in ok], [h["mean_settling_s"] for h in ok],
                           c=[h["mean_first_swing_deg"] for h in ok], cmap="viridis", marker=marker, s=28,
                           vmin=10, vmax=20, label=f"{k} ({len(ok)} candidates)")
        ax[3].scatter([h["mean_peak_m_sr"] for h in front], [h["mean_settling_s"] for h in front],
                      facecolors="none", edgecolors="red", marker=marker, s=70)
    if hist:
        fig.colorbar(sc, ax=ax[3], label="mean |first swing| (deg)")
        ax[3].set_title("tuning candidates (red: Pareto front)", fontsize=10)
        ax[3].set_xlabel("mean peak |m_SR|", fontsize=8)
        ax[3].set_ylabel("mean settling (s)", fontsize=8)
        ax[3].legend(fontsize=6)
        ax[3].grid(alpha=0.3)
    else:
        ax[3].axis("off")
    path = ctx.save(fig, "fault_set_tuning",
                    "Fault set: " + "; ".join(f"F{i + 1} {fa.name}" for i, fa in enumerate(spec0.faults)))
    tuned = "; ".join(f"{label}: " + ", ".join(f"{k} = {params[k]:.4g}" for k in spec.ranges)
                      for label, spec, params in cands if params is not None)
    lost = "; ".join(f"{k} loses " + " and ".join(f"F{fault_no[fa.name]} at P1 = {p:g} pu"
                                                  for (fa, p), r in zip(spec0.members, v) if r["lost"])
                     for k, v in sets.items() if any(r["lost"] for r in v))
    setup = (f"Specs in `config/tuning/` (`backstepping_two_machine`, `backstepping_two_machine_t0`, "
             f"`lead_lag_two_machine`): " + "; ".join(f"F{i + 1} {fa.name}" for i, fa in enumerate(spec0.faults))
             + "; G1 at P1 = "
             f"{', '.join(f'{p:g}' for p in spec0.p_values)} pu; {spec0.duration:g} s runs. Cost = settling (s) + "
             "|first swing|/10 deg + peak |m_SR|/0.1, set means, plus 1000 per lost run. Tuned: "
             f"{tuned or 'no tuned preset written yet (upfc-ros tune --spec)'}. Best of each kind by cost: "
             f"{best_hy}; {best_ll}." + (f" Runs lost (out of step or diverged): {lost}." if lost else "")
             + (" Last panel: every candidate evaluated while tuning ("
                + ", ".join(f"{k}: {len(v)}" for k, v in hist.items())
                + "; the history CSVs beside the presets, full set), mean settling against mean peak |m_SR|, "
                "coloured by mean |first swing|; red rings: the Pareto front." if hist else ""))
    return Section("fault_set", "Beyond the thesis: controllers tuned on the nonlinear response of a fault set",
                   setup, path, tuple(f), "\n".join(rows))


def _load_sum(case) -> float:
    return round(sum(ld.p for ld in case.loads), 6)


def _creep_cause(t: np.ndarray, d: np.ndarray, t0: float, a: dict, dur: float) -> str:
    """Why ``d`` (deg) has not settled: the fitted aperiodic rate, the distance left at the
    end of the record against the 2 % band, and the time the creep still needs."""
    eq = a["equilibrium_deg"] if a["equilibrium_deg"] is not None else a["initial_deg"]
    after = t >= t0 - 1e-12
    band = 0.02 * float(np.max(np.abs(d[after] - eq)))
    left = abs(float(d[-1]) - eq)
    sig = a["aperiodic_sigma_per_s"]
    more = f", which the creep needs about {math.log(left / band) / abs(sig):.1f} s more to reach" if sig and left > band else ""
    return (f"delta12 returns to {eq:.2f} deg along a real mode decaying at {sig:.3f} 1/s (fitted after clearing): "
            f"at {dur:g} s it is still {left:.2f} deg away, outside the 2 % band of {band:.2f} deg{more}")


def ch5_backstepping(ctx: Context) -> Section:
    """Thesis sec. 5.4 (Figs. 5.2-5.5): a 4-cycle fault close to bus 4 at 0.5 s, removed
    without a topology change; the backstepping damper (no estimator) from clearing
    against the lead-lag."""
    dur = 3.0 if ctx.quick else 6.0
    runs = {label: ctx.run(load_scenario(name), duration=dur, name=f"{name}_{dur:g}s")
            for label, name in (("backstepping, thesis constants", "ch5_backstepping_4cycle"),
                                ("lead-lag hand_tuned_two_machine", "ch5_leadlag_4cycle"))}
    m = {k: _angle(r) for k, r in runs.items()}
    bsm, llm = m["backstepping, thesis constants"], m["lead-lag hand_tuned_two_machine"]
    st = {k: (a["settling_time_s"] if a["settled"] else math.inf) for k, a in m.items()}
    sc = load_scenario("ch5_backstepping_4cycle")
    clear = float(next(e.time for e in sc.events if e.kind == "clear"))
    tr = runs["backstepping, thesis constants"].trajectory
    t, d = tr.t, np.degrees(tr.relative_angle("G1", "G2"))
    at_clear = float(np.interp(clear, t, d)) - bsm["initial_deg"]
    g1 = next(g for g in sc.case.generators if g.name == "G1")
    creep = _creep_cause(t, d, clear, bsm, dur)
    lam = hybrid_modes(None)["rotor"][0].eigenvalue.real
    ll_mode = (f"oscillating at {llm['mode_freq_hz']:.2f} Hz (zeta {llm['damping_ratio']:.2f})"
               if llm["mode_freq_hz"] is not None else "aperiodically")
    f = [
        finding(Claim("Fig. 5.2", "initial load angle delta12", "14.6", "deg"), bsm["initial_deg"],
                f"{bsm['initial_deg']:.2f} deg",
                f"Table 3.2's operating point (G1 scheduled at {g1.p:g} pu, the loads {_load_sum(sc.case):g} pu read "
                f"as powers, docs/model.md) has the slack G2 generate {tr.pe[0, 1]:.3f} pu against G1's "
                f"{tr.pe[0, 0]:.3f} pu, which puts G1 behind G2: delta12 = {bsm['initial_deg']:.2f} deg"),
        finding(Claim("Fig. 5.2", "swing of delta12 with backstepping (19.8 - 14.6 deg)", "5.2", "deg", "lower"),
                abs(bsm["first_swing_deg"]), f"{abs(bsm['first_swing_deg']):.2f} deg",
                f"delta12 has already moved {at_clear:+.2f} deg when the fault clears at {clear:g} s, where the "
                f"damper (model without the fault) starts; its first extremum, {bsm['first_swing_deg']:+.2f} deg at "
                f"{bsm['first_swing_time_s']:.3f} s, is {abs(bsm['first_swing_deg']) - abs(at_clear):.2f} deg beyond "
                f"that"),
        finding(Claim("Sec. 5.4", "backstepping: stabilised within", "2", "s", "lower"),
                st["backstepping, thesis constants"], _settle_text(bsm), f"{creep} (closed-loop eigenvalue {lam:.3f} 1/s)"),
        finding(Claim("Sec. 5.4", "lead-lag: stabilised within", "4", "s", "lower"),
                st["lead-lag hand_tuned_two_machine"], _settle_text(llm), settles(st["lead-lag hand_tuned_two_machine"])),
        sooner(Claim("Sec. 5.4", "backstepping settles sooner than the lead-lag", "yes"),
               ("backstepping", st["backstepping, thesis constants"], _settle_text(bsm)),
               ("lead-lag", st["lead-lag hand_tuned_two_machine"], _settle_text(llm)),
               f"backstepping: {creep}; the lead-lag returns {ll_mode} to "
               f"{llm['equilibrium_deg']:.2f} deg"),
    ]
    path = ctx.plot(runs, "figs_5_2_5_5_backstepping", "Thesis Figs. 5.2-5.5: 4-cycle fault at B4, no topology change")
    setup = (f"Scenarios `ch5_backstepping_4cycle` and `ch5_leadlag_4cycle` ({dur:g} s): `two_machine`, three-phase "
             "fault at B4 at 0.5 s removed after 4 cycles (0.0667 s) without opening a line; backstepping damper "
             "(thesis constants, no estimator) from clearing with the AC/DC regulator; lead-lag "
             "`hand_tuned_two_machine` from t = 0.")
    return Section("ch5", "Chapter 5: backstepping on the two-machine system (Figs. 5.2-5.5)", setup, path, tuple(f))
