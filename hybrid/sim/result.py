"""The outcome of a simulation: trace, switches, summary; CSV and JSON output.

The trace has one row per control tick (the plant's true state at the tick,
before the command is applied, and the command computed there):

``t, mode, x, y, theta, vx, vy, omega, x_ref, y_ref, theta_ref, e_x, e_y,
e_theta, e_pos, eta12, eta34, speed, beta1..4, beta_cmd1..4,
steering_rate1..4, wheel_speed1..4, torque1..4, V, slip, misfit``

with ``(vx, vy, omega)`` the body twist, ``e = xi_ref - xi`` (the heading error wrapped), ``e_pos`` its planar
norm, ``wheel_speed_i`` the signed rolling speeds, ``torque_i`` the commanded
drive torques (0 for the kinematic plant), ``V = x^T P_j x`` of the active
mode ``j`` (``P_j = mode.design.lyapunov``, ``x`` of the true state, not of the
noisy measurement the controller saw), ``slip`` the largest lateral
wheel velocity (the no-slip residual) and ``misfit`` the residual (m/s) of the
wheels' forward kinematics (:meth:`hybrid.robot.kinematics.RigidFit.rolling_velocities`:
the wheel velocities that no rigid-body motion explains when each wheel rolls
along its plane at the speed the twist asks of it; slip factors aside).

Branicky's condition (DESIGN.md §Verification, seed Appendix B) as checked
here: for every visit of a mode ``j`` that ends in a switch, ``V_j`` at the
visit's last tick is at most ``V_j`` at its first tick (the entry, evaluated
just after the switch into ``j``): each switch out of ``j`` happens from the
"stabilized" state of the seed's three-state abstraction. Visits still open
at the end, and the initial mode's visit if it is left at the first tick, are
not judged. Rises smaller than ``simulation.branicky_tolerance`` (absolute, in
units of ``V``; default :data:`BRANICKY_TOLERANCE`) are not violations: the
certificates are continuous-time, the runtime holds each command for one
control tick, and near the reference that hold keeps ``V`` at a small floor
(rises of 1e-7 to 1e-6 seen with the default spec, errors of about a
millimetre). Real disturbances (slip, mismatch, lag) rise above it.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from hybrid.outcome import (
    BRANICKY_TOLERANCE,
    GOAL_TOLERANCE,
    branicky_violations,
    goal_errors,
    untaken_events,
    visits,
)
from hybrid.records import floats_of

__all__ = ["SimulationResult", "TraceRecorder", "COLUMNS", "ACQUIRED_M", "acquisition_tick"]

COLUMNS = (("t", "mode", "x", "y", "theta", "vx", "vy", "omega", "x_ref", "y_ref", "theta_ref",
            "e_x", "e_y", "e_theta", "e_pos", "eta12", "eta34", "speed")
           + tuple(f"beta{i}" for i in range(1, 5)) + tuple(f"beta_cmd{i}" for i in range(1, 5))
           + tuple(f"steering_rate{i}" for i in range(1, 5)) + tuple(f"wheel_speed{i}" for i in range(1, 5))
           + tuple(f"torque{i}" for i in range(1, 5)) + ("V", "slip", "misfit"))

#: The reference counts as acquired from the first tick at which the robot is this close to it (m).
ACQUIRED_M = 0.005


def acquisition_tick(e_pos) -> int:
    """Index of the first tick with ``e_pos <= ACQUIRED_M`` (``len(e_pos)`` if none).

    The tracking error *after acquisition* counts every tick from there on, in
    every mode (starts and stops included): a robot that starts on the
    reference is acquired from its first tick; one that starts off it (the
    seed's scenario, 1 m off the line) once it has first closed to 5 mm.
    """
    close = np.asarray(e_pos) <= ACQUIRED_M
    return int(np.argmax(close)) if close.any() else len(close)

@dataclass(frozen=True, eq=False)
class SimulationResult:
    """A finished simulation (frozen).

    Parameters
    ----------
    spec_name, trajectory_name, plant : str
        What was simulated.
    realism : mapping
        The realism options used.
    trace : mapping of str to ndarray
        One column per name of :data:`COLUMNS` (``mode`` holds strings).
    switches : tuple of SwitchEvent
        Every mode switch.
    planner_events : tuple of (float, str)
        The reference's planner events.
    initial_mode : str
        The automaton's initial mode.
    final_pose : ndarray, shape (3,)
        Where the reference comes to rest at its end.
    completed : bool
        The run ended at rest after the reference's end (not at the time limit);
        the summary's ``completed`` also asks for the goal and every event taken.
    limits : mapping of str to float
        The robot's actuator limits.
    dwell : mapping of str to float
        ``min_dwell`` of each mode.
    kinds : mapping of str to str
        Controller kind of each mode.
    goal_tolerance : mapping of str to float
        Largest final ``position`` (m) and ``heading`` (rad) error of a completed run.
    supervisor_events : frozenset of str
        The events the supervisor's transitions use (the others it ignores).
    branicky_tolerance : float
        Rises of ``V_j`` within a visit up to this are not Branicky violations.
    """

    spec_name: str
    trajectory_name: str
    plant: str
    realism: Mapping[str, float]
    trace: Mapping[str, np.ndarray]
    switches: tuple
    planner_events: tuple
    initial_mode: str
    final_pose: np.ndarray
    completed: bool
    limits: Mapping[str, float] = field(default_factory=dict)
    dwell: Mapping[str, float] = field(default_factory=dict)
    kinds: Mapping[str, str] = field(default_factory=dict)
    goal_tolerance: Mapping[str, float] = field(default_factory=lambda: dict(GOAL_TOLERANCE))
    supervisor_events: frozenset = frozenset()
    branicky_tolerance: float = BRANICKY_TOLERANCE

    # -- checks ---------------------------------------------------------------------
    @property
    def modes_visited(self) -> tuple[str, ...]:
        """Mode names in order of entry (the initial mode first)."""
        return (self.initial_mode,) + tuple(s.target for s in self.switches)

    def visits(self) -> list[dict]:
        """Per visit: mode, entry and exit tick indices (exit None while still open)."""
        return visits(self.trace["t"], self.initial_mode, self.switches)

    def branicky_violations(self) -> list[dict]:
        """Visits that end with ``V_j`` above its entry value (see the module notes)."""
        return branicky_violations(self.trace["t"], self.trace["V"], self.visits(), self.branicky_tolerance)

    @property
    def branicky_ok(self) -> bool:
        """Every switch out of a mode happened with ``V_j`` below its entry value."""
        return not self.branicky_violations()

    def dwell_violations(self) -> list[dict]:
        """Switches out of a mode before its ``min_dwell`` had passed (chattering)."""
        t = self.trace["t"]
        times = [float(t[0])] + [s.time for s in self.switches]
        bad = []
        for k, s in enumerate(self.switches):
            stay = s.time - times[k]
            if stay < self.dwell.get(s.source, 0.0) - 1e-9:
                bad.append({"mode": s.source, "time": s.time, "stay": stay})
        return bad

    def untaken_events(self) -> list[dict]:
        """Planner events the supervisor uses that no switch took before the next such event
        was raised (which replaces it) or the run ended — e.g. a ``start`` never acted on."""
        return untaken_events(self.trace["t"], self.planner_events, self.switches, self.supervisor_events)

    # -- summary --------------------------------------------------------------------
    def summary(self) -> dict:
        """JSON-ready key figures of the run."""
        tr = self.trace
        numeric = [np.asarray(tr[c], dtype=float) for c in COLUMNS if c != "mode"]
        finite = bool(all(np.all(np.isfinite(col)) for col in numeric))
        e_pos = tr["e_pos"]
        acquired = acquisition_tick(e_pos)
        after = e_pos[acquired:]
        final = len(tr["t"]) - 1
        position, heading = goal_errors(self.final_pose, (tr["x"][final], tr["y"][final], tr["theta"][final]))
        betas = np.column_stack([tr[f"beta_cmd{i}"] for i in range(1, 5)])
        steps = np.abs(np.diff(betas, axis=0)) if len(betas) > 1 else np.zeros((1, 4))
        rates = np.column_stack([tr[f"steering_rate{i}"] for i in range(1, 5)])
        torques = np.column_stack([tr[f"torque{i}"] for i in range(1, 5)])
        wheel_speeds = np.column_stack([tr[f"wheel_speed{i}"] for i in range(1, 5)])
        span = float(tr["t"][final] - tr["t"][0])
        untaken = self.untaken_events()
        tol = self.goal_tolerance
        on_goal = position <= tol["position"] and heading <= tol["heading"]
        return {
            "spec": self.spec_name,
            "trajectory": self.trajectory_name,
            "plant": self.plant,
            "realism": dict(self.realism),
            "completed": bool(self.completed and on_goal and not untaken),
            "at_rest": self.completed,
            "goal_tolerance": dict(tol),
            "untaken_events": untaken,
            "duration_s": span,
            "modes_visited": list(self.modes_visited),
            "switches": len(self.switches),
            "switch_rate_per_s": len(self.switches) / span if span > 0 else 0.0,
            "dwell_ok": not self.dwell_violations(),
            "final_position_error_m": position,
            "final_heading_error_rad": heading,
            "final_speed_m_s": float(tr["speed"][final]),
            "max_tracking_error_m": float(np.max(e_pos)),
            "acquired_at_s": float(tr["t"][acquired]) if len(after) else None,
            "tracking_error_bound_m": float(np.max(after)) if len(after) else None,
            "tracking_error_rms_m": float(np.sqrt(np.mean(after * after))) if len(after) else None,
            "max_heading_error_rad": float(np.max(np.abs(tr["e_theta"]))),
            "max_steering_rate_rad_s": float(np.max(np.abs(rates))),
            "max_wheel_angle_step_rad": float(np.max(steps)),
            "max_wheel_speed_m_s": float(np.max(np.abs(wheel_speeds))),
            "max_torque_nm": float(np.max(np.abs(torques))),
            "max_slip_m_s": float(np.max(tr["slip"])),
            "finite": finite,
            "branicky_ok": self.branicky_ok,
            "branicky_violations": self.branicky_violations(),
            "events": [s.to_dict() for s in self.switches],
            "planner_events": [{"time": float(t), "event": e} for t, e in self.planner_events],
        }

    def text(self) -> str:
        """A one-screen human summary."""
        s = self.summary()
        bound = s["tracking_error_bound_m"]
        lines = [
            f"simulated {s['spec']} on {s['trajectory']} ({s['plant']} plant): {s['duration_s']:.2f} s, "
            + ("completed at rest" if s["completed"] else "at rest but NOT completed" if s["at_rest"]
               else "stopped at the time limit"),
            f"modes visited   {' -> '.join(s['modes_visited'])}",
            f"switches        {s['switches']} ({s['switch_rate_per_s']:.2f}/s), dwell respected: {s['dwell_ok']}",
            f"final error     {100 * s['final_position_error_m']:.2f} cm, "
            f"{math.degrees(s['final_heading_error_rad']):.2f} deg, speed {s['final_speed_m_s']:.4f} m/s",
            f"tracking error  max {100 * s['max_tracking_error_m']:.2f} cm"
            + (f"; after acquisition (e_pos <= {100 * ACQUIRED_M:g} cm from t = {s['acquired_at_s']:.2f} s, every "
               f"mode) max {100 * bound:.2f} cm, RMS {100 * s['tracking_error_rms_m']:.2f} cm" if bound is not None
               else f"; never within {100 * ACQUIRED_M:g} cm of the reference"),
            f"actuators       steering rate {s['max_steering_rate_rad_s']:.2f} rad/s, wheel-angle step "
            f"{s['max_wheel_angle_step_rad']:.3f} rad, wheel speed {s['max_wheel_speed_m_s']:.2f} m/s, "
            f"torque {s['max_torque_nm']:.1f} N m",
            f"branicky        {'ok' if s['branicky_ok'] else 'VIOLATED'}"
            + "".join(f"\n                {v['mode']} {v['entry_time']:.2f}-{v['exit_time']:.2f} s: "
                      f"V {v['V_entry']:.4g} -> {v['V_exit']:.4g}" for v in s["branicky_violations"]),
            f"finite          {s['finite']}",
        ]
        if s["untaken_events"]:
            lines.append("untaken events  "
                         + ", ".join(f"{e['event']} at {e['time']:.2f} s" for e in s["untaken_events"]))
        return "\n".join(lines)

    # -- output ---------------------------------------------------------------------
    def to_csv(self, path) -> None:
        """Write the trace as CSV (one row per tick, columns :data:`COLUMNS`)."""
        columns = [self.trace[c] for c in COLUMNS]
        with open(path, "w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(COLUMNS)
            for row in zip(*columns):
                writer.writerow([value if name == "mode" else f"{float(value):.9g}"
                                 for name, value in zip(COLUMNS, row)])

    def to_json(self, *, trace: bool = False, indent: int | None = 2) -> str:
        """The summary as JSON; with ``trace=True`` also the trace columns."""
        out = self.summary()
        if trace:
            out["trace"] = {c: (list(self.trace[c]) if c == "mode" else [float(v) for v in self.trace[c]])
                            for c in COLUMNS}
        return json.dumps(out, indent=indent, allow_nan=False)


class TraceRecorder:
    """Collects one row per tick during a run and builds the :class:`SimulationResult`.

    Parameters
    ----------
    robot : hybrid.robot.model.Robot
        For rolling speeds and the no-slip residual, computed vectorized at the end.
    """

    def __init__(self, robot) -> None:
        self.robot = robot
        self._t: list[float] = []
        self._modes: list[str] = []
        # the rows' floats one after the other (10, 3, 13 and 2 a tick), made arrays once at the end
        self._states: list[float] = []
        self._refs: list[float] = []
        self._commands: list[float] = []
        self._eta: list[float] = []

    def record(self, t: float, state, reference, command, measured, lyapunov: float) -> None:
        """Store the tick: true state (an array or 10 floats), reference pose, command, measured driving
        rates and ``V_j`` of the true state."""
        self._t.append(float(t))
        self._modes.append(command.mode)
        self._states.extend(state.tolist() if isinstance(state, np.ndarray) else state)
        self._refs.extend(reference.values[0:3])
        torques = floats_of(command, "torques")
        commands = self._commands
        commands.extend(floats_of(command, "wheel_angles"))
        commands.extend(floats_of(command, "steering_rates"))
        commands.extend(_ZERO4 if torques is None else torques)
        commands.append(lyapunov)
        v = measured.variables
        self._eta.extend((v["eta12"], v["eta34"]))

    def trace(self) -> dict[str, np.ndarray]:
        """The trace columns (:data:`COLUMNS`)."""
        s = np.array(self._states, dtype=float).reshape(-1, 10)
        ref = np.array(self._refs, dtype=float).reshape(-1, 3)
        cmd = np.array(self._commands, dtype=float).reshape(-1, 13)
        eta = np.array(self._eta, dtype=float).reshape(-1, 2)
        beta, twist = s[:, 3:7], s[:, 7:10]
        xs, ys = np.asarray(self.robot.xs), np.asarray(self.robot.ys)
        ux = twist[:, 0:1] - twist[:, 2:3] * ys
        uy = twist[:, 1:2] + twist[:, 2:3] * xs
        cos_b, sin_b = np.cos(beta), np.sin(beta)
        rolling = cos_b * ux + sin_b * uy
        slip = np.max(np.abs(-sin_b * ux + cos_b * uy), axis=1)
        fit = self.robot.fit
        wx, wy = fit.rolling_velocities(cos_b.T, sin_b.T, twist.T)
        misfit = np.asarray(fit.residual(wx, wy, fit.twist(wx, wy)), dtype=float)
        e = ref - s[:, 0:3]
        e[:, 2] = np.remainder(e[:, 2] + math.pi, 2.0 * math.pi) - math.pi
        out = {"t": np.array(self._t), "mode": np.array(self._modes, dtype=object),
               "x": s[:, 0], "y": s[:, 1], "theta": s[:, 2],
               "vx": twist[:, 0], "vy": twist[:, 1], "omega": twist[:, 2],
               "x_ref": ref[:, 0], "y_ref": ref[:, 1], "theta_ref": ref[:, 2],
               "e_x": e[:, 0], "e_y": e[:, 1], "e_theta": e[:, 2], "e_pos": np.hypot(e[:, 0], e[:, 1]),
               "eta12": eta[:, 0], "eta34": eta[:, 1], "speed": np.hypot(twist[:, 0], twist[:, 1]),
               "V": cmd[:, 12], "slip": slip, "misfit": misfit}
        for i in range(4):
            out[f"beta{i + 1}"] = beta[:, i]
            out[f"beta_cmd{i + 1}"] = cmd[:, i]
            out[f"steering_rate{i + 1}"] = cmd[:, 4 + i]
            out[f"torque{i + 1}"] = cmd[:, 8 + i]
            out[f"wheel_speed{i + 1}"] = rolling[:, i]
        return out

    def result(self, *, spec, plan, plant: str, realism, switches, planner_events, final_pose,
               completed: bool) -> SimulationResult:
        """Freeze the run into a :class:`SimulationResult`."""
        from dataclasses import asdict

        from hybrid.settings import settings_of

        simulation = settings_of(spec).simulation
        trace = self.trace()
        for column in trace.values():
            column.setflags(write=False)
        modes = spec.automaton.modes
        limits = self.robot.limits
        return SimulationResult(
            spec_name=spec.name, trajectory_name=plan.name, plant=plant,
            realism=MappingProxyType(asdict(realism)), trace=MappingProxyType(trace),
            switches=tuple(switches), planner_events=tuple(planner_events),
            initial_mode=spec.automaton.initial, final_pose=np.asarray(final_pose, dtype=float),
            completed=bool(completed),
            limits=MappingProxyType({k: float(getattr(limits, k)) for k in
                                     ("steering_rate", "wheel_speed", "drive_torque", "wheel_angle_step")}),
            dwell=MappingProxyType({name: float(m.min_dwell) for name, m in modes.items()}),
            kinds=MappingProxyType({name: str(m.controller) for name, m in modes.items()}),
            goal_tolerance=MappingProxyType(dict(simulation.goal_tolerance)), supervisor_events=spec.automaton.events,
            branicky_tolerance=simulation.branicky_tolerance)


_ZERO4 = (0.0, 0.0, 0.0, 0.0)
