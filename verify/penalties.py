"""Transition penalties: how much a mode change can raise the Lyapunov bound.

Notation: mode ``i`` has error coordinates ``x_i`` (its design's state names)
and ``V_i = x_i^T P_i x_i``. At a switch ``i -> j`` at time ``t`` the new error is

    x_j = Pi x_i + delta,

where ``Pi`` copies the coordinates the two modes share and ``delta`` collects
(a) the *reference step*: the difference between the references the two
controllers track (:func:`hybrid.control.mode_reference.steps_reference`: ``q0``'s
start line, off the reference, against the trajectory the driving modes
track; none into ``q4`` at a stop, which follows the trajectory into its rest
pose), and (b) the coordinates of
``j`` that ``i`` does not control (``q3 -> q1`` adds the heading: ``q3`` holds
``theta``, so ``e_theta = theta_ref(t) - theta_held`` and ``de_theta =
theta_dot_ref(t)``; ``theta_held`` is known up to the heading error that the
bound of the last heading-controlling mode allowed when it was left).

The concrete check does not predict this jump: it runs the loop and reads
``V_j`` at the switch tick (:mod:`verify.concrete`). What stays here is the
static part a report shows per transition: the *transfer gain*

    c_ij = max_x V_j(Pi x) / V_i(x)  (a generalized eigenvalue),

whether the two controllers track different references, and which axes the
target controls that the source does not.

*Common-P construction.* The seed argues that the driving modes share their
error coordinates, so with one P for all of them the penalty is zero. That is
sound only where ``c_ij <= 1`` (``V_j`` never exceeds ``V_i`` on the shared
coordinates) and ``delta = 0`` -- which :func:`transition_penalties` checks
rather than assumes. In the default spec ``q1`` and ``q2`` have equal designs
(``c = 1``), and ``q3``'s P is the ``(x, y)`` block of ``q1``'s (the designs
decouple per axis), so ``c_13 = c_31 = 1``; what remains of ``q3 -> q1/q2`` is
the heading part of ``delta``, measured per switch on the run.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from verify.certificates import Certificate

__all__ = ["Tolerance", "TransitionPenalty", "settled_level", "shared_rows", "transfer_gain",
           "transition_penalties", "axis_of"]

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

    A target whose controller may reset its position error on entry (the start line, off the
    reference: :func:`hybrid.control.mode_reference.resets_position`) is taken to share only the rate
    coordinates (on the reference it tracks the trajectory, and the switch is measured on the run).
    """
    from hybrid.control.mode_reference import resets_position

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
        The switch may step the tracked reference (:func:`hybrid.control.mode_reference.steps_reference`).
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
            parts.append(f"new axes {', '.join(self.new_axes)} (measured per switch on the run)")
        if self.reference_step:
            parts.append("reference step (measured per switch on the run)")
        return "; ".join(parts) or "common P: zero penalty"


def transition_penalties(spec, certs: Mapping[str, Certificate],
                         steps_reference=None) -> tuple[TransitionPenalty, ...]:
    """The static penalty data of every transition of ``spec.automaton`` between certified modes.

    ``steps_reference(source_mode, target_mode) -> bool`` says whether a switch may step
    the tracked reference (default: :func:`hybrid.control.mode_reference.steps_reference`).
    """
    if steps_reference is None:
        from hybrid.control.mode_reference import steps_reference
    out = []
    modes = spec.automaton.modes
    for tr in spec.automaton.transitions:
        if tr.source not in certs or tr.target not in certs:
            continue                           # a mode without a certificate: no penalty to speak of
        gain = transfer_gain(spec, certs, tr.source, tr.target)
        new = tuple(a for a in modes[tr.target].design.axes if a not in modes[tr.source].design.axes)
        step = steps_reference(modes[tr.source], modes[tr.target])
        out.append(TransitionPenalty(tr.index, tr.source, tr.target, tr.event, gain, new,
                                     gain <= 1.0 + _COMMON_P_TOL and not new, step))
    return tuple(out)
