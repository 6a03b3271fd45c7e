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
        back = _Back(shape.constants).visit(ast.parse(shape.text))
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


def _declared(text: str, name: str = "f") -> list[str]:
    found = re.search(r"cdef double (.*)", text.split(f"def {name}(")[1])
    return found.group(1).split(", ") if found else []


def test_typed_floats_are_the_locals_every_assignment_of_which_is_a_float():
    text = _method("def f(values, out):\n"
                   "    a = values[0]\n"            # an element at a constant index, read as a float
                   "    c = a * 2 + 0.5\n"
                   "    b = None\n"
                   "    b = c\n"                    # also None: an object
                   "    d = out.speed\n"            # an attribute: an object
                   "    e = -c if c > 0.0 else a\n"
                   "    p, q = values\n"            # unpacked from a sequence, read as floats
                   "    r, s = out, a\n"            # a tuple display: element by element
                   "    n = [x * 2.0 for x in values]\n"
                   "    x = 1.0\n"                  # also a comprehension's name: an object
                   "    k = values[a]\n"            # an index that is not a constant: an object
                   "    return a, b, c, d, e, p + q, r, s, n, x, k\n")
    assert _declared(text) == ["a", "c", "e", "p", "q", "s"]


def test_a_name_read_from_a_sequence_is_a_float_only_where_it_is_read_as_one():
    text = _method("def f(table, u):\n"
                   "    knots, end, last, unused, flag, scale = table\n"
                   "    j = bisect_right(knots, u) - 1\n"     # knots: an argument and indexed below
                   "    if last < j:\n"                       # compared with an object (an int)
                   "        j = last\n"                       # and assigned to an object
                   "    if not flag:\n"                       # a truth value
                   "        return knots[j]\n"
                   "    return scale * end, unused\n",        # unused: only returned
                   {"bisect_right": abs})
    assert _declared(text) == ["end", "scale"]


def test_a_declared_float_is_a_typed_local_or_argument_and_no_code():
    text = _method("def f(table, u):\n    u: float\n    s: float\n    s = table[u]\n    return s * u\n")
    assert "def f(self, table, double u):" in text and _declared(text) == ["s"]
    assert "u: float" not in text and "s: float" not in text
    source = "def f(u):\n    u: float\n    return u\n"
    scope: dict = {}
    exec(source, scope)
    assert scope["f"](3) == 3 and type(scope["f"](3)) is int       # Python: a declaration, no conversion


def test_the_kernel_calls_libm_with_python_domain_errors_and_python_remainder():
    namespace = {"cos": math.cos, "sqrt": math.sqrt, "hypot": math.hypot}
    text = _method("def f(v, o):\n    a = v[0] % 6.5\n    b = cos(a) + sqrt(a) + hypot(a, a)\n"
                   "    c = cos(o)\n    return a, b, c, o % 2\n", namespace)
    assert "a = _pymod(v[0], self._k0)" in text
    assert "b = _cos(a) + _sqrt(a) + _hypot(a, a)" in text
    assert "c = math.cos(o)" in text and "o % 2" in text           # an object: Python's call and operator
    assert "raise ValueError(\"math domain error\")" in emitter.PRELUDE


def test_a_float_power_is_python_s():
    text = _method("def f(v):\n    a = v[0] * 1.0\n    return a ** 2, v ** 2\n")
    assert "return (_pypow(a, 2), v ** 2)" in text
    assert "return base ** exponent" in emitter.PRELUDE          # beyond libm's finite range: Python's


@pytest.mark.parametrize("body", ["return x // 2.0", "return (lambda: x)()",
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
