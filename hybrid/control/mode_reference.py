"""What each controller kind tracks: the trajectory, into a hold point, or a start line.

One statement of the references, read by the runtime's rest controllers
(:mod:`hybrid.control.rest`) and by the verifier's report of the transitions (which
ones may step the reference: :func:`steps_reference`):

* ``feedback_linearization``, ``cross_driving`` -- kind ``"trajectory"``: the
  trajectory reference ``(xi_ref(t), xi_dot_ref(t), xi_ddot_ref(t))``;
* ``stop`` (q4) -- kind ``"hold"``: the trajectory as it decelerates into the
  waypoint where it comes to rest, until the planner's next start; from then
  that rest pose with zero velocity (so a robot still turning its wheels
  waits where the reference stopped). On reset, the present pose from the
  start. No step at a ``stop``: the reference is the trajectory itself;
* ``start`` (q0) -- kind ``"start"``: on the reference (within
  ``settings.approach_tol`` of the pose where it starts) the trajectory
  itself, which leaves rest smoothly (the plan's startup phase: zero speed
  and acceleration at the start); off it, the line from the entry pose along
  the wheels, ``p0 + d s(t - t0)`` with the heading held, whose speed rises
  from rest to ``v0 = f n l12`` by the smootherstep over
  ``settings.start_ramp`` (``f = settings.eta_ref_factor``, default 2, ``n``
  the spec parameter, ``l12`` the distance between wheels 1 and 2), ``d``
  pointing toward the next motion. Its error is zero at entry by
  construction (the position error is reset: :func:`resets_position`).

Every reference here is a pose, velocity and acceleration on ``(x, y,
theta)``: the rest controllers track all three axes (:mod:`hybrid.control.holonomic`).

Pure: numpy and the controllers' shared helpers, no plant, no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from automata.errors import SpecError
from hybrid.control.holonomic import HolonomicSettings
from hybrid.control.law import common_wheel_angle
from hybrid.control.measurement import wrap_half_pi
from hybrid.control.settings import ANGLE, DISTANCE, FACTOR, SPEED, TIME, setting
from hybrid.plan.reference import smootherstep

__all__ = ["ModeReference", "reference_kind", "resets_position", "steps_reference", "start_speed", "start_line",
           "RestSettings", "StartSettings", "StopSettings", "approach_tolerance", "next_motion_direction",
           "aligned_wheels", "initial_wheels", "stop_aligns", "align_command"]

_KINDS = {"stop": "hold", "start": "start"}


def reference_kind(mode) -> str:
    """``"hold"``, ``"start"`` or ``"trajectory"``: the reference a mode's controller tracks."""
    return _KINDS.get(mode.controller, "trajectory")


def resets_position(mode) -> bool:
    """True when entering the mode may set its position error to zero (the start line, off the reference)."""
    return reference_kind(mode) == "start"


def steps_reference(source, target) -> bool:
    """True when a switch from mode ``source`` to mode ``target`` may step the tracked reference.

    Equal kinds track the same reference. Into a ``hold`` from the trajectory
    there is no step: the hold is the trajectory until the next start. Every
    other change of kind may step: a ``start`` off the reference leaves its
    start line for the trajectory, and a hold entered or a start taken after
    the planner's start (a guard that waits) lags the moving trajectory.
    """
    kinds = (reference_kind(source), reference_kind(target))
    return kinds[0] != kinds[1] and kinds != ("trajectory", "hold")


def start_speed(robot, spec, settings: StartSettings) -> float:
    """``v0 = f n l12`` of a ``start`` mode (m/s): a pair-(1, 2) motion at driving rate ``f n``.

    Parameters
    ----------
    robot : hybrid.robot.model.Robot
        For ``l12``, the distance between wheels 1 and 2.
    spec : automata.model.Spec
        Must define the parameter ``n``.
    settings : StartSettings
        Its ``eta_ref_factor`` is ``f``.

    Raises
    ------
    SpecError
        If ``n`` is not a parameter.
    """
    if "n" not in spec.parameters:
        raise SpecError("controller 'start': found no parameter 'n'; expected it (the rest guard |eta| >= n)",
                        where=spec.where("parameters"))
    wheelbase = math.hypot(robot.xs[0] - robot.xs[1], robot.ys[0] - robot.ys[1])
    return settings.eta_ref_factor * spec.value("n") * wheelbase


@dataclass(frozen=True)
class RestSettings(HolonomicSettings):
    """The settings both rest kinds (``start``, ``stop``) have (frozen).

    Parameters
    ----------
    speed_floor : float
        See :class:`~hybrid.control.holonomic.HolonomicSettings`.
    approach_tol : float
        m in (0, 10000], default 0.1: farther than this from the next start pose, the next
        motion points toward it (see :func:`next_motion_direction`).
    """

    approach_tol: float = setting(0.1, DISTANCE, "m: farther than this from the next start pose, the next "
                                  "motion points toward it")


@dataclass(frozen=True)
class StartSettings(RestSettings):
    """The settings of a ``start`` mode (frozen): those of :class:`RestSettings` and its start line's.

    Parameters
    ----------
    eta_ref_factor : float
        In (0, 1000], default 2: ``f`` of the start line's speed ``v0 = f n l12`` (:func:`start_speed`).
    start_ramp : float
        s in (0, 86400], default 1: time in which the start line's speed rises from rest to ``v0``.
    """

    eta_ref_factor: float = setting(2.0, FACTOR, "f of the start line's speed v0 = f n l12")
    start_ramp: float = setting(1.0, TIME, "s: time in which the start line's speed rises from rest to v0")


@dataclass(frozen=True)
class StopSettings(RestSettings):
    """The settings of a ``stop`` mode (frozen): those of :class:`RestSettings` and its wheel alignment's.

    Parameters
    ----------
    align_speed : float
        m/s in (0, 1000], default 0.01: below it (and within ``align_position_tol`` and
        ``align_heading_tol`` of its hold pose) the mode brakes to rest and aligns the wheels.
    align_time : float
        s in (0, 86400], default 0.1: time constant of that braking and of the wheel alignment.
    align_position_tol : float
        m in (0, 10000], default 0.002: the mode keeps its linear law until its
        position error is at most this (see :func:`stop_aligns`).
    align_heading_tol : float
        rad in (0, π], default 0.002: and its heading error at most this.
    align_wheel_tol : float
        rad in (0, π], default 0.001: and only if some wheel is farther than this from
        its angle parallel to the next motion (else there is nothing to align,
        and braking would only leave the pose).
    """

    align_speed: float = setting(0.01, SPEED, "m/s: below it, near its hold pose, the mode brakes to rest and "
                                 "aligns the wheels")
    align_time: float = setting(0.1, TIME, "s: time constant of the braking and of the wheel alignment")
    align_position_tol: float = setting(0.002, DISTANCE, "m: the linear law holds until the position error is "
                                        "at most this")
    align_heading_tol: float = setting(0.002, ANGLE, "rad: and the heading error at most this")
    align_wheel_tol: float = setting(0.001, ANGLE, "rad: and only if some wheel is farther than this from its "
                                     "angle parallel to the next motion")


def approach_tolerance(settings) -> float:
    """``approach_tol`` of a mode's typed settings: a rest kind's own, the default for any other kind."""
    return settings.approach_tol if isinstance(settings, RestSettings) else RestSettings().approach_tol


def next_motion_direction(pose, reference, approach_tol: float):
    """Unit field-frame direction of the robot's next motion, or None if no start is planned.

    Toward ``reference.start_pose`` when farther than ``approach_tol`` from it,
    else ``reference.start_direction`` (the reference's first motion after that start).

    Parameters
    ----------
    pose : array_like, shape (>=2,) or (n, >=2)
        Position(s); for rows the result has shape (n, 2), NaN where near and no direction; for a list
        or tuple of floats the direction toward the start is a tuple of two floats.
    reference : object
        Has ``start_pose`` (None: no further start) and ``start_direction``
        (:class:`hybrid.control.measurement.ReferenceSample`).
    approach_tol : float
    """
    start = reference.start_pose
    if start is None:
        return None
    if isinstance(pose, (list, tuple)):          # one pose of floats (the tick path): no arrays
        dx, dy = float(start[0]) - pose[0], float(start[1]) - pose[1]
        norm = math.hypot(dx, dy)
        return (dx / norm, dy / norm) if norm > approach_tol else reference.start_direction
    p = np.asarray(pose, dtype=float)
    d = np.asarray(reference.start_pose[:2], dtype=float) - p[..., :2]
    if p.ndim == 1:
        norm = math.hypot(float(d[0]), float(d[1]))
        return d / norm if norm > approach_tol else reference.start_direction
    norm = np.hypot(d[:, 0], d[:, 1])
    along = (np.full(2, np.nan) if reference.start_direction is None
             else np.asarray(reference.start_direction, dtype=float))
    far = norm > approach_tol
    return np.where(far[:, None], d / np.where(far, norm, 1.0)[:, None], along[None, :])


def aligned_wheels(pose, beta, direction) -> np.ndarray:
    """Wheel plane angles parallel to a field direction, each the representative nearest ``beta``."""
    psi = math.atan2(float(direction[1]), float(direction[0])) - float(pose[2])
    return np.array([float(b) + wrap_half_pi(psi - float(b)) for b in beta])


def alignment_error(pose, beta, direction) -> float:
    """The largest distance (rad) of a wheel from its angle parallel to ``direction`` (:func:`aligned_wheels`)."""
    psi = math.atan2(float(direction[1]), float(direction[0])) - float(pose[2])
    return max(abs(wrap_half_pi(psi - float(b))) for b in beta)


def initial_wheels(pose, reference, approach_tol: float, wheels: int = 4) -> np.ndarray:
    """The wheel angles of a robot at rest at ``pose`` at t = 0: aligned toward the first motion.

    ``reference`` as for :func:`next_motion_direction` (its sample at t = 0);
    all zero when no start is planned.
    """
    direction = next_motion_direction(pose, reference, approach_tol)
    zeros = np.zeros(wheels)
    return zeros if direction is None else aligned_wheels(pose, zeros, direction)


def stop_aligns(speed: float, direction, settings: StopSettings, *, position_error: float,
                heading_error: float, wheel_error: float) -> bool:
    """Whether a ``stop`` mode brakes and aligns the wheels instead of holding its pose.

    It does with a further start planned (``direction`` not None) once
    ``speed < align_speed``, ``position_error <= align_position_tol`` and
    ``|heading_error| <= align_heading_tol`` (``position_error`` = ``|e_xy|``,
    the distance to the hold point; ``heading_error`` = ``e_theta``), while
    ``wheel_error`` (:func:`alignment_error`) exceeds ``align_wheel_tol``: it then
    brakes the twist with time constant ``align_time`` and turns the wheels
    toward ``direction`` at rate ``(target - beta) / align_time``; the pose is
    no longer controlled, so what error is left stays. Until then the linear
    law holds the pose, so ``V_q4`` is left at most about ``max eig(P)
    (align_position_tol^2 + align_heading_tol^2 + align_speed^2)`` plus the
    heading rate the braking removes.
    """
    return (direction is not None and speed < settings.align_speed
            and position_error <= settings.align_position_tol and abs(heading_error) <= settings.align_heading_tol
            and wheel_error > settings.align_wheel_tol)


def align_command(pose, beta, twist, direction, settings: StopSettings) -> tuple[np.ndarray, np.ndarray]:
    """``(twist_rate, steering_rates)`` of a ``stop`` mode that aligns (see :func:`stop_aligns`).

    The twist is braked, ``-twist / align_time``; each wheel turns toward its
    representative of ``direction`` nearest its present angle, at
    ``(target - beta) / align_time``.
    """
    target = aligned_wheels(pose, beta, direction)
    return (-np.asarray(twist, dtype=float) / settings.align_time,
            (target - np.asarray(beta, dtype=float)) / settings.align_time)


def start_line(pose, beta, toward, time: float, speed: float, ramp: float) -> ModeReference:
    """The start line from ``pose`` along the wheels, its sign pointing along ``toward``.

    Parameters
    ----------
    pose : array_like, shape (3,)
        Posture at entry ``(X, Y, theta)``; the line holds its heading.
    beta : array_like, shape (4,)
        Wheel plane angles at entry (parallel; their mean modulo π is taken).
    toward : array_like, shape (2,)
        Field direction of the next motion (wheel planes are defined modulo π).
    time, speed, ramp : float
        Entry time, ``v0`` and the time in which the speed rises from 0 to ``v0``.
    """
    phi = float(pose[2]) + common_wheel_angle(beta)
    d = (math.cos(phi), math.sin(phi))
    if d[0] * float(toward[0]) + d[1] * float(toward[1]) < 0.0:
        d = (-d[0], -d[1])
    return ModeReference("start", (float(pose[0]), float(pose[1]), float(pose[2])), d, float(time), float(speed),
                         ramp=float(ramp))


@dataclass(frozen=True)
class ModeReference:
    """The reference one activation of a mode tracks.

    Parameters
    ----------
    kind : str
        ``"trajectory"``, ``"hold"`` or ``"start"``.
    point : tuple of float
        Hold pose, or the start line's origin ``(x, y, theta)``.
    direction : tuple of float
        Unit direction of the start line.
    time : float
        Entry time (start line).
    speed : float
        ``v0`` of the start line.
    ramp : float
        Time in which the start line's speed rises from 0 to ``v0`` (s).
    until : float
        A hold tracks the trajectory before this time, the hold pose from it on.
    """

    kind: str
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    direction: tuple[float, float] = (1.0, 0.0)
    time: float = 0.0
    speed: float = 0.0
    ramp: float = 1.0
    until: float = -math.inf

    @classmethod
    def hold(cls, pose, until: float = -math.inf) -> ModeReference:
        """Track the trajectory before ``until``, then hold ``pose`` ``(x, y, theta)`` (default: from the start)."""
        return cls("hold", (float(pose[0]), float(pose[1]), float(pose[2])), until=float(until))

    def values(self, t: float, trajectory) -> tuple[float, ...]:
        """The tracked pose, velocity and acceleration at ``t`` as 9 floats (field frame; the tick path).

        ``trajectory`` holds the trajectory reference's 9 floats at ``t``
        (:attr:`hybrid.control.measurement.ReferenceSample.values`).
        """
        if self.kind == "trajectory" or (self.kind == "hold" and t < self.until):
            return trajectory
        px, py, heading = self.point
        if self.kind == "hold":
            return (px, py, heading, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        tau, ramp, v0 = t - self.time, self.ramp, self.speed
        if tau <= 0.0:
            s = rate = accel = 0.0
        elif tau < ramp:
            integral, value, slope = smootherstep(tau / ramp)
            s, rate, accel = v0 * ramp * integral, v0 * value, v0 * slope / ramp
        else:
            s, rate, accel = v0 * (tau - 0.5 * ramp), v0, 0.0
        dx, dy = self.direction
        return (px + dx * s, py + dy * s, heading, dx * rate, dy * rate, 0.0, dx * accel, dy * accel, 0.0)

    def state(self, t: float, reference) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(pose, velocity, acceleration)`` tracked at ``t``, (3,) each, against a trajectory
        ``reference`` (``reference.values(t)``: 9 floats, as :class:`hybrid.plan.reference.Reference`)."""
        out = self.values(t, tuple(reference.values(t)))
        return np.array(out[0:3]), np.array(out[3:6]), np.array(out[6:9])
