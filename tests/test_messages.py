"""Every located error says where, what was found and what was expected.

An AST scan of the four packages collects each ``raise`` of a project error
(:mod:`automata.errors`, :class:`hybrid.supervisor.InputError`) and of the
readers' ``fail`` helpers, with the message as written in the source (literal,
f-string or concatenation; interpolations shown as ``{...}``). Each must be
located — a ``where=`` (or a helper that supplies one) — and each message must
carry a *found* half (the word "found", or an "unknown NAME {value}" that names
it) and an *expected* half ("expected", "the limit is", "did you mean").
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("automata", "hybrid", "verify", "hybridctl")
ERRORS = {"HybridctlError", "SpecError", "GuardError", "TrajectoryError", "SimulationError",
          "VerificationError", "CampaignError", "InputError"}
HELPERS = {"fail", "_error"}                 # functions that build a located project error
MESSAGE_PARAMETERS = ("message",)
FOUND = re.compile(r"\bfound\b|\bunknown\b[^;]*\{")
EXPECTED = re.compile(r"\bexpected\b|\bthe limit is\b|\bdid you mean\b")


def _text(node: ast.AST, constants: dict[str, ast.AST]) -> str | None:
    """The message as written: a literal, an f-string, a module constant or a concatenation of them."""
    if isinstance(node, ast.Name) and node.id in constants:
        return _text(constants[node.id], constants)
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        return "".join(v.value if isinstance(v, ast.Constant) else "{" + ast.unparse(v.value) + "}"
                       for v in node.values)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = _text(node.left, constants), _text(node.right, constants)
        return None if left is None or right is None else left + right
    return None


def _message_index(tree: ast.Module, name: str) -> int | None:
    """Position of the message among the arguments of helper ``name`` defined in ``tree``."""
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef) and node.name == name:
            names = [a.arg for a in node.args.args if a.arg != "self"]
            for wanted in MESSAGE_PARAMETERS:
                if wanted in names:
                    return names.index(wanted)
    return None


def _passes_on(call: ast.Call, handlers: list[ast.ExceptHandler]) -> bool:
    """Whether the message interpolates the project error caught by an enclosing handler
    (whose own message already says what was found and expected)."""
    caught = {h.name for h in handlers if h.name and {ast.unparse(n).rsplit(".", 1)[-1] for n in
              (h.type.elts if isinstance(h.type, ast.Tuple) else [h.type])} <= ERRORS}
    return any(isinstance(n, ast.Name) and n.id in caught for n in ast.walk(call))


def _handlers(tree: ast.Module) -> dict[int, list[ast.ExceptHandler]]:
    """For each node (by id), the except handlers that enclose it."""
    out: dict[int, list[ast.ExceptHandler]] = {}

    def visit(node: ast.AST, inside: list[ast.ExceptHandler]) -> None:
        out[id(node)] = inside
        for child in ast.iter_child_nodes(node):
            visit(child, inside + [node] if isinstance(node, ast.ExceptHandler) else inside)

    visit(tree, [])
    return out


def _raises():
    """``(place, message or None, located)`` of every project error raised in the packages."""
    out = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            enclosing = _handlers(tree)
            constants = {t.id: n.value for n in tree.body if isinstance(n, ast.Assign)
                         for t in n.targets if isinstance(t, ast.Name)}
            for node in ast.walk(tree):
                if not (isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call)):
                    continue
                call = node.exc
                name = ast.unparse(call.func).rsplit(".", 1)[-1]
                place = f"{path.relative_to(ROOT)}:{node.lineno}"
                if name in ERRORS:
                    index, located = 0, any(k.arg == "where" for k in call.keywords)
                elif name in HELPERS:
                    index, located = _message_index(tree, name), True
                    if index is None:
                        continue
                else:
                    continue
                keyword = [k.value for k in call.keywords if k.arg in MESSAGE_PARAMETERS]
                argument = keyword[0] if keyword else call.args[index] if index < len(call.args) else None
                message = None if argument is None else _text(argument, constants)
                if message is not None and _passes_on(call, enclosing[id(node)]):
                    message = "(passes on the caught error: found, expected)"
                out.append((place, message, located))
    return out


RAISES = _raises()


def test_each_error_is_located():
    assert [place for place, _, located in RAISES if not located] == []


def test_the_scan_finds_the_messages():
    assert len(RAISES) > 250
    assert sum(message is not None for _, message, _ in RAISES) > 0.9 * len(RAISES)


@pytest.mark.parametrize(("place", "message", "located"), [r for r in RAISES if r[1] is not None],
                         ids=[r[0] for r in RAISES if r[1] is not None])
def test_each_message_says_found_and_expected(place, message, located):
    assert FOUND.search(message), f"{place}: no 'found' half in {message!r}"
    assert EXPECTED.search(message), f"{place}: no 'expected' half in {message!r}"
