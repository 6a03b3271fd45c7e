"""The synchronized product (generic) and the composition with the planner (JSON, DOT)."""

from __future__ import annotations

import json

from _verify_support import analysis, spec
from automata.compose import synchronized_product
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
