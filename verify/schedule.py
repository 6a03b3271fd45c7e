"""Predict the supervisor's mode sequence along a timed trajectory.

How: a *nominal* run of the supervisor's discrete logic over the control
grid (``1 / simulation.control_rate``), on the nominal closed loop:

* in each mode the error obeys ``x' = (A_j - B_j K_j) x`` exactly (that is
  what the feedback-linearizing and translation laws achieve on the nominal
  plant), so the error is propagated by ``e^{(A_j - B_j K_j) dt}`` and the
  robot's posture and velocity are the mode's reference minus the error
  (:mod:`hybrid.mode_reference`); axes a mode does not control are held
  (``q0``, ``q3``, ``q4`` keep ``theta`` with ``theta_dot = 0``);
* the wheel plane angles follow from the body twist through
  ``Robot.wheel_states`` (nearest representative to the present angles) in
  the tracking modes, are parallel along the motion in the translation modes,
  and at rest turn toward the next motion;
* the guard valuation (``beta1..4``, ``eta12``, ``eta34``, ``speed``,
  ``heading_error``, ``beta_spread``) is evaluated each tick and the spec's
  transitions are tried as the runtime does: after ``min_dwell``, in priority
  order, with the planner events of the plan pending until consumed or
  replaced by the next one, at most one switch per tick.

What it does not model (assumptions of a SAFE verdict): steering-rate limits
(wheels reach their angles within a tick), actuator saturation, slip, noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Switch", "Schedule", "predict_schedule"]

_AXIS = {"x": 0, "y": 1, "theta": 2}
_TINY = 1e-9
_APPROACH = 0.1


def _wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _wrap_half_pi(a: float) -> float:
    w = math.fmod(a + 0.5 * math.pi, math.pi)
    if w <= 0.0:
        w += math.pi
    return w - 0.5 * math.pi


def _expm(m: np.ndarray) -> np.ndarray:
    """``e^M`` by scaling and squaring of a 20-term Taylor series (numpy only)."""
    norm = float(np.linalg.norm(m, 1))
    squarings = max(0, int(math.ceil(math.log2(norm / 0.25)))) if norm > 0.25 else 0
    a = m / 2.0 ** squarings
    out, term = np.eye(m.shape[0]), np.eye(m.shape[0])
    for k in range(1, 21):
        term = term @ a / k
        out = out + term
    for _ in range(squarings):
        out = out @ out
    return out


def _spread(beta) -> float:
    return max((abs(_wrap_half_pi(float(a) - float(b))) for i, a in enumerate(beta)
                for b in beta[i + 1:]), default=0.0)


@dataclass(frozen=True)
class Switch:
    """One predicted mode change.

    Parameters
    ----------
    time : float
        Tick of the switch (s).
    source, target : str
        Modes.
    transition : int
        Index of the spec transition taken.
    event : str or None
        The planner event it consumed.
    source_ref, target_ref : tuple of ndarray
        ``(pose, velocity)`` tracked by the source and the target controller at ``time``.
    error_before, error_after : ndarray
        The nominal run's error state in the source's and in the target's coordinates.
    """

    time: float
    source: str
    target: str
    transition: int
    event: str | None
    source_ref: tuple[np.ndarray, np.ndarray]
    target_ref: tuple[np.ndarray, np.ndarray]
    error_before: np.ndarray
    error_after: np.ndarray


@dataclass(frozen=True)
class Schedule:
    """The predicted mode sequence of a timed trajectory.

    Parameters
    ----------
    initial : str
        The initial mode.
    switches : tuple of Switch
        In time order.
    events : tuple of (float, str)
        The plan's planner events.
    duration : float
        Time covered by the prediction (s).
    dt : float
        The control period used.
    """

    initial: str
    switches: tuple[Switch, ...]
    events: tuple[tuple[float, str], ...]
    duration: float
    dt: float

    def sequence(self) -> tuple[str, ...]:
        """The modes visited, in order."""
        return (self.initial,) + tuple(s.target for s in self.switches)


class _Valuation(dict):
    """The supervisor's variables of the nominal state, computed when a guard reads them."""

    def __init__(self, run: _Runner, t: float) -> None:
        super().__init__()
        self.run, self.t = run, t

    def _twist(self) -> np.ndarray:
        theta, vel = float(self.run.pose[2]), self.run.vel
        c, s = math.cos(theta), math.sin(theta)
        return np.array([c * vel[0] + s * vel[1], -s * vel[0] + c * vel[1], vel[2]])

    def __missing__(self, name: str) -> float:
        run, b = self.run, self.run.beta
        if name.startswith("beta") and name[4:].isdigit():
            value = _wrap_half_pi(b[int(name[4:]) - 1])
        elif name in ("eta12", "eta34"):
            value = run.robot.eta(b, self._twist(), pair=(int(name[3]), int(name[4])))
        elif name == "speed":
            value = math.hypot(run.vel[0], run.vel[1])
        elif name == "heading_error":
            value = _wrap_pi(float(run.ref.pose(self.t)[2]) - float(run.pose[2]))
        elif name == "beta_spread":
            value = _spread(b)
        else:
            raise KeyError(name)
        self[name] = value
        return value


class _Runner:
    """The nominal run; state at the present tick."""

    def __init__(self, spec, plan, dt: float, closed_loops) -> None:
        from hybrid.mode_reference import reference_kind
        from hybrid.robot import Robot

        self.spec, self.dt = spec, dt
        self.automaton = spec.automaton
        self.robot = Robot.from_spec(spec)
        self.kinds = {name: reference_kind(mode) for name, mode in self.automaton.modes.items()}
        self.ref = plan.reference()
        self.events = tuple(sorted(self.ref.events))
        self.starts = [t for t, e in self.events if e == "start"]
        self.phi = {}
        self.axes = {}
        for name, mode in self.automaton.modes.items():
            acl = mode.design.closed_loop if closed_loops is None else closed_loops[name]
            self.phi[name] = _expm(np.asarray(acl, dtype=float) * dt)
            self.axes[name] = [_AXIS[a] for a in mode.design.axes]
        x0, y0, h0 = plan.start_pose
        self.pose = np.array([x0, y0, h0], dtype=float)
        self.vel = np.zeros(3)
        self.beta = np.zeros(4)
        self.mode = self.automaton.initial
        self.entered = 0.0
        self.memory = self._enter(self.mode, 0.0, initial=True)
        self.outgoing = {m: self.automaton.outgoing(m) for m in self.automaton.modes}
        self.known: tuple[float, np.ndarray] | None = None     # (t, error at t) after an advance

    def _next_start(self, t: float):
        return next((s for s in self.starts if s > t + _TINY), None)

    def _motion_direction(self, t: float) -> np.ndarray | None:
        """Direction of the next motion: toward the next start pose if far, else along it."""
        t_start = next((s for s in self.starts if s >= t - 2.0 * self.dt), None)
        if t_start is None:
            return None
        p0 = self.ref.pose(t_start)
        d = p0[:2] - self.pose[:2]
        if math.hypot(*d) > _APPROACH:
            return d / math.hypot(*d)
        later = [s for s, _ in self.events if s > t_start + _TINY]
        horizon = min([1.0] + [s - t_start for s in later[:1]])
        d = self.ref.pose(min(t_start + horizon, self.ref.duration))[:2] - p0[:2]
        norm = math.hypot(*d)
        return d / norm if norm > _TINY else None

    def _enter(self, name: str, t: float, *, initial: bool = False):
        """The :class:`hybrid.mode_reference.ModeReference` mode ``name`` tracks from ``t``."""
        from hybrid.mode_reference import ModeReference, start_line, start_speed

        kind = self.kinds[name]
        if kind == "hold":
            return ModeReference.hold(self.pose if initial else self.ref.next_stop(t))
        if kind == "start":
            toward = self._motion_direction(t)
            if toward is None:
                toward = self.ref.velocity(t)[:2]
            return start_line(self.pose, self.beta, toward, t,
                              start_speed(self.robot, self.spec, self.automaton.modes[name]))
        return ModeReference("trajectory")

    def valuation(self, t: float) -> _Valuation:
        """The guard valuation of the nominal run at ``t`` (each variable computed on first read)."""
        return _Valuation(self, t)

    def error(self, t: float) -> np.ndarray:
        """The present mode's error state ``[e; e_dot]`` of the nominal run at ``t``."""
        axes = self.axes[self.mode]
        rp, rv = self.memory.at(t, self.ref)
        x = np.concatenate([rp[axes] - self.pose[axes], rv[axes] - self.vel[axes]])
        if 2 in axes:
            x[axes.index(2)] = _wrap_pi(x[axes.index(2)])
        return x

    def snapshot(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.pose.copy(), self.vel.copy(), self.beta.copy()

    def restore(self, state) -> None:
        self.pose, self.vel, self.beta = (a.copy() for a in state)
        self.known = None

    def advance(self, t: float, ticks: int = 1) -> None:
        """Propagate the nominal closed loop of the present mode from ``t`` by ``ticks`` ticks."""
        axes = self.axes[self.mode]
        key = (self.mode, ticks)
        if key not in self.phi:
            self.phi[key] = np.linalg.matrix_power(self.phi[self.mode], ticks)
        known = self.known
        reuse = known is not None and abs(known[0] - t) < 1e-9
        x = self.phi[key] @ (known[1] if reuse else self.error(t))
        t = t + (ticks - 1) * self.dt
        rp, rv = self.memory.at(t + self.dt, self.ref)
        m = len(axes)
        self.pose[axes] = rp[axes] - x[:m]
        self.vel[axes] = rv[axes] - x[m:]
        self.known = (t + self.dt, x)
        if 2 not in axes:
            self.vel[2] = 0.0
        self._wheels(t + self.dt)

    def _wheels(self, t: float) -> None:
        theta = float(self.pose[2])
        c, s = math.cos(theta), math.sin(theta)
        vx, vy = c * self.vel[0] + s * self.vel[1], -s * self.vel[0] + c * self.vel[1]
        moving = math.hypot(vx, vy) > 1e-6 or abs(self.vel[2]) > 1e-6
        tracking = self.automaton.modes[self.mode].controller == "feedback_linearization"
        if moving and tracking:
            angles, _ = self.robot.wheel_states(vx, vy, float(self.vel[2]), self.beta)
            self.beta = np.asarray(angles, dtype=float)
        elif moving:
            psi = math.atan2(vy, vx)
            self.beta = np.array([b + _wrap_half_pi(psi - b) for b in self.beta])
        elif self.kinds[self.mode] == "hold":
            toward = self._motion_direction(t)
            if toward is not None:
                psi = math.atan2(float(toward[1]), float(toward[0])) - theta
                self.beta = np.array([b + _wrap_half_pi(psi - b) for b in self.beta])

    def switch(self, t: float, pending: frozenset[str]):
        mode = self.automaton.modes[self.mode]
        if t - self.entered < mode.min_dwell - 1e-9:
            return None
        valuation = None
        for tr in self.outgoing[self.mode]:
            if tr.event is not None and tr.event not in pending:
                continue
            if tr.guard is not None:
                valuation = self.valuation(t) if valuation is None else valuation
                if not tr.guard(valuation):
                    continue
            return tr
        return None


def predict_schedule(spec, plan, *, dt: float | None = None, settle: float = 5.0,
                     closed_loops=None, stride: int = 1) -> Schedule:
    """Predict the supervisor's switches along a timed plan.

    Parameters
    ----------
    spec : automata.model.Spec
    plan : hybrid.trajectory.TrajectoryPlan
        A timed plan (interval durations take their ``lo``).
    dt : float, optional
        Tick (s); default ``1 / simulation.control_rate`` (50 Hz).
    settle : float
        Seconds predicted after the reference's end.
    closed_loops : mapping of str to ndarray, optional
        ``A - B K`` per mode (the certificates'); default: from the modes' designs.
    stride : int
        1 (default): the guards are tried every tick, as the runtime does. ``n > 1``: tried
        every ``n`` ticks and at every event and dwell-expiry tick; when a switch is found,
        the last stride is redone tick by tick, so its tick is exact -- but a guard window
        shorter than ``n`` ticks between two tries is missed (a faster, approximate
        prediction for a planner's inner loop).

    Returns
    -------
    Schedule
    """
    if dt is None:
        dt = 1.0 / float(spec.simulation.get("control_rate", 50.0))
    run = _Runner(spec, plan, dt, closed_loops)
    end = run.ref.duration + settle
    events, k_event = run.events, 0
    event_ticks = [int(math.ceil((te - _TINY) / dt)) for te, _ in events]
    last = int(math.ceil(end / dt))
    pending: frozenset[str] = frozenset()
    switches = []
    k, exact_until, checked = 0, 0, None
    while k <= last:
        t = k * dt
        raised = []
        while k_event < len(events) and events[k_event][0] <= t + _TINY:
            raised.append(events[k_event][1])
            k_event += 1
        if raised:
            pending = frozenset(raised)
        tr = None if checked == (k, pending) else run.switch(t, pending)
        if tr is not None:
            source_ref, before = run.memory.at(t, run.ref), run.error(t)
            run.memory, run.known = run._enter(tr.target, t), None
            run.mode, run.entered = tr.target, t
            switches.append(Switch(t, tr.source, tr.target, tr.index, tr.event, source_ref,
                                   run.memory.at(t, run.ref), before, run.error(t)))
            if tr.event is not None:
                pending = pending - {tr.event}
        ticks = 1 if k < exact_until else _coarse(run, k, stride, last, event_ticks[k_event:], dt)
        if ticks > 1:
            saved = run.snapshot()
            run.advance(t, ticks)
            if run.switch((k + ticks) * dt, pending) is not None:
                run.restore(saved)
                exact_until, ticks = k + ticks, 1
                run.advance(t)
            else:
                checked = (k + ticks, pending)
        else:
            run.advance(t)
        k += ticks
    return Schedule(spec.automaton.initial, tuple(switches), events, end, dt)


def _coarse(run: _Runner, k: int, stride: int, last: int, event_ticks: list[int], dt: float) -> int:
    """How many ticks to take at once from tick ``k``: up to ``stride``, never past an event,
    the dwell expiry of the present mode, or the end."""
    ticks = min(stride, last + 1 - k)
    if event_ticks:
        ticks = min(ticks, max(1, event_ticks[0] - k))
    dwell = run.automaton.modes[run.mode].min_dwell
    expiry = int(math.ceil((run.entered + dwell - 1e-9) / dt))
    if expiry > k:
        ticks = min(ticks, expiry - k)
    return max(1, ticks)
