"""ICR-based master–slave control (controller kind ``icr_master_slave``; seed 001).

Seed 001 drives a swerve robot through one *master* wheel: its inputs are the
master wheel's field velocity ``m_dot`` and the yaw rate ``omega``
(``u = (m_dot_x, m_dot_y, omega)``). The platform follows from

    r_dot = m_dot - omega J R^T(theta) p_m,    theta_dot = omega       (J: rotation by +90°)

(the seed's (9), (10) for its geometry), ``x_dot = G(theta) u`` with
``det G = 1`` for every heading: the parametrization has no singularity —
neither at pure translation (``omega = 0``, the ICR at infinity) nor with the
ICR on a wheel, since the ICR itself is never a control variable. The *slave*
wheels are steered so that their axes pass through the master's ICR,

    c = p_m + J m_dot_b / omega      (body frame, the seed's (1) at the master),

each rolling at ``omega J (p_i - c) = m_dot_b + omega J (p_i - p_m)`` — the
second form, used here, holds at ``omega = 0`` too.

The seed closes a P loop with velocity feed-forward on ``x = (X, Y, theta)``:
``x_dot = v_d + k_p (x_d - x)`` (its (22), (23)). On this project's plant the
twist is a state, so the same loop is written one order up with the mode's
double-integrator design (``xi_ddot = xi_ddot_ref + K x``; a P loop of rate
``k_p`` inside a velocity loop of rate ``k_v`` is the design with poles
``-k_p, -k_v`` per axis). The certificate is the design's, valid everywhere.

The seed's gain bound (its P loop against the wheel-speed limit) is
:func:`gain_bound`: with a pose error ``(e_xy, e_theta)`` the master wheel
rolls at most at ``|v_d| + |omega_d| |p_m| + k_p (|e_xy| + |p_m| |e_theta|)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hybrid.control.law import ControlOutput
from hybrid.control.settings import KindSettings, setting, wheel_number
from hybrid.control.swerve import SwerveController, posture_twist_rate

__all__ = ["MasterSlaveController", "MasterSlaveSettings", "master_velocity", "slave_velocities", "master_icr",
           "gain_bound"]


def master_velocity(twist, master: tuple[float, float]) -> tuple[float, float]:
    """Body-frame velocity of the master wheel's centre ``p_m`` under the body twist."""
    vx, vy, w = twist
    return vx - w * master[1], vy + w * master[0]


def master_icr(master_vel, omega: float, master: tuple[float, float]) -> tuple[float, float] | None:
    """The ICR ``p_m + J m_dot / omega`` in the body frame; None at pure translation."""
    if abs(omega) < 1e-12:
        return None
    return master[0] - master_vel[1] / omega, master[1] + master_vel[0] / omega


def slave_velocities(master_vel, omega: float, master: tuple[float, float], xs, ys) -> list[tuple[float, float]]:
    """Velocity of every wheel centre from the master's velocity and ``omega``: ``m_dot + omega J (p_i - p_m)``."""
    mx, my = master
    return [(master_vel[0] - omega * (y - my), master_vel[1] + omega * (x - mx)) for x, y in zip(xs, ys)]


def gain_bound(wheel_speed: float, master: tuple[float, float], position_error: float, heading_error: float,
               *, reference_speed: float = 0.0, reference_yaw_rate: float = 0.0) -> float:
    """The largest ``k_p`` of the seed's P loop that keeps the master wheel within ``wheel_speed``.

    For ``x_dot = v_d + k_p e`` the master wheel rolls at ``|m_dot| <= |v_d| + |omega_d| |p_m| + k_p (|e_xy| +
    |p_m| |e_theta|)`` (the seed's bound, with its geometry's ``|p_m|`` and the feed-forward kept).

    Returns
    -------
    float
        ``inf`` for a zero error; 0 when the feed-forward alone reaches the limit.
    """
    arm = math.hypot(*master)
    room = wheel_speed - abs(reference_speed) - abs(reference_yaw_rate) * arm
    reach = abs(position_error) + arm * abs(heading_error)
    if reach == 0.0:
        return math.inf
    return max(0.0, room) / reach


@dataclass(frozen=True)
class MasterSlaveSettings(KindSettings):
    """The settings of an ``icr_master_slave`` mode (frozen).

    Parameters
    ----------
    master : int
        The master wheel, 1..4 (default 1).
    """

    master: int = setting(1, wheel_number(4), "the master wheel")


class MasterSlaveController(SwerveController):
    """Controller kind ``icr_master_slave``: the master wheel's inputs, slaves steered to its ICR.

    Parameters
    ----------
    mode : automata.model.Mode
        Design on the axes ``[x, y, theta]``.
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        For located errors.
    settings : MasterSlaveSettings
        Its ``master`` wheel.
    """

    def __init__(self, mode, robot, spec, settings: MasterSlaveSettings) -> None:
        super().__init__(mode, robot, spec, settings)
        self.master = settings.master
        self._p = (robot.xs[self.master - 1], robot.ys[self.master - 1])

    def command(self, t, measurement, reference, memory) -> ControlOutput:
        """Master inputs from the desired acceleration; every wheel's steering rate from the master's ICR."""
        v = measurement.values
        x, accel = self.accelerate(measurement, reference)
        twist = v[7:10]
        rate = posture_twist_rate(v[2], twist, accel)
        p, w, dw = self._p, twist[2], rate[2]
        here = master_velocity(twist, p)
        change = master_velocity(rate, p)                     # d/dt of m_dot_b: p_m is fixed in the body
        rates = []
        xs, ys = self.robot.xs, self.robot.ys
        for (ux, uy), (dx, dy) in zip(slave_velocities(here, w, p, xs, ys), slave_velocities(change, dw, p, xs, ys)):
            sq = ux * ux + uy * uy
            rates.append(0.0 if sq <= 1e-18 else (ux * dy - uy * dx) / sq)
        return ControlOutput(rate, rates, x)
