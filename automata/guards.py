"""Guard expressions: parsed through an ``ast`` allow-list, compiled once to closures.

Grammar (a subset of Python expressions)::

    condition := comparison | condition and condition | condition or condition
               | not condition | ( condition )
    comparison := number OP number [OP number ...]     OP in < <= > >= == !=
    number := NUMBER | variable | parameter | pi | - number | + number
            | number (+ | - | *) number | number / constant
            | abs(number) | min(number, number, ...) | max(number, number, ...)

Parameters and ``pi`` are bound at compile time (constant subtrees fold to
one float). A divisor must be a non-zero constant, so a guard never divides
by zero at run time. The checked tree is kept in negation normal form
(``not`` pushed onto the comparisons), which makes hysteresis a plain
tightening of each comparison and gives the z3 form and its closure directly.
Spec text is never passed to ``eval``, ``exec`` or ``compile``.

Valuations are mappings of variable name to finite float.
"""

from __future__ import annotations

import ast
import difflib
import math
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from automata.errors import GuardError
from automata.expressions import (
    CALL,
    CMP,
    Arith,
    Call,
    Compare,
    Cond,
    Expr,
    Num,
    Truth,
    Var,
    closure,
    cond_variables,
    evaluate_number,
    junction,
    to_z3,
)
from automata.model import Guard, Variable

__all__ = ["compile_guard", "constant_value", "referenced_names", "did_you_mean", "to_z3", "FUNCTIONS"]

#: The functions a guard may call.
FUNCTIONS = tuple(CALL)

_ALLOWED = "numbers, variables, parameters, pi, + - * /, comparisons, and/or/not, abs, min, max"


_NEGATE = {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "==": "!=", "!=": "=="}
_MIRROR = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "==": "==", "!=": "!="}
_CMP_AST = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==", ast.NotEq: "!="}
_BIN_AST = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/"}


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` naming the closest of ``choices`` to ``word``, or ``""``."""
    close = difflib.get_close_matches(word, list(choices), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _column(text: str, node: ast.AST) -> int:
    """1-based character column of an ast node (ast counts UTF-8 bytes)."""
    prefix = text.encode("utf-8")[:getattr(node, "col_offset", 0)]
    return len(prefix.decode("utf-8", errors="ignore")) + 1


def _error(text: str, column: int, message: str, where: str) -> GuardError:
    caret = " " * (column - 1) + "^"
    return GuardError(f"column {column}: {message}\n    {text}\n    {caret}", where=where)


def _flat(text: str) -> str:
    """The expression on one line without surrounding blanks; columns count in this text."""
    return text.replace("\n", " ").replace("\r", " ").replace("\t", " ").strip()


MAX_LENGTH = 2000   # characters of one expression
_TOO_DEEP = "found an expression nested too deeply; expected fewer nested parentheses and operators"


def _parse(text: str, where: str) -> ast.expr:
    flat = _flat(text)
    if not flat:
        raise GuardError("found an empty expression; expected a condition such as 'abs(beta1) < B'",
                         where=where)
    if len(flat) > MAX_LENGTH:
        raise GuardError(f"expression too long: found {len(flat)} characters, the limit is {MAX_LENGTH}; "
                         "expected a condition of a few terms (name sub-expressions as parameters)",
                         where=where)
    try:
        return ast.parse(flat, mode="eval").body
    except SyntaxError as exc:
        if not exc.offset:  # the parser ran out of input
            raise _error(flat, len(flat.rstrip()) + 1, "invalid syntax: found the end of the expression; expected "
                                                       "more of it",
                         where) from None
        column = min(exc.offset, len(flat) + 1)
        raise _error(flat, column, f"invalid syntax: found {exc.msg}; expected a Python-style condition",
                     where) from None
    except (RecursionError, MemoryError):
        raise GuardError(_TOO_DEEP, where=where) from None


def referenced_names(text: str, *, where: str) -> frozenset[str]:
    """Names an expression reads (not ``abs``/``min``/``max`` in call position).

    Raises
    ------
    GuardError
        If the text does not parse.
    """
    tree = _parse(text, where)
    called = {id(n.func) for n in ast.walk(tree) if isinstance(n, ast.Call)}
    return frozenset(n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and id(n) not in called)


class _Checker:
    """Translates an allow-listed ``ast`` into the Expr/Cond tree, folding constants."""

    def __init__(self, text: str, where: str, variables: Mapping[str, Variable],
                 constants: Mapping[str, float]) -> None:
        self.text = _flat(text)
        self.where = where
        self.variables = variables
        self.constants = {"pi": math.pi, **constants}

    def fail(self, node: ast.AST, message: str) -> GuardError:
        return _error(self.text, _column(self.text, node), message, self.where)

    def number(self, node: ast.expr) -> Expr:
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise self.fail(node, f"found the constant {node.value!r}; expected a number")
            return self.finite(node, float(node.value))
        if isinstance(node, ast.Name):
            if node.id in self.variables:
                return Var(node.id)
            if node.id in self.constants:
                return Num(float(self.constants[node.id]))
            hint = did_you_mean(node.id, sorted(self.variables) + sorted(self.constants))
            raise self.fail(node, f"unknown name {node.id!r}{hint}; expected a variable or a parameter")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            operand = self.number(node.operand)
            if isinstance(node.op, ast.UAdd):
                return operand
            return self.fold(node, Arith("-", Num(0.0), operand))
        if isinstance(node, ast.BinOp):
            op = _BIN_AST.get(type(node.op))
            if op is None:
                raise self.fail(node, f"found the operator {_source(node.op)!r}; expected + - * /")
            left, right = self.number(node.left), self.number(node.right)
            if op == "/":
                if not isinstance(right, Num):
                    raise self.fail(node.right, "found a divisor that is not a constant; expected numbers, "
                                                "parameters or pi")
                if right.value == 0.0:
                    raise self.fail(node.right, "division by zero: found a divisor of 0; expected a nonzero constant")
            return self.fold(node, Arith(op, left, right))
        if isinstance(node, ast.Call):
            return self.call(node)
        if isinstance(node, (ast.Compare, ast.BoolOp)) or (
                isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not)):
            raise self.fail(node, "expected a number, found a condition")
        raise self.fail(node, f"found {_describe(node)}, which is not allowed; expected {_ALLOWED}")

    def call(self, node: ast.Call) -> Expr:
        name = node.func.id if isinstance(node.func, ast.Name) else None
        if name not in FUNCTIONS:
            shown = name if name is not None else _describe(node.func)
            raise self.fail(node, f"found the function {shown!r}; expected abs, min or max")
        if node.keywords:
            raise self.fail(node.keywords[0].value, f"found a keyword argument to {name}(); expected positional "
                                                    "arguments")
        if name == "abs" and len(node.args) != 1:
            raise self.fail(node, f"abs() takes 1 argument: found {len(node.args)}, expected 1")
        if name != "abs" and len(node.args) < 2:
            raise self.fail(node, f"{name}() takes at least 2 arguments: found {len(node.args)}, expected 2 or more")
        starred = [a for a in node.args if isinstance(a, ast.Starred)]
        if starred:
            raise self.fail(starred[0], f"found {_describe(starred[0])}, which is not allowed; expected plain "
                                        "arguments")
        return self.fold(node, Call(name, tuple(self.number(a) for a in node.args)))

    def fold(self, node: ast.AST, expr: Arith | Call) -> Expr:
        parts = (expr.left, expr.right) if isinstance(expr, Arith) else expr.args
        if not all(isinstance(p, Num) for p in parts):
            return expr
        return self.finite(node, evaluate_number(expr, {}))

    def finite(self, node: ast.AST, value: float) -> Num:
        if not math.isfinite(value):
            raise self.fail(node, "found a constant that overflows a float; expected a finite number")
        return Num(value)

    def condition(self, node: ast.expr, negate: bool, tighten: Callable[[Compare], Cond]) -> Cond:
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            return self.condition(node.operand, not negate, tighten)
        if isinstance(node, ast.BoolOp):
            op = "and" if isinstance(node.op, ast.And) else "or"
            if negate:
                op = "or" if op == "and" else "and"
            return junction(op, [self.condition(v, negate, tighten) for v in node.values])
        if isinstance(node, ast.Compare):
            parts = []
            left = self.number(node.left)
            for op_node, right_node in zip(node.ops, node.comparators):
                relation = _CMP_AST.get(type(op_node))
                if relation is None:
                    raise self.fail(right_node, f"found the comparison {_source(op_node)!r}; "
                                                "expected < <= > >= == !=")
                right = self.number(right_node)
                parts.append(tighten(Compare(_NEGATE[relation] if negate else relation, left, right)))
                left = right
            return junction("or" if negate else "and", parts)
        if isinstance(node, ast.Constant) and isinstance(node.value, bool):
            raise self.fail(node, f"found the constant {node.value}; expected a comparison")
        self.number(node)  # a part that is not allowed reports itself first
        raise self.fail(node, "expected a condition (a comparison), found a number")


def _source(op: ast.AST) -> str:
    names = {ast.Pow: "**", ast.Mod: "%", ast.FloorDiv: "//", ast.MatMult: "@", ast.BitAnd: "&",
             ast.BitOr: "|", ast.BitXor: "^", ast.LShift: "<<", ast.RShift: ">>", ast.In: "in",
             ast.NotIn: "not in", ast.Is: "is", ast.IsNot: "is not"}
    return names.get(type(op), type(op).__name__)


def _describe(node: ast.AST) -> str:
    kinds = {ast.Attribute: "attribute access", ast.Subscript: "indexing", ast.Lambda: "lambda",
             ast.IfExp: "a conditional expression", ast.List: "a list", ast.Tuple: "a tuple",
             ast.Dict: "a dict", ast.Set: "a set", ast.Starred: "unpacking",
             ast.NamedExpr: "assignment", ast.JoinedStr: "an f-string"}
    return kinds.get(type(node), type(node).__name__)


def _tightener(hysteresis: float | Mapping[str, float],
               variables: Mapping[str, Variable]) -> Callable[[Compare], Cond]:
    """Hysteresis: ``l < r`` becomes ``l < r - h``, ``l >= r`` becomes ``l >= r + h``."""

    def tighten(cmp: Compare) -> Cond:
        if isinstance(hysteresis, Mapping):
            units = {variables[v].unit for v in cond_variables(cmp)}
            h = max((hysteresis[u] for u in units if u in hysteresis), default=0.0)
        else:
            h = float(hysteresis)
        op, left, right = cmp.op, cmp.left, cmp.right
        if isinstance(left, Num) and not isinstance(right, Num):
            op, left, right = _MIRROR[op], right, left
        if h and op in ("<", "<=", ">", ">="):
            shift = -h if op in ("<", "<=") else h
            right = Num(right.value + shift) if isinstance(right, Num) else Arith("+", right, Num(shift))
        if isinstance(left, Num) and isinstance(right, Num):
            return Truth(CMP[op](left.value, right.value))
        return Compare(op, left, right)

    return tighten


def _checked(text: str, where: str, variables: Mapping[str, Variable], constants: Mapping[str, float],
             build: Callable[[_Checker, ast.expr], Any]) -> Any:
    """``build(checker, parsed text)``, a too deep expression reported as a GuardError."""
    checker = _Checker(text, where, variables, constants)
    try:
        return build(checker, _parse(text, where))
    except RecursionError:
        raise GuardError(_TOO_DEEP, where=where) from None


def compile_guard(text: str, *, where: str, variables: Mapping[str, Variable],
                  constants: Mapping[str, float],
                  hysteresis: float | Mapping[str, float] = 0.0) -> Guard:
    """Check and compile a guard expression.

    Parameters
    ----------
    text : str
        The expression (``"abs(beta1) < B and abs(eta12) >= n"``).
    where : str
        Location for error messages (``file:line: transitions[3].guard``).
    variables : mapping of str to Variable
        Names the guard may read at run time.
    constants : mapping of str to float
        Resolved parameters, bound now.
    hysteresis : float or mapping of unit to float
        Tightening of every inequality (by unit: only those that read a
        variable of that unit).

    Returns
    -------
    Guard
        Callable on a valuation; ``guard.tree`` is the checked tree.

    Raises
    ------
    GuardError
        Naming ``where`` and the column of the offending part.

    Examples
    --------
    >>> from automata.model import Variable
    >>> g = compile_guard("abs(x) < B", where="guard", constants={"B": 1.0},
    ...                   variables={"x": Variable("x", "rad", -3.0, 3.0)}, hysteresis=0.1)
    >>> g({"x": 0.85}), g({"x": 0.95})
    (True, False)
    """
    tighten = _tightener(hysteresis, variables)
    tree = _checked(text, where, variables, constants, lambda c, node: c.condition(node, False, tighten))
    try:
        evaluate = closure(tree)
    except RecursionError:
        raise GuardError(_TOO_DEEP, where=where) from None
    return Guard(text=text, where=where, variables=cond_variables(tree),
                 evaluate=evaluate, hysteresis=hysteresis, tree=tree)


def constant_value(text: str, *, where: str, constants: Mapping[str, float]) -> float:
    """Value of a constant expression over ``constants`` and ``pi`` (parameter values).

    Raises
    ------
    GuardError
        If the text reads unknown names, is a condition, or uses anything not allowed.
    """
    # With no variables every subtree folds, so the checked tree is one Num.
    return _checked(text, where, {}, constants, lambda c, node: c.number(node)).value


