"""Generated functions and their compiled kernels: the same statements, typed floats.

The tick path's formulas and guards are generated at run time as Python functions
(:func:`compile_function`) with the spec's numbers written in as exact literals
(:func:`float_literal`), each text compiled once (:func:`compiled`). A function's *shape* is
its source with every float literal replaced by a slot (``_k0``, ``_k1``, ...) and its free names
by their kind (:func:`shape_of`): every spec of one
structure generates the same shapes, whatever its numbers. ``automata/_kernels.pyx`` is
written from the shapes of the shipped specs by ``python -m tools.kernels --write`` (the one
definition stays the formula statements): per shape a Cython class whose method is that same
source with its float locals typed as C doubles, the slots and float names as fields; it exists
only in a compiled install (setup.py). :func:`kernel` returns the compiled method bound to a
function's constants, or None: then the generated Python function runs, with the same result bit
for bit (``tests/test_compiled.py`` checks every kernel against it).
"""

from __future__ import annotations

import ast
import builtins
import hashlib
import importlib
import math
from collections.abc import Callable
from functools import lru_cache
from typing import Any, NamedTuple

__all__ = ["Shape", "shape_of", "kernel", "compile_function", "float_literal", "compiled", "LIBM", "KERNELS"]


def _compiled() -> dict[str, tuple[type, str]]:
    """The table of ``_kernels.pyx``: shape key to the kernel class and its method's name; empty where the
    module is not compiled (a pure-Python install)."""
    try:
        return importlib.import_module("automata._kernels").KERNELS
    except ImportError:
        return {}


#: Shape key to ``(kernel class, method name)``, from the compiled ``_kernels`` (empty in a pure install).
KERNELS = _compiled()

#: The math functions a kernel calls in C (libm, with Python's domain errors), by the object the
#: namespace binds: any other callable stays a Python call (``math.hypot`` has its own algorithm).
LIBM = {math.cos: "cos", math.sin: "sin", math.sqrt: "sqrt", math.atan2: "atan2"}


class Shape(NamedTuple):
    """A generated function without its numbers (:func:`shape_of`).

    Parameters
    ----------
    key : str
        Digest of ``text`` and ``kinds``: the kernel's name in ``KERNELS``.
    tree : ast.Module
        The source's tree, float literals replaced by the names ``_k0``, ``_k1``, ...
    constants : tuple of float
        The literals, in slot order, then the values of the float names.
    kinds : tuple of (str, str)
        Each free name and its kind: ``"double"`` (a float), a :data:`LIBM` name, or ``"object"``.
    objects : tuple
        The values of the ``"object"`` names, in order.
    """

    key: str
    tree: ast.Module
    constants: tuple[float, ...]
    kinds: tuple[tuple[str, str], ...]
    objects: tuple


class _Slots(ast.NodeTransformer):
    """Float literals to the names ``_k0``, ``_k1``, ... (in source order), collected in ``values``; a
    negated literal (``(-0.5)``, how :func:`float_literal` writes it) is one
    negative constant, as Python's compiler folds it, so that a sign is a number, not a shape."""

    def __init__(self) -> None:
        self.values: list[float] = []

    def _slot(self, value: float, node: ast.AST) -> ast.AST:
        self.values.append(value)
        return ast.copy_location(ast.Name(f"_k{len(self.values) - 1}", ast.Load()), node)

    def visit_UnaryOp(self, node: ast.UnaryOp) -> ast.AST:
        operand = node.operand
        if isinstance(node.op, ast.USub) and isinstance(operand, ast.Constant) and type(operand.value) is float:
            return self._slot(-operand.value, node)
        return self.generic_visit(node)

    def visit_Constant(self, node: ast.Constant) -> ast.AST:
        return self._slot(node.value, node) if type(node.value) is float else node


@lru_cache(maxsize=1024)
def _abstracted(source: str) -> tuple[str, ast.Module, tuple[float, ...], tuple[str, ...], tuple[str, ...]]:
    """``source`` without its float literals: the text of its shape, its tree, the literals, the free
    names (read, never bound in the function, not builtins; sorted) and the builtins it reads."""
    tree = ast.parse(source)
    (function,) = tree.body
    assert isinstance(function, ast.FunctionDef), source
    bound = {a.arg for a in ast.walk(function.args) if isinstance(a, ast.arg)}
    bound |= {n.id for n in ast.walk(function) if isinstance(n, ast.Name) and not isinstance(n.ctx, ast.Load)}
    read = {n.id for n in ast.walk(function) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}
    free = sorted(name for name in read - bound if not hasattr(builtins, name))
    used = sorted(name for name in read - bound if hasattr(builtins, name))
    slots = _Slots()
    tree = slots.visit(tree)
    return ast.unparse(tree), tree, tuple(slots.values), tuple(free), tuple(used)


@lru_cache(maxsize=1024)
def _key(text: str, kinds: tuple[tuple[str, str], ...]) -> str:
    """The shape's key: a digest of its text and its names' kinds."""
    return hashlib.sha256(f"{text}\n{kinds!r}".encode()).hexdigest()[:16]


def _kind(value: Any) -> str:
    """A free name's kind: ``"double"`` for a float, the libm name of a :data:`LIBM` function, else
    ``"object"`` (by identity: a table is not hashed)."""
    if type(value) is float:
        return "double"
    return _LIBM_BY_ID.get(id(value), "object")


_LIBM_BY_ID = {id(function): name for function, name in LIBM.items()}


def shape_of(source: str, namespace: dict) -> Shape | None:
    """The shape of the function ``source`` whose free names are looked up in ``namespace``; None when
    a name is missing there or shadows a builtin (no kernel: the Python function keeps its lookups)."""
    text, tree, literals, free, used = _abstracted(source)
    if any(name not in namespace for name in free) or any(name in namespace for name in used):
        return None
    kinds = tuple((name, _kind(namespace[name])) for name in free)
    key = _key(text, kinds)
    floats = tuple(namespace[name] for name, kind in kinds if kind == "double")
    objects = tuple(namespace[name] for name, kind in kinds if kind == "object")
    return Shape(key, tree, literals + floats, kinds, objects)


def kernel(source: str, namespace: dict) -> Callable | None:
    """The compiled kernel of the function ``source`` (free names from ``namespace``) bound to its
    constants, or None when this install has none for its shape (a pure-Python install, or a spec
    of another structure than the shipped ones)."""
    if not KERNELS:
        return None
    shape = shape_of(source, namespace)
    entry = None if shape is None else KERNELS.get(shape.key)
    if shape is None or entry is None:
        return None
    cls, name = entry
    return getattr(cls(shape.constants, shape.objects), name)


@lru_cache(maxsize=4096)
def compiled(source: str, filename: str):
    """The code object of the Python module ``source`` (``compile(source, filename, "exec")``), compiled
    once per distinct text: generated functions of equal source (every supervisor of a spec builds the
    same ones) share it, and ``exec`` of it in a fresh namespace makes the function."""
    return compile(source, filename, "exec")


def compile_function(name: str, parameters: str, body: str, namespace: dict, doc: str | None = None):
    """A function ``name(parameters)`` generated from the statements ``body`` (its last one a ``return``),
    its free names looked up in ``namespace``: formula statements spliced into one function, without
    calls between them (the tick path). In a compiled install, the function is its compiled kernel when
    there is one for its shape (:func:`kernel`): the same statements, typed floats, the same results."""
    lines = "".join(f"    {line}\n" for line in body.splitlines())
    source = f"def {name}({parameters}):\n{lines}"
    compiled_kernel = kernel(source, namespace)
    if compiled_kernel is not None:
        return compiled_kernel
    scope = dict(namespace)
    exec(compiled(source, f"<{name}>"), scope)      # compiled once per text
    function = scope[name]
    function.__doc__ = doc
    return function


def float_literal(value: float) -> str:
    """Python source of the float ``value`` exactly (``repr`` round-trips; parenthesized when negative,
    ``1e999``, ``(-1e999)``, ``(1e999 - 1e999)`` when not finite, which the compiler folds to constants): a
    constant bound into :func:`compile_function` code."""
    value = float(value)
    if not math.isfinite(value):                # folded to a constant by the compiler (no call per evaluation)
        return "(1e999 - 1e999)" if math.isnan(value) else "1e999" if value > 0 else "(-1e999)"
    text = repr(value)
    return f"({text})" if text.startswith("-") else text
