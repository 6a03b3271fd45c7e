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
   drive torque);
4. turns the controller's steering into wheel-angle commands for the end of
   the hold: a moving wheel is commanded to the plane angle of its velocity
   under the held twist rate (the zero-order-hold discretization of the
   controller's steering rates, which keeps the wheels tangent to the ICR at
   every tick and removes slip drift), a wheel at rest turns at the
   controller's rate. Commands move by at most ``steering_rate /
   control_rate`` per tick and never by more than
   ``robot.limits.wheel_angle_step`` — across mode switches too (bumpless).

Plain numbers in and out, no I/O, no global state: two supervisors fed the
same ticks give the same commands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from automata.errors import SpecError
from hybrid.cross_driving import CrossDrivingController
from hybrid.kinematics import as_floats
from hybrid.measurement import Measurement, ReferenceSample, measure, wrap_half_pi, wrap_pi
from hybrid.plants import Actuation
from hybrid.rest import StartController, StopController
from hybrid.robot import Robot
from hybrid.robot_spec import is_finite_number
from hybrid.tracking import TrackingController

__all__ = ["Supervisor", "Command", "SwitchEvent", "CONTROLLERS"]

#: Controller kind (a mode's ``controller``) to its implementation.
CONTROLLERS = {
    "start": StartController,
    "feedback_linearization": TrackingController,
    "cross_driving": CrossDrivingController,
    "stop": StopController,
}

#: Wheels faster than this (m/s) are steered to end each hold tangent to their velocity.
_TANGENT_SPEED = 0.01
_TANGENT_SQ = _TANGENT_SPEED * _TANGENT_SPEED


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


@dataclass(frozen=True, eq=False)
class Command:
    """The supervisor's output for one control period.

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
        Commanded wheel plane angles at the end of the period (rad).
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
    """

    time: float
    mode: str
    nu: float
    zeta: np.ndarray
    steering_rates: np.ndarray
    wheel_angles: np.ndarray
    wheel_speeds: np.ndarray
    twist_rate: np.ndarray
    torques: np.ndarray | None
    error: np.ndarray
    lyapunov: float
    singular: bool
    switch: SwitchEvent | None

    @cached_property
    def actuation(self) -> Actuation:
        """The same commands as the plants take them (:class:`hybrid.plants.Actuation`)."""
        return Actuation(self.steering_rates, self.wheel_angles, self.twist_rate, self.torques)


class Supervisor:
    """The hybrid supervisor of a spec.

    Parameters
    ----------
    spec : automata.model.Spec
        The loaded spec.
    robot : hybrid.robot.Robot, optional
        The controller's robot model (default: from the spec).
    torques : bool
        Also compute drive torques (for the torque-level plant).

    Raises
    ------
    SpecError
        A mode without a known controller kind, a bad control rate, or an
        infeasible controller design — located in the spec.

    Examples
    --------
    >>> from hybrid.measurement import ReferenceSample
    >>> sup = Supervisor.from_spec("specs/field_robot.yaml")
    >>> ref = ReferenceSample.at_rest((0.0, 0.0, 0.0))
    >>> sup.step(0.0, sup.measure([0.0] * 10, ref), ref).mode
    'q4'
    """

    def __init__(self, spec, *, robot: Robot | None = None, torques: bool = False) -> None:
        self.spec = spec
        self.automaton = spec.automaton
        self.robot = robot or Robot.from_spec(spec)
        self.torques = bool(torques)
        rate = spec.simulation.get("control_rate", 50.0)
        if not (is_finite_number(rate) and rate > 0):
            raise SpecError(f"control_rate must be a positive number (Hz), found {rate!r}",
                            where=spec.where("simulation.control_rate"))
        self.dt = 1.0 / float(rate)
        self._controllers, self._lyapunov = {}, {}
        for name, mode in self.automaton.modes.items():
            kind = CONTROLLERS.get(mode.controller)
            if kind is None:
                raise SpecError(f"unknown controller kind {mode.controller!r}; expected one of "
                                f"{sorted(CONTROLLERS)}", where=spec.where(f"modes.{name}.controller"))
            self._controllers[name] = kind(mode, self.robot, spec)
            self._lyapunov[name] = np.asarray(mode.design.lyapunov, dtype=float)
        self._outgoing = {name: self.automaton.outgoing(name) for name in self.automaton.modes}
        self._events = frozenset(self.automaton.events)
        #: When a list, every tick whose guards were tried appends ``(t, transitions tried, valuation)``.
        self.decisions: list | None = None
        self.reset()

    @classmethod
    def from_spec(cls, path_or_spec, *, robot: Robot | None = None, torques: bool = False) -> Supervisor:
        """Build from a spec path, spec text or a loaded Spec (keywords as for the constructor)."""
        if isinstance(path_or_spec, (str, Path)):
            from automata import load_spec

            path_or_spec = load_spec(path_or_spec)
        return cls(path_or_spec, robot=robot, torques=torques)

    def reset(self) -> None:
        """Back to the initial mode; forget events, memory and the wheel command."""
        self._mode = self.automaton.initial
        self._entered = 0.0
        self._memory = None
        self._started = False
        self._pending: frozenset[str] = frozenset()
        self._wheel_command: list[float] = []
        self._switches: list[SwitchEvent] = []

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

    def _v(self, x: np.ndarray) -> float:
        """``x^T P_j x`` of the active mode ``j``."""
        return float(x.dot(self._lyapunov[self._mode]).dot(x))

    def measure(self, state, reference: ReferenceSample) -> Measurement:
        """The measurement of a plant state (see :func:`hybrid.measurement.measure`)."""
        return measure(state, reference, self.robot)

    def _select(self, t: float, measurement: Measurement, reference: ReferenceSample) -> SwitchEvent | None:
        mode = self.automaton.modes[self._mode]
        if t - self._entered < mode.min_dwell - 1e-9:
            return None
        valuation = measurement.variables
        tried = [] if self.decisions is not None else None
        switch = self._first(t, valuation, measurement, reference, tried)
        if tried:
            self.decisions.append((float(t), tuple(tried), valuation))
        return switch

    def _first(self, t, valuation, measurement, reference, tried) -> SwitchEvent | None:
        """The first transition out of the active mode that fires (``tried`` collects those tried)."""
        for tr in self._outgoing[self._mode]:
            if tr.event is not None and tr.event not in self._pending:
                continue
            if tried is not None:
                tried.append(tr)
            if tr.guard is None or tr.guard(valuation):
                text = "" if tr.guard is None else tr.guard.text
                x = self._controllers[self._mode].error(t, measurement, reference, self._memory)
                return SwitchEvent(float(t), tr.source, tr.target, tr.index, text, tr.event, tr.where,
                                   tuple(x.tolist()), self._v(x))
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
        """
        raised = self._events.intersection(reference.events) if reference.events else None
        if raised:
            self._pending = raised
        if not self._started:
            self._started = True
            self._entered = float(t)
            self._memory = self._controllers[self._mode].enter(t, measurement, reference, initial=True)
            self._wheel_command = np.asarray(measurement.beta, dtype=float).tolist()
        switch = self._select(t, measurement, reference)
        if switch is not None:
            self._switches.append(switch)
            self._mode, self._entered = switch.target, float(t)
            if switch.event is not None:
                self._pending = self._pending - {switch.event}
            self._memory = self._controllers[self._mode].enter(t, measurement, reference)
        out = self._controllers[self._mode].command(t, measurement, reference, self._memory)
        return self._actuate(t, measurement, out, switch)

    def _actuate(self, t, measurement, out, switch) -> Command:
        robot, limits, dt = self.robot, self.robot.limits, self.dt
        xs, ys = robot.xs, robot.ys
        beta = measurement.beta.tolist()
        vx, vy, w = measurement.twist.tolist()
        ax, ay, aw = as_floats(out.twist_rate)
        rates = np.asarray(out.steering_rates, dtype=float).tolist()
        sq = vx * vx + vy * vy + w * w
        along = ax * vx + ay * vy + aw * w
        if sq > 0.0 and along > 0.0 and math.isfinite(limits.wheel_speed):
            nx, ny, nw = vx + dt * ax, vy + dt * ay, w + dt * aw
            if any(math.hypot(nx - nw * y, ny + nw * x) > limits.wheel_speed for x, y in zip(xs, ys)):
                ax, ay, aw = ax - along / sq * vx, ay - along / sq * vy, aw - along / sq * w
        twist_rate = np.array([ax, ay, aw])
        nx, ny, nw = vx + dt * ax, vy + dt * ay, w + dt * aw
        top = limits.steering_rate
        bound = min(limits.wheel_angle_step, top * dt)
        follow = out.follow_twist
        command = self._wheel_command
        speeds = []
        for i in range(4):
            ux, uy = nx - nw * ys[i], ny + nw * xs[i]
            if follow and ux * ux + uy * uy > _TANGENT_SQ:
                # where the wheel must point at the end of the hold: along its velocity then
                change = wrap_half_pi(math.atan2(uy, ux) - beta[i])
                rate = change / dt
                target = beta[i] + change
            else:
                rate, target = rates[i], None
            rate = top if rate > top else -top if rate < -top else rate
            rates[i] = rate
            if target is None:
                target = command[i] + rate * dt
            step = wrap_pi(target - command[i])
            angle = command[i] + (bound if step > bound else -bound if step < -bound else step)
            command[i] = angle
            speeds.append(math.cos(angle) * ux + math.sin(angle) * uy)
        wheel_angles = np.array(command)
        wheel_speeds = np.array(speeds)
        rates = np.array(rates)
        torques = None
        if self.torques and out.pair is not None:
            torques = np.asarray(robot.computed_torque(measurement.beta, out.eta, out.zeta, out.nu, out.pair))
        elif self.torques:
            torques = np.asarray(robot.drive_torques(measurement.beta, rates, measurement.twist, twist_rate),
                                 dtype=float)
        if torques is not None:
            peak = float(np.max(np.abs(torques)))
            if math.isfinite(limits.drive_torque) and peak > limits.drive_torque:
                torques = torques * (limits.drive_torque / peak)
        return Command(float(t), self._mode, float(out.nu), out.zeta, rates, wheel_angles, wheel_speeds,
                       twist_rate, torques, out.error, self._v(out.error), bool(out.singular), switch)
