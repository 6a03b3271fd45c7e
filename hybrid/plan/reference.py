"""The smooth reference ξ_ref(t) = (x, y, θ) of a timed trajectory plan, field frame.

Each driving segment has a path ``P(u)`` in arc length ``u``
(:mod:`hybrid.plan.path`) and a time law ``u(t)`` built in two layers:

* a *cruise* law ``U(τ)``: per leg a quintic Hermite polynomial in the
  virtual time ``τ`` through the waypoints' knots, with the leg's mean rate
  as node speed at the ends and the mean of the two adjacent rates (capped at
  twice the smaller, which keeps ``U`` monotone) between legs, zero ``U''`` at
  every node;
* a *warp* ``τ(t) = ∫ r``: the rate ``r`` rises from 0 to 1 over the startup
  phase and falls back to 0 over the stop phase by the smootherstep
  ``6s⁵ − 15s⁴ + 10s³``.

``u(t) = U(τ(t))`` is C² (speed C¹, starting and ending with zero speed and
acceleration), so the reference and its first two derivatives are
continuous; the waypoint knots are met at the scheduled arrival times. At
rests (and before t = 0, after the end) the reference holds its pose.
"""

from __future__ import annotations

import math
import textwrap
from bisect import bisect_right
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from automata.kernels import compile_function
from hybrid.errors import TrajectoryError
from hybrid.plan.path import BENDING_CODE, MOTION_CODE, PATH_FLOATS, PATH_NAMES, VALUE_SLOPES_CODE, SegmentPath, horner

if TYPE_CHECKING:
    from hybrid.plan.trajectory import Interval, Phase, TrajectoryPlan

__all__ = ["Reference", "smootherstep"]

_H5 = (0.0, 0.0, 0.0, 10.0, -15.0, 6.0)      # quintic Hermite basis: position
_H0 = (0.0, 1.0, 0.0, -6.0, 8.0, -3.0)       # unit slope at the start
_H1 = (0.0, 0.0, 0.0, -4.0, 7.0, -3.0)       # unit slope at the end


#: ``S(x) = 6x⁵ − 15x⁴ + 10x³`` at ``x = sx`` as statements: its integral from 0 ``si``, value ``sr``,
#: derivative ``sdr``. Compiled into :func:`smootherstep` and into the time law (:data:`WARP_CODE`).
SMOOTHERSTEP_CODE = """\
x2 = sx * sx
si = x2 * x2 * (2.5 - 3.0 * sx + x2)
sr = x2 * sx * (10.0 - 15.0 * sx + 6.0 * x2)
sdr = 30.0 * x2 * (1.0 - sx) ** 2
"""
#: A segment's virtual time ``tau`` and its first two derivatives at local time ``s`` (start-up ``ts`` and
#: stop ``td`` ramps of a segment lasting ``total``), as statements: compiled into :meth:`_Segment.warp`
#: and into the reference's evaluation.
WARP_CODE = f"""\
if s < ts:
    sx = s / ts
{textwrap.indent(SMOOTHERSTEP_CODE, "    ")}\
    tau, dtau, ddtau = ts * si, sr, sdr / ts
elif s > total - td:
    sx = (total - s) / td
{textwrap.indent(SMOOTHERSTEP_CODE, "    ")}\
    tau, dtau, ddtau = total - 0.5 * ts - 0.5 * td - td * si, sr, -sdr / td
else:
    tau, dtau, ddtau = s - 0.5 * ts, 1.0, 0.0
"""
_WARP_FLOATS = "s: float\nts: float\ntd: float\ntotal: float\nsx: float\n"

smootherstep = compile_function("smootherstep", "sx", "sx: float\n" + SMOOTHERSTEP_CODE + "return si, sr, sdr", {},
                                """``S(x) = 6x⁵ − 15x⁴ + 10x³`` on [0, 1]: its integral from 0, value, derivative
(:data:`SMOOTHERSTEP_CODE`).""")

_warp = compile_function("warp", "s, ts, td, total", _WARP_FLOATS + WARP_CODE + "return tau, dtau, ddtau", {},
                         "τ, τ̇, τ̈ at local time ``s`` (:data:`WARP_CODE`).")

#: The time law at ``{t}`` as statements: ``held``, the 9 held floats of a rest (before the first segment,
#: or after a segment's end), else None and the segment's path table ``table`` at its arc length ``u`` with
#: ``du``, ``ddu`` its first two time derivatives (``STARTS``, ``SEGMENTS``, ``HOLDS``, ``FIRST``: the
#: reference's segment starts, :attr:`_Segment.table` of each, the holds at their ends, the start's hold).
LAW_CODE = f"""\
i = bisect_right(STARTS, {{t}}) - 1
if i < 0:
    held = FIRST
else:
    t0, total, ts, td, taus, last, cruise, table = SEGMENTS[i]
    s = {{t}} - t0
    held = HOLDS[i] if s >= total else None
if held is None:
{textwrap.indent(WARP_CODE, "    ")}\
    k = bisect_right(taus, tau) - 1
    if last < k:
        k = last
    width = taus[k + 1] - taus[k]
    s = (tau - taus[k]) / width
{textwrap.indent(VALUE_SLOPES_CODE.format(h="cruise[k]", v="u", d1="u1", d2="u2"), "    ")}\
    u1 = u1 / width
    u2 = u2 / (width * width)
    du = u1 * dtau
    ddu = u2 * dtau * dtau + u1 * ddtau
"""
#: :meth:`Reference.values` ``(t, at)`` as statements: the pose and velocity at ``t``
#: (:data:`LAW_CODE`, :data:`hybrid.plan.path.MOTION_CODE`), the acceleration at ``at``
#: (:data:`hybrid.plan.path.BENDING_CODE`).
VALUES_CODE = LAW_CODE.format(t="t") + f"""\
if held is not None:
    x, y, th, vx, vy, w = held[0], held[1], held[2], held[3], held[4], held[5]
else:
{textwrap.indent(MOTION_CODE, "    ")}\
    vx, vy, w = dx * du, dy * du, dth * du
""" + LAW_CODE.format(t="at") + f"""\
if held is not None:
    ax, ay, aw = held[6], held[7], held[8]
else:
{textwrap.indent(BENDING_CODE, "    ")}\
    du2 = du * du
    ax, ay, aw = ddx * du2 + dx * ddu, ddy * du2 + dy * ddu, ddth * du2 + dth * ddu
"""
_VALUES_FLOATS = "t: float\nat: float\nt0: float\nwidth: float\n" + _WARP_FLOATS + PATH_FLOATS


@dataclass(frozen=True)
class _Segment:
    """The time law of one driving segment."""

    t0: float                       # start of motion
    duration: float
    startup: float
    stop: float
    path: SegmentPath
    taus: tuple[float, ...]          # virtual time at each knot
    cruise: tuple[tuple[float, ...], ...]   # per leg: U(σ) coefficients, σ = (τ − τ_k)/Δτ_k

    @cached_property
    def cruise_horner(self) -> tuple[tuple[float, ...], ...]:
        """:func:`hybrid.plan.path.horner` of each leg's cruise law."""
        return tuple(horner(c) for c in self.cruise)

    @cached_property
    def table(self) -> tuple:
        """What the time law reads (:data:`LAW_CODE`): ``t0``, ``duration``, ``startup``, ``stop``, ``taus``,
        the last leg's index, :attr:`cruise_horner`, the path's :attr:`~hybrid.plan.path.SegmentPath.table`."""
        return (self.t0, self.duration, self.startup, self.stop, self.taus, len(self.taus) - 2,
                self.cruise_horner, self.path.table)

    def warp(self, s: float) -> tuple[float, float, float]:
        """τ, τ̇, τ̈ at local time ``s`` in [0, duration] (:data:`WARP_CODE`)."""
        return _warp(s, self.startup, self.stop, self.duration)


def _build_segment(t0: float, path: SegmentPath, leg_times: list[float], startup: float,
                   stop: float) -> _Segment:
    total = float(sum(leg_times))
    probe = _Segment(t0, total, startup, stop, path, (), ())
    arrivals = np.concatenate([[0.0], np.cumsum(leg_times)])
    taus = [probe.warp(min(float(s), total))[0] for s in arrivals]
    knots = path.knots
    rates = [(knots[k + 1] - knots[k]) / (taus[k + 1] - taus[k]) for k in range(len(leg_times))]
    nodes = [rates[0]] + [min(0.5 * (a + b), 2.0 * min(a, b)) for a, b in zip(rates, rates[1:])]
    nodes.append(rates[-1])
    cruise = []
    for k in range(len(leg_times)):
        width = taus[k + 1] - taus[k]
        du = knots[k + 1] - knots[k]
        cruise.append(tuple(knots[k] * (i == 0) + du * h5 + width * nodes[k] * h0
                            + width * nodes[k + 1] * h1
                            for i, (h5, h0, h1) in enumerate(zip(_H5, _H0, _H1))))
    return _Segment(t0, total, startup, stop, path, tuple(taus), tuple(cruise))


def _lowest(interval: Interval) -> float:
    return interval.lo


class Reference:
    """ξ_ref(t), ξ̇_ref(t), ξ̈_ref(t) of a timed plan, in the field frame.

    Parameters
    ----------
    plan : TrajectoryPlan
        A timed plan (``plan.is_timed``); :meth:`of` fixes the durations of
        a plan with intervals first.

    Attributes
    ----------
    plan : TrajectoryPlan
    events : tuple of (float, str)
        Planner events ``start``, ``cruise``, ``stop`` with their times.
    duration : float
        End of the last rest; afterwards the reference holds the final pose.
    arrivals : tuple of float
        Scheduled arrival time at each waypoint.

    Examples
    --------
    >>> from hybrid.plan.format import load_trajectory
    >>> text = "hybridctl_trajectory: 1\\nwaypoints: [{x: 0, y: 0}, {x: 3, y: 0, speed: 0.5}]\\n"
    >>> ref = Reference.of(load_trajectory(text))
    >>> round(ref.duration, 9), ref.pose(ref.duration).round(6).tolist()
    (8.0, [3.0, 0.0, 0.0])
    """

    @classmethod
    def of(cls, plan: TrajectoryPlan, choose: Callable[[Interval], float] | Mapping[str, float] = _lowest) -> Reference:
        """The reference of ``plan``, its interval durations fixed by ``choose`` first.

        Parameters
        ----------
        plan : TrajectoryPlan
        choose : callable or mapping
            How to fix interval durations (see :meth:`TrajectoryPlan.with_durations`; default:
            each interval's ``lo``); ignored for a timed plan.
        """
        return cls(plan if plan.is_timed else plan.with_durations(choose))

    def __init__(self, plan: TrajectoryPlan) -> None:
        if not plan.is_timed:
            raise ValueError("Reference needs a timed plan; use Reference.of(plan, choose) or "
                             "plan.with_durations(...)")
        self.plan = plan
        startup, stop = plan.startup.lo, plan.stop.lo
        t = plan.rest(0).lo
        segments, arrivals = [], [0.0]
        for number, (first, last) in enumerate(plan.segments):
            leg_times = [plan.leg_duration(j).lo for j in range(first, last)]
            try:
                segment = _build_segment(t, plan.paths[number], leg_times, startup, stop)
            except (ZeroDivisionError, OverflowError, ValueError, FloatingPointError) as exc:
                raise TrajectoryError(f"cannot time the segment waypoints[{first}]..[{last}]: found "
                                      f"{type(exc).__name__} ({exc}) from leg times {min(leg_times):.3g}.."
                                      f"{max(leg_times):.3g} s; expected legs that last long enough to "
                                      "be told apart", where=plan.where(f"waypoints[{first}]")) from None
            segments.append(segment)
            arrivals.extend(t + float(s) for s in np.cumsum(leg_times))
            t += segment.duration + plan.rest(last).lo
        self._segments = tuple(segments)
        self._starts = tuple(s.t0 for s in segments)
        self.arrivals = tuple(arrivals)
        self.duration = t
        self.events = plan.events()
        timed = plan.schedule()
        self._phase_times = tuple(s for s, _ in timed)
        self._phases = tuple(p for _, p in timed)
        self._holds = tuple(self._hold(s, s.path.length) for s in segments)
        self._first = self._hold(segments[0], 0.0)
        self._stops = tuple(np.array([plan.waypoints[last].x, plan.waypoints[last].y, hold[2]])
                            for (_, last), hold in zip(plan.segments, self._holds))
        self._last: tuple[float, tuple[float, ...]] = (math.nan, self._first)
        self._values = compile_function(
            "values", "t, at", _VALUES_FLOATS + VALUES_CODE + "return x, y, th, vx, vy, w, ax, ay, aw",
            {**PATH_NAMES, "STARTS": self._starts, "SEGMENTS": tuple(s.table for s in segments),
             "HOLDS": self._holds, "FIRST": self._first},
            ":meth:`values` at ``t``, the acceleration at ``at`` (:data:`VALUES_CODE`).")

    @staticmethod
    def _hold(segment: _Segment, u: float) -> tuple[float, ...]:
        x, y, th = segment.path.motion(u)[:3]
        return (x, y, th, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    def motion(self, t: float) -> tuple[float, ...]:
        """ξ_ref(t) and ξ̇_ref(t) as 6 floats (the first six of :meth:`values`; a tick's pose and velocity)."""
        return self.values(t)[0:6]

    def acceleration_values(self, t: float) -> tuple[float, ...]:
        """ξ̈_ref(t) as 3 floats (the last three of :meth:`values`)."""
        return self.values(t)[6:9]

    def pose(self, t: float) -> np.ndarray:
        """ξ_ref(t) = (x, y, θ): m, m, rad (θ unwrapped: continuous in t)."""
        return np.array(self.values(t)[0:3])

    def velocity(self, t: float) -> np.ndarray:
        """ξ̇_ref(t): m/s, m/s, rad/s."""
        return np.array(self.values(t)[3:6])

    def acceleration(self, t: float) -> np.ndarray:
        """ξ̈_ref(t): m/s², m/s², rad/s²."""
        return np.array(self.values(t)[6:9])

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(pose, velocity, acceleration)`` at ``t``."""
        out = self.values(t)
        return np.array(out[0:3]), np.array(out[3:6]), np.array(out[6:9])

    def values(self, t: float, at: float | None = None) -> tuple[float, ...]:
        """:meth:`state` at ``t`` as 9 floats ``(x, y, theta, x_dot, y_dot, theta_dot, x_ddot, y_ddot,
        theta_ddot)`` (no arrays: the simulator's tick reads these); with ``at`` the acceleration is
        the one at ``at`` (a hold's mid-point acceleration, :class:`hybrid.control.measurement.ReferenceSampler`).
        The last ``t`` without ``at`` is remembered (``pose``, ``velocity``, ``acceleration`` of one time
        evaluate once)."""
        if at is not None:                       # one generated function (VALUES_CODE)
            return self._values(t, at)
        if t != self._last[0]:
            self._last = (t, self._values(t, t))
        return self._last[1]

    def phase_at(self, t: float) -> Phase:
        """The planner phase at ``t`` (an event at ``t`` has already happened)."""
        return self._phases[max(bisect_right(self._phase_times, t) - 1, 0)]

    def events_between(self, t0: float, t1: float) -> tuple[str, ...]:
        """Names of the events with ``t0 < time <= t1`` (a control tick's events).

        The first tick should pass ``t0 = -inf`` so an event at t = 0 is seen.
        """
        return tuple(name for time, name in self.events if t0 < time <= t1)

    def next_stop(self, t: float) -> np.ndarray:
        """Pose (x, y, θ) of the waypoint where the current (or next) segment comes to rest.

        After the end of the plan: the final waypoint. Before the first
        start: the first segment's stop.
        """
        i = bisect_right(self._starts, t) - 1
        return self._stops[max(i, 0)].copy()
