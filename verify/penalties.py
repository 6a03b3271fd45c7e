"""Transition penalties: how much a mode change can raise the Lyapunov bound.

Notation: mode ``i`` has error coordinates ``x_i`` (its design's state names)
and ``V_i = x_i^T P_i x_i``. At a switch ``i -> j`` at time ``t`` the new error is

    x_j = Pi x_i + delta,

where ``Pi`` copies the coordinates the two modes share and ``delta`` collects
(a) the *reference step*: the difference between the references the two
controllers track (``q4`` holds the waypoint at zero velocity from the stop
event on, the driving modes track the trajectory), and (b) the coordinates of
``j`` that ``i`` does not control (``q3 -> q1`` adds the heading: ``q3`` holds
``theta``, so ``e_theta = theta_ref(t) - theta_held`` and ``de_theta =
theta_dot_ref(t)``; ``theta_held`` is known up to the heading error that the
bound of the last heading-controlling mode allowed when it was left).

The P-norm triangle inequality gives a sound entry bound

    V_j(x_j) <= ( sqrt(c_ij V_i(x_i)) + sqrt(V_j(delta)) )^2,
    c_ij = max_x V_j(Pi x) / V_i(x)  (a generalized eigenvalue).

*Common-P construction.* The seed argues that the driving modes share their
error coordinates, so with one P for all of them the penalty is zero. That is
sound only where ``c_ij <= 1`` (``V_j`` never exceeds ``V_i`` on the shared
coordinates) and ``delta = 0`` -- which :func:`transition_penalties` checks
rather than assumes. In the default spec ``q1`` and ``q2`` have equal designs
(``c = 1``), and ``q3``'s P is the ``(x, y)`` block of ``q1``'s (the designs
decouple per axis), so ``c_13 = c_31 = 1``; what remains of ``q3 -> q1/q2`` is
the heading part of ``delta``, computed per switch.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from verify.certificates import Certificate

__all__ = ["Tolerance", "TransitionPenalty", "settled_level", "shared_rows", "transfer_gain",
           "transition_penalties", "step_value", "entry_bound", "axis_of", "axis_spread", "yaw_drift",
           "align_floor", "AXIS_INDEX"]

_COMMON_P_TOL = 1e-9


@dataclass(frozen=True)
class Tolerance:
    """What counts as a settled error: the box the settled level set must fit in.

    Parameters
    ----------
    position : float
        m, on ``e_x``, ``e_y``.
    speed : float
        m/s, on ``de_x``, ``de_y``.
    heading : float
        rad, on ``e_theta``.
    heading_rate : float
        rad/s, on ``de_theta``.
    """

    position: float = 0.05
    speed: float = 0.05
    heading: float = 0.05
    heading_rate: float = 0.05

    def of(self, state_name: str) -> float:
        """The tolerance of one error coordinate (``e_x``, ``de_theta``, ...)."""
        rate = state_name.startswith("de_")
        angular = axis_of(state_name) == "theta"
        if angular:
            return self.heading_rate if rate else self.heading
        return self.speed if rate else self.position


#: Index of an axis in a pose ``(x, y, theta)``.
AXIS_INDEX = {"x": 0, "y": 1, "theta": 2}


def axis_of(state_name: str) -> str:
    """``"de_theta" -> "theta"``."""
    return state_name.split("_", 1)[1]


def settled_level(certs: Mapping[str, Certificate], tolerance: Tolerance) -> float:
    """The common settled level ``L``: ``{V_j <= L}`` lies inside the tolerance box for every j.

    The largest level set of ``x^T P x`` inside the slab ``|x_k| <= w`` has level
    ``w^2 / (P^{-1})_kk``; the minimum over coordinates and modes is taken.
    """
    level = math.inf
    for cert in certs.values():
        inv = np.linalg.inv(cert.lyapunov)
        for k, name in enumerate(cert.state_names):
            level = min(level, tolerance.of(name) ** 2 / float(inv[k, k]))
    return level


def shared_rows(spec, source: str, target: str) -> list[tuple[int, int | None]]:
    """Per target coordinate: its index and the source coordinate it copies (None: not shared).

    A target whose controller resets its position error on entry (the start line,
    :func:`hybrid.mode_reference.resets_position`) shares only the rate coordinates.
    """
    from hybrid.mode_reference import resets_position

    modes = spec.automaton.modes
    src = modes[source].design.state_names
    tgt = modes[target].design.state_names
    resets = resets_position(modes[target])
    return [(k, src.index(name) if name in src and not (resets and name.startswith("e_")) else None)
            for k, name in enumerate(tgt)]


def transfer_gain(spec, certs: Mapping[str, Certificate], source: str, target: str) -> float:
    """``c = max_x V_target(Pi x) / V_source(x)`` over the source's error coordinates."""
    src, tgt = certs[source], certs[target]
    pi = np.zeros((len(tgt.state_names), len(src.state_names)))
    for k, j in shared_rows(spec, source, target):
        if j is not None:
            pi[k, j] = 1.0
    inv = np.linalg.inv(np.linalg.cholesky(src.lyapunov))
    m = inv @ pi.T @ tgt.lyapunov @ pi @ inv.T
    return float(np.max(np.linalg.eigvalsh(0.5 * (m + m.T))))


@dataclass(frozen=True)
class TransitionPenalty:
    """The static part of the penalty of one transition of the supervisor.

    Parameters
    ----------
    index : int
        Transition index in the spec.
    source, target : str
        Modes.
    event : str or None
        The planner event the transition waits for.
    gain : float
        ``c_ij`` of the shared coordinates.
    new_axes : tuple of str
        Axes the target controls and the source does not (bounded per switch).
    common_p : bool
        ``c_ij <= 1`` and no new axes: zero penalty unless the reference steps.
    reference_step : bool
        The two controllers track different references (stop, start).
    """

    index: int
    source: str
    target: str
    event: str | None
    gain: float
    new_axes: tuple[str, ...]
    common_p: bool
    reference_step: bool

    @property
    def reason(self) -> str:
        """One line on where the penalty comes from."""
        parts = []
        if self.gain > 1.0 + _COMMON_P_TOL:
            parts.append(f"V_{self.target} exceeds V_{self.source} on shared coordinates by x{self.gain:.3g}")
        if self.new_axes:
            parts.append(f"new axes {', '.join(self.new_axes)} bounded from the held state")
        if self.reference_step:
            parts.append("reference step (computed per switch from the trajectory)")
        return "; ".join(parts) or "common P: zero penalty"


def transition_penalties(spec, certs: Mapping[str, Certificate],
                         reference_kind=None) -> tuple[TransitionPenalty, ...]:
    """The static penalty data of every transition of ``spec.automaton``.

    ``reference_kind(mode) -> str`` names the reference a mode's controller tracks
    (default: :func:`hybrid.mode_reference.reference_kind`).
    """
    if reference_kind is None:
        from hybrid.mode_reference import reference_kind
    out = []
    modes = spec.automaton.modes
    for tr in spec.automaton.transitions:
        gain = transfer_gain(spec, certs, tr.source, tr.target)
        new = tuple(a for a in modes[tr.target].design.axes if a not in modes[tr.source].design.axes)
        step = reference_kind(modes[tr.source]) != reference_kind(modes[tr.target])
        out.append(TransitionPenalty(tr.index, tr.source, tr.target, tr.event, gain, new,
                                     gain <= 1.0 + _COMMON_P_TOL and not new, step))
    return tuple(out)


def step_value(target: Certificate, candidates: Sequence[np.ndarray]) -> float:
    """``max_k V_target(delta_k)``: the worst reference/new-axis step among candidates.

    The step is affine in the uncertain held values, ``V`` is convex, so the
    maximum over an interval box is attained at a vertex: pass the vertices.
    """
    return max((target.value(d) for d in candidates), default=0.0)


def entry_bound(gain: float, source_bound: float, step: float) -> float:
    """``(sqrt(c * bound) + sqrt(step))^2``: sound bound of ``V_j`` just after the switch."""
    return (math.sqrt(max(gain, 0.0) * max(source_bound, 0.0)) + math.sqrt(max(step, 0.0))) ** 2


def yaw_drift(spec, dt: float) -> float:
    """Seconds ``s`` such that a robot leaving the heading-controlling modes with yaw rate
    ``omega`` turns by at most ``s |omega|`` until a heading-controlling mode takes over.

    The modes without a heading axis decay the yaw rate, ``omega_dot = -k omega``
    (:func:`hybrid.mode_reference.yaw_gain`), under the zero-order hold of the control
    period ``dt``: per tick ``omega <- (1 - k dt) omega`` and the heading moves by
    ``dt omega (1 - k dt / 2)``, so over any chain of such modes the turn is at most
    ``|omega| dt |1 - k dt / 2| / (1 - |1 - k dt|)`` with the worst ``k`` (``|omega| / k``
    when ``k dt <= 1``); infinite when some ``k dt >= 2`` (the decay does not converge).
    A ``stop`` mode's brake-and-align phase decays the twist with ``k = 1 / align_time``
    (:class:`hybrid.mode_reference.RestSettings`); it counts too. 0 when every mode
    controls the heading.
    """
    from hybrid.mode_reference import RestSettings, yaw_gain

    worst = 0.0
    for mode in spec.automaton.modes.values():
        if mode.design is None or "theta" in mode.design.axes:
            continue
        gains = [yaw_gain(mode, spec)]
        if mode.controller == "stop":
            gains.append(1.0 / RestSettings.of(mode, spec).align_time)
        for k in gains:
            kd = k * dt
            if kd >= 2.0:
                return math.inf
            worst = max(worst, dt * abs(1.0 - 0.5 * kd) / (1.0 - abs(1.0 - kd)))
    return worst


def align_floor(spec, cert: Certificate, mode) -> float:
    """The largest ``V`` a ``stop`` mode can leave once it stops controlling the position.

    It aligns the wheels (:func:`hybrid.mode_reference.stop_aligns`) only within
    ``align_position_tol`` of its hold point and slower than ``align_speed``; then it
    brakes the twist with time constant ``align_time`` (under the hold the robot
    rolls at most ``align_speed align_time`` further), so its error stays in
    ``|e_xy| <= p = align_position_tol + align_speed align_time``, ``|de_xy| <= s =
    align_speed``. Over that set ``V = e'Ae + 2e'Bde + de'Cde <= lmax(A) p^2 +
    2 |B| p s + lmax(C) s^2`` (``P = [[A, B], [B', C]]``), the bound returned.
    0 for a mode of another kind.
    """
    from hybrid.mode_reference import RestSettings

    if mode.controller != "stop":
        return 0.0
    rest = RestSettings.of(mode, spec)
    p = rest.align_position_tol + rest.align_speed * rest.align_time
    s = rest.align_speed
    names = cert.state_names
    pos = [names.index(n) for n in ("e_x", "e_y")]
    rate = [names.index(n) for n in ("de_x", "de_y")]
    big_p = cert.lyapunov
    a, b, c = big_p[np.ix_(pos, pos)], big_p[np.ix_(pos, rate)], big_p[np.ix_(rate, rate)]
    bound = (float(np.linalg.eigvalsh(a)[-1]) * p * p + 2.0 * float(np.linalg.norm(b, 2)) * p * s
             + float(np.linalg.eigvalsh(c)[-1]) * s * s)
    return bound * (1.0 + 1e-9)


def axis_spread(cert: Certificate, bound: float, axis: str) -> tuple[float, float]:
    """``(|e_axis| max, |de_axis| max)`` on the level set ``{V <= bound}``."""
    inv = np.linalg.inv(cert.lyapunov)
    names = cert.state_names
    out = []
    for name in (f"e_{axis}", f"de_{axis}"):
        k = names.index(name) if name in names else None
        out.append(0.0 if k is None else math.sqrt(max(bound, 0.0) * float(inv[k, k])))
    return out[0], out[1]
