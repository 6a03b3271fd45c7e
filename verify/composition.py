"""The composition of the three-state abstraction with the planner automaton.

The abstraction (:func:`verify.abstraction.abstraction_automaton`) and the
spec's planner (``stop``, ``startup``, ``constant_speed``) synchronize on the
planner events that are also supervisor events (``start``, ``stop``): a
``start`` of the planner is the supervisor's ``q4 -> q0`` and a ``stop`` is a
driving mode's ``-> q4``. ``cruise`` and the supervisor's own guard switches
interleave. A reference change taken from an entry or active state leads to
``error``; the trajectory is safe when ``error`` is unreachable in the timed
semantics (clock ``T`` against ``T_penalty`` and ``T_stable``), which the
concrete and the symbolic checks decide. This module builds the product
(syntactic reachability) and exports it as JSON and DOT.
"""

from __future__ import annotations

import json

from automata.compose import synchronized_product
from automata.graph import graph_data, to_dot
from verify.abstraction import ERROR, ModeAbstraction, abstraction_automaton
from verify.concrete import worst_abstractions

__all__ = ["composition", "composition_json", "composition_dot", "worst_abstractions"]


def composition(analysis, abstractions: dict[str, ModeAbstraction] | None = None):
    """The reachable product of the abstraction and the spec's planner.

    Parameters
    ----------
    analysis : verify.concrete.Analysis
    abstractions : mapping of str to ModeAbstraction, optional
        The constants per mode (default: no penalty seen, see :func:`worst_abstractions`).

    Returns
    -------
    HybridAutomaton
        Modes ``"<mode>.<state>|<planner state>"`` and ``error``.
    """
    spec = analysis.spec
    abstraction = abstraction_automaton(spec, abstractions or worst_abstractions(analysis))
    shared = spec.planner.events & spec.automaton.events
    return synchronized_product(abstraction, spec.planner, shared=shared, sinks=frozenset({ERROR}),
                                name=f"{spec.name}-composition")


def composition_json(product) -> str:
    """Stable JSON of the product (modes, transitions, initial) with an ``error_reachable`` flag."""
    data = graph_data(product)
    data["error_reachable"] = _reachable(product, ERROR)
    return json.dumps(data, indent=2, sort_keys=True)


def composition_dot(product) -> str:
    """Graphviz DOT of the product."""
    return to_dot(product)


def _reachable(product, target: str) -> bool:
    """Syntactic reachability of ``target`` (guards and clocks ignored)."""
    import networkx as nx

    from automata.graph import to_networkx

    graph = to_networkx(product)
    return target in graph and nx.has_path(graph, product.initial, target)
