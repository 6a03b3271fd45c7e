"""The exact check of a timed trajectory: the executed loop against its certificates.

The run is the runtime's own (:func:`verify.run.nominal_run`), so its switch
ticks and its values of ``V_j`` at the ticks are the ones the robot produces on
the nominal plant. The check carries, through every visit of a mode ``j``, a
bound ``Lambda >= V_j`` built from the mode's sampled-data certificate
(:mod:`verify.sampled`):

1. at the entry tick ``a`` the bound is the run's ``V_j`` there (the penalty of
   the switch, exact); from there ``Lambda_k = V_anchor * envelope(k - anchor) +
   floor``, the certificate's decay of the held linear loop, with ``floor =
   FLOOR * L`` for the rounding of the hold;
2. where the run leaves that envelope (``V_k > Lambda_k``: the nonlinear loop is
   not the certified linear one there -- a saturated actuator, the heading turning
   within a hold, the stop mode's align phase) the bound is re-anchored at the
   run's value: a *departure*; so ``Lambda_k >= V_k`` at every tick, measured,
   not assumed;
3. the three states of the seed's abstraction follow: *entry* at the switch
   tick while ``Lambda > L``, *active* while ``Lambda > L``, *stabilized* once
   ``Lambda <= L`` for the rest of the visit;
4. a switch that consumes a planner event (``start``, ``stop``: a reference
   change) from entry or active is a violation: a :class:`Counterexample` with
   the dwell the certificate still asked for.

A SAFE verdict needs more than settled reference changes (:func:`check_run`):
every actuator limit the supervisor applied falls where the run stays inside
its certificate's envelope for the rest of that visit (the saturated loop
certified on this run), every planner event the supervisor uses is taken, the
robot comes to rest on the goal, Branicky's condition holds on every visit, and
no guard the supervisor tried was decided within rounding of its threshold
(:mod:`verify.margins`; else UNKNOWN).

Branicky's condition is judged up to each visit's certified floor (:mod:`verify.branicky`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from itertools import groupby
from operator import itemgetter

import numpy as np

from hybrid.settings import settings_of
from verify.abstraction import ModeAbstraction
from verify.branicky import branicky_findings, run_rows, visit_floors
from verify.margins import REACH, guard_margins
from verify.penalties import Tolerance, settled_level, transition_penalties
from verify.result import Counterexample, TraceStep

__all__ = ["Analysis", "Outcome", "Activation", "check_run", "worst_abstractions", "FLOOR"]

#: The bound's floor, as a fraction of ``L``: room for the rounding and the hold near zero error.
FLOOR = 1e-3
#: Seconds after an actuator limit in which a departure from the certificate counts against it.
AFTERMATH = 1.0
_WINDOW = 512                 # ticks of the bound computed at once from an anchor, doubling ...
_LONGEST = 1 << 14            # ... up to this many


@dataclass(frozen=True, eq=False)
class Analysis:
    """Everything about a spec the checks reuse: certificates (continuous and held), level, gains.

    Build with :meth:`of`; cheap to reuse across trajectories.
    """

    spec: object
    certificates: dict
    sampled: dict
    level: float
    penalties: tuple
    gains: dict = field(repr=False)

    @classmethod
    def of(cls, spec, *, tolerance: Tolerance | None = None) -> Analysis:
        """Certify every mode of ``spec``, continuous and held at the control period."""
        from verify.cache import spec_certificates
        from verify.sampled import certify_sampled

        certs = spec_certificates(spec)
        dt = settings_of(spec).simulation.control_period
        sampled = {}
        for name, cert in certs.items():
            design = spec.automaton.modes[name].design
            a, b = design.matrices
            sampled[name] = certify_sampled(a, b, cert.gain, cert.lyapunov, dt, mode=name,
                                            where=spec.where(f"modes.{name}.design"))
        level = settled_level(certs, tolerance or Tolerance())
        penalties = transition_penalties(spec, certs)
        gains = {(p.source, p.target): p.gain for p in penalties}
        return cls(spec, certs, sampled, level, penalties, gains)


@dataclass(frozen=True)
class Activation:
    """One visit of a mode: when, why, its entry bound and when its bound settled.

    ``settled`` is the time from which ``Lambda <= L`` held to the end of the visit
    (``inf``: not within the visit, which was left first); ``departures`` counts the
    ticks where the run left the certificate's envelope; ``floor`` is the visit's certified
    floor ``delta_j`` at its last tick (units of ``V``), the tolerance of Branicky's condition.
    """

    time: float
    mode: str
    entry: float
    event: str | None
    abstraction: ModeAbstraction
    settled: float = math.inf
    departures: int = 0
    floor: float = 0.0

    def settled_at(self) -> float:
        """When the bound is back at ``L``: as observed, else as the certificate predicts from entry."""
        return self.settled if math.isfinite(self.settled) else self.time + self.abstraction.dwell


@dataclass(frozen=True)
class Outcome:
    """What the check found on one run.

    ``bounds`` holds ``Lambda`` of the active mode at every tick of the run (after the
    tick's switch); ``undecided`` and ``saturated`` are notes on guards decided within
    rounding and on actuator limits the certified loop absorbed, ``excused`` notes on visits whose
    rise of ``V`` their certified floor covers (and the simulator's diagnostic reports); ``limits`` holds
    ``(time, mode, actuator)`` of the first limit per actuator and visit that the run met
    in motion (wheels turned at rest or by a rest mode's alignment aside), harmful or not.
    """

    trace: tuple[TraceStep, ...]
    violations: tuple[Counterexample, ...]
    activations: tuple[Activation, ...]
    undecided: tuple[str, ...] = ()
    saturated: tuple[str, ...] = ()
    bounds: np.ndarray | None = field(default=None, repr=False)
    limits: tuple[tuple[float, str, str], ...] = ()
    excused: tuple[str, ...] = ()

    @property
    def safe(self) -> bool:
        """No violation (undecided guards aside)."""
        return not self.violations


def worst_abstractions(analysis: Analysis, outcome: Outcome | None = None) -> dict[str, ModeAbstraction]:
    """Per mode the abstraction of its largest activation in ``outcome`` (else: not entered, no penalty)."""
    out = {name: ModeAbstraction(name, analysis.level, 0.0, 0.0) for name in analysis.certificates}
    if outcome is not None:
        for act in outcome.activations:
            if act.abstraction.penalty > out[act.mode].penalty:
                out[act.mode] = act.abstraction
    return out


def _visit_bounds(cert, values: np.ndarray, rows: np.ndarray, closing, level: float) -> tuple[np.ndarray, list[int]]:
    """``Lambda`` along one visit's values of ``V``, and the anchor ticks (the first is 0, the others departures).

    ``rows`` holds the errors ``x`` of the visit's ticks, ``closing`` the left mode's error at the switch
    tick that ends it (the last of ``values``; None for the open last visit). From each anchor the bound is
    the certificate's :meth:`~verify.sampled.SampledCertificate.bound_over` its error, plus the floor;
    where the run exceeds it, the next anchor starts (a departure).
    """
    floor = FLOOR * level
    n = len(values)
    bounds, anchors = np.empty(n), [0]
    anchor, start = 0, 0                       # the present anchor, and the first tick not yet bounded
    while start < n:
        # in windows from the anchor, each twice the last: a departure costs O(window), not O(visit), and
        # the windows' ranges of n (whose tables the certificate keeps) are the same for every anchor
        size = min(_WINDOW << max(0, (start - anchor) // _WINDOW).bit_length(), _LONGEST)
        stop = min(n, start + size)
        ahead = cert.bound_over(_error(rows, closing, anchor), start - anchor, size)[:stop - start] + floor
        if start == anchor:
            ahead[0] = max(ahead[0], float(values[anchor]) + floor)
        over = np.flatnonzero(values[start:stop] > ahead)
        end = start + int(over[0]) if len(over) else stop
        bounds[start:end] = ahead[:end - start]
        if len(over):
            anchor = end
            anchors.append(anchor)
        start = end
    return bounds, anchors


def _error(rows: np.ndarray, closing, k: int) -> np.ndarray:
    """The error at a visit's ``k``-th tick: its row, or past them the closing switch's."""
    return rows[k] if k < len(rows) else np.asarray(closing)


def _raised(analysis, run, along: np.ndarray, exits: dict, found: list, activations: list) -> list[Counterexample]:
    """Planner events raised while the active mode's bound was above ``L`` (the supervisor may take
    them later, when it has settled): a ``dwell`` violation at the raise, unless the switch that
    takes the event is one already."""
    level, out = analysis.level, []
    raised = sorted((t, e) for t, e in run.planner_events if e in analysis.spec.automaton.events)
    for i, (t, event) in enumerate(raised):
        k = run.tick(t)
        mode, bound, error = exits.get(k, (run.modes[k], float(along[k]), run.errors[k]))
        if k == 0 or bound <= level:
            continue
        until = raised[i + 1][0] if i + 1 < len(raised) else math.inf
        if any(v.kind == "dwell" and v.event == event and t - 1e-9 <= v.time < until for v in found):
            continue
        needed = max(run.dt, _ticks_below(analysis.sampled[mode], np.asarray(error), level) * run.dt)
        act = [a for a in activations if a.time <= t + 1e-9 and a.mode == mode][-1]
        out.append(Counterexample(event, float(run.times[k]), mode, "active", needed, act.event, act.time, -1,
                                  (TraceStep(float(run.times[k]), mode, mode, event, bound, "active"),),
                                  detail=f"the planner raised {event} at t = {float(run.times[k]):.3f} s with "
                                  f"{mode} still active"))
    return out


def _ticks_below(cert, x: np.ndarray, level: float) -> int:
    """Ticks from a state with error ``x`` until the certificate's bound is at most ``level``."""
    target = level * (1.0 - FLOOR)
    horizon = 256
    while horizon <= 1 << 22:
        below = np.flatnonzero(cert.bound_over(x, 0, horizon) <= target)
        if len(below):
            return int(below[0])
        horizon *= 4
    return cert.ticks_to(target / max(float(x @ cert.lyapunov @ x), 1e-300))


def _undecided(run) -> tuple[str, ...]:
    """Notes on guards the supervisor tried within :data:`REACH` of a threshold."""
    by_transition: dict[int, tuple] = {}    # per transition: its groups' first decisions and sizes, valuations
    first = 0
    # consecutive ticks mostly try the same transitions: read each group's valuations once for all of them
    for tried, decisions in groupby(run.decisions, key=itemgetter(1)):
        rows = list(map(itemgetter(2), decisions))
        start, first = first, first + len(rows)
        checked = [tr for tr in tried if tr.guard is not None and tr.guard.tree is not None]
        if not checked:
            continue
        names = {name for tr in checked for name in tr.guard.variables}
        columns = {name: np.fromiter(map(itemgetter(name), rows), dtype=float, count=len(rows)) for name in names}
        for tr in checked:
            entry = by_transition.setdefault(tr.index, (tr, [], [], []))
            entry[1].append(start)
            entry[2].append(len(rows))
            entry[3].append(columns)
    notes = []
    joined: dict[str, np.ndarray] = {}       # the columns of the last transition's groups, for the next one's
    last: list[int] = []
    for index, (tr, starts, sizes, chunks) in sorted(by_transition.items()):
        if starts != last:
            joined, last = {}, starts
        for name in tr.guard.variables:
            if name not in joined:
                joined[name] = np.concatenate([c[name] for c in chunks])
        values = {name: joined[name] for name in tr.guard.variables}
        margin = guard_margins(tr.guard.tree, values, sum(sizes))
        close = np.flatnonzero(margin < REACH)
        if len(close):
            k = int(close[0])
            ends = np.cumsum(sizes)
            g = int(np.searchsorted(ends, k, side="right"))         # the group of the k-th valuation
            t = run.decisions[starts[g] + k - (int(ends[g - 1]) if g else 0)][0]
            notes.append(f"guard {tr.guard.text!r} of transition {index} ({tr.source} -> {tr.target}, "
                         f"{tr.where}) was decided within {margin[k]:.2g} (relative) of its threshold at "
                         f"t = {t:.3f} s: another machine's rounding may switch on another tick")
    return tuple(notes)


def _limits(spec, run, visit_of, departed) -> tuple[list[Counterexample], list[str], list[tuple]]:
    """Actuator limits the run met: violations where the loop left its certificate within
    :data:`AFTERMATH` s after the limit (same visit), else notes; and ``(time, mode, actuator)`` of the
    first limit per actuator and visit met in motion. A steering limit met at rest,
    or by a rest mode (``start``, ``stop``: turning the wheels toward the next motion is part of
    their law, :func:`hybrid.control.mode_reference.reference_kind`), is a note: the run carries its delay."""
    from hybrid.control.mode_reference import reference_kind

    tracking = {name for name, mode in spec.automaton.modes.items() if reference_kind(mode) == "trajectory"}
    out: list[Counterexample] = []
    notes: list[str] = []
    reported: set[tuple[str, int]] = set()
    noted: set[tuple[str, int]] = set()
    met: dict[tuple[str, int], tuple[float, str, str]] = {}
    window = max(1, int(round(AFTERMATH / run.dt)))
    for t, mode, limit, moving in run.saturation:
        k = run.tick(t)
        key = (limit.actuator, visit_of[k])
        at_rest = limit.actuator in ("steering_rate", "wheel_angle_step") and (not moving or mode not in tracking)
        end = min(len(visit_of), k + 1 + window)
        harmful = not at_rest and bool((departed[k + 1:end] & (visit_of[k + 1:end] == visit_of[k])).any())
        if not at_rest:
            met.setdefault(key, (t, mode, limit.actuator))
        if key in (reported if harmful else noted):
            continue
        (reported if harmful else noted).add(key)
        text = (f"{limit.actuator} limit in {mode} at t = {t:.3f} s"
                + (f" (wheel {limit.wheel + 1})" if limit.wheel is not None else "")
                + f": demanded {limit.demanded:.4g}, allowed {limit.allowed:.4g}")
        if not harmful:
            notes.append(text + ("; wheels turned at rest or by a rest mode's alignment" if at_rest else
                                 "; the run stayed inside the certificate's envelope afterwards"))
            continue
        out.append(Counterexample("saturation", t, mode, "active", 0.0, None, t, -1, kind="actuator",
                                  actuator=limit.actuator, wheel=limit.wheel, demanded=limit.demanded,
                                  allowed=limit.allowed,
                                  detail=text + f" (robot.limits.{limit.actuator}); the saturated loop left "
                                  f"its certificate's envelope within {AFTERMATH:g} s"))
    return out, notes, sorted(met.values())


def _vacuous(analysis, run) -> list[Counterexample]:
    """No SAFE without the goal: untaken planner events, a run that does not end at rest on the goal."""
    from hybrid.outcome import goal_errors, untaken_events

    spec = analysis.spec
    simulation = settings_of(spec).simulation
    out = []
    for miss in untaken_events(run.times, run.planner_events, run.switches, spec.automaton.events):
        out.append(Counterexample(miss["event"], miss["time"], run.modes[run.tick(miss["time"])], "", 0.0,
                                  None, miss["time"], -1, kind="untaken",
                                  detail=f"the supervisor never took the planner's {miss['event']} at t = "
                                  f"{miss['time']:.3f} s (its guard stayed false before the next event)"))
    position, heading = goal_errors(run.goal, run.final_pose)
    tol = simulation.goal_tolerance
    end = float(run.times[-1])
    if not run.completed or position > tol["position"] or heading > tol["heading"]:
        why = "did not come to rest in a stop mode" if not run.completed else "stopped off the goal"
        out.append(Counterexample("goal", end, run.modes[-1], "", 0.0, None, end, -1, kind="goal",
                                  detail=f"the robot {why}: final position error {position:.4g} m "
                                  f"(tolerance {tol['position']:g}), heading {heading:.4g} rad "
                                  f"(tolerance {tol['heading']:g}) at t = {end:.3f} s"))
    return out


def check_run(analysis: Analysis, run) -> Outcome:
    """Judge one :class:`~verify.run.NominalRun`: trace, violations, activations.

    Parameters
    ----------
    analysis : Analysis
    run : verify.run.NominalRun
    """
    from hybrid.outcome import visits

    level, dt = analysis.level, run.dt
    runs = visits(run.times, run.initial, run.switches)
    n = len(run.times)
    visit_of = np.zeros(n, dtype=int)
    departed = np.zeros(n, dtype=bool)
    along = np.empty(n)
    exits: dict[int, tuple] = {}            # switch tick -> (left mode, its bound there, its error there)
    trace, violations, activations = [], [], []
    rows = run_rows(run, runs)
    floors = visit_floors(analysis, runs, rows)
    for index, visit in enumerate(runs):
        mode, a, b = visit["mode"], visit["entry"], visit["exit"]
        switch_out = run.switches[index] if b is not None else None
        end = b if b is not None else n
        values, closing = run.lyapunov[a:end], None
        if switch_out is not None:                      # the left mode's V at the switch tick closes the visit
            values = np.append(values, switch_out.lyapunov_before)
            closing = switch_out.error_before
        visit_of[a:end] = index
        cert = analysis.sampled[mode]
        bounds, anchors = _visit_bounds(cert, values, rows[index], closing, level)
        along[a:end] = bounds[:end - a]
        moved = anchors[1:]
        departed[[a + k for k in moved if k < end - a]] = True
        above = np.flatnonzero(bounds > level)
        first = int(above[-1]) + 1 if len(above) else 0           # Lambda <= L from here to the visit's end
        settled = float(run.times[a]) + first * dt if first < len(values) else math.inf
        entry = float(bounds[0])
        dwell = (settled - float(run.times[a]) if math.isfinite(settled)
                 else _ticks_below(cert, _error(rows[index], closing, 0), level) * dt)
        cause = run.switches[index - 1] if index > 0 else None
        act = Activation(float(run.times[a]), mode, entry, cause.event if cause else None,
                         ModeAbstraction(mode, level, max(0.0, entry - level), max(0.0, dwell)),
                         settled, len(moved), floors[index])
        activations.append(act)
        if cause is not None:
            trace.append(TraceStep(cause.time, cause.source, mode, cause.event, entry,
                                   "stabilized" if entry <= level else "entry"))
        if switch_out is not None:
            exits[b] = (mode, float(bounds[-1]), np.asarray(closing))
        if switch_out is not None and switch_out.event is not None and bounds[-1] > level:
            state = "entry" if b == a else "active"
            needed = max(dt, _ticks_below(cert, _error(rows[index], closing, anchors[-1]), level) * dt
                         - (len(values) - 1 - anchors[-1]) * dt)
            step = TraceStep(switch_out.time, mode, switch_out.target, switch_out.event, float(bounds[-1]), state)
            violations.append(Counterexample(switch_out.event, switch_out.time, mode, state, needed,
                                             act.event, act.time, switch_out.transition,
                                             tuple(trace) + (step,)))
    violations.extend(_raised(analysis, run, along, exits, violations, activations))
    limits, saturated, met = _limits(analysis.spec, run, visit_of, departed)
    violations.extend(limits)
    violations.extend(_vacuous(analysis, run))
    broken, excused = branicky_findings(analysis, run, runs, floors)
    violations.extend(broken)
    violations.sort(key=lambda v: v.time)
    return Outcome(tuple(trace), tuple(violations), tuple(activations), _undecided(run), tuple(saturated), along,
                   tuple(met), excused)
