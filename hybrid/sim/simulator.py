"""The simulator: the closed loop (:mod:`hybrid.loop`) run and recorded.

:func:`simulate` builds the :class:`~hybrid.loop.ClosedLoop` of a spec and a
plan (the supervisor over the named plant, the command held for one control
period), runs it and records every tick into a
:class:`~hybrid.sim.result.SimulationResult`, with a progress bar on a terminal.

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

import sys
from pathlib import Path

from hybrid.control.measurement import measure
from hybrid.errors import SimulationError
from hybrid.loop import INTEGRATORS, PLANTS, SETTLE_SPEED, ClosedLoop, exact_kinematic_segment, rk4_segment
from hybrid.records import floats_of
from hybrid.settings import settings_of
from hybrid.sim.result import SimulationResult, TraceRecorder

__all__ = ["simulate", "rk4_segment", "exact_kinematic_segment", "PLANTS", "INTEGRATORS", "SETTLE_SPEED",
           "SETTLE_ALLOWANCE"]

#: Without an explicit duration a run lasts at least the plan plus this (s).
SETTLE_ALLOWANCE = 10.0


def _load(spec, trajectory):
    if isinstance(spec, (str, Path)):
        from automata import load_spec

        spec = load_spec(spec)
    if isinstance(trajectory, (str, Path)):
        from hybrid.plan.format import load_trajectory

        trajectory = load_trajectory(trajectory)
    return spec, trajectory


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
    settings = settings_of(spec).simulation.for_run(plant=plant, duration=duration)
    plant_name, limit, realism = settings.plant, settings.duration, settings.realism
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise SimulationError(f"found seed {seed!r}; expected a non-negative integer", where="--seed")
        from dataclasses import replace

        realism = replace(realism, seed=seed)
    loop = ClosedLoop(spec, plan, plant=plant_name, realism=realism, substeps=substeps, integrator=integrator)
    if duration is None:
        limit = max(limit, loop.sampler.duration + SETTLE_ALLOWANCE)
    supervisor, robot = loop.supervisor, loop.robot
    recorder = TraceRecorder(robot)
    bar = _Progress(limit, progress)
    noisy = realism.position_noise > 0.0 or realism.heading_noise > 0.0
    record, update = recorder.record, bar.update if bar.enabled else None
    for tick in loop.ticks(limit):
        command = tick.command
        true_v = command.lyapunov
        if noisy:
            true_v = supervisor.lyapunov(tick.time, measure(tick.state, tick.reference, robot), tick.reference)
        record(tick.time, floats_of(tick, "state"), tick.reference, command, tick.measured, true_v)
        if update is not None:
            update(tick.time)
    bar.close()
    return recorder.result(spec=spec, plan=plan, plant=plant_name, realism=realism,
                           switches=supervisor.switches, planner_events=loop.sampler.events,
                           final_pose=loop.reference.pose(loop.sampler.duration), completed=loop.completed)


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
