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
from functools import partial

from hybrid.plant.servo import SteeringServo
from hybrid.records import storage_name
from hybrid.robot.kinematics import as_floats, compile_function, float_literal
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

#: Steps 3 and 4 for one wheel (``{i}``, its angle at ``values[{k}]``, at ``({x}, {y})``) under the
#: end-of-hold twist ``(nx, ny, nw)``: its steering rate ``rate{i}`` and angle command ``angle{i}`` after the
#: steering-rate and angle-step limits, a bound wheel appended to ``limited`` as ``(wheel, demand, step)``;
#: the period, the limits and the angles (``{dt}``, ``{top}``, ...) written in as constants, ``{clamp}``
#: :data:`_CLAMP_CODE` in both branches. Compiled, unrolled over the robot's wheels, into :meth:`Actuator.apply`.
_WHEEL_CODE = """\
ux, uy = nx - nw * {y}, ny + nw * {x}
last = previous[{i}]
if follow and ux * ux + uy * uy > {tangent_sq}:
    # where the wheel must point at the end of the hold: along its velocity then
    b = values[{k}]
    change = (atan2(uy, ux) - b) % {pi}                 # wrap_half_pi, inlined
    if change > {half_pi}:
        change -= {pi}
    rate = change / {dt}
{clamp}    target = b + change
else:
    if wanted is None:
        wanted = as_floats(vectors[STEERING_RATES])        # the controller's rates, read if needed
    rate = wanted[{i}]
{clamp}    target = last + rate * {dt}
step = (target - last) % {two_pi}                       # wrap_pi, inlined
if step > {pi}:
    step -= {two_pi}
if step > {bound} or step < {neg_bound}:                 # a limit binds the step
    angle = last + {bound} if step > {bound} else last - {bound}
    limited = (limited or []) + [({i}, 0.0 if demand is None else demand, step)]
else:
    angle = last + step
    if demand is not None:
        limited = (limited or []) + [({i}, demand, step)]
rate{i}, angle{i} = rate, angle
"""
#: The steering-rate limit of one wheel's ``rate`` (``demand``: the rate it bound, else None), in :data:`_WHEEL_CODE`.
_CLAMP_CODE = """\
if rate > {top}:
    demand, rate = rate, {top}
elif rate < {neg_top}:
    demand, rate = -rate, {neg_top}
else:
    demand = None                                       # within the limit
"""
#: :meth:`Actuator.apply` before the wheels: the twist rate (``ax, ay, aw``) after the wheel-speed limit
#: and the twist at the end of the hold (then :data:`_SPEED_CODE`).
_TWIST_CODE = """\
vectors = out.__dict__                                  # the output's floats (ControlOutput, hybrid.records)
follow = out.follow_twist
wanted = limited = None
twist_rate = vectors[TWIST_RATE]
ax, ay, aw = twist_rate if twist_rate.__class__ is tuple else as_floats(twist_rate)   # a tuple: as it is
vx, vy, w = values[7], values[8], values[9]
saturation = []
sq = vx * vx + vy * vy + w * w
along = ax * vx + ay * vy + aw * w
nx, ny, nw = vx + DT * ax, vy + DT * ay, w + DT * aw      # the twist at the end of the hold
"""
#: The wheel-speed limit of :data:`_TWIST_CODE` (left out when the limit is infinite).
_SPEED_CODE = """\
if sq > 0.0 and along > 0.0:
    # |u_i| <= |v| + |omega| |p_i|: only a robot near the limit needs the wheels' speeds
    if (hypot(nx, ny) + abs(nw) * REACH) * (1.0 + 1e-12) > TOP_SPEED:
        demanded = [hypot(nx - nw * y, ny + nw * x) for x, y in POSITIONS]
        if max(demanded) > TOP_SPEED:
            ax, ay, aw = ax - along / sq * vx, ay - along / sq * vy, aw - along / sq * w
            nx, ny, nw = vx + DT * ax, vy + DT * ay, w + DT * aw
            saturation += [Saturation("wheel_speed", i, v, TOP_SPEED) for i, v in enumerate(demanded)
                           if beyond(v, TOP_SPEED)]
"""
#: :meth:`Actuator.apply` after the wheels (``{rates}``, ``{commands}``: the lists of their names; ``{torques}``,
#: ``{angles}``: the torques and the angles sent, for a torque plant and a lagged servo or not).
_COMMAND_CODE = """\
rates, command = [{rates}], [{commands}]
if limited:
    saturation += steering_saturation(limited)
torques = {torques}
angles = {angles}
return rates, command, angles, partial(speeds, command, nx, ny, nw), (ax, ay, aw), torques, saturation
"""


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


#: The docstring of :meth:`Actuator.apply` (a generated function).
_APPLY_DOC = """The limited commands of one tick.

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
speeds : callable
    ``speeds()``: the signed rolling speeds at the end of the hold (m/s, :meth:`rolling_speeds`),
    left to the reader (no one on the tick path reads them).
twist_rate : tuple of 3 floats
    The twist rate after the wheel-speed limit.
torques : list of 4 floats or None
    Drive torques (N m) when computed.
saturation : list of Saturation
    The limits that acted, in the order of :data:`ACTUATORS` and by wheel.
"""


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

    Attributes
    ----------
    apply : callable
        ``apply(values, out, previous)``: the limited commands of one tick (its docstring says what
        it returns), one function generated for this robot and these limits (:data:`_WHEEL_CODE`
        unrolled over the wheels).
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
        self.apply = self._generated_apply()

    def _generated_apply(self):
        """:meth:`apply` of this robot and these limits: one function, the wheels unrolled, the wheel
        positions written as exact constants (the tick path)."""
        body = [_TWIST_CODE, _SPEED_CODE if self._top_speed < _INF else ""]      # no limit: no test of it
        # the limits and angles written into the wheels' statements: exact literals (names if not finite)
        values = {"dt": self.dt, "top": self._top, "neg_top": -self._top, "bound": self._bound,
                  "neg_bound": -self._bound, "pi": _PI, "half_pi": _HALF_PI, "two_pi": _TWO_PI,
                  "tangent_sq": _TANGENT_SQ}
        constants = {key: float_literal(v) if math.isfinite(v) else key.upper() for key, v in values.items()}
        clamp = "".join(f"    {line}\n" for line in _CLAMP_CODE.format(**constants).splitlines())
        for i, k, x, y in self._wheels:
            body.append(_WHEEL_CODE.format(i=i, k=k, x=float_literal(x), y=float_literal(y), clamp=clamp,
                                           **constants))
        indices = range(len(self._wheels))
        body.append(_COMMAND_CODE.format(
            rates=", ".join(f"rate{i}" for i in indices), commands=", ".join(f"angle{i}" for i in indices),
            torques="drive_torques(values, out, rates, (ax, ay, aw), saturation)" if self.torques else "None",
            angles="command" if self._lead is None else "SERVO.lead(values[3:7], command, LEAD)"))
        namespace = {**{key.upper(): v for key, v in values.items()}, "as_floats": as_floats, "atan2": _atan2,
                     "hypot": _hypot, "partial": partial, "Saturation": Saturation, "beyond": _beyond,
                     "TWIST_RATE": _TWIST_RATE, "STEERING_RATES": _STEERING_RATES, "TOP_SPEED": self._top_speed,
                     "REACH": self._reach, "POSITIONS": tuple((x, y) for _, _, x, y in self._wheels),
                     "SERVO": self._servo, "LEAD": self._lead, "speeds": self.rolling_speeds,
                     "steering_saturation": self._steering_saturation, "drive_torques": self._drive_torques}
        return compile_function("apply", "values, out, previous", "".join(body).rstrip("\n"), namespace,
                                _APPLY_DOC)

    def rolling_speeds(self, command, vx: float, vy: float, w: float) -> list[float]:
        """The signed rolling speeds (m/s) of the wheels at the angle commands ``command`` under the
        body twist ``(vx, vy, w)`` (that of the end of the hold)."""
        return [_cos(angle) * (vx - w * y) + _sin(angle) * (vy + w * x)
                for angle, (_, _, x, y) in zip(command, self._wheels)]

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
