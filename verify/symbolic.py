"""The symbolic check: phase durations as intervals, decided by z3 (Horn clauses, Spacer).

The model is the composition run along the plan's timed word. Its unknowns
are the plan's free durations (``phases.startup``, ``phases.stop``, every
rest, every leg's duration -- a leg given by a speed interval contributes its
duration range ``[L/hi, L/lo]``), each in its interval and fixed for the run.
Phase ``k`` lasts a linear expression ``D_k`` of them (mirroring
:meth:`TrajectoryPlan.phases`). A location per phase carries the clock ``c``:
the time since the last reference change (a planner event that switches the
supervisor: ``start``, ``stop``). At the end of phase ``k``

* a reference change is unsafe (``error``) if ``c + D_k + lag_k < R_j``, where ``R_j``
  is the time after the previous change ``j`` at which the abstraction's bound
  has settled (the settle time of the last activation before event ``k`` in the
  concrete walk) and ``lag_k`` the delay to the control tick that takes it;
  otherwise ``c := 0``;
* ``cruise`` only advances ``c``.

``R_j`` and ``lag_k`` come from concrete walks of timed plans (the larger
requirement, the smaller lag). For a timed plan that is the plan itself and the
model is exact. For genuine intervals they come from sampled plans in the box
(all vertices when there are few free durations, else the extremes and
one-at-a-time flips; the centre; seeded interior points) -- the requirements
between the samples are not bounded, so a model without reachable error is
*not* a proof for the whole box: the verdict is then UNKNOWN, never SAFE.
A violation, however, is always confirmed on a timed plan inside the box (the
solved durations, or a sampled plan), so UNSAFE stays sound.

Spacer answers: unreachable (SAFE for a timed plan) with an interpretation of
the location predicates -- the inductive invariant, re-checked by independent
z3 queries (initiation, consecution, safety) -- or reachable (UNSAFE), in which
case a plain z3 query solves the durations of a violating run and the concrete
check replays them; unconfirmed or timed out: UNKNOWN, never SAFE.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from verify.result import SAFE, UNKNOWN, UNSAFE, Invariant

if TYPE_CHECKING:
    from verify.concrete import Outcome
    from verify.result import Counterexample

__all__ = ["SymbolicOutcome", "check_symbolic", "symbolic_model"]


@dataclass(frozen=True)
class SymbolicOutcome:
    """Verdict, invariant or counterexample, and the concrete walk used for summaries."""

    verdict: str
    invariant: Invariant | None
    counterexample: Counterexample | None
    outcome: Outcome
    notes: tuple[str, ...]


def _duration_terms(plan):
    """Per phase of ``plan.phases()``: ``[(coefficient, key), ...]`` of its duration."""
    out = [[(1.0, "waypoints[0].stop")] if plan.waypoints[0].stop is not None else []]
    for first, last in plan.segments:
        legs = plan.legs[first:last]
        ts = 0.5 * (legs[0].speed is not None) - 1.0
        td = 0.5 * (legs[-1].speed is not None) - 1.0
        out.append([(1.0, "phases.startup")])
        out.append([(1.0, leg.key) for leg in legs] + [(ts, "phases.startup"), (td, "phases.stop")])
        rest = [(1.0, f"waypoints[{last}].stop")] if plan.waypoints[last].stop is not None else []
        out.append([(1.0, "phases.stop")] + rest)
    return out


def _boxes(plan) -> dict[str, tuple[float, float]]:
    boxes = {key: (iv.lo, iv.hi) for key, iv in plan.durations().items()}
    for leg in plan.legs:
        boxes[leg.key] = (leg.cruise.lo, leg.cruise.hi)         # speed legs: their durations
    return boxes


_VERTICES = 6      # every vertex of the box up to this many free durations
_INTERIOR = 16     # seeded interior samples of a genuine interval plan


def samples(plan, *, interior: int = _INTERIOR, seed: int = 0) -> list:
    """Timed plans inside the box of ``plan`` the requirements are taken from.

    ``[plan]`` for a timed plan. Otherwise: every vertex of the box of free
    durations (up to ``2**6``), or the all-lo and all-hi plans with each free
    duration flipped to its other end; the centre; ``interior`` seeded uniform
    points. Durations are sampled as durations (a speed leg by its duration).
    """
    if plan.is_timed:
        return [plan]
    boxes = _boxes(plan)
    free = sorted(k for k, (lo, hi) in boxes.items() if hi > lo)
    unit = np.array([[0.0] * len(free), [1.0] * len(free), [0.5] * len(free)])
    if len(free) <= _VERTICES:
        corners = (np.arange(2 ** len(free))[:, None] >> np.arange(len(free))) & 1
    else:
        flips = np.eye(len(free))
        corners = np.vstack([flips, 1.0 - flips])
    rng = np.random.default_rng(seed)
    unit = np.vstack([unit, corners, rng.uniform(size=(interior, len(free)))])
    speeds = {leg.key: leg.length for leg in plan.legs if leg.speed is not None}
    out = []
    for row in unit:
        values = {}
        for key, x in zip(free, row):
            lo, hi = boxes[key]
            duration = lo + float(x) * (hi - lo)
            values[key] = speeds[key] / duration if key in speeds else duration
        out.append(plan.with_durations(values))
    return out


class _OutOfTime(Exception):
    """The time limit passed while the sampled plans were walked; ``walked``: ``(plan, outcome)`` so far."""

    def __init__(self, walked: list, total: int) -> None:
        super().__init__(f"{len(walked)} of {total}")
        self.walked, self.total = walked, total


def _requirements(analysis, plans, deadline: float | None = None):
    """``(penalized, R, lag, outcomes)`` from the concrete walks of timed ``plans``.

    Raises
    ------
    _OutOfTime
        When ``deadline`` (``time.monotonic()``) passes before the last walk.
    """
    from verify.timed import concrete_outcome

    reference_events = analysis.spec.automaton.events
    req: dict[int | None, float] = {}
    lag: dict[int, float] = {}
    outcomes: list[Outcome] = []
    for timed in plans:
        if deadline is not None and time.monotonic() > deadline:
            raise _OutOfTime(list(zip(plans, outcomes)), len(plans))
        schedule, outcome = concrete_outcome(analysis, timed)
        outcomes.append(outcome)
        events = timed.events()
        switch_at = {}
        switches = list(schedule.switches)
        for k, (t, e) in enumerate(events):
            if e in reference_events:
                sw = next((s for s in switches if s.event == e and s.time >= t - 1e-9), None)
                switch_at[k] = sw.time if sw is not None else t
                lag[k] = min(lag.get(k, float("inf")), switch_at[k] - t)
        keys = sorted(switch_at)
        starts: list[int | None] = [None, *keys]
        for j, nxt in zip(starts, keys):
            t_j = 0.0 if j is None else events[j][0]
            before = [a for a in outcome.activations if a.time < switch_at[nxt] - 1e-12]
            r = max(0.0, before[-1].settled_at() - t_j) if before else 0.0
            req[j] = max(req.get(j, 0.0), r)
    penalized = [k for k, (_, e) in enumerate(plans[0].events()) if e in reference_events]
    return penalized, req, lag, outcomes


@dataclass(frozen=True, eq=False)
class Model:
    """The Horn-clause model of a plan.

    ``clauses`` lists ``(kind, k, body, head, update)`` with ``kind`` in ``init``,
    ``step``, ``error`` -- the same formulas the invariant is re-checked against;
    ``violations`` the error conditions with the clock unrolled into the durations.
    """

    predicates: list
    names: list
    variables: dict
    clocks: tuple
    box: object
    clauses: list
    violations: list
    outcome: Outcome
    sampled: tuple = ()

    @property
    def args(self) -> list:
        """The z3 duration variables, in the order of ``names``."""
        return [self.variables[k] for k in self.names]


def symbolic_model(analysis, plan, plans=None, deadline: float | None = None) -> Model:
    """Build the :class:`Model` of ``plan`` for z3.

    ``plans``: the timed plans the requirements are taken from (default :func:`samples`);
    ``Model.sampled`` keeps ``(timed plan, outcome)`` of each. ``deadline``
    (``time.monotonic()``): stop walking the samples once it has passed.
    """
    import z3

    boxes = _boxes(plan)
    names = sorted(boxes)
    v = {key: z3.Real(f"d{i}") for i, key in enumerate(names)}
    args = [v[k] for k in names]
    c, c2 = z3.Real("c"), z3.Real("c_next")
    box = z3.And([z3.And(v[k] >= lo, v[k] <= hi) for k, (lo, hi) in boxes.items()])
    terms = _duration_terms(plan)
    plans = samples(plan) if plans is None else plans
    penalized, req, lag, outcomes = _requirements(analysis, plans, deadline)
    sorts = [z3.RealSort()] * (len(names) + 1) + [z3.BoolSort()]
    preds = [z3.Function(f"L{k}", *sorts) for k in range(len(terms) + 1)]
    clauses = [("init", 0, box, preds[0](c, *args), c == 0)]
    violations, clock, last = [], z3.RealVal(0), None
    for k, term in enumerate(terms):
        dur = z3.Sum([z3.RealVal(a) * v[key] for a, key in term]) if term else z3.RealVal(0)
        here = preds[k](c, *args)
        if k < len(terms) - 1 and k in penalized:
            late = c + dur + z3.RealVal(lag.get(k, 0.0)) < z3.RealVal(req.get(last, 0.0))
            clauses.append(("error", k, z3.And(here, late), None, None))
            clauses.append(("step", k, z3.And(here, z3.Not(late)), preds[k + 1](c2, *args), c2 == 0))
            violations.append(z3.substitute(late, (c, clock)))
            clock, last = z3.RealVal(0), k
        else:
            clauses.append(("step", k, here, preds[k + 1](c2, *args), c2 == c + dur))
            clock = clock + dur
    return Model(preds, names, v, (c, c2), box, clauses, violations, outcomes[0],
                 tuple(zip(plans, outcomes)))


def _fixedpoint(model: Model, timeout: float):
    import z3

    fp = z3.Fixedpoint()
    fp.set(engine="spacer")
    fp.set("timeout", int(timeout * 1000))
    err = z3.Function("Err", z3.BoolSort())
    fp.register_relation(err, *model.predicates)
    fp.declare_var(*model.clocks, *model.args)
    for kind, _, body, head, update in model.clauses:
        if kind == "error":
            fp.rule(err(), body)
        else:
            fp.rule(head, z3.And(body, update))
    return fp, err


def _interpretation(answer, preds) -> list:
    """Per predicate its interpretation in Spacer's answer, over ``Var(0)`` (clock), ``Var(1)``, ...

    The answer conjoins ``ForAll(xs, L_k(xs) == body)``; a predicate absent from it is empty.
    """
    import z3

    found = {}
    parts = answer.children() if z3.is_and(answer) else [answer]
    for part in parts:
        if not z3.is_quantifier(part):
            continue
        body = part.body()
        if not (z3.is_eq(body) and z3.is_app(body.arg(0))):
            continue
        app = body.arg(0)
        order = [z3.get_var_index(app.arg(i)) for i in range(app.num_args())]
        slots = [z3.Var(i, app.arg(i).sort()) for i in range(app.num_args())]
        values = [None] * len(order)
        for i, j in enumerate(order):
            values[j] = slots[i]
        found[app.decl().name()] = z3.substitute_vars(body.arg(1), *values)
    return [found.get(p.name(), z3.BoolVal(False)) for p in preds]


def _recheck(model: Model, interp) -> Invariant:
    """Initiation, consecution and safety of ``interp`` by independent z3 queries."""
    import z3

    preds, args, clauses = model.predicates, model.args, model.clauses
    c, c2 = model.clocks

    def holds(claim) -> bool:
        s = z3.Solver()
        s.add(z3.Not(claim))
        return s.check() == z3.unsat

    def inv(k, clock):
        return z3.substitute_vars(interp[k], clock, *args)

    subst = {p.name(): k for k, p in enumerate(preds)}
    init = step = safe = True
    for kind, k, body, head, update in clauses:
        body_i = z3.substitute(body, [(preds[k](c, *args), inv(k, c))])
        if kind == "init":
            init &= holds(z3.Implies(z3.And(body, update), inv(0, c)))
        elif kind == "step":
            nxt = subst[head.decl().name()]
            step &= holds(z3.Implies(z3.And(body_i, update), inv(nxt, c2)))
        else:
            safe &= holds(z3.Not(body_i))
    text = " and ".join(f"(loc = {k} => {z3.substitute_vars(interp[k], c, *args).sexpr()})"
                        for k in range(len(preds)))
    return Invariant(text, tuple(str(a) for a in (c, *args)), init, step, safe)


def check_symbolic(analysis, plan, *, timeout: float = 10.0) -> SymbolicOutcome:
    """Decide the plan for every duration in its intervals.

    SAFE only for a timed plan (whose model is exact); a genuine interval plan is
    UNSAFE with a confirmed counterexample inside its box, or UNKNOWN.

    Parameters
    ----------
    analysis : verify.concrete.Analysis
    plan : hybrid.plan.trajectory.TrajectoryPlan
    timeout : float
        Seconds for the whole check (walking the sampled plans, then Spacer); on
        timeout the verdict is UNKNOWN (UNSAFE when a plan walked so far violates).
    """
    import z3

    deadline = time.monotonic() + timeout
    try:
        model = symbolic_model(analysis, plan, deadline=deadline)
    except _OutOfTime as late:
        note = (f"time limit of {timeout:g} s reached after walking {len(late.walked)} of the "
                f"{late.total} sampled timed plans; raise --timeout for an answer")
        if not late.walked:
            from verify.timed import concrete_outcome

            first = plan if plan.is_timed else samples(plan)[0]
            late.walked.append((first, concrete_outcome(analysis, first)[1]))
        stub = Model([], [], {}, (), None, [], [], late.walked[0][1], tuple(late.walked))
        return _sampled(stub, [note], None)
    notes = [] if plan.is_timed else [
        f"interval plan: settle requirements are the worst over {len(model.sampled)} sampled timed "
        "plans in the box (vertices or extremes, centre, seeded interior points); between the "
        "samples they are not bounded soundly, so SAFE is not claimed for the whole box"]
    fp, err = _fixedpoint(model, max(0.1, deadline - time.monotonic()))
    try:
        answer = fp.query(err())
    except z3.Z3Exception as exc:      # Spacer cancelled at its timeout raises instead of answering unknown
        notes.append(f"solver gave up: {exc} (time limit of {timeout:g} s)")
        return _sampled(model, notes, None)
    if answer == z3.unsat:
        interp = _interpretation(fp.get_answer(), model.predicates)
        invariant = _recheck(model, interp)
        if not invariant.checked:
            notes.append("Spacer's invariant failed the independent re-check")
        elif plan.is_timed:
            return _timed(model, invariant, notes)
        else:
            notes.append("no violation reachable with the sampled requirements (invariant re-checked); "
                         "fix the durations and check the timed plan for a SAFE verdict")
        return _sampled(model, notes, invariant)
    if answer == z3.unknown:
        notes.append(f"solver gave up: {fp.reason_unknown()}")
        return _sampled(model, notes, None)
    return _concretize(analysis, plan, model, notes)


def _timed(model: Model, invariant, notes: list) -> SymbolicOutcome:
    """A timed plan without reachable error: SAFE only if its run also passes what the model does not
    carry (actuator limits, goal, untaken events, Branicky, guards decided by rounding)."""
    outcome = model.outcome
    if outcome.violations:
        notes.append("no dwell violation reachable, but the concrete check of the run found "
                     f"{len(outcome.violations)} violation(s) the timing model does not carry")
        return SymbolicOutcome(UNSAFE, invariant, outcome.violations[0], outcome, tuple(notes))
    if outcome.undecided:
        return SymbolicOutcome(UNKNOWN, invariant, None, outcome, tuple(notes) + outcome.undecided)
    return SymbolicOutcome(SAFE, invariant, None, outcome, tuple(notes))


def _sampled(model: Model, notes: list, invariant) -> SymbolicOutcome:
    """UNSAFE from the first sampled timed plan that violates, else UNKNOWN."""
    for timed, outcome in model.sampled:
        if not outcome.safe:
            values = tuple(sorted((k, iv.lo) for k, iv in timed.durations().items()))
            notes.append("counterexample: a sampled timed plan in the box")
            return SymbolicOutcome(UNSAFE, None, replace(outcome.violations[0], durations=values),
                                   outcome, tuple(notes))
    return SymbolicOutcome(UNKNOWN, invariant, None, model.outcome, tuple(notes))


def _concretize(analysis, plan, model: Model, notes: list) -> SymbolicOutcome:
    """Solve the durations of a violating run and confirm it with the concrete check."""
    import z3

    from verify.timed import concrete_outcome

    solver = z3.Solver()
    solver.add(model.box, z3.Or(model.violations) if model.violations else z3.BoolVal(False))
    if solver.check() != z3.sat:
        notes.append("Spacer found error reachable but no durations were solved")
        return _sampled(model, notes, None)
    found = solver.model()
    values = {key: float(found.eval(model.variables[key], model_completion=True).as_fraction())
              for key in model.names}
    for leg in plan.legs:
        if leg.speed is not None:
            values[leg.key] = leg.length / values[leg.key]
    timed = plan.with_durations(values, within=False)
    _, confirmed = concrete_outcome(analysis, timed)
    if confirmed.safe:
        notes.append(f"symbolic counterexample {values} not confirmed by the concrete check")
        return _sampled(model, notes, None)
    notes.append("counterexample durations: "
                 + ", ".join(f"{k} = {x:.4g}" for k, x in sorted(values.items())))
    counterexample = replace(confirmed.violations[0], durations=tuple(sorted(values.items())))
    return SymbolicOutcome(UNSAFE, None, counterexample, confirmed, tuple(notes))
