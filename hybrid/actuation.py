"""The actuator limits of one tick: a controller's output made into wheel commands the robot can take.

:class:`Actuator` is steps 3 to 5 of :meth:`hybrid.supervisor.Supervisor.step`:

* the wheel-speed limit: a twist rate that would roll some wheel faster than
  ``limits.wheel_speed`` at the end of the hold loses its part along the twist;
* the wheel-angle commands for the end of the hold: a moving wheel (of a
  controller that lets its wheels follow the twist) is commanded to the plane
  angle of its velocity under the held twist rate, a wheel at rest turns at
  the controller's rate; every command moves by at most ``steering_rate *
  dt`` and ``limits.wheel_angle_step`` per tick, across mode switches too;
* the drive torques of a torque plant, scaled into ``limits.drive_torque``;
* with a lagged steering servo, the lead of each angle command
  (:meth:`hybrid.plant.servo.SteeringServo.lead`).

Each limit that changed the command is reported as a :class:`Saturation`.
Plain floats throughout: the tick path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hybrid.plant.servo import SteeringServo
from hybrid.records import storage_name
from hybrid.robot.kinematics import as_floats
from hybrid.robot.model import Robot

__all__ = ["Actuator", "Saturation", "ACTUATORS", "SATURATION_TOL"]

#: The actuator kinds a :class:`Saturation` names, in the order the tick applies their limits.
ACTUATORS = ("wheel_speed", "steering_rate", "wheel_angle_step", "drive_torque")
#: A limit is reported only when the demand exceeds it by more than this relative amount.
SATURATION_TOL = 1e-9
#: Wheels faster than this (m/s) are steered to end each hold tangent to their velocity: the speed
#: below which a run counts the robot at rest (``hybrid.loop.SETTLE_SPEED``). The plants move with
#: their wheels, so a slower threshold left a slow final correction (a stop turning off a heading error)
#: to the controllers' regularized rates, wheels off their velocity, and the correction crawled.
_TANGENT_SPEED = 1e-3
_TANGENT_SQ = _TANGENT_SPEED * _TANGENT_SPEED
_INF = math.inf
_PI, _HALF_PI, _TWO_PI = math.pi, 0.5 * math.pi, 2.0 * math.pi
_TWIST_RATE, _STEERING_RATES, _ZETA = (storage_name(f) for f in ("twist_rate", "steering_rates", "zeta"))
_atan2, _cos, _sin, _hypot = math.atan2, math.cos, math.sin, math.hypot      # the tick's calls


@dataclass(frozen=True)
class Saturation:
    """One actuator limit that changed a tick's command.

    Parameters
    ----------
    actuator : str
        Which limit (:data:`ACTUATORS`):

        * ``"wheel_speed"`` -- the wheel would roll faster than
          ``limits.wheel_speed`` (m/s) at the end of the hold under the
          controller's twist rate, and the part of the twist rate along the
          twist was removed;
        * ``"steering_rate"`` -- the wheel's steering rate, or the step of its
          angle command in one period divided by the period, exceeded
          ``limits.steering_rate`` (rad/s);
        * ``"wheel_angle_step"`` -- the step of the wheel's angle command
          exceeded ``limits.wheel_angle_step`` (rad), and that limit, not the
          steering rate, bound the step (``wheel_angle_step < steering_rate *
          dt``);
        * ``"drive_torque"`` -- the wheel's drive torque exceeded
          ``limits.drive_torque`` (N m) and all four torques were scaled into
          the limit.
    wheel : int or None
        The wheel, 0..3 (the four limits above are per wheel: one entry per
        wheel beyond its limit); None is reserved for a limit of the whole
        robot.
    demanded : float
        The magnitude demanded before the limit (units of the limit).
    allowed : float
        The limit.
    """

    actuator: str
    wheel: int | None
    demanded: float
    allowed: float

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"actuator": self.actuator, "wheel": self.wheel, "demanded": self.demanded, "allowed": self.allowed}


def _beyond(demanded: float, allowed: float) -> bool:
    """Whether ``demanded`` exceeds the limit ``allowed`` by more than :data:`SATURATION_TOL` (relative)."""
    return demanded > allowed * (1.0 + SATURATION_TOL)


class Actuator:
    """The actuator limits of a robot, applied to a controller's output once per control period.

    Parameters
    ----------
    robot : hybrid.robot.model.Robot
        Wheel positions and ``limits`` (wheel speed, steering rate, wheel-angle step, drive torque).
    dt : float
        The control period (s).
    torques : bool
        Also compute drive torques (for the torque-level plant).
    steering_lag : float
        Time constant (s) of the steering servo the wheel-angle commands lead for; 0: no lead.
    """

    def __init__(self, robot: Robot, dt: float, *, torques: bool = False, steering_lag: float = 0.0) -> None:
        limits = robot.limits
        self.robot, self.dt, self.torques = robot, dt, bool(torques)
        self._servo = SteeringServo(steering_lag, limits.steering_rate)
        self._lead = self._servo.lead_gain(dt) if steering_lag > 0.0 else None
        self._top_speed, self._top, self._angle_step, self._top_torque = (
            float(limits.wheel_speed), float(limits.steering_rate), float(limits.wheel_angle_step),
            float(limits.drive_torque))
        self._reach = max(math.hypot(x, y) for x, y in zip(robot.xs, robot.ys))
        # per wheel: (index, index of its angle in the measured values, x, y)
        self._wheels = tuple((i, 3 + i, x, y) for i, (x, y) in enumerate(zip(robot.xs, robot.ys)))
        rate_step = self._top * dt
        self._rate_step = rate_step
        self._bound = self._angle_step if self._angle_step < rate_step else rate_step

    def apply(self, values, out, previous: list[float]):
        """The limited commands of one tick.

        Parameters
        ----------
        values : sequence of 10 floats
            The measured state (:attr:`hybrid.control.measurement.Measurement.values`).
        out : hybrid.control.law.ControlOutput
            The controller's output.
        previous : list of 4 floats
            The wheel-angle commands of the previous tick (not led).

        Returns
        -------
        rates : list of 4 floats
            Steering rates after the limits (rad/s).
        command : list of 4 floats
            Wheel-angle commands for the end of the hold (the next tick's ``previous``).
        angles : list of 4 floats
            The angle commands sent: ``command``, or with a lagged servo its lead.
        speeds : list of 4 floats
            Signed rolling speeds at the end of the hold (m/s).
        twist_rate : tuple of 3 floats
            The twist rate after the wheel-speed limit.
        torques : list of 4 floats or None
            Drive torques (N m) when computed.
        saturation : list of Saturation
            The limits that acted, in the order of :data:`ACTUATORS` and by wheel.
        """
        dt = self.dt
        vectors = out.__dict__                   # the output's floats (ControlOutput, hybrid.records)
        ax, ay, aw = as_floats(vectors[_TWIST_RATE])
        wanted = as_floats(vectors[_STEERING_RATES])
        vx, vy, w = values[7], values[8], values[9]
        saturation = []
        top_speed = self._top_speed
        sq = vx * vx + vy * vy + w * w
        along = ax * vx + ay * vy + aw * w
        if sq > 0.0 and along > 0.0 and top_speed < _INF:
            nx, ny, nw = vx + dt * ax, vy + dt * ay, w + dt * aw
            # |u_i| <= |v| + |omega| |p_i|: only a robot near the limit needs the wheels' speeds
            if (_hypot(nx, ny) + abs(nw) * self._reach) * (1.0 + 1e-12) > top_speed:
                demanded = [_hypot(nx - nw * y, ny + nw * x) for _, _, x, y in self._wheels]
                if max(demanded) > top_speed:
                    ax, ay, aw = ax - along / sq * vx, ay - along / sq * vy, aw - along / sq * w
                    saturation += [Saturation("wheel_speed", i, v, top_speed) for i, v in enumerate(demanded)
                                   if _beyond(v, top_speed)]
        nx, ny, nw = vx + dt * ax, vy + dt * ay, w + dt * aw
        top, bound = self._top, self._bound
        follow = out.follow_twist
        rates, command, speeds = [], [], []
        limited = None
        for i, k, x, y in self._wheels:
            ux, uy = nx - nw * y, ny + nw * x
            last = previous[i]
            if follow and ux * ux + uy * uy > _TANGENT_SQ:
                # where the wheel must point at the end of the hold: along its velocity then
                b = values[k]
                change = (_atan2(uy, ux) - b) % _PI                   # wrap_half_pi, inlined
                if change > _HALF_PI:
                    change -= _PI
                rate = change / dt
                target = b + change
            else:
                rate = wanted[i]
                target = None
            if rate > top:
                demand, rate = rate, top
            elif rate < -top:
                demand, rate = -rate, -top
            else:
                demand = None                                       # within the limit
            if target is None:
                target = last + rate * dt
            rates.append(rate)
            step = (target - last) % _TWO_PI                         # wrap_pi, inlined
            if step > _PI:
                step -= _TWO_PI
            if step > bound:
                angle = last + bound
            elif step < -bound:
                angle = last - bound
            else:
                angle = last + step
                if demand is not None:
                    limited = (limited or []) + [(i, demand, step)]
                command.append(angle)
                speeds.append(_cos(angle) * ux + _sin(angle) * uy)
                continue
            limited = (limited or []) + [(i, 0.0 if demand is None else demand, step)]
            command.append(angle)
            speeds.append(_cos(angle) * ux + _sin(angle) * uy)
        if limited:
            saturation += self._steering_saturation(limited)
        torques = None
        if self.torques:
            torques = self._drive_torques(values, out, rates, (ax, ay, aw), saturation)
        angles = command if self._lead is None else self._servo.lead(values[3:7], command, self._lead)
        return rates, command, angles, speeds, (ax, ay, aw), torques, saturation

    def _steering_saturation(self, limited) -> list[Saturation]:
        """The steering-rate and angle-step reports of the wheels ``(wheel, demand, step)`` whose command
        a limit bound (the steering rate also bounds a step unless the angle step is smaller)."""
        top, angle_step, dt = self._top, self._angle_step, self.dt
        steering, stepping = [], []
        for i, demand, step in limited:
            if angle_step < self._rate_step:
                if _beyond(demand, top):
                    steering.append(Saturation("steering_rate", i, demand, top))
                if _beyond(abs(step), angle_step):
                    stepping.append(Saturation("wheel_angle_step", i, abs(step), angle_step))
            else:
                demand = max(demand, abs(step) / dt)
                if _beyond(demand, top):
                    steering.append(Saturation("steering_rate", i, demand, top))
        return steering + stepping

    def _drive_torques(self, values, out, rates, twist_rate, saturation: list) -> list[float]:
        """The wheel drive torques of the command, scaled into ``limits.drive_torque`` (reported in
        ``saturation``): the computed torque of a tracking law's pair, else the torques that realize
        the twist rate."""
        beta = values[3:7]
        if out.pair is not None:
            torques = self.robot.computed_torque(beta, out.eta, as_floats(out.__dict__[_ZETA]), out.nu,
                                                 out.pair).tolist()
        else:
            torques = self.robot.drive_torques(beta, rates, values[7:10], twist_rate).tolist()
        peak = max(map(abs, torques))
        top_torque = self._top_torque
        if top_torque < _INF and peak > top_torque:
            saturation += [Saturation("drive_torque", i, abs(v), top_torque) for i, v in enumerate(torques)
                           if _beyond(abs(v), top_torque)]
            scale = top_torque / peak
            torques = [v * scale for v in torques]
        return torques
