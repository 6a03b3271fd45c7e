"""Trajectory tracking by feedback linearization (modes q1, q2; seed 002 §2.2).

For the control pair ``beta_c`` (wheels (1, 2) in q1, (3, 4) in q2) the robot
moves along ``R(theta) xi_dot = Sigma(beta_c) eta``. Differentiating,

    xi_ddot = R^T(theta) [Sigma nu + N zeta eta] + R^T(theta) alpha_v,
    alpha_v = Sigma_3 eta^2 (-Sigma_2, Sigma_1, 0),

with ``nu = eta_dot`` and ``zeta = beta_c_dot``. The ``alpha_v`` term is the
rotation of the body twist: ``d/dt R^T = theta_dot R^T S`` with
``S = [[0, -1, 0], [1, 0, 0], [0, 0, 0]]``, ``theta_dot = Sigma_3 eta`` and
``S Sigma eta = eta (-Sigma_2, Sigma_1, 0)`` — hence the plus sign on the
right-hand side, for this convention of ``R`` (field to vehicle).

With ``e = xi_ref - xi`` and ``x1 = [e; e_dot]`` the law (DESIGN.md, the
seed's (6) plus the feed-forward ``xi_ddot_ref`` it omits)

    [nu; zeta] = delta(chi)^-1 (xi_ddot_ref + K1 x1 - R^T alpha_v),
    delta(chi) = R^T(theta) [Sigma, N_1 eta, N_2 eta],

makes ``xi_ddot = xi_ddot_ref + K1 x1``, i.e. ``x1_dot = (A1 - B1 K1) x1`` on the
nominal plant. ``det delta = eta^2 det[Sigma, N1, N2]``: singular at rest and
where the pair's parametrization degenerates; the supervisor's guards keep
the mode away from both, and the law falls back to a damped least-squares
inverse (flagged ``singular``) rather than producing NaN.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from math import hypot, sqrt

import numpy as np

from automata.errors import SpecError
from hybrid.control.law import (
    FIELD_VELOCITY_CODE,
    ControlOutput,
    axis_positions,
    error_code,
    error_state,
    linear_code,
    quadratic_code,
)
from hybrid.control.settings import KindSettings, one_of, setting
from hybrid.robot import kinematics as kin

__all__ = ["TrackingController", "TrackingSettings", "tracking_law", "tracking_values", "pair_law"]

#: Smallest Hadamard ratio |det M| / (|m1| |m2| |m3|) of [Sigma, N1 eta, N2 eta] inverted exactly.
MIN_HADAMARD = 1e-8
_AXES = axis_positions(("x", "y", "theta"))


def tracking_law(robot, pair, gain, pose, beta, twist, ref_pose, ref_velocity, ref_acceleration):
    """The feedback-linearizing law of one control pair, evaluated at one state.

    Parameters
    ----------
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    pair : tuple of int
        The control pair, ``(1, 2)`` or ``(3, 4)``.
    gain : array_like, shape (3, 6)
        ``K1`` of the mode's design (axes x, y, theta); an ndarray or rows of floats.
    pose, beta, twist : array_like
        ``(X, Y, theta)``, the four wheel plane angles, the body twist.
    ref_pose, ref_velocity, ref_acceleration : array_like, shape (3,)
        ``xi_ref``, ``xi_dot_ref``, ``xi_ddot_ref`` (field frame).

    Returns
    -------
    ControlOutput
        ``twist_rate = Sigma nu + N zeta eta`` (body frame); steering rates of
        the control pair from ``zeta``, of the other pair from the moving ICR
        (``robot.wheel_angle_rates``).

    Notes
    -----
    ``delta u = target`` is solved as ``R(theta) delta u = [Sigma, N1 eta, N2 eta] u
    = R(theta) target`` (the same system, rotated into the body frame) by
    Cramer's rule; the test suite checks it against ``robot.delta``. Plain
    floats throughout (3-vectors are cheaper in :mod:`math` than in numpy).
    """
    values = (*kin.as_floats(pose), *kin.as_floats(beta), *kin.as_floats(twist))
    reference = (*kin.as_floats(ref_pose), *kin.as_floats(ref_velocity), *kin.as_floats(ref_acceleration))
    return tracking_values(robot, tuple(pair), gain, values, reference)


def tracking_values(robot, pair, gain, values, reference) -> ControlOutput:
    """:func:`tracking_law` on floats.

    ``gain``: ``K1`` (3 x 6, an ndarray or rows of floats);
    ``values``: the state as 10 floats ``(X, Y, theta, beta1..beta4, vx, vy,
    omega)``; ``reference``: 9 floats ``(xi_ref, xi_dot_ref, xi_ddot_ref)``.
    """
    return pair_law(robot, pair, gain)(values, reference)


#: The law of :func:`pair_law` in two parts: from Σ = ``(g0, g1, g2)`` (and N,
#: :data:`hybrid.robot.kinematics.SIGMA_CODE`) and the twist (``vx, vy, w``,
#: :data:`hybrid.control.law.FIELD_VELOCITY_CODE`) to ``eta``; then, with the error ``e0..e5``, ``K1 x`` =
#: ``(kx, ky, kt)`` and the reference ``reference``, to ``nu``, ``z1``, ``z2`` and the twist rate ``t0, t1, t2``.
_DRIVE_CODE = """\
norm2 = g0 * g0 + g1 * g1 + g2 * g2
eta = (vx * g0 + vy * g1 + w * g2) / norm2 if norm2 > 1e-12 else 0.0
"""
_LAW_CODE = """\
fx, fy, ft = reference[6] + kx, reference[7] + ky, reference[8] + kt
k = g2 * eta * eta
r0, r1, r2 = c * fx + s * fy + k * g1, -s * fx + c * fy - k * g0, ft
a0, a1, a2 = n00 * eta, n10 * eta, n20 * eta
b0, b1, b2 = n01 * eta, n11 * eta, n21 * eta
minor, gb, ga = a1 * b2 - a2 * b1, g1 * b2 - g2 * b1, g1 * a2 - g2 * a1
det = g0 * minor - a0 * gb + b0 * ga
scale = sqrt(norm2) * hypot(a0, a1, a2) * hypot(b0, b1, b2)
singular = not scale > 0.0 or abs(det) <= MIN_HADAMARD * scale
if singular:
    nu, z1, z2 = regularized(((g0, a0, b0), (g1, a1, b1), (g2, a2, b2)), (r0, r1, r2))
else:
    rb, gr = r1 * b2 - r2 * b1, g1 * r2 - g2 * r1
    nu = (r0 * minor - a0 * rb + b0 * (r1 * a2 - r2 * a1)) / det
    z1 = (g0 * rb - r0 * gb + b0 * gr) / det
    z2 = (g0 * (a1 * r2 - a2 * r1) - a0 * gr + r0 * ga) / det
t0, t1, t2 = g0 * nu + a0 * z1 + b0 * z2, g1 * nu + a1 * z1 + b1 * z2, g2 * nu + a2 * z1 + b2 * z2
"""


def _regularized(m, r) -> tuple[float, float, float]:
    """The damped least-squares solution ``u`` of ``m u = r`` (rows ``m`` of floats): the law's fallback
    at a singular configuration."""
    a = np.array(m)
    damping = 1e-3 * (1.0 + float(np.abs(a).max()))
    u = a.T @ np.linalg.solve(a @ a.T + damping ** 2 * np.eye(3), np.array(r))
    return float(u[0]), float(u[1]), float(u[2])


def pair_law(robot, pair, gain, *, command: bool = False, lyapunov=None):
    """:func:`tracking_values` of one robot, control pair and gain as a function ``law(values, reference)``
    (the tick path): one generated function of Σ and N (:data:`hybrid.robot.kinematics.SIGMA_CODE`), the
    law, and the steering rates of the other wheels, which follow the moving ICR
    (:data:`hybrid.robot.kinematics.WHEEL_RATE_CODE`; the pair's own rates are ``zeta``), the
    wheel positions bound as exact constants. With ``command`` the function is a controller's
    ``command(t, measurement, reference, memory)``, reading ``measurement.values`` and
    ``reference.values`` (no call between the supervisor and the law). With ``lyapunov`` (the design's
    ``P``) the output also carries ``V = x^T P x`` of its error (:func:`hybrid.control.law.quadratic_code`,
    the statement of the supervisor's ``V``)."""
    pair = tuple(pair)
    i, j = pair[0] - 1, pair[1] - 1
    xs, ys = tuple(map(float, robot.xs)), tuple(map(float, robot.ys))
    values, reference = [f"values[{k}]" for k in range(3)], [f"reference[{k}]" for k in range(9)]
    error = error_code(_AXES, values, ["v0", "v1", "w"], reference[0:3], reference[3:6])
    products = linear_code(gain, [f"e{k}" for k in range(6)], ["kx", "ky", "kt"])
    body = ["values, reference = measurement.values, reference.values"] if command else []
    body += [f"b1, b2 = values[{3 + i}], values[{3 + j}]",
            "x1, y1, x2, y2 = " + ", ".join(map(kin.float_literal, (xs[i], ys[i], xs[j], ys[j]))),
            kin.SIGMA_CODE, kin.SIGMA_DERIVATIVE_CODE, FIELD_VELOCITY_CODE, _DRIVE_CODE, error, products, _LAW_CODE,
            "om, ax, ay, aw = w, t0, t1, t2"]
    rates = []
    for k, (x, y) in enumerate(zip(xs, ys)):
        if k in (i, j):
            rates.append("z1" if k == i else "z2")
        else:
            body += [f"x, y = {kin.float_literal(x)}, {kin.float_literal(y)}", kin.WHEEL_RATE_CODE, f"rate{k} = rate"]
            rates.append(f"rate{k}")
    errors = [f"e{k}" for k in range(6)]
    if lyapunov is not None:
        body.append(quadratic_code(lyapunov, errors, "v"))
    body.append(f"return ControlOutput((t0, t1, t2), [{', '.join(rates)}], [{', '.join(errors)}], nu, (z1, z2), "
                f"singular, True, {pair!r}, eta, {'None' if lyapunov is None else 'v'})")
    namespace = {**kin.FORMULA_NAMES, "sqrt": sqrt, "hypot": hypot, "MIN_HADAMARD": MIN_HADAMARD,
                 "regularized": _regularized, "ControlOutput": ControlOutput}
    return kin.compile_function("law", "t, measurement, reference, memory" if command else "values, reference",
                                "\n".join(line.rstrip("\n") for line in body),
                                namespace, "The tracking law of one control pair (:func:`pair_law`).")


@dataclass(frozen=True)
class TrackingSettings(KindSettings):
    """The settings of a ``feedback_linearization`` mode (frozen).

    Parameters
    ----------
    pair : tuple of int
        The control pair, ``(1, 2)`` (default) or ``(3, 4)``: two wheels on one side.
    """

    pair: tuple[int, int] = setting((1, 2), one_of(((1, 2), (3, 4)), "two wheels on one side"),
                                    "the control pair: two wheels on one side")


class TrackingController:
    """Controller kind ``feedback_linearization`` (modes q1, q2).

    Parameters
    ----------
    mode : automata.model.Mode
        Its design must be a double integrator on the axes ``[x, y, theta]``.
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.
    settings : TrackingSettings
        Its ``pair`` is the control pair.

    Raises
    ------
    SpecError
        On bad design axes, or an infeasible design.
    """

    def __init__(self, mode, robot, spec, settings: TrackingSettings) -> None:
        if mode.design is None or tuple(mode.design.axes) != ("x", "y", "theta"):
            found = None if mode.design is None else list(mode.design.axes)
            raise SpecError(f"feedback_linearization: found a design on axes {found}, expected one on [x, y, theta]",
                            where=spec.where(f"modes.{mode.name}.design"))
        self.pair = settings.pair
        self.robot = robot
        self.gain = mode.design.gain
        self._design = mode.design

    def enter(self, t, measurement, reference, *, initial: bool = False):
        """No memory: the law depends on the present state only."""
        return None

    def error(self, t, measurement, reference, memory):
        """The error state ``x1`` (axes x, y, theta) of a measurement."""
        return error_state(("x", "y", "theta"), measurement.pose, measurement.velocity, reference.pose,
                           reference.velocity)

    @cached_property
    def command(self):
        """The law at one tick, ``command(t, measurement, reference, memory) -> ControlOutput`` (see
        :func:`tracking_law`): :func:`pair_law` of this controller's robot, pair and gain reading the
        measurement's and the reference's floats, its output's ``lyapunov`` the ``V`` of the design's
        certificate, generated when first read."""
        return pair_law(self.robot, self.pair, self.gain, command=True, lyapunov=self._design.lyapunov)
