"""Studies of the thesis report on the two-machine system at other operating points and
disturbances: Table 3.3 (states, eigenvalues, participation, eqs. 3.26-3.27), Figs.
3.9-3.14 (the lead-lag at P1 = 1.0, 0.8, 0.2 pu with Q1 = +/-0.3 pu), Figs. 6.18-6.23
(the hybrid scheme at the same points), Fig. 3.15 (the lead-lag's output on m_SR, m_SH
or phi_SH) and Figs. 3.16-3.19 (line opened, Pm reduced 10 % and 20 %, the bus-3 load
dropped, with the lead-lag).

The operating point is set by
:func:`upfc_ros.control.fault_set_tuning.at_operating_point` (G1 at B3, a PQ bus: the
power flow holds P1 and Q1). Every swing number is
:func:`upfc_ros.analysis.run_metrics.run_metrics`'s (settling to 2 % around the fitted
equilibrium, after the last grid event).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..analysis.metrics import settling_time
from ..analysis.run_metrics import run_metrics
from ..control.fault_set_tuning import at_operating_point
from ..control.tuning import preset_params
from ..grid.case import load_case
from ..grid.linear import analyse, linearise
from ..scenario import Scenario, load_scenario
from .context import Context, Section, finding, seconds, time_axes
from .verdict import Claim

ANGLE = "G1-G2"
MACHINE = "G1"
P_VALUES = (1.0, 0.8, 0.2)  # pu, thesis Figs. 3.9-3.14 and 6.18-6.23
Q_VALUES = (0.3, -0.3)  # pu: lagging (G1 exports reactive power), leading (absorbs it)
LEAD_LAG_PRESET = "tuned_two_machine"  # the small-signal tuned lead-lag (Table 3.6 study)
HYBRID_PRESET = "nonlinear_two_machine"  # backstepping constants tuned on the fault set
DISTURBANCES = (("Fig. 3.16", "line L1 opened at 0.5 s, no fault", "two_machine_line_open"),
                ("Fig. 3.17", "G1's mechanical power reduced 10 % at 0.5 s", "two_machine_pm_minus10"),
                ("Fig. 3.18", "G1's mechanical power reduced 20 % at 0.5 s", "two_machine_pm_minus20"),
                ("Fig. 3.19", "the load at bus 3 (0.3 + j0.2 pu) dropped at 0.5 s", "two_machine_load_shed"))


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def table_3_3(ctx: Context) -> Section:
    """Table 3.3: every state and eigenvalue of the two-machine case (open loop, UPFC
    floating), with the state that participates most (eq. 3.27); Sec. 3.4's claim that
    participation picks out the electromechanical mode."""
    ms = analyse(linearise(load_case("two_machine")))
    states = ms.system.states
    mech = list(ms.system.angle_states) + list(ms.system.speed_states)
    rows = ["| eigenvalue (1/s) | frequency (Hz) | damping ratio | kind | largest participation | "
            "angle + speed share |", "|---|---|---|---|---|---|"]
    for m in ms.modes:
        lam = m.eigenvalue
        (top, share), = ms.dominant_states(m, 1)
        zeta = "-" if m.kind == "zero" else f"{m.zeta:.4f}"
        lam_s = f"{lam.real:.4f}" + (f" +/- j{lam.imag:.4f}" if lam.imag > 0 else "")
        rows.append(f"| {lam_s} | {m.freq_hz:.3f} | {zeta} | {m.kind} | {top} ({share:.3f}) | "
                    f"{m.participation[mech].sum():.3f} |")
    osc = [m for m in ms.modes if m.kind != "zero" and m.eigenvalue.imag > 0]
    em = max(osc, key=lambda m: m.participation[mech].sum())
    em_share = float(em.participation[mech].sum())
    others = max((float(m.participation[mech].sum()) for m in osc if m is not em), default=0.0)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 4.5))
    part = np.array([m.participation for m in ms.modes]).T
    im = ax.imshow(part, cmap="viridis", vmin=0.0, vmax=1.0, aspect="auto")
    ax.set_yticks(range(len(states)), states, fontsize=8)
    ax.set_xticks(range(len(ms.modes)), [f"{m.eigenvalue.real:.3g}" + (f"\n±j{m.eigenvalue.imag:.3g}"
                                                                        if m.eigenvalue.imag > 0 else "")
                                         for m in ms.modes], fontsize=7)
    ax.set_xlabel("eigenvalue (1/s)")
    fig.colorbar(im, ax=ax, label="participation factor")
    path = ctx.save(fig, "table_3_3_participation", "Thesis Table 3.3: participation factors, two_machine open loop")
    single = len(osc) == 1
    f = [finding(Claim("Table 3.3 / Sec. 3.4", "the electromechanical mode is found by participation: the rotor "
                                               "angles and speeds dominate it", "yes"),
                 em.kind == "electromechanical" and em_share >= 0.5,
                 f"{em.eigenvalue.real:.4f} +/- j{em.eigenvalue.imag:.4f} 1/s ({em.freq_hz:.3f} Hz): angles and "
                 f"speeds hold {em_share:.3f} of its participation"
                 + (" (the only oscillatory mode)" if single else f" (next oscillatory mode {others:.3f})"),
                 f"the oscillatory mode with the largest angle + speed share ({em_share:.3f}) is classed {em.kind}")]
    setup = (f"Case `two_machine` (Table 3.2) linearised at its operating point, UPFC floating (m_SR = 0), "
             f"{len(states)} states ({', '.join(states)}); {ms.removed}. The table body is missing from our copy "
             "of the thesis; its text prints the electromechanical eigenvalue -0.5878 +/- j7.3234 1/s, judged "
             "in the Table 3.6 study (ch3_modes). Participation p_ki = |v_ki w_ik| normalised per mode "
             "(docs/modes.md); the figure shows it for every state and mode.")
    return Section("ch3_table_3_3", "Chapter 3: states, eigenvalues and participation (Table 3.3)", setup, path,
                   tuple(f), "\n".join(rows))


def _with_damper(name: str, preset: str) -> Scenario:
    """Scenario ``name`` with its ``damper`` entry on ``preset``."""
    sc = load_scenario(name)
    return dataclasses.replace(sc, controllers=tuple(dataclasses.replace(c, preset=preset)
                                                     if c.name == "damper" else c for c in sc.controllers))


def _lead_lag_scenario() -> Scenario:
    return _with_damper("two_machine_leadlag", LEAD_LAG_PRESET)


def _hybrid_scenario() -> Scenario:
    return _with_damper("two_machine_hybrid", HYBRID_PRESET)


def _lost(run) -> bool:
    return run.diverged or any(e["kind"] in ("diverged", "out_of_step") for e in run.trajectory.events)


def loss_cause(run) -> str:
    """What the record of a lost run shows at its end (measured; the mechanism is in
    docs/controllers.md): how it ended and when against the last clearing, and since when
    |m_SR| held its largest value."""
    tr = run.trajectory
    t = tr.t
    ev = [e for e in tr.events if e["kind"] in ("diverged", "out_of_step")]
    kind, t_end = (str(ev[0]["kind"]), float(ev[0]["time"])) if ev else ("diverged", float(t[-1]))
    clear = max((float(e["time"]) for e in tr.events if e["kind"] == "clear" and float(e["time"]) <= t_end),
                default=float(t[0]))
    m = np.abs(tr.m_sr[:, 0])
    below = np.flatnonzero(m < 0.999 * m.max())
    k_top = int(below[-1] + 1) if below.size else 0
    return (f"{kind.replace('_', ' ')} at {t_end:.3f} s, {1e3 * (t_end - clear):.0f} ms after clearing, with "
            f"|m_SR| at {m.max():.3f} from {t[min(k_top, t.size - 1)]:.3f} s")


def _swing(run) -> dict:
    """run_metrics' delta12 entry plus ``settle`` (s, inf when not settled) and ``lost``."""
    a = dict(run_metrics(run.trajectory)["angles"][ANGLE])
    a["lost"] = _lost(run)
    a["settle"] = float(a["settling_time_s"]) if a["settled"] and not a["lost"] else math.inf
    return a


def op_duration(ctx: Context, scheme: str) -> float:
    """Record length (s) of the operating-point runs (the fault clears at 0.65 s; the
    hybrid settles within about 1 s of clearing, the lead-lag within about 3.5 s; the
    swing fit needs 2 s after clearing)."""
    return 5.0 if scheme == "lead-lag" and not ctx.quick else 3.0


def op_points(ctx: Context) -> tuple[float, ...]:
    """P1 values (pu) run: all three, or P1 = 1.0 pu alone when quick."""
    return P_VALUES[:1] if ctx.quick else P_VALUES


def operating_point_runs(ctx: Context, scheme: str) -> dict[tuple[float, float], dict]:
    """``(P1, Q1) -> swing`` (:func:`_swing` plus ``run``) of ``scheme`` (``"lead-lag"`` or
    ``"hybrid"``) on the thesis fault at every point of :func:`op_points` x Q_VALUES."""
    sc = _lead_lag_scenario() if scheme == "lead-lag" else _hybrid_scenario()
    dur = op_duration(ctx, scheme)
    out = {}
    for p in op_points(ctx):
        for q in Q_VALUES:
            r = ctx.run(sc, case=at_operating_point(sc.case, MACHINE, p, q), duration=dur,
                        name=f"{scheme}_op[P1={p:g}, Q1={q:+g}, {dur:g}s]")
            out[(p, q)] = {**_swing(r), "run": r}
    return out


def _zeta(a: dict) -> str:
    return "n/a" if a["damping_ratio"] is None else f"{a['damping_ratio']:.3f}"


def less_damped(a: dict, b: dict) -> bool:
    """Is swing ``a`` less damped than ``b``? By settling time where either settles, else
    by the fitted swing mode's damping ratio; False when neither tells."""
    if math.isfinite(a["settle"]) or math.isfinite(b["settle"]):
        return a["settle"] > b["settle"]
    if a["damping_ratio"] is not None and b["damping_ratio"] is not None:
        return a["damping_ratio"] < b["damping_ratio"]
    return False


def _op_section(ctx: Context, scheme: str, figs: str, key: str, preset: str) -> Section:
    res = operating_point_runs(ctx, scheme)
    pts = op_points(ctx)
    plt = _plt()
    fig, ax = plt.subplots(1, len(pts), figsize=(4.2 * len(pts), 3.8), squeeze=False)
    for a, p in zip(ax[0], pts):
        for q in Q_VALUES:
            tr = res[(p, q)]["run"].trajectory
            a.plot(tr.t, np.degrees(tr.relative_angle("G1", "G2")), label=f"Q1 = {q:+g} pu")
        a.set_title(f"P1 = {p:g} pu", fontsize=10)
    time_axes(ax[0])
    ax[0, 0].set_ylabel("delta12 (deg)")
    path = ctx.save(fig, f"figs_{figs.replace('.', '_').replace('-', '_')}_operating_points",
                    f"Thesis Figs. {figs}: {scheme} ({preset}) at P1, Q1 of G1, fault on L1 near B4")
    rows = ["| P1 (pu) | Q1 (pu) | delta12_0 (deg) | first swing (deg) | settling (s after clearing) | "
            "swing mode | lost |", "|---|---|---|---|---|---|---|"]
    for (p, q), a in res.items():
        mode = ("none above threshold" if a["mode_freq_hz"] is None else
                f"{a['mode_freq_hz']:.3f} Hz, zeta {a['damping_ratio']:.3f}")
        rows.append(f"| {p:g} | {q:+g} | {a['initial_deg']:.2f} | {a['first_swing_deg']:+.2f} | "
                    f"{seconds(a['settle'])} | {mode} | {'yes' if a['lost'] else 'no'} |")
    lost = [k for k, a in res.items() if a["lost"]]
    unsettled = [k for k, a in res.items() if not a["lost"] and not math.isfinite(a["settle"])]

    def pts_text(keys):
        return ", ".join(f"(P1 = {p:g}, Q1 = {q:+g})" for p, q in keys)

    lead = {p: (res[(p, -0.3)], res[(p, 0.3)]) for p in pts}
    larger = {p: lo["initial_deg"] > hi["initial_deg"] for p, (lo, hi) in lead.items()}
    slower = {p: less_damped(lo, hi) for p, (lo, hi) in lead.items()}
    per_p = "; ".join(f"P1 = {p:g}: delta12_0 {lo['initial_deg']:.2f} vs {hi['initial_deg']:.2f} deg, settling "
                      f"{seconds(lo['settle'])} vs {seconds(hi['settle'])}, swing mode zeta {_zeta(lo)} vs "
                      f"{_zeta(hi)}" for p, (lo, hi) in lead.items())
    fails = [f"P1 = {p:g} pu " + " and ".join(w for w, bad in (("the angle is not larger", not larger[p]),
                                                              ("the swing is not less damped", not slower[p])) if bad)
             for p in pts if not (larger[p] and slower[p])]
    settled = [a["settle"] for a in res.values() if math.isfinite(a["settle"])]
    if not all(slower.values()) and settled and max(settled) - min(settled) <= 0.05:
        d0 = [a["initial_deg"] for a in res.values()]
        fails.append(f"settling spans only {min(settled):.2f}-{max(settled):.2f} s over the {len(settled)} runs "
                     f"that settle while delta12_0 spans {min(d0):.2f} to {max(d0):.2f} deg: the {scheme}'s "
                     "closed loop sets the decay of delta12 (the backstepping law imposes its error dynamics, "
                     "docs/controllers.md), not the operating point's synchronising torque")
    f = [finding(Claim(f"Figs. {figs}", f"the {scheme} keeps the system stable at every operating point", "yes"),
                 not lost, f"{len(res) - len(lost)} of {len(res)} runs in step"
                 + (f"; not settled by {op_duration(ctx, scheme):g} s: {pts_text(unsettled)}" if unsettled else ""),
                 "; ".join(f"{pts_text([k])}: {loss_cause(res[k]['run'])}" for k in lost)
                 + (" (docs/controllers.md, Tuning on the nonlinear fault set)" if scheme == "hybrid" else "")),
         finding(Claim(f"Figs. {figs}", "leading power factor (Q1 = -0.3 pu) gives a larger angle difference "
                                        "and a less damped swing than Q1 = +0.3 pu at the same P1", "yes"),
                 all(larger.values()) and all(slower.values()), f"Q1 = -0.3 vs +0.3 pu: {per_p}",
                 "; ".join(fails))]
    setup = (f"The thesis fault (three-phase on L1 at 95 % toward B4 at 0.5 s, cleared at 0.65 s by opening L1) "
             f"on `two_machine` with G1 scheduled at P1 = {', '.join(f'{p:g}' for p in pts)} pu and Q1 = +0.3 "
             f"(lagging) or -0.3 pu (leading); {op_duration(ctx, scheme):g} s runs. "
             + ("Scenario `two_machine_leadlag`: AC/DC regulator `default` and the lead-lag "
                f"`{preset}` from t = 0. " if scheme == "lead-lag" else
                "Scenario `two_machine_hybrid`: AC/DC regulator `default` and the estimator from t = 0, the "
                f"backstepping damper `{preset}` from clearing. ")
             + "Metrics on delta12 (deg); settling to 2 % around the fitted equilibrium after clearing "
             "(`not settled`: outside the band at the end of the record, or no equilibrium fitted).")
    title = f"{'Chapter 3' if scheme == 'lead-lag' else 'Chapter 6A'}: {scheme} at lagging and leading operating " \
            f"points (Figs. {figs})"
    return Section(key, title, setup, path, tuple(f), "\n".join(rows))


def leadlag_operating_points(ctx: Context) -> Section:
    """Figs. 3.9-3.14: the lead-lag at P1 = 1.0, 0.8, 0.2 pu, Q1 = +/-0.3 pu."""
    return _op_section(ctx, "lead-lag", "3.9-3.14", "ch3_operating_points", LEAD_LAG_PRESET)


def hybrid_operating_points(ctx: Context) -> Section:
    """Figs. 6.18-6.23: the hybrid scheme at P1 = 1.0, 0.8, 0.2 pu, Q1 = +/-0.3 pu."""
    return _op_section(ctx, "hybrid", "6.18-6.23", "ch6a_operating_points", HYBRID_PRESET)


def dist_duration(ctx: Context) -> float:
    """Record length (s) of the disturbance runs (the event is at 0.5 s; the swing fit
    needs 2 s after it). The same when quick: the drift the study reports shows by 3 s."""
    return 3.0


def leadlag_disturbances(ctx: Context) -> Section:
    """Figs. 3.16-3.19: line opened without fault, Pm -10 % and -20 %, bus-3 load dropped,
    each with the lead-lag of the fault study (regulator and damper from t = 0)."""
    dur = dist_duration(ctx)
    ctrls = _lead_lag_scenario().controllers
    tw = preset_params("two_machine", LEAD_LAG_PRESET)[0].Tw
    res = {}
    f0 = load_case("two_machine").f0_hz
    for ref, what, name in DISTURBANCES:
        r = ctx.run(load_scenario(name), controllers=ctrls, duration=dur, name=f"{name}[lead-lag, {dur:g}s]")
        tr = r.trajectory
        a = _swing(r)
        a["w12_settle"] = settling_time(tr.t, (tr.omega[:, 0] - tr.omega[:, 1]) * f0, 0.5, 0.02, final=0.0)
        d = np.degrees(tr.relative_angle("G1", "G2"))
        k = np.searchsorted(tr.t, tr.t[-1] - 1.0)
        a["last_s_drift_deg"] = float(d[-1] - d[k])
        a["f_end_hz"] = float((tr.omega[-1, 0] - 1.0) * f0)
        a["m_sr_last_s"] = (float(tr.m_sr[k, 0]), float(tr.m_sr[-1, 0]))
        res[name] = (ref, what, a, r)
    plt = _plt()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for ref, what, a, r in res.values():
        tr = r.trajectory
        d = np.degrees(tr.relative_angle("G1", "G2"))
        ax[0].plot(tr.t, d, label=f"{ref}: {what}")
        ax[1].plot(tr.t, (tr.omega[:, 0] - tr.omega[:, 1]) * f0, label=ref)
    ax[0].set_title("delta12 (deg)", fontsize=10)
    ax[1].set_title("w1 - w2 (Hz)", fontsize=10)
    for a in ax:
        a.set_xlabel("time (s)")
        a.axvline(0.5, color="grey", ls=":")
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=7)
    path = ctx.save(fig, "figs_3_16_3_19_disturbances",
                    f"Thesis Figs. 3.16-3.19: disturbances at 0.5 s, lead-lag {LEAD_LAG_PRESET}")
    rows = ["| figure | disturbance | delta12_0 (deg) | first swing (deg) | equilibrium (deg) | "
            "delta12 settles (s after 0.5 s) | w1 - w2 settles (s after 0.5 s) | drift in the last 1 s (deg) | "
            "lost |", "|---|---|---|---|---|---|---|---|---|"]
    f = []
    for name, (ref, what, a, _) in res.items():
        eq = "-" if a["equilibrium_deg"] is None else f"{a['equilibrium_deg']:.2f}"
        rows.append(f"| {ref} | {what} | {a['initial_deg']:.2f} | {a['first_swing_deg']:+.2f} | {eq} | "
                    f"{seconds(a['settle'])} | {seconds(a['w12_settle'])} | {a['last_s_drift_deg']:+.3f} | "
                    f"{'yes' if a['lost'] else 'no'} |")
        w12 = ("w1 - w2 settles in " + seconds(a["w12_settle"]) if math.isfinite(a["w12_settle"])
               else "w1 - w2 not settled")
        f.append(finding(Claim(ref, f"the lead-lag damps the swing after {what} (delta12 settles within the run)",
                               "yes"),
                         math.isfinite(a["settle"]), f"delta12 {seconds(a['settle'])}, {w12}, first swing "
                                                     f"{a['first_swing_deg']:+.2f} deg",
                         ("the run lost synchronism" if a["lost"] else
                          f"delta12 still moves {a['last_s_drift_deg']:+.3f} deg in the last second of the "
                          f"{dur:g} s record: without governors and with D = 0 the common frequency drifts "
                          f"(w1 - 1 = {a['f_end_hz']:+.3f} Hz at {dur:g} s), the lead-lag's input w1 passes "
                          f"that ramp through its washout (Tw = {tw:.2f} s) and m_SR moves from "
                          f"{a['m_sr_last_s'][0]:.4f} to {a['m_sr_last_s'][1]:.4f} in that second")))
    setup = (f"Scenarios {', '.join(f'`{n}`' for _, _, n in DISTURBANCES)} ({dur:g} s each) with the controllers "
             f"of `two_machine_leadlag`: AC/DC regulator `default` and the lead-lag `{LEAD_LAG_PRESET}` from "
             "t = 0 (the scenarios alone freeze the UPFC). Settling of delta12 to 2 % around the fitted "
             "post-disturbance equilibrium and of w1 - w2 to 2 % of its peak around 0, after the event at 0.5 s.")
    return Section("ch3_disturbances", "Chapter 3: line opening, mechanical power and load steps with the lead-lag "
                   "(Figs. 3.16-3.19)", setup, path, tuple(f), "\n".join(rows))


INPUT_SIGNALS = (("m_sr", "m_SR"), ("m_sh", "m_SH"), ("phi_sh", "phi_SH"))  # lead-lag output, label


def _damping_rank(a: dict) -> tuple[bool, float, float]:
    """Sort key, best first: in step, then the shorter settling, then (neither settled)
    the higher fitted damping ratio."""
    return a["lost"], a["settle"], -(a["damping_ratio"] if a["damping_ratio"] is not None else -math.inf)


def input_choice(ctx: Context) -> Section:
    """Fig. 3.15: the lead-lag (the same law and parameters) acting on phi_SH, m_SH or m_SR
    on the thesis fault; "m_SR provides the smoothest damping"."""
    dur = 3.0 if ctx.quick else 5.0
    sc = _lead_lag_scenario()
    res = {}
    for out, label in INPUT_SIGNALS:
        ctrls = tuple(dataclasses.replace(c, params={**c.params, "output": out}) if c.name == "damper" else c
                      for c in sc.controllers)
        r = ctx.run(sc, controllers=ctrls, duration=dur, name=f"two_machine_leadlag[output {out}, {dur:g}s]")
        a = _swing(r)
        tr = r.trajectory
        a["vdc"] = (float(tr.vdc[:, 0].min()), float(tr.vdc[:, 0].max()))
        a["signal"] = (float(tr.m_sh[:, 0].min()), float(tr.m_sh[:, 0].max())) if out == "m_sh" else (
            tuple(math.degrees(float(f(tr.phi_sh[:, 0]))) for f in (np.min, np.max)) if out == "phi_sh" else
            (float(tr.m_sr[:, 0].min()), float(tr.m_sr[:, 0].max())))
        a["lost_at"] = next((float(e["time"]) for e in tr.events if e["kind"] in ("diverged", "out_of_step")), None)
        res[label] = (a, r)
    plt = _plt()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for label, (a, r) in res.items():
        tr = r.trajectory
        ax[0].plot(tr.t, np.degrees(tr.relative_angle("G1", "G2")), label=f"input {label}")
        ax[1].plot(tr.t, tr.vdc[:, 0], label=f"input {label}")
    ax[0].set_title("delta12 (deg)", fontsize=10)
    ax[1].set_title("Vdc (pu)", fontsize=10)
    time_axes(ax)
    path = ctx.save(fig, "fig_3_15_input_choice", f"Thesis Fig. 3.15: lead-lag {LEAD_LAG_PRESET} acting on "
                                                  "m_SR, m_SH or phi_SH, fault on L1 near B4")
    rows = ["| input | first swing (deg) | settling (s after clearing) | swing mode | range of the input | "
            "Vdc range (pu) | lost |", "|---|---|---|---|---|---|---|"]
    for label, (a, _) in res.items():
        mode = ("none above threshold" if a["mode_freq_hz"] is None else
                f"{a['mode_freq_hz']:.3f} Hz, zeta {a['damping_ratio']:.3f}")
        unit = " deg" if label == "phi_SH" else ""
        lost = "no" if a["lost_at"] is None and not a["lost"] else f"yes ({a['lost_at']:.3f} s)"
        rows.append(f"| {label} | {a['first_swing_deg']:+.2f} | {seconds(a['settle'])} | {mode} | "
                    f"{a['signal'][0]:.3f} to {a['signal'][1]:.3f}{unit} | {a['vdc'][0]:.3f} to {a['vdc'][1]:.3f} | "
                    f"{lost} |")
    best = min(res, key=lambda k: _damping_rank(res[k][0]))
    m = res["m_SR"][0]
    others = "; ".join(f"{k}: " + (f"lost at {a['lost_at']:.3f} s (Vdc {a['vdc'][0]:.2f} to {a['vdc'][1]:.2f} pu)"
                                   if a["lost_at"] is not None else f"settling {seconds(a['settle'])}, zeta {_zeta(a)}")
                       for k, (a, _) in res.items() if k != "m_SR")
    f = [finding(Claim("Fig. 3.15", "m_SR provides the smoothest damping of the load angle (in step, shortest "
                                    "settling of m_SR, m_SH, phi_SH; unsettled: highest fitted damping ratio)",
                       "yes"),
                 best == "m_SR" and not m["lost"],
                 f"m_SR: settling {seconds(m['settle'])}, zeta {_zeta(m)}; {others}",
                 f"{best} damps best (settling {seconds(res[best][0]['settle'])}, zeta {_zeta(res[best][0])}) "
                 f"against m_SR's {seconds(m['settle'])}, zeta {_zeta(m)}")]
    setup = (f"The fault of `two_machine_leadlag` ({dur:g} s): the lead-lag `{LEAD_LAG_PRESET}` (its law and "
             "parameters unchanged, input w1) from t = 0 with its output on m_SR (signed, along phi_SR0), m_SH or "
             "phi_SH (added to the operating-point value, in pu or rad per pu speed, within 0 <= m_SH <= 1, "
             "|phi_SH| <= 30 deg); a damper on a shunt signal takes that channel from the AC/DC regulator "
             "(`default`), which keeps the other. phi_SR is left out, as in the thesis (its controllability "
             "index is zero, Table 3.4). The choice of one parameter set for every signal is the thesis's "
             "reading; a gain tuned per signal would change the m_SH and phi_SH runs.")
    return Section("ch3_input_choice", "Chapter 3: the lead-lag's control signal, m_SR vs m_SH vs phi_SH "
                   "(Fig. 3.15)", setup, path, tuple(f), "\n".join(rows))
