"""Mode-free baselines: a spec's robot, limits and simulation driven by one controller kind.

:func:`baseline_spec` replaces a spec's supervisor by a single mode of a
baseline kind (:data:`hybrid.control.kinds.BASELINES`) with no transitions: same
robot model, actuator limits, control rate, plant and goal tolerance, so that
``hybridctl compare`` runs every kind over the same trajectories. A certified
baseline (``swerve``, ``icr_master_slave``) takes the design of the spec's
first tracking mode on ``[x, y, theta]`` (the same gains as q1), else
:data:`DEFAULT_POLES`.
"""

from __future__ import annotations

from dataclasses import replace
from types import MappingProxyType

from automata.errors import SpecError
from automata.linear import Design
from automata.model import HybridAutomaton, Mode
from hybrid.control.kinds import BASELINES, KINDS

__all__ = ["baseline_spec", "DEFAULT_POLES"]

#: Poles of a baseline's design when the spec has no tracking mode on ``[x, y, theta]``.
DEFAULT_POLES = (-1.2, -1.2, -1.2, -1.8, -1.8, -1.8)


def _tracking_design(spec) -> Design:
    for mode in spec.automaton.modes.values():
        if mode.design is not None and tuple(mode.design.axes) == ("x", "y", "theta"):
            return mode.design
    return Design(axes=("x", "y", "theta"), method="place", poles=DEFAULT_POLES, where=spec.source)


def baseline_spec(spec, kind: str, *, settings=None):
    """``spec`` with its supervisor replaced by the single mode ``kind`` (named after the kind).

    Parameters
    ----------
    spec : automata.model.Spec
        The supervised spec whose robot, limits and simulation settings are kept.
    kind : str
        One of :data:`hybrid.control.kinds.BASELINES`.
    settings : mapping, optional
        The mode's controller settings (default: the kind's defaults).

    Raises
    ------
    SpecError
        For a kind that is not a baseline.
    """
    if kind not in BASELINES:
        raise SpecError(f"unknown baseline kind {kind!r}; expected one of {', '.join(BASELINES)}",
                        where="--kinds")
    design = _tracking_design(spec) if KINDS[kind].certified else None
    mode = Mode(name=kind, description=f"mode-free baseline: {kind}", controller=kind, design=design,
                settings=MappingProxyType(dict(settings or {})), where=spec.source)
    automaton = HybridAutomaton(name=f"{spec.name}+{kind}", modes=MappingProxyType({kind: mode}), transitions=(),
                                initial=kind, description=mode.description)
    return replace(spec, name=f"{kind} (baseline, {spec.name})", automaton=automaton)
