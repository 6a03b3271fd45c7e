"""The Rest super-mode's controllers: start from rest (q0) and stop at a waypoint (q4).

Both reuse the cross-driving law (:func:`hybrid.cross_driving.translation_law`)
with the mode's own design on ``(x, y)``, as the seed does (§2.4), but with
their own reference:

* **q0, start** (kind ``start``). At entry the wheels are parallel (the
  ``start`` guard checks ``beta_spread``); the reference is the straight line
  from the entry position along the wheels, ``p0 + d v_ref (t - t0)``, with
  velocity ``d v_ref``. The seed asks for ``eta_ref = 2 n``; Σ/η degenerate
  for cross driving, so we use the speed analogue ``v_ref = f n l12`` with
  ``f = settings.eta_ref_factor`` (default 2), ``n`` the spec parameter ``n``
  and ``l12`` the distance between wheels 1 and 2: the speed of a pair-(1, 2)
  motion at driving rate ``f n`` with the wheels straight. The sign of ``d``
  (wheel planes are defined modulo π) points toward the next motion.
* **q4, stop** (kind ``stop``). The reference is the hold point with
  ``xi_dot_ref = 0``: on entry by a transition, the waypoint where the
  reference comes to rest (a step in the reference, as in the seed's Fig. 5);
  on reset, the present position. Once slower than ``settings.align_speed``
  and with a further start planned, the robot brakes to rest (time constant
  ``settings.align_time``) and turns all wheels
  parallel toward the next motion, so that the ``start`` guard
  (``beta_spread <= parallel_tol``) can hold.

The next motion's direction: toward the pose where the reference next starts
if the robot is farther than ``settings.approach_tol`` from it, else along
the reference's first motion after that start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from automata.errors import SpecError
from hybrid.control_law import ControlOutput, common_wheel_angle, error_state, positive_setting
from hybrid.cross_driving import translation_law, translation_settings
from hybrid.measurement import wrap_half_pi

__all__ = ["StartController", "StopController", "next_motion_direction", "aligned_wheels"]

_ZERO3 = np.zeros(3)


def next_motion_direction(pose, reference, approach_tol: float) -> np.ndarray | None:
    """Unit field-frame direction of the robot's next motion, or None if no start is planned."""
    if reference.start_pose is None:
        return None
    d = np.asarray(reference.start_pose[:2], dtype=float) - np.asarray(pose[:2], dtype=float)
    norm = math.hypot(float(d[0]), float(d[1]))
    if norm > approach_tol:
        return d / norm
    return reference.start_direction


def aligned_wheels(pose, beta, direction) -> np.ndarray:
    """Wheel plane angles parallel to a field direction, each the representative nearest ``beta``."""
    psi = math.atan2(float(direction[1]), float(direction[0])) - float(pose[2])
    return np.array([float(b) + wrap_half_pi(psi - float(b)) for b in beta])


@dataclass(frozen=True)
class StartMemory:
    """q0's reference line: origin, unit direction, entry time, speed."""

    origin: tuple[float, float]
    direction: tuple[float, float]
    time: float
    speed: float


class StartController:
    """Controller kind ``start`` (mode q0).

    Parameters
    ----------
    mode : automata.model.Mode
        Design on ``[x, y]``; settings ``eta_ref_factor`` (default 2),
        ``approach_tol`` (m, default 0.1), ``speed_floor``, ``omega_gain``.
    robot : hybrid.robot.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        Must define the parameter ``n``.
    """

    def __init__(self, mode, robot, spec) -> None:
        self.robot = robot
        self.speed_floor, self.omega_gain = translation_settings(mode, spec)
        self.gain = mode.design.gain
        if "n" not in spec.parameters:
            raise SpecError("controller 'start' needs the parameter 'n' (the rest guard |eta| >= n)",
                            where=spec.where("parameters"))
        factor = positive_setting(mode, spec, "eta_ref_factor") if "eta_ref_factor" in mode.settings else 2.0
        wheelbase = math.hypot(robot.xs[0] - robot.xs[1], robot.ys[0] - robot.ys[1])
        self.speed = factor * spec.value("n") * wheelbase
        self.approach_tol = (positive_setting(mode, spec, "approach_tol")
                             if "approach_tol" in mode.settings else 0.1)

    def enter(self, t, measurement, reference, *, initial: bool = False) -> StartMemory:
        """Fix the reference line along the wheels, pointing toward the next motion."""
        phi = float(measurement.pose[2]) + common_wheel_angle(measurement.beta)
        d = (math.cos(phi), math.sin(phi))
        toward = next_motion_direction(measurement.pose, reference, self.approach_tol)
        if toward is None:
            toward = reference.velocity[:2]
        if d[0] * float(toward[0]) + d[1] * float(toward[1]) < 0.0:
            d = (-d[0], -d[1])
        return StartMemory((float(measurement.pose[0]), float(measurement.pose[1])), d, float(t), self.speed)

    def error(self, t, measurement, reference, memory: StartMemory):
        """The error state ``x0`` against the line along the wheels."""
        s = memory.speed * (t - memory.time)
        dx, dy = memory.direction
        ref_pose = (memory.origin[0] + dx * s, memory.origin[1] + dy * s, 0.0)
        ref_vel = (dx * memory.speed, dy * memory.speed, 0.0)
        return error_state(("x", "y"), measurement.pose, measurement.velocity, ref_pose, ref_vel)

    def command(self, t, measurement, reference, memory: StartMemory) -> ControlOutput:
        """Track the line with the cross-driving law."""
        x = self.error(t, measurement, reference, memory)
        accel = self.gain @ x
        twist_rate, rates, along = translation_law(self.robot, measurement.pose, measurement.beta,
                                                   measurement.twist, accel, speed_floor=self.speed_floor,
                                                   omega_gain=self.omega_gain)
        return ControlOutput(twist_rate, rates, x, along)


class StopController:
    """Controller kind ``stop`` (mode q4).

    Parameters
    ----------
    mode : automata.model.Mode
        Design on ``[x, y]``; settings ``align_speed`` (m/s, default 0.01),
        ``align_time`` (s, default 0.1: time constant of the wheel alignment),
        ``approach_tol`` (m, default 0.1), ``speed_floor``, ``omega_gain``.
    robot : hybrid.robot.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.
    """

    def __init__(self, mode, robot, spec) -> None:
        self.robot = robot
        self.speed_floor, self.omega_gain = translation_settings(mode, spec)
        self.gain = mode.design.gain
        defaults = {"align_speed": 0.01, "align_time": 0.1, "approach_tol": 0.1}
        for key, value in defaults.items():
            setattr(self, key, positive_setting(mode, spec, key) if key in mode.settings else value)

    def enter(self, t, measurement, reference, *, initial: bool = False) -> tuple[float, float]:
        """The hold point: the present position on reset, else where the reference comes to rest."""
        point = measurement.pose if initial or reference.rest_pose is None else reference.rest_pose
        return (float(point[0]), float(point[1]))

    def error(self, t, measurement, reference, memory: tuple[float, float]):
        """The error state ``x4`` against the hold point (``xi_dot_ref = 0``)."""
        return error_state(("x", "y"), measurement.pose, measurement.velocity, (memory[0], memory[1], 0.0), _ZERO3)

    def command(self, t, measurement, reference, memory: tuple[float, float]) -> ControlOutput:
        """Brake toward the hold point; at rest, align the wheels for the next start."""
        x = self.error(t, measurement, reference, memory)
        direction = next_motion_direction(measurement.pose, reference, self.approach_tol)
        if direction is not None and measurement.variables["speed"] < self.align_speed:
            target = aligned_wheels(measurement.pose, measurement.beta, direction)
            rates = (target - measurement.beta) / self.align_time
            return ControlOutput(-measurement.twist / self.align_time, rates, x, 0.0, follow_twist=False)
        accel = self.gain @ x
        twist_rate, rates, along = translation_law(self.robot, measurement.pose, measurement.beta,
                                                   measurement.twist, accel, speed_floor=self.speed_floor,
                                                   omega_gain=self.omega_gain)
        return ControlOutput(twist_rate, rates, x, along)
