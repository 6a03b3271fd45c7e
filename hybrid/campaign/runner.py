"""One run of a campaign, as a worker executes it: the inputs shipped once, one row per run.

A :class:`Job` holds everything a worker needs — the campaign, the texts of
the spec and of the trajectories, every mode's gain and Lyapunov matrix
(computed once by the caller, so no worker imports python-control) and the
settled level ``L`` — as plain picklable data, so a remote Dask worker needs
no shared files. Each worker process loads it once (:func:`_context`, cached
by the job's token) and then runs chunks of run indices (:func:`run_chunk`).

A row (:data:`METRICS`): ``completed`` (the run ended at rest on the goal with
every event taken — :meth:`hybrid.sim.result.SimulationResult.summary`), the final
and the largest position error, the error bound after acquisition, Branicky's
condition and its number of violations, ``max_v_over_l`` (``V_j`` of the
active mode at the last tick before each planner ``start`` and ``stop``, the
reference changes after the first tick, divided by ``L``; empty without ``L``), the actuator peaks,
the switches, the simulated time, and ``wall_s``. A run the simulator refuses
(it diverged) gives a row with ``error`` and ``completed`` false.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from hybrid.campaign.schema import Campaign

__all__ = ["Job", "run_chunk", "run_one", "METRICS", "make_job"]

#: The metric columns of a row, in order (after run, trajectory, level, seed and the options).
METRICS = ("completed", "at_rest", "final_position_error_m", "final_heading_error_rad", "max_tracking_error_m",
           "tracking_error_bound_m", "branicky_ok", "branicky_violations", "max_v_over_l",
           "max_steering_rate_rad_s", "max_wheel_speed_m_s", "max_torque_nm", "max_wheel_angle_step_rad",
           "max_slip_m_s", "switches", "duration_s", "error", "wall_s")
#: Planner events that change the reference.
REFERENCE_CHANGES = ("start", "stop")


@dataclass(frozen=True)
class Job:
    """The inputs of a campaign's runs, shipped to every worker (picklable).

    Parameters
    ----------
    campaign : hybrid.campaign.schema.Campaign
    spec_text, spec_source : str
        The spec file's text and path.
    trajectories : tuple of (str, str)
        Text and path of each trajectory.
    designs : tuple of (str, ndarray, ndarray)
        Mode name, gain ``K`` and Lyapunov matrix ``P`` of each designed mode.
    level : float or None
        The settled level ``L`` of ``max_v_over_l``.
    """

    campaign: Campaign
    spec_text: str
    spec_source: str
    trajectories: tuple[tuple[str, str], ...]
    designs: tuple[tuple[str, np.ndarray, np.ndarray], ...]
    level: float | None = None

    @property
    def token(self) -> str:
        """Identifies the job in a worker's cache."""
        import hashlib

        digest = hashlib.sha256(self.spec_text.encode("utf-8"))
        for text, _ in self.trajectories:
            digest.update(text.encode("utf-8"))
        return f"{self.campaign.fingerprint}:{digest.hexdigest()[:16]}"


def make_job(campaign, spec, *, level: float | None = None) -> Job:
    """The :class:`Job` of ``campaign`` with its loaded ``spec`` (every mode designed here)."""
    from automata.yamlsafe import read_file

    designs = tuple((name, _plain(m.design.gain), _plain(m.design.lyapunov))
                    for name, m in spec.automaton.modes.items() if m.design is not None)
    return Job(campaign=campaign, spec_text=read_file(campaign.spec, what="spec"), spec_source=campaign.spec,
               trajectories=tuple((read_file(p, what="trajectory"), p) for p in campaign.trajectories),
               designs=designs, level=level)


def _plain(matrix) -> np.ndarray:
    """A fresh C-contiguous float copy: the parent's gains may be strided views, and numpy's
    kernels round differently on strided and contiguous operands, so every process (the
    replaying one too) computes with the same layout."""
    return np.array(matrix, dtype=float, order="C", copy=True)


_CONTEXTS: dict[str, tuple] = {}


def _context(job: Job) -> tuple:
    """``(spec, plans, levels)`` of ``job``, loaded once per process."""
    found = _CONTEXTS.get(job.token)
    if found is None:
        from automata import load_spec
        from hybrid.plan.format import load_trajectory

        spec = load_spec(job.spec_text)
        for name, gain, lyapunov in job.designs:
            spec.automaton.modes[name].design.adopt(_plain(gain), _plain(lyapunov))
        plans = tuple(load_trajectory(text) for text, _ in job.trajectories)
        found = (spec, plans, job.campaign.levels)
        _CONTEXTS.clear()
        _CONTEXTS[job.token] = found
    return found


def run_chunk(job: Job, indices) -> list[dict]:
    """The rows of the runs ``indices`` (a worker's task)."""
    context = _context(job)
    return [run_one(job, index, context=context) for index in indices]


def run_one(job: Job, index: int, *, context=None) -> dict:
    """Simulate run ``index`` of the job and return its row.

    Parameters
    ----------
    job : Job
    index : int
        The run's number.
    context : tuple, optional
        From :func:`_context` (loaded when omitted).
    """
    from automata.errors import HybridctlError
    from hybrid.campaign.sampling import run_plan
    from hybrid.campaign.targets import apply
    from hybrid.sim.simulator import simulate

    spec, plans, levels = context or _context(job)
    campaign = job.campaign
    plan = run_plan(campaign, index, levels)
    row = {"run": index, "trajectory": campaign.labels[plan.trajectory], "level": plan.level, "seed": plan.seed}
    row.update({f"p.{name}": plan.values.get(name) for name in campaign.parameters})
    clock = time.perf_counter()
    try:
        run_spec, run_trajectory = apply(spec, plans[plan.trajectory], plan.values)
        result = simulate(run_spec, run_trajectory, plant=campaign.plant, seed=plan.seed,
                          duration=campaign.duration, progress=False)
    except HybridctlError as exc:
        row.update({key: None for key in METRICS})
        row.update({"completed": False, "at_rest": False, "error": str(exc)})
    else:
        row.update(metrics(result, job.level))
    row["wall_s"] = time.perf_counter() - clock
    return row


def metrics(result, level: float | None) -> dict:
    """The metric columns (:data:`METRICS` but ``wall_s``) of a :class:`~hybrid.sim.result.SimulationResult`."""
    s = result.summary()
    out = {key: s[key] for key in ("completed", "at_rest", "final_position_error_m", "final_heading_error_rad",
                                   "max_tracking_error_m", "tracking_error_bound_m", "branicky_ok",
                                   "max_steering_rate_rad_s", "max_wheel_speed_m_s", "max_torque_nm",
                                   "max_wheel_angle_step_rad", "max_slip_m_s", "switches", "duration_s")}
    out["branicky_violations"] = len(s["branicky_violations"])
    out["max_v_over_l"] = None if level is None else max_v_over_l(result, level)
    out["error"] = None
    return out


def max_v_over_l(result, level: float) -> float | None:
    """Largest ``V_j / L`` of the mode left at a reference change (a switch that consumes ``start`` or
    ``stop``, the value the verifier judges; None: no change in the run).

    The plan's start at t = 0 is left out: no mode had been active before it.
    """
    values = [s.lyapunov_before for s in result.switches if s.event in REFERENCE_CHANGES and s.time > 0.0]
    return float(max(values) / level) if values else None
