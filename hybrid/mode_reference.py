"""What each controller kind tracks: the trajectory, a hold point or the start line.

One statement of the references, read by the runtime's rest controllers
(:mod:`hybrid.rest`) and by the verifier's report of the transitions (which
ones step the reference):

* ``feedback_linearization``, ``cross_driving`` -- kind ``"trajectory"``: the
  trajectory reference ``(xi_ref(t), xi_dot_ref(t))``;
* ``stop`` (q4) -- kind ``"hold"``: a hold point with zero velocity (the
  waypoint where the reference comes to rest; the present position at reset);
* ``start`` (q0) -- kind ``"start"``: the line from the entry position along
  the wheels, ``p0 + d v0 (t - t0)`` with velocity ``d v0``, ``v0 = f n l12``
  (``f = settings.eta_ref_factor``, default 2, ``n`` the spec parameter,
  ``l12`` the distance between wheels 1 and 2), ``d`` pointing toward the next
  motion. Its position error is zero at entry by construction.

Pure: numpy and the controllers' shared helpers, no plant, no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from automata.errors import SpecError
from hybrid.control_law import common_wheel_angle, positive_setting
from hybrid.measurement import beta_spread, wrap_half_pi, wrap_pi

__all__ = ["ModeReference", "reference_kind", "resets_position", "start_speed", "start_line",
           "RestSettings", "next_motion_direction", "aligned_wheels", "initial_wheels", "stop_aligns", "align_command"]

_KINDS = {"stop": "hold", "start": "start"}


def reference_kind(mode) -> str:
    """``"hold"``, ``"start"`` or ``"trajectory"``: the reference a mode's controller tracks."""
    return _KINDS.get(mode.controller, "trajectory")


def resets_position(mode) -> bool:
    """True when entering the mode sets its position error to zero (the start line)."""
    return reference_kind(mode) == "start"


def start_speed(robot, spec, mode) -> float:
    """``v0 = f n l12`` of a ``start`` mode (m/s): a pair-(1, 2) motion at driving rate ``f n``.

    Parameters
    ----------
    robot : hybrid.robot.Robot
        For ``l12``, the distance between wheels 1 and 2.
    spec : automata.model.Spec
        Must define the parameter ``n``.
    mode : automata.model.Mode
        Optional setting ``eta_ref_factor`` (``f``, default 2).

    Raises
    ------
    SpecError
        If ``n`` is not a parameter or ``eta_ref_factor`` is not a positive number.
    """
    if "n" not in spec.parameters:
        raise SpecError("controller 'start': found no parameter 'n'; expected it (the rest guard |eta| >= n)",
                        where=spec.where("parameters"))
    factor = positive_setting(mode, spec, "eta_ref_factor") if "eta_ref_factor" in mode.settings else 2.0
    wheelbase = math.hypot(robot.xs[0] - robot.xs[1], robot.ys[0] - robot.ys[1])
    return factor * spec.value("n") * wheelbase


@dataclass(frozen=True)
class RestSettings:
    """The rest modes' alignment settings (``settings`` of a ``start`` or ``stop`` mode).

    Parameters
    ----------
    align_speed : float
        m/s (default 0.01): below it (and within ``align_position_tol`` of its hold
        point) a ``stop`` mode brakes to rest and aligns the wheels.
    align_time : float
        s (default 0.1): time constant of that braking and of the wheel alignment.
    approach_tol : float
        m (default 0.1): farther than this from the next start pose, the next
        motion points toward it (see :func:`next_motion_direction`).
    align_position_tol : float
        m (default 0.002): a ``stop`` mode keeps its linear law until its
        position error is at most this (see :func:`stop_aligns`).
    """

    align_speed: float = 0.01
    align_time: float = 0.1
    approach_tol: float = 0.1
    align_position_tol: float = 0.002

    @classmethod
    def of(cls, mode, spec) -> RestSettings:
        """The settings of ``mode`` (defaults where absent).

        Raises
        ------
        SpecError
            If a present setting is not a positive number (located).
        """
        keys = ("align_speed", "align_time", "approach_tol", "align_position_tol")
        values = {key: positive_setting(mode, spec, key) for key in keys if key in mode.settings}
        return cls(**values)


def next_motion_direction(pose, reference, approach_tol: float):
    """Unit field-frame direction of the robot's next motion, or None if no start is planned.

    Toward ``reference.start_pose`` when farther than ``approach_tol`` from it,
    else ``reference.start_direction`` (the reference's first motion after that start).

    Parameters
    ----------
    pose : array_like, shape (>=2,) or (n, >=2)
        Position(s); for rows the result has shape (n, 2), NaN where near and no direction.
    reference : object
        Has ``start_pose`` (None: no further start) and ``start_direction``
        (:class:`hybrid.measurement.ReferenceSample`).
    approach_tol : float
    """
    if reference.start_pose is None:
        return None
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


def initial_wheels(pose, reference, approach_tol: float, wheels: int = 4) -> np.ndarray:
    """The wheel angles of a robot at rest at ``pose`` at t = 0: aligned toward the first motion.

    ``reference`` as for :func:`next_motion_direction` (its sample at t = 0);
    all zero when no start is planned.
    """
    direction = next_motion_direction(pose, reference, approach_tol)
    zeros = np.zeros(wheels)
    return zeros if direction is None else aligned_wheels(pose, zeros, direction)


def stop_aligns(speed: float, direction, settings: RestSettings, *, position_error: float) -> bool:
    """Whether a ``stop`` mode brakes and aligns the wheels instead of holding its point.

    It does with a further start planned (``direction`` not None) once both
    ``speed < align_speed`` and ``position_error <= align_position_tol``
    (``position_error`` = ``|e_xy|``, the distance to the hold point): it then
    brakes the twist with time constant ``align_time`` and turns the wheels
    toward ``direction`` at rate ``(target - beta) / align_time``; the
    position is no longer controlled. Until then the linear law holds the
    point, so ``V_q4`` is left at most ``max eig(P) (align_position_tol^2 +
    align_speed^2)`` and in practice near ``P``'s form at the slow pole.
    """
    return (direction is not None and speed < settings.align_speed
            and position_error <= settings.align_position_tol)


def align_command(pose, beta, twist, direction, settings: RestSettings) -> tuple[np.ndarray, np.ndarray]:
    """``(twist_rate, steering_rates)`` of a ``stop`` mode that aligns (see :func:`stop_aligns`).

    The twist is braked, ``-twist / align_time``; each wheel turns toward its
    representative of ``direction`` nearest its present angle, at
    ``(target - beta) / align_time``.
    """
    target = aligned_wheels(pose, beta, direction)
    return (-np.asarray(twist, dtype=float) / settings.align_time,
            (target - np.asarray(beta, dtype=float)) / settings.align_time)


def start_line(pose, beta, toward, time: float, speed: float) -> ModeReference:
    """The start line from ``pose`` along the wheels, its sign pointing along ``toward``.

    Parameters
    ----------
    pose : array_like, shape (3,)
        Posture at entry ``(X, Y, theta)``.
    beta : array_like, shape (4,)
        Wheel plane angles at entry (parallel; their mean modulo π is taken).
    toward : array_like, shape (2,)
        Field direction of the next motion (wheel planes are defined modulo π).
    time, speed : float
        Entry time and ``v0``.
    """
    phi = float(pose[2]) + common_wheel_angle(beta)
    d = (math.cos(phi), math.sin(phi))
    if d[0] * float(toward[0]) + d[1] * float(toward[1]) < 0.0:
        d = (-d[0], -d[1])
    return ModeReference("start", (float(pose[0]), float(pose[1])), d, float(time), float(speed))


@dataclass(frozen=True)
class ModeReference:
    """The reference one activation of a mode tracks.

    Parameters
    ----------
    kind : str
        ``"trajectory"``, ``"hold"`` or ``"start"``.
    point : tuple of float
        Hold point, or the start line's origin (x, y).
    direction : tuple of float
        Unit direction of the start line.
    time : float
        Entry time (start line).
    speed : float
        ``v0`` of the start line.
    """

    kind: str
    point: tuple[float, float] = (0.0, 0.0)
    direction: tuple[float, float] = (1.0, 0.0)
    time: float = 0.0
    speed: float = 0.0

    @classmethod
    def hold(cls, point) -> ModeReference:
        """A hold point ``(x, y)`` (further entries of ``point`` are ignored)."""
        return cls("hold", (float(point[0]), float(point[1])))

    def pose_velocity(self, t: float, *, heading: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """``(pose, velocity)`` of a hold point or start line at ``t`` (field frame, (3,) each).

        The modes do not control the heading: the pose carries ``heading``, the
        velocity a zero heading rate.

        Raises
        ------
        ValueError
            For kind ``"trajectory"``, whose pose is the plan's (see :meth:`at`).
        """
        values = self.values(t, heading=heading)
        return np.array(values[0:3]), np.array(values[3:6])

    def values(self, t: float, *, heading: float = 0.0) -> tuple[float, ...]:
        """:meth:`pose_velocity` as 6 floats ``(x, y, heading, x_dot, y_dot, 0)`` (the tick path).

        Raises
        ------
        ValueError
            For kind ``"trajectory"``.
        """
        if self.kind == "hold":
            return (self.point[0], self.point[1], heading, 0.0, 0.0, 0.0)
        if self.kind != "start":
            raise ValueError(f"a {self.kind!r} reference has no pose of its own")
        s = self.speed * (t - self.time)
        dx, dy = self.direction
        return (self.point[0] + dx * s, self.point[1] + dy * s, heading, dx * self.speed, dy * self.speed, 0.0)

    def at(self, t: float, reference) -> tuple[np.ndarray, np.ndarray]:
        """``(pose, velocity)`` tracked at time ``t`` against a trajectory reference.

        ``reference.state(t)`` gives the trajectory; for ``hold`` and ``start``
        the heading entries are the trajectory's (the penalties never read them).
        """
        pose, vel, _ = reference.state(t)
        if self.kind == "trajectory":
            return pose, vel
        return self.pose_velocity(t, heading=float(pose[2]))
