"""Lints: planted problems are found, witnesses are real, the default spec is clean."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from automata import load_spec
from automata.guards import compile_guard
from automata.lints import Finding, lint_automaton, lint_spec
from automata.model import HybridAutomaton, Mode, Transition, Variable

TEXT = Path("specs/field_robot.yaml").read_text(encoding="utf-8")


def _in_range(spec, witness):
    return all(spec.variables[n].low <= v <= spec.variables[n].high for n, v in witness.items())


def test_default_spec_is_clean():
    assert lint_spec(load_spec("specs/field_robot.yaml")) == ()


def test_planted_overlap_is_found_with_a_witness_that_satisfies_both_guards():
    spec = load_spec(TEXT.replace("{source: q0, target: q2, priority: 3,", "{source: q0, target: q2, priority: 2,"))
    found = lint_spec(spec)
    assert [f.code for f in found] == ["overlap"]
    finding = found[0]
    assert "transitions 2 (q0 -> q1) and 3 (q0 -> q2) have priority 2" in finding.message
    assert re.match(r"<string>:\d+: transitions\[3\]$", finding.where)
    first, second = spec.automaton.transitions[2], spec.automaton.transitions[3]
    assert first.guard(finding.witness) and second.guard(finding.witness)
    assert set(finding.witness) == first.guard.variables | second.guard.variables
    assert _in_range(spec, finding.witness)


def _automaton(guards, *, events=(None, None), priorities=(1, 1), dwell=0.0):
    variables = {"x": Variable("x", "m", -2.0, 2.0), "y": Variable("y", "m", -2.0, 2.0)}
    transitions = []
    for i, (text, event, priority) in enumerate(zip(guards, events, priorities)):
        g = None if text is None else compile_guard(text, where=f"t[{i}].guard", variables=variables, constants={})
        transitions.append(Transition(i, "a", "b" if i == 0 else "c", g, priority, event, where=f"t[{i}]"))
    transitions += [Transition(2, "b", "a", where="t[2]"), Transition(3, "c", "a", where="t[3]")]
    modes = {m: Mode(m, where=f"modes.{m}", min_dwell=dwell) for m in "abc"}
    return HybridAutomaton("test", modes, tuple(transitions), "a"), variables


@pytest.mark.parametrize("guards, events, priorities, overlap", [
    (("x < 0", "x > 1"), (None, None), (1, 1), False),
    (("x < 0.5", "x > 0.4"), (None, None), (1, 1), True),
    (("x < 0.5", "x > 0.4"), (None, None), (1, 2), False),  # different priorities: order is defined
    (("x < 0.5", "x > 0.4"), ("start", "stop"), (1, 1), False),  # different events never overlap
    (("x < 0.5", "x > 0.4"), ("start", "start"), (1, 1), True),
    (("x < 0.5", "x > 0.4"), ("start", None), (1, 1), True),
    ((None, "y > 1.9"), (None, None), (1, 1), True),
    (("x * y > 3", "x * y > 3.5 and x < 0"), (None, None), (1, 1), True),  # nonlinear
    (("x * y > 3", "x + y < 0 and x > 0"), (None, None), (1, 1), False),  # x*y > 0 needs same signs
    (("x <= 0", "x >= 0"), (None, None), (1, 1), True),  # boundary-only overlap
    (("x > 3", "y > 0"), (None, None), (1, 1), False),  # outside the range of x
])
def test_overlap_table(guards, events, priorities, overlap):
    automaton, variables = _automaton(guards, events=events, priorities=priorities)
    found = [f for f in lint_automaton(automaton, variables) if f.code == "overlap"]
    assert bool(found) is overlap
    if overlap:
        first, second = automaton.transitions[:2]
        assert first.enabled(found[0].witness, frozenset(events) - {None})
        assert second.enabled(found[0].witness, frozenset(events) - {None})


def _closed(text):
    """The closure written as text: strict inequalities made non-strict."""
    return re.sub(r"<(?!=)", "<=", re.sub(r">(?!=)", ">=", text))


def test_planted_chattering_is_found():
    text = TEXT.replace("    min_dwell: 0.2\n", "")
    for source, target, priority in (("q1", "q3", 3), ("q3", "q1", 2)):
        text = text.replace(f"{{source: {source}, target: {target}, priority: {priority}, hysteresis: {{rad: 0.05}},",
                            f"{{source: {source}, target: {target}, priority: {priority},")
    spec = load_spec(text)
    found = lint_spec(spec)
    assert [f.code for f in found] == ["chattering"]
    finding = found[0]
    assert "q1 -> q3 (transition 6) and back (transition 13)" in finding.message
    there, back = spec.automaton.transitions[6], spec.automaton.transitions[13]
    constants = {n: p.value for n, p in spec.parameters.items()}
    for t in (there, back):
        closed = compile_guard(_closed(t.guard.text), where="closure", variables=spec.variables, constants=constants)
        assert closed(finding.witness)
    assert _in_range(spec, finding.witness)


@pytest.mark.parametrize("dwell, hysteresis, chatter", [(0.0, 0.0, True), (0.1, 0.0, False), (0.0, 0.05, False)])
def test_chattering_needs_no_dwell_and_no_hysteresis(dwell, hysteresis, chatter):
    variables = {"x": Variable("x", "m", -2.0, 2.0)}
    def g(text):
        return compile_guard(text, where="g", variables=variables, constants={}, hysteresis=hysteresis)

    modes = {"a": Mode("a", where="modes.a", min_dwell=dwell), "b": Mode("b", where="modes.b")}
    transitions = (Transition(0, "a", "b", g("x > 1"), where="t[0]"), Transition(1, "b", "a", g("x < 1"), where="t[1]"))
    found = lint_automaton(HybridAutomaton("ab", modes, transitions, "a"), variables)
    assert [f.code for f in found] == (["chattering"] if chatter else [])
    if chatter:
        assert found[0].witness == {"x": 1.0}


def test_chattering_is_not_reported_for_event_transitions_or_apart_guards():
    variables = {"x": Variable("x", "m", -2.0, 2.0)}
    def g(text):
        return compile_guard(text, where="g", variables=variables, constants={})

    modes = {"a": Mode("a"), "b": Mode("b")}
    apart = (Transition(0, "a", "b", g("x > 1.5")), Transition(1, "b", "a", g("x < 1")))
    assert lint_automaton(HybridAutomaton("ab", modes, apart, "a"), variables) == ()
    evented = (Transition(0, "a", "b", g("x > 1"), event="go"), Transition(1, "b", "a", g("x < 1")))
    assert lint_automaton(HybridAutomaton("ab", modes, evented, "a"), variables) == ()


def test_unreachable_no_exit_and_unknown_modes():
    modes = {m: Mode(m, where=f"modes.{m}") for m in ("a", "b", "lost")}
    transitions = (Transition(0, "a", "b", where="t[0]"), Transition(1, "b", "a", where="t[1]"),
                   Transition(2, "b", "zz", where="t[2]"))
    found = lint_automaton(HybridAutomaton("x", modes, transitions, "a"), {})
    # b -> a and b -> zz are both always enabled (an overlap), and a <-> b chatters
    assert [f.code for f in found[3:]] == ["overlap", "chattering"]
    assert [(f.code, f.where) for f in found[:3]] == [("unknown-mode", "t[2]"), ("unreachable", "modes.lost"),
                                                  ("no-exit", "modes.lost")]
    assert "'zz'" in found[0].message
    found = lint_automaton(HybridAutomaton("x", modes, transitions, "nowhere"), {})
    assert found[0].code == "unknown-mode" and "initial mode 'nowhere'" in found[0].message


def test_unreachable_mode_in_a_spec_file():
    text = TEXT.replace("  q4:\n", "  q6:\n    controller: stop\n"
                                   "    design: {axes: [x], method: place, poles: [-1, -2]}\n  q4:\n")
    found = lint_spec(load_spec(text))
    assert [f.code for f in found] == ["unreachable", "no-exit"]
    assert found[0].where.endswith(": modes.q6")


def test_finding_text_and_json():
    f = Finding("overlap", "f.yaml:3: transitions[1]", "two guards", {"y": 0.5, "x": 1.0})
    assert str(f) == "f.yaml:3: transitions[1]: [overlap] two guards (witness: x=1, y=0.5)"
    assert f.to_dict() == {"code": "overlap", "where": "f.yaml:3: transitions[1]", "message": "two guards",
                           "witness": {"x": 1.0, "y": 0.5}}
    assert Finding("no-exit", "m", "stuck").to_dict()["witness"] is None


def test_self_loops_do_not_chatter_with_themselves():
    variables = {"x": Variable("x", "m", -2.0, 2.0)}
    g = compile_guard("x > 1", where="g", variables=variables, constants={})
    modes = {"a": Mode("a")}
    loops = (Transition(0, "a", "a", g, priority=1), Transition(1, "a", "a", g, priority=2))
    assert lint_automaton(HybridAutomaton("loop", modes, loops, "a"), variables) == ()


@pytest.mark.parametrize("text, hysteresis, dead", [
    ("x > 1 and x < 0", 0.0, True),
    ("x > 2.5", 0.0, True),                  # outside the range of x
    ("abs(x) < 0.1", 0.0, False),
    ("abs(x) < 0.1", 0.2, True),             # the hysteresis leaves nothing
    ("x * x < 0", 0.0, True),
])
def test_never_enabled_guards(text, hysteresis, dead):
    variables = {"x": Variable("x", "m", -2.0, 2.0)}
    g = compile_guard(text, where="g", variables=variables, constants={}, hysteresis=hysteresis)
    modes = {"a": Mode("a"), "b": Mode("b", min_dwell=1.0)}
    transitions = (Transition(0, "a", "b", g, where="t[0]"), Transition(1, "b", "a", where="t[1]"))
    found = lint_automaton(HybridAutomaton("n", modes, transitions, "a"), variables)
    assert [f.code for f in found] == (["never-enabled"] if dead else [])
    if dead:
        assert found[0].where == "t[0]" and "transition 0 (a -> b)" in found[0].message


def test_guards_without_a_tree_are_undecided_not_a_crash():
    from automata.model import Guard

    opaque = Guard(text="x > 0", where="g", variables=frozenset({"x"}), evaluate=lambda v: v["x"] > 0)
    modes = {"a": Mode("a"), "b": Mode("b")}
    transitions = (Transition(0, "a", "b", opaque, where="t[0]"), Transition(1, "a", "b", where="t[1]"),
                   Transition(2, "b", "a", event="back", where="t[2]"))
    found = lint_automaton(HybridAutomaton("o", modes, transitions, "a"), {"x": Variable("x", "m", -1.0, 1.0)})
    assert [f.code for f in found] == ["undecided", "undecided"]
