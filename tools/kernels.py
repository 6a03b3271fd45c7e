"""The compiled kernels of the generated functions: ``automata/_kernels.pyx``.

``python -m tools.kernels [--write]``

Records the shape (:func:`automata.kernels.shape_of`) of every function the tick path
generates while the default spec runs every shipped trajectory on both plants (as the trace
digests do), with and without the simulator's realism, and the verifier's nominal run; writes per
shape a Cython class: the same source, its float locals ``cdef double`` (:func:`float_locals`), the
slots and float names C fields, ``cos``/``sin``/``sqrt``/``atan2`` the libm functions with Python's
domain errors, ``%`` Python's float remainder and ``**`` Python's float power (:data:`PRELUDE`); a
generator declares what it knows of its inputs with ``name: float`` (no value, no code in Python).
Without ``--write`` it exits 1 when the file differs from what it would write (a template changed:
rewrite and commit it).
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import copy
import difflib
import functools
import math
import random
import re
import struct
import sys
import warnings
from pathlib import Path

from automata import kernels

ROOT = Path(__file__).resolve().parent.parent
FILE = ROOT / "automata" / "_kernels.pyx"

PRELUDE = '''\
# cython: language_level=3, binding=True, annotation_typing=False, auto_pickle=False
"""Written by ``python -m tools.kernels --write`` from the shapes of the generated functions
(automata/kernels.py): do not edit."""

import math

from libc.math cimport atan2 as c_atan2, copysign, cos as c_cos, fmod, isnan
from libc.math cimport sin as c_sin, sqrt as c_sqrt

cdef object _hypot = math.hypot


cdef inline double _cos(double x) except? -2.0:
    cdef double r = c_cos(x)
    if isnan(r) and not isnan(x):
        raise ValueError("math domain error")
    return r


cdef inline double _sin(double x) except? -2.0:
    cdef double r = c_sin(x)
    if isnan(r) and not isnan(x):
        raise ValueError("math domain error")
    return r


cdef inline double _sqrt(double x) except? -2.0:
    cdef double r = c_sqrt(x)
    if isnan(r) and not isnan(x):
        raise ValueError("math domain error")
    return r


cdef inline double _atan2(double y, double x):
    return c_atan2(y, x)


cdef inline double _pypow(double x, double y) except? -1.0:
    """Python's float power, boxed: a C compiler turns ``pow(x, 2.0)`` into ``x * x``, which libm's
    ``pow`` (what Python calls) need not equal in the last bit."""
    cdef object base = x, exponent = y
    return base ** exponent


cdef inline double _pymod(double vx, double wx) except? -1.0:
    """Python's float remainder (the sign of the divisor, a zero remainder signed as the divisor)."""
    cdef double mod
    if wx == 0.0:
        raise ZeroDivisionError("float modulo")
    mod = fmod(vx, wx)
    if mod:
        if (wx < 0) != (mod < 0):
            mod += wx
    else:
        mod = copysign(0.0, wx)
    return mod

'''

#: The kinds of :data:`automata.kernels.LIBM` called in C, and ``math.hypot`` (a Python call, a float).
_C_CALLS = {"cos": "_cos", "sin": "_sin", "sqrt": "_sqrt", "atan2": "_atan2"}
_ARITHMETIC = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Mod, ast.Pow)
_REFUSED = (ast.FloorDiv, ast.MatMult, ast.LShift, ast.RShift, ast.BitAnd, ast.BitOr, ast.BitXor,
            ast.Lambda, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Yield, ast.YieldFrom,
            ast.Await, ast.Global, ast.Nonlocal, ast.Try, ast.With, ast.NamedExpr, ast.Starred)
_SCOPES = (ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)


class _Typing:
    """Which locals of a function are floats: every assignment a float expression (:meth:`is_float`)."""

    def __init__(self, function: ast.FunctionDef, kinds: dict[str, str]) -> None:
        self.kinds = kinds
        #: the names the generator declares floats (``name: float``, no value): what it knows of its inputs
        self.declared = {n.target.id for n in ast.walk(function) if isinstance(n, ast.AnnAssign)
                         and n.value is None and isinstance(n.target, ast.Name)
                         and isinstance(n.annotation, ast.Name) and n.annotation.id == "float"}
        params = {a.arg for a in ast.walk(function.args) if isinstance(a, ast.arg)}
        self.parameters = params & self.declared
        scoped = {n.id for c in ast.walk(function) if isinstance(c, _SCOPES) for g in c.generators
                  for n in ast.walk(g.target) if isinstance(n, ast.Name)}
        looped = {n.id for f in ast.walk(function) if isinstance(f, ast.For)
                  for n in ast.walk(f.target) if isinstance(n, ast.Name)}
        self.pairs = list(_assignments(function))
        names = {name for name, _ in self.pairs}
        # read from a sequence (unpacked, or at a constant index): a float only where it is read as one,
        # and never as something else
        unknown = {name for name, value in self.pairs if value is None or isinstance(value, ast.Subscript)}
        parents = {id(child): node for node in ast.walk(function) for child in ast.iter_child_nodes(node)}
        reads = [(n, parents.get(id(n))) for n in ast.walk(function)
                 if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)]
        self.floats = (names | self.declared) - params - scoped - looped
        changed = True
        while changed:
            changed = False
            for name, value in self.pairs:
                if name in self.floats and name not in self.declared and not self.is_float(value):
                    self.floats.discard(name)
                    changed = True
            read_as_float = {node.id for node, parent in reads if self._float_use(node, parent)} | {
                node.target.id for node in ast.walk(function) if isinstance(node, ast.AugAssign)
                and isinstance(node.target, ast.Name) and isinstance(node.op, _ARITHMETIC)}
            for name in unknown - self.declared:
                if name in self.floats and (name not in read_as_float or any(
                        node.id == name and self._object_use(node, parent) for node, parent in reads)):
                    self.floats.discard(name)
                    changed = True

    def _float_use(self, node: ast.Name, parent: ast.AST | None) -> bool:
        """Whether ``node`` is read as a float: an operand of arithmetic, of a float call or of a comparison
        of floats, a branch of a conditional, assigned to float names."""
        if isinstance(parent, ast.BinOp):
            return isinstance(parent.op, _ARITHMETIC)
        if isinstance(parent, ast.UnaryOp):
            return isinstance(parent.op, (ast.USub, ast.UAdd))
        if isinstance(parent, ast.IfExp):
            return parent.test is not node
        if isinstance(parent, ast.Compare):
            return all(self.is_float(o) for o in (parent.left, *parent.comparators))
        if isinstance(parent, ast.Call):
            return parent.func is not node and self.is_float(parent)
        if isinstance(parent, ast.Assign):
            return all(isinstance(t, ast.Name) and t.id in self.floats for t in parent.targets)
        return False

    def _object_use(self, node: ast.Name, parent: ast.AST | None) -> bool:
        """Whether ``node`` is read as something else than a float: indexed, called, an attribute's
        owner, iterated, a truth value, compared with a non-float, or assigned to a name that is not a
        float (an argument of a call, returned or put in a display: either)."""
        if isinstance(parent, (ast.Subscript, ast.Attribute, ast.comprehension, ast.For, ast.BoolOp,
                               ast.If, ast.While)):
            return not (isinstance(parent, ast.Subscript) and parent.slice is node)
        if isinstance(parent, ast.UnaryOp):
            return isinstance(parent.op, ast.Not)
        if isinstance(parent, ast.IfExp):
            return parent.test is node
        if isinstance(parent, ast.Compare):
            return not all(self.is_float(o) for o in (parent.left, *parent.comparators))
        if isinstance(parent, ast.Call):
            return parent.func is node
        if isinstance(parent, ast.Assign):
            return not all(isinstance(t, ast.Name) and t.id in self.floats for t in parent.targets)
        return False

    def _numeric(self, node: ast.AST) -> bool:
        return self.is_float(node) or (isinstance(node, ast.Constant) and type(node.value) is int)

    def is_float(self, node: ast.AST | None) -> bool:
        """Whether ``node`` is a float expression: a slot, a float name or local, an element of a sequence at
        a constant index, arithmetic, a conditional of two floats, a libm call or ``math.hypot``,
        ``abs``, ``min``, ``max`` of floats."""
        if node is None:                                  # an unpacked element: the sequence's float
            return True
        if isinstance(node, ast.Name):
            return (node.id in self.floats or node.id in self.parameters
                    or (node.id.startswith("_k") and node.id[2:].isdigit())
                    or self.kinds.get(node.id) == "double")
        if isinstance(node, ast.Constant):
            return type(node.value) is float
        if isinstance(node, ast.Subscript):
            index = node.slice
            return isinstance(index, ast.Constant) and type(index.value) is int
        if isinstance(node, ast.BinOp):
            return (isinstance(node.op, _ARITHMETIC) and self._numeric(node.left) and self._numeric(node.right)
                    and (self.is_float(node.left) or self.is_float(node.right)))
        if isinstance(node, ast.UnaryOp):
            return isinstance(node.op, (ast.USub, ast.UAdd)) and self.is_float(node.operand)
        if isinstance(node, ast.IfExp):
            return self.is_float(node.body) and self.is_float(node.orelse)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords and node.args:
            name = node.func.id
            floats = all(self.is_float(a) for a in node.args)
            if name in ("abs", "min", "max") and name not in self.kinds:
                return floats and (name != "abs" or len(node.args) == 1) and (name == "abs" or len(node.args) > 1)
            return floats and self.kinds.get(name) in (*_C_CALLS, "hypot")
        return False


def _assignments(function: ast.FunctionDef):
    """``(name, value)`` of every binding of a local name outside comprehensions; ``value`` None for an
    element unpacked from a sequence that is not a tuple display."""
    for node in ast.walk(function):
        if isinstance(node, ast.Assign):
            for target in node.targets:
                yield from _bound(target, node.value)
        elif isinstance(node, ast.AugAssign) and isinstance(node.target, ast.Name):
            yield node.target.id, ast.BinOp(ast.Name(node.target.id, ast.Load()), node.op, node.value)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            yield node.target.id, node.value


def _bound(target: ast.AST, value: ast.AST | None):
    if isinstance(target, ast.Name):
        yield target.id, value
    elif isinstance(target, (ast.Tuple, ast.List)):
        if isinstance(value, (ast.Tuple, ast.List)) and len(value.elts) == len(target.elts):
            for t, v in zip(target.elts, value.elts):
                yield from _bound(t, v)
        else:
            for t in target.elts:
                yield from _bound(t, None)


class _Emit(ast.NodeTransformer):
    """The function's tree as a kernel method's: slots and float names to fields, object names to fields,
    libm calls to C, float ``%`` to :data:`PRELUDE`'s ``_pymod``."""

    def __init__(self, typing: _Typing, fields: dict[str, str]) -> None:
        self.typing, self.fields = typing, fields

    def visit_Name(self, node: ast.Name) -> ast.AST:
        kind = self.typing.kinds.get(node.id)
        if kind in _C_CALLS and isinstance(node.ctx, ast.Load):     # not a float call: the Python function
            return ast.copy_location(ast.Attribute(ast.Name("math", ast.Load()), kind, ast.Load()), node)
        field = self.fields.get(node.id)
        if field is None or not isinstance(node.ctx, ast.Load):
            return node
        return ast.copy_location(ast.Attribute(ast.Name("self", ast.Load()), field, ast.Load()), node)

    def visit_Call(self, node: ast.Call) -> ast.AST:
        callee = node.func.id if isinstance(node.func, ast.Name) else None
        kind = self.typing.kinds.get(callee or "")
        float_call = self.typing.is_float(node)
        self.generic_visit(node)
        if float_call and kind in _C_CALLS:
            node.func = ast.Name(_C_CALLS[kind], ast.Load())
        elif float_call and kind == "hypot":
            node.func = ast.Name("_hypot", ast.Load())
        return node

    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        helper = {ast.Mod: "_pymod", ast.Pow: "_pypow"}.get(type(node.op)) if self.typing.is_float(node) else None
        self.generic_visit(node)
        if helper:
            return ast.copy_location(ast.Call(ast.Name(helper, ast.Load()), [node.left, node.right], []), node)
        return node

    def visit_AnnAssign(self, node: ast.AnnAssign) -> ast.AST | None:
        return None if node.value is None else self.generic_visit(node)     # a declaration: the cdef line


def _hypot_kind(shape: kernels.Shape) -> dict[str, str]:
    """The shape's kinds, ``math.hypot`` named ``"hypot"`` (an object the kernel calls as a float)."""
    kinds = dict(shape.kinds)
    for (name, _), value in zip([k for k in shape.kinds if k[1] == "object"], shape.objects):
        if value is math.hypot:
            kinds[name] = "hypot"
    return kinds


def emit(shape: kernels.Shape) -> str | None:
    """The Cython class of one shape, or None when the shape has a construct a kernel does not type
    (``//``, nested functions, ...): it stays the generated Python function."""
    (function,) = ast.parse(shape.text).body
    slots = {n.id for n in ast.walk(function) if isinstance(n, ast.Name) and re.fullmatch(r"_k\d+", n.id)}
    literals = len(shape.constants) - sum(1 for _, k in shape.kinds if k == "double")
    if slots != {f"_k{i}" for i in range(literals)} or "_k" in "".join(
            n.value for n in ast.walk(function) if isinstance(n, ast.Constant) and isinstance(n.value, str)):
        return None                                 # a literal in a string, or a name like a slot: Python
    if not isinstance(function, ast.FunctionDef) or any(isinstance(n, _REFUSED) for n in ast.walk(function)
                                                        if n is not function):
        return None
    kinds = _hypot_kind(shape)
    typing = _Typing(function, kinds)
    fields = {f"_k{i}": f"_k{i}" for i in range(literals)}
    doubles = [name for name, kind in shape.kinds if kind == "double"]
    objects = [name for name, kind in shape.kinds if kind == "object"]
    fields.update({name: f"_k{literals + j}" for j, name in enumerate(doubles)})
    fields.update({name: f"_o{j}" for j, name in enumerate(objects)})
    method = _Emit(typing, fields).visit(ast.parse(ast.unparse(function)).body[0])
    method.args.args.insert(0, ast.arg("self"))
    for arg in method.args.args + method.args.kwonlyargs:
        if arg.arg in typing.parameters:
            arg.annotation = ast.Name("double", ast.Load())           # a declared float parameter
    lines = ast.unparse(method).splitlines()
    lines[0] = re.sub(r"(\w+): double", r"double \1", lines[0])
    declared = sorted(typing.floats)
    body = [lines[0]] + ([f"    cdef double {', '.join(declared)}"] if declared else []) + lines[1:]
    names = [f"_k{i}" for i in range(len(shape.constants))]
    out = [f"cdef class K{shape.key}:", f'    """The kernel of ``{function.name}`` (shape {shape.key})."""']
    if names:
        out.append(f"    cdef double {', '.join(names)}")
    if objects:
        out.append(f"    cdef object {', '.join(f'_o{j}' for j in range(len(objects)))}")
    out.append("")
    out.append("    def __init__(self, constants, objects):")
    out += [f"        self.{n} = constants[{i}]" for i, n in enumerate(names)]
    out += [f"        self._o{j} = objects[{j}]" for j in range(len(objects))]
    if not names and not objects:
        out.append("        pass")
    out.append("")
    out += [f"    {line}" for line in body]
    return "\n".join(out) + "\n"


@contextlib.contextmanager
def recording():
    """Collect the shape of every function :func:`automata.kernels.compile_function` generates."""
    shapes: dict[str, kernels.Shape] = {}
    original = kernels.kernel

    def record(source, namespace):
        shape = kernels.shape_of(source, namespace)
        if shape is not None:
            shapes.setdefault(shape.key, shape)
        return None

    kernels.kernel = record
    try:
        yield shapes
    finally:
        kernels.kernel = original


def workload() -> None:
    """Generate what the tick path generates: the default spec on every shipped trajectory, both plants,
    with the spec's realism and without, and the verifier's nominal run."""
    from automata import load_spec
    from hybrid.plan.format import load_trajectory
    from hybrid.sim.simulator import simulate
    from verify.run import nominal_run

    spec = load_spec(ROOT / "specs" / "field_robot.yaml")
    for path in sorted((ROOT / "specs" / "trajectories").glob("*.yaml")):
        plan = load_trajectory(path)
        for plant in ("kinematic", "dynamic"):
            simulate(spec, plan, plant=plant)
            nominal_run(spec, plan, plant=plant)


#: The values each float of a checked call is replaced by, one at a time (:func:`compare`).
EDGES = (0.0, -0.0, 1e-300, -5e-324, 1e300, math.inf, -math.inf, math.nan)


def _same(a, b) -> bool:
    """Whether two results are the same bit for bit: floats by their bits (one NaN is another), sequences
    and dicts item by item, partial calls by function and arguments, other objects by type and attributes,
    exceptions by type."""
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        return struct.pack("<d", a) == struct.pack("<d", b) or (a != a and b != b)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(map(_same, a, b))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, BaseException):
        return True
    if isinstance(a, functools.partial):
        return a.func == b.func and _same(a.args, b.args) and _same(a.keywords, b.keywords)
    if hasattr(a, "__dict__") and not callable(a):
        return _same(vars(a), vars(b))
    return a == b


def _outcome(function, args, keywords):
    try:
        return function(*args, **keywords)
    except Exception as error:                          # the same exception type is the same outcome
        return error


def _replaced(sequence, j, edge):
    changed = list(sequence)
    changed[j] = edge
    return type(sequence)(changed) if isinstance(sequence, tuple) else changed


def _edges(args):
    """``args`` with one float argument, or one float of a list or tuple argument, of a list or tuple
    attribute of an argument or of a dict argument (a guard's valuation), replaced by each of
    :data:`EDGES`."""
    for i, arg in enumerate(args):
        if type(arg) is float:
            for edge in EDGES:
                yield args[:i] + (edge,) + args[i + 1:]
            continue
        if isinstance(arg, dict):
            for key in [key for key, item in arg.items() if type(item) is float]:
                for edge in EDGES:
                    yield args[:i] + ({**arg, key: edge},) + args[i + 1:]
            continue
        places = [(None, arg)] if isinstance(arg, (list, tuple)) else [
            (name, value) for name, value in getattr(arg, "__dict__", {}).items() if isinstance(value, (list, tuple))]
        for name, sequence in places:
            for j, item in enumerate(sequence):
                if type(item) is not float:
                    continue
                for edge in EDGES:
                    if name is None:
                        changed = _replaced(sequence, j, edge)
                    else:
                        changed = copy.copy(arg)
                        vars(changed)[name] = _replaced(sequence, j, edge)
                    yield args[:i] + (changed,) + args[i + 1:]


def _shaken(args, rng: random.Random):
    """``args`` with every float argument and every float of a list or tuple argument scaled by its own
    random factor in [0.5, 1.5] (the neighbourhood of a call: where a last bit may differ)."""
    def shake(value):
        if type(value) is float:
            return value * rng.uniform(0.5, 1.5)
        if isinstance(value, (list, tuple)):
            return type(value)(map(shake, value))
        return value

    return tuple(map(shake, args))


def compare(edge_calls: int = 2, run=None, shaken: int = 3000) -> dict[str, dict]:
    """Run :func:`workload` (or ``run()``) in this interpreter with every kernel called beside its generated
    Python function on the same arguments; the first ``edge_calls`` calls of each also with each float
    replaced by :data:`EDGES`, and the first also ``shaken`` times with its floats scaled at random
    (seeded; a C compiler's rewrite of a libm call, ``pow(x, 2.0)`` into ``x * x``, differs in the last
    bit once in about a thousand). Per kernel key: its name, the calls compared, and the mismatches
    (the first few, as text). The loop goes on with the Python function's results."""
    found: dict[str, dict] = {}
    original = kernels.kernel
    rng = random.Random(0)

    def checking(source, namespace):
        fast = original(source, namespace)
        if fast is None:
            return None
        name = source[4:source.index("(")]
        scope = dict(namespace)
        exec(compile(source, f"<{name}>", "exec"), scope)
        slow = scope[name]
        shape = kernels.shape_of(source, namespace)
        entry = found.setdefault(shape.key, {"name": name, "calls": 0, "edges": 0, "mismatches": []})

        def both(*args, **keywords):
            cases = [args] + (list(_edges(args)) if entry["calls"] < edge_calls else [])
            if entry["calls"] == 0:
                cases += [_shaken(args, rng) for _ in range(shaken)]
            entry["calls"] += 1
            entry["edges"] += len(cases) - 1
            for case in cases:
                with warnings.catch_warnings():              # an edge value's numpy fallback warns
                    warnings.simplefilter("ignore", RuntimeWarning)
                    expected, got = _outcome(slow, case, keywords), _outcome(fast, case, keywords)
                if not _same(expected, got) and len(entry["mismatches"]) < 3:
                    entry["mismatches"].append(f"{name}{case!r}: {expected!r} != {got!r}")
            return slow(*args, **keywords)

        return both

    kernels.kernel = checking
    try:
        (run or workload)()
    finally:
        kernels.kernel = original
    return found


def _name(shape: kernels.Shape) -> str:
    return shape.text[4:shape.text.index("(")]


def source() -> str:
    """The text of ``_kernels.pyx``: :data:`PRELUDE`, a class per shape of :func:`workload`, the table."""
    with recording() as shapes:
        workload()
    classes = {key: emit(shape) for key, shape in sorted(shapes.items())}
    table = [f'    "{key}": (K{key}, "{_name(shapes[key])}"),'
             for key, text in classes.items() if text is not None]
    return (PRELUDE + "\n".join(f"\n{text}" for text in classes.values() if text is not None)
            + "\n\nKERNELS = {\n" + "\n".join(table) + "\n}\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.kernels", description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help=f"rewrite {FILE.relative_to(ROOT)}")
    args = parser.parse_args(argv)
    text = source()
    if args.write:
        FILE.write_text(text)
        print(f"wrote {FILE.relative_to(ROOT)}")
        return 0
    old = FILE.read_text() if FILE.exists() else ""
    if old == text:
        print(f"{FILE.relative_to(ROOT)} is current")
        return 0
    sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), text.splitlines(True),
                                               str(FILE), "generated", n=1))
    return 1


if __name__ == "__main__":
    sys.exit(main())
