"""The hybrid-automaton model: variables, parameters, guards, modes, transitions.

All model objects are frozen dataclasses. They are built by
:func:`automata.load_spec` from a YAML file, or directly in code (the
verifier builds its abstraction automata this way).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from automata.linear import Design

__all__ = [
    "Variable",
    "Parameter",
    "Guard",
    "Mode",
    "Transition",
    "HybridAutomaton",
    "Located",
    "Spec",
]


def _empty() -> Mapping[str, Any]:
    return MappingProxyType({})


@dataclass(frozen=True)
class Variable:
    """A signal that guards may read.

    Parameters
    ----------
    name : str
        Identifier used in guard expressions.
    unit : str
        SI unit (``rad``, ``m/s``, ``1/s``, ...).
    low, high : float
        The range of the signal; the overlap lint searches inside it.
    description : str
        One line for humans.
    """

    name: str
    unit: str
    low: float
    high: float
    description: str = ""


@dataclass(frozen=True)
class Parameter:
    """A named threshold, possibly derived from others (``B = pi/2 - e_beta``)."""

    name: str
    expression: str
    value: float
    unit: str = ""
    description: str = ""


@dataclass(frozen=True)
class Guard:
    """A compiled guard expression.

    Calling the guard with a valuation (a mapping from variable name to
    float) returns whether it holds. Parameters are bound at compile time.

    Parameters
    ----------
    text : str
        The expression as written in the spec.
    where : str
        Its YAML path (``transitions[3].guard``).
    variables : frozenset of str
        The variables it reads.
    hysteresis : float or mapping of str to float
        The tightening compiled into ``evaluate`` (0 for none).
    evaluate : callable
        ``evaluate(valuation) -> bool``.
    tree : object, optional
        The checked expression tree (:mod:`automata.guards`), hysteresis
        applied; the lints and the verifier read it to build z3 constraints.
    """

    text: str
    where: str
    variables: frozenset[str]
    evaluate: Callable[[Mapping[str, float]], bool] = field(compare=False, repr=False)
    hysteresis: float | Mapping[str, float] = 0.0
    tree: Any = field(default=None, compare=False, repr=False)

    def __call__(self, valuation: Mapping[str, float]) -> bool:
        return self.evaluate(valuation)


@dataclass(frozen=True)
class Mode:
    """A discrete state of an automaton.

    Parameters
    ----------
    name : str
        Mode name (``q1``); always a string, also for ``off`` or ``no``.
    description : str
        One line for humans.
    supermode : str or None
        The super-mode that groups it (``Driving``).
    controller : str or None
        The controller kind the runtime runs in this mode.
    design : Design or None
        The linear design of that controller.
    settings : mapping
        Controller-specific settings, passed through to the runtime.
    invariant : Guard or None
        A condition the mode expects to hold while it is active.
    min_dwell : float
        Seconds the mode must stay active before any transition out of it.
    where : str
        YAML path of the mode (``modes.q1``).
    """

    name: str
    description: str = ""
    supermode: str | None = None
    controller: str | None = None
    design: Design | None = None
    settings: Mapping[str, Any] = field(default_factory=_empty)
    invariant: Guard | None = None
    min_dwell: float = 0.0
    where: str = ""


@dataclass(frozen=True)
class Transition:
    """A guarded edge between two modes.

    Parameters
    ----------
    index : int
        Position in the spec's transition list.
    source, target : str
        Mode names.
    guard : Guard or None
        The condition; None means always true.
    priority : int
        Transitions out of one mode are tried in ascending priority.
    event : str or None
        If set, the transition fires only when this event has been raised.
    where : str
        YAML path (``transitions[3]``).
    """

    index: int
    source: str
    target: str
    guard: Guard | None = None
    priority: int = 1
    event: str | None = None
    where: str = ""

    def enabled(self, valuation: Mapping[str, float], events: frozenset[str] = frozenset()) -> bool:
        """Whether the transition may fire for this valuation and these events."""
        if self.event is not None and self.event not in events:
            return False
        return self.guard is None or self.guard(valuation)


@dataclass(frozen=True)
class HybridAutomaton:
    """Modes, transitions and an initial mode.

    Parameters
    ----------
    name : str
        Automaton name.
    modes : mapping of str to Mode
        In declaration order.
    transitions : tuple of Transition
        In declaration order.
    initial : str
        Name of the initial mode.
    supermodes : mapping of str to tuple of str
        Super-mode name to member modes.
    description : str
        One line for humans.
    """

    name: str
    modes: Mapping[str, Mode]
    transitions: tuple[Transition, ...]
    initial: str
    supermodes: Mapping[str, tuple[str, ...]] = field(default_factory=_empty)
    description: str = ""

    def outgoing(self, mode: str) -> tuple[Transition, ...]:
        """Transitions out of ``mode`` in the order they are tried."""
        return tuple(sorted((t for t in self.transitions if t.source == mode),
                            key=lambda t: (t.priority, t.index)))

    @property
    def events(self) -> frozenset[str]:
        """All event labels on transitions."""
        return frozenset(t.event for t in self.transitions if t.event is not None)


class Located:
    """The one locating rule of every loaded file: a ``source`` and its ``lines`` (YAML path to line)."""

    source: str
    lines: Mapping[str, int]

    def where(self, path: str) -> str:
        """Locate a YAML path: ``file:line: path`` (line of the nearest enclosing key)."""
        probe = path
        while probe:
            if probe in self.lines:
                return f"{self.source}:{self.lines[probe]}: {path}"
            cut = max(probe.rfind("."), probe.rfind("["))
            probe = probe[:cut] if cut > 0 else ""
        return f"{self.source}: {path}"


@dataclass(frozen=True)
class Spec(Located):
    """A loaded spec file.

    Parameters
    ----------
    name : str
        Spec name.
    source : str
        File path, or ``<string>`` for text.
    variables : mapping of str to Variable
        Signals guards may read.
    parameters : mapping of str to Parameter
        Resolved thresholds.
    automaton : HybridAutomaton
        The supervisor.
    planner : HybridAutomaton or None
        The trajectory-planner automaton.
    robot : mapping
        The raw ``robot`` section; the runtime parses it once (``hybrid.settings``).
    simulation : mapping
        The raw ``simulation`` section; likewise.
    lines : mapping of str to int
        YAML path to line number, for located error messages.
    """

    name: str
    source: str
    variables: Mapping[str, Variable]
    parameters: Mapping[str, Parameter]
    automaton: HybridAutomaton
    planner: HybridAutomaton | None = None
    robot: Mapping[str, Any] = field(default_factory=_empty)
    simulation: Mapping[str, Any] = field(default_factory=_empty)
    description: str = ""
    lines: Mapping[str, int] = field(default_factory=_empty, compare=False, repr=False)


    def value(self, name: str) -> float:
        """The resolved value of parameter ``name``."""
        return self.parameters[name].value
