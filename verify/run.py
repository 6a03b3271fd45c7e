"""The run the verifier judges: the runtime's own closed loop on the nominal plant.

No second implementation of the supervisor: :func:`nominal_run` executes
:class:`hybrid.loop.ClosedLoop` -- the real :class:`~hybrid.supervisor.Supervisor`
(switching rule, dwell, pending events, priorities, hysteresis), the mode
controllers, the actuator limits and the zero-order hold at ``control_rate`` --
over the named plant with no realism (no slip, mismatch, lag or noise), and
keeps what the checks need: per tick the active mode and its ``V``, the
switches with the left mode's ``V``, the planner events, the actuator limits
the supervisor met, and the guards it tried with their valuations. The
predicted switch ticks *are* the simulated ones.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import groupby

import numpy as np

__all__ = ["NominalRun", "nominal_run", "SETTLE_ALLOWANCE"]

#: The run goes on at most this long (s) after the reference's end, for the robot to come to rest.
SETTLE_ALLOWANCE = 10.0


@dataclass(frozen=True, eq=False)
class NominalRun:
    """What the verifier keeps of one run of the closed loop.

    Parameters
    ----------
    plant : str
        ``kinematic`` or ``dynamic``.
    dt : float
        Control period (s).
    times : ndarray, shape (n,)
        Tick times.
    modes : tuple of str
        The active mode after each tick's switch.
    lyapunov : ndarray, shape (n,)
        ``V_j`` of that mode at each tick.
    errors : tuple of ndarray
        That mode's error state at each tick.
    initial : str
        The automaton's initial mode.
    switches : tuple of hybrid.supervisor.SwitchEvent
        Every switch (with the left mode's error and ``V``).
    planner_events : tuple of (float, str)
        The reference's planner events.
    saturation : tuple of (float, str, Saturation, bool)
        ``(time, mode, limit, moving)`` of every actuator limit the supervisor applied;
        ``moving``: the robot was not at rest then (speed or yaw rate above
        :data:`hybrid.loop.SETTLE_SPEED`).
    decisions : tuple
        ``(time, transitions tried, valuation)`` of every tick whose guards were tried.
    completed : bool
        The robot came to rest in a stop mode after the reference's end.
    final_pose, goal : ndarray, shape (3,)
        Where the robot and the reference ended.
    """

    plant: str
    dt: float
    times: np.ndarray
    modes: tuple[str, ...]
    lyapunov: np.ndarray
    errors: tuple[np.ndarray, ...]
    initial: str
    switches: tuple
    planner_events: tuple[tuple[float, str], ...]
    saturation: tuple
    decisions: tuple
    completed: bool
    final_pose: np.ndarray
    goal: np.ndarray

    def tick(self, t: float) -> int:
        """Index of the tick at time ``t`` (the first at or after it)."""
        return min(int(np.searchsorted(self.times, t - 1e-9)), len(self.times) - 1)


def nominal_run(spec, plan, *, plant: str = "kinematic") -> NominalRun:
    """Run the spec's closed loop on ``plan`` over the nominal ``plant``.

    Parameters
    ----------
    spec : automata.model.Spec
    plan : hybrid.plan.trajectory.TrajectoryPlan
        A timed plan (interval durations take their ``lo``).
    plant : {"kinematic", "dynamic"}

    Returns
    -------
    NominalRun
        Until the robot rests after the reference's end, at most
        :data:`SETTLE_ALLOWANCE` s later.

    Raises
    ------
    SimulationError
        Unknown plant, or the run diverged (non-finite state).
    """
    from hybrid.loop import SETTLE_SPEED, ClosedLoop
    from hybrid.records import floats_of, storage_name

    loop = ClosedLoop(spec, plan, plant=plant)
    supervisor = loop.supervisor
    supervisor.decisions = []
    times, modes, values, errors = [], [], [], []
    saturation: list[tuple] = []
    error_of = storage_name("error")
    for tick in loop.ticks(loop.sampler.duration + SETTLE_ALLOWANCE):
        command = tick.command
        record = command.__dict__              # the command's fields and stored floats (hybrid.records)
        times.append(record["time"])
        modes.append(record["mode"])
        values.append(record["lyapunov"])
        errors.append(record[error_of])        # floats or an array: one array per visit (_vectors)
        if record["saturation"]:
            state = floats_of(tick, "state")
            moving = math.hypot(state[7], state[8]) >= SETTLE_SPEED or abs(state[9]) >= SETTLE_SPEED
            saturation.extend((tick.time, command.mode, limit, moving) for limit in command.saturation)
    state = floats_of(tick, "state")
    return NominalRun(plant=plant, dt=loop.dt, times=np.asarray(times), modes=tuple(modes),
                      lyapunov=np.asarray(values, dtype=float), errors=_vectors(errors),
                      initial=spec.automaton.initial, switches=supervisor.switches,
                      planner_events=tuple(loop.sampler.events), saturation=tuple(saturation),
                      decisions=tuple(supervisor.decisions), completed=loop.completed,
                      final_pose=np.array(state[:3], dtype=float),
                      goal=np.asarray(loop.reference.pose(loop.sampler.duration), dtype=float))


def _vectors(rows) -> tuple[np.ndarray, ...]:
    """Sequences of floats (or float arrays) as read-only float arrays: one 2-D array per run of rows of one
    length, split into its rows (views; one array per mode visit rather than one per tick)."""
    out: list[np.ndarray] = []
    for _, group in groupby(rows, key=len):
        block = np.array(list(group), dtype=float)
        block.setflags(write=False)
        out.extend(block)
    return tuple(out)
