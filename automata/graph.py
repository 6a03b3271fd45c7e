"""Graph views of an automaton: networkx, DOT and JSON.

* :func:`to_networkx`: a :class:`networkx.MultiDiGraph` (one edge per
  transition, keyed by its index); networkx is imported on call.
* :func:`to_dot`: Graphviz text, written here (every id quoted and escaped),
  super-modes as clusters, the initial mode marked by an arrow from a point.
* :func:`to_json`: a stable JSON document (sorted keys, modes sorted by name,
  transitions in declaration order).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

from automata.model import HybridAutomaton, Mode, Transition

__all__ = ["to_networkx", "to_dot", "to_json", "graph_data"]


def _mode_attrs(automaton: HybridAutomaton, mode: Mode) -> dict[str, Any]:
    return {"description": mode.description, "supermode": mode.supermode,
            "controller": mode.controller, "min_dwell": mode.min_dwell,
            "invariant": mode.invariant.text if mode.invariant is not None else None,
            "initial": mode.name == automaton.initial}


def _hysteresis(t: Transition) -> float | dict[str, float]:
    if t.guard is None:
        return 0.0
    h = t.guard.hysteresis
    return dict(sorted(h.items())) if isinstance(h, Mapping) else float(h)


def _edge_attrs(t: Transition) -> dict[str, Any]:
    return {"index": t.index, "guard": t.guard.text if t.guard is not None else None,
            "priority": t.priority, "event": t.event, "hysteresis": _hysteresis(t)}


def to_networkx(automaton: HybridAutomaton) -> Any:
    """The automaton as a networkx multigraph.

    Parameters
    ----------
    automaton : HybridAutomaton

    Returns
    -------
    networkx.MultiDiGraph
        Graph attributes ``name``, ``initial``, ``supermodes``; node
        attributes ``description``, ``supermode``, ``controller``,
        ``min_dwell``, ``invariant``, ``initial``; edges keyed by the
        transition index with ``index``, ``guard`` (text), ``priority``,
        ``event``, ``hysteresis``.

    Examples
    --------
    >>> from automata import load_spec
    >>> g = to_networkx(load_spec("specs/field_robot.yaml").automaton)  # doctest: +SKIP
    >>> sorted(g.successors("q1"))                                      # doctest: +SKIP
    ['q2', 'q3', 'q4']
    """
    import networkx as nx

    graph = nx.MultiDiGraph(name=automaton.name, initial=automaton.initial,
                            supermodes={k: list(v) for k, v in automaton.supermodes.items()})
    for mode in automaton.modes.values():
        graph.add_node(mode.name, **_mode_attrs(automaton, mode))
    for t in automaton.transitions:
        graph.add_edge(t.source, t.target, key=t.index, **_edge_attrs(t))
    return graph


def graph_data(automaton: HybridAutomaton) -> dict[str, Any]:
    """The plain data behind :func:`to_json`."""
    return {
        "name": automaton.name,
        "description": automaton.description,
        "initial": automaton.initial,
        "supermodes": {k: sorted(v) for k, v in sorted(automaton.supermodes.items())},
        "modes": [{"name": m.name, **_mode_attrs(automaton, m)}
                  for m in sorted(automaton.modes.values(), key=lambda m: m.name)],
        "transitions": [{"source": t.source, "target": t.target, **_edge_attrs(t)}
                        for t in automaton.transitions],
    }


def to_json(automaton: HybridAutomaton) -> str:
    """Stable JSON text of the automaton (sorted keys, two-space indent, final newline)."""
    return json.dumps(graph_data(automaton), sort_keys=True, indent=2, ensure_ascii=False) + "\n"


def _quote(text: str) -> str:
    """A DOT double-quoted string: backslashes and quotes escaped, newlines as ``\\n``."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    escaped = escaped.replace("\r\n", "\n").replace("\r", "\n").replace("\n", "\\n")
    return f'"{escaped}"'


def _edge_label(t: Transition) -> str:
    parts = [f"{t.priority}:"]
    if t.event is not None:
        parts.append(f"[{t.event}]")
    if t.guard is not None:
        parts.append(t.guard.text)
        h = _hysteresis(t)
        if h:
            parts.append(f"(hysteresis {h})")
    return " ".join(parts)


def _node_line(mode: Mode, indent: str) -> str:
    label = mode.name if mode.controller is None else f"{mode.name}\n{mode.controller}"
    if mode.min_dwell:
        label += f"\ndwell {mode.min_dwell:g} s"
    return f"{indent}{_quote(mode.name)} [label={_quote(label)}];"


def to_dot(automaton: HybridAutomaton) -> str:
    """Graphviz DOT text of the automaton.

    Each super-mode is a ``cluster_`` subgraph; edge labels read
    ``priority: [event] guard (hysteresis h)``.
    """
    lines = [f"digraph {_quote(automaton.name)} {{", "  rankdir=LR;",
             '  node [shape=box, style="rounded"];', '  edge [fontsize=10];']
    grouped = {m for members in automaton.supermodes.values() for m in members}
    for i, (group, members) in enumerate(automaton.supermodes.items()):
        lines.append(f"  subgraph {_quote(f'cluster_{i}_{group}')} {{")
        lines.append(f"    label={_quote(group)};")
        lines.extend(_node_line(automaton.modes[m], "    ") for m in members if m in automaton.modes)
        lines.append("  }")
    lines.extend(_node_line(m, "  ") for m in automaton.modes.values() if m.name not in grouped)
    start = "__initial__"
    while start in automaton.modes:
        start += "_"
    lines.append(f"  {_quote(start)} [shape=point, label=\"\"];")
    lines.append(f"  {_quote(start)} -> {_quote(automaton.initial)};")
    for t in automaton.transitions:
        lines.append(f"  {_quote(t.source)} -> {_quote(t.target)} [label={_quote(_edge_label(t))}];")
    lines.append("}")
    return "\n".join(lines) + "\n"
