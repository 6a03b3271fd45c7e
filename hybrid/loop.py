"""The closed loop the robot runs: the supervisor over a plant, command held for one period.

One implementation of a run, shared by :func:`hybrid.sim.simulator.simulate` (which
records it) and by the verifier (which certifies it): every control period
``dt = 1 / simulation.control_rate`` the loop samples the reference and the
planner events of the period, measures the plant (sensor noise from the realism
options), asks the :class:`~hybrid.supervisor.Supervisor` for a command, and
holds that command while it integrates the plant to the next tick.

Integration. The plant's right-hand side is smooth between ticks (the command
is constant), so each hold segment is integrated with a fixed step, and the
plant then closes the hold (:meth:`~hybrid.plant.models.KinematicPlant.end_hold`: the
kinematic plant's twist becomes the body twist its wheels realize):

* the ideal kinematic plant (no steering lag, no slip) in closed form up to
  a quadrature: under the hold the wheel angles and the drive twist are
  linear in time, the body moves with the wheels' forward kinematics of
  them, taken at the 3 Radau nodes (:func:`exact_kinematic_segment`;
  the heading exact when the wheels agree with the drive twist);
* every other case by the classical Runge–Kutta method of order 4, with
  ``substeps`` steps per period (default 1; with steering lag enough steps
  to stay below the servo time constant), calling the plant's own
  right-hand side.

Plain numbers, no I/O.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from hybrid.control.kinds import KINDS
from hybrid.control.measurement import Measurement, ReferenceSample, ReferenceSampler, measurer
from hybrid.control.mode_reference import approach_tolerance, initial_wheels
from hybrid.errors import SimulationError
from hybrid.inputs import InputError
from hybrid.plan.reference import Reference
from hybrid.plant.models import PLANTS, KinematicPlant, is_plant, make_state
from hybrid.plant.realism import Realism
from hybrid.records import FloatVector, FrozenRecord, floats_of, storage_name
from hybrid.robot.kinematics import FORMULA_NAMES, as_floats, compile_function, float_literal, wheel_velocities
from hybrid.settings import settings_of
from hybrid.supervisor import Command, Supervisor

__all__ = ["ClosedLoop", "Tick", "rk4_segment", "exact_kinematic_segment", "exact_hold", "PLANTS", "INTEGRATORS",
           "SETTLE_SPEED"]

INTEGRATORS = ("auto", "rk4", "solve_ivp")
#: Speed (m/s) and yaw rate (rad/s) below which the robot counts as at rest.
SETTLE_SPEED = 1e-3
#: Most RK4 steps per control period chosen for a steering lag (an explicit ``substeps`` may exceed it).
MAX_SUBSTEPS = 100
#: The controller kinds a run may complete in (``stop``, and the mode-free trackers).
_COMPLETING = frozenset(name for name, kind in KINDS.items() if kind.completes)
_RATES, _TWIST_RATE = storage_name("steering_rates"), storage_name("twist_rate")


class Tick(FrozenRecord):
    """One control tick of a run: the plant state, what the supervisor saw, what it commanded (frozen).

    Parameters
    ----------
    time : float
    state : ndarray, shape (10,)
        Built when first read from the 10 floats the loop carries (:mod:`hybrid.records`).
    reference : ReferenceSample
    measured : Measurement
    command : Command
    """

    _fields = ("time", "state", "reference", "measured", "command")
    time: float
    reference: ReferenceSample
    measured: Measurement
    command: Command
    state = FloatVector()

    def __init__(self, time: float, state, reference: ReferenceSample, measured: Measurement,
                 command: Command) -> None:
        d = self.__dict__              # one statement per field: no dict built (every tick)
        d["time"] = time
        d["_state"] = state
        d["reference"] = reference
        d["measured"] = measured
        d["command"] = command


def rk4_segment(rhs, t0: float, s0: np.ndarray, dt: float, substeps: int) -> np.ndarray:
    """Integrate ``ds/dt = rhs(t, s)`` from ``t0`` over ``dt`` by ``substeps`` RK4 steps (``s`` an array)."""
    return np.array(_rk4_values(lambda t, s: as_floats(rhs(t, np.array(s))), t0, as_floats(s0), dt, substeps))


def _rk4_values(rhs, t0: float, s0, dt: float, substeps: int) -> list[float]:
    """:func:`rk4_segment` on floats: ``rhs(t, s)`` takes and returns sequences of floats (the loop's tick).

    Each entry is evaluated as numpy would on arrays: ``s + (h/2) k1``, ...,
    ``s + (h/6) (((k1 + 2 k2) + 2 k3) + k4)``; a plant's state (10 floats) by the same
    operations written out (:func:`_rk4_step10`).
    """
    h = dt / substeps
    half, sixth = 0.5 * h, h / 6.0
    s, t = s0, t0
    for _ in range(substeps):
        if len(s) == 10:
            s = _rk4_step10(rhs, t, s, h, half, sixth)
        else:
            k1 = rhs(t, s)
            k2 = rhs(t + 0.5 * h, [a + half * b for a, b in zip(s, k1)])
            k3 = rhs(t + 0.5 * h, [a + half * b for a, b in zip(s, k2)])
            k4 = rhs(t + h, [a + h * b for a, b in zip(s, k3)])
            s = [a + sixth * (b1 + 2.0 * b2 + 2.0 * b3 + b4) for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4)]
        t += h
    return s


def _rk4_step10(rhs, t: float, s, h: float, half: float, sixth: float) -> list[float]:
    """One step of :func:`_rk4_values` on a state of 10 floats (no per-stage lists from zips)."""
    x0, x1, x2, x3, x4, x5, x6, x7, x8, x9 = s
    a0, a1, a2, a3, a4, a5, a6, a7, a8, a9 = rhs(t, s)
    b0, b1, b2, b3, b4, b5, b6, b7, b8, b9 = rhs(t + 0.5 * h, [
        x0 + half * a0, x1 + half * a1, x2 + half * a2, x3 + half * a3, x4 + half * a4, x5 + half * a5,
        x6 + half * a6, x7 + half * a7, x8 + half * a8, x9 + half * a9])
    c0, c1, c2, c3, c4, c5, c6, c7, c8, c9 = rhs(t + 0.5 * h, [
        x0 + half * b0, x1 + half * b1, x2 + half * b2, x3 + half * b3, x4 + half * b4, x5 + half * b5,
        x6 + half * b6, x7 + half * b7, x8 + half * b8, x9 + half * b9])
    d0, d1, d2, d3, d4, d5, d6, d7, d8, d9 = rhs(t + h, [
        x0 + h * c0, x1 + h * c1, x2 + h * c2, x3 + h * c3, x4 + h * c4, x5 + h * c5, x6 + h * c6, x7 + h * c7,
        x8 + h * c8, x9 + h * c9])
    return [x0 + sixth * (a0 + 2.0 * b0 + 2.0 * c0 + d0), x1 + sixth * (a1 + 2.0 * b1 + 2.0 * c1 + d1),
            x2 + sixth * (a2 + 2.0 * b2 + 2.0 * c2 + d2), x3 + sixth * (a3 + 2.0 * b3 + 2.0 * c3 + d3),
            x4 + sixth * (a4 + 2.0 * b4 + 2.0 * c4 + d4), x5 + sixth * (a5 + 2.0 * b5 + 2.0 * c5 + d5),
            x6 + sixth * (a6 + 2.0 * b6 + 2.0 * c6 + d6), x7 + sixth * (a7 + 2.0 * b7 + 2.0 * c7 + d7),
            x8 + sixth * (a8 + 2.0 * b8 + 2.0 * c8 + d8), x9 + sixth * (a9 + 2.0 * b9 + 2.0 * c9 + d9)]


def exact_kinematic_segment(robot, s0: np.ndarray, act, dt: float) -> np.ndarray:
    """The ideal kinematic plant over one hold segment, by 3-point Radau collocation.

    With the command held, the wheel angles and the drive twist are linear in time;
    the body moves with the wheels' forward kinematics of them
    (:meth:`hybrid.robot.kinematics.RigidFit.rolling`), evaluated at the three Radau IIA
    nodes (the last one the end of the hold, whose realized twist the hold ends with,
    as :meth:`hybrid.plant.models.KinematicPlant.end_hold`). The heading at each node is the
    integral of the quadratic through the three realized yaw rates, the position the
    Radau sum of ``R^T(theta) (vx, vy)``. When the wheels agree with the drive twist
    (the nominal case: the realized twist is the drive twist, linear in time) the
    heading is exact and the position's error is O(dt^6); otherwise the local error
    is of the order dt^4 times the third time derivative of the realized yaw rate.
    Valid for the kinematic plant without steering lag or slip and below the
    wheel-speed limit (the caller checks, else it integrates the plant's right-hand
    side). ``act`` is the held :class:`~hybrid.plant.models.Actuation` or the supervisor's
    ``Command`` (only ``steering_rates`` and ``twist_rate`` are read).
    """
    hold = exact_hold(robot, dt)
    return np.array(hold(s0.tolist(), floats_of(act, "steering_rates"), floats_of(act, "twist_rate")))


#: :func:`exact_hold`'s generated function: the steering rates clipped to ``{top}``, the wheel angles and
#: the drive twist at the three Radau nodes (``tau{k}``: node times the period), the rolling fit
#: (:data:`hybrid.robot.kinematics.ROLLING4_CODE`) at each, then heading and position; the
#: period and the collocation weights (``{dt}``, ``{hk1}``.., ``{qdt}``: weight times period) as constants.
_HOLD_START = """\
r1, r2, r3, r4 = rates
r1 = {top} if r1 > {top} else {neg_top} if r1 < {neg_top} else r1
r2 = {top} if r2 > {top} else {neg_top} if r2 < {neg_top} else r2
r3 = {top} if r3 > {top} else {neg_top} if r3 < {neg_top} else r3
r4 = {top} if r4 > {top} else {neg_top} if r4 < {neg_top} else r4
x, y, th0, b1, b2, b3, b4, vx0, vy0, w0 = s0
ax, ay, aw = twist_rate
"""
_HOLD_NODE = """\
a1, a2, a3, a4 = b1 + {tau} * r1, b2 + {tau} * r2, b3 + {tau} * r3, b4 + {tau} * r4
c1, c2, c3, c4, s1, s2, s3, s4 = cos(a1), cos(a2), cos(a3), cos(a4), sin(a1), sin(a2), sin(a3), sin(a4)
vx, vy, om = vx0 + ax * {tau}, vy0 + ay * {tau}, w0 + aw * {tau}
"""
_HOLD_POSITION = """\
th = th0 + {dt} * ({h1} * om1 + {h2} * om2 + {h3} * om3)
c, s = cos(th), sin(th)
x += {qdt} * (c * vx{k} - s * vy{k})
y += {qdt} * (s * vx{k} + c * vy{k})
"""
_HOLD_END = "return [x, y, th, b1 + {dt} * r1, b2 + {dt} * r2, b3 + {dt} * r3, b4 + {dt} * r4, vx3, vy3, om3]"


def exact_hold(robot, dt: float):
    """:func:`exact_kinematic_segment` of one robot and period as a function on floats (the loop's tick):
    ``hold(s0, rates, twist_rate) -> state``, ``s0`` the state as 10 floats, ``rates`` the 4 held steering
    rates (clipped to ``limits.steering_rate`` here), ``twist_rate`` the held 3; one generated function,
    the three nodes and the rolling fit unrolled, its constants exact literals."""
    top, dt = float(robot.limits.steering_rate), float(dt)
    (n1, n2, n3), (q1, q2, q3) = _NODES, _WEIGHTS
    code = [_HOLD_START.format(top=float_literal(top), neg_top=float_literal(-top))]
    rolling = robot.fit.rolling4_code()
    for k, n in enumerate((n1, n2, n3), start=1):
        code += [_HOLD_NODE.format(tau=float_literal(n * dt)), rolling, f"vx{k}, vy{k}, om{k} = rx, ry, rw\n"]
    for k, (q, (h1, h2, h3)) in enumerate(zip((q1, q2, q3), _HEADING), start=1):
        code.append(_HOLD_POSITION.format(dt=float_literal(dt), h1=float_literal(h1), h2=float_literal(h2),
                                          h3=float_literal(h3), qdt=float_literal(q * dt), k=k))
    code.append(_HOLD_END.format(dt=float_literal(dt)))
    return compile_function("hold", "s0, rates, twist_rate", "".join(code), FORMULA_NAMES,
                            "The exact kinematic hold of one robot and period (:func:`exact_hold`).")


def _collocation():
    """Radau IIA nodes and weights on [0, 1] (the last node 1), and per node the weights that integrate
    the quadratic through values at the nodes from 0 to that node (the last row: the weights)."""
    z = math.sqrt(6.0)
    nodes = ((4.0 - z) / 10.0, (4.0 + z) / 10.0, 1.0)
    weights = ((16.0 - z) / 36.0, (16.0 + z) / 36.0, 1.0 / 9.0)
    basis = [np.polyint(np.polyfit(nodes, np.eye(3)[k], 2)) for k in range(3)]
    heading = tuple(tuple(float(np.polyval(basis[k], u)) for k in range(3)) for u in nodes)
    return nodes, weights, heading


_NODES, _WEIGHTS, _HEADING = _collocation()


class ClosedLoop:
    """The supervisor of a spec over a plant, tracking one plan.

    Parameters
    ----------
    spec : automata.model.Spec
    plan : hybrid.plan.trajectory.TrajectoryPlan
        Interval durations take their lower bounds.
    plant : {"kinematic", "dynamic"}
        ``dynamic`` is the torque-level plant, driven by the supervisor's drive torques.
    realism : Realism, optional
        Plant imperfections (default: none, the nominal plant).
    substeps : int, optional
        RK4 steps per control period (default: 1, more with steering lag).
    integrator : {"auto", "rk4", "solve_ivp"}
        ``auto``: the exact hold-segment solution for the ideal kinematic plant,
        else RK4; ``solve_ivp``: scipy's RK45 at rtol 1e-10 (for checking the others).

    Raises
    ------
    SimulationError
        Unknown plant or integrator, bad substeps.
    SpecError
        Bad spec sections (robot, controllers), located.
    """

    def __init__(self, spec, plan, *, plant: str = "kinematic", realism: Realism | None = None,
                 substeps: int | None = None, integrator: str = "auto") -> None:
        if not is_plant(plant):
            raise SimulationError(f"unknown plant {plant!r}; expected one of {sorted(PLANTS)}", where="plant")
        if integrator not in INTEGRATORS:
            raise SimulationError(f"unknown integrator {integrator!r}; expected one of {list(INTEGRATORS)}",
                                  where="integrator")
        self.spec, self.plan, self.plant = spec, plan, plant
        self.realism = realism if realism is not None else Realism()
        self.robot = settings_of(spec).robot
        self.model = PLANTS[plant](self.robot, self.realism)
        self.supervisor = Supervisor(spec, robot=self.robot, torques=plant == "dynamic",
                                     steering_lag=self.realism.steering_lag)
        self.dt = self.supervisor.dt
        if substeps is None:
            lag = self.realism.steering_lag
            needed = 1.0 if lag <= 0.0 else max(1.0, math.ceil(min(self.dt / lag, 1e18)))
            if needed > MAX_SUBSTEPS:          # the work is estimated before a step is taken
                raise SimulationError(
                    f"found a steering lag of {lag:g} s, which needs {needed:.3g} integration steps per control "
                    f"period of {self.dt:g} s; the limit is {MAX_SUBSTEPS} (expected a lag of 0 or at least "
                    f"{self.dt / MAX_SUBSTEPS:g} s, or an explicit substeps=)",
                    where=spec.where("simulation.realism.steering_lag") if hasattr(spec, "where") else "realism")
            substeps = int(needed)
        elif isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
            raise SimulationError(f"found substeps = {substeps!r}; expected a positive integer", where="substeps")
        self._advance = self._stepper(integrator, substeps)
        self.reference = Reference.of(plan)
        self.sampler = ReferenceSampler(self.reference, period=self.dt)
        self._stop_modes = frozenset(name for name, mode in spec.automaton.modes.items()
                                     if mode.controller in _COMPLETING)
        self.completed = False

    def initial_state(self) -> np.ndarray:
        """At rest at the plan's start pose, wheels aligned toward the first motion."""
        pose = np.asarray(self.plan.start_pose, dtype=float)
        sup = self.supervisor
        tol = approach_tolerance(settings_of(self.spec).modes[sup.mode])
        beta = initial_wheels(pose, self.sampler.sample(0.0, None), tol)
        return make_state(pose, beta, (0.0, 0.0, 0.0))

    def ticks(self, limit: float) -> Iterator[Tick]:
        """Run from the initial state until ``limit`` (s) or completion; one :class:`Tick` per period.

        Completion: the reference has reached its end and the robot is at rest in a
        mode whose kind ``completes`` (:mod:`hybrid.control.kinds`: ``stop``, a mode-free
        tracker; then :attr:`completed` is True).

        Raises
        ------
        SimulationError
            The plant state became non-finite (located at the plan).
        """
        self.supervisor.reset()
        self.completed = False
        state = self.initial_state().tolist()          # the state as 10 floats from tick to tick
        sampler, measure, step, advance = self.sampler, measurer(self.robot), self.supervisor.step, self._advance
        plant_measure = self.model.measure_values
        duration, stop_modes, last = sampler.duration, self._stop_modes, limit - 1e-9
        t, t_prev, n, dt = 0.0, None, 0, self.dt
        while True:
            sample = sampler.sample(t, t_prev)
            measured = measure(plant_measure(list(state)), sample)
            try:
                command = step(t, measured, sample)
            except InputError as err:       # a non-finite or absurd state: the closed loop has diverged
                raise SimulationError(f"the simulation diverged at t = {t:.3f} s ({err})",
                                      where=self.plan.source) from err
            yield Tick(t, state, sample, measured, command)
            self.completed = t >= duration and command.mode in stop_modes and _at_rest(state)
            if self.completed or t >= last:
                return
            state = advance(t, state, command)
            t_prev = t
            n += 1
            t = n * dt

    def _stepper(self, integrator: str, substeps: int):
        """``advance(t, state, command) -> state`` one control period later (the state as 10 floats; the command
        held), the hold closed by the plant (:meth:`~hybrid.plant.models.KinematicPlant.end_hold`)."""
        model, robot, realism, dt = self.model, self.robot, self.realism, self.dt
        exact = (integrator == "auto" and isinstance(model, KinematicPlant)
                 and realism.steering_lag == 0.0 and realism.slip == 0.0)
        limit = robot.limits.wheel_speed

        def rk4(t, state, command):
            act = command.actuation
            return model.end_hold_values(t + dt, _rk4_values(lambda tt, s: model.derivative_values(tt, s, act), t,
                                                             state, dt, substeps))

        def scipy(t, state, command):
            from scipy.integrate import solve_ivp

            act = command.actuation
            sol = solve_ivp(lambda tt, s: model.derivative(tt, s, act), (t, t + dt), state,
                            method="RK45", rtol=1e-10, atol=1e-12)
            return model.end_hold_values(t + dt, sol.y[:, -1].tolist())

        if integrator == "solve_ivp":
            return scipy
        if not exact:
            return rk4
        reach = max(math.hypot(x, y) for x, y in zip(robot.xs, robot.ys))
        hold, limited = exact_hold(robot, dt), math.isfinite(limit)

        def fast(t, state, command):
            held = command.__dict__              # the supervisor's Command: its rates and twist rate as floats
            out = hold(state, held[_RATES], held[_TWIST_RATE])
            if limited and math.hypot(out[7], out[8]) + abs(out[9]) * reach >= limit:
                # a wheel may reach its speed limit in this hold: the plant's own right-hand side decides
                ux, uy = wheel_velocities(out[7:10], robot.xs, robot.ys)
                if max(math.hypot(a, b) for a, b in zip(ux, uy)) >= limit:
                    return rk4(t, state, command)
            return out

        return fast


def _at_rest(state) -> bool:
    return math.hypot(state[7], state[8]) < SETTLE_SPEED and abs(state[9]) < SETTLE_SPEED
