"""Cross driving (mode q3; seed 002 §2.3): all wheels parallel, heading held.

With all wheels parallel at the body angle ``beta`` and ``theta_dot = 0`` the
robot is a translational double integrator on ``(X, Y)``. Σ/η cannot describe
it (Σ vanishes at ``beta = ±π/2``, DESIGN.md), so the driving state is the
signed speed ``v`` along the common wheel direction ``u`` (the direction of
the velocity above ``speed_floor``, the wheels' mean plane angle below it) and
the common steering rate turns that direction:

    d/dt (v u) = v_dot u + v beta_dot u_perp.

A desired body-frame acceleration ``a`` (from the mode's design, ``a =
xi_ddot_ref + K3 x3`` rotated into the body) splits into ``v_dot = a·u`` and
``beta_dot = (a·u_perp) / v``. At low speed the sideways part is realized only
as ``a·u_perp · v² / (v² + s²)`` (``s`` = ``settings.speed_floor``): a robot at
rest cannot accelerate across its wheels, and the steering rate
``(a·u_perp) v / (v² + s²)`` stays bounded — no division by zero. Any residual
rotation (entering from q1/q2 with the wheels not yet parallel) decays as
``omega_dot = -k_omega omega``; the wheels follow the moving ICR
(``robot.wheel_angle_rates``), so they become parallel as ``omega → 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from automata.errors import SpecError
from hybrid.control.law import (
    ControlOutput,
    axis_positions,
    common_wheel_angle,
    error_state,
    error_values,
    field_velocity,
    gain_rows,
    gain_times,
)
from hybrid.control.settings import GAIN, SPEED_FLOOR, KindSettings, setting
from hybrid.robot import kinematics as kin

__all__ = ["CrossDrivingController", "CrossDrivingSettings", "TranslationController", "translation_law",
           "translation_values"]

#: Posture positions of the translational design axes (x, y).
XY = axis_positions(("x", "y"))

def translation_law(robot, pose, beta, twist, accel, *, speed_floor: float, omega_gain: float):
    """Realize a field-frame translational acceleration with parallel wheels.

    Parameters
    ----------
    robot : hybrid.robot.model.Robot
        For the wheel geometry.
    pose, beta, twist : array_like
        ``(X, Y, theta)``, wheel plane angles, body twist.
    accel : array_like, shape (2,)
        Desired field-frame acceleration of the centre of mass.
    speed_floor : float
        ``s`` of the low-speed regularization (m/s).
    omega_gain : float
        Decay rate of a residual yaw rate (1/s).

    Returns
    -------
    twist_rate : ndarray, shape (3,)
    steering_rates : ndarray, shape (4,)
    along : float
        ``v_dot``, the acceleration along the wheels.
    """
    twist_rate, rates, along = translation_values(robot, float(pose[2]), kin.as_floats(beta), kin.as_floats(twist),
                                                  kin.as_floats(accel), speed_floor, omega_gain)
    return np.array(twist_rate), np.array(rates, dtype=float), along


def translation_values(robot, theta: float, beta, twist, accel, speed_floor: float, omega_gain: float):
    """:func:`translation_law` on floats (the tick path): ``(twist_rate, steering_rates, along)`` as a
    3-tuple, a list of 4 and a float; ``beta``, ``twist``, ``accel`` sequences of floats."""
    vx, vy, w = twist
    c, s = math.cos(theta), math.sin(theta)
    # the body twist derivative that gives this field acceleration while yawing at w
    ax, ay = (c * accel[0] + s * accel[1]) + w * vy, (-s * accel[0] + c * accel[1]) - w * vx
    speed = math.hypot(vx, vy)
    if speed > speed_floor:
        ux, uy = vx / speed, vy / speed
    else:
        # slower than the floor: the wheels, not a residual velocity, say where the robot can go
        angle = common_wheel_angle(beta)
        ux, uy = math.cos(angle), math.sin(angle)
    v = vx * ux + vy * uy
    along = ax * ux + ay * uy
    perp = (-ax * uy + ay * ux) * v * v / (v * v + speed_floor * speed_floor)
    twist_rate = (along * ux - perp * uy, along * uy + perp * ux, -omega_gain * w)
    return twist_rate, kin.wheel_angle_rate_values(twist, twist_rate, robot.xs, robot.ys), along


@dataclass(frozen=True)
class CrossDrivingSettings(KindSettings):
    """The settings of a translational mode (``cross_driving``; frozen).

    Parameters
    ----------
    speed_floor : float
        m/s in [1e-9, 1000], default 0.05: ``s`` of the low-speed regularization.
    omega_gain : float or None
        1/s in (0, 10000]: decay rate of a residual yaw rate; None (default): the
        design's velocity gain on the x axis, ``K[0, 2]``.
    """

    speed_floor: float = setting(0.05, SPEED_FLOOR, "m/s: s of the low-speed regularization v^2 / (v^2 + s^2)")
    omega_gain: float | None = setting(None, GAIN, "1/s: decay rate of a residual yaw rate (default: the "
                                       "design's velocity gain on x, K[0, 2])")


class TranslationController:
    """Base of the controllers that drive with parallel wheels: realizes a desired field
    acceleration with :func:`translation_law`.

    Parameters
    ----------
    mode : automata.model.Mode
        Design on the axes ``[x, y]``.
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.
    settings : CrossDrivingSettings
        ``speed_floor`` and ``omega_gain``.

    Raises
    ------
    SpecError
        If the design is not on the axes ``[x, y]`` (located).
    """

    def __init__(self, mode, robot, spec, settings: CrossDrivingSettings) -> None:
        if mode.design is None or tuple(mode.design.axes) != ("x", "y"):
            found = None if mode.design is None else list(mode.design.axes)
            raise SpecError(f"controller {mode.controller!r}: found a design on axes {found}, expected one on "
                            "[x, y]", where=spec.where(f"modes.{mode.name}.design"))
        self.robot = robot
        self.gain = mode.design.gain
        self.speed_floor = settings.speed_floor
        self.omega_gain = float(self.gain[0, 2]) if settings.omega_gain is None else settings.omega_gain
        self._gain_rows = gain_rows(self.gain)

    def realize(self, measurement, accel, x) -> ControlOutput:
        """The output that realizes the field acceleration ``accel`` (2 floats), reporting the error ``x``."""
        v = measurement.values
        twist_rate, rates, along = translation_values(self.robot, v[2], v[3:7], v[7:10], accel, self.speed_floor,
                                                      self.omega_gain)
        return ControlOutput(twist_rate, rates, x, along)


class CrossDrivingController(TranslationController):
    """Controller kind ``cross_driving`` (mode q3): track ``(X, Y)`` with ``theta_dot = 0``.

    Parameters
    ----------
    mode : automata.model.Mode
        Design on the axes ``[x, y]``.
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.
    settings : CrossDrivingSettings
        ``speed_floor`` (m/s) and ``omega_gain`` (1/s).
    """

    def enter(self, t, measurement, reference, *, initial: bool = False):
        """No memory: the law depends on the present state only."""
        return None

    def error(self, t, measurement, reference, memory):
        """The error state ``x3`` (axes x, y) of a measurement."""
        return error_state(("x", "y"), measurement.pose, measurement.velocity, reference.pose, reference.velocity)

    def command(self, t, measurement, reference, memory) -> ControlOutput:
        """``a = xi_ddot_ref + K3 x3`` on (x, y), realized by :func:`translation_law`."""
        v, r = measurement.values, reference.values
        x = error_values(XY, v[0:3], field_velocity(v), r[0:3], r[3:6])
        kx, ky = gain_times(self._gain_rows, x)
        return self.realize(measurement, (r[6] + kx, r[7] + ky), x)
