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
   :class:`hybrid.actuation.Saturation`;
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

Steps 3 to 5 are :class:`hybrid.actuation.Actuator`.

Plain numbers in and out, no I/O, no global state: two supervisors fed the
same ticks give the same commands. A measurement or reference with a
component that is not a finite number of magnitude at most ``1e12`` is
refused (:class:`hybrid.inputs.InputError`, a ``ValueError``) before anything changes.

The tick works on plain floats (``Measurement.values``,
``ReferenceSample.values``, the controllers' float outputs): numpy arrays of
three or four entries cost more to build than the arithmetic. The
:class:`Command`'s vector fields are numpy arrays built when first read
(:mod:`hybrid.records`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from automata.expressions import first_holding
from hybrid.actuation import Actuator, Saturation
from hybrid.control.kinds import KINDS, certified, kind_of
from hybrid.control.law import quadratic_form
from hybrid.control.measurement import Measurement, ReferenceSample, measure
from hybrid.inputs import check_inputs, check_poses, plausible
from hybrid.plant.models import Actuation
from hybrid.records import DeferredVector, FloatVector, FrozenRecord, floats_of, storage_name
from hybrid.robot.kinematics import as_floats
from hybrid.robot.model import Robot
from hybrid.settings import settings_of

__all__ = ["Supervisor", "Command", "SwitchEvent", "CONTROLLERS"]

#: Controller kind (a mode's ``controller``) to its implementation (the registry :data:`hybrid.control.kinds.KINDS`).
CONTROLLERS = {name: kind.controller for name, kind in KINDS.items()}

_ZETA, _ERROR = storage_name("zeta"), storage_name("error")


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
        Commanded signed rolling speeds at the end of the period (m/s); may be given as a function
        of no arguments, called when first read (the supervisor does: no one on the tick path
        reads them).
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
    wheel_speeds = DeferredVector()
    twist_rate = FloatVector()
    torques = FloatVector()
    error = FloatVector()

    def __init__(self, time: float, mode: str, nu: float, zeta, steering_rates, wheel_angles, wheel_speeds,
                 twist_rate, torques, error, lyapunov: float, singular: bool, switch: SwitchEvent | None,
                 saturation: tuple[Saturation, ...] = ()) -> None:
        d = self.__dict__              # one statement per field: no dict and no tuples built (every tick)
        d["time"] = time
        d["mode"] = mode
        d["nu"] = nu
        d["lyapunov"] = lyapunov
        d["singular"] = singular
        d["switch"] = switch
        d["saturation"] = saturation
        d["_zeta"] = zeta
        d["_steering_rates"] = steering_rates
        d["_wheel_angles"] = wheel_angles
        d["_wheel_speeds_of" if callable(wheel_speeds) else "_wheel_speeds"] = wheel_speeds
        d["_twist_rate"] = twist_rate
        d["_torques"] = torques
        d["_error"] = error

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
        self._commands = {name: controller.command for name, controller in self._controllers.items()}
        self._actuator = Actuator(self.robot, self.dt, torques=self.torques, steering_lag=steering_lag)
        self._apply = self._actuator.apply
        # per mode: the dwell threshold, the transitions in priority order, the position of the first
        # whose event is pending (or None) and whose guard holds (one generated function), the controller's
        # command and V (one lookup a tick)
        self._outgoing = {}
        for name, mode in self.automaton.modes.items():
            outgoing = self.automaton.outgoing(name)
            self._outgoing[name] = (mode.min_dwell - 1e-9, outgoing, first_holding(
                [(tr.event, None if tr.guard is None else tr.guard.tree) for tr in outgoing]),
                self._commands[name], self._lyapunov[name])
        self._tried_of: dict = {}                # (mode, k, pending) -> the transitions tried (decisions)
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

    def _tried(self, k: int) -> tuple:
        """The transitions out of the active mode tried at a tick whose choice is the ``k``-th (none: -1): those
        up to the one taken whose event is pending (:attr:`decisions`), kept per mode, choice and events."""
        outgoing, pending = self._outgoing[self._mode][1], self._pending
        tried = self._tried_of[(self._mode, k, pending)] = tuple(
            tr for tr in (outgoing if k < 0 else outgoing[:k + 1]) if tr.event is None or tr.event in pending)
        return tried

    def _switch(self, t: float, k: int, measurement: Measurement, reference: ReferenceSample) -> SwitchEvent:
        """The switch of this tick: the ``k``-th transition out of the active mode."""
        tr = self._outgoing[self._mode][1][k]
        x = self._controllers[self._mode].error(t, measurement, reference, self._memory)
        return SwitchEvent(float(t), tr.source, tr.target, tr.index, "" if tr.guard is None else tr.guard.text,
                           tr.event, tr.where, tuple(x.tolist()), self._v(x))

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
        hybrid.inputs.InputError
            A ``ValueError``: a component of the measurement (``pose``,
            ``beta``, ``twist``, ``variables``) or of the reference (``pose``,
            ``velocity``, ``acceleration``, ``rest_pose``, ``start_pose``,
            ``start_direction``) or ``t`` is NaN, infinite or of magnitude
            beyond :data:`hybrid.inputs.MAX_INPUT`; the message names it. The supervisor is
            left as it was.
        """
        values = measurement.values
        # one call over every input: not <= for NaN, inf, or any component beyond the bound
        if not plausible(t, values, reference.values, measurement.variables):
            check_inputs(t, measurement, reference)
        checked = self._checked
        if (reference.rest_pose is not checked[0] or reference.start_pose is not checked[1]
                or reference.start_direction is not checked[2]):
            poses = reference.rest_pose, reference.start_pose, reference.start_direction
            check_poses(poses)                   # new objects only: the sampler reuses them between events
            self._checked = poses
        events = reference.events
        if events:
            raised = self._events.intersection(events)
            if raised:
                self._pending = raised
        if not self._started:
            self._started = True
            self._entered = float(t)
            self._memory = self._controllers[self._mode].enter(t, measurement, reference, initial=True)
            self._wheel_command = list(values[3:7])
        switch = None
        dwell, _, first, command, form = self._outgoing[self._mode]
        if t - self._entered >= dwell:           # the transitions out of the mode: one call
            k = first(measurement.variables, self._pending)
            decisions = self.decisions
            if decisions is not None:            # the transitions tried, found once per mode, choice and events
                tried = self._tried_of.get((self._mode, k, self._pending))
                if tried is None:
                    tried = self._tried(k)
                if tried:
                    decisions.append((float(t), tried, measurement.variables))
            if k >= 0:
                switch = self._switch(t, k, measurement, reference)
        if switch is not None:
            self._switches.append(switch)
            self._mode, self._entered = switch.target, float(t)
            if switch.event is not None:
                self._pending = self._pending - {switch.event}
            self._memory = self._controllers[self._mode].enter(t, measurement, reference)
            _, _, _, command, form = self._outgoing[self._mode]
        mode = self._mode
        out = command(t, measurement, reference, self._memory)
        rates, self._wheel_command, angles, speeds, twist_rate, torques, saturation = self._apply(
            values, out, self._wheel_command)
        vectors = out.__dict__                   # the output's floats (ControlOutput, hybrid.records)
        error, v = vectors[_ERROR], out.lyapunov
        if v is None:                            # V = x^T P x; a kind without a certificate has no V
            error = as_floats(error)
            v = 0.0 if form is None else form(error)
        return Command(t, mode, out.nu, vectors[_ZETA], rates, angles, speeds, twist_rate, torques, error, v,
                       out.singular, switch, tuple(saturation) if saturation else ())
