"""Graph views: networkx structure, DOT text (quoting, clusters), stable JSON; spec schema."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from automata import load_spec
from automata.graph import graph_data, to_dot, to_json, to_networkx
from automata.model import HybridAutomaton, Mode, Transition
from automata.yamlsafe import load_yaml

SPEC = load_spec("specs/field_robot.yaml")


def test_networkx_view_of_the_supervisor():
    g = to_networkx(SPEC.automaton)
    assert sorted(g.nodes) == ["q0", "q1", "q2", "q3", "q4", "q5"]
    assert g.number_of_edges() == len(SPEC.automaton.transitions) == 19
    assert g.graph["initial"] == "q4" and g.graph["supermodes"]["Rest"] == ["q0", "q4"]
    assert g.nodes["q1"]["supermode"] == "Driving" and g.nodes["q1"]["controller"] == "feedback_linearization"
    assert g.nodes["q4"]["initial"] is True and g.nodes["q1"]["min_dwell"] == 0.2
    edge = g.edges["q1", "q3", 6]
    assert edge["priority"] == 3 and edge["hysteresis"] == {"rad": 0.05}
    assert edge["guard"].startswith("(abs(beta1) >= B or abs(beta2) >= B)")
    assert g.edges["q1", "q4", 4]["event"] == "stop" and g.edges["q1", "q4", 4]["guard"] is None
    assert sorted(g.successors("q1")) == ["q2", "q3", "q4", "q5"]
    assert sorted(g.successors("q5")) == ["q1", "q2", "q3", "q4"] and g.nodes["q5"]["controller"] == "spot_turn"
    assert g.edges["q1", "q5", 7]["priority"] == 4 and g.edges["q2", "q5", 11]["priority"] == 4


def test_multigraph_keeps_parallel_transitions():
    modes = {"a": Mode("a"), "b": Mode("b")}
    auto = HybridAutomaton("p", modes, (Transition(0, "a", "b", event="x"), Transition(1, "a", "b", event="y")), "a")
    g = to_networkx(auto)
    assert g.number_of_edges("a", "b") == 2 and {d["event"] for _, _, d in g.edges(data=True)} == {"x", "y"}


def test_dot_draws_every_mode_with_its_guards():
    dot = to_dot(SPEC.automaton)
    assert dot.startswith('digraph "field-robot-4ws4wd" {') and dot.rstrip().endswith("}")
    assert 'subgraph "cluster_0_Rest"' in dot and 'subgraph "cluster_1_Driving"' in dot
    for t in SPEC.automaton.transitions:
        assert f'"{t.source}" -> "{t.target}"' in dot
        if t.guard is not None:
            assert t.guard.text in dot
    assert '"__initial__" -> "q4";' in dot
    assert '"q4" -> "q0" [label="1: [start] beta_spread <= parallel_tol"];' in dot


def test_dot_quotes_and_escapes_names():
    modes = {'say "hi"': Mode('say "hi"', controller="c\\d"), "__initial__": Mode("__initial__")}
    auto = HybridAutomaton('odd "name"', modes, (Transition(0, 'say "hi"', "__initial__"),), 'say "hi"')
    dot = to_dot(auto)
    assert 'digraph "odd \\"name\\"" {' in dot
    assert '"say \\"hi\\"" [label="say \\"hi\\"\\nc\\\\d"];' in dot
    assert '"__initial___" [shape=point' in dot  # the start marker does not clash with a mode


def test_dot_is_valid_for_graphviz_if_installed(tmp_path):
    import shutil
    import subprocess

    if shutil.which("dot") is None:
        pytest.skip("graphviz not installed")
    result = subprocess.run(["dot", "-Tsvg"], input=to_dot(SPEC.automaton), capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_json_is_stable_and_complete():
    text = to_json(SPEC.automaton)
    assert text == to_json(load_spec("specs/field_robot.yaml").automaton)
    data = json.loads(text)
    assert data == graph_data(SPEC.automaton)
    assert [m["name"] for m in data["modes"]] == ["q0", "q1", "q2", "q3", "q4", "q5"]
    assert [t["index"] for t in data["transitions"]] == list(range(19))
    assert data["transitions"][5]["hysteresis"] == {"rad": 0.05}
    assert text == json.dumps(data, sort_keys=True, indent=2, ensure_ascii=False) + "\n"
    planner = json.loads(to_json(SPEC.planner))
    assert planner["initial"] == "stop" and [t["event"] for t in planner["transitions"]] == ["start", "cruise", "stop"]


@pytest.mark.parametrize("path", sorted(Path("specs").glob("*.yaml")), ids=lambda p: p.name)
def test_every_spec_validates_against_the_json_schema(path):
    import jsonschema

    schema = json.loads(Path("specs/spec.schema.json").read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    data = load_yaml(path.read_text(encoding="utf-8"), source=str(path)).data
    jsonschema.Draft202012Validator(schema).validate(data)


def test_schema_rejects_what_the_loader_rejects():
    import jsonschema

    schema = json.loads(Path("specs/spec.schema.json").read_text(encoding="utf-8"))
    validator = jsonschema.Draft202012Validator(schema)
    base = load_yaml(Path("specs/field_robot.yaml").read_text(encoding="utf-8")).data
    bad = [
        {**base, "initail": "q4"},
        {**base, "transitions": [{**base["transitions"][0], "priority": 0}]},
        {**base, "modes": {**base["modes"], "q9": {"controller": "stop"}}},
        {**base, "robot": {**base["robot"], "wheel_radius": -1.0}},
        {**base, "simulation": {**base["simulation"], "plant": "quantum"}},
        {**base, "variables": {**base["variables"], "pi": {"unit": "rad", "range": [0, 1]}}},
    ]
    for data in bad:
        assert not validator.is_valid(data)
