"""An oracle for the verifier's claim, checked on one simulated run (never imports :mod:`verify`).

A SAFE verdict claims (docs/verification.md §6): at every reference change
(planner events ``start`` and ``stop``) the active mode's Lyapunov function
is at most the settled level ``L``, every planner event is taken, and
Branicky's condition holds. :func:`check` simulates the plan
(:func:`hybrid.sim.simulator.simulate`, nominal: the spec's realism) and
:func:`judge` recomputes, from the trace alone, what that claim says:

* ``L = min_j min_k tol_k² / (P_j⁻¹)_kk`` over the modes' designs with the
  box :data:`TOLERANCE` (:func:`settled_level`);
* per tick and visit, the error state ``x_j`` of the visited mode against
  the reference its controller tracks, rebuilt here from the plan and the
  trace's posture and twist: the trajectory (driving modes), the hold point
  at the waypoint where the reference comes to rest (kind ``stop``; the
  start pose for the initial visit), the start line from the entry position
  along the wheels at ``v0 = f n l12`` (kind ``start``); ``V_j = xᵀ P_j x``
  with ``P_j = mode.design.lyapunov``. The trace's own ``V`` column is only
  compared as a side check (an ``info:`` line when they differ).

Findings (each makes the verdict not ok): ``V above L`` at a ``start`` or
``stop`` -- at the tick it is raised (the mode active before that tick's
switch) and at the tick the supervisor takes the transition consuming it
(the source mode) --, an event never taken, a run not completed or ending
outside the goal tolerance, a broken Branicky condition. Actuator
saturation is reported as ``info:`` only.

Branicky's condition is claimed up to each visit's certified floor
(docs/verification.md §5 item 4): a rise that the simulator's diagnostic
reports (beyond ``simulation.branicky_tolerance``) is a finding unless
``V_exit^(1/2) <= (V_entry (1 + RTOL))^(1/2) + delta^(1/2)`` with ``delta <= L``, ``delta`` recomputed
here from this visit's rebuilt errors (:func:`disturbance_floor`: the held loop
``Phi`` from the exponential of the augmented design matrices, ``P_d`` from the
discrete Lyapunov equation, ``d_k = x_{k+1} - Phi x_k``).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from dataclasses import dataclass

import numpy as np

from hybrid.plan.reference import Reference

__all__ = ["OracleVerdict", "TOLERANCE", "CLAIM_PREFIXES", "settled_level", "check", "judge", "disturbance_floor"]

#: The settled box: position (m), speed (m/s), heading (rad), heading rate (rad/s).
TOLERANCE = {"position": 0.05, "speed": 0.05, "heading": 0.05, "heading_rate": 0.05}
#: Relative slack of the ``V <= L`` comparison.
RTOL = 1e-9
#: Relative disagreement of the recomputed and the recorded ``V`` reported as info.
V_AGREEMENT = 1e-6
#: How the findings on the SAFE claim itself begin (the others are about the goal).
CLAIM_PREFIXES = ("V above L", "untaken", "Branicky")
_TINY = 1e-9


@dataclass(frozen=True)
class OracleVerdict:
    """What the oracle found on one simulated run.

    Parameters
    ----------
    ok : bool
        No finding.
    findings : tuple of str
        Each a broken part of the SAFE claim (``V above L at start t=...``).
    switch_ticks : tuple of (int, str, str)
        ``(tick, source, target)`` of every simulated switch.
    info : tuple of str
        Observations that do not judge the claim (saturation, side checks).
    """

    ok: bool
    findings: tuple[str, ...]
    switch_ticks: tuple[tuple[int, str, str], ...]
    info: tuple[str, ...] = ()

    @property
    def claim_findings(self) -> tuple[str, ...]:
        """The findings against what SAFE claims itself (``V`` at the reference changes, events
        taken, Branicky), without those on the goal (completion, final pose)."""
        return tuple(f for f in self.findings if f.startswith(CLAIM_PREFIXES))


def settled_level(spec, tolerance: dict[str, float] | None = None) -> float:
    """The settled level ``L``: the largest ``{V_j <= L}`` inside the box, for every mode ``j``."""
    box = TOLERANCE if tolerance is None else tolerance
    level = math.inf
    for mode in spec.automaton.modes.values():
        inverse = np.linalg.inv(np.asarray(mode.design.lyapunov, dtype=float))
        for k, name in enumerate(mode.design.state_names):
            rate, axis = name.startswith("de_"), name.split("_", 1)[1]
            key = ("heading_rate" if rate else "heading") if axis == "theta" else ("speed" if rate else "position")
            level = min(level, box[key] ** 2 / float(inverse[k, k]))
    return level


def disturbance_floor(design, period: float, x: np.ndarray) -> float:
    """``c_up (sum_k rho^((n-1-k)/2) |d_k|_{P_d})^2``: the ``V`` the measured disturbance can leave at the
    last of the consecutive errors ``x`` (rows) of one visit of a mode with ``design``, held for ``period``."""
    from scipy.linalg import eigh, expm, solve_discrete_lyapunov

    a, b = (np.asarray(m, dtype=float) for m in design.matrices)
    n, m = b.shape
    aug = np.zeros((n + m, n + m))
    aug[:n, :n], aug[:n, n:] = a, b
    e = expm(aug * period)
    phi = e[:n, :n] - e[:n, n:] @ np.asarray(design.gain, dtype=float)
    pd = solve_discrete_lyapunov(phi.T, np.eye(n))
    pd = 0.5 * (pd + pd.T)
    rho = float(eigh(phi.T @ pd @ phi, pd, eigvals_only=True)[-1])
    c_up = float(eigh(np.asarray(design.lyapunov, dtype=float), pd, eigvals_only=True)[-1])
    if len(x) < 2:
        return 0.0
    d = x[1:] - x[:-1] @ phi.T
    norms = np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", d, pd, d), 0.0))
    return c_up * float(norms @ math.sqrt(rho) ** np.arange(len(norms) - 1, -1, -1.0)) ** 2


def check(spec, plan, plant: str = "kinematic") -> OracleVerdict:
    """Simulate ``plan`` on ``plant`` and :func:`judge` the run."""
    from hybrid.sim.simulator import simulate

    return judge(spec, plan, simulate(spec, plan, plant=plant, progress=False))


def judge(spec, plan, result) -> OracleVerdict:
    """The findings of one simulated run (a :class:`hybrid.sim.result.SimulationResult` of ``plan``)."""
    tr = result.trace
    t = np.asarray(tr["t"], dtype=float)
    level = settled_level(spec)
    ticks = [0] + [_tick(t, s.time) for s in result.switches]
    modes = [result.initial_mode] + [s.target for s in result.switches]
    reference = Reference.of(plan)
    runs, states = _visit_values(spec, plan, reference, tr, ticks, modes)
    findings, info = [], []

    def before(k: int) -> tuple[str, float]:
        visit = max(bisect_left(ticks, k) - 1, 0)
        return modes[visit], float(runs[visit][k - ticks[visit]])

    watched = spec.automaton.events
    raised = [(te, e) for te, e in plan.events() if e in watched]
    raised_at = [_tick(t, te) for te, _ in raised]
    taken = [(_tick(t, s.time), s) for s in result.switches if s.event is not None]
    for n, ((te, event), k) in enumerate(zip(raised, raised_at)):
        if k >= len(t):
            findings.append(f"untaken {event} at t={te:.3f}: raised after the run ended")
            continue
        mode, v = before(k)
        if v > level * (1.0 + RTOL):
            findings.append(f"V above L at {event} t={te:.3f} (raised): V_{mode} = {v:.4g} = {v / level:.3g} L")
        later = [m for m in raised_at[n + 1:] if m > k]
        end = later[0] if later else len(t)
        took = [(at, s) for at, s in taken if s.event == event and k <= at < end]
        if not took:
            findings.append(f"untaken {event} at t={te:.3f}: no switch took it")
            continue
        at, switch = took[0]
        mode, v = before(at)
        if v > level * (1.0 + RTOL):
            findings.append(f"V above L at {event} t={t[at]:.3f} (taken {switch.source}->{switch.target}): "
                            f"V_{mode} = {v:.4g} = {v / level:.3g} L")
    summary = result.summary()
    findings += _goal(plan, reference, result, summary)
    from hybrid.settings import settings_of

    period = settings_of(spec).simulation.control_period
    for b in summary["branicky_violations"]:
        visit = bisect_right(ticks, _tick(t, b["entry_time"])) - 1
        floor = disturbance_floor(spec.automaton.modes[b["mode"]].design, period,
                                  states[visit][:_tick(t, b["exit_time"]) + 1 - ticks[visit]])
        if floor <= level and math.sqrt(b["V_exit"]) <= math.sqrt(b["V_entry"] * (1.0 + RTOL)) + math.sqrt(floor):
            continue
        findings.append(f"Branicky broken in {b['mode']} t={b['entry_time']:.3f}..{b['exit_time']:.3f}: "
                        f"V {b['V_entry']:.4g} -> {b['V_exit']:.4g} (certified floor {floor:.4g}, L = {level:.4g})")
    info += _side_checks(tr, ticks, runs, level)
    info += _saturation(result)
    return OracleVerdict(not findings, tuple(findings),
                         tuple((k, s.source, s.target) for k, s in zip(ticks[1:], result.switches)), tuple(info))


def _tick(t: np.ndarray, time: float) -> int:
    return int(np.searchsorted(t, time - _TINY))


def _visit_values(spec, plan, reference, tr, ticks: list[int],
                  modes: list[str]) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """``V_j`` and the error states ``x_j`` (rows) of each visit over its ticks, entry to the next
    visit's entry (inclusive)."""
    t = np.asarray(tr["t"], dtype=float)
    theta = np.asarray(tr["theta"], dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    pose = np.column_stack([tr["x"], tr["y"], theta])
    velocity = np.column_stack([c * tr["vx"] - s * tr["vy"], s * tr["vx"] + c * tr["vy"], tr["omega"]])
    states = [reference.state(float(u)) for u in np.clip(t, 0.0, reference.duration)]
    ref_pose = np.array([state[0] for state in states]).reshape(-1, 3)
    ref_vel = np.array([state[1] for state in states]).reshape(-1, 3)
    schedule = plan.schedule()
    out, states = [], []
    for n, (entry, name) in enumerate(zip(ticks, modes)):
        stop = (ticks[n + 1] if n + 1 < len(ticks) else len(t) - 1) + 1
        span = slice(entry, stop)
        mode = spec.automaton.modes[name]
        goal_pose, goal_vel = ref_pose[span].copy(), ref_vel[span].copy()
        if mode.controller == "stop":
            # the trajectory into its rest, then (from the next start on) that rest pose; at reset the start pose
            until = t[entry] if n == 0 else _next_start(plan, t[entry])
            held = t[span] >= until
            goal_pose[held] = pose[0] if n == 0 else reference.pose(min(until, reference.duration))
            goal_vel[held] = 0.0
        elif mode.controller == "start":
            line = _start_line(spec, mode, plan, reference, schedule, tr, entry, pose, ref_vel)
            if line is not None:
                origin, direction, speed, ramp = line
                tau = t[span] - t[entry]
                sigma = np.clip(tau / ramp, 0.0, 1.0)
                rise = sigma ** 3 * (10.0 - 15.0 * sigma + 6.0 * sigma ** 2)
                along = np.where(tau < ramp, ramp * sigma ** 4 * (2.5 - 3.0 * sigma + sigma ** 2), tau - 0.5 * ramp)
                goal_pose[:, :2] = origin + np.outer(speed * along, direction)
                goal_pose[:, 2] = pose[entry, 2]
                goal_vel[:, :2] = np.outer(speed * rise, direction)
                goal_vel[:, 2] = 0.0
        index = [{"x": 0, "y": 1, "theta": 2}[axis] for axis in mode.design.axes]
        e = goal_pose[:, index] - pose[span][:, index]
        if 2 in index:
            e[:, index.index(2)] = np.remainder(e[:, index.index(2)] + math.pi, 2.0 * math.pi) - math.pi
        x = np.hstack([e, goal_vel[:, index] - velocity[span][:, index]])
        p = np.asarray(mode.design.lyapunov, dtype=float)
        out.append(np.einsum("ij,jk,ik->i", x, p, x))
        states.append(x)
    return out, states


def _next_start(plan, time: float) -> float:
    """The first planner ``start`` after ``time`` (inf: none)."""
    return min([te for te, e in plan.events() if e == "start" and te > time + _TINY] + [math.inf])


def _start_line(spec, mode, plan, reference, schedule, tr, entry: int, pose, ref_vel):
    """Origin, unit direction, speed ``v0 = f n l12`` and ramp time of a start mode's line entered at
    tick ``entry``; None when the robot is where the reference starts (the mode tracks the trajectory)."""
    t0 = float(tr["t"][entry])
    tol = float(mode.settings.get("approach_tol", 0.1))
    starts = [te for te, e in plan.events() if e == "start"]
    # the start the sampler names: the last one whose following event is still ahead, else the next one
    after = [te for te in starts if min([e for e, _ in plan.events() if e > te + _TINY]
                                        + [reference.duration]) > t0 + _TINY]
    if after:
        where = reference.pose(after[0])
        if math.hypot(where[0] - pose[entry, 0], where[1] - pose[entry, 1]) <= tol:
            return None
    wheels = spec.robot["wheels"]
    l12 = math.hypot(wheels[0]["x"] - wheels[1]["x"], wheels[0]["y"] - wheels[1]["y"])
    speed = float(mode.settings.get("eta_ref_factor", 2.0)) * float(spec.value("n")) * l12
    beta = [float(tr[f"beta{i}"][entry]) for i in range(1, 5)]
    phi = float(pose[entry, 2]) + 0.5 * math.atan2(sum(math.sin(2 * b) for b in beta),
                                                   sum(math.cos(2 * b) for b in beta))
    direction = np.array([math.cos(phi), math.sin(phi)])
    toward = ref_vel[entry, :2]
    events = [start for start, _ in schedule[1:]]
    for start, phase in schedule[1:]:
        until = min([e for e in events if e > start + _TINY] + [reference.duration])
        if phase.state == "startup" and until > t0 + _TINY:
            w = plan.waypoints[phase.waypoint]
            toward = np.array([w.x, w.y]) - pose[entry, :2]
            if math.hypot(*toward) <= tol:
                ahead = reference.pose(min(start + min(1.0, until - start), reference.duration))
                toward = np.asarray(ahead[:2]) - np.array([w.x, w.y])
            break
    if float(direction @ toward) < 0.0:
        direction = -direction
    return pose[entry, :2], direction, speed, float(mode.settings.get("start_ramp", 1.0))


def _goal(plan, reference, result, summary) -> list[str]:
    out = []
    if not summary["completed"]:
        state = ("at rest" if summary["at_rest"] else "stopped at the time limit")
        out.append(f"not completed ({state}): final error {summary['final_position_error_m']:.4f} m, "
                   f"{summary['final_heading_error_rad']:.4f} rad")
    last = plan.waypoints[-1]
    goal_heading = reference.pose(reference.duration)[2]
    tr = result.trace
    miss = math.hypot(last.x - tr["x"][-1], last.y - tr["y"][-1])
    turn = abs(math.remainder(goal_heading - tr["theta"][-1], 2.0 * math.pi))
    tol = result.goal_tolerance
    if miss > tol["position"] or turn > tol["heading"]:
        out.append(f"final pose outside the goal tolerance: {miss:.4f} m, {turn:.4f} rad")
    return out


def _side_checks(tr, ticks: list[int], runs: list[np.ndarray], level: float) -> list[str]:
    """The recorded ``V`` column against the recomputed values of the active visits."""
    recorded = np.asarray(tr["V"], dtype=float)
    worst, at = 0.0, 0
    for k in range(len(recorded)):
        visit = bisect_right(ticks, k) - 1
        mine = float(runs[visit][k - ticks[visit]])
        gap = abs(mine - recorded[k]) / max(level, abs(mine))
        if gap > worst:
            worst, at = gap, k
    if worst <= V_AGREEMENT:
        return []
    return [f"info: recorded V differs from the recomputed one by {worst:.3g} (relative) at t={tr['t'][at]:.3f}"]


def _saturation(result) -> list[str]:
    """Ticks where a commanded steering rate, a wheel speed or a drive torque is at its limit."""
    tr, limits, out = result.trace, result.limits, []
    checks = (("steering_rate", "steering rate", 1.0 - 1e-9), ("wheel_speed", "wheel speed", 0.99),
              ("torque", "drive torque", 1.0 - 1e-9))
    for column, label, share in checks:
        limit = limits.get("drive_torque" if column == "torque" else column, math.inf)
        if not math.isfinite(limit):
            continue
        peak = np.max(np.abs(np.column_stack([tr[f"{column}{i}"] for i in range(1, 5)])), axis=1)
        hit = np.flatnonzero(peak >= share * limit)
        if hit.size:
            out.append(f"info: {label} at its limit {limit:g} on {hit.size} ticks from t={tr['t'][hit[0]]:.3f}")
    return out
