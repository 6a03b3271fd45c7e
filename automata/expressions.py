"""The checked form of guard expressions, and the ways to evaluate it.

:mod:`automata.guards` turns spec text into these trees (constants folded,
``not`` pushed onto the comparisons, hysteresis applied). Here they are
compiled to closures (the fast path the supervisor calls every tick),
walked directly (the reference path), or translated to z3 formulas (the
lints and the verifier).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass
from fractions import Fraction
from operator import itemgetter
from typing import Any

from automata.kernels import compile_function, compiled, float_literal

__all__ = ["Num", "Var", "Arith", "Call", "Compare", "Junction", "Truth", "Expr", "Cond",
           "ARITH", "CMP", "CALL", "junction", "evaluate_number",
           "cond_variables", "closure", "first_holding", "compiled", "to_z3", "z3_rational"]


@dataclass(frozen=True)
class Num:
    """A constant."""
    value: float


@dataclass(frozen=True)
class Var:
    """A variable read from the valuation."""
    name: str


@dataclass(frozen=True)
class Arith:
    """``left op right`` with op in ``+ - * /``; ``-x`` is ``0 - x``."""
    op: str
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Call:
    """``abs``, ``min`` or ``max`` of its arguments."""
    function: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Compare:
    """One comparison ``left op right`` (chains are split into conjunctions)."""
    op: str
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Junction:
    """``and`` / ``or`` of two or more conditions."""
    op: str
    items: tuple[Cond, ...]


@dataclass(frozen=True)
class Truth:
    """A condition that folded to a constant."""
    value: bool


Expr = Num | Var | Arith | Call
Cond = Compare | Junction | Truth

ARITH: dict[str, Callable[[float, float], float]] = {
    "+": lambda a, b: a + b, "-": lambda a, b: a - b,
    "*": lambda a, b: a * b, "/": lambda a, b: a / b}
CMP: dict[str, Callable[[float, float], bool]] = {
    "<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b, "==": lambda a, b: a == b, "!=": lambda a, b: a != b}
CALL: dict[str, Callable[..., float]] = {"abs": abs, "min": min, "max": max}


def junction(op: str, items: list[Cond]) -> Cond:
    """``op`` (``"and"``/``"or"``) of ``items``: nested same-op junctions flattened, constants folded."""
    flat: list[Cond] = []
    for item in items:
        flat.extend(item.items if isinstance(item, Junction) and item.op == op else (item,))
    absorbing = op == "or"
    if any(isinstance(i, Truth) and i.value is absorbing for i in flat):
        return Truth(absorbing)
    flat = [i for i in flat if not isinstance(i, Truth)]
    if not flat:
        return Truth(not absorbing)
    return flat[0] if len(flat) == 1 else Junction(op, tuple(flat))


def _expr_variables(expr: Expr) -> frozenset[str]:
    if isinstance(expr, Var):
        return frozenset((expr.name,))
    parts = (expr.left, expr.right) if isinstance(expr, Arith) else getattr(expr, "args", ())
    return frozenset().union(*(_expr_variables(p) for p in parts))


def cond_variables(cond: Cond) -> frozenset[str]:
    """Variables a condition reads."""
    if isinstance(cond, Compare):
        return _expr_variables(cond.left) | _expr_variables(cond.right)
    if isinstance(cond, Junction):
        return frozenset().union(*(cond_variables(c) for c in cond.items))
    return frozenset()


def evaluate_number(expr: Expr, valuation: Mapping[str, float]) -> float:
    """Evaluate a numeric tree by walking it (the slow reference path)."""
    if isinstance(expr, Num):
        return expr.value
    if isinstance(expr, Var):
        return float(valuation[expr.name])
    if isinstance(expr, Arith):
        return ARITH[expr.op](evaluate_number(expr.left, valuation), evaluate_number(expr.right, valuation))
    return CALL[expr.function](*(evaluate_number(a, valuation) for a in expr.args))


# -- closures -----------------------------------------------------------------

def _number_closure(expr: Expr) -> Callable[[Mapping[str, float]], float]:
    if isinstance(expr, Num):
        value = expr.value
        return lambda v: value
    if isinstance(expr, Var):
        return itemgetter(expr.name)
    if isinstance(expr, Call):
        if expr.function == "abs" and isinstance(expr.args[0], Var):
            name = expr.args[0].name
            return lambda v: abs(v[name])
        fn = CALL[expr.function]
        args = tuple(_number_closure(a) for a in expr.args)
        if expr.function == "abs":
            arg = args[0]
            return lambda v: abs(arg(v))
        return lambda v: fn([a(v) for a in args])
    op = ARITH[expr.op]
    left, right = _number_closure(expr.left), _number_closure(expr.right)
    return lambda v: op(left(v), right(v))


_Test = Callable[[Mapping[str, float]], bool]

# Comparisons against a constant, the common case, fused into one closure
# for the three usual left sides: a computed number f(v), a variable v[n]
# and abs(v[n]).
_AGAINST: dict[str, dict[str, Callable[[Any, float], _Test]]] = {
    "f": {"<": lambda f, c: lambda v: f(v) < c, "<=": lambda f, c: lambda v: f(v) <= c,
          ">": lambda f, c: lambda v: f(v) > c, ">=": lambda f, c: lambda v: f(v) >= c,
          "==": lambda f, c: lambda v: f(v) == c, "!=": lambda f, c: lambda v: f(v) != c},
    "var": {"<": lambda n, c: lambda v: v[n] < c, "<=": lambda n, c: lambda v: v[n] <= c,
            ">": lambda n, c: lambda v: v[n] > c, ">=": lambda n, c: lambda v: v[n] >= c,
            "==": lambda n, c: lambda v: v[n] == c, "!=": lambda n, c: lambda v: v[n] != c},
    "abs": {"<": lambda n, c: lambda v: abs(v[n]) < c, "<=": lambda n, c: lambda v: abs(v[n]) <= c,
            ">": lambda n, c: lambda v: abs(v[n]) > c, ">=": lambda n, c: lambda v: abs(v[n]) >= c,
            "==": lambda n, c: lambda v: abs(v[n]) == c, "!=": lambda n, c: lambda v: abs(v[n]) != c},
}


def _compare(cond: Compare) -> _Test:
    left = cond.left
    if isinstance(cond.right, Num):
        c = cond.right.value
        if isinstance(left, Var):
            return _AGAINST["var"][cond.op](left.name, c)
        if isinstance(left, Call) and left.function == "abs" and isinstance(left.args[0], Var):
            return _AGAINST["abs"][cond.op](left.args[0].name, c)
        return _AGAINST["f"][cond.op](_number_closure(left), c)
    f, g, op = _number_closure(left), _number_closure(cond.right), CMP[cond.op]
    return lambda v: op(f(v), g(v))


def _all(parts: list[_Test]) -> _Test:
    if len(parts) == 1:
        return parts[0]
    if len(parts) == 2:
        a, b = parts
        return lambda v: a(v) and b(v)
    if len(parts) == 3:
        a, b, c = parts
        return lambda v: a(v) and b(v) and c(v)
    a, b, c, d = parts[:4]
    if len(parts) == 4:
        return lambda v: a(v) and b(v) and c(v) and d(v)
    rest = _all(parts[4:])
    return lambda v: a(v) and b(v) and c(v) and d(v) and rest(v)


def _any(parts: list[_Test]) -> _Test:
    if len(parts) == 1:
        return parts[0]
    if len(parts) == 2:
        a, b = parts
        return lambda v: a(v) or b(v)
    a, b = parts[:2]
    rest = _any(parts[2:])
    return lambda v: a(v) or b(v) or rest(v)


def _closures(cond: Cond) -> _Test:
    """A condition as nested closures (any depth the tree builders reach)."""
    if isinstance(cond, Truth):
        value = cond.value
        return lambda v: value
    if isinstance(cond, Compare):
        return _compare(cond)
    parts = [_closures(c) for c in cond.items]
    return _all(parts) if cond.op == "and" else _any(parts)


def _source(node: Expr | Cond) -> str:
    """Python source of a tree over the valuation ``v``: each constant an exact literal
    (:func:`~automata.kernels.float_literal`), every operation parenthesized, and/or short-circuiting as in
    the closures."""
    if isinstance(node, Num):
        return float_literal(node.value)
    if isinstance(node, Var):
        return f"v[{str(node.name)!r}]"
    # only the fixed vocabulary of the tree reaches the source: an operator or function outside it
    # (a tree built by hand) is refused, as the closures refuse it
    if isinstance(node, Arith) and node.op in ARITH:
        return f"({_source(node.left)} {node.op} {_source(node.right)})"
    if isinstance(node, Call) and node.function in CALL:
        args = ", ".join(_source(a) for a in node.args)
        # min and max of one argument (a tree built by hand; the parser asks for two) as the closures take it
        return f"{node.function}([{args}])" if node.function != "abs" and len(node.args) == 1 else \
            f"{node.function}({args})"
    if isinstance(node, Compare) and node.op in CMP:
        return f"({_source(node.left)} {node.op} {_source(node.right)})"
    if isinstance(node, Junction) and node.op in ("and", "or"):
        return "(" + f" {node.op} ".join(_source(c) for c in node.items) + ")"
    if isinstance(node, Truth):
        return repr(bool(node.value))
    raise ValueError(f"found the expression node {node!r}; expected one of the guard language's operators "
                     f"({', '.join([*ARITH, *CMP, 'and', 'or'])}) or functions ({', '.join(CALL)})")


def _sandbox(**names: Any) -> dict[str, Any]:
    """The namespace of a generated guard function: ``names`` and, of the builtins, ``abs``, ``min`` and
    ``max`` only."""
    return {"__builtins__": {"abs": abs, "min": min, "max": max}, **names}


def _generated(cond: Cond) -> _Test:
    """A condition as one generated function (one call per evaluation), a compiled kernel where the
    install has one of its shape (:func:`~automata.kernels.compile_function`)."""
    return compile_function("guard", "v", f"return {_source(cond)}", _sandbox())


def closure(cond: Cond) -> _Test:
    """Compile a condition to a function ``f(valuation) -> bool`` (the fast path).

    One generated function of the whole tree (constants written as exact float
    literals, the same operations in the same order as the tree); a tree too deep
    for Python's compiler becomes nested closures instead.
    """
    try:
        return _generated(cond)
    except (SyntaxError, RecursionError, MemoryError):
        return _closures(cond)


#: ``f(valuation, labels) -> position`` (:func:`first_holding`).
_Choice = Callable[[Mapping[str, float], AbstractSet[str]], int]


#: :func:`first_holding`'s functions by their pairs' labels and conditions' identities (each entry holds its
#: conditions, so that no identity is reused while it is cached): every supervisor of a spec tries the same
#: tree objects, generated once.
_FIRST: dict[tuple, tuple[tuple, _Choice]] = {}


def first_holding(choices: Sequence[tuple[str | None, Cond | None]]) -> _Choice:
    """The choice among ``(label, condition)`` pairs that is taken first, as one function
    ``f(valuation, labels) -> k``: the position of the first pair whose label is None or in
    ``labels`` and whose condition is None or holds, -1 if none.

    One generated function ``first`` of all the pairs (each condition as :func:`closure` writes it; a
    supervisor's transitions out of one mode, tried in one call per tick; a compiled kernel where the
    install has one of its shape). A pair whose condition begins with the same test as that of an earlier
    pair without a label reuses its value (the test is evaluated into a local right before that earlier
    pair, whenever it is reached; guards have no side effects). Conditions too deep for Python's compiler
    are tried as nested closures instead.
    """
    key = tuple((label, id(cond)) for label, cond in choices)
    found = _FIRST.get(key)
    if found is None:
        if len(_FIRST) >= 1024:
            _FIRST.clear()
        found = _FIRST[key] = (tuple(cond for _, cond in choices), _first_holding(choices))
    return found[1]


def _first_holding(choices: Sequence[tuple[str | None, Cond | None]]) -> _Choice:
    """:func:`first_holding`, generated."""
    lines = []
    known: dict[str, str] = {}      # a condition's first conjunct, met where it is always evaluated -> its local
    for k, (label, cond) in enumerate(choices):
        parts = [] if label is None else [f"l{k} in labels"]
        if cond is not None:
            items = list(cond.items) if isinstance(cond, Junction) and cond.op == "and" else [cond]
            head = [_source(item) for item in items]
            key = repr(items[0])
            if key in known:                                  # the same test as before: its value, not again
                head[0] = known[key]
            elif label is None:                               # evaluated whenever this pair is reached
                known[key] = f"t{len(known)}"
                lines.append(f"{known[key]} = {head[0]}")
                head[0] = known[key]
            parts.append(head[0] if len(head) == 1 else "(" + " and ".join(head) + ")")
        lines.append(f"if {' and '.join(parts) or 'True'}:\n    return {k}")
    labels = {f"l{k}": label for k, (label, _) in enumerate(choices) if label is not None}
    try:
        return compile_function("first", "v, labels", "\n".join([*lines, "return -1"]), _sandbox(**labels))
    except (SyntaxError, RecursionError, MemoryError):
        tests = [(label, None if cond is None else _closures(cond)) for label, cond in choices]

        def first(v: Mapping[str, float], labels: AbstractSet[str]) -> int:
            for k, (label, test) in enumerate(tests):
                if (label is None or label in labels) and (test is None or test(v)):
                    return k
            return -1
        return first


# -- z3 -----------------------------------------------------------------------

def z3_rational(value: float) -> Any:
    """The float ``value`` as the exact z3 rational it stands for (no decimal rounding)."""
    import z3

    exact = Fraction(value)
    return z3.Q(exact.numerator, exact.denominator)


def to_z3(cond: Cond, symbols: Mapping[str, Any], *, closed: bool = False, margin: float = 0.0) -> Any:
    """The condition as a z3 formula over ``symbols`` (variable name -> z3 Real).

    Parameters
    ----------
    cond : Cond
        ``guard.tree``.
    symbols : mapping
        z3 arithmetic terms for the variables.
    closed : bool
        Build the topological closure: strict inequalities become non-strict
        and ``!=`` becomes true.
    margin : float
        Tighten every inequality by this much more (a witness found with a
        margin survives rounding to floats).
    """
    import z3

    def num(expr: Expr) -> Any:
        if isinstance(expr, Num):
            return z3_rational(expr.value)
        if isinstance(expr, Var):
            return symbols[expr.name]
        if isinstance(expr, Arith):
            return ARITH[expr.op](num(expr.left), num(expr.right))
        args = [num(a) for a in expr.args]
        if expr.function == "abs":
            return z3.If(args[0] >= 0, args[0], -args[0])
        best = args[0]
        for a in args[1:]:
            best = z3.If(a < best, a, best) if expr.function == "min" else z3.If(a > best, a, best)
        return best

    def walk(c: Cond) -> Any:
        if isinstance(c, Truth):
            return z3.BoolVal(c.value)
        if isinstance(c, Junction):
            parts = [walk(i) for i in c.items]
            return z3.And(*parts) if c.op == "and" else z3.Or(*parts)
        a, b = num(c.left), num(c.right)
        op = c.op
        if closed:
            op = {"<": "<=", ">": ">="}.get(op, op)
            if op == "!=":
                return z3.BoolVal(True)
        if margin and op in ("<", "<="):
            b = b - margin
        elif margin and op in (">", ">="):
            b = b + margin
        return CMP[op](a, b)

    return walk(cond)
