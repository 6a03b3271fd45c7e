"""The supervisor: executes a spec's hybrid automaton over the robot, tick by tick.

Each :meth:`Supervisor.step`:

1. the planner events raised this tick that some transition of the
   automaton uses (``automaton.events``) replace the pending events; other
   planner events (``cruise``) are ignored. An event stays pending until a
   transition consumes it or the planner raises the next such event — so a
   ``start`` that arrives while the wheels are still turning is not lost,
   not even to a ``cruise`` raised before the start is taken;
2. once the current mode has been active for its ``min_dwell``, tries the
   transitions out of it in priority order (ties by declaration order); the
   first whose event is pending and whose guard holds (hysteresis is compiled
   into the guard) fires — at most one switch per tick — and is recorded as a
   :class:`SwitchEvent`;
3. computes the mode's control output with the controller its ``controller``
   kind names, then applies the actuator limits (wheel speed, steering rate,
   drive torque) and reports each limit that changed the command as a
   :class:`Saturation`;
4. turns the controller's steering into wheel-angle commands for the end of
   the hold: a moving wheel is commanded to the plane angle of its velocity
   under the held twist rate (the zero-order-hold discretization of the
   controller's steering rates, which keeps the wheels tangent to the ICR at
   every tick and removes slip drift), a wheel at rest turns at the
   controller's rate. Commands move by at most ``steering_rate /
   control_rate`` per tick and never by more than
   ``robot.limits.wheel_angle_step`` — across mode switches too (bumpless);
5. with a lagged steering servo (``steering_lag`` > 0) leads each wheel's
   angle command so that the servo reaches it at the end of the hold
   (:meth:`hybrid.plant.servo.SteeringServo.lead`): one compensation for every mode.

Plain numbers in and out, no I/O, no global state: two supervisors fed the
same ticks give the same commands. A measurement or reference with a
component that is not a finite number of magnitude at most ``1e12`` is
refused (:class:`InputError`, a ``ValueError``) before anything changes.

The tick works on plain floats (``Measurement.values``,
``ReferenceSample.values``, the controllers' float outputs): numpy arrays of
three or four entries cost more to build than the arithmetic. The
:class:`Command`'s vector fields are numpy arrays built when first read
(:mod:`hybrid.records`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

from hybrid.control.kinds import KINDS, certified, kind_of
from hybrid.control.law import quadratic_form
from hybrid.control.measurement import Measurement, ReferenceSample, measure
from hybrid.plant.models import Actuation
from hybrid.plant.servo import SteeringServo
from hybrid.records import FloatVector, FrozenRecord, floats_of, storage_name
from hybrid.robot.kinematics import as_floats
from hybrid.robot.model import Robot
from hybrid.settings import settings_of

if TYPE_CHECKING:
    from automata.model import Transition

__all__ = ["Supervisor", "Command", "Saturation", "SwitchEvent", "InputError", "CONTROLLERS", "ACTUATORS",
           "MAX_INPUT", "SATURATION_TOL"]

#: Controller kind (a mode's ``controller``) to its implementation (the registry :data:`hybrid.control.kinds.KINDS`).
CONTROLLERS = {name: kind.controller for name, kind in KINDS.items()}

#: Wheels faster than this (m/s) are steered to end each hold tangent to their velocity: the speed
#: below which a run counts the robot at rest (``hybrid.loop.SETTLE_SPEED``). The plants move with
#: their wheels, so a slower threshold left a slow final correction (a stop turning off a heading error)
#: to the controllers' regularized rates, wheels off their velocity, and the correction crawled.
_TANGENT_SPEED = 1e-3
_TANGENT_SQ = _TANGENT_SPEED * _TANGENT_SPEED
#: The actuator kinds a :class:`Saturation` names, in the order the tick applies their limits.
ACTUATORS = ("wheel_speed", "steering_rate", "wheel_angle_step", "drive_torque")
#: A limit is reported only when the demand exceeds it by more than this relative amount.
SATURATION_TOL = 1e-9
#: Largest magnitude of an input component that :meth:`Supervisor.step` accepts.
MAX_INPUT = 1e12
_INF = math.inf
_PI, _HALF_PI, _TWO_PI = math.pi, 0.5 * math.pi, 2.0 * math.pi
_WHEELS = (0, 1, 2, 3)
_TWIST_RATE, _STEERING_RATES, _ZETA, _ERROR = (storage_name(f) for f in ("twist_rate", "steering_rates", "zeta",
                                                                         "error"))
_atan2, _cos, _sin, _hypot = math.atan2, math.cos, math.sin, math.hypot      # the tick's calls


class InputError(ValueError):
    """A measurement or reference component given to :meth:`Supervisor.step` is not a finite
    number of magnitude at most :data:`MAX_INPUT`.

    Parameters
    ----------
    message : str
        What was found and what was expected.
    where : str
        The component: ``Supervisor.step: measurement.pose[2] (theta)``.
    """

    def __init__(self, message: str, *, where: str) -> None:
        self.message, self.where = message, where
        super().__init__(f"{where}: {message}")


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


@dataclass(frozen=True)
class SwitchEvent:
    """One mode switch: when, from, to, which transition fired, and the error it left.

    ``error_before`` is the left mode's error state at the switch tick and
    ``lyapunov_before`` its ``V_source = x^T P_source x`` (the value Branicky's
    condition and the verifier compare at exit).
    """

    time: float
    source: str
    target: str
    transition: int
    guard: str
    event: str | None
    where: str
    error_before: tuple[float, ...] = ()
    lyapunov_before: float = 0.0

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {"time": self.time, "from": self.source, "to": self.target, "transition": self.transition,
                "guard": self.guard, "event": self.event, "where": self.where,
                "V_before": self.lyapunov_before}


class Command(FrozenRecord):
    """The supervisor's output for one control period (frozen).

    The vector fields are numpy arrays, built from the tick's floats when
    first read (:mod:`hybrid.records`).

    Parameters
    ----------
    time : float
        Tick time (s).
    mode : str
        The mode active after this tick's switch (if any).
    nu : float
        Driving input (``eta_dot`` in q1/q2, acceleration along the wheels otherwise).
    zeta : ndarray, shape (2,)
        Control-pair steering rates (q1/q2), else zeros.
    steering_rates : ndarray, shape (4,)
        Commanded wheel steering rates after limits (rad/s).
    wheel_angles : ndarray, shape (4,)
        Commanded wheel plane angles at the end of the period (rad); with a steering lead
        (the supervisor's ``steering_lag`` > 0) the servo commands that bring the lagged
        servo there.
    wheel_speeds : ndarray, shape (4,)
        Commanded signed rolling speeds at the end of the period (m/s).
    twist_rate : ndarray, shape (3,)
        Commanded body-frame twist derivative.
    torques : ndarray or None
        Wheel drive torques (N m) when the supervisor drives a torque plant.
    error : ndarray
        The active mode's error state ``x``.
    lyapunov : float
        ``V_j = x^T P_j x`` of the active mode.
    singular : bool
        The tracking law met a singular configuration this tick.
    switch : SwitchEvent or None
        The switch made this tick.
    saturation : tuple of Saturation
        The actuator limits that changed this tick's command, in the order
        of :data:`ACTUATORS` and by wheel; empty when none did.
    """

    _fields = ("time", "mode", "nu", "zeta", "steering_rates", "wheel_angles", "wheel_speeds", "twist_rate", "torques",
               "error", "lyapunov", "singular", "switch", "saturation")
    time: float
    mode: str
    nu: float
    lyapunov: float
    singular: bool
    switch: SwitchEvent | None
    saturation: tuple[Saturation, ...]
    zeta = FloatVector()
    steering_rates = FloatVector()
    wheel_angles = FloatVector()
    wheel_speeds = FloatVector()
    twist_rate = FloatVector()
    torques = FloatVector()
    error = FloatVector()

    def __init__(self, time: float, mode: str, nu: float, zeta, steering_rates, wheel_angles, wheel_speeds,
                 twist_rate, torques, error, lyapunov: float, singular: bool, switch: SwitchEvent | None,
                 saturation: tuple[Saturation, ...] = ()) -> None:
        self.__dict__.update({"time": time, "mode": mode, "nu": nu, "lyapunov": lyapunov, "singular": singular,
                              "switch": switch, "saturation": saturation, "_zeta": zeta,
                              "_steering_rates": steering_rates, "_wheel_angles": wheel_angles,
                              "_wheel_speeds": wheel_speeds, "_twist_rate": twist_rate, "_torques": torques,
                              "_error": error})

    @cached_property
    def actuation(self) -> Actuation:
        """The same commands as the plants take them (:class:`hybrid.plant.models.Actuation`)."""
        return Actuation.of_values(floats_of(self, "steering_rates"), floats_of(self, "wheel_angles"),
                                   floats_of(self, "twist_rate"), floats_of(self, "torques"))


class Supervisor:
    """The hybrid supervisor of a spec.

    Parameters
    ----------
    spec : automata.model.Spec
        The loaded spec.
    robot : hybrid.robot.model.Robot, optional
        The controller's robot model (default: from the spec).
    torques : bool
        Also compute drive torques (for the torque-level plant).
    steering_lag : float
        Time constant (s) of the steering servo the wheel-angle commands lead for
        (:class:`hybrid.plant.servo.SteeringServo`); 0 (default): an ideal servo, no lead.

    Raises
    ------
    SpecError
        A mode without a known controller kind (:data:`hybrid.control.kinds.KINDS`), a
        certified kind without a design, a bad control rate, or an infeasible
        controller design — located in the spec.

    Examples
    --------
    >>> from hybrid.control.measurement import ReferenceSample
    >>> sup = Supervisor.from_spec("specs/field_robot.yaml")
    >>> ref = ReferenceSample.at_rest((0.0, 0.0, 0.0))
    >>> sup.step(0.0, sup.measure([0.0] * 10, ref), ref).mode
    'q4'
    """

    def __init__(self, spec, *, robot: Robot | None = None, torques: bool = False,
                 steering_lag: float = 0.0) -> None:
        self.spec = spec
        self.automaton = spec.automaton
        settings = settings_of(spec)
        self.robot = robot or settings.robot
        self.torques = bool(torques)
        self.dt = settings.simulation.control_period
        self._controllers, self._lyapunov = {}, {}
        for name, mode in self.automaton.modes.items():
            self._controllers[name] = kind_of(mode, spec).controller(mode, self.robot, spec, settings.modes[name])
            # x -> x^T P x on plain floats; a kind without a certificate has no V (None)
            self._lyapunov[name] = quadratic_form(mode.design.lyapunov) if certified(mode) else None
        limits = self.robot.limits
        self._servo = SteeringServo(steering_lag, limits.steering_rate)
        self._lead = self._servo.lead_gain(self.dt) if steering_lag > 0.0 else None
        self._limits = (float(limits.wheel_speed), float(limits.steering_rate), float(limits.wheel_angle_step),
                        float(limits.drive_torque))
        self._reach = max(math.hypot(x, y) for x, y in zip(self.robot.xs, self.robot.ys))
        # per mode: the dwell threshold, then (transition, event, guard evaluator) in priority order
        self._outgoing = {name: (mode.min_dwell - 1e-9,
                                 tuple((tr, tr.event, None if tr.guard is None else tr.guard.evaluate)
                                       for tr in self.automaton.outgoing(name)))
                          for name, mode in self.automaton.modes.items()}
        self._events = frozenset(self.automaton.events)
        #: When a list, every tick whose guards were tried appends ``(t, transitions tried, valuation)``.
        self.decisions: list | None = None
        self.reset()

    @classmethod
    def from_spec(cls, path_or_spec, *, robot: Robot | None = None, torques: bool = False,
                  steering_lag: float = 0.0) -> Supervisor:
        """Build from a spec path, spec text or a loaded Spec (keywords as for the constructor)."""
        if isinstance(path_or_spec, (str, Path)):
            from automata import load_spec

            path_or_spec = load_spec(path_or_spec)
        return cls(path_or_spec, robot=robot, torques=torques, steering_lag=steering_lag)

    def reset(self) -> None:
        """Back to the initial mode; forget events, memory and the wheel command."""
        self._mode = self.automaton.initial
        self._entered = 0.0
        self._memory = None
        self._started = False
        self._pending: frozenset[str] = frozenset()
        self._wheel_command: list[float] = []
        self._switches: list[SwitchEvent] = []
        self._checked: tuple = (None, None, None)  # the reference's rest/start poses last found finite

    @property
    def mode(self) -> str:
        """The active mode."""
        return self._mode

    @property
    def switches(self) -> tuple[SwitchEvent, ...]:
        """Every switch since the last reset, in order."""
        return tuple(self._switches)

    def controller(self, mode: str):
        """The controller object running in ``mode``."""
        return self._controllers[mode]

    def lyapunov(self, t: float, measurement: Measurement, reference: ReferenceSample) -> float:
        """``V_j = x^T P_j x`` of the active mode for ``measurement`` (e.g. the true state
        when the controller sees a noisy one), without changing the supervisor."""
        controller = self._controllers[self._mode]
        return self._v(controller.error(t, measurement, reference, self._memory))

    def _v(self, x) -> float:
        """``x^T P_j x`` of the active mode ``j`` (``x`` a sequence of floats or an array)."""
        form = self._lyapunov[self._mode]
        return 0.0 if form is None else form(as_floats(x))     # a kind without a certificate has no V

    def measure(self, state, reference: ReferenceSample) -> Measurement:
        """The measurement of a plant state (see :func:`hybrid.control.measurement.measure`)."""
        return measure(state, reference, self.robot)

    def _select(self, t: float, measurement: Measurement, reference: ReferenceSample) -> SwitchEvent | None:
        dwell, outgoing = self._outgoing[self._mode]
        if t - self._entered < dwell:
            return None
        valuation = measurement.variables
        decisions = self.decisions
        tried: list[Transition] | None = [] if decisions is not None else None
        for tr, event, holds in outgoing:
            if event is not None and event not in self._pending:
                continue
            if tried is not None:
                tried.append(tr)
            if holds is None or holds(valuation):
                text = "" if tr.guard is None else tr.guard.text
                x = self._controllers[self._mode].error(t, measurement, reference, self._memory)
                if tried and decisions is not None:
                    decisions.append((float(t), tuple(tried), valuation))
                return SwitchEvent(float(t), tr.source, tr.target, tr.index, text, tr.event, tr.where,
                                   tuple(x.tolist()), self._v(x))
        if tried and decisions is not None:
            decisions.append((float(t), tuple(tried), valuation))
        return None

    def step(self, t: float, measurement: Measurement, reference: ReferenceSample) -> Command:
        """One control tick.

        Parameters
        ----------
        t : float
            Tick time (s), increasing from call to call.
        measurement : Measurement
            The robot's state and the guard valuation (see :meth:`measure`).
        reference : ReferenceSample
            The reference at ``t`` and the planner events raised since the last tick.

        Returns
        -------
        Command
            With the limits that changed it in ``saturation``.

        Raises
        ------
        InputError
            A ``ValueError``: a component of the measurement (``pose``,
            ``beta``, ``twist``, ``variables``) or of the reference (``pose``,
            ``velocity``, ``acceleration``, ``rest_pose``, ``start_pose``,
            ``start_direction``) or ``t`` is NaN, infinite or of magnitude
            beyond :data:`MAX_INPUT`; the message names it. The supervisor is
            left as it was.
        """
        values, ref_values, variables = measurement.values, reference.values, measurement.variables
        # one call over every input: not <= for NaN, inf, or any component beyond the bound
        if not math.hypot(t, *values, *ref_values, *variables.values()) <= MAX_INPUT:
            _check_inputs(t, measurement, reference)
        poses = reference.rest_pose, reference.start_pose, reference.start_direction
        if poses[0] is not self._checked[0] or poses[1] is not self._checked[1] or poses[2] is not self._checked[2]:
            _check_poses(poses)                  # new objects only: the sampler reuses them between events
            self._checked = poses
        raised = self._events.intersection(reference.events) if reference.events else None
        if raised:
            self._pending = raised
        if not self._started:
            self._started = True
            self._entered = float(t)
            self._memory = self._controllers[self._mode].enter(t, measurement, reference, initial=True)
            self._wheel_command = list(values[3:7])
        switch = self._select(t, measurement, reference)
        if switch is not None:
            self._switches.append(switch)
            self._mode, self._entered = switch.target, float(t)
            if switch.event is not None:
                self._pending = self._pending - {switch.event}
            self._memory = self._controllers[self._mode].enter(t, measurement, reference)
        out = self._controllers[self._mode].command(t, measurement, reference, self._memory)
        return self._actuate(t, values, out, switch)

    def _actuate(self, t, values, out, switch) -> Command:
        """Apply the actuator limits to the controller's output ``out``; record each that acted."""
        dt = self.dt
        top_speed, top, angle_step, top_torque = self._limits
        xs, ys = self.robot.xs, self.robot.ys
        vectors = out.__dict__                   # the output's floats (ControlOutput, hybrid.records)
        ax, ay, aw = as_floats(vectors[_TWIST_RATE])
        rates = list(as_floats(vectors[_STEERING_RATES]))
        beta = values[3:7]
        vx, vy, w = values[7:10]
        saturation = []
        sq = vx * vx + vy * vy + w * w
        along = ax * vx + ay * vy + aw * w
        if sq > 0.0 and along > 0.0 and top_speed < _INF:
            nx, ny, nw = vx + dt * ax, vy + dt * ay, w + dt * aw
            # |u_i| <= |v| + |omega| |p_i|: only a robot near the limit needs the wheels' speeds
            fast = (_hypot(nx, ny) + abs(nw) * self._reach) * (1.0 + 1e-12) > top_speed
            demanded = [_hypot(nx - nw * y, ny + nw * x) for x, y in zip(xs, ys)] if fast else ()
            if fast and max(demanded) > top_speed:
                ax, ay, aw = ax - along / sq * vx, ay - along / sq * vy, aw - along / sq * w
                saturation += [Saturation("wheel_speed", i, v, top_speed) for i, v in enumerate(demanded)
                               if _beyond(v, top_speed)]
        nx, ny, nw = vx + dt * ax, vy + dt * ay, w + dt * aw
        rate_step = top * dt
        bound = angle_step if angle_step < rate_step else rate_step
        follow = out.follow_twist
        command = self._wheel_command
        speeds = []
        steering = stepping = None
        for i, x, y, b, previous in zip(_WHEELS, xs, ys, beta, command):
            ux, uy = nx - nw * y, ny + nw * x
            if follow and ux * ux + uy * uy > _TANGENT_SQ:
                # where the wheel must point at the end of the hold: along its velocity then
                change = (_atan2(uy, ux) - b) % _PI                   # wrap_half_pi, inlined
                if change > _HALF_PI:
                    change -= _PI
                rate = change / dt
                target = b + change
            else:
                rate = rates[i]
                target = None
            if rate > top:
                demand, rate = rate, top
            elif rate < -top:
                demand, rate = -rate, -top
            else:
                demand = None                                       # within the limit
            if target is None:
                target = previous + rate * dt
            rates[i] = rate
            step = (target - previous) % _TWO_PI                     # wrap_pi, inlined
            if step > _PI:
                step -= _TWO_PI
            if step > bound:
                angle = previous + bound
            elif step < -bound:
                angle = previous - bound
            elif demand is None:
                angle = previous + step
                command[i] = angle
                speeds.append(_cos(angle) * ux + _sin(angle) * uy)
                continue
            else:
                angle = previous + step
            command[i] = angle
            speeds.append(_cos(angle) * ux + _sin(angle) * uy)
            # a limit acted: which one (the steering rate also bounds a step unless the angle step is smaller)
            demand = 0.0 if demand is None else demand
            if angle_step < rate_step:
                if _beyond(demand, top):
                    steering = (steering or []) + [Saturation("steering_rate", i, demand, top)]
                if _beyond(abs(step), angle_step):
                    stepping = (stepping or []) + [Saturation("wheel_angle_step", i, abs(step), angle_step)]
            else:
                demand = max(demand, abs(step) / dt)
                if _beyond(demand, top):
                    steering = (steering or []) + [Saturation("steering_rate", i, demand, top)]
        if steering:
            saturation += steering
        if stepping:
            saturation += stepping
        torques = None
        if self.torques:
            if out.pair is not None:
                torques = self.robot.computed_torque(beta, out.eta, as_floats(vectors[_ZETA]), out.nu,
                                                     out.pair).tolist()
            else:
                torques = self.robot.drive_torques(beta, rates, values[7:10], (ax, ay, aw)).tolist()
            peak = max(map(abs, torques))
            if top_torque < _INF and peak > top_torque:
                saturation += [Saturation("drive_torque", i, abs(v), top_torque) for i, v in enumerate(torques)
                               if _beyond(abs(v), top_torque)]
                scale = top_torque / peak
                torques = [v * scale for v in torques]
        error = as_floats(vectors[_ERROR])
        angles = tuple(command) if self._lead is None else tuple(self._servo.lead(beta, command, self._lead))
        return Command(t, self._mode, out.nu, vectors[_ZETA], rates, angles, speeds, (ax, ay, aw), torques,
                       error, self._v(error), out.singular, switch, tuple(saturation) if saturation else ())


#: The components of the inputs of a tick, named for :class:`InputError`.
_MEASURED = (("pose", ("X", "Y", "theta")), ("beta", ("beta1", "beta2", "beta3", "beta4")),
             ("twist", ("vx", "vy", "omega")))
_REFERENCED = (("pose", ("x", "y", "theta")), ("velocity", ("x_dot", "y_dot", "theta_dot")),
               ("acceleration", ("x_ddot", "y_ddot", "theta_ddot")))


def _check_inputs(t: float, measurement: Measurement, reference: ReferenceSample) -> None:
    """Raise :class:`InputError` for the first input component that is not a finite number of
    magnitude at most :data:`MAX_INPUT` (the slow path of :meth:`Supervisor.step`'s check)."""
    found = [("t", t)]
    for owner, record, fields in (("measurement", measurement, _MEASURED), ("reference", reference, _REFERENCED)):
        for field, names in fields:
            values = as_floats(getattr(record, field))
            found += [(f"{owner}.{field}[{k}] ({name})", v) for k, (name, v) in enumerate(zip(names, values))]
    found += [(f"measurement.variables[{name!r}]", v) for name, v in measurement.variables.items()]
    _refuse_any(found)


def _check_poses(poses) -> None:
    """:class:`InputError` unless the reference's ``rest_pose``, ``start_pose`` and
    ``start_direction`` (each None or 2 to 3 numbers) are finite and at most :data:`MAX_INPUT`."""
    found = []
    for name, pose in zip(("rest_pose", "start_pose", "start_direction"), poses):
        if pose is not None:
            found += [(f"reference.{name}[{k}]", v) for k, v in enumerate(as_floats(pose))]
    _refuse_any(found)


def _refuse_any(found) -> None:
    """:class:`InputError` for the first ``(label, value)`` that is not finite or beyond :data:`MAX_INPUT`."""
    for label, value in found:
        value = float(value)
        if not math.isfinite(value):
            raise InputError(f"found {value}; expected a finite number", where=f"Supervisor.step: {label}")
        if abs(value) > MAX_INPUT:
            raise InputError(f"found {value:g}, beyond the plausible magnitude {MAX_INPUT:g}; "
                             f"expected a finite number of magnitude at most {MAX_INPUT:g}",
                             where=f"Supervisor.step: {label}")
