"""The closed-loop simulator: the supervisor over a plant, with a zero-order hold.

Every control period ``dt = 1 / simulation.control_rate`` the simulator samples
the reference (and the planner events of the period), measures the plant
(sensor noise from the realism options), asks the supervisor for a command,
and holds that command while it integrates the plant to the next tick.

Integration. The plant's right-hand side is smooth between ticks (the command
is constant), so each hold segment is integrated with a fixed step:

* the ideal kinematic plant (no steering lag, no slip) exactly: under the
  hold the wheel angles and the twist are linear in time and the heading is
  quadratic; only the position needs a quadrature, 3-point Gauss–Legendre
  (:func:`exact_kinematic_segment`);
* every other case by the classical Runge–Kutta method of order 4, with
  ``substeps`` steps per period (default 1; with steering lag enough steps
  to stay below the servo time constant), calling the plant's own
  right-hand side.

``tests/test_simulator.py`` compares whole closed-loop runs with
``scipy.integrate.solve_ivp`` (RK45, rtol 1e-10) on the same hold segments:
1e-9 for the exact kinematic segments, 2e-5 m for RK4 on the torque plant.
A fixed step keeps the per-tick cost a few right-hand-side evaluations,
which is what makes the run hundreds of times faster than real time
(``benchmarks/bench_runtime.py``).

The run ends at ``duration`` (default ``simulation.duration``, at least the
plan's duration plus 10 s), or earlier,
once the reference has reached its end and the robot is at rest in a mode of
kind ``stop``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from automata.errors import SimulationError
from hybrid.kinematics import wheel_velocities
from hybrid.measurement import ReferenceSampler, measure
from hybrid.plants import KinematicPlant, TorquePlant, make_state
from hybrid.realism import Realism
from hybrid.mode_reference import RestSettings, initial_wheels
from hybrid.result import SimulationResult, TraceRecorder, branicky_tolerance, goal_tolerance
from hybrid.robot import Robot
from hybrid.robot_spec import check_keys, is_finite_number
from hybrid.records import floats_of
from hybrid.supervisor import InputError, Supervisor

__all__ = ["simulate", "rk4_segment", "exact_kinematic_segment", "PLANTS", "INTEGRATORS", "SETTLE_SPEED",
           "SETTLE_ALLOWANCE"]

PLANTS = {"kinematic": KinematicPlant, "dynamic": TorquePlant}
INTEGRATORS = ("auto", "rk4", "solve_ivp")
#: Speed (m/s) and yaw rate (rad/s) below which the robot counts as at rest.
SETTLE_SPEED = 1e-3
#: Without an explicit duration a run lasts at least the plan plus this (s).
SETTLE_ALLOWANCE = 10.0


def rk4_segment(rhs, t0: float, s0: np.ndarray, dt: float, substeps: int) -> np.ndarray:
    """Integrate ``ds/dt = rhs(t, s)`` from ``t0`` over ``dt`` by ``substeps`` RK4 steps."""
    h = dt / substeps
    s, t = s0, t0
    for _ in range(substeps):
        k1 = rhs(t, s)
        k2 = rhs(t + 0.5 * h, s + (0.5 * h) * k1)
        k3 = rhs(t + 0.5 * h, s + (0.5 * h) * k2)
        k4 = rhs(t + h, s + h * k3)
        s = s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        t += h
    return s


def exact_kinematic_segment(robot, s0: np.ndarray, act, dt: float) -> np.ndarray:
    """The ideal kinematic plant over one hold segment, integrated exactly.

    With the command held, ``beta`` and the twist are linear in time and the
    heading quadratic; the position is the integral of ``R^T(theta) (vx, vy)``,
    taken by 3-point Gauss–Legendre quadrature (exact for polynomials of
    degree 5; the error of this smooth integrand is O(dt^7)). Valid for the
    kinematic plant without steering lag or slip and below the wheel-speed
    limit (the caller checks, else it integrates the plant's right-hand side).
    ``act`` is the held :class:`~hybrid.plants.Actuation` or the supervisor's
    ``Command`` (only ``steering_rates`` and ``twist_rate`` are read).
    """
    return np.array(_exact_segment_values(robot, s0.tolist(), act, dt))


def _exact_segment_values(robot, s0: list[float], act, dt: float) -> list[float]:
    """:func:`exact_kinematic_segment` on the state as 10 floats (the simulator's tick)."""
    top = robot.limits.steering_rate
    rates = [top if r > top else -top if r < -top else r for r in floats_of(act, "steering_rates")]
    x, y, th0, b1, b2, b3, b4, vx0, vy0, w0 = s0
    ax, ay, aw = floats_of(act, "twist_rate")
    for node, weight in _GAUSS3:
        tau = node * dt
        th = th0 + w0 * tau + 0.5 * aw * tau * tau
        vx, vy = vx0 + ax * tau, vy0 + ay * tau
        c, s = math.cos(th), math.sin(th)
        x += weight * dt * (c * vx - s * vy)
        y += weight * dt * (s * vx + c * vy)
    return [x, y, th0 + w0 * dt + 0.5 * aw * dt * dt,
            b1 + dt * rates[0], b2 + dt * rates[1], b3 + dt * rates[2], b4 + dt * rates[3],
            vx0 + dt * ax, vy0 + dt * ay, w0 + dt * aw]


_GAUSS3 = tuple((0.5 + 0.5 * z, 0.5 * w) for z, w in ((-math.sqrt(0.6), 5.0 / 9.0), (0.0, 8.0 / 9.0),
                                                      (math.sqrt(0.6), 5.0 / 9.0)))


def _load(spec, trajectory):
    if isinstance(spec, (str, Path)):
        from automata import load_spec

        spec = load_spec(spec)
    if isinstance(trajectory, (str, Path)):
        from hybrid.trajectory import load_trajectory

        trajectory = load_trajectory(trajectory)
    return spec, trajectory


def _positive(value, name: str, where: str) -> float:
    if not (is_finite_number(value) and value > 0):
        raise SimulationError(f"{name} must be a positive number, found {value!r}", where=where)
    return float(value)


SIMULATION_KEYS = ("control_rate", "plant", "duration", "trajectory", "realism", "goal_tolerance",
                   "branicky_tolerance")


def simulation_settings(spec, *, plant: str | None = None, duration: float | None = None) -> tuple[str, float]:
    """The plant name and the duration bound of a run, checked (``hybridctl check`` calls this too).

    Raises
    ------
    SpecError
        An unknown key of the ``simulation`` section.
    SimulationError
        An unknown plant, a non-positive duration (located at the option or the spec key).
    """
    check_keys(spec.simulation, SIMULATION_KEYS, "simulation", spec.where)
    plant_name = plant or spec.simulation.get("plant", "kinematic")
    if plant_name not in PLANTS:
        where = "--plant" if plant else spec.where("simulation.plant")
        raise SimulationError(f"unknown plant {plant_name!r}; expected one of {sorted(PLANTS)}", where=where)
    limit = duration if duration is not None else spec.simulation.get("duration", 60.0)
    return plant_name, _positive(limit, "duration",
                                 "duration" if duration is not None else spec.where("simulation.duration"))


def simulate(spec, trajectory, *, plant: str | None = None, seed: int | None = None,
             duration: float | None = None, progress: bool | None = None,
             substeps: int | None = None, integrator: str = "auto") -> SimulationResult:
    """Simulate the spec's supervisor tracking a trajectory.

    Parameters
    ----------
    spec : Spec, str or Path
        The spec (loaded, or a path).
    trajectory : TrajectoryPlan, str or Path
        The plan (loaded, or a path); interval durations take their lower bounds.
    plant : {"kinematic", "dynamic"}, optional
        Default ``simulation.plant``. ``dynamic`` is the torque-level plant,
        driven by the supervisor's drive torques.
    seed : int, optional
        Overrides ``simulation.realism.seed`` (sensor noise, slip).
    duration : float, optional
        Upper bound of simulated time (s); default ``simulation.duration``,
        but at least the plan's duration plus ``SETTLE_ALLOWANCE`` (a spec's
        bound never cuts a longer plan short).
    progress : bool, optional
        Progress bar on stderr; default: only when stderr is a terminal.
    substeps : int, optional
        RK4 steps per control period (see the module notes).
    integrator : {"auto", "rk4", "solve_ivp"}
        ``auto``: the exact hold-segment solution for the ideal kinematic
        plant, else RK4; ``rk4``: always RK4; ``solve_ivp``: scipy's RK45 at
        rtol 1e-10 on each segment (slow; for checking the other two).

    Returns
    -------
    SimulationResult

    Raises
    ------
    SimulationError
        Unknown plant or integrator, non-positive duration or substeps.
    SpecError
        Bad spec sections (robot, realism, controllers), located.
    """
    spec, plan = _load(spec, trajectory)
    plant_name, limit = simulation_settings(spec, plant=plant, duration=duration)
    if integrator not in INTEGRATORS:
        raise SimulationError(f"unknown integrator {integrator!r}; expected one of {list(INTEGRATORS)}",
                              where="integrator")
    robot = Robot.from_spec(spec)
    realism = Realism.from_spec(spec)
    goal_tolerance(spec)  # a bad simulation.goal_tolerance is refused before the run
    branicky_tolerance(spec)
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise SimulationError(f"seed must be a non-negative integer, found {seed!r}", where="--seed")
        from dataclasses import replace

        realism = replace(realism, seed=seed)
    model = PLANTS[plant_name](robot, realism)
    supervisor = Supervisor(spec, robot=robot, torques=plant_name == "dynamic")
    dt = supervisor.dt
    if substeps is None:
        lag = realism.steering_lag
        substeps = 1 if lag <= 0.0 else max(1, math.ceil(dt / lag))
    elif isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise SimulationError(f"substeps must be a positive integer, found {substeps!r}", where="substeps")

    advance = _stepper(model, robot, realism, integrator, substeps, dt)
    reference = plan.reference()
    sampler = ReferenceSampler(reference)
    if duration is None:
        limit = max(limit, sampler.duration + SETTLE_ALLOWANCE)
    state = _initial_state(plan, sampler, robot, supervisor)
    recorder = TraceRecorder(robot)
    bar = _Progress(limit, progress)
    t, t_prev, n = 0.0, None, 0
    noisy = realism.position_noise > 0.0 or realism.heading_noise > 0.0
    stop_modes = {name for name, mode in spec.automaton.modes.items() if mode.controller == "stop"}
    while True:
        sample = sampler.sample(t, t_prev)
        seen = model.measure(state)
        measured = measure(seen, sample, robot)
        try:
            command = supervisor.step(t, measured, sample)
        except InputError as err:       # a non-finite or absurd state: the closed loop has diverged
            raise SimulationError(f"the simulation diverged at t = {t:.3f} s ({err})", where=plan.source) from err
        true_v = command.lyapunov
        if noisy:
            true_v = supervisor.lyapunov(t, measure(state, sample, robot), sample)
        recorder.record(t, state, sample, command, measured, true_v)
        completed = t >= sampler.duration and command.mode in stop_modes and _at_rest(state)
        if completed or t >= limit - 1e-9:
            break
        state = advance(t, state, command)
        t_prev = t
        n += 1
        t = n * dt
        bar.update(t)
    bar.close()
    return recorder.result(spec=spec, plan=plan, plant=plant_name, realism=realism,
                           switches=supervisor.switches, planner_events=sampler.events,
                           final_pose=reference.pose(sampler.duration), completed=completed)


def _stepper(model, robot, realism, integrator: str, substeps: int, dt: float):
    """``advance(t, state, command) -> state`` one control period later (the command held)."""
    exact = (integrator == "auto" and isinstance(model, KinematicPlant)
             and realism.steering_lag == 0.0 and realism.slip == 0.0)
    limit = robot.limits.wheel_speed

    def rk4(t, state, command):
        act = command.actuation
        return rk4_segment(lambda tt, s: model.derivative(tt, s, act), t, state, dt, substeps)

    def scipy(t, state, command):
        from scipy.integrate import solve_ivp

        act = command.actuation
        sol = solve_ivp(lambda tt, s: model.derivative(tt, s, act), (t, t + dt), state,
                        method="RK45", rtol=1e-10, atol=1e-12)
        return sol.y[:, -1]

    reach = max(math.hypot(x, y) for x, y in zip(robot.xs, robot.ys))

    def fast(t, state, command):
        out = _exact_segment_values(robot, state.tolist(), command, dt)
        if math.isfinite(limit) and math.hypot(out[7], out[8]) + abs(out[9]) * reach >= limit:
            # a wheel may reach its speed limit in this hold: the plant's own right-hand side decides
            ux, uy = wheel_velocities(out[7:10], robot.xs, robot.ys)
            if max(math.hypot(a, b) for a, b in zip(ux, uy)) >= limit:
                return rk4(t, state, command)
        return np.array(out)

    if integrator == "solve_ivp":
        return scipy
    return fast if exact else rk4


def _at_rest(state: np.ndarray) -> bool:
    return math.hypot(state[7], state[8]) < SETTLE_SPEED and abs(state[9]) < SETTLE_SPEED


def _initial_state(plan, sampler, robot, supervisor) -> np.ndarray:
    """At rest at the plan's start pose, wheels aligned toward the first motion."""
    pose = np.asarray(plan.start_pose, dtype=float)
    tol = RestSettings.of(supervisor.spec.automaton.modes[supervisor.mode], supervisor.spec).approach_tol
    beta = initial_wheels(pose, sampler.sample(0.0, None), tol)
    return make_state(pose, beta, (0.0, 0.0, 0.0))


class _Progress:
    """A one-line progress bar on stderr, shown only on a terminal."""

    def __init__(self, total: float, enabled: bool | None) -> None:
        self.total = total
        self.enabled = sys.stderr.isatty() if enabled is None else bool(enabled)
        self._shown = -1

    def update(self, t: float) -> None:
        if not self.enabled:
            return
        percent = min(100, int(100.0 * t / self.total))
        if percent != self._shown:
            self._shown = percent
            filled = percent // 4
            sys.stderr.write(f"\rsimulating [{'#' * filled}{'.' * (25 - filled)}] {percent:3d}%  t = {t:6.2f} s")
            sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()
