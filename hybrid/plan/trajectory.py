"""Trajectory plans: waypoints, legs, and the timed word of the planner automaton.

A plan is what a trajectory file says (see ``docs/trajectories.md``):
waypoints with a heading (a number or ``tangent``), a speed or a time for each
leg, rests (``stop:``) at intermediate waypoints, and the durations of the
planner phases *startup* and *stop*. Durations may be intervals ``[lo, hi]``
for the symbolic verifier; :meth:`TrajectoryPlan.with_durations` fixes them.

The driving segments run between rests. Each is one word of the planner
automaton ``stop → startup → constant_speed → stop``; :meth:`TrajectoryPlan.phases`
returns the whole timed word, starting in the planner's initial state
``stop`` (the rest at the first waypoint). Events: ``start``
(stop→startup), ``cruise`` (startup→constant_speed), ``stop``
(constant_speed→stop).

Timing rule: a leg with ``time: T`` lasts T seconds; a leg with ``speed: v``
lasts ``L / v`` (L its arc length) plus half the startup duration if it opens
its segment and half the stop duration if it closes it: the smooth
acceleration from rest covers the distance of half the phase at full speed,
so ``v`` is the cruise speed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from automata.model import Located
from hybrid.errors import TrajectoryError

__all__ = ["Interval", "Waypoint", "Leg", "Phase", "TrajectoryPlan",
           "TrajectoryError"]

STATES = ("stop", "startup", "constant_speed")
EVENTS = {("stop", "startup"): "start", ("startup", "constant_speed"): "cruise",
          ("constant_speed", "stop"): "stop"}


@dataclass(frozen=True)
class Interval:
    """A closed interval of durations (s) or speeds (m/s); a point when ``lo == hi``."""

    lo: float
    hi: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and self.lo <= self.hi):
            raise ValueError(f"an interval needs finite lo <= hi, got [{self.lo}, {self.hi}]")

    @classmethod
    def point(cls, value: float) -> Interval:
        """The interval ``[value, value]``."""
        return cls(float(value), float(value))

    @property
    def is_point(self) -> bool:
        """True when the interval holds a single value."""
        return self.lo == self.hi

    def __contains__(self, value: float) -> bool:
        return self.lo <= value <= self.hi

    def __str__(self) -> str:
        return f"{self.lo:g}" if self.is_point else f"[{self.lo:g}, {self.hi:g}]"


def span(terms: list[tuple[float, Interval]], constant: float = 0.0) -> Interval:
    """Exact range of ``constant + Σ c·v`` over independent ``v`` in their intervals."""
    lo = constant + sum(c * (v.lo if c > 0 else v.hi) for c, v in terms)
    hi = constant + sum(c * (v.hi if c > 0 else v.lo) for c, v in terms)
    return Interval(lo, hi)


@dataclass(frozen=True)
class Waypoint:
    """One waypoint of a plan.

    Parameters
    ----------
    x, y : float
        Position in the field frame (m).
    heading : float or None
        Heading (rad), None for ``tangent`` (the path's tangent direction).
    stop : Interval or None
        Rest here (s); None when the reference drives through. The first and
        the last waypoints always rest (0 unless given).
    """

    x: float
    y: float
    heading: float | None = None
    stop: Interval | None = None


@dataclass(frozen=True)
class Leg:
    """The motion from waypoint ``index`` to waypoint ``index + 1``.

    Parameters
    ----------
    index : int
        Leg number, also the index of the waypoint it leaves.
    length : float
        Arc length along the reference path (m).
    speed, time : Interval or None
        Exactly one is set: the cruise speed (m/s) or the leg's duration (s).
    segment : int
        The driving segment (between rests) the leg belongs to.
    opens, closes : bool
        True for the first and for the last leg of its segment.
    """

    index: int
    length: float
    speed: Interval | None
    time: Interval | None
    segment: int
    opens: bool
    closes: bool

    @property
    def key(self) -> str:
        """YAML path of the leg's free duration (``waypoints[3].speed``)."""
        return f"waypoints[{self.index + 1}].{'time' if self.time is not None else 'speed'}"

    @property
    def given(self) -> Interval:
        """The leg's free duration as given: its ``time`` (s) if set, else its ``speed`` (m/s).

        Raises
        ------
        TrajectoryError
            A leg built with neither (the loader always sets one).
        """
        for value in (self.time, self.speed):
            if value is not None:
                return value
        raise TrajectoryError(f"leg {self.index}: found neither a speed nor a time; expected exactly one",
                              where=self.key)

    @property
    def cruise(self) -> Interval:
        """Duration without the startup/stop allowance: ``time`` or ``length / speed``."""
        if self.time is not None:
            return self.time
        speed = self.given
        return Interval(self.length / speed.hi, self.length / speed.lo)


@dataclass(frozen=True)
class Phase:
    """One letter of the planner's timed word.

    Parameters
    ----------
    state : str
        ``startup``, ``constant_speed`` or ``stop``.
    duration : Interval
        How long the planner stays in ``state`` (s).
    leg : int or None
        The leg on which the phase begins (for ``stop``: the leg it
        decelerates on); None for the initial rest.
    waypoint : int
        ``startup``: the waypoint it leaves; ``constant_speed`` and ``stop``:
        the waypoint where the segment comes to rest.
    rest : Interval
        For ``stop``: the part of ``duration`` spent at rest at ``waypoint``
        (the rest follows the deceleration); 0 for the other states.
    """

    state: str
    duration: Interval
    leg: int | None
    waypoint: int
    rest: Interval = Interval(0.0, 0.0)


@dataclass(frozen=True)
class TrajectoryPlan(Located):
    """A loaded trajectory file.

    Parameters
    ----------
    name, source : str
        The plan's name and where it came from (file path or ``<string>``).
    start_pose : tuple of float
        ``(x, y, heading)`` where the robot stands at rest at t = 0.
    waypoints : tuple of Waypoint
    legs : tuple of Leg
        ``legs[j]`` runs from ``waypoints[j]`` to ``waypoints[j + 1]``.
    startup, stop : Interval
        Durations of the planner phases startup and stop (deceleration).
    description : str
    lines : mapping of str to int
        YAML path to line, for :meth:`where`.
    paths : tuple
        The fitted geometry of each segment (:class:`hybrid.plan.path.SegmentPath`).
    """

    name: str
    source: str
    start_pose: tuple[float, float, float]
    waypoints: tuple[Waypoint, ...]
    legs: tuple[Leg, ...]
    startup: Interval
    stop: Interval
    description: str = ""
    lines: Mapping[str, int] = field(default_factory=dict, repr=False, compare=False)
    paths: tuple[Any, ...] = field(default=(), repr=False, compare=False)

    @property
    def segments(self) -> tuple[tuple[int, int], ...]:
        """``(first, last)`` waypoint index of each driving segment."""
        out, first = [], 0
        for leg in self.legs:
            if leg.closes:
                out.append((first, leg.index + 1))
                first = leg.index + 1
        return tuple(out)

    def rest(self, waypoint: int) -> Interval:
        """Rest time at a waypoint (0 where the reference drives through)."""
        stop = self.waypoints[waypoint].stop
        return stop if stop is not None else Interval(0.0, 0.0)

    def durations(self) -> dict[str, Interval]:
        """Every duration of the plan by YAML path (intervals and points).

        Keys: ``phases.startup``, ``phases.stop``, ``waypoints[k].stop`` and, per
        leg, ``waypoints[k].time`` or ``waypoints[k].speed`` (a speed, m/s).
        """
        out = {"phases.startup": self.startup, "phases.stop": self.stop}
        for k, point in enumerate(self.waypoints):
            if point.stop is not None:
                out[f"waypoints[{k}].stop"] = point.stop
        for leg in self.legs:
            out[leg.key] = leg.given
        return out

    @property
    def longest_duration(self) -> float:
        """Upper bound of the plan's duration (s): every leg, rest and phase at the top of its interval."""
        return (sum(self.leg_duration(k).hi for k in range(len(self.legs)))
                + sum(self.rest(k).hi for k in range(len(self.waypoints))))

    @property
    def is_timed(self) -> bool:
        """True when every duration is a point (a concrete timed trajectory)."""
        return all(v.is_point for v in self.durations().values())

    def with_durations(self, choose: Callable[[Interval], float] | Mapping[str, float], *,
                       within: bool = True) -> TrajectoryPlan:
        """A timed copy of the plan, each interval fixed to one value.

        Parameters
        ----------
        choose : callable or mapping
            ``choose(interval) -> value`` applied to every duration (a leg
            given by a speed interval is offered its *duration* range
            ``[L/hi, L/lo]``); or a mapping from the keys of
            :meth:`durations` to values in their own units. Keys not in the
            mapping take their interval's ``lo``.
        within : bool
            True: every value must lie in its interval. False: any valid
            value (rests >= 0; times, speeds, phases > 0) is accepted, as a
            planner retiming the plan needs; the segments must still fit
            their startup and stop phases.

        Raises
        ------
        ValueError
            If a key is unknown, a value lies outside its interval (or, with
            ``within=False``, is not a valid duration), or a segment becomes
            too short for its phases.
        """
        known = self.durations()
        if isinstance(choose, Mapping):
            unknown = sorted(set(choose) - set(known))
            if unknown:
                raise ValueError(f"unknown duration keys {unknown}; expected some of {sorted(known)}")
            values = {key: float(choose.get(key, iv.lo)) for key, iv in known.items()}
        else:
            values = {key: float(choose(iv)) for key, iv in known.items()}
            for leg in self.legs:
                if leg.speed is not None:
                    values[leg.key] = leg.length / float(choose(leg.cruise))
        point = {}
        for key, value in values.items():
            iv = known[key]
            slack = 1e-12 * max(1.0, abs(iv.hi))
            if within and not iv.lo - slack <= value <= iv.hi + slack:
                raise ValueError(f"{key}: chosen value {value:g} lies outside {iv}")
            least = 0.0 if key.endswith(".stop") and key.startswith("waypoints") else slack
            if not (math.isfinite(value) and value >= least):
                raise ValueError(f"{key}: {value:g} is not a valid "
                                 f"{'rest time' if least == 0.0 else 'positive duration or speed'}")
            point[key] = Interval.point(min(max(value, iv.lo), iv.hi) if within else value)
        waypoints = tuple(replace(p, stop=point[f"waypoints[{k}].stop"]) if p.stop is not None else p
                          for k, p in enumerate(self.waypoints))
        legs = tuple(replace(leg, time=point[leg.key]) if leg.time is not None
                     else replace(leg, speed=point[leg.key]) for leg in self.legs)
        timed = replace(self, waypoints=waypoints, legs=legs,
                        startup=point["phases.startup"], stop=point["phases.stop"])
        for number, (first, last) in enumerate(timed.segments):
            if timed.cruise_duration(number).lo < -1e-9:
                raise ValueError(f"waypoints[{first}]..[{last}]: too short for startup "
                                 f"{timed.startup} s and stop {timed.stop} s with these durations")
        return timed

    def leg_duration(self, index: int) -> Interval:
        """Exact range of the real duration of leg ``index`` (s)."""
        leg = self.legs[index]
        terms = [(1.0, leg.cruise)]
        if leg.speed is not None:
            terms += [(0.5, self.startup)] if leg.opens else []
            terms += [(0.5, self.stop)] if leg.closes else []
        return span(terms)

    def cruise_duration(self, segment: int) -> Interval:
        """Exact range of the constant_speed phase of a driving segment (s)."""
        first, last = self.segments[segment]
        legs = self.legs[first:last]
        ts = 0.5 * (legs[0].speed is not None) - 1.0
        td = 0.5 * (legs[-1].speed is not None) - 1.0
        return span([(1.0, leg.cruise) for leg in legs] + [(ts, self.startup), (td, self.stop)])

    def phases(self) -> tuple[Phase, ...]:
        """The timed word of the planner automaton.

        It opens with the initial rest (``stop`` at waypoint 0, leg None), then
        per driving segment ``startup``, ``constant_speed`` and ``stop`` (the
        deceleration plus the rest at the segment's last waypoint).
        """
        out = [Phase("stop", self.rest(0), None, 0, self.rest(0))]
        for number, (first, last) in enumerate(self.segments):
            rest = self.rest(last)
            out.append(Phase("startup", self.startup, first, first))
            out.append(Phase("constant_speed", self.cruise_duration(number), first, last))
            out.append(Phase("stop", span([(1.0, self.stop), (1.0, rest)]), last - 1, last, rest))
        return tuple(out)

    def schedule(self) -> tuple[tuple[float, Phase], ...]:
        """Start time of every phase of a timed plan.

        Raises
        ------
        ValueError
            If the plan has interval durations (fix them with :meth:`with_durations`).
        """
        if not self.is_timed:
            raise ValueError("the plan has interval durations; fix them with with_durations()")
        out, t = [], 0.0
        for phase in self.phases():
            out.append((t, phase))
            t += phase.duration.lo
        return tuple(out)

    def events(self) -> tuple[tuple[float, str], ...]:
        """``(time, event)`` of every planner transition of a timed plan."""
        timed = self.schedule()
        return tuple((t, EVENTS[(a.state, b.state)])
                     for (_, a), (t, b) in zip(timed, timed[1:]))
