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
from math import cos, hypot, sin, sqrt

import numpy as np

from automata.errors import SpecError
from hybrid.control.law import ControlOutput, axis_positions, error_state, error_values, linear_map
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
    return tracking_values(robot, tuple(pair), linear_map(gain), values, reference)


def tracking_values(robot, pair, gain, values, reference) -> ControlOutput:
    """:func:`tracking_law` on floats.

    ``gain``: ``x -> K1 x`` on floats (:func:`hybrid.control.law.linear_map`);
    ``values``: the state as 10 floats ``(X, Y, theta, beta1..beta4, vx, vy,
    omega)``; ``reference``: 9 floats ``(xi_ref, xi_dot_ref, xi_ddot_ref)``.
    """
    return pair_law(robot, pair, gain)(values, reference)


def pair_law(robot, pair, gain):
    """:func:`tracking_values` of one robot, control pair and gain as a function ``law(values, reference)``
    (the tick path): the pair's geometry is looked up once."""
    pair = tuple(pair)
    i, j = pair[0] - 1, pair[1] - 1
    first, second = 3 + i, 3 + j
    xs, ys = tuple(robot.xs), tuple(robot.ys)
    p1, p2 = (xs[i], ys[i]), (xs[j], ys[j])
    # the other wheels follow the moving ICR; the pair's own rates are zeta
    others = tuple(k for k in range(len(xs)) if k not in (i, j))
    other_xs, other_ys = tuple(xs[k] for k in others), tuple(ys[k] for k in others)
    leading = others == tuple(range(j + 1, len(xs))) and (i, j) == (0, 1)      # pair (1, 2) of four wheels
    trailing = others == tuple(range(i)) and j == len(xs) - 1 == i + 1          # pair (3, 4) of four wheels
    sigma_terms, rates_of = kin.sigma_terms, kin.wheel_angle_rate_values

    def law(values, reference) -> ControlOutput:
        theta = values[2]
        (s0, s1, s2), ((n00, n01), (n10, n11), (n20, n21)) = sigma_terms(values[first], values[second], p1, p2)
        sq = s0 * s0 + s1 * s1 + s2 * s2
        vx, vy, w = values[7], values[8], values[9]
        eta = (vx * s0 + vy * s1 + w * s2) / sq if sq > 1e-12 else 0.0
        c, s = cos(theta), sin(theta)
        x = error_values(_AXES, values, (c * vx - s * vy, s * vx + c * vy, w), reference, reference[3:6])
        k0, k1, k2 = gain(x)
        ax, ay, aw = reference[6] + k0, reference[7] + k1, reference[8] + k2
        # body-frame right-hand side R(theta) xi_ddot_desired - alpha_v, alpha_v = Sigma_3 eta^2 (-Sigma_2, Sigma_1, 0)
        k = s2 * eta * eta
        r0, r1, r2 = c * ax + s * ay + k * s1, -s * ax + c * ay - k * s0, aw
        # columns [Sigma, N1 eta, N2 eta] = (s, a, b); Cramer's rule, determinants expanded along the first row
        a0, a1, a2 = n00 * eta, n10 * eta, n20 * eta
        b0, b1, b2 = n01 * eta, n11 * eta, n21 * eta
        minor = a1 * b2 - a2 * b1
        det = s0 * minor - a0 * (s1 * b2 - s2 * b1) + b0 * (s1 * a2 - s2 * a1)
        scale = sqrt(sq) * hypot(a0, a1, a2) * hypot(b0, b1, b2)
        singular = not scale > 0.0 or abs(det) <= MIN_HADAMARD * scale
        if singular:
            m = np.array(((s0, a0, b0), (s1, a1, b1), (s2, a2, b2)))
            damping = 1e-3 * (1.0 + float(np.abs(m).max()))
            u = m.T @ np.linalg.solve(m @ m.T + damping ** 2 * np.eye(3), np.array((r0, r1, r2)))
            nu, z1, z2 = float(u[0]), float(u[1]), float(u[2])
        else:
            nu = (r0 * minor - a0 * (r1 * b2 - r2 * b1) + b0 * (r1 * a2 - r2 * a1)) / det
            z1 = (s0 * (r1 * b2 - r2 * b1) - r0 * (s1 * b2 - s2 * b1) + b0 * (s1 * r2 - s2 * r1)) / det
            z2 = (s0 * (a1 * r2 - a2 * r1) - a0 * (s1 * r2 - s2 * r1) + r0 * (s1 * a2 - s2 * a1)) / det
        twist_rate = (s0 * nu + a0 * z1 + b0 * z2, s1 * nu + a1 * z1 + b1 * z2, s2 * nu + a2 * z1 + b2 * z2)
        followers = rates_of((vx, vy, w), twist_rate, other_xs, other_ys)
        if leading:
            rates = [z1, z2, *followers]
        elif trailing:
            rates = [*followers, z1, z2]
        else:
            rates = [0.0] * len(xs)
            for k, rate in zip(others, followers):
                rates[k] = rate
            rates[i], rates[j] = z1, z2
        return ControlOutput(twist_rate, rates, x, nu, (z1, z2), singular, True, pair, eta)

    return law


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
        self._gain = linear_map(self.gain)

    def enter(self, t, measurement, reference, *, initial: bool = False):
        """No memory: the law depends on the present state only."""
        return None

    def error(self, t, measurement, reference, memory):
        """The error state ``x1`` (axes x, y, theta) of a measurement."""
        return error_state(("x", "y", "theta"), measurement.pose, measurement.velocity, reference.pose,
                           reference.velocity)

    def command(self, t, measurement, reference, memory) -> ControlOutput:
        """The law at one tick (see :func:`tracking_law`)."""
        return self._law(measurement.values, reference.values)

    @cached_property
    def _law(self):
        """The law of this controller's robot, pair and gain (:func:`pair_law`), built on the first tick."""
        return pair_law(self.robot, self.pair, self._gain)
