"""Geometric path-following baselines (seed 000): pure pursuit and L1 guidance.

Both steer the direction of travel toward a *goal point* on the reference
path at a look-ahead distance ``L`` from the robot, and neither has a linear
error design: they are marked "no certificate" (:mod:`hybrid.control.kinds`) and the
verifier answers UNKNOWN for a plan that visits them.

* Pure pursuit (kind ``pure_pursuit``): the arc tangent to the velocity through
  the goal point has curvature ``kappa = 2 sin(alpha) / L`` (``alpha`` the angle
  of the goal seen from the velocity direction); the lateral acceleration is
  ``V^2 kappa``. ``L`` = ``settings.lookahead`` (m).
* L1 guidance (kind ``l1``, Park, Deyst and How): lateral acceleration
  ``a = 2 V^2 sin(eta) / L1`` with ``eta`` the same angle, and the look-ahead
  growing with speed, ``L1 = damping * period * V / pi`` (its linearization is a
  second-order loop of that damping and period), at least
  ``settings.min_lookahead``.

The path near the robot is the reference's tangent line ``p_ref + s t_ref``
(``t_ref`` the direction of the reference velocity): the goal point is where
that line meets the circle of radius ``L`` about the robot (the farther
intersection), or the line's nearest point when the circle misses it.
The speed follows the reference (feed-forward of its tangential acceleration,
P on the along-track error and on the speed), and the heading is held on
``theta_ref`` by a PD law (``settings.heading_gains``: ``[k_p, k_d]``) —
a four-wheel-steered robot points its body independently of its path.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from hybrid.control.law import ControlOutput, field_velocity
from hybrid.control.measurement import wrap_pi
from hybrid.control.settings import DISTANCE, FACTOR, MAX_GAIN, TIME, KindSettings, positive_pair, setting
from hybrid.control.swerve import posture_twist_rate
from hybrid.robot import kinematics as kin

__all__ = ["PurePursuitController", "L1Controller", "GuidanceSettings", "PurePursuitSettings", "L1Settings",
           "goal_point", "pursuit_curvature", "l1_acceleration"]

#: Below this speed (m/s) the direction of travel is the direction to the goal point.
_SLOW = 0.02


def goal_point(position, ref_position, direction, lookahead: float) -> tuple[float, float]:
    """The goal point on the line ``ref_position + s direction`` at ``lookahead`` from ``position``.

    ``direction`` is a unit vector (or zero: the goal is ``ref_position``).
    """
    px, py = position[0] - ref_position[0], position[1] - ref_position[1]
    tx, ty = direction
    if tx == 0.0 and ty == 0.0:
        return ref_position[0], ref_position[1]
    along = px * tx + py * ty                       # the robot's foot point on the line is s = along
    off_sq = px * px + py * py - along * along
    room = lookahead * lookahead - off_sq
    s = along + math.sqrt(room) if room > 0.0 else along
    return ref_position[0] + s * tx, ref_position[1] + s * ty


def pursuit_curvature(position, heading: float, goal) -> tuple[float, float, float]:
    """``(kappa, alpha, L)``: the curvature ``2 sin(alpha) / L`` of the arc tangent to ``heading`` through ``goal``."""
    dx, dy = goal[0] - position[0], goal[1] - position[1]
    distance = math.hypot(dx, dy)
    alpha = wrap_pi(math.atan2(dy, dx) - heading)
    if distance == 0.0:
        return 0.0, 0.0, 0.0
    return 2.0 * math.sin(alpha) / distance, alpha, distance


def l1_acceleration(speed: float, eta: float, l1: float) -> float:
    """L1 guidance's lateral acceleration ``2 V^2 sin(eta) / L1``."""
    return 0.0 if l1 == 0.0 else 2.0 * speed * speed * math.sin(eta) / l1


@dataclass(frozen=True)
class GuidanceSettings(KindSettings):
    """The settings both guidance kinds have (frozen).

    Parameters
    ----------
    speed_gains : tuple of float
        ``(k_s, k_v)``, 1/s, each in (0, 10000], default ``(1.5, 3.0)``: along-track position
        into the speed demand, speed error into the acceleration.
    heading_gains : tuple of float
        ``(k_p, k_d)`` (1/s², 1/s), each in (0, 10000], default ``(2.16, 3.0)`` (the default
        spec's heading poles -1.2, -1.8): the heading PD law.
    """

    speed_gains: tuple[float, float] = setting(
        (1.5, 3.0), positive_pair("[k_s, k_v]", MAX_GAIN),
        "1/s: along-track position into the speed demand, speed error into the acceleration")
    heading_gains: tuple[float, float] = setting(
        (2.16, 3.0), positive_pair("[k_p, k_d]", MAX_GAIN), "1/s^2, 1/s: the heading PD law")


@dataclass(frozen=True)
class PurePursuitSettings(GuidanceSettings):
    """The settings of a ``pure_pursuit`` mode (frozen): those of :class:`GuidanceSettings` and:

    Parameters
    ----------
    lookahead : float
        m in (0, 10000], default 0.5: the look-ahead distance ``L_d``.
    """

    lookahead: float = setting(0.5, DISTANCE, "m: the look-ahead distance L_d")


@dataclass(frozen=True)
class L1Settings(GuidanceSettings):
    """The settings of an ``l1`` mode (frozen): those of :class:`GuidanceSettings` and:

    Parameters
    ----------
    period : float
        s in (0, 86400], default 2: the period of the linearized loop.
    damping : float
        In (0, 1000], default 0.75: its damping.
    min_lookahead : float
        m in (0, 10000], default 0.3: the smallest look-ahead ``L1``.
    """

    period: float = setting(2.0, TIME, "s: the period of the linearized loop")
    damping: float = setting(0.75, FACTOR, "the damping of the linearized loop")
    min_lookahead: float = setting(0.3, DISTANCE, "m: the smallest look-ahead L1")


class _Guidance(ABC):
    """Shared by the two kinds: goal point, speed and heading loops, realized as a twist rate.

    A subclass gives ``lookahead(speed)`` (m) and ``lateral(speed, kappa, alpha, L)``
    (the lateral acceleration toward the goal point); the settings are :class:`GuidanceSettings`.
    """

    def __init__(self, mode, robot, spec, settings: GuidanceSettings) -> None:
        self.robot = robot
        self.speed_gains = settings.speed_gains
        self.heading_gains = settings.heading_gains

    @abstractmethod
    def lookahead(self, speed: float) -> float:
        """Distance of the goal point ahead of the robot at ``speed`` (m)."""

    @abstractmethod
    def lateral(self, speed: float, kappa: float, alpha: float, distance: float) -> float:
        """Lateral acceleration toward the goal point (m/s²)."""

    def enter(self, t, measurement, reference, *, initial: bool = False):
        """No memory: the law depends on the present state only."""
        return None

    def error(self, t, measurement, reference, memory):
        """The pose error ``xi_ref - xi`` (heading wrapped); no design, so no ``V``."""
        return np.array(self._error(measurement.values, reference.values))

    @staticmethod
    def _error(v, r) -> list[float]:
        return [r[0] - v[0], r[1] - v[1], wrap_pi(r[2] - v[2])]

    def command(self, t, measurement, reference, memory) -> ControlOutput:
        """Speed along the path direction, lateral acceleration toward the goal point, heading PD."""
        v, r = measurement.values, reference.values
        vx, vy, w = field_velocity(v)
        ref_speed = math.hypot(r[3], r[4])
        tangent = (r[3] / ref_speed, r[4] / ref_speed) if ref_speed > 1e-9 else (0.0, 0.0)
        speed = math.hypot(vx, vy)
        goal = goal_point(v[0:2], r[0:2], tangent, self.lookahead(speed))
        if speed > _SLOW:
            travel = math.atan2(vy, vx)
        else:
            gx, gy = goal[0] - v[0], goal[1] - v[1]
            travel = math.atan2(gy, gx) if math.hypot(gx, gy) > 1e-9 else math.atan2(*tangent[::-1])
        kappa, alpha, distance = pursuit_curvature(v[0:2], travel, goal)
        ux, uy = math.cos(travel), math.sin(travel)
        ks, kv = self.speed_gains
        along_error = (r[0] - v[0]) * tangent[0] + (r[1] - v[1]) * tangent[1]
        ref_along = r[6] * tangent[0] + r[7] * tangent[1]
        demand = ref_speed + ks * along_error
        signed = vx * ux + vy * uy
        tangential = ref_along + kv * (demand - signed)
        lateral = self.lateral(speed, kappa, alpha, distance)
        kp, kd = self.heading_gains
        heading = r[8] + kp * wrap_pi(r[2] - v[2]) + kd * (r[5] - w)
        accel = (tangential * ux - lateral * uy, tangential * uy + lateral * ux, heading)
        twist = v[7:10]
        rate = posture_twist_rate(v[2], twist, accel)
        x = self._error(v, r)
        return ControlOutput(rate, kin.wheel_angle_rate_values(twist, rate, self.robot.xs, self.robot.ys), x)


class PurePursuitController(_Guidance):
    """Controller kind ``pure_pursuit`` (no certificate): ``a_lat = V^2 2 sin(alpha) / L_d``.

    Parameters
    ----------
    mode : automata.model.Mode
        No design.
    robot, spec
        The controller's robot model; the spec for located errors.
    settings : PurePursuitSettings
        ``lookahead`` and the gains.
    """

    def __init__(self, mode, robot, spec, settings: PurePursuitSettings) -> None:
        super().__init__(mode, robot, spec, settings)
        self.distance = settings.lookahead

    def lookahead(self, speed: float) -> float:
        """The fixed look-ahead ``L_d``."""
        return self.distance

    def lateral(self, speed: float, kappa: float, alpha: float, distance: float) -> float:
        """``V^2 kappa`` with the pure-pursuit curvature (:func:`pursuit_curvature`)."""
        return speed * speed * kappa


class L1Controller(_Guidance):
    """Controller kind ``l1`` (no certificate): ``a_lat = 2 V^2 sin(eta) / L1``, ``L1 = damping period V / pi``.

    Parameters
    ----------
    mode : automata.model.Mode
        No design.
    robot, spec
        The controller's robot model; the spec for located errors.
    settings : L1Settings
        ``period``, ``damping``, ``min_lookahead`` and the gains.
    """

    def __init__(self, mode, robot, spec, settings: L1Settings) -> None:
        super().__init__(mode, robot, spec, settings)
        self.period, self.damping = settings.period, settings.damping
        self.min_lookahead = settings.min_lookahead

    def lookahead(self, speed: float) -> float:
        """``max(min_lookahead, damping * period * V / pi)``."""
        return max(self.min_lookahead, self.damping * self.period * speed / math.pi)

    def lateral(self, speed: float, kappa: float, alpha: float, distance: float) -> float:
        """``2 V^2 sin(eta) / L1`` (:func:`l1_acceleration`), ``eta = alpha``."""
        return l1_acceleration(speed, alpha, distance)
