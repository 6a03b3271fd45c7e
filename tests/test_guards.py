"""Guard compiler: allow-list, located errors, hysteresis, closures, z3 form."""

from __future__ import annotations

import math
import operator

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from automata import expressions as ex
from automata.errors import GuardError
from automata.guards import compile_guard, constant_value, referenced_names, to_z3
from automata.model import Variable

VARIABLES = {"x": Variable("x", "rad", -4.0, 4.0), "y": Variable("y", "rad", -4.0, 4.0),
             "z": Variable("z", "rad", -4.0, 4.0), "w": Variable("w", "m/s", 0.0, 5.0)}
CONSTANTS = {"p": 0.7, "q": -1.3}


def guard(text, hysteresis=0.0):
    return compile_guard(text, where="t.yaml:3: transitions[0].guard", variables=VARIABLES,
                         constants=CONSTANTS, hysteresis=hysteresis)


# -- an independent reference: expression trees rendered to text and evaluated directly --

CMP = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
       "==": operator.eq, "!=": operator.ne}

numbers = st.floats(min_value=-8.0, max_value=8.0, allow_nan=False).map(lambda v: round(v, 3))
leaves = st.one_of(numbers.map(lambda v: ("num", v)), st.sampled_from(["x", "y", "z", "w"]).map(lambda n: ("var", n)),
                   st.sampled_from(["p", "q", "pi"]).map(lambda n: ("par", n)))
divisors = st.one_of(numbers.filter(lambda v: v != 0.0).map(lambda v: ("num", v)),
                     st.sampled_from(["p", "q", "pi"]).map(lambda n: ("par", n)))


def _extend(children):
    return st.one_of(
        st.tuples(st.sampled_from(["add", "sub", "mul"]), children, children),
        st.tuples(st.just("div"), children, divisors),
        st.tuples(st.sampled_from(["neg", "abs"]), children),
        st.tuples(st.sampled_from(["min", "max"]), st.lists(children, min_size=2, max_size=3).map(tuple)),
    )


exprs = st.recursive(leaves, _extend, max_leaves=6)
comparisons = st.integers(min_value=1, max_value=3).flatmap(
    lambda k: st.tuples(st.just("cmp"), st.lists(st.sampled_from(list(CMP)), min_size=k, max_size=k).map(tuple),
                        st.lists(exprs, min_size=k + 1, max_size=k + 1).map(tuple)))
conditions = st.recursive(comparisons, lambda c: st.one_of(
    st.tuples(st.sampled_from(["and", "or"]), st.lists(c, min_size=2, max_size=3).map(tuple)),
    st.tuples(st.just("not"), c)), max_leaves=4)


def render(tree) -> str:
    kind = tree[0]
    if kind == "num":
        return f"({tree[1]!r})"
    if kind in ("var", "par"):
        return tree[1]
    if kind in ("add", "sub", "mul", "div"):
        sign = {"add": "+", "sub": "-", "mul": "*", "div": "/"}[kind]
        return f"({render(tree[1])} {sign} {render(tree[2])})"
    if kind == "neg":
        return f"(-{render(tree[1])})"
    if kind in ("abs", "min", "max"):
        args = tree[1:] if kind == "abs" else tree[1]
        return f"{kind}({', '.join(render(a) for a in args)})"
    if kind == "cmp":
        parts = [render(tree[2][0])]
        for op, operand in zip(tree[1], tree[2][1:]):
            parts += [op, render(operand)]
        return "(" + " ".join(parts) + ")"
    if kind == "not":
        return f"(not {render(tree[1])})"
    return "(" + f" {kind} ".join(render(c) for c in tree[1]) + ")"


def value(tree, env):
    kind = tree[0]
    if kind == "num":
        return tree[1]
    if kind == "var":
        return env[tree[1]]
    if kind == "par":
        return math.pi if tree[1] == "pi" else CONSTANTS[tree[1]]
    if kind == "add":
        return value(tree[1], env) + value(tree[2], env)
    if kind == "sub":
        return value(tree[1], env) - value(tree[2], env)
    if kind == "mul":
        return value(tree[1], env) * value(tree[2], env)
    if kind == "div":
        return value(tree[1], env) / value(tree[2], env)
    if kind == "neg":
        return -value(tree[1], env)
    if kind == "abs":
        return abs(value(tree[1], env))
    return (min if kind == "min" else max)(value(a, env) for a in tree[1])


def holds(tree, env, h=0.0, positive=True):
    """Reference truth. With hysteresis h each inequality is tightened by h where it counts
    positively and loosened by h under an odd number of ``not`` (so the guard always shrinks)."""
    kind = tree[0]
    if kind == "not":
        return not holds(tree[1], env, h, not positive)
    if kind in ("and", "or"):
        results = [holds(c, env, h, positive) for c in tree[1]]
        return all(results) if kind == "and" else any(results)
    operands = [value(o, env) for o in tree[2]]
    shift = h if positive else -h
    for op, left, right in zip(tree[1], operands, operands[1:]):
        if op in ("<", "<="):
            right -= shift
        elif op in (">", ">="):
            right += shift
        if not CMP[op](left, right):
            return False
    return True


valuations = st.fixed_dictionaries({n: st.floats(min_value=-4.0, max_value=4.0, allow_nan=False)
                                    for n in ("x", "y", "z", "w")})
grid = st.fixed_dictionaries({n: st.integers(min_value=-32, max_value=32).map(lambda k: k / 8)
                              for n in ("x", "y", "z", "w")})
grid_numbers = st.integers(min_value=-32, max_value=32).map(lambda k: ("num", k / 8))
grid_left = st.one_of(grid_numbers, st.sampled_from(["x", "y", "z"]).map(lambda n: ("var", n)))
grid_right = st.one_of(grid_numbers, st.sampled_from(["x", "y"]).map(lambda n: ("abs", ("var", n))))
grid_comparisons = st.tuples(st.just("cmp"), st.tuples(st.sampled_from(["<", "<=", ">", ">="])),
                             st.tuples(grid_left, grid_right))
grid_conditions = st.recursive(grid_comparisons, lambda c: st.one_of(
    st.tuples(st.sampled_from(["and", "or"]), st.lists(c, min_size=2, max_size=3).map(tuple)),
    st.tuples(st.just("not"), c)), max_leaves=5)


@settings(max_examples=300, deadline=None)
@given(conditions, valuations)
def test_compiled_guards_agree_with_python_semantics(tree, env):
    assert guard(render(tree))(env) is holds(tree, env)


@settings(max_examples=200, deadline=None)
@given(grid_conditions, grid, st.sampled_from([0.125, 0.25, 0.5]))
def test_hysteresis_tightens_every_inequality_with_its_polarity(tree, env, h):
    compiled = guard(render(tree), hysteresis=h)
    assert compiled(env) is holds(tree, env, h)
    # tightening shrinks the guard: where the tightened guard holds, the plain one holds
    if compiled(env):
        assert guard(render(tree))(env)


@settings(max_examples=150, deadline=None)
@given(grid_conditions, grid, st.sampled_from([0.0, 0.25]))
def test_z3_form_agrees_with_the_closure(tree, env, h):
    # on the grid of eighths float arithmetic is exact, so z3's rationals must agree exactly
    import z3

    compiled = guard(render(tree), hysteresis=h)
    symbols = {n: z3.Real(n) for n in VARIABLES}
    pinned = z3.substitute(to_z3(compiled.tree, symbols),
                           *[(symbols[n], z3.Q(int(env[n] * 8), 8)) for n in VARIABLES])
    truth = z3.simplify(pinned)
    assert z3.is_true(truth) is compiled(env)


def test_examples_and_folding():
    g = guard("abs(x) < p and w >= 2 * p")
    assert g({"x": 0.5, "w": 1.5, "y": 0, "z": 0}) is True
    assert g({"x": 0.8, "w": 1.5}) is False
    assert g.variables == frozenset({"x", "w"})
    assert guard("0 < x < pi/2")({"x": 1.0}) is True
    assert guard("0 < x < pi/2")({"x": 2.0}) is False
    assert guard("not (x < 1 or y > 2)")({"x": 1.5, "y": 0.0}) is True
    assert guard("p < 1")({}) is True  # constant guard folds
    assert guard("  x < 1\n  and y > 0 ")({"x": 0.0, "y": 1.0}) is True  # blanks and line breaks
    assert guard("min(x, y, -z) <= max(x, y) - 0.5")({"x": 1.0, "y": 2.0, "z": 3.0}) is True


def test_hysteresis_example_of_the_contract():
    g = guard("abs(x) < p", hysteresis=0.1)
    assert g({"x": 0.59}) and not g({"x": 0.61})
    g = guard("abs(x) >= p", hysteresis=0.1)
    assert g({"x": 0.81}) and not g({"x": 0.79})
    g = guard("not abs(x) >= p", hysteresis=0.1)  # same set as abs(x) < p: tightened the same way
    assert g({"x": 0.59}) and not g({"x": 0.61})


def test_hysteresis_by_unit_tightens_only_that_unit():
    g = guard("abs(x) >= p and w >= 1", hysteresis={"rad": 0.2})
    assert g({"x": 0.91, "w": 1.0}) and not g({"x": 0.89, "w": 1.0})
    g = guard("abs(x) >= p and w >= 1", hysteresis={"m/s": 0.2})
    assert g({"x": 0.71, "w": 1.21}) and not g({"x": 0.71, "w": 1.19})


def test_closure_of_strict_inequalities_includes_the_boundary():
    import z3

    g = guard("x < 1 and y != 0")
    s = {n: z3.Real(n) for n in VARIABLES}
    solver = z3.Solver()
    solver.add(to_z3(g.tree, s, closed=True), s["x"] == 1, s["y"] == 0)
    assert solver.check() == z3.sat
    solver = z3.Solver()
    solver.add(to_z3(g.tree, s), s["x"] == 1)
    assert solver.check() == z3.unsat


BAD = [
    # (text, column, message fragment)
    ("bta < 1", 1, "unknown name 'bta'"),
    ("x < pp", 5, "unknown name 'pp' (did you mean 'p'?)"),
    ("sin(x) < 1", 1, "found the function 'sin'; expected abs, min or max"),
    ("x.real < 1", 1, "found attribute access, which is not allowed; expected numbers, variables, parameters, pi, + "
                      "- * /, comparisons, and/or/not, abs, min, max"),
    ("x[0] < 1", 1, "found indexing, which is not allowed; expected numbers, variables, parameters, pi, + - * /, "
                    "comparisons, and/or/not, abs, min, max"),
    ("x ** 2 < 1", 1, "found the operator '**'; expected + - * /"),
    ("x % 2 < 1", 1, "found the operator '%'; expected + - * /"),
    ("x in y", 6, "found the comparison 'in'; expected < <= > >= == !="),
    ("x < 1 and", 10, "invalid syntax: found the end of the expression; expected more of it"),
    ("x <> 1", 3, "invalid syntax"),
    ("(x < 1", 1, "'(' was never closed"),
    ("x < 1, 2", 1, "found a tuple, which is not allowed; expected numbers, variables, parameters, pi, + - * /, "
                    "comparisons, and/or/not, abs, min, max"),
    ("x", 1, "expected a condition (a comparison), found a number"),
    ("x < 1 and 2", 11, "expected a condition (a comparison), found a number"),
    ("(x < 1) + 2 > 0", 2, "expected a number, found a condition"),
    ("True", 1, "found the constant True; expected a comparison"),
    ("x < 'a'", 5, "found the constant 'a'; expected a number"),
    ("abs(x, y) < 1", 1, "abs() takes 1 argument: found 2, expected 1"),
    ("min(x) < 1", 1, "min() takes at least 2 arguments: found 1, expected 2 or more"),
    ("max(x, key=y) < 1", 12, "found a keyword argument to max(); expected positional arguments"),
    ("x / y < 1", 5, "found a divisor that is not a constant; expected numbers, parameters or pi"),
    ("x / (p - 0.7) < 1", 6, "division by zero"),
    ("x * 1e308 * 10 < 1 or 1e308 * 10 < x", 23, "found a constant that overflows a float; expected a finite number"),
    ("  ", 0, "empty expression"),
    ("  x <> 1", 3, "invalid syntax"),  # columns count in the stripped expression
    ("-" * 1990 + "x < 1", 0, "found an expression nested too deeply; expected fewer nested parentheses and operators"),
    ("(" * 300 + "x" + ")" * 300 + " < 1", 0, "too many nested parentheses"),
    ("(lambda: 1)() < 2", 1, "found the function 'lambda'; expected abs, min or max"),
    ("x if y else z < 1", 1, "found a conditional expression, which is not allowed; expected numbers, variables, "
                             "parameters, pi, + - * /, comparisons, and/or/not, abs, min, max"),
]


@pytest.mark.parametrize("text, column, fragment", BAD, ids=[b[2][:28] for b in BAD])
def test_errors_name_the_path_and_the_column(text, column, fragment):
    with pytest.raises(GuardError) as info:
        guard(text)
    first = str(info.value).splitlines()[0]
    assert first.startswith("t.yaml:3: transitions[0].guard: ")
    assert fragment in first
    if column:
        assert f"column {column}:" in first
        caret = str(info.value).splitlines()[2]
        assert caret.index("^") - 4 == column - 1


def test_constant_values_and_names():
    assert constant_value("pi/2 - e", where="p", constants={"e": 0.5}) == pytest.approx(math.pi / 2 - 0.5)
    assert constant_value("max(1, 2 * a)", where="p", constants={"a": 3.0}) == 6.0
    assert referenced_names("pi/2 - e + abs(k)", where="p") == frozenset({"pi", "e", "k"})
    with pytest.raises(GuardError, match="unknown name 'zz'"):
        constant_value("zz + 1", where="p", constants={})
    with pytest.raises(GuardError, match="expected a number, found a condition"):
        constant_value("1 < 2", where="p", constants={})


def test_an_enormous_expression_is_refused_before_parsing():
    from automata.guards import MAX_LENGTH

    text = " and ".join(["abs(x) < 1"] * 400)
    with pytest.raises(GuardError) as info:
        compile_guard(text, where="f.yaml:3: transitions[0].guard", constants={},
                      variables={"x": Variable("x", "rad", -3.0, 3.0)})
    assert str(info.value) == (f"f.yaml:3: transitions[0].guard: expression too long: found {len(text)} "
                               f"characters, the limit is {MAX_LENGTH}; expected a condition of a few terms "
                               "(name sub-expressions as parameters)")


@settings(max_examples=200, deadline=None)
@given(conditions, st.fixed_dictionaries({n: numbers for n in VARIABLES}), st.sampled_from([0.0, 0.25]))
def test_the_generated_guard_function_agrees_with_the_nested_closures(tree, env, h):
    # the fast path is one generated function; the nested closures are an independent second compilation
    from automata.expressions import _closures

    compiled = guard(render(tree), hysteresis=h)
    try:
        expected = _closures(compiled.tree)(env)
    except ZeroDivisionError:
        with pytest.raises(ZeroDivisionError):
            compiled(env)
        return
    assert compiled(env) is expected


def test_a_guard_too_deep_for_the_generated_function_falls_back_to_closures():
    # 300 nested parentheses are beyond Python's compiler: the guard still evaluates, through closures
    text = " + ".join(["x"] * 300) + " < 1"
    compiled = guard(text)
    assert compiled.evaluate.__code__.co_filename != "<guard>"
    assert compiled({"x": 1.0 / 300.0 - 1e-6}) is True and compiled({"x": 0.01}) is False
    assert guard("x + x < 1").evaluate.__code__.co_filename == "<guard>"


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.sampled_from([None, "start", "stop"]), st.one_of(st.none(), conditions)),
                min_size=1, max_size=4),
       st.fixed_dictionaries({n: numbers for n in VARIABLES}), st.frozensets(st.sampled_from(["start", "stop"])),
       st.sampled_from([0.0, 0.25]))
def test_the_first_holding_choice_is_the_first_pair_whose_label_is_raised_and_whose_guard_holds(
        choices, env, labels, h):
    # the generated function against the rule tried pair by pair with the guards' own evaluation
    from automata.expressions import first_holding

    guards = [(label, None if tree is None else guard(render(tree), hysteresis=h)) for label, tree in choices]
    first = first_holding([(label, None if g is None else g.tree) for label, g in guards])
    try:
        expected = next((k for k, (label, g) in enumerate(guards)
                         if (label is None or label in labels) and (g is None or g(env))), -1)
    except ZeroDivisionError:
        with pytest.raises(ZeroDivisionError):
            first(env, labels)
        return
    assert first(env, labels) == expected


def test_choices_too_deep_for_the_generated_function_are_tried_by_closures():
    from automata.expressions import first_holding

    deep = guard(" + ".join(["x"] * 300) + " < 1")
    first = first_holding([("stop", guard("x > 0").tree), (None, deep.tree), (None, None)])
    assert first.__code__.co_filename != "<first>"
    assert first({"x": 0.5}, frozenset({"stop"})) == 0
    assert first({"x": 1.0 / 300.0 - 1e-6}, frozenset()) == 1
    assert first({"x": 0.01}, frozenset()) == 2
    assert first_holding([(None, guard("x > 0").tree)]).__code__.co_filename == "<first>"
    assert first_holding([])({"x": 0.0}, frozenset()) == -1


@settings(max_examples=300, deadline=None)
@given(st.fixed_dictionaries({n: numbers for n in VARIABLES}), st.frozensets(st.sampled_from(["start", "stop"])))
def test_a_test_shared_by_several_choices_is_evaluated_once_and_gives_the_same_choice(env, labels):
    # the shape of a tracking mode's transitions: one leading disjunction in three guards, one labeled pair
    from automata.expressions import first_holding

    texts = [("stop", "abs(x) >= 1 or abs(y) >= 1"), (None, "(abs(x) >= 1 or abs(y) >= 1) and z < 0"),
             (None, "(abs(x) >= 1 or abs(y) >= 1) and w < 2"), ("start", "abs(x) >= 1 or abs(y) >= 1"),
             (None, "(abs(x) >= 1 or abs(y) >= 1) and z >= 0 and w >= 2"), (None, "x < p")]
    guards = [(label, guard(text)) for label, text in texts]
    first = first_holding([(label, g.tree) for label, g in guards])
    expected = next((k for k, (label, g) in enumerate(guards) if (label is None or label in labels) and g(env)), -1)

    class Counting(dict):
        reads = 0

        def __getitem__(self, name):
            Counting.reads += name == "x"
            return dict.__getitem__(self, name)

    assert first(Counting(env), labels) == expected
    if expected == -1:              # every pair tried: x read by the labeled "stop" pair, once by the shared test,
        assert Counting.reads == ("stop" in labels) + 2         # and by "x < p" (without the reuse: 4 or more)


@pytest.mark.parametrize("tree", [
    ex.Compare("<", ex.Var("beta1"), ex.Arith("**", ex.Num(2.0), ex.Num(3.0))),
    ex.Compare("< 1 or __import__('os') or 1 <", ex.Var("beta1"), ex.Num(1.0)),
    ex.Compare("<", ex.Call("__import__", (ex.Num(1.0),)), ex.Num(1.0)),
    ex.Junction("; x =", (ex.Truth(True), ex.Truth(False))),
])
def test_a_tree_outside_the_guard_vocabulary_never_reaches_generated_code(tree):
    """Only the parser's operators and functions are written into a guard's generated source."""
    with pytest.raises(ValueError, match="expected one of the guard language's operators"):
        ex.closure(tree)
