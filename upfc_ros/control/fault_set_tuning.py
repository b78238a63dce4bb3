"""Tuning of any controller's parameters on the NONLINEAR response of a fault set.

The small-signal tuner (:mod:`upfc_ros.control.tuning`, docs/modes.md, Tuning; thesis eq. 3.33) sees
one operating point and no limits; the backstepping damper has no linear model at all.
Here a candidate is judged the way a reader judges a run: each member of a fault set
(fault locations x operating points ``P1`` of one machine) is simulated in-process with
the scenario's controllers (:func:`upfc_ros.control.registry.run_scenario`), and the
run metrics of :func:`upfc_ros.analysis.run_metrics.run_metrics` are averaged over the
set:

    cost(p) = sum_k  w_k * mean_i(metric_ik(p)) / scale_k   (+ PENALTY per lost run)

with ``metric`` in ``settling_s`` (settling of the angle to 2 %, s after the last event;
a record that has not settled counts its whole post-event window), ``first_swing_deg``
(|first swing| of the angle, deg) and ``peak_m_sr`` (largest |m_SR| change, the control
effort). A run that diverges or loses synchronism costs :data:`PENALTY`.

The spec is a YAML file (``config/tuning/*.yaml``)::

    name: backstepping_two_machine
    scenario: two_machine_hybrid     # case and controllers; its events are replaced
    controller: damper               # the scenario entry (by name) whose params are tuned
    base_preset: default             # optional: that entry's preset (else the scenario's)
    parameters: {Kd: [0.05, 5.0], KT: [0.1, 10.0], KS: [10.0, 300.0]}
    held: {}                         # optional: parameters held at a value (not tuned), over the preset
    starts: {damper: clearing}       # optional start times (s), or each fault's clearing
    duration: 6.0                    # s per run
    operating_points: {machine: G1, p: [0.2, 0.5, 1.0, 1.2]}
    faults:
      - {name: L1 near B4, events: [{time: 0.5, kind: fault, line: L1, fraction: 0.95},
                                     {time: 0.65, kind: clear, line: L1, open_line: true}]}
    objective: {settling_s: {weight: 1.0, scale: 1.0}, ...}
    budget: 60                       # candidate evaluations (each = one pass over the set)
    popsize: 4                       # optional: DE population per tuned parameter
    x0: nonlinear_two_machine        # optional: a preset of the entry's type put in the first population
    seed: 1
    preset: nonlinear_two_machine    # written to config/presets/<type>/<preset>.yaml

The optimiser is :func:`scipy.optimize.differential_evolution` (seeded, no polish, so
``budget`` bounds the evaluations: ``budget = popsize x parameters x (generations + 1)``;
an optional wall-time limit stops it after the last generation that fits). Every
evaluated candidate is kept in :attr:`FaultSetResult.history` (its parameters, the set
means of the three metrics and its cost; written as CSV next to the preset), so the
trade-off between the metrics is measured, not guessed. The population of a generation is evaluated by
:func:`evaluate_population` through a ``mapper`` callable (default: the builtin ``map``;
``multiprocessing.Pool.map`` or a Dask client's map fit): that one function is the seam
for parallel evaluation. :class:`FaultSetObjective` is picklable for that reason.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
import yaml
from scipy.optimize import differential_evolution

from ..analysis.run_metrics import run_metrics
from ..config import ConfigError, Section, number, read_config
from ..grid.case import Case
from ..grid.events import Event, parse_event
from ..scenario import ControllerSpec, Scenario, load_scenario
from .presets import preset_path
from .registry import CONTROLLER_TYPES, resolve_params, run_scenario

TUNING_DIR = Path(__file__).resolve().parents[2] / "config" / "tuning"
METRICS = ("settling_s", "first_swing_deg", "peak_m_sr")
METRIC_UNITS = {"settling_s": "s", "first_swing_deg": "deg", "peak_m_sr": "1 (modulation index)"}
PENALTY = 1e3  # cost of a run that diverged or lost synchronism
POPSIZE = 4  # DE population per tuned parameter: the runs are expensive, the budget coarse
_TOP = {"name", "description", "scenario", "controller", "parameters", "starts",
        "duration", "operating_points", "faults", "objective", "budget", "seed", "preset", "angle", "base_preset",
        "popsize", "x0", "held"}

Mapper = Callable[[Callable[[Any], float], Iterable[Any]], Iterable[float]]


@dataclass(frozen=True)
class Fault:
    """One fault location: a name and its events (a fault and its clearing)."""

    name: str
    events: tuple[Event, ...]

    @property
    def clearing(self) -> float:
        return max(e.time for e in self.events)


@dataclass(frozen=True)
class TuningSpec:
    """A validated fault-set tuning spec (see the module docstring)."""

    name: str
    source_file: str
    scenario: Scenario
    controller: str  # entry name in the scenario
    controller_type: str
    ranges: dict[str, tuple[float, float]]
    starts: dict[str, float | str]  # entry -> start time (s) or "clearing"
    duration: float  # s
    machine: str
    p_values: tuple[float, ...]  # pu, scheduled power of ``machine``
    faults: tuple[Fault, ...]
    weights: dict[str, tuple[float, float]]  # metric -> (weight, scale)
    budget: int
    seed: int
    preset: str
    angle: str | None = None  # "G1-G2"; default the first relative angle
    description: str = ""
    popsize: int = POPSIZE  # DE population per tuned parameter
    x0: dict[str, float] | None = None  # a first-population member (spec key x0: PRESET), in the box
    x0_preset: str | None = None

    @property
    def members(self) -> list[tuple[Fault, float]]:
        return [(f, p) for f in self.faults for p in self.p_values]


def load_spec(name_or_path: str | Path) -> TuningSpec:
    """Load and validate a spec by name (``config/tuning``) or path; errors are
    :class:`ConfigError` naming the file, the key and the fix."""
    data, src = read_config(name_or_path, TUNING_DIR, "tuning spec")
    return parse_spec(data, src)


def _entry(sc: Scenario, name: str) -> ControllerSpec:
    return next(c for c in sc.controllers if c.name == name)


def _with_entry(sc: Scenario, name: str, **changes) -> Scenario:
    """``sc`` with its controller entry ``name`` changed by ``changes`` (its fields)."""
    entry = dataclasses.replace(_entry(sc, name), **changes)
    return dataclasses.replace(sc, controllers=tuple(entry if c.name == name else c for c in sc.controllers))


def _check_parameter(src: str, key: str, name: str, ctype: str) -> None:
    """Refuse ``name`` (at ``key`` of ``src``) unless it is a parameter of controller type ``ctype``."""
    allowed = CONTROLLER_TYPES[ctype].parameters
    if name not in allowed:
        raise ConfigError(src, key, f"unknown parameter for {ctype}; allowed: {', '.join(allowed)}")


def parse_spec(data: Any, src: str = "<dict>") -> TuningSpec:
    Section(src, "", data, _TOP)  # a mapping of the known keys
    for k in ("scenario", "controller", "parameters", "faults"):
        if k not in data:
            raise ConfigError(src, k, "missing value (see upfc_ros/control/fault_set_tuning.py for the format)")
    sc = load_scenario(str(data["scenario"]))
    names = {c.name: c for c in sc.controllers}
    ctrl = str(data["controller"])
    if ctrl not in names:
        raise ConfigError(src, "controller", f"no controller {ctrl!r} in scenario {sc.name}; "
                                           f"its controllers: {', '.join(names) or 'none'}")
    if "base_preset" in data:
        sc = _with_entry(sc, ctrl, preset=str(data["base_preset"]))
        resolve_params(_entry(sc, ctrl), sc.case)  # a missing preset is an error here, naming its file
    ctype = names[ctrl].type
    raw = data["parameters"]
    if not isinstance(raw, Mapping) or not raw:
        raise ConfigError(src, "parameters", "expected a mapping NAME: [LO, HI] with at least one parameter")
    ranges: dict[str, tuple[float, float]] = {}
    for k, r in raw.items():
        key = f"parameters.{k}"
        _check_parameter(src, key, k, ctype)
        if not isinstance(r, Sequence) or isinstance(r, str) or len(r) != 2:
            raise ConfigError(src, key, f"expected a range [LO, HI], got {r!r}")
        lo, hi = number(src, key, r[0], finite=True), number(src, key, r[1], finite=True)
        if not lo < hi:
            raise ConfigError(src, key, f"empty range [{lo:g}, {hi:g}]; give LO < HI, or hold the value "
                                      f"(held: {{{k}: VALUE}}) instead of tuning it")
        ranges[str(k)] = (lo, hi)
    held_raw = data.get("held") or {}
    if not isinstance(held_raw, Mapping):
        raise ConfigError(src, "held", "expected a mapping NAME: VALUE of parameters held (not tuned)")
    held: dict[str, float] = {}
    for k, v in held_raw.items():
        key = f"held.{k}"
        _check_parameter(src, key, k, ctype)
        if k in ranges:
            raise ConfigError(src, key, f"{k} is both tuned (parameters.{k}) and held; keep one")
        held[str(k)] = number(src, key, v, finite=True)
    if held:  # every member, the baseline and the written preset see the held values
        sc = _with_entry(sc, ctrl, params={**_entry(sc, ctrl).params, **held})
    starts_raw = data.get("starts") or {}
    if not isinstance(starts_raw, Mapping):
        raise ConfigError(src, "starts", "expected a mapping ENTRY: TIME (s) or ENTRY: clearing")
    starts: dict[str, float | str] = {}
    for s, v in starts_raw.items():
        if s not in names:
            raise ConfigError(src, f"starts.{s}", f"no controller {s!r} in scenario {sc.name}; "
                                                f"its controllers: {', '.join(names)}")
        starts[str(s)] = "clearing" if v == "clearing" else number(src, f"starts.{s}", v, finite=True)
    op = data.get("operating_points") or {}
    if not isinstance(op, Mapping) or set(op) - {"machine", "p"}:
        raise ConfigError(src, "operating_points", "expected {machine: NAME, p: [P1, ...]}")
    machines = [g.name for g in sc.case.generators if g.model != "infinite"]
    machine = str(op.get("machine", machines[0]))
    if machine not in machines:
        raise ConfigError(src, "operating_points.machine", f"no machine {machine!r} in case {sc.case.name}")
    gen = next(g for g in sc.case.generators if g.name == machine)
    p_raw = op.get("p", [gen.p])
    if not isinstance(p_raw, Sequence) or isinstance(p_raw, str) or not p_raw:
        raise ConfigError(src, "operating_points.p", "expected a non-empty list of powers (pu)")
    p_values = tuple(number(src, f"operating_points.p[{i}]", p, finite=True) for i, p in enumerate(p_raw))
    faults = []
    if not isinstance(data["faults"], Sequence) or not data["faults"]:
        raise ConfigError(src, "faults", "expected a non-empty list of {name, events}")
    for i, f in enumerate(data["faults"]):
        key = f"faults[{i}]"
        if not isinstance(f, Mapping) or set(f) - {"name", "events"} or not f.get("events"):
            raise ConfigError(src, key, "expected {name: TEXT, events: [EVENT, ...]}")
        evs = tuple(parse_event(e, src, f"{key}.events[{j}]", sc.case) for j, e in enumerate(f["events"]))
        faults.append(Fault(name=str(f.get("name", f"fault {i}")), events=evs))
    obj = data.get("objective") or {m: {} for m in METRICS}
    if not isinstance(obj, Mapping):
        raise ConfigError(src, "objective", f"expected a mapping METRIC: {{weight, scale}}; metrics: {', '.join(METRICS)}")
    weights = {}
    for m, w in obj.items():
        if m not in METRICS:
            raise ConfigError(src, f"objective.{m}", f"unknown metric; known: {', '.join(METRICS)}")
        w = w or {}
        if not isinstance(w, Mapping) or set(w) - {"weight", "scale"}:
            raise ConfigError(src, f"objective.{m}", "expected {weight: W, scale: S}")
        weights[m] = (number(src, f"objective.{m}.weight", w.get("weight", 1.0), finite=True),
                      number(src, f"objective.{m}.scale", w.get("scale", 1.0), gt=0, finite=True))
    budget = data.get("budget", 60)
    if isinstance(budget, bool) or not isinstance(budget, int) or budget < 1:
        raise ConfigError(src, "budget", f"must be an integer >= 1 (got {budget!r})")
    seed = data.get("seed", 1)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ConfigError(src, "seed", f"must be an integer (got {seed!r})")
    popsize = data.get("popsize", POPSIZE)
    if isinstance(popsize, bool) or not isinstance(popsize, int) or popsize < 1:
        raise ConfigError(src, "popsize", f"must be an integer >= 1 (got {popsize!r})")
    x0 = x0_name = None
    if "x0" in data:
        from .presets import load_preset
        x0_name = str(data["x0"])
        try:
            vals = load_preset(ctype, x0_name)
        except ConfigError as exc:
            raise ConfigError(src, "x0", f"no usable {ctype} preset {x0_name!r} ({exc.reason})") from None
        x0 = {}
        for k, (lo, hi) in ranges.items():
            v = float(vals.get(k, np.nan))
            if not lo <= v <= hi:
                raise ConfigError(src, "x0", f"preset {x0_name!r} has {k} = {v:g}, outside parameters.{k} "
                                             f"[{lo:g}, {hi:g}]; widen the range or start from another preset")
            x0[k] = v
    return TuningSpec(
        name=str(data.get("name", Path(src).stem)), source_file=src, scenario=sc, controller=ctrl,
        controller_type=ctype, ranges=ranges, starts=starts,
        duration=number(src, "duration", data.get("duration", sc.duration), gt=0, finite=True), machine=machine,
        p_values=p_values, faults=tuple(faults), weights=weights, budget=budget, seed=seed,
        preset=str(data.get("preset", f"nonlinear_{sc.case.name}")),
        angle=str(data["angle"]) if "angle" in data else None,
        description=str(data.get("description", "")), popsize=popsize, x0=x0, x0_preset=x0_name)


def at_operating_point(case: Case, machine: str, p: float, q: float | None = None) -> Case:
    """``case`` with ``machine`` scheduled at ``p`` pu (and ``q`` pu, which the power flow
    holds at a PQ bus); the power flow and the initial values follow."""
    changes = {"p": p} if q is None else {"p": p, "q": q}
    gens = tuple(dataclasses.replace(g, **changes) if g.name == machine else g for g in case.generators)
    return case.with_changes(generators=gens)


def member_scenario(spec: TuningSpec, fault: Fault, p: float,
                    params: Mapping[str, Any] | None = None) -> Scenario:
    """The scenario of one fault-set member: the spec's scenario with ``fault``'s events,
    ``spec.machine`` scheduled at ``p`` pu (the power flow and initial values follow),
    the tuned entry's params overridden by ``params`` and the ``starts`` entries started
    at their time or the fault's clearing."""
    sc = spec.scenario
    ctrls = []
    for c in sc.controllers:
        if c.name == spec.controller and params:
            c = dataclasses.replace(c, params={**c.params, **params})
        if c.name in spec.starts:
            t0 = spec.starts[c.name]
            c = dataclasses.replace(c, start=fault.clearing if t0 == "clearing" else t0)
        ctrls.append(c)
    return dataclasses.replace(sc, name=f"{sc.name}[{fault.name}, P1={p:g}]",
                               case=at_operating_point(sc.case, spec.machine, p), events=fault.events,
                               controllers=tuple(ctrls), duration=spec.duration)


def member_metrics(spec: TuningSpec, scenario: Scenario) -> dict[str, float]:
    """Run one member; ``settling_s``, ``first_swing_deg`` (absolute), ``peak_m_sr`` and
    ``lost`` (1 when it diverged or lost synchronism)."""
    res = run_scenario(scenario)
    out = member_metrics_of(spec, res.trajectory, res.diverged)
    del out["first_swing_time_s"]
    return out


def member_metrics_of(spec: TuningSpec, trajectory: Any, diverged: bool = False) -> dict[str, float]:
    """:func:`member_metrics` of a recorded run, with ``first_swing_time_s`` (s, absolute)."""
    m = run_metrics(trajectory)
    angle = m["angles"][spec.angle] if spec.angle else next(iter(m["angles"].values()))
    lost = diverged or any(e["kind"] in ("diverged", "out_of_step") for e in m["events"])
    window = spec.duration - m["last_event_s"]
    settle = angle["settling_time_s"]
    upfc = next(iter(m["upfcs"].values()))
    return {"settling_s": window if settle is None or lost else min(float(settle), window),
            "first_swing_deg": abs(float(angle["first_swing_deg"])),
            "peak_m_sr": float(upfc["control_effort"]["m_sr"]["peak"]), "lost": float(lost),
            "first_swing_time_s": float(angle["first_swing_time_s"])}


def set_metrics(spec: TuningSpec, params: Mapping[str, Any] | None = None) -> list[dict[str, float]]:
    """:func:`member_metrics` of every member (fault x P1, in :attr:`TuningSpec.members` order)."""
    return [member_metrics(spec, member_scenario(spec, f, p, params)) for f, p in spec.members]


def cost_of(spec: TuningSpec, rows: Sequence[Mapping[str, float]]) -> float:
    """The weighted, scaled set means plus :data:`PENALTY` per lost run (module docstring)."""
    c = sum(w * float(np.mean([r[m] for r in rows])) / s for m, (w, s) in spec.weights.items())
    return c + PENALTY * sum(r["lost"] for r in rows)


class FaultSetObjective:
    """``cost(x)`` for a parameter vector ordered as ``spec.ranges`` (picklable)."""

    def __init__(self, spec: TuningSpec):
        self.spec = spec

    def params(self, x: Sequence[float]) -> dict[str, float]:
        return {k: float(v) for k, v in zip(self.spec.ranges, x)}

    def __call__(self, x: Sequence[float]) -> float:
        return cost_of(self.spec, set_metrics(self.spec, self.params(x)))

    #: wall-clock time (``time.time()``, s) after which :meth:`record` starts no evaluation
    #: whose expected length (``expected_s``, the longest one seen; none seen: it runs) would end past it
    deadline: float | None = None
    expected_s: float = 0.0

    def record(self, x: Sequence[float] | None) -> tuple[float, list[dict[str, float]], float] | None:
        """``(cost, rows, wall s)`` of ``x`` (``None``: the scenario's own parameters), for
        the history; ``None`` (not run) when it would end after :attr:`deadline`."""
        import time

        t0 = time.time()
        if self.deadline is not None and self.expected_s > 0 and t0 + self.expected_s > self.deadline:
            return None
        rows = set_metrics(self.spec, None if x is None else self.params(x))
        wall = time.time() - t0
        self.expected_s = max(self.expected_s, wall)  # in this process (a pool's worker holds a copy)
        return cost_of(self.spec, rows), rows, wall


def evaluate_population(objective: Callable[[Any], Any], population: Iterable[Any],
                        mapper: Mapper = map) -> list[Any]:
    """``objective`` of every member of a population, evaluated through
    ``mapper(objective, population)``: the one place where a parallel map (a process
    pool, a Dask client) plugs in. Costs are returned as floats; a ``record`` gives
    its tuples (or ``None``) unchanged."""
    out = list(mapper(objective, list(population)))
    return [o if o is None or isinstance(o, tuple) else float(o) for o in out]


HISTORY_COLUMNS = ("evaluation", "generation", "cost", "mean_settling_s", "mean_first_swing_deg",
                   "mean_peak_m_sr", "lost", "wall_s")


@dataclass(frozen=True)
class FaultSetResult:
    """The tuned parameters, with the per-member metrics of the start and the result,
    and every evaluated candidate (``history``: one dict per evaluation, the tuned
    parameters and :data:`HISTORY_COLUMNS`)."""

    spec: TuningSpec
    params: dict[str, float]
    cost: float
    evaluations: int
    baseline_cost: float  # the scenario's own parameters (preset + params); nan when not run
    baseline_rows: list[dict[str, float]] | None  # None: no time was left to run them
    rows: list[dict[str, float]]
    history: tuple[dict[str, float], ...] = ()
    generations: int = 0  # completed generations after the first population (-1: the first was cut)
    wall_s: float = 0.0  # wall time of the optimisation (s)

    def at_bounds(self, rel: float = 0.05) -> dict[str, str]:
        """Parameters within ``rel`` of their range's width of a bound: name -> 'lower'/'upper'."""
        return at_bounds(self.spec, self.params, rel)


def at_bounds(spec: TuningSpec, params: Mapping[str, float], rel: float = 0.05) -> dict[str, str]:
    """The tuned parameters of ``params`` that sit in the outer ``rel`` x (HI - LO) of
    ``spec.ranges`` (an optimum there says the box, not the physics, may have stopped the
    tuner; DE's Latin-hypercube start never lands exactly on a bound, so "at" is a band:
    the outer 5 %, which holds the old optimum Kd = 4.81 of [0.05, 5])."""
    out = {}
    for k, (lo, hi) in spec.ranges.items():
        v, tol = float(params[k]), rel * (hi - lo)
        if v - lo <= tol:
            out[k] = "lower"
        elif hi - v <= tol:
            out[k] = "upper"
    return out


class _OutOfTime(Exception):
    """A generation left candidates unevaluated at the time limit: the history's best stands."""


def tune_fault_set(spec: TuningSpec, mapper: Mapper = map, budget: int | None = None,
                   progress: bool = True, time_limit_s: float | None = None) -> FaultSetResult:
    """Minimise :func:`cost_of` over ``spec.ranges`` with about ``budget`` (default
    ``spec.budget``) candidate evaluations, each a pass over the whole fault set.

    With ``time_limit_s`` it is an anytime search: no generation is started that the
    last one's wall time says would end past the limit, and no candidate whose expected
    length would (the generation is then cut and the search ends). The result is the
    best evaluated candidate (DE keeps the best, so it is also the population's best),
    its rows from the history, nothing run twice; the scenario's own parameters (the
    baseline) are evaluated last, if time is left."""
    import time

    budget = spec.budget if budget is None else budget
    obj = FaultSetObjective(spec)
    t_start = time.time()
    obj.deadline = None if time_limit_s is None else t_start + time_limit_s
    bounds = list(spec.ranges.values())
    popsize = max(5, spec.popsize * len(bounds))  # scipy's smallest population is 5
    generations = max(0, budget // popsize - 1)
    history: list[dict[str, float]] = []
    rows_of: dict[int, list[dict[str, float]]] = {}
    gen_s: list[float] = []
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=generations + 1, desc=f"tune {spec.controller} on {len(spec.members)} faults",
                   unit="gen", leave=False)

    def workers(f, xs):
        t0 = time.time()
        xs = [np.asarray(x, dtype=float) for x in xs]
        out = evaluate_population(obj.record, xs, mapper)
        for x, o in zip(xs, out):
            if o is None:
                continue
            c, rows, wall = o
            obj.expected_s = max(obj.expected_s, wall)
            s = summarise(rows)
            rows_of[len(history)] = rows
            history.append({"evaluation": len(history) + 1, "generation": len(gen_s), **obj.params(x),
                            "cost": c, **{f"mean_{m}": s[f"mean_{m}"] for m in METRICS}, "lost": s["lost"],
                            "wall_s": wall})
        if any(o is None for o in out):
            raise _OutOfTime
        gen_s.append(time.time() - t0)
        if bar is not None:
            bar.update(1)
            bar.set_postfix(best=f"{min(o[0] for o in out):.3f}")
        return [o[0] for o in out]

    def stop(intermediate_result=None) -> bool:
        return obj.deadline is not None and time.time() + gen_s[-1] > obj.deadline

    x0 = [spec.x0[k] for k in spec.ranges] if spec.x0 else None
    try:
        differential_evolution(obj, bounds, seed=spec.seed, maxiter=generations, popsize=spec.popsize,
                               polish=False, init="latinhypercube", updating="deferred",
                               workers=workers, tol=0.0, x0=x0, callback=stop)
    except _OutOfTime:
        pass
    finally:
        if bar is not None:
            bar.close()
    if not history:
        raise RuntimeError(f"{spec.name}: no candidate finished within the time limit of {time_limit_s:g} s")
    i = min(range(len(history)), key=lambda j: history[j]["cost"])
    best = {k: float(history[i][k]) for k in spec.ranges}
    base = evaluate_population(obj.record, [None], mapper)[0]
    return FaultSetResult(spec=spec, params=best, cost=float(history[i]["cost"]), evaluations=len(history),
                          baseline_cost=float("nan") if base is None else base[0],
                          baseline_rows=None if base is None else base[1], rows=rows_of[i],
                          history=tuple(history), generations=len(gen_s) - 1, wall_s=time.time() - t_start)


def summarise(rows: Sequence[Mapping[str, float]]) -> dict[str, float]:
    """Mean and worst of each metric over the set, and the lost runs."""
    out = {}
    for m in METRICS:
        v = [r[m] for r in rows]
        out[f"mean_{m}"], out[f"max_{m}"] = float(np.mean(v)), float(np.max(v))
    out["lost"] = float(sum(r["lost"] for r in rows))
    return out


def pareto_front(history: Sequence[Mapping[str, float]],
                 keys: Sequence[str] = tuple(f"mean_{m}" for m in METRICS)) -> list[Mapping[str, float]]:
    """The candidates of ``history`` without a lost run that no other such candidate
    matches or beats on every one of ``keys`` while beating it on one (smaller is better)."""
    ok = [h for h in history if not h["lost"]]
    return [h for h in ok if not any(all(o[k] <= h[k] for k in keys) and any(o[k] < h[k] for k in keys)
                                     for o in ok)]


def first_swing_injection(spec: TuningSpec, params: Mapping[str, Any] | None, fault: Fault,
                          p: float) -> dict[str, float]:
    """How the tuned entry acts on the first swing of one member, damper on against off
    (the same member without the entry): from the fault to the first-swing peak of the
    damped run, the electrical power of ``spec.machine`` against the swing,
    ``impulse_pu_s = s int (Pe - Pe_off) dt`` (pu s, ``s`` = +1 for a forward swing of the
    angle, -1 for a backward one; positive opposes the swing, M dw/dt = Pm - Pe - D w,
    docs/model.md), the series effort ``effort_s = int |dm_SR| dt`` (s), their
    ratio ``pu_per_m_sr`` (pu power per unit m_SR), ``effort_share`` (that window's part
    of the whole record's effort), the first swings on and off (deg, absolute),
    the peak |dm_SR| and its time after the clearing (s)."""
    from ..analysis.run_metrics import _converter_deviation  # m_SR signed along its first axis

    on = member_scenario(spec, fault, p, params)
    off = dataclasses.replace(on, controllers=tuple(c for c in on.controllers if c.name != spec.controller))
    tr_on, tr_off = run_scenario(on).trajectory, run_scenario(off).trajectory
    m_on, m_off = (member_metrics_of(spec, tr) for tr in (tr_on, tr_off))
    t = np.asarray(tr_on.t, float)
    t0, tp = fault.events[0].time, m_on["first_swing_time_s"]
    k = tr_on.machine_names.index(spec.machine)
    n = min(len(t), len(tr_off.t))
    win = (t[:n] >= t0 - 1e-12) & (t[:n] <= tp + 1e-12)
    dm, _ = _converter_deviation(tr_on.m_sr[:, 0], tr_on.phi_sr[:, 0])
    dp = tr_on.pe[:n, k] - tr_off.pe[:n, k]
    ang = dict(tr_on.reference_angles())[spec.angle] if spec.angle else tr_on.reference_angles()[0][1]
    k0, kp_ = int(np.searchsorted(t, t0 - 1e-12)), int(np.searchsorted(t, tp - 1e-12))
    sign = 1.0 if ang[kp_] >= ang[k0] else -1.0  # a forward swing is opposed by more Pe, a backward one by less
    impulse = sign * float(np.trapezoid(dp[win], t[:n][win]))
    effort = float(np.trapezoid(np.abs(dm[:n][win]), t[:n][win]))
    total = float(np.trapezoid(np.abs(dm), t))
    kp = int(np.argmax(np.abs(dm)))
    return {"impulse_pu_s": impulse, "effort_s": effort, "pu_per_m_sr": impulse / effort if effort > 0 else np.nan,
            "effort_share": effort / total if total > 0 else np.nan, "first_swing_time_s": tp - t0,
            "first_swing_deg": m_on["first_swing_deg"], "first_swing_off_deg": m_off["first_swing_deg"],
            "peak_m_sr": float(abs(dm[kp])), "peak_m_sr_after_clearing_s": float(t[kp] - fault.clearing)}


def history_path(preset: Path) -> Path:
    """The history CSV written beside a preset: ``<preset>.history.csv``."""
    return preset.with_suffix(".history.csv")


def write_history(result: FaultSetResult, path: Path) -> Path:
    """Every evaluated candidate of ``result`` as CSV: evaluation, generation, the tuned
    parameters, cost and the set means (settling s, |first swing| deg, peak |m_SR|, lost runs)."""
    import csv

    cols = ["evaluation", "generation", *result.spec.ranges, *HISTORY_COLUMNS[2:]]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for h in result.history:
            w.writerow({k: (f"{h[k]:.6g}" if isinstance(h[k], float) else h[k]) for k in cols})
    return path


def read_history(path: Path) -> list[dict[str, float]]:
    """A history CSV (:func:`write_history`) back as a list of dicts of floats."""
    import csv

    with open(path, newline="") as fh:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def write_preset(result: FaultSetResult, path: Path | None = None) -> Path:
    """Write the tuned parameters, over the scenario entry's preset, as
    ``config/presets/<type>/<spec.preset>.yaml`` with ``source``/``notes`` that record the
    fault set, the budget, generations, wall time, the metrics before and after and any
    parameter at a bound of its range (a header comment repeats the run), and the
    history beside it (:func:`history_path`); returns the path."""
    spec = result.spec
    entry = next(c for c in spec.scenario.controllers if c.name == spec.controller)
    base, _ = resolve_params(entry, spec.scenario.case)
    path = Path(path) if path else preset_path(spec.controller_type, spec.preset)

    def line(rows):
        s = summarise(rows)
        return (f"settling {s['mean_settling_s']:.2f} s mean / {s['max_settling_s']:.2f} s worst, "
                f"|first swing| {s['mean_first_swing_deg']:.2f} / {s['max_first_swing_deg']:.2f} deg, "
                f"peak |m_SR| {s['mean_peak_m_sr']:.3f} / {s['max_peak_m_sr']:.3f}, "
                f"{s['lost']:.0f} lost")

    faults = "; ".join(f.name for f in spec.faults)
    ranges = ", ".join(f"{k} in [{lo:g}, {hi:g}]" for k, (lo, hi) in spec.ranges.items())
    bound = result.at_bounds()
    at = (", ".join(f"{k} in the {b} 5 % of its range" for k, b in bound.items())
          or "none (none in the outer 5 % of its range)")
    popsize = max(5, spec.popsize * len(spec.ranges))
    planned = max(1, spec.budget // popsize)
    complete = result.generations + 1
    extra = result.evaluations - popsize * complete
    done = f"{complete} complete generations" + (f" and {extra} candidates of the next (cut by the time limit)"
                                                 if extra else "")
    run = (f"budget {spec.budget} evaluations = population {popsize} ({spec.popsize} x {len(spec.ranges)} "
           f"parameters) x {planned} generations; ran {done}, {result.evaluations} evaluations; final cost "
           f"{result.cost:.3f}; parameters at a bound: {at}")
    wall = f" Wall time {result.wall_s:.0f} s."  # in the header only: the data are the same on any machine
    data = {
        "source": (f"upfc-ros tune --spec {Path(spec.source_file).name} "
                   f"(upfc_ros/control/fault_set_tuning.py): differential evolution on the nonlinear "
                   f"response, seed {spec.seed}"
                   + (f", first population seeded with preset {spec.x0_preset}" if spec.x0_preset else "")
                   + f"; {run}; {len(spec.members)} runs of {spec.duration:g} s per evaluation; every "
                   "candidate in the .history.csv beside this file"),
        "notes": (f"Fault set: {faults}; {spec.machine} at P = "
                  f"{', '.join(f'{p:g}' for p in spec.p_values)} pu; scenario {spec.scenario.name}, "
                  f"entry {spec.controller}. Ranges: {ranges}. "
                  + (f"Before (scenario's own parameters): {line(result.baseline_rows)}; tuned: {line(result.rows)} "
                     f"(cost {result.baseline_cost:.3f} -> {result.cost:.3f})." if result.baseline_rows else
                     f"Tuned: {line(result.rows)} (cost {result.cost:.3f}; the scenario's own parameters were "
                     f"not re-run, no time left).")),
        **{k: v for k, v in base.items() if k not in result.params},
        **{k: round(v, 6) for k, v in result.params.items()},
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    import textwrap

    header = "".join(f"# {t}\n" for t in textwrap.wrap(f"{spec.name}: {run}.{wall}", 86))
    path.write_text(header + yaml.safe_dump(data, sort_keys=False, width=88))
    if result.history:
        write_history(result, history_path(path))
    return path
