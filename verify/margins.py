"""How close a guard came to flipping: the margins of its comparisons along a run.

The verifier executes the runtime's own guards, so the switch ticks it sees are
the runtime's. What it cannot see is a guard decided by rounding: a comparison
whose two sides lie within numerical reach of each other, where a second
machine (another libm, another BLAS) may decide it the other way and switch a
tick earlier or later. :func:`guard_margins` evaluates a guard's checked
expression tree (:mod:`automata.expressions`, hysteresis applied) on arrays of
valuations and returns, per row, the smallest ``|left - right|`` of its
comparisons relative to their size; the concrete check answers UNKNOWN where
a tried guard comes closer than :data:`REACH`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

__all__ = ["guard_margins", "REACH"]

#: Relative distance to a threshold within which a comparison counts as undecided.
REACH = 1e-9

_ARITH = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide}


def _number(expr, values: Mapping[str, np.ndarray]):
    from automata.expressions import Arith, Call, Num, Var

    if isinstance(expr, Num):
        return expr.value
    if isinstance(expr, Var):
        return values[expr.name]
    if isinstance(expr, Arith):
        with np.errstate(divide="ignore", invalid="ignore"):
            return _ARITH[expr.op](_number(expr.left, values), _number(expr.right, values))
    if isinstance(expr, Call):
        args = [_number(a, values) for a in expr.args]
        if expr.function == "abs":
            return np.abs(args[0])
        combine = np.minimum if expr.function == "min" else np.maximum
        out = args[0]
        for a in args[1:]:
            out = combine(out, a)
        return out
    raise TypeError(f"unknown expression node {expr!r}")


def guard_margins(cond, values: Mapping[str, np.ndarray], n: int) -> np.ndarray:
    """Per row the smallest relative margin ``|l - r| / max(1, |l|, |r|)`` of the comparisons.

    Parameters
    ----------
    cond : Compare, Junction or Truth
        ``Guard.tree``.
    values : mapping of str to ndarray
        Each variable the condition reads, shape (n,).
    n : int

    Returns
    -------
    ndarray, shape (n,)
        ``inf`` where the condition has no comparison (a constant).
    """
    from automata.expressions import Compare, Junction

    if isinstance(cond, Compare):
        left = np.broadcast_to(np.asarray(_number(cond.left, values), dtype=float), (n,))
        right = np.broadcast_to(np.asarray(_number(cond.right, values), dtype=float), (n,))
        scale = np.maximum(1.0, np.maximum(np.abs(left), np.abs(right)))
        with np.errstate(invalid="ignore"):
            out = np.abs(left - right) / scale
        return np.where(np.isnan(out), np.inf, out)
    if isinstance(cond, Junction):
        return np.minimum.reduce([guard_margins(c, values, n) for c in cond.items])
    return np.full(n, np.inf)
