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

import builtins
import hashlib
import importlib
import math
import re
import types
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
    text : str
        The source, its float literals replaced by the names ``_k0``, ``_k1``, ...
    constants : tuple of float
        The literals, in slot order, then the values of the float names.
    kinds : tuple of (str, str)
        Each free name (a name of the namespace the function reads) and its kind: ``"double"`` (a
        float), a :data:`LIBM` name, or ``"object"``.
    objects : tuple
        The values of the ``"object"`` names, in order.
    """

    key: str
    text: str
    constants: tuple[float, ...]
    kinds: tuple[tuple[str, str], ...]
    objects: tuple


_NUMBER = r"(?:\d+\.\d*(?:e[+-]?\d+)?|\d+e[+-]?\d+)"
#: A float literal as :func:`float_literal` and the formula statements write it, not part of a name or of a
#: longer number; ``(-x)`` is one negative literal (as Python's compiler folds it), so that a sign is a
#: number, not a shape.
_LITERAL = re.compile(rf"\(-({_NUMBER})\)|(?<![\w.])({_NUMBER})(?![\w.])")


@lru_cache(maxsize=1024)
def _slotted(source: str) -> tuple[str, tuple[float, ...]]:
    """``source`` with its float literals replaced by slots, and the literals in slot order."""
    literals: list[float] = []

    def slot(match: re.Match) -> str:
        negative, positive = match.groups()
        literals.append(-float(negative) if negative is not None else float(positive))
        return f"_k{len(literals) - 1}"

    return _LITERAL.sub(slot, source), tuple(literals)


def _names(code: types.CodeType) -> set[str]:
    """The global and attribute names a code object and the code it holds (comprehensions) read."""
    names = set(code.co_names)
    for constant in code.co_consts:
        if isinstance(constant, types.CodeType):
            names |= _names(constant)
    return names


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
    """The shape of the function ``source`` whose free names are looked up in ``namespace``; None where it
    reads a builtin that the namespace's ``__builtins__`` does not give as it is (no kernel: Python's
    ``NameError`` or the namespace's own function)."""
    text, literals = _slotted(source)
    names = _names(compiled(source, f"<{source[4:source.index('(')]}>"))
    sandbox = namespace.get("__builtins__", builtins.__dict__)
    sandbox = vars(sandbox) if isinstance(sandbox, types.ModuleType) else sandbox
    real = builtins.__dict__
    if any(n in real and n not in namespace and sandbox.get(n) is not real[n] for n in names):
        return None
    kinds = tuple((name, _kind(namespace[name])) for name in sorted(names) if name in namespace
                  and not name.startswith("__"))
    floats = tuple(namespace[name] for name, kind in kinds if kind == "double")
    objects = tuple(namespace[name] for name, kind in kinds if kind == "object")
    return Shape(_key(text, kinds), text, literals + floats, kinds, objects)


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
