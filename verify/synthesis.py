"""Synthesis: the smallest rests and drives that make a trajectory safe, checked as a threshold.

Each violation of the concrete check names what to lengthen:

* a ``start`` too early after a stop (``dwell``): the rest at that waypoint (until
  that start is taken, and taken from a settled stop);
* a ``stop`` too early after a start (``dwell``): the last leg of that drive;
* an actuator limit that broke the certificate (``actuator``): every leg of the
  drive under way, slowed by one common factor (the largest speeds, the
  shortest leg times, that stay inside the limits);
* an untaken event, a missed goal or Branicky's condition: no duration is
  changed (the fix is in the spec or the plan's geometry); the :class:`Fix`
  says so.

A knob is raised from its present value in growing steps until that violation
is gone, then bisected down to one control period (rests) or 0.5 % (legs).
Violations are repaired in time order until the check passes. The result is
then checked as a threshold: every duration of each raised knob (a rest, a
leg) from its minimum ``r*`` up to ``r* + horizon``, on the grid of the control
period, must be SAFE; where one is not, ``r*`` moves past it and the scan
repeats. The :class:`Fix` reports ``r*`` and the SAFE set
found on that grid (between grid points the verdict is not claimed).
"""

from __future__ import annotations

import math
import re
import time

from automata.errors import HybridctlError
from verify.errors import VerificationError
from verify.result import Fix

__all__ = ["synthesize_fix", "HORIZON"]

#: Default span (s) above each synthesized minimum that the threshold scan covers.
HORIZON = 0.5
#: The search lengthens a rest by at most this (s), a drive by at most this factor.
MOST_REST, MOST_SLOWDOWN = 60.0, 8.0
_ROUNDS, _SCANS = 24, 4


class _Search:
    """The durations being repaired and the concrete check of each trial."""

    def __init__(self, analysis, plan, plant: str, timeout: float | None = None) -> None:
        from verify.timed import concrete_outcome

        self.analysis, self.plan, self.plant = analysis, plan, plant
        self.timeout = timeout
        self.deadline = math.inf if timeout is None else time.perf_counter() + timeout
        self.check = concrete_outcome
        self.dt = analysis.sampled[next(iter(analysis.sampled))].period
        self.values = {key: iv.lo for key, iv in plan.durations().items()}
        self.timed = plan.with_durations(self.values, within=False)
        self.runs = 0

    def outcome(self, values):
        """``(timed plan, outcome)`` of the plan with ``values``; a located error past the deadline."""
        if time.perf_counter() > self.deadline:
            raise VerificationError(f"found the time limit of {self.timeout:g} s reached after {self.runs} trial "
                                    "runs; expected more time (--timeout) for the search", where=self.plan.source)
        timed = self.plan.with_durations(values, within=False)
        self.runs += 1
        return timed, self.check(self.analysis, timed, plant=self.plant)[1]

    def knobs(self, violation) -> dict[str, float] | None:
        """Per duration key the factor it grows with (1 for rests); None: no duration fixes it."""
        timed = self.timed
        if violation.kind == "dwell":
            phase = timed.schedule()[_event_index(timed, violation)][1]       # the phase the event ends
            if phase.state == "stop":
                return {f"waypoints[{phase.waypoint}].stop": 1.0}
            segment = next(s for s, (_, last) in enumerate(timed.segments) if last == phase.waypoint)
            return {timed.legs[timed.segments[segment][1] - 1].key: 1.0}
        if violation.kind == "actuator":
            current = None
            for t0, phase in timed.schedule():
                if t0 > violation.time + 1e-9:
                    break
                current = phase
            if current is None or (current.state == "stop" and current.leg is None):
                return None
            end = 0 if current.state == "startup" else 1       # startup names the waypoint it leaves
            first, last = next(seg for seg in timed.segments if seg[end] == current.waypoint)
            return {leg.key: 1.0 for leg in timed.legs[first:last]}
        return None

    def scaled(self, knobs: dict[str, float], x: float) -> dict[str, float]:
        """The values with each knob's duration raised by ``x`` (rests: seconds; legs: a factor ``1 + x``)."""
        out = dict(self.values)
        for key in knobs:
            out[key] = _grow(self.timed, key, self.values[key], x)
        return out


def _grow(timed, key: str, value: float, x: float) -> float:
    """A duration ``key`` raised by ``x``: a rest by ``x`` s, a leg's time by the factor ``1 + x``
    (its speed divided by it)."""
    if key.endswith(".stop"):
        return value + x
    leg = next(leg for leg in timed.legs if leg.key == key)
    return value * (1.0 + x) if leg.time is not None else value / (1.0 + x)


def _event_index(timed, violation) -> int:
    """Index in ``timed.events()`` of the planner event a violation took (the last raised before it)."""
    return max(k for k, (t, e) in enumerate(timed.events()) if e == violation.event and t <= violation.time + 1e-6)


def _violates(trial, violation, index: int | None) -> bool:
    """The repaired violation is still there: a dwell one at the same planner event (or that event
    untaken: the rest is still too short for the mode to get ready at all), an actuator one of the same
    actuator anywhere."""
    timed, outcome = trial
    if index is None:
        return any(v.kind == violation.kind and v.actuator == violation.actuator for v in outcome.violations)
    return any(v.kind in ("dwell", "untaken") and v.event == violation.event and _event_index(timed, v) == index
               for v in outcome.violations)


def _repair(search: _Search, violation) -> tuple[dict[str, float], list[str]] | None:
    knobs = search.knobs(violation)
    if knobs is None:
        return None
    rest = all(key.endswith(".stop") for key in knobs)
    index = _event_index(search.timed, violation) if violation.kind == "dwell" else None
    step = max(violation.needed, search.dt) if rest else 0.05
    most = MOST_REST if rest else MOST_SLOWDOWN - 1.0
    low, high = 0.0, min(step, most)
    while _violates(search.outcome(search.scaled(knobs, high)), violation, index):
        if high >= most:
            limit = f"{most:g} s more rest" if rest else f"{MOST_SLOWDOWN:g} times slower"
            raise VerificationError(f"found no duration of {_listed(knobs)} up to {limit} that removes the "
                                    f"{violation.kind} violation at t = {violation.time:.3f} s; expected a plan "
                                    "that a longer rest or a slower drive makes safe", where=search.plan.source)
        low, high, step = high, min(high + step, most), 2.0 * step
    resolution = search.dt if rest else 0.005
    while high - low > resolution:
        mid = 0.5 * (low + high)
        low, high = (low, mid) if not _violates(search.outcome(search.scaled(knobs, mid)), violation, index) \
            else (mid, high)
    search.values = search.scaled(knobs, high)
    return search.values, list(knobs)


def _listed(keys) -> str:
    """Duration keys for a message: all of a few, the first three and the count of many."""
    keys = sorted(keys, key=lambda k: [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", k)])
    shown = ", ".join(keys if len(keys) <= 4 else keys[:3])
    return f"[{shown}]" if len(keys) <= 4 else f"[{shown}, ... ({len(keys)} in all)]"


def _duration_value(timed, key: str, duration: float) -> float:
    """The value of duration key ``key`` that makes it last ``duration`` s (a leg's speed: its length over it)."""
    if key.endswith(".stop"):
        return duration
    leg = next(leg for leg in timed.legs if leg.key == key)
    return duration if leg.time is not None else leg.length / duration


def _threshold(search: _Search, changed: dict[str, str], horizon: float) -> list[str]:
    """Scan every raised duration ``r*`` .. ``r* + horizon`` on the control grid (a rest's seconds, a
    leg's duration); move ``r*`` past UNSAFE points."""
    notes = []
    steps = max(1, int(math.ceil(horizon / search.dt)))
    for key in changed:
        timed = search.timed
        for _ in range(_SCANS):
            base = _duration_value(timed, key, search.values[key])          # the map is its own inverse
            bad = [j for j in range(steps + 1)
                   if not search.outcome(dict(search.values, **{key: _duration_value(
                       timed, key, base + j * search.dt)}))[1].safe]
            if not bad:
                notes.append(f"{key}: SAFE at every {search.dt:g} s of duration from {base:.3f} s to "
                             f"{base + steps * search.dt:.3f} s")
                break
            search.values[key] = _duration_value(timed, key, base + (bad[-1] + 1) * search.dt)
        else:
            raise VerificationError(f"{key}: found no threshold within {_SCANS} scans; expected a duration that "
                                    "removes "
                                    "the violation", where=search.plan.source)
    return notes


def synthesize_fix(analysis, plan, *, plant: str = "kinematic", horizon: float = HORIZON,
                   timeout: float | None = None) -> Fix:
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
    timeout : float, optional
        Seconds the search may take; past them no further trial run starts and the
        :class:`Fix` says the synthesis failed on the time limit.

    Returns
    -------
    Fix
        The changed durations, the minimum rest and constant-speed durations among them,
        the dwell per mode in the fixed plan, and what the threshold scan found (or why no
        duration fixes the violation).
    """
    search = _Search(analysis, plan, plant, timeout)
    changed: dict[str, str] = {}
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
                           f"{violation.describe()}")
            for key in repaired[1]:
                changed[key] = "rest" if key.endswith(".stop") else "drive"
        else:
            raise VerificationError(f"found no safe durations within {_ROUNDS} repairs; expected a plan that "
                                    "longer rests or slower drives make safe", where=plan.source)
        notes = _threshold(search, changed, horizon)
        timed, outcome = search.outcome(search.values)
    except HybridctlError as exc:
        return Fix((), 0.0, 0.0, (), f"synthesis failed: {exc}")
    rests = [search.values[k] for k, kind in changed.items() if kind == "rest"]
    segments = {s for k, kind in changed.items() if kind == "drive"
                for s, (first, last) in enumerate(timed.segments)
                if any(leg.key == k for leg in timed.legs[first:last])}
    drives = [timed.cruise_duration(s).lo for s in segments]
    dwells: dict[str, float] = {}
    for act in outcome.activations:
        if math.isfinite(act.abstraction.dwell):
            dwells[act.mode] = max(dwells.get(act.mode, 0.0), act.abstraction.dwell)
    return Fix(tuple(sorted((k, search.values[k]) for k in changed)), max(rests, default=0.0),
               max(drives, default=0.0), tuple(sorted(dwells.items())),
               "; ".join(notes) + f" ({search.runs} runs of the loop)")
