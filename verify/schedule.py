"""Predict the supervisor's mode sequence along a timed trajectory.

How: a *nominal* run of the supervisor's discrete logic over the control
grid (``1 / simulation.control_rate``), on the nominal closed loop:

* in each mode the error obeys ``x' = (A_j - B_j K_j) x`` exactly (that is
  what the feedback-linearizing and translation laws achieve on the nominal
  plant), so the error is propagated by ``e^{(A_j - B_j K_j) dt}`` and the
  robot's posture and velocity are the mode's reference minus the error
  (:mod:`hybrid.mode_reference`); in the modes without heading axis (``q0``,
  ``q3``, ``q4``) the yaw rate decays as their controllers make it,
  ``omega_dot = -k omega`` under the hold (:func:`hybrid.mode_reference.yaw_gain`;
  the concrete check bounds the drift soundly, :func:`verify.penalties.yaw_drift`);
* each wheel plane angle follows the wheel's velocity (``Robot.wheel_states``,
  nearest representative to the present angle: parallel along the motion in
  the translation modes once the yaw rate has decayed); at t = 0 they are aligned toward the first motion
  (:func:`hybrid.mode_reference.initial_wheels`, as the simulator starts); a
  ``stop`` mode, from the tick where
  :func:`hybrid.mode_reference.stop_aligns` holds, brakes and turns them by
  :func:`hybrid.mode_reference.align_command`, one hold per tick, as
  :class:`hybrid.rest.StopController` does;
* the guard valuation (``beta1..4``, ``eta12``, ``eta34``, ``speed``,
  ``heading_error``, ``beta_spread``) is evaluated each tick and the spec's
  transitions are tried as the runtime does: after ``min_dwell``, in priority
  order, with the planner events of the plan pending until consumed or
  replaced by the next one, at most one switch per tick.

Tick-exact but computed by *stretches*: from the present tick to the next
planner event, the states of all ticks are computed at once
(:mod:`verify.nominal`) and every enabled guard is evaluated on all of them;
the stretch ends at the first tick after the dwell where one holds, and there
the spec's compiled guards decide the switch.

What it does not model (assumptions of a SAFE verdict): steering-rate limits
(wheels reach their angles within a tick), actuator saturation, slip, noise.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from verify.nominal import follow, guard_array, powers
from verify.penalties import AXIS_INDEX
from verify.result import Schedule, Switch

__all__ = ["Switch", "Schedule", "predict_schedule"]

_TINY = 1e-9
_STRETCH = 2048      # ticks computed at once at most (bounds the memory of the powers of Phi)
_SETTLE = 5.0        # seconds predicted after the reference's end


class _Valuation(dict):
    """The supervisor's variables of the nominal state at one tick, computed when a guard reads them."""

    def __init__(self, run: _Runner, k: int) -> None:
        super().__init__()
        self.run, self.k = run, k

    def __missing__(self, name: str) -> float:
        run = self.run
        value = float(run.values((name,), run.pose[None], run.vel[None], run.beta[None],
                                 np.array([self.k]))[name][0])
        self[name] = value
        return value


def _body(pose: np.ndarray, vel: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body twist ``(vx, vy, omega)`` of rows of field-frame poses and velocities."""
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    return c * vel[:, 0] + s * vel[:, 1], -s * vel[:, 0] + c * vel[:, 1], vel[:, 2]


class _Runner:
    """The nominal run: the state at the present tick and the stretches between ticks."""

    def __init__(self, spec, plan, reference, dt: float, closed_loops, last: int) -> None:
        from hybrid.mode_reference import RestSettings, initial_wheels, reference_kind, yaw_gain
        from hybrid.robot import Robot

        self.spec, self.dt = spec, dt
        self.automaton = spec.automaton
        self.robot = Robot.from_spec(spec)
        self.kinds = {name: reference_kind(mode) for name, mode in self.automaton.modes.items()}
        self.ref = reference
        self.grid = self.ref.states(np.arange(last + 2) * dt)
        self.events = tuple(sorted(self.ref.events))
        self.starts = [t for t, e in self.events if e == "start"]
        # a start stays "the next start" until the planner's following event (hybrid.measurement.ReferenceSampler)
        self.until = [min([te for te, _ in self.events if te > ts + _TINY] + [reference.duration])
                      for ts in self.starts]
        self.loops, self.powers, self.axes = {}, {}, {}
        for name, mode in self.automaton.modes.items():
            acl = mode.design.closed_loop if closed_loops is None else closed_loops[name]
            self.loops[name] = np.asarray(acl, dtype=float)
            self.powers[name] = powers(self.loops[name], dt)
            self.axes[name] = [AXIS_INDEX[a] for a in mode.design.axes]
        self.approach: dict[float, tuple[np.ndarray, np.ndarray | None]] = {}
        self.rest = {name: RestSettings.of(mode, spec) for name, mode in self.automaton.modes.items()
                     if self.kinds[name] != "trajectory"}
        self.yaw = {name: yaw_gain(mode, spec) for name, mode in self.automaton.modes.items()
                    if "theta" not in mode.design.axes}
        x0, y0, h0 = plan.start_pose
        self.pose = np.array([x0, y0, h0], dtype=float)
        self.vel = np.zeros(3)
        self.mode = self.automaton.initial
        first = self._next_start(0)
        tol = RestSettings.of(self.automaton.modes[self.mode], spec).approach_tol     # as the simulator
        self.beta = initial_wheels(self.pose, first, tol, len(self.robot.xs))
        self.entered = 0.0
        self.memory = self._enter(self.mode, 0.0, initial=True)
        self.outgoing = {m: self.automaton.outgoing(m) for m in self.automaton.modes}
        self.x: np.ndarray | None = None            # the present mode's error at the present tick

    def _start(self, t_start: float) -> tuple[np.ndarray, np.ndarray | None]:
        """Start pose of the motion starting at ``t_start``, and its unit direction (None: none)."""
        if t_start not in self.approach:
            p0 = self.ref.pose(t_start)[:2]
            later = [s for s, _ in self.events if s > t_start + _TINY]
            horizon = min([1.0] + [s - t_start for s in later[:1]])
            d = self.ref.pose(min(t_start + horizon, self.ref.duration))[:2] - p0
            norm = math.hypot(*d)
            self.approach[t_start] = (p0, d / norm if norm > _TINY else None)
        return self.approach[t_start]

    def _next_start(self, i: int) -> SimpleNamespace:
        """The ``i``-th planned start as the rest controllers read it (``start_pose`` None: none)."""
        if i >= len(self.starts):
            return SimpleNamespace(start_pose=None, start_direction=None)
        p0, along = self._start(self.starts[i])
        return SimpleNamespace(start_pose=p0, start_direction=along)

    def _toward(self, position: np.ndarray, times: np.ndarray, mode: str) -> np.ndarray:
        """Per row the field direction of the next motion as the rest mode ``mode`` reads it
        (:func:`hybrid.mode_reference.next_motion_direction` with its ``approach_tol``); NaN rows
        where there is none."""
        from hybrid.mode_reference import next_motion_direction

        out = np.full((len(times), 2), np.nan)
        which = np.searchsorted(self.until, times + _TINY, side="right")
        tol = self.rest[mode].approach_tol
        for i in np.unique(which):
            if i < len(self.starts):
                out[which == i] = next_motion_direction(position[which == i], self._next_start(i), tol)
        return out

    def _enter(self, name: str, t: float, *, initial: bool = False):
        """The :class:`hybrid.mode_reference.ModeReference` mode ``name`` tracks from ``t``."""
        from hybrid.mode_reference import ModeReference, start_line, start_speed

        kind = self.kinds[name]
        if kind == "hold":
            return ModeReference.hold(self.pose if initial else self.ref.next_stop(t))
        if kind == "start":
            toward = self._toward(self.pose[None, :2], np.array([t]), name)[0]
            if np.isnan(toward[0]):
                toward = self.ref.velocity(t)[:2]
            return start_line(self.pose, self.beta, toward, t,
                              start_speed(self.robot, self.spec, self.automaton.modes[name]))
        return ModeReference("trajectory")

    def error(self, t: float) -> np.ndarray:
        """The present mode's error state ``[e; e_dot]`` of the nominal run at ``t``."""
        from hybrid.mode_reference import wrap_pi

        axes = self.axes[self.mode]
        rp, rv = self.memory.at(t, self.ref)
        x = np.concatenate([rp[axes] - self.pose[axes], rv[axes] - self.vel[axes]])
        if 2 in axes:
            x[axes.index(2)] = wrap_pi(x[axes.index(2)])
        return x

    def values(self, names, pose, vel, beta, ticks) -> dict[str, np.ndarray]:
        """The supervisor's variables ``names`` on rows of states at the given ticks."""
        from hybrid.mode_reference import beta_spread, wrap_half_pi, wrap_pi

        out = {}
        for name in names:
            if name.startswith("beta") and name[4:].isdigit():
                out[name] = wrap_half_pi(beta[:, int(name[4:]) - 1])
            elif name in ("eta12", "eta34"):
                i, j = int(name[3]), int(name[4])
                sig = np.asarray(self.robot.sigma(beta[:, i - 1], beta[:, j - 1], pair=(i, j)))
                sq = np.sum(sig * sig, axis=0)
                dot = sum(w * s for w, s in zip(_body(pose, vel), sig))
                out[name] = np.where(sq < 1e-12, 0.0, dot / np.where(sq < 1e-12, 1.0, sq))
            elif name == "speed":
                out[name] = np.hypot(vel[:, 0], vel[:, 1])
            elif name == "heading_error":
                out[name] = wrap_pi(self.grid[0][ticks, 2] - pose[:, 2])
            elif name == "beta_spread":
                out[name] = beta_spread(beta)
            else:
                raise KeyError(name)
        return out

    def _tracked(self, ticks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(pose, velocity)`` rows the present mode tracks at the given ticks."""
        pose, vel = self.grid[0][ticks].copy(), self.grid[1][ticks].copy()
        memory = self.memory
        if memory.kind == "trajectory":
            return pose, vel
        direction, speed = np.asarray(memory.direction), memory.speed if memory.kind == "start" else 0.0
        s = speed * (ticks * self.dt - memory.time)
        pose[:, :2] = np.asarray(memory.point)[None, :] + (direction[None, :] * s[:, None] if speed else 0.0)
        vel[:] = 0.0
        vel[:, :2] = direction * speed
        return pose, vel

    def _propagate(self, n: int) -> np.ndarray:
        """``Phi^1 .. Phi^n`` of the present mode, shape (n, dim, dim)."""
        table = self.powers[self.mode]
        if len(table) < n:
            table = self.powers[self.mode] = powers(self.loops[self.mode], self.dt, n)
        return table[:n]

    def _wheels(self, pose: np.ndarray, vel: np.ndarray) -> np.ndarray:
        """Wheel plane angles at rows of states (from the present ones, by the 180-degree rule)."""
        from hybrid.kinematics import SPEED_EPS, wheel_velocities

        twist = _body(pose, vel)
        vx, vy, om = twist
        moving = (np.hypot(vx, vy) > 1e-6) | (np.abs(om) > 1e-6)
        ux, uy = (np.column_stack(u) for u in wheel_velocities(twist, self.robot.xs, self.robot.ys))
        return follow(self.beta, np.arctan2(uy, ux), moving[:, None] & (np.hypot(ux, uy) > SPEED_EPS))

    def _stop(self, pose, vel, xs, rp, rv, ticks) -> np.ndarray:
        """A ``stop`` mode's stretch, as :class:`hybrid.rest.StopController` runs it: the linear
        law until :func:`~hybrid.mode_reference.stop_aligns` holds at some tick, from then on the
        twist braked and the wheels turned by :func:`~hybrid.mode_reference.align_command` (one
        hold per tick). Rewrites the rows of ``pose``, ``vel``, ``xs`` after that tick; returns
        the wheel angles."""
        from hybrid.mode_reference import align_command, stop_aligns

        rest, dt, n = self.rest[self.mode], self.dt, len(ticks)
        axes, m = self.axes[self.mode], len(self.axes[self.mode])
        beta = self._wheels(pose, vel)
        at = np.vstack([self.pose[None], pose[:-1]]), np.vstack([self.vel[None], vel[:-1]])
        toward = self._toward(at[0][:, :2], (ticks - 1) * dt, self.mode)
        speed = np.hypot(at[1][:, 0], at[1][:, 1]).tolist()
        e = np.vstack([self.x[None], xs[:-1]])
        gap = np.hypot(e[:, 0], e[:, 1]).tolist()
        a = next((i for i in range(n) if stop_aligns(speed[i], None if np.isnan(toward[i, 0]) else toward[i],
                                                     rest, position_error=gap[i])), None)
        if a is None:
            return beta
        p_a, v_a = at[0][a].copy(), at[1][a].copy()
        r = 1.0 - dt / rest.align_time                  # the braked twist under the hold: linear in time
        rj = r ** np.arange(1, n - a + 1)
        vel[a:] = v_a[None, :] * rj[:, None]
        pose[a:] = p_a[None, :] + (dt * 0.5 * (1.0 + r) * (1.0 - rj) / (1.0 - r))[:, None] * v_a[None, :]
        xs[a:, :m] = rp[a:][:, axes] - pose[a:][:, axes]
        xs[a:, m:] = rv[a:][:, axes] - vel[a:][:, axes]
        states = np.vstack([p_a[None], pose[a:-1]])     # the states the supervisor reads, ticks k+a .. end-1
        toward = self._toward(states[:, :2], (ticks[a:] - 1) * dt, self.mode)
        b = self.beta.copy() if a == 0 else beta[a - 1].copy()
        top = self.robot.limits.steering_rate
        for i in range(n - a):
            if np.isnan(toward[i, 0]):
                beta[a + i:] = b
                break
            _, rates = align_command(states[i], b, np.zeros(3), toward[i], rest)
            b = b + dt * np.clip(rates, -top, top)
            beta[a + i] = b
            if i and float(np.max(np.abs(rates))) < 1e-12 and float(np.max(np.abs(states[i] - states[i - 1]))) < 1e-12:
                beta[a + i:] = b
                break
        return beta

    def _fires(self, names_trs, pose, vel, beta, ticks) -> np.ndarray:
        """Rows where some enabled transition of the present mode may fire."""
        mode = self.automaton.modes[self.mode]
        fire = ticks * self.dt - self.entered >= mode.min_dwell - 1e-9
        if not fire.any():
            return fire
        names, trs = names_trs
        values = self.values(names, pose, vel, beta, ticks)
        hit = np.zeros(len(ticks), dtype=bool)
        for tr in trs:
            if tr.guard is None:
                return fire
            if tr.guard.tree is not None:
                hit |= guard_array(tr.guard.tree, values, len(ticks))
            else:                               # an opaque guard: its closure, row by row
                hit |= [tr.guard({k: float(v[i]) for k, v in values.items()}) for i in range(len(ticks))]
        return fire & hit

    def stretch(self, k: int, end: int, pending: frozenset[str]) -> int:
        """Advance the present mode from tick ``k`` to the first tick in ``(k, end)`` where a
        transition may fire, else to ``end``; returns that tick."""
        axes, m = self.axes[self.mode], len(self.axes[self.mode])
        if self.x is None:
            self.x = self.error(k * self.dt)
        n = end - k
        xs = self._propagate(n) @ self.x
        ticks = np.arange(k + 1, end + 1)
        rp, rv = self._tracked(ticks)
        pose, vel = np.tile(self.pose, (n, 1)), np.tile(self.vel, (n, 1))
        pose[:, axes] = rp[:, axes] - xs[:, :m]
        vel[:, axes] = rv[:, axes] - xs[:, m:]
        if 2 not in axes:                       # the heading-free modes decay the yaw rate under the hold
            r = 1.0 - self.yaw[self.mode] * self.dt
            rj = r ** np.arange(1, n + 1)
            omega = float(self.vel[2])
            vel[:, 2] = omega * rj
            pose[:, 2] = self.pose[2] + self.dt * omega * 0.5 * (1.0 + r) * np.cumsum(np.concatenate([[1.0], rj[:-1]]))
        if self.automaton.modes[self.mode].controller == "stop":
            beta = self._stop(pose, vel, xs, rp, rv, ticks)
        else:
            beta = self._wheels(pose, vel)
        trs = [tr for tr in self.outgoing[self.mode] if tr.event is None or tr.event in pending]
        names = sorted(set().union(*(tr.guard.variables for tr in trs if tr.guard is not None)))
        row = n - 1
        if trs and n > 1:
            hits = np.flatnonzero(self._fires((names, trs), pose[:-1], vel[:-1], beta[:-1], ticks[:-1]))
            row = int(hits[0]) if len(hits) else row
        self.pose, self.vel, self.beta, self.x = pose[row], vel[row], beta[row], xs[row]
        return k + 1 + row

    def switch(self, k: int, pending: frozenset[str]):
        """The transition the supervisor takes at tick ``k`` (None: it stays)."""
        mode = self.automaton.modes[self.mode]
        if k * self.dt - self.entered < mode.min_dwell - 1e-9:
            return None
        valuation = None
        for tr in self.outgoing[self.mode]:
            if tr.event is not None and tr.event not in pending:
                continue
            if tr.guard is not None:
                valuation = _Valuation(self, k) if valuation is None else valuation
                if not tr.guard(valuation):
                    continue
            return tr
        return None


def _tick_of(t: float, dt: float) -> int:
    """The first tick ``k`` with ``k dt >= t - 1e-9`` (where an event at ``t`` is raised)."""
    k = max(0, int(math.ceil((t - _TINY) / dt)) - 1)
    while k * dt + _TINY < t:
        k += 1
    return k


def predict_schedule(spec, plan, *, closed_loops=None) -> Schedule:
    """Predict the supervisor's switches along a timed plan.

    Parameters
    ----------
    spec : automata.model.Spec
    plan : hybrid.trajectory.TrajectoryPlan
        A timed plan (interval durations take their ``lo``).
    closed_loops : mapping of str to ndarray, optional
        ``A - B K`` per mode (the certificates'); default: from the modes' designs.

    Returns
    -------
    Schedule
        Over the control grid ``dt = 1 / simulation.control_rate`` (default 50 Hz), until 5 s
        after the reference's end.
    """
    from verify.concrete import control_period

    dt = control_period(spec)
    reference = plan.reference()
    end = reference.duration + _SETTLE
    last = int(math.ceil(end / dt))
    run = _Runner(spec, plan, reference, dt, closed_loops, last)
    events = run.events
    event_ticks = [_tick_of(te, dt) for te, _ in events]
    pending: frozenset[str] = frozenset()
    switches, k, k_event = [], 0, 0
    while True:
        t = k * dt
        raised = []
        while k_event < len(events) and event_ticks[k_event] <= k:
            if events[k_event][1] in spec.automaton.events:  # as the supervisor: others are ignored
                raised.append(events[k_event][1])
            k_event += 1
        if raised:
            pending = frozenset(raised)
        tr = run.switch(k, pending)
        if tr is not None:
            source_ref, before = run.memory.at(t, run.ref), run.error(t)
            run.memory, run.x = run._enter(tr.target, t), None
            run.mode, run.entered = tr.target, t
            switches.append(Switch(t, tr.source, tr.target, tr.index, tr.event, source_ref,
                                   run.memory.at(t, run.ref), before, run.error(t)))
            if tr.event is not None:
                pending = pending - {tr.event}
        if k >= last:
            break
        stop = event_ticks[k_event] if k_event < len(events) else last
        k = run.stretch(k, min(stop, last, k + _STRETCH), pending)
    return Schedule(spec.automaton.initial, tuple(switches), events, end, dt)
