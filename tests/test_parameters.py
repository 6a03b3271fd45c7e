"""Parameter resolution: dependency order, pi, cycles named, located errors."""

from __future__ import annotations

import math

import pytest

from automata.errors import GuardError, SpecError
from automata.loader import load_spec
from automata.parameters import resolve_parameters

SPEC = "specs/field_robot.yaml"


def test_dependency_order_does_not_matter():
    values = {"B": ("pi/2 - e_beta", "B"), "C": ("2 * B + n", "C"), "e_beta": (0.3, "e"), "n": (0.05, "n")}
    out = resolve_parameters(values)
    assert list(out) == ["B", "C", "e_beta", "n"]
    assert out["B"] == pytest.approx(math.pi / 2 - 0.3)
    assert out["C"] == pytest.approx(2 * (math.pi / 2 - 0.3) + 0.05)


def test_functions_and_negation():
    out = resolve_parameters({"a": ("max(-1, abs(-3)) / 2", "a"), "b": ("min(a, 1)", "b")})
    assert out == {"a": 1.5, "b": 1.0}


@pytest.mark.parametrize("values, cycle", [
    ({"a": ("b + 1", "pa"), "b": ("c * 2", "pb"), "c": ("a", "pc")}, "a -> b -> c -> a"),
    ({"a": ("a + 1", "pa")}, "a -> a"),
    ({"x": (1.0, "px"), "a": ("b", "pa"), "b": ("a + x", "pb")}, "a -> b -> a"),
])
def test_cycles_are_refused_with_the_cycle_named(values, cycle):
    with pytest.raises(SpecError) as info:
        resolve_parameters(values, locate=lambda p: f"f.yaml:1: {p}")
    assert str(info.value) == (f"f.yaml:1: pa: found parameters that depend on each other in a cycle: {cycle}; "
                              "expected an order in which each is defined from those before it")


def test_unknown_name_is_located():
    with pytest.raises(GuardError) as info:
        resolve_parameters({"e_beta": (0.3, "pe"), "B": ("pi/2 - e_bta", "pB")},
                           locate=lambda p: f"f.yaml:2: {p}")
    first = str(info.value).splitlines()[0]
    assert first.startswith("f.yaml:2: pB: column 8: unknown name 'e_bta' (did you mean 'e_beta'?)")


def test_default_spec_parameters():
    spec = load_spec(SPEC)
    assert spec.value("B") == pytest.approx(math.pi / 2 - spec.value("e_beta"))
    assert spec.parameters["B"].expression == "pi/2 - e_beta"
    assert spec.parameters["B"].unit == "rad"


def test_cycle_in_a_spec_file_is_located_at_its_line():
    text = open(SPEC, encoding="utf-8").read().replace(
        "n: {value: 0.05,", "n: {value: 2 * a,").replace("a: {value: 0.1,", "a: {value: n / 2,")
    with pytest.raises(SpecError) as info:
        load_spec(text)
    lines = text.splitlines()
    message = str(info.value)
    line = int(message.split(":")[1])
    assert "cycle: a -> n -> a" in message or "cycle: n -> a -> n" in message
    assert "{value: 2 * a," in lines[line - 1] or "{value: n / 2," in lines[line - 1]


def test_deeply_nested_parameter_is_refused():
    with pytest.raises(GuardError, match="nested too deeply"):
        resolve_parameters({"a": ("-" * 1990 + "1", "a")})
