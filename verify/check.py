"""``check_trajectory``: the library entry point of the verifier.

Fast for a planner's inner loop: the certificates and gains of a spec are
computed once and kept (per spec object, a few specs at a time), and on disk
across processes (:mod:`verify.cache`).
"""

from __future__ import annotations

import time
from functools import lru_cache
from importlib import metadata
from pathlib import Path

from hybrid.settings import settings_of
from verify.cache import uncertified_modes
from verify.concrete import Analysis, Outcome, worst_abstractions
from verify.errors import VerificationError
from verify.penalties import Tolerance
from verify.result import SAFE, UNKNOWN, UNSAFE, ModeSummary, PenaltySummary, VerificationResult
from verify.synthesis import BUDGET, HORIZON, checked_budget, checked_horizon
from verify.timed import MAX_TICKS, concrete_outcome, no_certificate

__all__ = ["check_trajectory", "analysis_for", "load_inputs"]

_ANALYSES: dict[tuple[int, Tolerance], tuple[object, Analysis]] = {}
_KEEP = 8


def analysis_for(spec, *, tolerance: Tolerance | None = None) -> Analysis:
    """The (cached) :class:`Analysis` of ``spec``.

    Parameters
    ----------
    spec : automata.model.Spec
        Kept per object (the last few specs).
    tolerance : Tolerance, optional
        The settled box (default :class:`verify.penalties.Tolerance`).
    """
    tolerance = tolerance or Tolerance()
    key = (id(spec), tolerance)
    hit = _ANALYSES.get(key)
    if hit is not None and hit[0] is spec:
        return hit[1]
    _check_axes(spec)
    analysis = Analysis.of(spec, tolerance=tolerance)
    if len(_ANALYSES) >= _KEEP:
        _ANALYSES.pop(next(iter(_ANALYSES)))
    _ANALYSES[key] = (spec, analysis)
    return analysis


def _check_axes(spec) -> None:
    """Every design axis is one the runtime's controllers know (x, y, theta).

    Raises
    ------
    SpecError
        Located at ``modes.<name>.design.axes[i]``.
    """
    from automata.errors import SpecError
    from hybrid.control.law import AXIS_INDEX

    for name, mode in spec.automaton.modes.items():
        for i, axis in enumerate(mode.design.axes if mode.design is not None else ()):
            if axis not in AXIS_INDEX:
                raise SpecError(f"unknown design axis {axis!r}; expected one of {', '.join(AXIS_INDEX)}",
                                where=spec.where(f"modes.{name}.design.axes[{i}]"))


def load_inputs(spec, trajectory):
    """Load a spec and a trajectory given as objects or paths; check they fit together.

    Raises
    ------
    SpecError, TrajectoryError, VerificationError
        Located messages for bad files or a spec without the verifier's modes.
    """
    from automata import load_spec
    from hybrid.plan.format import load_trajectory
    from hybrid.plan.trajectory import STATES

    if isinstance(spec, (str, Path)):
        spec = load_spec(spec)
    if isinstance(trajectory, (str, Path)):
        trajectory = load_trajectory(trajectory)
    planner = spec.planner
    if planner is None:
        raise VerificationError("found no planner automaton in the spec; expected a planner: section",
                                where=spec.where("planner"))
    for state in STATES:
        if state not in planner.modes:
            raise VerificationError(f"the trajectory's planner state {state!r} is not a mode of the "
                                    f"spec's planner: found the modes {sorted(planner.modes)}, expected {state!r} "
                                    "among them",
                                    where=spec.where("planner.modes"))
    missing = sorted(planner.events - spec.automaton.events - {"cruise"})
    if missing:
        raise VerificationError(f"found planner events {missing} that are not events of the supervisor; expected "
                                "each planner event on some transition",
                                where=spec.where("transitions"))
    return spec, trajectory


def _reachable(automaton) -> set[str]:
    """Modes reachable from the initial mode along the transitions (guards ignored)."""
    seen, todo = {automaton.initial}, [automaton.initial]
    while todo:
        here = todo.pop()
        for tr in automaton.outgoing(here):
            if tr.target not in seen:
                seen.add(tr.target)
                todo.append(tr.target)
    return seen


def _summaries(analysis: Analysis, outcome) -> tuple[tuple[ModeSummary, ...], tuple[PenaltySummary, ...]]:
    worst = worst_abstractions(analysis, outcome)
    modes = []
    for name, cert in analysis.certificates.items():
        ab, held = worst[name], analysis.sampled[name]
        lo, hi = cert.p_range
        modes.append(ModeSummary(name, lo, hi, cert.residual, cert.rate, cert.modal_rate, ab.penalty,
                                 ab.t_penalty, ab.alpha0, ab.dwell, ab.t_stable, held.rho_p, held.mu))
    rises: dict[tuple[str, str], float] = {}
    for step, act in zip(outcome.trace, outcome.activations[1:]):
        key = (step.source, step.target)
        rises[key] = max(rises.get(key, 0.0), act.abstraction.penalty)
    penalties = tuple(PenaltySummary(p.index, p.source, p.target, p.event, p.gain, p.common_p, p.reason,
                                     rises.get((p.source, p.target), 0.0)) for p in analysis.penalties)
    return tuple(modes), penalties


def _assumptions(analysis, plant: str) -> str:
    """What a SAFE verdict covers and assumes (docs/verification.md, section 6), with this spec's numbers."""
    rate = settings_of(analysis.spec).simulation.control_rate
    worst_mu = max(c.mu for c in analysis.sampled.values())
    return (f"SAFE covers the loop as executed: the runtime's supervisor, controllers and actuator limits, "
            f"held for 1/{rate:g} s, over the nominal {plant} plant, with V_j <= L at every reference change "
            f"and at most {worst_mu:.6g} L between ticks; it assumes the nominal plant (no mass mismatch, slip, "
            "noise or steering lag), this machine's floating-point results for guards decided farther than "
            "1e-9 (relative) from their thresholds, and the plan's durations as given")


@lru_cache(maxsize=1)
def _versions() -> tuple[tuple[str, str], ...]:
    out = []
    for name in ("z3-solver", "control", "numpy"):
        try:
            out.append((name, metadata.version(name)))
        except metadata.PackageNotFoundError:
            out.append((name, "missing"))
    return tuple(out)


def check_trajectory(spec, trajectory, *, symbolic: bool = False, synthesize: bool = False,
                     tolerance: Tolerance | None = None, timeout: float = 10.0,
                     plant: str | None = None, max_ticks: int = MAX_TICKS,
                     horizon: float = HORIZON, synthesis_budget: int = BUDGET) -> VerificationResult:
    """Decide whether a trajectory keeps the switched system stable.

    Parameters
    ----------
    spec : Spec or path
        The supervisor spec (with its planner automaton).
    trajectory : TrajectoryPlan or path
        The plan. A plan with interval durations is checked symbolically.
    symbolic : bool
        Use the z3 model (:mod:`verify.symbolic`) even for a timed plan.
    synthesize : bool
        On UNSAFE, compute the durations that would make it safe (:mod:`verify.synthesis`).
    tolerance : Tolerance, optional
        The settled box (default :class:`verify.penalties.Tolerance`).
    timeout : float
        Wall-clock solver timeout (s) of the symbolic check only; on timeout the verdict is
        UNKNOWN. The synthesis is bounded by ``synthesis_budget`` instead.
    plant : {"kinematic", "dynamic"}, optional
        The nominal plant the loop is run over (default: the spec's ``simulation.plant``,
        else ``kinematic``).
    max_ticks : int
        Largest run (control ticks) a timed plan may need; larger plans are refused before any work.
    horizon : float
        Span (s) above each synthesized minimum duration that the fix's threshold scan proves SAFE at
        every control period (:mod:`verify.synthesis`).
    synthesis_budget : int
        Control ticks the synthesis' trial runs may execute in all (counted, so the fix does not
        depend on the machine's load); when spent the fix says so (the verdict stands).

    Returns
    -------
    VerificationResult

    Examples
    --------
    >>> from verify import check_trajectory                        # doctest: +SKIP
    >>> check_trajectory("specs/field_robot.yaml", "specs/trajectories/straight.yaml").verdict
    'SAFE'
    """
    clock = time.perf_counter()
    horizon, synthesis_budget = checked_horizon(horizon), checked_budget(synthesis_budget)
    spec, plan = load_inputs(spec, trajectory)
    plant = plant or settings_of(spec).simulation.plant
    analysis = analysis_for(spec, tolerance=tolerance)
    timings = [("certificates", time.perf_counter() - clock)]
    symbolic = symbolic or not plan.is_timed
    invariant = None
    notes = [f"mode {name} (controller {kind!r}): no certificate" for name, kind in uncertified_modes(spec).items()]
    blind = {} if not symbolic else {name: kind for name, kind in uncertified_modes(spec).items()
                                     if name in _reachable(spec.automaton)}
    if blind:
        verdict, outcome, counterexample = UNKNOWN, Outcome((), (), ()), None
        notes.extend(no_certificate(name, kind) for name, kind in blind.items())
    elif symbolic:
        from verify.symbolic import check_symbolic

        t0 = time.perf_counter()
        sym = check_symbolic(analysis, plan, timeout=timeout)
        timings.append(("symbolic", time.perf_counter() - t0))
        verdict, invariant, outcome = sym.verdict, sym.invariant, sym.outcome
        notes.extend(sym.notes)
        counterexample = sym.counterexample
    else:
        t0 = time.perf_counter()
        _, outcome = concrete_outcome(analysis, plan, plant=plant, max_ticks=max_ticks)
        timings.append(("concrete", time.perf_counter() - t0))
        counterexample = outcome.violations[0] if outcome.violations else None
        verdict = UNSAFE if outcome.violations else UNKNOWN if outcome.undecided else SAFE
        notes.extend(outcome.undecided)
        notes.extend(outcome.saturated)
        notes.extend(outcome.excused)
    if verdict == SAFE:
        notes.append(_assumptions(analysis, plant))
    fix = None
    if synthesize and verdict == UNSAFE:
        from verify.synthesis import synthesize_fix

        t0 = time.perf_counter()
        fix = synthesize_fix(analysis, plan, plant=plant, horizon=horizon,
                             budget=synthesis_budget)
        timings.append(("synthesis", time.perf_counter() - t0))
    modes, penalties = _summaries(analysis, outcome)
    timings.append(("total", time.perf_counter() - clock))
    return VerificationResult(
        verdict=verdict, method="symbolic" if symbolic else "concrete", spec=spec.source,
        trajectory=plan.source, level=analysis.level, modes=modes, penalties=penalties,
        trace=outcome.trace, counterexample=counterexample, violations=outcome.violations,
        invariant=invariant, fix=fix, timings=tuple(timings), versions=_versions(), notes=tuple(notes))
