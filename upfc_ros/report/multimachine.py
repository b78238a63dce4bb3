"""Chapter 6B/6C of the thesis report and the estimator's worth on two machines: the
hybrid scheme against the lead-lag and no damping on WSCC 9 (Figs. 6.25-6.32, Table 6.1)
and Kundur's two-area system (Figs. 6.34-6.39, Table 6.2, the conclusions' settling
times), on 15A's ``ch6*`` scenarios (their descriptions state the choices).

The thesis's angles are against generator 1 (delta12, delta13); they are measured here
with :func:`upfc_ros.analysis.metrics.settle` (2 % band around the fitted equilibrium,
s after the last event) and the swing mode of its fit. A verdict that is not reproduced
names its measured cause (:func:`_why`): the fitted term that leaves the equilibrium
unknown or the swing's decay against the record, the ungoverned grid's frequency rise and
a limit reached by m_SR. The Vdc ripple of Fig. 6.39 is
:func:`upfc_ros.analysis.metrics.ripple_rms`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..analysis.metrics import first_swing_peak, ripple_rms, settle
from ..analysis.run_metrics import event_times
from ..control.registry import resolve_params
from ..grid.case import load_case
from ..scenario import load_scenario
from .context import Context, Section, finding, seconds as _s, sooner
from .verdict import Claim


def _runs(ctx: Context, names: dict[str, str], quick_s: float) -> dict:
    out = {}
    for label, name in names.items():
        sc = load_scenario(name)
        dur = min(quick_s, sc.duration) if ctx.quick else sc.duration
        out[label] = ctx.run(sc, duration=dur, name=f"{name}_{dur:g}s")
    return out


def _swing(run, a: str, b: str) -> dict:
    """Settling (s, inf when not settled or lost), |first swing| (deg), fitted zeta and
    frequency (NaN without a mode) of ``delta_a - delta_b``."""
    tr = run.trajectory
    y = np.degrees(tr.relative_angle(a, b))
    times = event_times(tr)
    lost = run.diverged or any(e["kind"] in ("diverged", "out_of_step") for e in tr.events)
    ts, fit = settle(tr.t, y, times[-1])
    mode = fit.mode
    return {"settle": math.inf if lost or ts is None else ts, "swing": abs(first_swing_peak(tr.t, y, times[0])[1]),
            "zeta": mode.zeta if mode else math.nan, "f": mode.freq_hz if mode else math.nan, "lost": lost,
            "aperiodic": fit.aperiodic.sigma if fit.aperiodic else math.nan,
            "eq": fit.equilibrium if fit.equilibrium is not None else math.nan}


def _why(run, a: str, b: str) -> str:
    """The measured cause of how ``delta_a - delta_b`` (deg) of ``run`` settles or why it
    does not (:func:`~upfc_ros.analysis.metrics.settle`): the fitted term that leaves the
    equilibrium unknown (its rate 1/s, time constant s, RMS deg) against the record after
    the last event, or the decay of the swing mode and the time a 2 % band needs at that
    rate, ln(50)/|sigma| s; then :func:`_grid_and_limit`."""
    tr = run.trajectory
    t, y = tr.t, np.degrees(tr.relative_angle(a, b))
    tc = event_times(tr)[-1]
    span = float(t[-1] - tc)
    ts, fit = settle(t, y, tc)
    end = t >= t[-1] - 1.0
    slope = float(np.polyfit(t[end], y[end], 1)[0])
    if fit.equilibrium is None and fit.drift is not None:
        d = fit.drift
        what = "real term" if d.omega == 0 else f"{d.freq_hz:.3f} Hz mode"
        grow = "growing" if d.sigma > 0 else "slow"
        out = (f"a {grow} {what} at {d.sigma:+.3f} 1/s (time constant {1 / abs(d.sigma):.1f} s, "
               f"{fit.drift_rms:.2f} deg RMS) has not decayed by a factor e in the {span:.2f} s of record after "
               f"the last event, so the record does not tell where delta{a[1:]}{b[1:]} goes (it moves "
               f"{slope:+.2f} deg/s over the last second)")
    else:
        md = fit.mode or fit.aperiodic
        rate = (f"its swing mode decays at {md.sigma:.3f} 1/s ({_mode_text(md)})" if md and md.omega > 0 else
                f"its slowest term decays at {md.sigma:.3f} 1/s" if md else "no term is fitted")
        if ts is not None and math.isfinite(ts):
            out = f"{rate}: the 2 % band around {fit.equilibrium:.2f} deg is reached {ts:.2f} s after the last event"
        else:
            need = math.log(50.0) / abs(md.sigma) if md and md.sigma < 0 else math.inf
            out = (f"{rate}, so a 2 % band around {fit.equilibrium:.2f} deg needs about ln(50)/|sigma| = "
                   f"{need:.1f} s against the {span:.2f} s of record after the last event (it ends at {y[-1]:.2f} deg, "
                   f"{slope:+.2f} deg/s)")
    return out + _grid_and_limit(run)


def _grid_and_limit(run) -> str:
    """What the grid and the damper do after the last event (part of :func:`_why`): the rate
    at which the mean machine frequency rises (Hz/s, when it ends over 0.1 Hz off), with
    whether the case has a governor, and the share of the record with ``|m_SR|`` held at
    its peak (a limit reached; named from 5 %)."""
    tr = run.trajectory
    t = tr.t
    after = t >= event_times(tr)[-1] - 1e-12
    out = ""
    f0 = float(tr.meta.get("f0_hz", 60.0))
    fmean = (tr.omega[after].mean(axis=1) - 1.0) * f0
    rise = float(np.polyfit(t[after], fmean, 1)[0])
    governed = any(g.governor is not None for g in load_case(tr.meta["case"]).generators)
    if abs(fmean[-1]) > 0.1:
        out += (f"; {'with' if governed else 'no'} governor: the grid's frequency rises {rise:+.3f} Hz/s after the "
                f"last event ({fmean[-1]:+.2f} Hz at the end)")
    if tr.m_sr.size:
        m = np.abs(tr.m_sr[after, 0])
        held = float(np.mean(m >= m.max() * (1 - 1e-6))) if m.max() > 0 else 0.0
        if held >= 0.05:
            out += f"; |m_SR| is held at its limit {m.max():.3g} for {100 * held:.0f} % of that record"
    return out


def _mode_text(md) -> str:
    return f"zeta {md.zeta:.3f} at {md.freq_hz:.3f} Hz"


def _settling(m: dict, label: str, key: str | None = None) -> tuple[str, float, str]:
    """``(label, settling s, its text)`` of scheme ``key`` (default ``label``) for :func:`sooner`."""
    t = m[key or label]["settle"]
    return label, t, _s(t)


def _mode(m: dict) -> str:
    return "no oscillatory mode" if math.isnan(m["zeta"]) else f"zeta {m['zeta']:.3f} at {m['f']:.3f} Hz"


def _both(runs: dict, ka: str, kb: str, a: str, b: str) -> str:
    """The cause of a comparison of ``runs[ka]`` and ``runs[kb]``: :func:`_why` of each."""
    return f"{ka}: {_why(runs[ka], a, b)}; {kb}: {_why(runs[kb], a, b)}"


def _table(m: dict, angle: str) -> str:
    rows = [f"| scheme | {angle} settling | {angle} first swing (deg) | swing mode | lost |", "|---|---|---|---|---|"]
    rows += [f"| {k} | {_s(v['settle'])} | {v['swing']:.2f} | {_mode(v)} | {'yes' if v['lost'] else 'no'} |"
             for k, v in m.items()]
    return "\n".join(rows)


def _no_mode(m: dict, why: str = "") -> str:
    if math.isnan(m["zeta"]):
        return (f"the fitted response has no oscillatory mode carrying 30 % of the swing (largest aperiodic term "
                f"{m['aperiodic']:.3f} 1/s): no damping ratio to compare")
    return f"the fitted swing mode has zeta {m['zeta']:.3f}" + (f"; {why}" if why else "")


def _section(ctx: Context, key: str, title: str, runs: dict, figure: tuple[str, str], setup: str,
             findings: list, m: dict, angle: str) -> Section:
    """A comparison's section: the figure of ``runs`` (file name, title), ``setup`` with
    ``{dur}`` = the record's length (s), the findings and the table of ``m`` on ``angle``."""
    path = ctx.plot(runs, *figure)
    dur = runs["none"].trajectory.t[-1]
    return Section(key, title, setup.format(dur=f"{dur:g}"), path, tuple(findings), _table(m, angle))


def wscc9_hybrid(ctx: Context) -> Section:
    """Thesis 6.3B: WSCC 9 with the UPFC at bus 9 / line 9-6, fault near bus 4 cleared after 83 ms."""
    runs = _runs(ctx, {"none": "ch6b_wscc9_none", "lead-lag tuned_wscc9": "ch6b_wscc9_leadlag",
                       "hybrid": "ch6b_wscc9_hybrid"}, 3.0)
    m = {k: _swing(r, "G2", "G1") for k, r in runs.items()}
    hy = m["hybrid"]
    f = [
        finding(Claim("Table 6.1", "hybrid: damping ratio of the 1.357 Hz mode (delta21 swing)", "0.142", "", "higher"),
                hy["zeta"], _mode(hy), _no_mode(hy)),
        sooner(Claim("Figs. 6.31-6.32", "the hybrid damps delta21 faster than the lead-lag", "yes"),
               _settling(m, "hybrid"), _settling(m, "lead-lag", "lead-lag tuned_wscc9"),
               _both(runs, "hybrid", "lead-lag tuned_wscc9", "G2", "G1")),
    ]
    return _section(ctx, "ch6b_wscc9", "Chapter 6B: WSCC 9-bus, hybrid vs lead-lag vs none (Figs. 6.25-6.32)",
                    runs, ("figs_6_25_6_32_wscc9", "Thesis Figs. 6.25-6.32: WSCC 9, fault near bus 4, 83 ms"),
                    "Scenarios `ch6b_wscc9_none`, `ch6b_wscc9_leadlag`, `ch6b_wscc9_hybrid` (UPFC shunt at bus 9, "
                    "series in line 9-6; fault on line 4-5 at 5 % from B4 at 0.5 s, opened after 83 ms; {dur} s). "
                    "Angles in the figure against G3 (the last machine); the metrics on delta21 = G2 - G1 (the "
                    "thesis's delta12).", f, m, "delta21")


KUNDUR_V_BUS = "B9"  # thesis Fig. 6.36's V9: bus 9 of the case, the area-2 load bus where the fault is applied


def _kundur_figure(ctx: Context, runs: dict) -> Path:
    """Thesis Figs. 6.34-6.37 as the thesis draws them: delta13, delta23 (deg), V9 and Vdc (pu)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    ax = ax.ravel()
    for label, r in runs.items():
        tr = r.trajectory
        ax[0].plot(tr.t, np.degrees(tr.relative_angle("G1", "G3")), label=label)
        ax[1].plot(tr.t, np.degrees(tr.relative_angle("G2", "G3")), label=label)
        ax[2].plot(tr.t, tr.bus_voltage[:, tr.bus_names.index(KUNDUR_V_BUS)], label=label)
        ax[3].plot(tr.t, tr.vdc[:, 0], label=label)
    for a, title in zip(ax, ("delta13 = G1 - G3 (deg), Fig. 6.34", "delta23 = G2 - G3 (deg), Fig. 6.35",
                             f"V9: voltage at {KUNDUR_V_BUS} (pu), Fig. 6.36", "UPFC DC-link voltage Vdc (pu), Fig. 6.37")):
        a.set_title(title, fontsize=10)
        a.grid(True, alpha=0.3)
        for ev in runs["none"].trajectory.events:
            a.axvline(ev["time"], color="grey", ls=":", lw=1)
    ax[0].legend(fontsize=7)
    for a in ax[2:]:
        a.set_xlabel("time (s)")
    return ctx.save(fig, "figs_6_34_6_39_kundur", "Thesis Figs. 6.34-6.39: Kundur two-area, fault at bus 9, 100 ms")


def kundur_hybrid(ctx: Context) -> Section:
    """Thesis 6.3C: Kundur two-area, fault at bus 9 for 100 ms, circuit 8-9a opened; PI and PID regulators."""
    pi, pid, ll = "hybrid, PI regulator", "hybrid, PID regulator", "lead-lag tuned_kundur_two_area"
    runs = _runs(ctx, {pi: "ch6c_kundur_hybrid", pid: "ch6c_kundur_hybrid_pid", ll: "ch6c_kundur_leadlag",
                       "none": "ch6c_kundur_none"}, 3.0)
    m = {k: _swing(r, "G1", "G3") for k, r in runs.items()}
    hy, lm = m[pi], m[ll]
    clear = event_times(runs["none"].trajectory)[-1]
    ripple = {k: ripple_rms(runs[k].trajectory.t, runs[k].trajectory.vdc[:, 0], clear) for k in (pi, pid)}
    why = {k: _why(runs[k], "G1", "G3") for k in (pi, pid, ll)}
    slower = (f"the undamped run's inter-area mode is at {m['none']['f']:.3f} Hz: the hybrid leaves a slower "
              f"{hy['f']:.3f} Hz swing, not a better-damped inter-area mode{_grid_and_limit(runs[pi])}")
    f = [
        finding(Claim("Conclusions", "Kundur, conventional control: delta13 settles in", "6.29", "s", "lower"),
                lm["settle"], _s(lm["settle"]), why[ll]),
        finding(Claim("Conclusions", "Kundur, hybrid control: delta13 settles in", "4.23", "s", "lower"),
                hy["settle"], _s(hy["settle"]), why[pi]),
        finding(Claim("Table 6.2", "hybrid: inter-area damping ratio", "0.292", "", "higher"), hy["zeta"], _mode(hy),
                _no_mode(hy, slower)),
        sooner(Claim("Figs. 6.34-6.35", "the hybrid damps delta13 faster than the lead-lag", "yes"),
               _settling(m, "hybrid", pi), _settling(m, "lead-lag", ll), f"hybrid: {why[pi]}; lead-lag: {why[ll]}"),
        sooner(Claim("Fig. 6.38", "the PID hybrid gives a better delta13 than the PI hybrid (settles sooner)", "yes"),
               _settling(m, "PID", pid), _settling(m, "PI", pi), f"PID: {why[pid]}; PI: {why[pi]}"),
        finding(Claim("Fig. 6.39", "the PID regulator reduces the ripple of Vdc (RMS above 5 Hz after clearing)", "yes"),
                ripple[pid] < ripple[pi], f"PID {ripple[pid]:.2e} pu, PI {ripple[pi]:.2e} pu",
                f"PID {ripple[pid]:.2e} pu against PI {ripple[pi]:.2e} pu: the derivative adds, not removes, "
                "content above 5 Hz"),
    ]
    path = _kundur_figure(ctx, runs)
    dur = runs["none"].trajectory.t[-1]
    setup = ("Scenarios `ch6c_kundur_none`, `ch6c_kundur_leadlag`, `ch6c_kundur_hybrid`, `ch6c_kundur_hybrid_pid` "
             f"(UPFC at bus 7 on tie 7-8a; fault at B9 at 0.5 s for 100 ms, circuit 8-9a opened; {dur:g} s). The "
             "figure is the thesis's: delta13 = G1 - G3 and delta23 = G2 - G3 (deg), V9 = the voltage at bus "
             f"{KUNDUR_V_BUS} (the area-2 load bus, where the fault is) and Vdc (pu). Metrics on delta13 (the "
             "inter-area swing). Ripple of Vdc: the RMS of its content above 5 Hz (twice the top of the "
             "electromechanical band) from clearing (:func:`upfc_ros.analysis.metrics.ripple_rms`): the slower part "
             "follows the power swing. The case has third-order machines with constant Efd and no governor "
             "(config/cases/kundur_two_area.yaml).")
    return Section("ch6c_kundur", "Chapter 6C: Kundur two-area, hybrid (PI and PID) vs lead-lag vs none", setup, path,
                   tuple(f), _table(m, "delta13"))


def _estimator_figure(ctx: Context, runs: dict, psi2_true: float) -> Path:
    """delta12 of both runs and the adaptive run's psi2_hat against its true value (1/s)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for label, r in runs.items():
        ax[0].plot(r.trajectory.t, np.degrees(r.trajectory.relative_angle("G1", "G2")), label=label)
        if r.estimates:
            ax[1].plot([t for t, _ in r.estimates], [e.psi2_hat for _, e in r.estimates], label=f"psi2_hat, {label}")
    ax[1].axhline(psi2_true, color="black", ls="--", label=f"true -D1/(2 H1) = {psi2_true:.3f} 1/s")
    ax[0].set_title("delta12 = G1 - G2 (deg)", fontsize=10)
    ax[1].set_title("damping estimate psi2_hat (1/s)", fontsize=10)
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
        a.set_xlabel("time (s)")
    return ctx.save(fig, "two_machine_estimator", "D1 = 2 pu: hybrid (tuned backstepping) with and without the estimator")


def two_machine_estimator(ctx: Context) -> Section:
    """Issue 15 'make the estimator matter' on two machines: D1 = 2 pu, the tuned backstepping damper
    (preset nonlinear_two_machine) with and without the estimator; settling against the fitted equilibrium."""
    fx, ad = "fixed (psi2_hat = 0)", "adaptive (psi2 estimated)"
    runs = _runs(ctx, {fx: "ch6a_damping_d2_fixed", ad: "ch6a_damping_d2_adaptive"}, 4.0)
    sc = load_scenario("ch6a_damping_d2_adaptive")
    g1 = sc.case.generators[0]
    damper = next(c for c in sc.controllers if c.type == "backstepping_damper")
    kd = float(resolve_params(damper, sc.case)[0]["Kd"])
    psi2_true = -g1.D / (2.0 * g1.H)
    m = {k: _swing(r, "G1", "G2") for k, r in runs.items()}
    end = {k: abs(float(np.degrees(r.trajectory.relative_angle("G1", "G2")[-1]
                                   - r.trajectory.relative_angle("G1", "G2")[0]))) for k, r in runs.items()}
    te = np.array([t for t, _ in runs[ad].estimates])
    pe = np.array([e.psi2_hat for _, e in runs[ad].estimates])
    off = np.flatnonzero(np.abs(pe - psi2_true) > 0.1 * abs(psi2_true))
    t10 = float(te[off[-1] + 1]) if off.size and off[-1] + 1 < te.size else (0.0 if not off.size else math.inf)
    gain = m[fx]["settle"] - m[ad]["settle"]
    sens = (f"D1 enters the damper's model only as psi2 x2: with psi2_hat = {pe[-1]:.4f} 1/s against 0 the "
            f"settling moves by {gain:.2f} s, against Kd = {kd:.3f} 1/s of the law (preset {damper.preset}); the "
            f"largest fitted aperiodic term is {m[fx]['aperiodic']:.2f} 1/s without and {m[ad]['aperiodic']:.2f} 1/s "
            "with the estimate (the largest by RMS, not necessarily the same term in both runs)")
    f = [
        sooner(Claim("Issue 15", "with D1 = 2 pu, the adaptive hybrid settles delta12 sooner than the fixed one", "yes"),
               _settling(m, "adaptive", ad), _settling(m, "fixed", fx), sens),
        finding(Claim("Issue 15", "with D1 = 2 pu, the adaptive hybrid ends closer to the pre-fault delta12", "yes"),
                end[ad] < end[fx], f"|delta12 - delta12_0| at the end: adaptive {end[ad]:.4f} deg, fixed {end[fx]:.4f} deg "
                f"({end[fx] - end[ad]:+.4f} deg)",
                f"adaptive {end[ad]:.4f} deg against fixed {end[fx]:.4f} deg; {sens}"),
    ]
    path = _estimator_figure(ctx, runs, psi2_true)
    setup = ("Scenarios `ch6a_damping_d2_fixed` and `ch6a_damping_d2_adaptive`: the thesis fault on `two_machine` with "
             f"G1's damping D1 = {g1.D:g} pu (psi2 = -D1/(2 H1) = {psi2_true:.3f} 1/s); the backstepping damper "
             f"(preset `{damper.preset}`, from clearing) assumes psi2 = 0 unless the estimator feeds psi2_hat. "
             f"The estimate (from 0 at t = 0) is within 10 % of its true value from {t10:.2f} s and ends at "
             f"{pe[-1]:.4f} 1/s (right panel). Settling is measured against the equilibrium each run goes to "
             f"(fitted: fixed {m[fx]['eq']:.3f} deg, adaptive {m[ad]['eq']:.3f} deg). {sens[0].upper()}{sens[1:]}.")
    return Section("ch6a_estimator", "Making the estimator matter: two machines with D1 = 2 pu", setup, path, tuple(f),
                   _table(m, "delta12"))
