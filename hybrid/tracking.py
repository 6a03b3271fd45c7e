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

import numpy as np

from automata.errors import SpecError
from hybrid.control_law import ControlOutput, error_state

__all__ = ["TrackingController", "tracking_law"]

#: Largest condition number of delta(chi) inverted exactly.
MAX_CONDITION = 1e8


def tracking_law(robot, pair, gain, pose, beta, twist, ref_pose, ref_velocity, ref_acceleration):
    """The feedback-linearizing law of one control pair, evaluated at one state.

    Parameters
    ----------
    robot : hybrid.robot.Robot
        The controller's model of the robot.
    pair : tuple of int
        The control pair, ``(1, 2)`` or ``(3, 4)``.
    gain : ndarray, shape (3, 6)
        ``K1`` of the mode's design (axes x, y, theta).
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
    """
    i, j = pair[0] - 1, pair[1] - 1
    theta = float(pose[2])
    b1, b2 = float(beta[i]), float(beta[j])
    sig = robot.sigma(b1, b2, pair=pair)
    sq = float(sig @ sig)
    eta = float(np.dot(twist, sig)) / sq if sq > 1e-12 else 0.0
    c, s = np.cos(theta), np.sin(theta)
    velocity = np.array([c * twist[0] - s * twist[1], s * twist[0] + c * twist[1], twist[2]])
    x = error_state(("x", "y", "theta"), pose, velocity, ref_pose, ref_velocity)
    target = np.asarray(ref_acceleration, dtype=float) + gain @ x - robot.drift(b1, b2, eta, theta, pair=pair)
    delta = robot.delta(b1, b2, eta, theta, pair=pair)
    singular = not np.isfinite(cond := np.linalg.cond(delta)) or cond > MAX_CONDITION
    if singular:
        damping = 1e-3 * (1.0 + float(np.abs(delta).max()))
        u = delta.T @ np.linalg.solve(delta @ delta.T + damping ** 2 * np.eye(3), target)
    else:
        u = np.linalg.solve(delta, target)
    nu, zeta = float(u[0]), u[1:3].copy()
    n_mat = robot.sigma_derivative(b1, b2, pair=pair)
    twist_rate = sig * nu + (n_mat @ zeta) * eta
    rates = np.array(robot.wheel_angle_rates(beta, twist, twist_rate), dtype=float)
    rates[i], rates[j] = zeta[0], zeta[1]
    return ControlOutput(twist_rate, rates, x, nu, zeta, singular)


class TrackingController:
    """Controller kind ``feedback_linearization`` (modes q1, q2).

    Parameters
    ----------
    mode : automata.model.Mode
        Its ``settings["pair"]`` names the control pair; its design must be a
        double integrator on the axes ``[x, y, theta]``.
    robot : hybrid.robot.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.

    Raises
    ------
    SpecError
        On a bad pair or design axes, or an infeasible design.
    """

    def __init__(self, mode, robot, spec) -> None:
        pair = tuple(mode.settings.get("pair", (1, 2)))
        if pair not in ((1, 2), (3, 4)):
            raise SpecError(f"pair must be two wheels on one side ([1, 2] or [3, 4]), found {list(pair)}",
                            where=spec.where(f"modes.{mode.name}.settings.pair"))
        if mode.design is None or tuple(mode.design.axes) != ("x", "y", "theta"):
            found = None if mode.design is None else list(mode.design.axes)
            raise SpecError(f"feedback_linearization needs a design on axes [x, y, theta], found {found}",
                            where=spec.where(f"modes.{mode.name}.design"))
        self.pair = pair
        self.robot = robot
        self.gain = mode.design.gain

    def enter(self, t, measurement, reference, *, initial: bool = False):
        """No memory: the law depends on the present state only."""
        return None

    def command(self, t, measurement, reference, memory) -> ControlOutput:
        """The law at one tick (see :func:`tracking_law`)."""
        return tracking_law(self.robot, self.pair, self.gain, measurement.pose, measurement.beta,
                            measurement.twist, reference.pose, reference.velocity, reference.acceleration)
