"""The spec loader: the default spec, and a table of bad inputs (every message has a case)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from _verify_support import patch_line

from automata import load_spec
from automata.errors import GuardError, SpecError
from automata.linear import Design
from automata.model import HybridAutomaton, Spec

SPEC = Path("specs/field_robot.yaml")
TEXT = SPEC.read_text(encoding="utf-8")


def test_default_spec_loads():
    spec = load_spec(SPEC)
    assert isinstance(spec, Spec) and spec.name == "field-robot-4ws4wd"
    assert spec.source == str(SPEC)
    auto = spec.automaton
    assert isinstance(auto, HybridAutomaton)
    assert list(auto.modes) == ["q0", "q1", "q2", "q3", "q4", "q5"]
    assert auto.initial == "q4"
    assert dict(auto.supermodes) == {"Rest": ("q0", "q4"), "Driving": ("q1", "q2", "q3", "q5")}
    assert auto.modes["q1"].supermode == "Driving" and auto.modes["q4"].supermode == "Rest"
    assert auto.modes["q5"].supermode == "Driving" and auto.modes["q5"].controller == "spot_turn"
    assert auto.modes["q1"].controller == "feedback_linearization"
    assert dict(auto.modes["q1"].settings) == {"pair": [1, 2]}
    assert auto.modes["q1"].min_dwell == 0.2 and auto.modes["q0"].min_dwell == 0.0
    assert auto.events == frozenset({"start", "stop"})
    assert [t.target for t in auto.outgoing("q1")] == ["q4", "q2", "q3", "q5"]
    assert [t.target for t in auto.outgoing("q5")] == ["q4", "q1", "q2", "q3"]
    assert len(auto.transitions) == 19
    assert set(spec.variables) == {"beta1", "beta2", "beta3", "beta4", "eta12", "eta34", "speed",
                                   "heading_error", "beta_spread"}
    assert spec.variables["speed"].unit == "m/s" and spec.variables["speed"].high == 5.0
    assert spec.planner is not None and spec.planner.initial == "stop"
    assert spec.planner.events == frozenset({"start", "cruise", "stop"})
    assert spec.robot["wheels"][2] == {"name": "front_right", "x": 0.5, "y": -0.4}
    assert spec.simulation["control_rate"] == 50.0
    assert spec.where("robot.wheels[2].x").startswith(f"{SPEC}:")


def test_designs_are_built_not_computed():
    spec = load_spec(SPEC)
    design = spec.automaton.modes["q1"].design
    assert isinstance(design, Design)
    assert design.axes == ("x", "y", "theta") and design.method == "place"
    assert design.poles == (-1.2, -1.2, -1.2, -1.8, -1.8, -1.8)
    assert "gain" not in design.__dict__  # cached_property not evaluated at load
    line = int(design.where.split(":")[1])
    assert "design:" in TEXT.splitlines()[line - 1]
    assert design.where.endswith("modes.q1.design")


def test_guards_are_compiled_with_parameters_and_hysteresis():
    spec = load_spec(SPEC)
    t = spec.automaton.transitions[6]  # q1 -> q3, hysteresis {rad: 0.05}
    b = spec.value("B")
    assert t.guard.hysteresis == {"rad": 0.05}
    on = {"beta1": b + 0.06, "beta2": 0.0, "heading_error": 0.0}
    assert t.guard(on) is True
    assert t.guard({**on, "beta1": b + 0.04}) is False  # inside the hysteresis band
    assert t.guard({**on, "beta1": 0.0, "beta2": -(b + 0.06)}) is True
    assert t.guard({**on, "heading_error": spec.value("a") - 0.04}) is False
    assert t.where.endswith("transitions[6]") and t.guard.where.endswith("transitions[6].guard")
    entry = spec.automaton.transitions[13]  # q3 -> q1: {rad: 0.05} leaves the rate threshold n (1/s) alone
    assert entry.guard({"eta12": spec.value("n"), "beta1": b - 0.06, "beta2": 0.0}) is True
    assert entry.guard({"eta12": spec.value("n"), "beta1": b - 0.04, "beta2": 0.0}) is False
    assert spec.automaton.transitions[4].guard is None and spec.automaton.transitions[4].event == "stop"


def _shape(spec):
    auto = spec.automaton
    return (list(auto.modes), auto.initial,
            [(t.source, t.target, t.priority, t.event, t.guard and t.guard.text) for t in auto.transitions])


def test_text_and_path_inputs_agree(tmp_path):
    from_text = load_spec(TEXT)
    copy = tmp_path / "copy.yaml"
    copy.write_text(TEXT, encoding="utf-8")
    from_str_path = load_spec(str(copy))
    assert from_text.source == "<string>" and from_str_path.source == str(copy)
    assert _shape(from_text) == _shape(from_str_path) == _shape(load_spec(SPEC))


def test_yaml11_words_stay_strings_as_mode_names():
    text = TEXT.replace("q4", "off").replace("q0", "no")
    spec = load_spec(text)
    assert spec.automaton.initial == "off"
    assert set(spec.automaton.modes) == {"no", "q1", "q2", "q3", "off", "q5"}
    assert spec.automaton.supermodes["Rest"] == ("no", "off")


def _patch(text: str, old, new: str) -> str:
    """``text`` with ``old`` replaced by ``new`` once (``old`` must occur); ``old`` may be
    ``(yaml_path, substring)``: then only on that path's line (:func:`_verify_support.patch_line`)."""
    if isinstance(old, str):
        assert old in text, "the case no longer matches the spec text"
        return text.replace(old, new, 1)
    return patch_line(text, old[0], old[1], new)


def test_parameter_shorthand_and_complex_poles():
    text = TEXT.replace("  e_beta: {value: 0.3, unit: rad, description: margin of the wheel guards from the "
                        "cross-driving angle}", "  e_beta: 0.3")
    text = _patch(text, ("modes.q0.design", "poles: [-1.2, -1.2,"), "poles: [[-1.2, 0.5], [-1.2, -0.5],")
    spec = load_spec(text)
    assert spec.value("e_beta") == 0.3 and spec.value("B") == pytest.approx(math.pi / 2 - 0.3)
    poles = load_spec(TEXT).automaton.modes["q0"].design.poles
    assert spec.automaton.modes["q0"].design.poles == (complex(-1.2, 0.5), complex(-1.2, -0.5)) + poles[2:]


MINIMAL = """\
name: tiny
variables: {x: {unit: m, range: [0, 1]}}
modes:
  a: {controller: stop, design: {axes: [x], method: place, poles: [-1, -2]}}
initial: a
transitions: []
"""


def test_minimal_spec_without_optional_sections():
    spec = load_spec(MINIMAL)
    assert spec.planner is None and dict(spec.robot) == {} and spec.parameters == {}
    assert spec.automaton.transitions == ()


def _bomb() -> str:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]
    return "\n".join(lines) + "\n"


# (id, old, new, path, message fragment, text expected on the reported line or None); old may be
# (yaml_path, substring): see _patch
CASES = [
    ("top-unknown-key", "initial: q4", "initial: q4\ninitail: q4", "initail",
     "unknown key 'initail' (did you mean 'initial'?)", "initail:"),
    ("top-missing-key", "initial: q4\n", "", "", "missing key 'initial'", None),
    ("version", "hybridctl: 1", "hybridctl: 2", "hybridctl", "unsupported format version: found 2, expected 1",
     "hybridctl: 2"),
    ("top-type", "name: field-robot-4ws4wd", "name: [a]", "name", "expected a string, found a list", "name: [a]"),
    ("section-type", "robot:\n  kind", "robot: 3\nrobot_old:\n  kind", "robot",
     "expected a mapping, found an integer (3)", "robot: 3"),
    ("range-length", "range: [0.0, 5.0]", "range: [0.0, 5.0, 6.0]", "variables.speed.range",
     "expected [low, high], found 3 entries", "speed:"),
    ("range-empty", "range: [0.0, 5.0]", "range: [5.0, 0.0]", "variables.speed.range",
     "empty range: found low 5 and high 0; expected low below high", "speed:"),
    ("range-type", "range: [0.0, 5.0]", "range: [0.0, fast]", "variables.speed.range[1]",
     "expected a number, found a string ('fast')", "speed:"),
    ("variable-unknown-key", "speed: {unit: m/s,", "speed: {units: m/s,", "variables.speed.units",
     "unknown key 'units' (did you mean 'unit'?)", "speed:"),
    ("variable-missing-key", "speed: {unit: m/s, ", "speed: {", "variables.speed", "missing key 'unit'", "speed:"),
    ("variable-identifier", "  speed: {unit", "  speed-x: {unit", "variables.speed-x",
     "found variable name 'speed-x', not an identifier (letters, digits, _); expected a name that starts with a "
     "letter or _ and is not a Python keyword", "speed-x:"),
    ("variable-reserved", "  beta_spread: {", "  pi: {", "variables.pi",
     "found the reserved variable name 'pi' (abs, max, min, pi); expected another name", "pi:"),
    ("no-variables", "variables: {x: {unit: m, range: [0, 1]}}", "variables: {}", "variables",
     "found no variables; expected at least one (guards need them)", "variables:"),
    ("boolean-number", "    min_dwell: 0.2\n", "    min_dwell: true\n", "modes.q1.min_dwell",
     "expected a number, found a boolean (true)", "min_dwell: true"),
    ("negative-dwell", "    min_dwell: 0.2\n", "    min_dwell: -1\n", "modes.q1.min_dwell",
     "expected a number >= 0, found -1", "min_dwell: -1"),
    ("parameter-variable-clash", "  e_beta: {value: 0.3", "  speed: 1.0\n  e_beta: {value: 0.3", "parameters.speed",
     "found 'speed' as both a variable and a parameter; expected distinct names", "speed: 1.0"),
    ("parameter-missing-value", "  n: {value: 0.05, unit", "  n: {unit", "parameters.n", "missing key 'value'",
     "n: {unit"),
    ("parameter-type", "  e_beta: {value: 0.3", "  v_max: [1]\n  e_beta: {value: 0.3", "parameters.v_max",
     "expected a number or a string, found a list", "v_max: [1]"),
    ("parameter-unknown-name", "value: pi/2 - e_beta", "value: pi/2 - e_betaa", "parameters.B.value",
     "column 8: unknown name 'e_betaa' (did you mean 'e_beta'?)", "B: {value"),
    ("parameter-cycle", "  a: {value: 0.1, unit: rad, description: largest heading error allowed when cross driving}\n"
     "  v_go: {value: 0.05,", "  a: {value: v_go / 2, unit: rad, description: largest heading error allowed when "
     "cross driving}\n  v_go: {value: 2 * a,", "parameters.a.value",
     "found parameters that depend on each other in a cycle: a -> v_go -> a", "a: {value"),
    ("non-finite", "value: 0.3", "value: .nan", "parameters.e_beta.value", "non-finite number '.nan'", "e_beta:"),
    ("supermode-unknown-mode", "  Rest: [q0, q4]", "  Rest: [q0, q6]", "supermodes.Rest[1]",
     "unknown mode 'q6' in supermode 'Rest'", "Rest:"),
    ("supermode-twice", "  Driving: [q1, q2, q3, q5]", "  Driving: [q1, q2, q3, q5, q4]", "supermodes.Driving[4]",
     "found mode 'q4' in two supermodes: 'Rest' and 'Driving'", "Driving:"),
    ("supermode-named-like-mode", "  Rest: [q0, q4]", "  q1: [q0, q4]", "supermodes.q1",
     "found supermode 'q1' with the name of a mode; expected a name of its own", "q1: [q0, q4]"),
    ("supermode-type", "  Rest: [q0, q4]", "  Rest: q0", "supermodes.Rest", "expected a list, found a string ('q0')",
     "Rest: q0"),
    ("duplicate-mode", "  q2:\n    description: trajectory tracking", "  q1:\n    description: trajectory tracking",
     "modes.q1", "found the key 'q1' twice (first at line ", "  q1:"),
    ("missing-controller", "    controller: cross_driving\n", "", "modes.q3", "missing key 'controller'", "q3:"),
    ("mode-unknown-key", "    controller: cross_driving", "    controler: cross_driving", "modes.q3.controler",
     "unknown key 'controler' (did you mean 'controller'?)", "controler:"),
    ("mode-type", "  q4:\n", "  q4: 3\n  q4x:\n", "modes.q4", "expected a mapping, found an integer (3)", "q4: 3"),
    ("invariant", "    min_dwell: 0.2\n", "    min_dwell: 0.2\n    invariant: \"speed >= foo\"\n",
     "modes.q1.invariant", "column 10: unknown name 'foo'", "invariant:"),
    ("design-method", ("modes.q0.design", "method: place"), "method: plase", "modes.q0.design.method",
     "unknown design method 'plase' (did you mean 'place'?)", "design:"),
    ("design-model", ("modes.q0.design", "model: double_integrator"), "model: triple_integrator",
     "modes.q0.design.model", "unknown error model 'triple_integrator' (did you mean 'double_integrator'?)", "design:"),
    ("design-axes", ("modes.q0.design", "axes: [x, y"), "axes: [x, x", "modes.q0.design.axes",
     "expected distinct axis names, found ['x', 'x'", "design:"),
    ("design-complex-pole", ("modes.q0.design", "poles: [-1.2,"), "poles: [[-1, 1, 2],",
     "modes.q0.design.poles[0]", "found a complex pole of 3 entries; expected [real, imaginary]", "design:"),
    ("design-unknown-key", ("modes.q0.design", "poles:"), "pols:",
     "modes.q0.design.pols", "unknown key 'pols' (did you mean 'poles'?)", "design:"),
    ("initial-unknown", "initial: q4", "initial: q6", "initial",
     "found initial mode 'q6', not a mode; expected one of q0, q1, q2, q3, q4, q5", "initial: q6"),
    ("transition-source", "{source: q4, target: q0, event: start", "{source: q44, target: q0, event: start",
     "transitions[0].source", "unknown source mode 'q44' (did you mean 'q4'?)", "source: q44"),
    ("transition-target", "target: q3, priority: 1, guard: \"speed", "target: q7, priority: 1, guard: \"speed",
     "transitions[1].target", "unknown target mode 'q7'", "target: q7"),
    ("priority-zero", "{source: q0, target: q1, priority: 2,", "{source: q0, target: q1, priority: 0,",
     "transitions[2].priority", "found priority 0; expected 1 or more (1 is tried first)", "priority: 0"),
    ("priority-type", "{source: q0, target: q1, priority: 2,", "{source: q0, target: q1, priority: 2.5,",
     "transitions[2].priority", "expected an integer, found a number (2.5)", "priority: 2.5"),
    ("event-identifier", "event: start, guard", "event: 'go now', guard", "transitions[0].event",
     "found event name 'go now', not an identifier (letters, digits, _); expected a name that starts with a letter "
     "or _ and is not a Python keyword", "event: 'go now'"),
    ("hysteresis-negative", "hysteresis: {rad: 0.05}", "hysteresis: -0.05", "transitions[5].hysteresis",
     "expected a number >= 0, found -0.05", "hysteresis: -0.05"),
    ("hysteresis-unit", "hysteresis: {rad: 0.05}", "hysteresis: {deg: 0.05}", "transitions[5].hysteresis.deg",
     "found unit 'deg', which no variable has; expected one of 1/s, m/s, rad", "hysteresis: {deg"),
    ("hysteresis-no-guard", "{source: q1, target: q4, event: stop, priority: 1}",
     "{source: q1, target: q4, event: stop, priority: 1, hysteresis: 0.1}", "transitions[4].hysteresis",
     "found hysteresis without a guard; expected a guard for it to tighten", "hysteresis: 0.1"),
    ("transition-unknown-key", "{source: q1, target: q4, event: stop, priority: 1}",
     "{source: q1, target: q4, event: stop, priorty: 1}", "transitions[4].priorty",
     "unknown key 'priorty' (did you mean 'priority'?)", "priorty: 1"),
    ("transition-missing-key", "{source: q1, target: q4, event: stop, priority: 1}",
     "{source: q1, event: stop, priority: 1}",
     "transitions[4]", "missing key 'target'", "{source: q1, event: stop"),
    ("guard-name", "guard: \"beta_spread <= parallel_tol\"", "guard: \"beta_sprea <= parallel_tol\"",
     "transitions[0].guard", "column 1: unknown name 'beta_sprea' (did you mean 'beta_spread'?)", "beta_sprea"),
    ("guard-type", "guard: \"beta_spread <= parallel_tol\"", "guard: 3", "transitions[0].guard",
     "expected a string, found an integer (3)", "guard: 3"),
    ("planner-unknown-key", "  description: phases of", "  descripton: phases of", "planner.descripton",
     "unknown key 'descripton' (did you mean 'description'?)", "descripton:"),
    ("planner-mode-key", "    stop: {description: reference at rest at a waypoint}", "    stop: {controller: x}",
     "planner.modes.stop.controller", "unknown key 'controller'", "stop: {controller"),
    ("planner-initial", "  initial: stop", "  initial: halt", "planner.initial",
     "found initial mode 'halt', not a mode; expected one of stop, startup, constant_speed", "initial: halt"),
    ("planner-target", "{source: stop, target: startup, event: start}",
     "{source: stop, target: start_up, event: start}",
     "planner.transitions[0].target", "unknown target mode 'start_up' (did you mean 'startup'?)", "start_up"),
    ("planner-empty-mode-name", "    stop: {description: reference at rest at a waypoint}",
     "    \"\": {description: x}\n    stop: {description: reference at rest at a waypoint}", "planner.modes.",
     "found an empty mode name; expected an identifier", "\"\": {description: x}"),
    ("planner-no-modes", "  modes:\n    stop: {description: reference at rest at a waypoint}\n"
     "    startup: {description: reference leaves the waypoint; the supervisor starts}\n"
     "    constant_speed: {description: reference moves along the spline at its leg speed}\n",
     "  modes: {}\n", "planner.modes", "found no modes; expected at least one", "modes: {}"),
    ("malformed", "initial: q4", "initial: [q4", None, "malformed YAML", None),
    ("alias-bomb", "hybridctl: 1\n", "hybridctl: 1\n" + _bomb(), None, "more than 100000 nodes (an alias bomb?)", None),
]


@pytest.mark.parametrize("old, new, path, fragment, marker", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_located_one_line_first(old, new, path, fragment, marker):
    base = MINIMAL if isinstance(old, str) and old.startswith("variables: {x:") else TEXT
    text = _patch(base, old, new)
    with pytest.raises(SpecError) as info:
        load_spec(text)
    first = str(info.value).splitlines()[0]
    assert fragment in first
    if path == "":
        assert first.startswith("<string>: ")
        return
    match = re.match(r"<string>:(\d+): (?:(\S*): )?", first)
    assert match, first
    if path is not None:
        assert match.group(2) == path
    if marker is not None:
        assert marker in text.splitlines()[int(match.group(1)) - 1]


def test_every_loader_message_has_a_case():
    """Each message template in automata/loader.py appears in a case above (or a file case below)."""
    source = Path("automata/loader.py").read_text(encoding="utf-8")
    templates = re.findall(r'(?:SpecError|self\.fail)\(f?"([^"{]+)', source)
    fragments = " | ".join(c[4] for c in CASES) + " | " + " | ".join(FILE_FRAGMENTS)
    missing = [t for t in templates if t.strip() and t.strip() not in fragments]
    assert not missing, missing


FILE_FRAGMENTS = ["no such spec file", "cannot read the spec:", "not UTF-8 text:", "file too large:",
                  "found an empty spec; expected a mapping with keys name, variables,"]


def test_file_errors(tmp_path):
    with pytest.raises(SpecError, match=r"^missing\.yaml: no such spec file: found nothing at this path; "
                                        r"expected an existing file$"):
        load_spec("missing.yaml")
    with pytest.raises(SpecError, match="cannot read the spec"):
        load_spec(tmp_path)
    latin = tmp_path / "latin.yaml"
    latin.write_bytes("name: caf\xe9\n".encode("latin-1"))
    with pytest.raises(SpecError, match=r"latin\.yaml:1: not UTF-8 text: found the byte\(s\) e9 at column 10"):
        load_spec(latin)
    big = tmp_path / "big.yaml"
    big.write_text("#" * (1 << 20 + 1) + "\n", encoding="utf-8")
    with pytest.raises(SpecError, match=r"big\.yaml: file too large: found \d+ bytes, the limit is 1048576"):
        load_spec(big)
    with pytest.raises(SpecError, match=r"^<string>: found an empty spec"):
        load_spec("# nothing\n")
    with pytest.raises(SpecError, match=r"^<string>: expected a mapping, found a list"):
        load_spec("- a\n- b\n")


def test_guard_errors_are_guard_errors():
    with pytest.raises(GuardError):
        load_spec(TEXT.replace("guard: \"beta_spread <= parallel_tol\"", "guard: \"beta_spread <= sin(1)\""))


def test_one_line_flow_text_is_text_not_a_path():
    flow = ("{name: tiny, variables: {x: {unit: m, range: [0, 1]}}, modes: {a: {controller: stop, "
            "design: {axes: [x], method: place, poles: [-1, -2]}}}, initial: a, transitions: []" + " " * 400 + "}")
    assert load_spec(flow).name == "tiny"
    with pytest.raises(SpecError, match="missing key 'name'"):
        load_spec("{variables: {}}")
