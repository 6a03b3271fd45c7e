"""What each controller kind tracks: the trajectory, a hold point or the start line.

One statement of the references, read by the runtime's rest controllers
(:mod:`hybrid.rest`) and by the verifier (which predicts the mode sequence
and the reference steps at the switches from them):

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

__all__ = ["ModeReference", "reference_kind", "resets_position", "start_speed", "start_line"]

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
        raise SpecError("controller 'start' needs the parameter 'n' (the rest guard |eta| >= n)",
                        where=spec.where("parameters"))
    factor = positive_setting(mode, spec, "eta_ref_factor") if "eta_ref_factor" in mode.settings else 2.0
    wheelbase = math.hypot(robot.xs[0] - robot.xs[1], robot.ys[0] - robot.ys[1])
    return factor * spec.value("n") * wheelbase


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
        if self.kind == "hold":
            return np.array([self.point[0], self.point[1], heading]), np.zeros(3)
        if self.kind != "start":
            raise ValueError(f"a {self.kind!r} reference has no pose of its own")
        s = self.speed * (t - self.time)
        dx, dy = self.direction
        return (np.array([self.point[0] + dx * s, self.point[1] + dy * s, heading]),
                np.array([dx * self.speed, dy * self.speed, 0.0]))

    def at(self, t: float, reference) -> tuple[np.ndarray, np.ndarray]:
        """``(pose, velocity)`` tracked at time ``t`` against a trajectory reference.

        ``reference.state(t)`` gives the trajectory; for ``hold`` and ``start``
        the heading entries are the trajectory's (the penalties never read them).
        """
        pose, vel, _ = reference.state(t)
        if self.kind == "trajectory":
            return pose, vel
        return self.pose_velocity(t, heading=float(pose[2]))
