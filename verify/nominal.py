"""Whole-stretch (vectorized) pieces of the nominal run of :mod:`verify.schedule`.

Between two ticks where something discrete can happen (an event, a switch),
the nominal run is a fixed linear recursion, so a stretch of ticks is
computed at once with numpy instead of tick by tick:

* :func:`powers` -- ``Phi^1 .. Phi^m`` of ``Phi = e^{(A - B K) dt}`` (:func:`expm`,
  numpy only), kept per closed loop and tick, so a stretch of errors is one
  product ``Phi^k x``;
* :func:`follow` -- the 180-degree rule of the wheel plane angles along a
  stretch (each new angle is the representative of its target nearest the
  previous angle): since consecutive angles agree modulo pi, the chain is a
  cumulative sum of wrapped increments;
* :func:`guard_array` -- a guard's checked expression tree
  (:mod:`automata.expressions`) evaluated on arrays of valuations, with the
  IEEE comparisons of its scalar closure (tested equal to it).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["expm", "powers", "follow", "guard_array"]

def expm(m: np.ndarray) -> np.ndarray:
    """``e^M`` by scaling and squaring of a 20-term Taylor series (numpy only)."""
    norm = float(np.linalg.norm(m, 1))
    squarings = max(0, int(math.ceil(math.log2(norm / 0.25)))) if norm > 0.25 else 0
    a = m / 2.0 ** squarings
    out, term = np.eye(m.shape[0]), np.eye(m.shape[0])
    for k in range(1, 21):
        term = term @ a / k
        out = out + term
    for _ in range(squarings):
        out = out @ out
    return out


_POWERS: dict[tuple[bytes, float], np.ndarray] = {}


def powers(loop: np.ndarray, dt: float, n: int = 256) -> np.ndarray:
    """``Phi^1 .. Phi^m`` (m >= n), ``Phi = e^{loop dt}``, shape (m, dim, dim); kept per loop and tick."""
    key = (loop.tobytes(), dt)
    table = _POWERS.get(key)
    if table is None:
        table = expm(loop * dt)[None]
    while len(table) < n:
        table = np.concatenate([table, table @ table[-1]])
    if len(_POWERS) >= 64:
        _POWERS.pop(next(iter(_POWERS)))
    _POWERS[key] = table
    return table


def follow(start: np.ndarray, target: np.ndarray, update: np.ndarray) -> np.ndarray:
    """Wheel plane angles along a stretch by the 180-degree rule.

    Parameters
    ----------
    start : ndarray, shape (w,)
        The angles before the stretch.
    target : ndarray, shape (n, w)
        Per tick the direction each wheel should roll along (defined modulo pi).
    update : ndarray of bool, shape (n, w)
        Where the wheel turns to its target; elsewhere it keeps its angle.

    Returns
    -------
    ndarray, shape (n, w)
        ``angle_k = angle_{k-1} + wrap_half_pi(target_k - angle_{k-1})`` where
        ``update``, else ``angle_{k-1}``.
    """
    from hybrid.mode_reference import wrap_half_pi

    n = target.shape[0]
    rows = np.where(update, np.arange(n)[:, None], -1)
    last = np.maximum.accumulate(rows, axis=0)
    previous = np.vstack([np.full((1, target.shape[1]), -1), last[:-1]])
    before = np.where(previous >= 0, target[np.maximum(previous, 0), np.arange(target.shape[1])],
                      start[None, :])
    steps = np.where(update, wrap_half_pi(target - before), 0.0)
    return np.cumsum(np.vstack([start[None, :], steps]), axis=0)[1:]


def _number(expr, values):
    from automata.expressions import Arith, Call, Num, Var

    if isinstance(expr, Num):
        return expr.value
    if isinstance(expr, Var):
        return values[expr.name]
    if isinstance(expr, Arith):
        left, right = _number(expr.left, values), _number(expr.right, values)
        return {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide}[expr.op](left, right)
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


_CMP = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal,
        "==": np.equal, "!=": np.not_equal}


def guard_array(cond, values, n: int) -> np.ndarray:
    """A checked condition tree evaluated on ``n`` valuations at once.

    Parameters
    ----------
    cond : Compare, Junction or Truth
        ``Guard.tree``.
    values : mapping of str to ndarray
        Each variable the condition reads, shape (n,).
    n : int

    Returns
    -------
    ndarray of bool, shape (n,)
    """
    from automata.expressions import Compare, Junction, Truth

    if isinstance(cond, Truth):
        return np.full(n, bool(cond.value))
    if isinstance(cond, Compare):
        return np.broadcast_to(_CMP[cond.op](_number(cond.left, values), _number(cond.right, values)), (n,))
    if isinstance(cond, Junction):
        parts = [guard_array(c, values, n) for c in cond.items]
        return np.logical_and.reduce(parts) if cond.op == "and" else np.logical_or.reduce(parts)
    raise TypeError(f"unknown condition node {cond!r}")
