"""Parameter resolution: named thresholds, possibly derived from each other.

A parameter's value is a number or an expression over other parameters and
``pi`` in the numeric part of the guard grammar (``pi/2 - e_beta``,
``max(a, 2*n)``). Parameters are resolved in dependency order; a cycle is
refused with the cycle named (``a -> b -> a``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from automata.errors import SpecError
from automata.guards import constant_value, referenced_names

__all__ = ["resolve_parameters"]


def resolve_parameters(values: Mapping[str, tuple[float | str, str]], *,
                       locate: Callable[[str], str] = str) -> dict[str, float]:
    """Resolve parameter values in dependency order.

    Parameters
    ----------
    values : mapping of str to (float or str, str)
        Parameter name to (number or expression text, YAML path of the value),
        in declaration order.
    locate : callable, optional
        YAML path to the location used in messages (``spec.where``).

    Returns
    -------
    dict of str to float
        Name to value, in declaration order.

    Raises
    ------
    SpecError
        For a cycle (naming it).
    GuardError
        For an expression that reads an unknown name or is not allowed.

    Examples
    --------
    >>> resolve_parameters({"B": ("pi/2 - e", "B"), "e": (0.5, "e")})
    {'B': 1.0707963267948966, 'e': 0.5}
    """
    done: dict[str, float] = {}

    def visit(name: str, stack: tuple[str, ...]) -> None:
        if name in done:
            return
        if name in stack:
            cycle = " -> ".join(stack[stack.index(name):] + (name,))
            raise SpecError(f"found parameters that depend on each other in a cycle: {cycle}; expected an order "
                            "in which each is defined from those before it",
                            where=locate(values[name][1]))
        value, path = values[name]
        if not isinstance(value, str):
            done[name] = float(value)
            return
        where = locate(path)
        for dependency in sorted(referenced_names(value, where=where)):
            if dependency in values:
                visit(dependency, stack + (name,))
        done[name] = constant_value(value, where=where, constants=done)

    for name in values:
        visit(name, ())
    return {name: done[name] for name in values}
