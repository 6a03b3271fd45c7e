"""The mode-free swerve tracker (controller kind ``swerve``): a baseline for the supervisor.

Velocity and acceleration feed-forward plus PD on the pose, realized as a body
twist rate; every moving wheel is steered along its own velocity (the
supervisor's ``follow_twist``), so no wheel parametrization and no singularity
is involved. With ``e = xi_ref - xi`` and ``x = [e; e_dot]`` on the axes
``(x, y, theta)`` the desired posture acceleration is

    xi_ddot = xi_ddot_ref + K x,

and the body twist ``w = R(theta) xi_dot`` (R field to vehicle) must change at

    w_dot = R(theta) xi_ddot + omega (w_y, -w_x, 0),

the last term the rotation of the frame (``d/dt R = -omega S R``). On the
nominal kinematic plant (``w_dot`` = the commanded twist rate) the error then
obeys ``x_dot = (A - B K) x`` exactly: the kind has a linear error design and
a certificate like q1/q2, without their validity guards.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from automata.errors import SpecError
from hybrid.control.law import ControlOutput, gain_rows, gain_times, posture_error
from hybrid.control.settings import KindSettings
from hybrid.robot import kinematics as kin

__all__ = ["SwerveController", "SwerveSettings", "posture_twist_rate", "require_axes"]


def posture_twist_rate(theta: float, twist, accel) -> tuple[float, float, float]:
    """The body twist rate that gives the field posture acceleration ``accel`` (3 floats).

    ``twist`` is the present body twist ``(vx, vy, omega)``.
    """
    vx, vy, w = twist
    c, s = math.cos(theta), math.sin(theta)
    return (c * accel[0] + s * accel[1] + w * vy, -s * accel[0] + c * accel[1] - w * vx, accel[2])


def require_axes(mode, spec, axes: tuple[str, ...]) -> None:
    """Raise a located SpecError unless the mode's design is on ``axes``."""
    if mode.design is None or tuple(mode.design.axes) != axes:
        found = None if mode.design is None else list(mode.design.axes)
        raise SpecError(f"controller {mode.controller!r}: found a design on axes {found}, expected one on "
                        f"{list(axes)}",
                        where=spec.where(f"modes.{mode.name}.design"))


@dataclass(frozen=True)
class SwerveSettings(KindSettings):
    """The settings of a ``swerve`` mode: none (its gains are its design's)."""


class SwerveController:
    """Controller kind ``swerve``: PD plus feed-forward on ``(x, y, theta)``, wheels along their velocity.

    Parameters
    ----------
    mode : automata.model.Mode
        Design on the axes ``[x, y, theta]``.
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.
    settings : KindSettings
        The mode's parsed settings (:class:`SwerveSettings`: none; a subclass's own).
    """

    def __init__(self, mode, robot, spec, settings: KindSettings) -> None:
        require_axes(mode, spec, ("x", "y", "theta"))
        self.robot = robot
        self.gain = mode.design.gain
        self._gain_rows = gain_rows(self.gain)

    def enter(self, t, measurement, reference, *, initial: bool = False):
        """No memory: the law depends on the present state only."""
        return None

    def error(self, t, measurement, reference, memory):
        """The error state ``x`` (axes x, y, theta) of a measurement."""
        return np.array(posture_error(measurement.values, reference.values))

    def accelerate(self, measurement, reference) -> tuple[list[float], tuple[float, float, float]]:
        """``(x, xi_ddot_ref + K x)``: the error and the desired field posture acceleration."""
        r = reference.values
        x = posture_error(measurement.values, reference.values)
        k = gain_times(self._gain_rows, x)
        return x, (r[6] + k[0], r[7] + k[1], r[8] + k[2])

    def command(self, t, measurement, reference, memory) -> ControlOutput:
        """The body twist rate of the desired acceleration; wheels follow the moving ICR."""
        v = measurement.values
        x, accel = self.accelerate(measurement, reference)
        twist = v[7:10]
        rate = posture_twist_rate(v[2], twist, accel)
        return ControlOutput(rate, kin.wheel_angle_rate_values(twist, rate, self.robot.xs, self.robot.ys), x)
