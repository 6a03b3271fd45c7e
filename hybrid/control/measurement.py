"""The supervisor's inputs: what it measures of the robot and what it reads of the plan.

Two frozen records, both plain numbers:

* :class:`Measurement` — the robot's pose, wheel plane angles and body twist,
  plus the valuation of the spec's variables that the guards read
  (``beta1..beta4``, ``eta12``, ``eta34``, ``speed``, ``heading_error``,
  ``beta_spread``). Built by :func:`measure` from a plant state.
* :class:`ReferenceSample` — the reference at one tick: pose, velocity and
  acceleration (field frame), the planner events raised since the previous
  tick, and the rest/start poses the rest controllers need. Built by
  :class:`ReferenceSampler` from a trajectory reference.

Conventions (docs/runtime.md): a wheel plane angle is defined modulo π, so the
guards see ``beta_i`` wrapped to (−π/2, π/2] — ``abs(beta_i) >= B`` then means
"wheel i is near cross driving" whatever representative the plant carries.
"""

from __future__ import annotations

import functools
import math
from bisect import bisect_right
from collections.abc import Mapping
from functools import cached_property

import numpy as np

from hybrid.records import FloatVector, FrozenRecord
from hybrid.robot import kinematics as kin

__all__ = ["Measurement", "ReferenceSample", "ReferenceSampler", "measure", "measure_values", "measurer", "VARIABLES",
           "wrap_pi",
           "wrap_half_pi", "beta_spread"]

_TINY = 1e-9
_NO_EVENTS: frozenset[str] = frozenset()
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi


def wrap_pi(angle):
    """Wrap an angle to (−π, π] (a float, or an array elementwise)."""
    wrapped = angle % _TWO_PI
    if isinstance(wrapped, float):
        return wrapped - _TWO_PI if wrapped > math.pi else wrapped
    return np.where(wrapped > math.pi, wrapped - _TWO_PI, wrapped)


def wrap_half_pi(angle):
    """Wrap a wheel plane angle (defined modulo π) to (−π/2, π/2] (a float, or an array elementwise)."""
    wrapped = angle % math.pi
    if isinstance(wrapped, float):
        return wrapped - math.pi if wrapped > _HALF_PI else wrapped
    return np.where(wrapped > _HALF_PI, wrapped - math.pi, wrapped)


def beta_spread(beta):
    """Largest pairwise difference of wheel plane angles modulo π, in [0, π/2].

    ``beta`` is one set of angles, or an array of shape (n, w): then the spread of each row.
    """
    if isinstance(beta, np.ndarray) and beta.ndim == 2:
        m = beta % math.pi
        out = np.zeros(len(beta))
        for i in range(m.shape[1]):
            for j in range(i + 1, m.shape[1]):
                gap = np.abs(m[:, i] - m[:, j])
                out = np.maximum(out, np.where(gap > _HALF_PI, math.pi - gap, gap))
        return out
    w = [float(b) % math.pi for b in beta]
    if len(w) == 4:                                    # the 4WS robot (the tick's case)
        return _spread4(*w)
    worst = 0.0
    for i, wi in enumerate(w):
        for wj in w[i + 1:]:
            d = abs(wi - wj)
            if d > _HALF_PI:
                d = math.pi - d
            if d > worst:
                worst = d
    return worst


#: The largest pairwise difference ``worst`` of four angles ``m1..m4`` already reduced modulo π, the six
#: pairs unrolled (a difference beyond π/2 counts from the other side): the one statement of the 4WS
#: robot's :func:`beta_spread`, compiled into :func:`_spread4` and into the measurement (:func:`measure_values`).
SPREAD4_CODE = "worst = 0.0\n" + "".join(f"""\
e = abs({a} - {b})
if e > {kin.float_literal(_HALF_PI)}:
    e = {kin.float_literal(math.pi)} - e
if e > worst:
    worst = e
""" for a, b in (("m1", "m2"), ("m1", "m3"), ("m1", "m4"), ("m2", "m3"), ("m2", "m4"), ("m3", "m4")))

_spread4 = kin.compile_function("_spread4", "m1, m2, m3, m4", SPREAD4_CODE + "return worst", {},
                                """:func:`beta_spread` of four angles reduced modulo π (:data:`SPREAD4_CODE`).""")


class Measurement(FrozenRecord):
    """What the supervisor measures at one tick (frozen).

    Parameters
    ----------
    pose : ndarray, shape (3,)
        ``(X, Y, theta)`` in the field frame.
    beta : ndarray, shape (4,)
        Wheel plane angles as the plant carries them (not wrapped).
    twist : ndarray, shape (3,)
        Body twist ``(vx, vy, omega)`` in the vehicle frame.
    variables : mapping of str to float
        The valuation the guards read.

    A measurement built from floats (:meth:`of_values`, as :func:`measure`
    does) builds the three arrays when first read.
    """

    _fields = ("pose", "beta", "twist", "variables")
    variables: Mapping[str, float]
    pose = FloatVector((0, 3))
    beta = FloatVector((3, 7))
    twist = FloatVector((7, 10))

    def __init__(self, pose, beta, twist, variables: Mapping[str, float]) -> None:
        d = self.__dict__
        d["pose"], d["beta"], d["twist"], d["variables"] = pose, beta, twist, variables

    @classmethod
    def of_values(cls, values, variables: Mapping[str, float]) -> Measurement:
        """A measurement from the 10 floats of :attr:`values` and the guard valuation."""
        out = cls.__new__(cls)
        d = out.__dict__                 # the vectors: sliced when read; no dict built (every tick)
        d["values"] = values
        d["variables"] = variables
        return out

    @cached_property
    def values(self) -> tuple[float, ...]:
        """The measured state as 10 floats ``(X, Y, theta, beta1..beta4, vx, vy, omega)`` (read by the tick)."""
        return (*kin.as_floats(self.pose), *kin.as_floats(self.beta), *kin.as_floats(self.twist))

    @property
    def velocity(self) -> np.ndarray:
        """Field-frame posture rate ``xi_dot = R(theta)^T twist``."""
        v = self.values
        c, s = math.cos(v[2]), math.sin(v[2])
        return np.array([c * v[7] - s * v[8], s * v[7] + c * v[8], v[9]])


class ReferenceSample(FrozenRecord):
    """The reference at one tick (frozen).

    Parameters
    ----------
    pose, velocity, acceleration : ndarray, shape (3,)
        ``xi_ref``, ``xi_dot_ref``, ``xi_ddot_ref`` (field frame). A sample
        built from floats (:meth:`of_values`, as :class:`ReferenceSampler`
        does) builds these arrays when first read.
    events : frozenset of str
        Planner events raised since the previous tick (``start``, ``stop``).
    rest_pose : ndarray, shape (3,)
        Where the reference next comes to rest (the waypoint of the current
        or next stop).
    start_pose : ndarray or None
        Where the reference is when it next starts moving, or started moving
        if the planner has raised no event since (None: no further start).
    start_direction : ndarray or None
        Unit field-frame direction of the reference's first motion after that
        start.
    start_time : float or None
        When that start happens (s; None: no further start).
    """

    _fields = ("pose", "velocity", "acceleration", "events", "rest_pose", "start_pose", "start_direction",
               "start_time")
    events: frozenset[str]
    rest_pose: np.ndarray | None
    start_pose: np.ndarray | None
    start_direction: np.ndarray | None
    start_time: float | None
    pose = FloatVector((0, 3))
    velocity = FloatVector((3, 6))
    acceleration = FloatVector((6, 9))

    def __init__(self, pose, velocity, acceleration, events: frozenset[str] = frozenset(), rest_pose=None,
                 start_pose=None, start_direction=None, start_time: float | None = None) -> None:
        d = self.__dict__
        d["pose"], d["velocity"], d["acceleration"] = pose, velocity, acceleration
        d["events"], d["rest_pose"], d["start_pose"], d["start_direction"] = (events, rest_pose, start_pose,
                                                                              start_direction)
        d["start_time"] = start_time

    @classmethod
    def of_values(cls, values, events: frozenset[str] = frozenset(), rest_pose=None, start_pose=None,
                  start_direction=None, start_time: float | None = None) -> ReferenceSample:
        """A sample from the 9 floats of :attr:`values` (its arrays are built when first read)."""
        out = cls.__new__(cls)
        out.__dict__.update({"values": values, "events": events, "rest_pose": rest_pose,    # vectors: when read
                             "start_pose": start_pose, "start_direction": start_direction, "start_time": start_time})
        return out

    @cached_property
    def values(self) -> tuple[float, ...]:
        """``pose``, ``velocity``, ``acceleration`` as 9 floats (read by the tick)."""
        return (*kin.as_floats(self.pose), *kin.as_floats(self.velocity), *kin.as_floats(self.acceleration))

    @classmethod
    def at_rest(cls, pose) -> ReferenceSample:
        """A reference holding ``pose`` (for embedding and tests)."""
        p = np.asarray(pose, dtype=float)
        return cls(p, np.zeros(3), np.zeros(3), frozenset(), p, None, None)


class ReferenceSampler:
    """Samples a trajectory reference tick by tick.

    Parameters
    ----------
    reference : object
        Has ``pose(t)``, ``velocity(t)``, ``acceleration(t)`` (field-frame
        (3,) arrays; or all three at once from ``state(t)``, or as 9 floats
        from ``values(t, at)``, the acceleration at ``at``, as
        :class:`hybrid.plan.reference.Reference`), ``events``
        (tuple of ``(time, name)``) and ``duration``.
    lookahead : float
        Horizon (s) over which the first motion after a start is measured.
    period : float, optional
        The control period ``T`` over which each command is held. Given, a
        sample's ``acceleration`` is the reference's acceleration at the
        middle of the hold, ``xi_ddot_ref(t + T / 2)``: the mean of the
        acceleration over the hold up to ``T^2 |d^2 xi_ddot_ref / dt^2| / 24``
        (the held ``xi_ddot_ref(t)`` lags a changing acceleration by about
        ``T |xi_dddot_ref| / 2``). A jump of the reference's velocity (the yaw
        rate of a tangent heading where a cubic path's curvature steps) is
        not an acceleration: the velocity difference over the hold would ask
        for it in one tick, beyond any steering rate. Without ``period``, the
        acceleration at ``t``.
    """

    def __init__(self, reference, *, lookahead: float = 1.0, period: float | None = None) -> None:
        self.reference = reference
        self.period = None if period is None else float(period)
        self.events = tuple(sorted((float(t), str(e)) for t, e in reference.events))
        self.duration = float(reference.duration)
        starts = [t for t, e in self.events if e == "start"]
        self._starts = starts
        self._start_poses = [np.asarray(reference.pose(t), dtype=float) for t in starts]
        self._start_dirs = [self._direction(t, lookahead) for t in starts]
        # a start stays "the next start" until the planner's following event
        self._start_until = [min([te for te, _ in self.events if te > ts + _TINY] + [self.duration])
                             for ts in starts]
        self._end_pose = np.asarray(reference.pose(self.duration), dtype=float)
        self._event_times = [te for te, _ in self.events]
        self._values = callable(getattr(reference, "values", None))

    def _direction(self, t_start: float, lookahead: float) -> np.ndarray | None:
        later = [t for t, _ in self.events if t > t_start + _TINY]
        horizon = min([lookahead] + [t - t_start for t in later[:1]])
        p0 = np.asarray(self.reference.pose(t_start), dtype=float)
        p1 = np.asarray(self.reference.pose(min(t_start + horizon, self.duration)), dtype=float)
        d = p1[:2] - p0[:2]
        norm = float(np.hypot(d[0], d[1]))
        return d / norm if norm > _TINY else None

    def sample(self, t: float, t_prev: float | None) -> ReferenceSample:
        """The reference at ``t``; events in ``(t_prev, t]`` (all ``<= t`` when ``t_prev`` is None)."""
        times = self._event_times
        hi = bisect_right(times, t + _TINY)
        lo = 0 if t_prev is None else bisect_right(times, t_prev + _TINY)
        raised = frozenset(e for _, e in self.events[lo:hi]) if hi > lo else _NO_EVENTS
        k = bisect_right(self._start_until, t + _TINY)
        if k >= len(self._starts):
            rest, start_pose, start_dir, start_time = self._end_pose, None, None, None
        else:
            rest, start_pose, start_dir = self._start_poses[k], self._start_poses[k], self._start_dirs[k]
            start_time = self._starts[k]
        duration = self.duration
        tc = 0.0 if t < 0.0 else duration if t > duration else t
        ref, period = self.reference, self.period
        if period is not None:
            tm = t + 0.5 * period                    # the middle of the hold
            tm = 0.0 if tm < 0.0 else duration if tm > duration else tm
        if self._values:
            values = ref.values(tc) if period is None else ref.values(tc, tm)
            return ReferenceSample.of_values(values, raised, rest, start_pose, start_dir, start_time)
        if hasattr(ref, "state"):
            pose, velocity, acceleration = ref.state(tc)
        else:
            pose, velocity, acceleration = ref.pose(tc), ref.velocity(tc), ref.acceleration(tc)
        if period is not None:
            acceleration = np.array(kin.as_floats(ref.acceleration(tm)))
        return ReferenceSample(pose, velocity, acceleration, raised, rest, start_pose, start_dir, start_time)


#: The driving rate ``eta`` of one pair (Σ = ``g0, g1, g2`` from :data:`hybrid.robot.kinematics.SIGMA_CODE`)
#: under the body twist ``(vx, vy, w)``: the least-squares ``eta`` of ``twist = Σ eta`` (0 where Σ nearly
#: vanishes). Compiled into the measurement (:func:`measure_values`).
ETA_CODE = f"""\
norm2 = g0 * g0 + g1 * g1 + g2 * g2
eta = 0.0 if norm2 <= {kin.float_literal(_TINY)} else (vx * g0 + vy * g1 + w * g2) / norm2
"""


def measure(state, reference: ReferenceSample, robot) -> Measurement:
    """The supervisor's measurement of a plant state.

    Parameters
    ----------
    state : array_like, shape (10,)
        ``[X, Y, theta, beta1..beta4, vx, vy, omega]`` (twist in the vehicle frame).
    reference : ReferenceSample
        For ``heading_error``.
    robot : hybrid.robot.model.Robot
        For ``Sigma`` of the two wheel pairs.

    Returns
    -------
    Measurement
    """
    if isinstance(state, np.ndarray) and state.dtype == np.float64:
        values = state.tolist()
    else:
        values = np.asarray(state, dtype=float).tolist()
    return measure_values(values, reference, robot)


#: The guard valuation of a measurement: each variable and the local of :func:`measure_values` it is.
_VALUATION = {"beta1": "beta1", "beta2": "beta2", "beta3": "beta3", "beta4": "beta4", "eta12": "eta12",
              "eta34": "eta34", "speed": "hypot(vx, vy)", "heading_error": "heading", "beta_spread": "worst"}
#: The variables of the guard valuation :func:`measure` gives, in order.
VARIABLES = tuple(_VALUATION)


@functools.cache
def _measurer(xs: tuple[float, ...], ys: tuple[float, ...]):
    """:func:`measure_values` of the robot with wheels at ``xs``, ``ys``: one generated function
    ``measure(values, reference)``, the wheel positions exact constants."""
    pi, half_pi = kin.float_literal(math.pi), kin.float_literal(_HALF_PI)
    body = ["vx, vy, w = values[7], values[8], values[9]"]
    body += [f"m{k} = values[{2 + k}] % {pi}" for k in range(1, 5)]             # wrap_half_pi, inlined
    body += [f"beta{k} = m{k} - {pi} if m{k} > {half_pi} else m{k}" for k in range(1, 5)]
    for name, (i, j) in (("eta12", (0, 1)), ("eta34", (2, 3))):
        body += [f"b1, b2 = values[{3 + i}], values[{3 + j}]",
                 "x1, y1, x2, y2 = " + ", ".join(map(kin.float_literal, (xs[i], ys[i], xs[j], ys[j]))),
                 kin.SIGMA_CODE, ETA_CODE, f"{name} = eta"]
    two_pi = kin.float_literal(_TWO_PI)
    body += [f"heading = (reference.values[2] - values[2]) % {two_pi}",      # wrap_pi, inlined
             f"heading = heading - {two_pi} if heading > {pi} else heading", SPREAD4_CODE,
             "return of_values(values, {" + ", ".join(f"{n!r}: {value}" for n, value in _VALUATION.items()) + "})"]
    return kin.compile_function("measure", "values, reference", "\n".join(line.rstrip("\n") for line in body),
                                {**kin.FORMULA_NAMES, "hypot": math.hypot, "of_values": Measurement.of_values},
                                "The measurement of one robot (:func:`measure_values`).")


_last_measurer: tuple = (None, None)        # (robot, its measurer): the robot of the last call


def measure_values(values: list[float], reference: ReferenceSample, robot) -> Measurement:
    """:func:`measure` of the state as a list of 10 floats, kept by the measurement (the loop's tick): the
    wrapped wheel angles, each pair's ``eta`` (:data:`ETA_CODE`), the planar speed, the heading error
    (wrapped as :func:`wrap_pi`) and the wheels' spread (:data:`SPREAD4_CODE`), in one generated function
    per robot geometry."""
    global _last_measurer
    last = _last_measurer
    if last[0] is not robot:
        last = _last_measurer = (robot, measurer(robot))
    return last[1](values, reference)


def measurer(robot):
    """:func:`measure_values` of one robot as a function ``measure(values, reference) -> Measurement`` (the
    generated function itself: a loop calls it every tick)."""
    return _measurer(tuple(map(float, robot.xs)), tuple(map(float, robot.ys)))
