"""Synthesis: the smallest rests and drives that make a trajectory safe, checked as a threshold.

Each violation of the concrete check names the durations that govern it, as
*knobs* tried in turn; a knob raises its durations by one parameter ``x``
(a rest by ``x`` s, leg times by the factor ``1 + x``, speeds divided by it):

* a ``start`` too early after a stop (``dwell``): the rest at that waypoint (until
  that start is taken, and taken from a settled stop);
* a ``stop`` too early after a start (``dwell``): the last leg of that drive, else
  every leg of the drive (the mode left the certificate's envelope earlier on);
* an actuator limit that broke the certificate (``actuator``): the leg under way
  (its largest speed, its shortest time, inside the limits), else every leg of
  the drive by one common factor; the violation counts as gone when that actuator
  breaks no certificate in that drive any more;
* an untaken event, a missed goal or Branicky's condition: no duration is
  changed (the fix is in the spec or the plan's geometry); the :class:`Fix`
  says so, as it does when a knob at its largest value (60 s more rest, 8 times
  slower) still leaves the violation (an actuator demand that the feedback on a
  start offset or a tracking error makes, not the plan's speed).

A knob's search is a few runs of the loop: from a first guess (the dwell still
needed; the demanded over the allowed value) it doubles until the violation is
gone, then bisects to one control period (rests) or 0.5 % (legs). Violations are
repaired in time order until the check passes. The result is then checked as a
threshold: along each raised knob, every duration from its minimum ``r*`` up to
``r* + horizon`` (a rest's seconds; the constant-speed time of its legs), on the
grid of the control period, must be SAFE; where one is not, ``r*`` moves past it
and the scans repeat until none moves. Then all raised durations together,
lengthened by the factors of :data:`JOINT` (5 % steps up to 40 %: rests and leg
times multiplied, leg speeds divided), must be SAFE too; past an UNSAFE factor
every raised duration moves to the next SAFE factor and both scans repeat. The
:class:`Fix` reports ``r*`` and the SAFE set found (between the points scanned the
verdict is not claimed: the SAFE set of a switched loop need not be monotone).

The search is bounded by a budget of work, not of time: the control ticks its
trial runs execute, in all (:data:`BUDGET` by default). A run that takes the
count past it ends the search with a located error (the :class:`Fix` says the
synthesis failed), so the fix, its runs and its ticks are a function of the
inputs alone, whatever the machine's load; there is no wall-clock stop.
"""

from __future__ import annotations

import bisect
import dataclasses
import math
import re
from dataclasses import dataclass

from automata.errors import HybridctlError
from verify.errors import VerificationError
from verify.result import Fix

__all__ = ["synthesize_fix", "checked_horizon", "checked_budget", "HORIZON", "BUDGET", "JOINT"]

#: Default span (s) above each synthesized minimum that the threshold scan covers.
HORIZON = 0.2
#: Factors of the joint scan: every raised duration lengthened together by each of them.
JOINT = tuple(1.0 + 0.05 * k for k in range(1, 9))
#: The search lengthens a rest by at most this (s), a drive by at most this factor.
MOST_REST, MOST_SLOWDOWN = 60.0, 8.0
#: Default synthesis budget: control ticks of the loop the search's trial runs may execute in all.
BUDGET = 1_000_000
_ROUNDS, _SCANS = 24, 4
_LEG_RESOLUTION = 0.005


def checked_horizon(horizon) -> float:
    """``horizon`` (s) as a float, if it is a finite span from 0 to :data:`MOST_REST`.

    Raises
    ------
    VerificationError
        Located at ``horizon``: found vs expected.
    """
    if isinstance(horizon, bool) or not isinstance(horizon, (int, float)) \
            or not (math.isfinite(horizon) and 0.0 <= horizon <= MOST_REST):
        raise VerificationError(f"found {horizon!r}; expected a span from 0 to {MOST_REST:g} s above each "
                                "synthesized minimum", where="horizon")
    return float(horizon)


def checked_budget(budget) -> int:
    """``budget`` (control ticks) as an int, if it is a positive integer.

    Raises
    ------
    VerificationError
        Located at ``synthesis_budget``: found vs expected.
    """
    if isinstance(budget, bool) or not isinstance(budget, int) or budget < 1:
        raise VerificationError(f"found {budget!r}; expected a positive number of control ticks for the "
                                "synthesis' trial runs", where="synthesis_budget")
    return budget


@dataclass(frozen=True)
class _Knob:
    """Durations raised together by one parameter; ``what`` names them in messages."""

    keys: tuple[str, ...]
    rest: bool
    what: str


class _Unfixable(Exception):
    """No knob of a violation removes it: the reason."""


class _Search:
    """The durations being repaired and the concrete check of each trial (each one run once), with the
    control ticks the trial runs executed counted against the budget."""

    def __init__(self, analysis, plan, plant: str, budget: int) -> None:
        from verify.timed import concrete_outcome

        self.analysis, self.plan, self.plant = analysis, plan, plant
        self.budget, self.ticks = budget, 0
        self.check = concrete_outcome
        self.dt = analysis.sampled[next(iter(analysis.sampled))].period
        self.values = {key: iv.lo for key, iv in plan.durations().items()}
        self.legs = {leg.key: leg for leg in plan.legs}
        self.timed = plan.with_durations(self.values, within=False)
        self.runs = 0
        self._known: dict[tuple, tuple] = {}

    def outcome(self, values):
        """``(timed plan, outcome)`` of the plan with ``values`` (run once); a located error when the run
        takes the ticks executed past the budget."""
        key = _frozen(values)
        if key in self._known:
            return self._known[key]
        try:
            timed = self.plan.with_durations(values, within=False)
        except ValueError as exc:
            raise VerificationError(f"found no valid trial plan ({exc}); expected durations the plan "
                                    "accepts", where=self.plan.source) from None
        schedule, outcome = self.check(self.analysis, timed, plant=self.plant)
        self.runs += 1
        self.ticks += round(schedule.duration / schedule.dt) + 1
        if self.ticks > self.budget:
            raise VerificationError(f"found the synthesis budget of {self.budget} control ticks spent after "
                                    f"{self.runs} trial runs ({self.ticks} ticks); expected a larger budget "
                                    "(--synthesis-budget) for the search", where=self.plan.source)
        self._known[key] = timed, outcome
        return self._known[key]

    def safe(self, values) -> bool:
        """The verdict of the plan with ``values``."""
        return self.outcome(values)[1].safe

    def scaled(self, knob: _Knob, x: float) -> dict[str, float]:
        """The values with the knob's durations raised by ``x`` (rests: seconds; legs: a factor ``1 + x``)."""
        out = dict(self.values)
        for key in knob.keys:
            value = self.values[key]
            out[key] = value + x if knob.rest else value * (1.0 + x) if self.legs[key].time is not None \
                else value / (1.0 + x)
        return out

    def duration(self, knob: _Knob, values=None) -> float:
        """The knob's duration: the rest (s), or the constant-speed time of its legs."""
        values = self.values if values is None else values
        if knob.rest:
            return values[knob.keys[0]]
        return sum(values[k] if self.legs[k].time is not None else self.legs[k].length / values[k]
                   for k in knob.keys)

    def at_duration(self, knob: _Knob, duration: float) -> float:
        """The ``x`` of :meth:`scaled` that gives the knob ``duration``."""
        now = self.duration(knob)
        return duration - now if knob.rest else duration / now - 1.0


def _frozen(values) -> tuple:
    """A key for a trial's values, blind to rounding (a duration reached by two computations)."""
    return tuple(sorted((key, float(f"{value:.10g}")) for key, value in values.items()))


def _event_index(timed, violation) -> int:
    """Index in ``timed.events()`` of the planner event a violation took (the last raised before it)."""
    return max(k for k, (t, e) in enumerate(timed.events()) if e == violation.event and t <= violation.time + 1e-6)


def _drive_at(timed, t: float) -> int | None:
    """The driving segment under way at ``t``: its startup began at or before ``t`` (the rest after it
    belongs to it); None during the first rest."""
    starts = [t0 for t0, phase in timed.schedule() if phase.state == "startup"]
    index = bisect.bisect_right(starts, t + 1e-9) - 1
    return index if index >= 0 else None


def _leg_at(timed, segment: int, t: float) -> int:
    """The leg of ``segment`` under way at ``t`` (its last one in the deceleration and the rest)."""
    first, last = timed.segments[segment]
    end = [t0 for t0, phase in timed.schedule() if phase.state == "startup"][segment]
    for k in range(first, last - 1):
        end += timed.leg_duration(k).lo
        if t < end - 1e-9:
            return k
    return last - 1


def _drive_knobs(timed, segment: int, leg: int) -> list[_Knob]:
    """A leg of a drive alone, then every leg of that drive."""
    first, last = timed.segments[segment]
    one = _Knob((timed.legs[leg].key,), False, f"leg {timed.legs[leg].key}")
    if last - first == 1:
        return [one]
    every = tuple(leg.key for leg in timed.legs[first:last])
    return [one, _Knob(every, False, f"the drive {_listed(every)}")]


def _knobs(search: _Search, violation) -> tuple[list[_Knob], list]:
    """The knobs that may remove ``violation``, and the tests that it is still there in a trial (for an
    actuator: first that limit met at all in that drive, so that the fix stays inside the limits, then
    the limit breaking the certificate there)."""
    timed = search.timed
    if violation.kind == "dwell":
        index = _event_index(timed, violation)
        phase = timed.schedule()[index][1]                  # the phase the event ends

        def early(trial) -> bool:
            trial_timed, outcome = trial
            return any(v.kind in ("dwell", "untaken") and v.event == violation.event
                       and _event_index(trial_timed, v) == index for v in outcome.violations)

        if phase.state == "stop":
            key = f"waypoints[{phase.waypoint}].stop"
            return ([_Knob((key,), True, f"the rest {key}")] if key in search.values else []), [early]
        if phase.state != "constant_speed":
            return [], [early]
        ending = next(s for s, (_, last) in enumerate(timed.segments) if last == phase.waypoint)
        return _drive_knobs(timed, ending, timed.segments[ending][1] - 1), [early]
    if violation.kind == "actuator":
        segment = _drive_at(timed, violation.time)

        def limited(trial) -> bool:
            trial_timed, outcome = trial
            return any(actuator == violation.actuator and _drive_at(trial_timed, t) == segment
                       for t, _, actuator in outcome.limits)

        def harmful(trial) -> bool:
            trial_timed, outcome = trial
            return any(v.kind == "actuator" and v.actuator == violation.actuator
                       and _drive_at(trial_timed, v.time) == segment for v in outcome.violations)

        if segment is None:
            return [], [harmful]
        return _drive_knobs(timed, segment, _leg_at(timed, segment, violation.time)), [limited, harmful]
    return [], []


def _minimum(search: _Search, knob: _Knob, still, guess: float, resolution: float | None = None, *,
             probe: bool = False, bisect: bool = True):
    """The least ``x`` (to ``resolution``: by default one control period of a rest, 0.5 % of legs) that
    removes the violation, found by doubling from ``guess`` and bisection, or None; and the last trial.
    ``probe``: first try the largest ``x`` (one run to learn that the knob cannot do it); ``bisect``
    False: the first ``x`` doubling finds."""
    most = MOST_REST if knob.rest else MOST_SLOWDOWN - 1.0
    if resolution is None:
        resolution = search.dt if knob.rest else max(_LEG_RESOLUTION, search.dt / search.duration(knob))
    if probe:
        trial = search.outcome(search.scaled(knob, most))
        if still(trial):
            return None, trial
    low, high = 0.0, min(max(guess, resolution), most)
    trial = search.outcome(search.scaled(knob, high))
    while still(trial):
        if high >= most:
            return None, trial
        low, high = high, min(2.0 * high, most)
        trial = search.outcome(search.scaled(knob, high))
    while bisect and high - low > resolution:
        mid = 0.5 * (low + high)
        if still(search.outcome(search.scaled(knob, mid))):
            low = mid
        else:
            high = mid
    return high, trial


def _guess(search: _Search, knob: _Knob, violation) -> float:
    """A first ``x``: the dwell still needed (a rest's seconds, a leg's share), or the slowdown that brings
    the demand to the limit."""
    if violation.kind == "actuator":
        return abs(violation.demanded) / max(abs(violation.allowed), 1e-12) * 1.01 - 1.0
    needed = max(violation.needed, search.dt)
    return needed if knob.rest else (needed + search.dt) / search.duration(knob)


def _unfixable(search: _Search, knob: _Knob, violation, trial) -> str:
    """Why the largest value of the last knob tried still leaves the violation."""
    limit = f"{MOST_REST:g} s longer" if knob.rest else f"{MOST_SLOWDOWN:g} times slower"
    if violation.kind != "actuator":
        left = next((v for v in trial[1].violations if v.event == violation.event
                     and v.kind in ("dwell", "untaken")), violation)
        return f"with {knob.what} {limit} the {violation.event} is still early: {left.describe()}"
    left = next(v for v in trial[1].violations if v.kind == "actuator" and v.actuator == violation.actuator
                and _drive_at(trial[0], v.time) == _drive_at(search.timed, violation.time))
    x, y, heading = search.plan.start_pose
    first = search.plan.waypoints[0]
    offset = math.hypot(first.x - x, first.y - y)
    source = (f"the feedback on the start offset ({offset:.3g} m from waypoints[0])"
              if _drive_at(search.timed, violation.time) == 0 and offset > 1e-9 else
              "the feedback on the tracking error")
    return (f"with {knob.what} {limit}, {left.actuator} still demands {left.demanded:.4g} (allowed "
            f"{left.allowed:.4g}) in {left.mode} at t = {left.time:.3f} s: {source} demands it, not the plan's speed")


def _repair(search: _Search, violation) -> list[_Knob] | None:
    """Raise the knobs of ``violation`` until it is gone: the knob that did; None if the violation has none.

    Raises
    ------
    _Unfixable
        When every knob at its largest value still leaves the violation.
    """
    knobs, tests = _knobs(search, violation)
    if not knobs:
        return None
    for knob in knobs:
        for still in tests:
            x, trial = _minimum(search, knob, still, _guess(search, knob, violation), probe=knob is not knobs[-1])
            if x is not None:
                search.values = search.scaled(knob, x)
                return [knob]
            if tests[-1](trial):               # the largest value still breaks the certificate: next knob
                break
    raise _Unfixable(_unfixable(search, knobs[-1], violation, trial))


def _listed(keys) -> str:
    """Duration keys for a message: all of a few, the first three and the count of many."""
    keys = sorted(keys, key=lambda k: [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", k)])
    shown = ", ".join(keys if len(keys) <= 4 else keys[:3])
    return f"[{shown}]" if len(keys) <= 4 else f"[{shown}, ... ({len(keys)} in all)]"


def _scan(search: _Search, knob: _Knob, steps: int) -> tuple[bool, float]:
    """Scan the knob's duration from its value up ``steps`` control periods; past an UNSAFE point, ``r*``
    moves to a SAFE one above it (found by doubling the step, away from the band's edge) and the scan
    starts again: ``(moved, r*)``."""
    dt, moved = search.dt, False
    for _ in range(_SCANS):
        base = search.duration(knob)
        bad = next((j for j in range(steps + 1)
                    if not search.safe(search.scaled(knob, search.at_duration(knob, base + j * dt)))), None)
        if bad is None:
            return moved, base
        search.values, moved = search.scaled(knob, search.at_duration(knob, base + bad * dt)), True
        step = search.at_duration(knob, search.duration(knob) + dt)
        x, _ = _minimum(search, knob, lambda trial: not trial[1].safe, step, step, bisect=False)
        if x is None:
            break
        search.values = search.scaled(knob, x)
    raise VerificationError(f"{_listed(knob.keys)}: found no threshold within {_SCANS} scans; expected a duration "
                            "from which on every longer one is SAFE", where=search.plan.source)


def _threshold(search: _Search, knobs: list[_Knob], horizon: float) -> list[str]:
    """Scan every raised knob ``r*`` .. ``r* + horizon`` on the control grid until no ``r*`` moves, then all
    raised durations together by the factors of :data:`JOINT`; past an UNSAFE factor every raised
    duration moves to the next SAFE one and both scans repeat."""
    steps = max(1, int(math.ceil(horizon / search.dt)))
    for _ in range(_SCANS):
        for _ in range(_SCANS):
            found = [_scan(search, knob, steps) for knob in knobs]
            if not any(moved for moved, _ in found):
                break
        else:
            raise VerificationError(f"found the thresholds of {len(knobs)} knobs still moving after {_SCANS} "
                                    "rounds of scans; expected durations from which on every longer one is SAFE",
                                    where=search.plan.source)
        bad = next((f for f in JOINT if not search.safe(_jointly(search, knobs, f))), None)
        if bad is None:
            break
        above = next((f for f in JOINT if f > bad and search.safe(_jointly(search, knobs, f))), None)
        if above is None:
            raise VerificationError(f"found every raised duration lengthened together by {bad:.2f} UNSAFE and no "
                                    f"factor up to {JOINT[-1]:.2f} above it SAFE; expected durations from which on "
                                    "longer ones are SAFE", where=search.plan.source)
        search.values = _jointly(search, knobs, above)
    else:
        raise VerificationError(f"found the raised durations still moving after {_SCANS} joint scans; expected "
                                "durations from which on longer ones are SAFE", where=search.plan.source)
    notes = [(f"{knob.keys[0]}: SAFE" if len(knob.keys) == 1 else f"{_listed(knob.keys)} slowed together: SAFE")
             + f" at every {search.dt:g} s of {'rest' if knob.rest else 'leg time'} from {base:.3f} s to "
             f"{base + steps * search.dt:.3f} s"
             for knob, (_, base) in zip(knobs, found)]
    return notes + [f"all raised durations lengthened together by {JOINT[0]:.2f} to {JOINT[-1]:.2f} (steps of "
                    f"{JOINT[1] - JOINT[0]:.2f}): SAFE"]


def _jointly(search: _Search, knobs: list[_Knob], factor: float) -> dict[str, float]:
    """The values with every raised duration lengthened by ``factor`` (rests and leg times multiplied, leg
    speeds divided)."""
    out = dict(search.values)
    for knob in knobs:
        for key in knob.keys:
            value = search.values[key]
            out[key] = value / factor if not knob.rest and search.legs[key].time is None else value * factor
    return out


def _after(search: _Search, knobs: list[_Knob]) -> str:
    """What was raised before a violation no duration fixes."""
    keys = [key for knob in knobs for key in knob.keys]
    return f" (met after raising {_listed(set(keys))})" if keys else ""


def synthesize_fix(analysis, plan, *, plant: str = "kinematic", horizon: float = HORIZON,
                   budget: int = BUDGET) -> Fix:
    """The smallest rests and drives that make ``plan`` SAFE, checked as a threshold.

    Parameters
    ----------
    analysis : verify.concrete.Analysis
    plan : hybrid.plan.trajectory.TrajectoryPlan
        A timed plan (intervals take their ``lo``).
    plant : {"kinematic", "dynamic"}
        The nominal plant of the concrete check.
    horizon : float
        Span (s) above each synthesized minimum duration that must be SAFE on the control grid.
    budget : int
        Control ticks the trial runs of the search may execute in all (counted, not timed:
        the answer does not depend on the machine's load); a run that takes the count past
        it ends the search and the :class:`Fix` says the synthesis failed on the budget.

    Returns
    -------
    Fix
        The changed durations, the minimum rest and constant-speed durations among them,
        the dwell per mode in the fixed plan, and what the threshold scan found (or why no
        duration fixes the violation).
    """
    horizon, budget = checked_horizon(horizon), checked_budget(budget)
    search = _Search(analysis, plan, plant, budget)
    fix = _search_fix(search, horizon)
    return dataclasses.replace(fix, runs=search.runs, ticks=search.ticks)


def _used(search: _Search) -> str:
    """How much of the budget the search used."""
    share = 100.0 * search.ticks / search.budget
    return f"{search.runs} runs of the loop: {search.ticks} control ticks, {share:.3g} % of the synthesis budget of " \
        f"{search.budget}"


def _search_fix(search: _Search, horizon: float) -> Fix:
    """The :class:`Fix` of :func:`synthesize_fix` (its ``runs`` and ``ticks`` left 0)."""
    plan, knobs = search.plan, list[_Knob]()
    try:
        for _ in range(_ROUNDS):
            timed, outcome = search.outcome(search.values)
            search.timed = timed
            if outcome.safe:
                break
            violation = outcome.violations[0]
            repaired = _repair(search, violation)
            if repaired is None:
                return Fix((), 0.0, 0.0, (), f"no duration fixes the {violation.kind} violation: "
                           f"{violation.describe()}" + _after(search, knobs) + f" ({_used(search)})")
            knobs.extend(k for k in repaired if k not in knobs)
        else:
            raise VerificationError(f"found no safe durations within {_ROUNDS} repairs; expected a plan that "
                                    "longer rests or slower drives make safe", where=plan.source)
        notes = _threshold(search, knobs, horizon)
        timed, outcome = search.outcome(search.values)
    except _Unfixable as exc:
        return Fix((), 0.0, 0.0, (), f"no duration fixes the {violation.kind} violation at t = "
                   f"{violation.time:.3f} s: {exc}" + _after(search, knobs) + f" ({_used(search)})")
    except HybridctlError as exc:
        return Fix((), 0.0, 0.0, (), f"synthesis failed: {exc}")
    changed = {key: knob.rest for knob in knobs for key in knob.keys}
    rests = [search.values[k] for k, rest in changed.items() if rest]
    segments = {s for k, rest in changed.items() if not rest
                for s, (first, last) in enumerate(timed.segments)
                if any(leg.key == k for leg in timed.legs[first:last])}
    drives = [timed.cruise_duration(s).lo for s in segments]
    dwells: dict[str, float] = {}
    for act in outcome.activations:
        if math.isfinite(act.abstraction.dwell):
            dwells[act.mode] = max(dwells.get(act.mode, 0.0), act.abstraction.dwell)
    return Fix(tuple(sorted((k, search.values[k]) for k in changed)), max(rests, default=0.0),
               max(drives, default=0.0), tuple(sorted(dwells.items())),
               "; ".join(notes) + f" ({_used(search)})")
