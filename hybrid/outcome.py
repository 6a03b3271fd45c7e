"""The judgement of a run: visits, Branicky's condition, untaken planner events, goal errors.

Pure functions of a run's tick times, values of ``V`` and switches, shared by
:class:`hybrid.sim.result.SimulationResult` and the verifier (which runs the same
loop and must judge it by the same rules).

Branicky's condition (DESIGN.md §Verification, seed Appendix B): for every
visit of a mode ``j`` that ends in a switch, ``V_j`` at the visit's last tick is
at most ``V_j`` at its first tick (the entry, evaluated just after the switch
into ``j``), up to an absolute ``tolerance`` in units of ``V``. Visits still
open at the end, and a visit left at its first tick, are not judged.

One rule, two callers with their own tolerance: the simulator
(:class:`hybrid.sim.result.SimulationResult`, no certificate at hand) passes the
constant ``simulation.branicky_tolerance`` as a runtime diagnostic; the verifier
(:mod:`verify.concrete`) passes per visit the floor its sampled-data certificate
derives from the disturbance the held loop met in that visit
(docs/verification.md §5 item 4).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Sequence

import numpy as np

__all__ = ["visits", "branicky_violations", "untaken_events", "goal_errors", "BRANICKY_RTOL", "BRANICKY_TOLERANCE",
           "GOAL_TOLERANCE"]

#: Relative rounding guard of the Branicky comparison.
BRANICKY_RTOL = 1e-9

#: Default of ``simulation.branicky_tolerance``: the simulator's diagnostic forgives rises of ``V_j`` within
#: a visit below it (the verifier derives its tolerance per visit instead).
BRANICKY_TOLERANCE = 1e-6
#: Default of ``simulation.goal_tolerance``: final position (m) and heading (rad) error of a completed run.
GOAL_TOLERANCE = {"position": 0.05, "heading": 0.035}


def visits(times: np.ndarray, initial: str, switches: Sequence) -> list[dict]:
    """Per visit: mode, entry and exit tick indices (exit None while still open)."""
    entries = [(initial, 0)] + [(s.target, int(np.searchsorted(times, s.time - 1e-9))) for s in switches]
    out = []
    for k, (mode, start) in enumerate(entries):
        end = entries[k + 1][1] if k + 1 < len(entries) else None
        out.append({"mode": mode, "entry": start, "exit": end})
    return out


def branicky_violations(times: np.ndarray, v: np.ndarray, runs: list[dict],
                        tolerance: float | Sequence[float]) -> list[dict]:
    """Visits (of :func:`visits`) that end with ``V_j`` above its entry value plus ``tolerance``.

    Parameters
    ----------
    times, v : ndarray
        Tick times and the active mode's ``V`` at each tick.
    runs : list of dict
        The visits.
    tolerance : float or sequence of float
        One absolute tolerance (units of ``V``) for every visit, or one per visit of ``runs``.

    Returns
    -------
    list of dict
        ``mode``, ``entry_time``, ``exit_time``, ``V_entry`` and ``V_exit`` of each violating visit
        (judged visits have distinct entry times).
    """
    tolerances = [float(tolerance)] * len(runs) if isinstance(tolerance, (int, float)) else list(tolerance)
    bad = []
    for visit, tol in zip(runs, tolerances, strict=True):
        start, end = visit["entry"], visit["exit"]
        if end is None or end - 1 < start:
            continue
        v_in, v_out = float(v[start]), float(v[end - 1])
        if v_out > v_in * (1.0 + BRANICKY_RTOL) + tol:
            bad.append({"mode": visit["mode"], "entry_time": float(times[start]),
                        "exit_time": float(times[end - 1]), "V_entry": v_in, "V_exit": v_out})
    return bad


def untaken_events(times: np.ndarray, planner_events: Sequence, switches: Sequence,
                   supervisor_events: frozenset) -> list[dict]:
    """Planner events the supervisor uses that no switch took before the next such event was
    raised (which replaces it) or the run ended -- e.g. a ``start`` never acted on."""
    raised = sorted((float(te), e) for te, e in planner_events if e in supervisor_events)
    ticks = np.searchsorted(times, np.array([te for te, _ in raised], dtype=float) - 1e-9).tolist()
    taken: dict[str, list[int]] = {}                 # per event the ticks of the switches that took it, in order
    for s in switches:
        if s.event is not None:
            taken.setdefault(s.event, []).append(int(np.searchsorted(times, s.time - 1e-9)))
    out = []
    for k, ((te, e), tick) in enumerate(zip(raised, ticks)):
        later = bisect_right(ticks, tick, k + 1)      # the next raise on a later tick (ticks ascend)
        end = ticks[later] if later < len(ticks) else len(times)
        at = taken.get(e, ())
        first = bisect_left(at, tick)
        if tick >= len(times) or not (first < len(at) and at[first] < end):
            out.append({"time": te, "event": e})
    return out


def goal_errors(goal, pose) -> tuple[float, float]:
    """``(position error (m), |heading error| (rad))`` of a final ``pose`` against the ``goal`` pose."""
    dx, dy = float(goal[0]) - float(pose[0]), float(goal[1]) - float(pose[1])
    return math.hypot(dx, dy), abs(math.remainder(float(goal[2]) - float(pose[2]), 2.0 * math.pi))
