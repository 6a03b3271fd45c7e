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
from functools import cached_property

from automata.errors import SpecError
from hybrid.control.law import ControlOutput, linear_code, quadratic_code
from hybrid.control.settings import SPEED_FLOOR, KindSettings, setting
from hybrid.robot.kinematics import FORMULA_NAMES, compile_function, float_literal

__all__ = ["holonomic_values", "HOLONOMIC_CODE", "WHEEL_RATE_CODE", "HolonomicLaw", "HolonomicSettings",
           "DEFAULT_SPEED_FLOOR"]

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


#: The body twist rate ``(ax, ay, aw)`` that realizes the field posture acceleration ``(fx, fy, ft)`` at the
#: heading ``theta`` under the body twist ``(vx, vy, w)`` (``cos``, ``sin`` in scope; ``c, s`` left set), then
#: per wheel at ``(x, y)`` its steering rate ``rate`` (``floor`` = ``speed_floor ** 2``): the one statement
#: of the law, compiled into :func:`holonomic_values` and into :attr:`HolonomicLaw.law`.
HOLONOMIC_CODE = """\
c, s = cos(theta), sin(theta)
ax = c * fx + s * fy + w * vy
ay = -s * fx + c * fy - w * vx
aw = ft
"""
WHEEL_RATE_CODE = """\
ux, uy = vx - w * y, vy + w * x
dx, dy = ax - aw * y, ay + aw * x
rate = (ux * dy - uy * dx) / (ux * ux + uy * uy + floor)
"""

holonomic_values = compile_function(
    "holonomic_values", "robot, theta, twist, accel, speed_floor",
    "vx, vy, w = twist\nfx, fy, ft = accel\n" + HOLONOMIC_CODE + "floor = speed_floor * speed_floor\nrates = []\n"
    "for x, y in zip(robot.xs, robot.ys):\n" + "".join(f"    {line}\n" for line in WHEEL_RATE_CODE.splitlines())
    + "    rates.append(rate)\nreturn (ax, ay, aw), rates", FORMULA_NAMES,
    """The body twist rate and steering rates that realize a field posture acceleration
    (:data:`HOLONOMIC_CODE`, :data:`WHEEL_RATE_CODE`).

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
    """)


class HolonomicLaw:
    """Base of the rest controllers: the design's gain on ``[x, y, theta]`` and its law (:attr:`law`).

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
        self.speed_floor = settings.speed_floor
        self._design = mode.design

    @property
    def _lyapunov(self):
        """``P`` of the mode's certificate."""
        return self._design.lyapunov

    @cached_property
    def law(self):
        """``law(values, ref, error) -> ControlOutput``: ``a = xi_ddot_ref + K x`` for the measured state
        ``values`` (10 floats), the tracked values ``ref`` (9 floats) and the error ``x`` (6 floats) against
        them, realized holonomically (:func:`holonomic_values`), its output's ``lyapunov`` the ``V`` of the
        mode's certificate; one generated function (:func:`hybrid.control.law.linear_code`,
        :data:`HOLONOMIC_CODE`, :func:`hybrid.control.law.quadratic_code`), the wheel positions, the gain
        and ``P`` exact constants. The along-track input ``nu`` is the twist rate along the planar
        velocity (0 at rest)."""
        errors = [f"e{k}" for k in range(6)]
        body = [", ".join(errors) + " = error", linear_code(self.gain, errors, ["kx", "ky", "kt"]),
                "fx, fy, ft = ref[6] + kx, ref[7] + ky, ref[8] + kt",
                "theta, vx, vy, w = values[2], values[7], values[8], values[9]", HOLONOMIC_CODE,
                f"floor = {float_literal(self.speed_floor * self.speed_floor)}"]
        for k, (x, y) in enumerate(zip(self.robot.xs, self.robot.ys)):
            body += [f"x, y = {float_literal(x)}, {float_literal(y)}", WHEEL_RATE_CODE, f"rate{k} = rate"]
        rates = ", ".join(f"rate{k}" for k in range(len(self.robot.xs)))
        body += ["speed = hypot(vx, vy)", "along = (ax * vx + ay * vy) / speed if speed > 0.0 else 0.0",
                 quadratic_code(self._lyapunov, errors, "v"),
                 f"return ControlOutput((ax, ay, aw), [{rates}], error, along, lyapunov=v)"]
        return compile_function("law", "values, ref, error", "\n".join(line.rstrip("\n") for line in body),
                                {**FORMULA_NAMES, "hypot": math.hypot, "ControlOutput": ControlOutput},
                                "The holonomic law of one rest mode (:attr:`HolonomicLaw.law`).")
