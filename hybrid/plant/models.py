"""Plants integrated by the simulator: the extended kinematic plant and the torque-level plant.

State vector (both plants), length 10::

    s = [X, Y, theta, beta1, beta2, beta3, beta4, vx, vy, omega]

with ``(vx, vy, omega)`` the body twist in the vehicle frame (``ξ̇ = Rᵀ(θ) w``) at
the control ticks. The wheels act on the motion. The torque plant's dynamics keep
the sliding constraints of the actual wheel angles. In the kinematic plant the
twist slot is, inside a hold, the *drive* twist: the wheel drives start from the
body twist and each wheel rolls, along its actual plane, at the speed the drive
twist asks of it; the body follows the least-squares rigid motion of these wheel
velocities (:meth:`_Plant.body_twist`, :class:`hybrid.robot.kinematics.RigidFit`), which
is the drive twist itself when every wheel is tangent to it (the residual is the
wheels' misfit). At the end of the hold the twist slot becomes that body twist
again (slip aside: :meth:`_Plant.end_hold`). So a steering lag or rate limit changes where
the kinematic plant goes.

``derivative(t, s, act)`` is the right-hand side for ``scipy.integrate.solve_ivp``.
Realism (:class:`hybrid.plant.realism.Realism`) and the robot's limits shape it: the
steering servo (:class:`hybrid.plant.servo.SteeringServo`: rate limit and first-order
lag, one model for both plants), drive-torque and wheel-speed limits, mass
mismatch (the torque plant's masses differ from the controller's model) and wheel
slip (the wheels roll at slipping speeds; the body follows their forward
kinematics).
"""

from __future__ import annotations

import abc
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from hybrid.plant.realism import Realism, SlipProcess
from hybrid.plant.servo import SteeringServo
from hybrid.robot import dynamics
from hybrid.robot import kinematics as kin

__all__ = ["Actuation", "KinematicPlant", "TorquePlant", "PLANTS", "is_plant", "make_state", "POSE", "BETA", "TWIST",
           "STATE_SIZE"]

POSE = slice(0, 3)
BETA = slice(3, 7)
TWIST = slice(7, 10)
STATE_SIZE = 10
_TWO_PI = 2.0 * math.pi

#: The measured wheel angles (state entries 3 to 6) wrapped to (−π, π] in place, as
#: ``(b + π) % 2π − π`` with −π taken as π: one generated function (a kernel in a compiled install).
_wrap_wheel_angles = kin.compile_function("wrap_wheel_angles", "values", "".join(f"""\
b = (values[{k}] + {kin.float_literal(math.pi)}) % {kin.float_literal(_TWO_PI)} - {kin.float_literal(math.pi)}
values[{k}] = {kin.float_literal(math.pi)} if b == {kin.float_literal(-math.pi)} else b
""" for k in range(BETA.start, BETA.stop)) + "return values", {},
    """The wheel angles of a state (a list of 10 floats) wrapped to (−π, π] in place; the list.""")
_cos, _sin = math.cos, math.sin


def _clip(values: list[float], top: float) -> list[float]:
    """Each value clipped to [−top, top] (unchanged when ``top`` is infinite)."""
    if not math.isfinite(top):
        return values
    return [top if v > top else -top if v < -top else v for v in values]


def _vector(value, size: int, name: str) -> np.ndarray:
    out = np.array(value, dtype=float)
    if out.ndim != 1:
        out = out.reshape(-1)
    if out.shape != (size,):
        raise ValueError(f"{name}: expected shape ({size},), found {np.shape(value)}")
    return out


@dataclass(frozen=True)
class Actuation:
    """Commands held over one control period (frozen).

    Parameters
    ----------
    steering_rates : array_like, shape (4,)
        Commanded β̇ (rad/s), used when there is no steering lag.
    steering_angles : array_like, shape (4,)
        Commanded wheel angles (rad), tracked by the lagged servo when
        ``realism.steering_lag > 0``.
    twist_rate : array_like, shape (3,)
        Body-frame twist derivative (the kinematic plant integrates it; the torque
        plant realizes it when ``torques`` is None).
    torques : array_like, shape (4,), optional
        Wheel drive torques (N m) for the torque plant.
    """

    steering_rates: np.ndarray = field(default_factory=lambda: np.zeros(4))
    steering_angles: np.ndarray = field(default_factory=lambda: np.zeros(4))
    twist_rate: np.ndarray = field(default_factory=lambda: np.zeros(3))
    torques: np.ndarray | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "steering_rates", _vector(self.steering_rates, 4, "steering_rates"))
        object.__setattr__(self, "steering_angles", _vector(self.steering_angles, 4, "steering_angles"))
        object.__setattr__(self, "twist_rate", _vector(self.twist_rate, 3, "twist_rate"))
        if self.torques is not None:
            object.__setattr__(self, "torques", _vector(self.torques, 4, "torques"))

    @classmethod
    def of_values(cls, steering_rates, steering_angles, twist_rate, torques=None) -> Actuation:
        """An actuation from sequences of floats of the right lengths (4, 4, 3, 4 or None), unchecked:
        the supervisor's command (:attr:`hybrid.supervisor.Command.actuation`). The three command
        vectors become arrays when first read (the plants' right-hand sides read :attr:`values`)."""
        out = cls.__new__(cls)
        d = out.__dict__
        d["torques"] = None if torques is None else np.array(torques, dtype=float)
        d["values"] = (list(steering_rates), list(steering_angles), list(twist_rate),
                       None if torques is None else list(torques))
        return out

    def __getattr__(self, name: str):
        # only reached for a vector field that of_values left to be built from its floats
        index = _LAZY.get(name)
        if index is None or "values" not in self.__dict__:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        value = self.__dict__[name] = np.array(self.__dict__["values"][index], dtype=float)
        return value

    @cached_property
    def values(self) -> tuple[list[float], list[float], list[float], list[float] | None]:
        """The four commands as lists of floats (the right-hand sides read these, several times per hold)."""
        return (self.steering_rates.tolist(), self.steering_angles.tolist(), self.twist_rate.tolist(),
                None if self.torques is None else self.torques.tolist())


#: The vector fields :meth:`Actuation.of_values` builds on first read: their index in ``values``.
_LAZY = {"steering_rates": 0, "steering_angles": 1, "twist_rate": 2}


def make_state(pose: Sequence[float] | np.ndarray = (0.0, 0.0, 0.0),
               beta: Sequence[float] | np.ndarray = (0.0, 0.0, 0.0, 0.0),
               twist: Sequence[float] | np.ndarray = (0.0, 0.0, 0.0)) -> np.ndarray:
    """The 10-vector ``[X, Y, θ, β1..β4, vx, vy, ω]``."""
    return np.concatenate((_vector(pose, 3, "pose"), _vector(beta, 4, "beta"), _vector(twist, 3, "twist")))


class _Plant(abc.ABC):
    """Shared parts: steering servo, slip, sensor model, residual."""

    def __init__(self, robot, realism: Realism | None = None) -> None:
        self.robot = robot
        self.realism = realism or Realism()
        scale = 1.0 + self.realism.mass_mismatch
        self.true_robot = robot if scale == 1.0 else robot.with_mass_scale(scale)
        self.slip = SlipProcess(self.realism.slip, self.realism.slip_interval, self.realism.seed)
        self._rng = np.random.default_rng(self.realism.seed)
        self._reach = max(math.hypot(x, y) for x, y in zip(robot.xs, robot.ys))
        limit = robot.limits.wheel_speed
        self._speed_limit = limit if math.isfinite(limit) else None     # :meth:`_over_speed`'s, None if none
        self.servo = SteeringServo(self.realism.steering_lag, robot.limits.steering_rate)
        self._held: tuple = (None, None)   # (actuation, its steering rates) for the ideal servo

    def steering_rates(self, beta, act: Actuation) -> np.ndarray:
        """Realized β̇ (:class:`hybrid.plant.servo.SteeringServo`): commanded rates, or the lagged servo
        toward the commanded angles, clipped to the steering-rate limit."""
        return np.array(self.servo.rates(kin.as_floats(beta), act.values[0], act.values[1]))

    def body_twist(self, t: float, s: np.ndarray) -> tuple[np.ndarray, float]:
        """The twist the body moves with at state ``s``, and the wheels' misfit (m/s).

        The misfit is the residual of the wheels' forward kinematics
        (:meth:`hybrid.robot.kinematics.RigidFit.rolling_velocities`): each wheel rolls at the speed the
        state's twist asks of it along its actual plane (times its slip factor); 0 when
        every wheel is tangent to its velocity.
        """
        values = kin.as_floats(s)
        beta, twist = values[BETA], values[TWIST]
        fit = self.robot.fit
        ux, uy = fit.rolling_velocities([math.cos(b) for b in beta], [math.sin(b) for b in beta], twist,
                                        self._factors(t))
        misfit = fit.residual(ux, uy, fit.twist(ux, uy))
        return np.array(self._moving_twist(t, beta, twist)), float(misfit)

    def end_hold(self, t: float, s: np.ndarray) -> np.ndarray:
        """The state at the end of a hold (time ``t``): for the kinematic plant the twist becomes
        the twist the wheels realize (the forward kinematics without slip: what the wheels'
        odometry measures), which the drives start the next hold from; the torque plant's state
        as it is."""
        return np.array(self.end_hold_values(t, kin.as_floats(s)))

    def end_hold_values(self, t: float, values: list[float]) -> list[float]:
        """:meth:`end_hold` on the state as 10 floats (the loop's tick); ``values`` is not changed."""
        return values

    def _factors(self, t: float) -> list[float] | None:
        return self.slip.factors(t).tolist() if self.realism.slip > 0.0 else None

    def pose_rate(self, t: float, s: np.ndarray) -> np.ndarray:
        """ξ̇ = Rᵀ(θ) w, with w the twist the body moves with (:meth:`body_twist`)."""
        values = kin.as_floats(s)
        return np.array(self._pose_rate(t, values[2], values[BETA], values[TWIST]))

    def _pose_rate(self, t: float, theta: float, beta: list[float], twist: list[float]):
        twist = self._moving_twist(t, beta, twist)
        c, sn = math.cos(theta), math.sin(theta)
        return c * twist[0] - sn * twist[1], sn * twist[0] + c * twist[1], twist[2]

    def _moving_twist(self, t: float, beta: list[float], twist: list[float]):
        """The twist the body moves with: the least-squares rigid motion of the rolling wheels."""
        return self.robot.fit.rolling([math.cos(b) for b in beta], [math.sin(b) for b in beta], twist,
                                      self._factors(t))

    def derivative(self, t: float, s: np.ndarray, act: Actuation) -> np.ndarray:
        """ds/dt (10,) under the actuation ``act`` held constant."""
        return np.array(self.derivative_values(t, kin.as_floats(s), act))

    def derivative_values(self, t: float, values: list[float], act: Actuation) -> tuple[float, ...]:
        """:meth:`derivative` on the state as 10 floats, as 10 floats (the loop's RK4)."""
        beta, twist = values[BETA], values[TWIST]
        if self.servo.lag > 0.0:
            rates = self.servo.rates(beta, act.values[0], act.values[1])
        else:                              # the ideal servo: the rates of the held command, whatever beta
            held = self._held
            if held[0] is not act:
                held = self._held = (act, self.servo.rates(beta, act.values[0], act.values[1]))
            rates = held[1]
        return (*self._pose_rate(t, values[2], beta, twist), *rates, *self._twist_rate(beta, twist, rates, act))

    @abc.abstractmethod
    def _twist_rate(self, beta: list[float], twist: list[float], rates: list[float], act: Actuation):
        """ẇ (3 floats) given the realized steering rates."""

    def measure(self, s: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
        """The measured state: position and heading with sensor noise, wheel angles
        wrapped to (−π, π]. ``rng`` defaults to the plant's Generator (seeded by
        ``realism.seed``)."""
        values = s.tolist() if isinstance(s, np.ndarray) else [float(v) for v in s]
        return np.array(self.measure_values(values, rng), dtype=float)

    def measure_values(self, values: list[float], rng: np.random.Generator | None = None) -> list[float]:
        """:meth:`measure` of the state as a list of 10 floats (changed in place and returned: the loop's
        tick passes a copy)."""
        rng = self._rng if rng is None else rng
        if self.realism.position_noise > 0.0:
            z = rng.standard_normal(2).tolist()
            values[0] += self.realism.position_noise * z[0]
            values[1] += self.realism.position_noise * z[1]
        if self.realism.heading_noise > 0.0:
            values[2] += self.realism.heading_noise * float(rng.standard_normal())
        return _wrap_wheel_angles(values)

    def no_slip_residual(self, s: np.ndarray) -> float:
        """Largest lateral wheel velocity (m/s) at state ``s``: 0 when no wheel slides."""
        return self.robot.no_slip_residual(s[BETA], s[TWIST])

    def _over_speed(self, twist: list[float]) -> list[bool] | None:
        """Per wheel: True where the rolling speed is at or above the limit; None if none is."""
        limit = self._speed_limit
        if limit is None:
            return None
        vx, vy, om = twist
        if (math.hypot(vx, vy) + abs(om) * self._reach) * (1.0 + 1e-12) < limit:
            return None                    # |u_i| <= |v| + |omega| |p_i|: no wheel is near the limit
        over = [math.hypot(vx - om * y, vy + om * x) >= limit for x, y in zip(self.robot.xs, self.robot.ys)]
        return over if any(over) else None


class KinematicPlant(_Plant):
    """Extended kinematic plant (seed eq. 1) on wheels: ``ẇ_d`` = twist_rate for the drive twist
    ``w_d`` (the state's twist inside a hold), ``β̇`` from the steering servo, ``ξ̇ = Rᵀ w`` with
    ``w`` the wheels' forward kinematics of ``w_d`` at the actual angles ``β``
    (:meth:`body_twist`); :meth:`end_hold` sets the twist to ``w``.

    When a wheel is at its speed limit, the part of ``twist_rate`` that would
    speed the robot up further (along the twist) is removed.

    Parameters
    ----------
    robot : hybrid.robot.model.Robot
    realism : hybrid.plant.realism.Realism, optional
    """

    def end_hold_values(self, t, values):
        values = list(values)
        values[TWIST] = self.wheel_twist(values[BETA], values[TWIST])
        return values

    def wheel_twist(self, beta: Sequence[float], drive: Sequence[float]) -> tuple[float, float, float]:
        """The twist wheels at angles ``beta`` realize for the drive twist ``drive`` (floats, slip aside):
        what a hold ends with (:meth:`end_hold`)."""
        b1, b2, b3, b4 = beta
        return self.robot.fit.rolling4(_cos(b1), _cos(b2), _cos(b3), _cos(b4), _sin(b1), _sin(b2), _sin(b3),
                                       _sin(b4), *drive)

    def _twist_rate(self, beta, twist, rates, act):
        rate = act.values[2]
        if self._over_speed(twist) is not None:
            sq = twist[0] * twist[0] + twist[1] * twist[1] + twist[2] * twist[2]
            along = rate[0] * twist[0] + rate[1] * twist[1] + rate[2] * twist[2]
            if sq > 0.0 and along > 0.0:
                return [r - (along / sq) * v for r, v in zip(rate, twist)]
        return rate


class TorquePlant(_Plant):
    """Torque-level plant: the constrained Lagrangian dynamics of :mod:`hybrid.robot.dynamics`.

    ``act.torques`` are clipped to the drive-torque limit; a wheel at its speed limit
    gets no torque that would speed it up. When ``act.torques`` is None the torques
    are computed from ``act.twist_rate`` with the controller's model (the nominal
    robot, so a mass mismatch shows). The plant's masses are the nominal ones times
    ``1 + realism.mass_mismatch``.
    """

    def __init__(self, robot, realism: Realism | None = None) -> None:
        super().__init__(robot, realism)
        # the wheel angles last met and their dynamics.wheel_geometry: an RK4 step with the steering
        # rates held meets the same angles at its two middle stages
        self._geometry: tuple = (None, None)
        self._held_torques: tuple = (None, None)   # (actuation, its torques clipped to the limit)

    def torques(self, s: np.ndarray, rates, act: Actuation) -> np.ndarray:
        """The drive torques (4,) actually applied at state ``s``."""
        values = kin.as_floats(s)
        return np.array(self._torques(values[BETA], values[TWIST], kin.as_floats(rates), act))

    def _torques(self, beta: list[float], twist: list[float], rates: list[float], act: Actuation) -> list[float]:
        torques = act.values[3]                   # None exactly when act.torques is None
        if torques is None:
            tau = _clip(self.robot.drive_torques(beta, rates, twist, act.values[2]).tolist(),
                        self.robot.limits.drive_torque)
        else:                                     # the held command's torques, clipped once per hold
            held = self._held_torques
            if held[0] is not act:
                held = self._held_torques = (act, _clip(list(torques), self.robot.limits.drive_torque))
            tau = held[1]
        over = self._over_speed(twist)
        if over is not None:
            tau = list(tau)                       # a copy: wheels at their speed limit are zeroed
            vx, vy, om = twist
            for i, (b, x, y) in enumerate(zip(beta, self.robot.xs, self.robot.ys)):
                c, sn = math.cos(b), math.sin(b)
                rolling = c * vx + sn * vy + om * (x * sn - y * c)          # J1_i w
                if over[i] and tau[i] * rolling > 0.0:
                    tau[i] = 0.0
        return tau

    def _moving_twist(self, t, beta, twist):
        """The state's twist: the dynamics keep the wheels' sliding constraints; with slip the
        wheels' forward kinematics (the base rule)."""
        return super()._moving_twist(t, beta, twist) if self.realism.slip > 0.0 else twist

    def _twist_rate(self, beta, twist, rates, act):
        geometry = self._geometry
        if geometry[0] != beta or 0.0 in beta:      # == does not tell -0.0 from 0.0: recompute at a zero
            geometry = self._geometry = (beta, dynamics.wheel_geometry(self.true_robot, beta))
        return dynamics.reduced_acceleration(geometry[1], rates, twist, self._torques(beta, twist, rates, act))

    def kinetic_energy(self, s: np.ndarray) -> float:
        """Kinetic energy (J) of the plant's robot at state ``s`` (steering frozen)."""
        return dynamics.kinetic_energy(self.true_robot, s[BETA], s[TWIST])


#: The plants by their ``simulation.plant`` name.
PLANTS: dict[str, type[KinematicPlant] | type[TorquePlant]] = {"kinematic": KinematicPlant, "dynamic": TorquePlant}


def is_plant(value: object) -> bool:
    """Whether ``value`` names a plant of :data:`PLANTS` (False for any non-string, hashable or not)."""
    return isinstance(value, str) and value in PLANTS
