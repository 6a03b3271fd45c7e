"""The compiled kernels of the generated functions (automata/kernels.py, tools/kernels.py): shapes,
the typing of their floats, the binding of constants, and the committed ``_kernels.pyx`` being current.

Whether a compiled kernel gives its Python function's results bit for bit is checked on the installed
build (tests/test_compiled.py), where the kernels exist.
"""

from __future__ import annotations

import ast
import math
import re
import subprocess
import sys

import pytest

from automata import kernels, load_spec
from hybrid.loop import ClosedLoop
from hybrid.plan.format import load_trajectory
from hybrid.robot import kinematics
from tools import kernels as emitter
from tools.kernels import FILE, ROOT

SPEC = ROOT / "specs" / "field_robot.yaml"
PLAN = ROOT / "specs" / "trajectories" / "via_points.yaml"


def generated(spec, plant="kinematic") -> list[tuple[str, dict]]:
    """``(source, namespace)`` of every function a closed loop of ``spec`` generates."""
    seen: list[tuple[str, dict]] = []
    original = kernels.kernel

    def record(source, namespace):
        seen.append((source, dict(namespace)))
        return None

    kernels.kernel = record
    try:
        ClosedLoop(spec, load_trajectory(PLAN), plant=plant)
    finally:
        kernels.kernel = original
    return seen


@pytest.fixture(scope="module")
def default_functions():
    spec = load_spec(SPEC)
    return generated(spec) + generated(spec, "dynamic")


class _Back(ast.NodeTransformer):
    """The slots of a shape replaced by their constants again."""

    def __init__(self, constants):
        self.constants = constants

    def visit_Name(self, node):
        if not re.fullmatch(r"_k\d+", node.id):
            return node
        value = self.constants[int(node.id[2:])]
        if math.copysign(1.0, value) < 0:                  # written (-x): a negated literal
            return ast.UnaryOp(ast.USub(), ast.Constant(-value))
        return ast.Constant(value)


def test_a_shape_with_its_constants_put_back_is_the_source(default_functions):
    assert default_functions
    for source, namespace in default_functions:
        shape = kernels.shape_of(source, namespace)
        assert shape is not None, source
        back = _Back(shape.constants).visit(shape.tree)
        assert ast.dump(back) == ast.dump(ast.parse(source)), source


def test_the_hot_functions_have_the_same_shape_whatever_the_numbers(default_functions):
    text = SPEC.read_text()
    # other numbers, the same structure: the wheel base, the limits, the gains' poles, the rate
    changed = re.sub(r"(?<![\w.])(\d+\.\d+)", lambda m: repr(float(m.group(1)) * 1.25), text)
    assert changed != text
    other = load_spec(changed)
    theirs = generated(other) + generated(other, "dynamic")
    names = {"hold", "law", "measure", "apply"}
    mine = {kernels.shape_of(s, n).key for s, n in default_functions if s[4:s.index("(")] in names}
    shapes = [kernels.shape_of(s, n) for s, n in theirs if s[4:s.index("(")] in names]
    assert len(mine) >= 4
    assert {s.key for s in shapes} == mine
    ours = {kernels.shape_of(s, n).constants for s, n in default_functions}
    assert all(s.constants not in ours for s in shapes if s.constants)     # the numbers did change


def test_a_kernel_is_bound_to_the_literals_then_the_float_names(monkeypatch):
    source = "def f(x):\n    return 1.5 * x + SCALE + len(NAMES)\n"
    namespace = {"SCALE": 0.25, "NAMES": ("a",)}
    shape = kernels.shape_of(source, namespace)
    assert shape.constants == (1.5, 0.25)
    assert shape.kinds == (("NAMES", "object"), ("SCALE", "double")) and shape.objects == (("a",),)

    class Bound:
        def __init__(self, constants, objects):
            self.constants, self.objects = constants, objects

        def f(self, x):
            return self.constants, self.objects, x

    monkeypatch.setattr(kernels, "KERNELS", {shape.key: (Bound, "f")})
    assert kernels.kernel(source, namespace)(3.0) == ((1.5, 0.25), (("a",),), 3.0)
    assert kernels.kernel(source, {"SCALE": 2.0, "NAMES": ()})(1.0)[0] == (1.5, 2.0)   # numbers: not the shape
    assert kernels.kernel(source, {"SCALE": 2, "NAMES": ()}) is None       # an int is another kind of name
    assert kernels.kernel(source, {"NAMES": ()}) is None                   # a name missing: Python's NameError
    assert kernels.kernel(source, {**namespace, "len": len}) is None       # a builtin shadowed
    assert kernels.kernel("def f(x):\n    return 2.5 * x\n", namespace) is None   # no kernel of that shape


def test_the_source_tree_runs_the_generated_python_functions():
    assert kernels.KERNELS == {}
    function = kinematics.compile_function("twice", "x", "return 2.0 * x", {}, "doc")
    assert function.__code__.co_name == "twice" and function(1.5) == 3.0 and function.__doc__ == "doc"


def _method(source: str, namespace: dict | None = None) -> str | None:
    return emitter.emit(kernels.shape_of(source, namespace or {}))


def test_typed_floats_are_the_locals_every_assignment_of_which_is_a_float():
    text = _method("def f(values, out):\n"
                   "    a = values[0]\n"            # an element at a constant index: a float
                   "    b = None\n"
                   "    b = a\n"                    # also None: an object
                   "    c = a * 2 + 0.5\n"
                   "    d = out.speed\n"            # an attribute: an object
                   "    e = -c if c > 0.0 else a\n"
                   "    p, q = values\n"            # unpacked from a sequence: floats
                   "    r, s = out, a\n"            # a tuple display: element by element
                   "    n = [x * 2.0 for x in values]\n"
                   "    x = 1.0\n"                  # also a comprehension's name: an object
                   "    k = values[a]\n"            # an index that is not a constant: an object
                   "    return a, b, c, d, e, p, q, r, s, n, x, k\n")
    declared = re.search(r"cdef double (.*)", text.split("def f(")[1]).group(1).split(", ")
    assert declared == ["a", "c", "e", "p", "q", "s"]


def test_the_kernel_calls_libm_with_python_domain_errors_and_python_remainder():
    namespace = {"cos": math.cos, "sqrt": math.sqrt, "hypot": math.hypot}
    text = _method("def f(v, o):\n    a = v[0] % 6.5\n    b = cos(a) + sqrt(a) + hypot(a, a)\n"
                   "    c = cos(o)\n    return a, b, c, o % 2\n", namespace)
    assert "a = _pymod(v[0], self._k0)" in text
    assert "b = _cos(a) + _sqrt(a) + _hypot(a, a)" in text
    assert "c = math.cos(o)" in text and "o % 2" in text           # an object: Python's call and operator
    assert "raise ValueError(\"math domain error\")" in emitter.PRELUDE


@pytest.mark.parametrize("body", ["return x ** 2.0", "return x // 2.0", "return (lambda: x)()",
                                  "global y\n    return x", "return (y := x)"])
def test_a_construct_the_kernels_do_not_type_stays_python(body):
    assert _method(f"def f(x):\n    {body}\n") is None


def test_the_committed_kernels_are_current():
    # in a process of its own: the loops cache what they generate, and the tool records it as generated
    done = subprocess.run([sys.executable, "-m", "tools.kernels"], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, f"python -m tools.kernels --write\n{done.stdout[-3000:]}{done.stderr[-3000:]}"
    table = re.findall(r'^    "([0-9a-f]{16})": \(K\1, "(\w+)"\),$', FILE.read_text(), re.M)
    assert {name for _, name in table} >= {"hold", "law", "measure", "apply"}
