"""The exact check of a timed trajectory against the three-state abstraction.

Walk the predicted switches (:mod:`verify.schedule`) in time order, carrying a
sound bound ``Lambda >= V_mode``:

1. just before a switch at ``t`` the bound is the abstraction's value
   (:meth:`ModeAbstraction.bound`: the chord while active, ``L`` once stabilized);
2. a switch with a planner event (``start``, ``stop``: a reference change) taken
   while the bound has not settled is a violation -- a :class:`Counterexample`
   that says how much more dwell was needed;
3. the target's entry bound is ``(sqrt(c Lambda) + sqrt(V_target(delta)))^2``
   (:mod:`verify.penalties`); if it exceeds ``L`` a new activation begins with
   ``dV = bound - L``, otherwise the target is entered stabilized.

Uncontrolled axes: when a heading-controlling mode is left, the held heading is
known up to the spread of its bound on ``e_theta`` plus the turn of the yaw rate
left at exit (at most ``|theta_dot_ref| +`` the spread on ``de_theta``), which
the modes without heading axis decay (``Analysis.yaw_drift``,
:func:`verify.penalties.yaw_drift`); when it is taken up again
that uncertainty enters the step (both vertices are tried). The start line's
origin is the robot's position at entry, known up to the spread of the bound on
``e_x``, ``e_y`` then.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from verify.abstraction import ModeAbstraction, abstract_mode
from verify.penalties import (AXIS_INDEX, Tolerance, align_floor, axis_of, axis_spread, entry_bound, settled_level,
                              shared_rows, step_value, transition_penalties, yaw_drift)
from verify.result import Counterexample, TraceStep

__all__ = ["Analysis", "Outcome", "Activation", "check_schedule", "worst_abstractions", "control_period"]


def control_period(spec) -> float:
    """``dt = 1 / simulation.control_rate`` (default 50 Hz): the supervisor's tick.

    Raises
    ------
    SpecError
        If ``control_rate`` is not a positive finite number (located), as the runtime's
        supervisor rejects it.
    """
    from automata.errors import SpecError

    rate = spec.simulation.get("control_rate", 50.0)
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not math.isfinite(rate) or rate <= 0:
        raise SpecError(f"control_rate must be a positive number (Hz), found {rate!r}",
                        where=spec.where("simulation.control_rate"))
    return 1.0 / float(rate)


@dataclass(frozen=True, eq=False)
class Analysis:
    """Everything about a spec the checks reuse: certificates, level, gains.

    Build with :meth:`of`; cheap to reuse across trajectories.
    """

    spec: object
    certificates: dict
    level: float
    penalties: tuple
    gains: dict = field(repr=False)
    yaw_drift: float = 0.0                  # s: heading turned per rad/s of yaw rate left (penalties.yaw_drift)
    floors: dict = field(default_factory=dict)  # V a stop mode leaves once it aligns (penalties.align_floor)

    @classmethod
    def of(cls, spec, *, tolerance: Tolerance | None = None) -> Analysis:
        """Certify every mode of ``spec`` and precompute the transfer gains."""
        from verify.cache import spec_certificates

        certs = spec_certificates(spec)
        level = settled_level(certs, tolerance or Tolerance())
        penalties = transition_penalties(spec, certs)
        gains = {(p.source, p.target): p.gain for p in penalties}
        drift = yaw_drift(spec, control_period(spec))
        floors = {name: align_floor(spec, certs[name], mode) for name, mode in spec.automaton.modes.items()
                  if mode.controller == "stop"}
        return cls(spec, certs, level, penalties, gains, drift, floors)


@dataclass(frozen=True)
class Activation:
    """One activation of a mode: when, why, and its abstraction constants."""

    time: float
    mode: str
    entry: float
    event: str | None
    abstraction: ModeAbstraction

    def bound(self, t: float) -> float:
        """The abstraction's bound ``Lambda`` of this activation at time ``t``."""
        return self.abstraction.bound(t - self.time)

    def settled_at(self) -> float:
        """When the bound is back at ``L`` (the stabilized state is entered)."""
        return self.time + self.abstraction.dwell


@dataclass(frozen=True)
class Outcome:
    """What the walk found."""

    trace: tuple[TraceStep, ...]
    violations: tuple[Counterexample, ...]
    activations: tuple[Activation, ...]

    @property
    def safe(self) -> bool:
        """No violation."""
        return not self.violations


def worst_abstractions(analysis: Analysis, outcome: Outcome | None = None) -> dict[str, ModeAbstraction]:
    """Per mode the abstraction of its largest activation in ``outcome`` (else: not entered, no penalty)."""
    out = {name: abstract_mode(cert, analysis.level, analysis.level)
           for name, cert in analysis.certificates.items()}
    if outcome is not None:
        for act in outcome.activations:
            if act.abstraction.penalty > out[act.mode].penalty:
                out[act.mode] = act.abstraction
    return out


def _starts_line(mode) -> bool:
    """Whether ``mode`` tracks the start line (:mod:`hybrid.mode_reference`)."""
    from hybrid.mode_reference import reference_kind

    return reference_kind(mode) == "start"


def _step_candidates(analysis: Analysis, sw, held: dict, origin_eps: tuple[float, float]) -> list:
    spec = analysis.spec
    modes = spec.automaton.modes
    tgt_names = modes[sw.target].design.state_names
    src_start = _starts_line(modes[sw.source])
    (sp, sv), (tp, tv) = sw.source_ref, sw.target_ref
    base = np.zeros(len(tgt_names))
    choices = []                                        # (index, (offset, ...))
    for k, j in shared_rows(spec, sw.source, sw.target):
        name = tgt_names[k]
        a = AXIS_INDEX[axis_of(name)]
        rate = name.startswith("de_")
        if j is not None:
            diff = (tv[a] - sv[a]) if rate else (tp[a] - sp[a])
            base[k] = math.remainder(diff, 2.0 * math.pi) if (a == 2 and not rate) else diff
            if src_start and not rate and a < 2 and origin_eps[a] > 0.0:
                choices.append((k, (-origin_eps[a], origin_eps[a])))
        elif rate:
            base[k] = tv[a]                             # held axes have zero rate
        elif a == 2:
            value, eps = held.get(2, (float(tp[2]), 0.0))
            base[k] = math.remainder(float(tp[2]) - value, 2.0 * math.pi)
            if eps > 0.0:
                choices.append((k, (-eps, eps)))
        # a reset position coordinate (start line) stays 0
    if not choices:
        return [base]
    out = []
    for combo in itertools.product(*(c for _, c in choices)):
        d = base.copy()
        for (k, _), off in zip(choices, combo):
            d[k] += off
        out.append(d)
    return out


def _refuse_floor(analysis: Analysis, sw, act: Activation) -> None:
    """A reference change out of a stop mode whose align floor exceeds ``L`` cannot be safe."""
    floor = analysis.floors.get(sw.source, 0.0)
    if floor <= analysis.level:
        return
    from automata.errors import VerificationError

    spec = analysis.spec
    raise VerificationError(
        f"mode {sw.source} stops controlling the position once within align_position_tol and slower than "
        f"align_speed; V_{sw.source} may then stay at {floor:.4g} > L = {analysis.level:.4g} "
        f"({floor / analysis.level:.3g} L), so no rest makes the {sw.event} at t = {sw.time:.3f} s safe "
        f"(entered at {act.time:.3f} s); lower settings.align_position_tol or settings.align_speed",
        where=spec.where(f"modes.{sw.source}.settings"))


def check_schedule(analysis: Analysis, schedule, *, initial_heading: float | None = None) -> Outcome:
    """Walk ``schedule`` and return its trace, violations and activations.

    Parameters
    ----------
    analysis : Analysis
    schedule : verify.schedule.Schedule
    initial_heading : float, optional
        The robot's heading at t = 0 (held by a mode without heading axis).
    """
    spec, certs, level = analysis.spec, analysis.certificates, analysis.level
    modes = spec.automaton.modes
    mode = schedule.initial
    act = Activation(0.0, mode, 0.0, None, abstract_mode(certs[mode], level, 0.0))   # at rest on its hold point
    held = {} if initial_heading is None else {2: (float(initial_heading), 0.0)}
    origin_eps = (0.0, 0.0)
    trace, violations, activations = [], [], [act]
    for sw in schedule.switches:
        t = sw.time
        bound = act.bound(t)
        if sw.event is not None and act is not activations[0]:
            _refuse_floor(analysis, sw, act)
        settled = t >= act.settled_at() - 1e-12
        state = "stabilized" if settled else ("entry" if t == act.time else "active")
        if sw.event is not None and not settled:
            step = TraceStep(t, sw.source, sw.target, sw.event, bound, state)
            violations.append(Counterexample(sw.event, t, sw.source, state, act.settled_at() - t,
                                             act.event, act.time, sw.transition,
                                             tuple(trace) + (step,)))
        if "theta" in modes[sw.source].design.axes and "theta" not in modes[sw.target].design.axes:
            # held heading: theta_ref - e_theta at exit, then the yaw rate left, theta_dot_ref - de_theta,
            # decays in the modes without heading axis and turns the robot by at most yaw_drift |omega|
            eps_e, eps_de = axis_spread(certs[sw.source], bound, "theta")
            omega = abs(float(sw.source_ref[1][2])) + eps_de
            held[2] = (float(sw.source_ref[0][2]), eps_e + analysis.yaw_drift * omega)
        if _starts_line(modes[sw.target]):
            origin_eps = (axis_spread(certs[sw.source], bound, "x")[0],
                          axis_spread(certs[sw.source], bound, "y")[0])
        candidates = _step_candidates(analysis, sw, held, origin_eps)
        entry = entry_bound(analysis.gains[(sw.source, sw.target)], bound,
                            step_value(certs[sw.target], candidates))
        act = Activation(t, sw.target, entry, sw.event, abstract_mode(certs[sw.target], level, entry))
        activations.append(act)
        trace.append(TraceStep(t, sw.source, sw.target, sw.event, entry,
                               "stabilized" if act.abstraction.dwell == 0.0 else "entry"))
    return Outcome(tuple(trace), tuple(violations), tuple(activations))
