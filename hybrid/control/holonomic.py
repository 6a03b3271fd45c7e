"""The holonomic tracking law of the rest modes (q0, q4): feed-forward plus PD on the whole posture.

With all four wheels steerable the robot can realize any body twist, so a
desired field-frame posture acceleration ``a = xi_ddot_ref + K x`` (``x`` the
error state on ``[x, y, theta]``, ``K`` the mode's design) is realized
directly: the body twist rate

    w_dot = (R(theta) a_xy + omega (vy, -vx), a_theta)

makes ``xi_ddot = a`` exactly (``d/dt R^T(theta) v = R^T(theta) (v_dot + omega
(-vy, vx))``), so on the nominal plant the error obeys ``x_dot = (A - B K) x``,
the mode's designed linear error model, with no regularization. Each wheel is
steered along its own velocity: the supervisor commands a moving wheel to the
plane angle of its velocity at the end of the hold (``follow_twist``); the
steering rates returned here are that velocity's turning rate,
``(u x u_dot) / (|u|^2 + s^2)`` with ``s`` = ``settings.speed_floor``, which
keeps a wheel at (or near) rest where it points instead of spinning it toward
the direction of a vanishing velocity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from automata.errors import SpecError
from hybrid.control.law import ControlOutput
from hybrid.control.settings import SPEED_FLOOR, KindSettings, setting

__all__ = ["holonomic_values", "HolonomicLaw", "HolonomicSettings", "DEFAULT_SPEED_FLOOR"]

#: Wheel speed (m/s) below which the steering rates are regularized (``settings.speed_floor``).
DEFAULT_SPEED_FLOOR = 0.01


@dataclass(frozen=True)
class HolonomicSettings(KindSettings):
    """The settings of the holonomic law (frozen), shared by the rest kinds.

    Parameters
    ----------
    speed_floor : float
        m/s in [1e-9, 1000], default 0.01: ``s`` of the steering-rate regularization.
    """

    speed_floor: float = setting(DEFAULT_SPEED_FLOOR, SPEED_FLOOR, "m/s: s of the steering-rate regularization "
                                 "(u x u_dot) / (|u|^2 + s^2)")


def holonomic_values(robot, theta: float, twist, accel, speed_floor: float):
    """The body twist rate and steering rates that realize a field posture acceleration.

    Parameters
    ----------
    robot : hybrid.robot.model.Robot
        For the wheel positions.
    theta : float
        Heading (rad).
    twist : sequence of float, shape (3,)
        Body twist ``(vx, vy, omega)``.
    accel : sequence of float, shape (3,)
        Desired ``(x_ddot, y_ddot, theta_ddot)`` in the field frame.
    speed_floor : float
        ``s`` of the steering-rate regularization (m/s).

    Returns
    -------
    twist_rate : tuple of float, shape (3,)
    steering_rates : list of float, shape (4,)
    """
    vx, vy, w = twist
    c, s = math.cos(theta), math.sin(theta)
    ax = c * accel[0] + s * accel[1] + w * vy
    ay = -s * accel[0] + c * accel[1] - w * vx
    aw = accel[2]
    floor = speed_floor * speed_floor
    rates = []
    for x, y in zip(robot.xs, robot.ys):
        ux, uy = vx - w * y, vy + w * x                   # the wheel centre's velocity ...
        dx, dy = ax - aw * y, ay + aw * x                 # ... and its rate
        rates.append((ux * dy - uy * dx) / (ux * ux + uy * uy + floor))
    return (ax, ay, aw), rates


class HolonomicLaw:
    """Base of the rest controllers: the design's gain on ``[x, y, theta]`` and :func:`holonomic_values`.

    Parameters
    ----------
    mode : automata.model.Mode
        Design on ``[x, y, theta]``.
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.
    settings : HolonomicSettings
        The mode's parsed settings (:func:`hybrid.settings.settings_of`).

    Raises
    ------
    SpecError
        If the design is not on the axes ``[x, y, theta]`` (located).
    """

    def __init__(self, mode, robot, spec, settings: HolonomicSettings) -> None:
        if mode.design is None or tuple(mode.design.axes) != ("x", "y", "theta"):
            found = None if mode.design is None else list(mode.design.axes)
            raise SpecError(f"controller {mode.controller!r}: found a design on axes {found}, expected one on "
                            "[x, y, theta]",
                            where=spec.where(f"modes.{mode.name}.design"))
        self.robot = robot
        self.gain = mode.design.gain
        self._gain_rows = tuple(tuple(row) for row in self.gain.tolist())
        self.speed_floor = settings.speed_floor

    def realize(self, measurement, accel, x) -> ControlOutput:
        """The output that realizes the field posture acceleration ``accel`` (3 floats), reporting ``x``."""
        v = measurement.values
        twist_rate, rates = holonomic_values(self.robot, v[2], v[7:10], accel, self.speed_floor)
        speed = math.hypot(v[7], v[8])
        along = (twist_rate[0] * v[7] + twist_rate[1] * v[8]) / speed if speed > 0.0 else 0.0
        return ControlOutput(twist_rate, rates, x, along)
