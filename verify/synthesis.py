"""Synthesis: the smallest rests and drives that make a trajectory safe.

Each violation of the concrete check names a planner event that came too
early and how much more dwell the active mode needed:

* a ``start`` too early after a stop: the rest at that waypoint is too short.
  The stop's penalty does not depend on the rest, and lengthening the rest
  delays the start by the same amount, so the minimum rest is the present rest
  plus the missing dwell (closed form, then confirmed by a re-check);
* a ``stop`` too early after a start: the drive of that segment is too short.
  Lengthening its last leg also slows it and moves the guard switches, so the
  minimum leg duration is found by bisection (to 0.5 %) between the present one
  (unsafe) and the first safe one found by adding the missing dwell.

Violations are repaired in time order until the check passes. The result is
verified: SAFE with the synthesized values, and UNSAFE with each of them 10 %
below (rests: 10 % less rest; drives: a 10 % shorter constant-speed phase).
"""

from __future__ import annotations

from verify.result import Fix

__all__ = ["synthesize_fix"]

_BISECT = 0.005
_ROUNDS = 40


def _retimed(plan, values):
    """A timed copy of ``plan`` with the given durations, also outside the plan's intervals."""
    return plan.with_durations(values, within=False)


def _outcome(analysis, plan, values):
    """``(timed plan, outcome of its concrete walk)``."""
    from verify.check import concrete_outcome

    timed = _retimed(plan, values)
    return timed, concrete_outcome(analysis, timed)[1]


def _event_index(timed, violation) -> int:
    events = timed.events()
    best = [k for k, (t, e) in enumerate(events) if e == violation.event and t <= violation.time + 1e-6]
    return best[-1]


def _violates(timed, outcome, index: int) -> bool:
    return any(_event_index(timed, v) == index for v in outcome.violations)


def _knob(timed, index: int) -> tuple[str, str, int]:
    """``(key, kind, segment)`` of the duration that delays event ``index``."""
    timeline = timed.schedule()
    phase = timeline[index][1]                      # the phase the event ends
    if phase.state == "stop":
        return f"waypoints[{phase.waypoint}].stop", "rest", -1
    segment = next(s for s, (first, last) in enumerate(timed.segments) if last == phase.waypoint)
    leg = timed.legs[timed.segments[segment][1] - 1]
    return leg.key, "drive", segment


def _leg_convert(timed, key: str, x: float) -> float:
    """A leg's duration from its value (``time`` or ``speed``), and back: the map is its own inverse."""
    leg = next(leg for leg in timed.legs if leg.key == key)
    return x if leg.time is not None else leg.length / x


def _repair(analysis, plan, values, violation):
    timed = _retimed(plan, values)
    index = _event_index(timed, violation)
    key, kind, segment = _knob(timed, index)
    if kind == "rest":
        trial = dict(values, **{key: values[key] + violation.needed + 1e-6})
        while _violates(*_outcome(analysis, plan, trial), index):
            trial[key] += 0.01
        return trial, key, kind, segment
    low = _leg_convert(timed, key, values[key])
    high = low + violation.needed
    while True:
        trial = dict(values, **{key: _leg_convert(timed, key, high)})
        if not _violates(*_outcome(analysis, plan, trial), index):
            break
        low, high = high, high + max(violation.needed, 0.05)
    while high - low > _BISECT * high:
        mid = 0.5 * (low + high)
        trial = dict(values, **{key: _leg_convert(timed, key, mid)})
        low, high = (low, mid) if not _violates(*_outcome(analysis, plan, trial), index) else (mid, high)
    return dict(values, **{key: _leg_convert(timed, key, high)}), key, kind, segment


def _minimal_durations(analysis, plan):
    """Repair the violations of a timed plan in time order.

    Returns
    -------
    values : dict
        Every duration key of the plan (:meth:`TrajectoryPlan.durations`) with its value.
    changed : dict
        ``key -> (kind, segment)`` of the durations that were raised.
    timed, outcome
        The timed plan of ``values`` and its (safe) concrete walk.
    """
    values = {key: iv.lo for key, iv in plan.durations().items()}
    changed = {}
    for _ in range(_ROUNDS):
        timed, outcome = _outcome(analysis, plan, values)
        if outcome.safe:
            return values, changed, timed, outcome
        values, key, kind, segment = _repair(analysis, plan, values, outcome.violations[0])
        changed[key] = (kind, segment)
    from automata.errors import VerificationError

    raise VerificationError(f"no safe durations found within {_ROUNDS} repairs", where=plan.source)


def _below(analysis, plan, values, key, kind) -> bool:
    """True when 10 % less rest, or a 10 % shorter constant-speed phase, is UNSAFE."""
    timed = _retimed(plan, values)
    if kind == "rest":
        trial = dict(values, **{key: 0.9 * values[key]})
    else:
        segment = next(s for s, (first, last) in enumerate(timed.segments)
                       if timed.legs[last - 1].key == key)
        cruise = timed.cruise_duration(segment).lo
        duration = _leg_convert(timed, key, values[key]) - 0.1 * cruise
        trial = dict(values, **{key: _leg_convert(timed, key, duration)})
    return not _outcome(analysis, plan, trial)[1].safe


def synthesize_fix(analysis, plan) -> Fix:
    """The smallest rests and drives that make ``plan`` SAFE, verified.

    Parameters
    ----------
    analysis : verify.concrete.Analysis
    plan : hybrid.trajectory.TrajectoryPlan
        A timed plan (intervals take their ``lo``).

    Returns
    -------
    Fix
        The changed durations, the minimum rest and constant-speed durations
        among them, the minimum dwell per mode, and a note on the 10 %-below check.
    """
    values, changed, timed, outcome = _minimal_durations(analysis, plan)
    rests = [values[k] for k, (kind, _) in changed.items() if kind == "rest"]
    drives = [timed.cruise_duration(seg).lo for k, (kind, seg) in changed.items() if kind == "drive"]
    below = {key: _below(analysis, plan, values, key, kind) for key, (kind, _) in changed.items()}
    note = "; ".join(f"{key}: 10% below is {'UNSAFE' if bad else 'still SAFE'}" for key, bad in below.items())
    dwells: dict[str, float] = {}
    for act in outcome.activations:
        dwells[act.mode] = max(dwells.get(act.mode, 0.0), act.abstraction.dwell)
    return Fix(tuple(sorted((k, values[k]) for k in changed)), max(rests, default=0.0),
               max(drives, default=0.0), tuple(sorted(dwells.items())), note)
