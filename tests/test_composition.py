"""The synchronized product (generic) and the composition with the planner (JSON, DOT)."""

from __future__ import annotations

import json

from _verify_support import analysis, spec, spec_text

from automata import load_spec
from automata.compose import synchronized_product
from automata.lints import lint_automaton
from automata.model import HybridAutomaton, Mode, Transition
from verify.composition import composition, composition_dot, composition_json


def _toy():
    a = HybridAutomaton("a", {"x": Mode("x"), "y": Mode("y"), "bad": Mode("bad")},
                        (Transition(0, "x", "y", event="go"), Transition(1, "y", "x"),
                         Transition(2, "y", "bad", event="halt")), "x")
    b = HybridAutomaton("b", {"u": Mode("u"), "v": Mode("v")},
                        (Transition(0, "u", "v", event="go"), Transition(1, "v", "u", event="halt"),
                         Transition(2, "v", "v", event="tick")), "u")
    return a, b


def test_product_synchronizes_shared_events_and_interleaves_the_rest():
    a, b = _toy()
    p = synchronized_product(a, b, sinks=frozenset({"bad"}))
    edges = {(t.source, t.target, t.event) for t in p.transitions}
    assert ("x|u", "y|v", "go") in edges             # joint
    assert ("y|v", "x|v", None) in edges             # a alone (no event)
    assert ("y|v", "y|v", "tick") in edges           # b alone (event only b knows)
    assert ("y|v", "bad", "halt") in edges           # joint, into the merged sink
    assert not any(t.source == "bad" for t in p.transitions)
    assert "x|v" in p.modes and "y|u" not in p.modes  # go is joint: y only with v


def _guarded_start(guard: str):
    """The default spec with a planner ``start`` guarded by ``guard``, composed with its supervisor."""
    text = spec_text({"- {source: stop, target: startup, event: start}":
                      f"- {{source: stop, target: startup, event: start, guard: \"{guard}\"}}"})
    guarded = load_spec(text)
    return guarded, synchronized_product(guarded.automaton, guarded.planner)


def test_lints_decide_on_conjoined_guards():
    # the supervisor's start guard is beta_spread <= parallel_tol
    guarded, product = _guarded_start("beta_spread > 2 * parallel_tol")
    joint = [t for t in product.transitions if t.event == "start"]
    assert len(joint) == 1 and joint[0].guard.tree is not None
    assert not joint[0].guard({"beta_spread": 0.0}) and not joint[0].guard({"beta_spread": 1.0})
    found = lint_automaton(product, guarded.variables)
    assert not [f for f in found if f.code == "undecided"]
    assert [f.where for f in found if f.code == "never-enabled"] == [joint[0].where]
    compatible, product = _guarded_start("beta_spread <= 2 * parallel_tol")
    found = lint_automaton(product, compatible.variables)
    assert not [f for f in found if f.code in ("undecided", "never-enabled")]


def test_composition_with_the_planner():
    product = composition(analysis())
    assert product.initial == "q4.stabilized|stop"
    assert "error" in product.modes
    starts = [t for t in product.transitions if t.event == "start"]
    assert starts and all(t.source.endswith("|stop") for t in starts)
    assert all(t.target.endswith("|startup") for t in starts if t.target != "error")
    into_error = [t for t in product.transitions if t.target == "error"]
    assert {t.event for t in into_error} == {"start", "stop"}
    assert all(".entry|" in t.source or ".active|" in t.source for t in into_error)
    data = json.loads(composition_json(product))
    assert data["error_reachable"] is True and data["initial"] == product.initial
    assert '"error"' in composition_dot(product)
    assert spec().planner.events >= {"start", "cruise", "stop"}
