"""Synchronized product of two automata over their shared event labels.

Generic: nothing here knows what the automata model. A transition whose
event label both automata use fires jointly with a transition of the other
automaton carrying the same label; every other transition (no event, or an
event only one automaton knows) fires alone while the other automaton stays.
Guards of a joint step are conjoined (their expression trees too, so the
lints and z3 decide on the product). Only modes reachable from the pair of
initial modes are built (syntactic reachability: guards are not evaluated).

``sinks`` names modes of the first automaton that absorb: every product mode
containing one is merged into a single mode of that name (an error state).

The result is again a :class:`~automata.model.HybridAutomaton`, so
:mod:`automata.graph` draws and exports it (DOT, JSON, networkx).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from types import MappingProxyType

from automata.expressions import junction
from automata.model import Guard, HybridAutomaton, Mode, Transition

__all__ = ["synchronized_product", "product_name", "SEPARATOR"]

SEPARATOR = "|"


def product_name(first: str, second: str) -> str:
    """Name of the product mode ``(first, second)``."""
    return f"{first}{SEPARATOR}{second}"


def _conjoin(a: Guard | None, b: Guard | None) -> Guard | None:
    if a is None or b is None:
        return a if b is None else b
    tree = None if a.tree is None or b.tree is None else junction("and", [a.tree, b.tree])
    first, second = a, b

    def evaluate(valuation: Mapping[str, float]) -> bool:
        return first(valuation) and second(valuation)

    return Guard(text=f"({a.text}) and ({b.text})", where=f"{a.where} & {b.where}",
                 variables=a.variables | b.variables, evaluate=evaluate, tree=tree)


def synchronized_product(first: HybridAutomaton, second: HybridAutomaton, *,
                         shared: frozenset[str] | None = None, sinks: frozenset[str] = frozenset(),
                         name: str | None = None) -> HybridAutomaton:
    """The reachable synchronized product ``first x second``.

    Parameters
    ----------
    first, second : HybridAutomaton
    shared : frozenset of str, optional
        Labels to synchronize on; default: the events both automata use.
    sinks : frozenset of str
        Absorbing modes of ``first`` (merged, no outgoing transitions).
    name : str, optional
        Name of the product (default ``"<first>x<second>"``).

    Returns
    -------
    HybridAutomaton
        Modes named ``"<first mode>|<second mode>"`` (a sink keeps its own name);
        each product mode's ``supermode`` is the first automaton's mode.

    Examples
    --------
    >>> from automata.model import HybridAutomaton, Mode, Transition
    >>> a = HybridAutomaton("a", {"x": Mode("x"), "y": Mode("y")},
    ...                     (Transition(0, "x", "y", event="go"),), "x")
    >>> b = HybridAutomaton("b", {"u": Mode("u"), "v": Mode("v")},
    ...                     (Transition(0, "u", "v", event="go"), Transition(1, "v", "u")), "u")
    >>> sorted(synchronized_product(a, b).modes)
    ['x|u', 'y|u', 'y|v']
    """
    if shared is None:
        shared = first.events & second.events
    out_a = {m: first.outgoing(m) for m in first.modes}
    out_b = {m: second.outgoing(m) for m in second.modes}

    def key(ma: str, mb: str) -> str:
        return ma if ma in sinks else product_name(ma, mb)

    modes: dict[str, Mode] = {}
    supermodes: dict[str, list[str]] = {}
    transitions: list[Transition] = []
    start = (first.initial, second.initial)
    # One queue entry per product mode: the pairs a sink merges are all the same mode.
    queue, seen = deque([start]), {key(*start)}

    def visit(src: tuple[str, str], dst: tuple[str, str], guard: Guard | None, event: str | None,
              where: str) -> None:
        transitions.append(Transition(len(transitions), key(*src), key(*dst), guard, 1, event, where))
        if key(*dst) not in seen:
            seen.add(key(*dst))
            queue.append(dst)

    while queue:
        ma, mb = queue.popleft()
        node = key(ma, mb)
        mode_a = first.modes[ma]
        modes[node] = Mode(node, description=mode_a.description if ma in sinks else
                           f"{mode_a.description} / {second.modes[mb].description}".strip(" /"),
                           supermode=ma, where=mode_a.where)
        supermodes.setdefault(ma, []).append(node)
        if ma in sinks:
            continue
        for ta in out_a[ma]:
            if ta.event in shared:
                for tb in out_b[mb]:
                    if tb.event == ta.event:
                        visit((ma, mb), (ta.target, tb.target), _conjoin(ta.guard, tb.guard), ta.event,
                              f"{ta.where} & {tb.where}")
            else:
                visit((ma, mb), (ta.target, mb), ta.guard, ta.event, ta.where)
        for tb in out_b[mb]:
            if tb.event not in shared:
                visit((ma, mb), (ma, tb.target), tb.guard, tb.event, tb.where)
    return HybridAutomaton(name=name or f"{first.name}x{second.name}", modes=MappingProxyType(modes),
                           transitions=tuple(transitions), initial=key(*start),
                           supermodes=MappingProxyType({k: tuple(v) for k, v in supermodes.items()}),
                           description=f"synchronized product of {first.name} and {second.name} "
                                       f"over {sorted(shared)}")
