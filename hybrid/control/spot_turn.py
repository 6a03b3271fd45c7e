"""Turn on the spot (controller kind ``spot_turn``): heading error under a PD law, no translation.

Every wheel is turned perpendicular to its position vector (the spot-turn angle
``beta_i = atan2(x_i, -y_i)`` modulo π, the plane angle of the velocity
``omega (-y_i, x_i)`` of a pure rotation), the translation is braked to rest
(``w_xy_dot = -k_brake w_xy``, ``settings.brake_gain``, default the design's
rate gain) and the heading follows the mode's design on the axis ``theta``:

    theta_ddot = theta_ddot_ref + K x,    x = [e_theta; e_theta_dot],

exactly on the nominal plant, so the mode has the design's certificate. It
closes the supervisor's "no exit" gap: with both wheel pairs invalid and the
heading error at or above ``a`` neither q1/q2 nor cross driving applies, and
the heading must be brought back without Σ/η. Wheels at rest turn toward the
spot-turn angles at ``settings.align_gain`` (1/s, default 10); moving wheels
follow their velocity (which a pure rotation makes the spot-turn angle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hybrid.control.law import (
    ControlOutput,
    axis_positions,
    error_values,
    field_velocity,
    gain_rows,
    gain_times,
)
from hybrid.control.measurement import wrap_half_pi
from hybrid.control.settings import GAIN, KindSettings, setting
from hybrid.control.swerve import require_axes
from hybrid.robot import kinematics as kin

__all__ = ["SpotTurnController", "SpotTurnSettings", "spot_angles"]

_THETA = axis_positions(("theta",))


def spot_angles(xs, ys) -> list[float]:
    """Plane angles (in (−π/2, π/2]) that put every wheel tangent to a rotation about the centre."""
    return [wrap_half_pi(math.atan2(x, -y)) for x, y in zip(xs, ys)]


@dataclass(frozen=True)
class SpotTurnSettings(KindSettings):
    """The settings of a ``spot_turn`` mode (frozen).

    Parameters
    ----------
    brake_gain : float or None
        1/s in (0, 10000]: rate at which the translation is braked; None (default): the
        design's rate gain ``K[0, 1]``.
    align_gain : float
        1/s in (0, 10000], default 10: rate at which wheels at rest turn toward the spot-turn angles.
    """

    brake_gain: float | None = setting(None, GAIN, "1/s: rate at which the translation is braked "
                                       "(default: the design's rate gain K[0, 1])")
    align_gain: float = setting(10.0, GAIN, "1/s: rate at which wheels at rest turn toward the spot-turn angles")


class SpotTurnController:
    """Controller kind ``spot_turn``.

    Parameters
    ----------
    mode : automata.model.Mode
        Design on the axis ``[theta]``.
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.
    settings : SpotTurnSettings
        ``brake_gain`` and ``align_gain``.
    """

    def __init__(self, mode, robot, spec, settings: SpotTurnSettings) -> None:
        require_axes(mode, spec, ("theta",))
        self.robot = robot
        self.gain = mode.design.gain
        self._gain_rows = gain_rows(self.gain)
        self.brake = float(self.gain[0, 1]) if settings.brake_gain is None else settings.brake_gain
        self.align = settings.align_gain
        self.angles = spot_angles(robot.xs, robot.ys)

    def enter(self, t, measurement, reference, *, initial: bool = False):
        """No memory: the law depends on the present state only."""
        return None

    def error(self, t, measurement, reference, memory):
        """The heading error state ``[e_theta, e_theta_dot]``."""
        return np.array(self._error(measurement, reference))

    @staticmethod
    def _error(measurement, reference) -> list[float]:
        v, r = measurement.values, reference.values
        return error_values(_THETA, v[0:3], field_velocity(v), r[0:3], r[3:6])

    def command(self, t, measurement, reference, memory) -> ControlOutput:
        """Brake the translation, turn the heading by the design, wheels toward the spot-turn angles."""
        v, r = measurement.values, reference.values
        x = self._error(measurement, reference)
        (k,) = gain_times(self._gain_rows, x)
        twist = v[7:10]
        rate = (-self.brake * twist[0], -self.brake * twist[1], r[8] + k)
        rates = kin.wheel_angle_rate_values(twist, rate, self.robot.xs, self.robot.ys)
        for i, (b, target) in enumerate(zip(v[3:7], self.angles)):
            if rates[i] == 0.0:                                    # a wheel at rest: turn it into place
                rates[i] = self.align * wrap_half_pi(target - b)
        return ControlOutput(rate, rates, x)
