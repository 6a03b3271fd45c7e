"""``specs/spec.schema.json`` admits what the parsers accept and rejects what they reject
(robot and simulation sections: wheels as ``{x, y}`` or ``{l, gamma}``, every realism key)."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
from pathlib import Path

import pytest
import yaml

from automata import load_spec
from automata.errors import HybridctlError, SpecError
from automata.yamlsafe import load_yaml
from hybrid.outcome import GOAL_TOLERANCE
from hybrid.plant import realism as realism_module
from hybrid.plant.realism import Realism
from hybrid.robot import settings as robot_spec
from hybrid.robot.model import Limits, Robot
from hybrid.settings import SimulationSettings, settings_of

jsonschema = pytest.importorskip("jsonschema")

ROOT = Path(__file__).resolve().parent.parent
SCHEMA = json.loads((ROOT / "specs" / "spec.schema.json").read_text(encoding="utf-8"))
TEXT = (ROOT / "specs" / "field_robot.yaml").read_text(encoding="utf-8")
BASE = load_yaml(TEXT).data
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def _properties(*path: str) -> set[str]:
    node = SCHEMA
    for key in path:
        node = node[key]
    return set(node["properties"])


def _polar(text: str) -> str:
    """The default spec with every wheel given as ``{name, l, gamma}``."""
    for x, y in ((0.5, 0.4), (-0.5, 0.4), (0.5, -0.4), (-0.5, -0.4)):
        old = f"x: {x}, y: {y}}}"
        assert old in text
        text = text.replace(old, f"l: {math.hypot(x, y)!r}, gamma: {math.atan2(y, x)!r}}}")
    return text


def test_the_schema_is_a_valid_draft_2020_12_schema():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


def test_every_key_the_robot_parser_accepts_is_in_the_schema():
    assert set(robot_spec.ROBOT_KEYS) == _properties("$defs", "robot")
    assert set(robot_spec.WHEEL_KEYS) == _properties("$defs", "wheel")
    assert set(robot_spec.LIMIT_KEYS) == _properties("$defs", "robot", "properties", "limits")


def test_every_realism_key_is_in_the_schema():
    realism = ("$defs", "simulation", "properties", "realism")
    assert set(realism_module._KEYS) == _properties(*realism)
    assert _properties(*realism, "properties", "sensor_noise") == {"position", "heading"}


def test_the_typed_settings_have_the_fields_of_the_schema():
    """``robot`` and ``simulation`` of the schema are the fields of the front door's types."""
    def names(cls) -> set[str]:
        return {f.name for f in dataclasses.fields(cls) if f.init}

    wheel_fields = {"xs", "ys", "names"}                   # what the wheels list becomes
    assert names(Robot) == (_properties("$defs", "robot") - {"wheels"}) | wheel_fields
    assert names(Limits) == _properties("$defs", "robot", "properties", "limits")
    assert names(SimulationSettings) == _properties("$defs", "simulation")
    realism = ("$defs", "simulation", "properties", "realism")
    noise = {f"{key}_noise" for key in _properties(*realism, "properties", "sensor_noise")}
    assert names(Realism) == (_properties(*realism) - {"sensor_noise"}) | noise
    assert set(GOAL_TOLERANCE) == _properties("$defs", "simulation", "properties", "goal_tolerance")


def _numbers(node: dict, path: tuple) -> list[tuple[tuple, dict]]:
    """``(path, schema)`` of every number (not integer) property under ``node``, wheels as wheel 0."""
    out = []
    for key, child in node.get("properties", {}).items():
        if "$ref" in child:
            child = SCHEMA["$defs"][child["$ref"].rsplit("/", 1)[1]]
        if child.get("type") == "number":
            out.append(((*path, key), child))
        elif key == "wheels":
            out += _numbers(SCHEMA["$defs"]["wheel"], (*path, key, 0))
        else:
            out += _numbers(child, (*path, key))
    return out


NUMBERS = _numbers(SCHEMA["$defs"]["robot"], ("robot",)) + _numbers(SCHEMA["$defs"]["simulation"], ("simulation",))
POLAR = load_yaml(_polar(TEXT)).data


def _accepted(path: tuple, value: float) -> bool:
    """Whether the loader and the front door take the spec with ``value`` at ``path``."""
    data = copy.deepcopy(POLAR if path[-1] in ("l", "gamma") else BASE)
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    try:
        settings_of(load_spec(yaml.safe_dump(data, sort_keys=False)))
    except HybridctlError:
        return False
    return True


@pytest.mark.parametrize("path, schema", NUMBERS, ids=[".".join(map(str, p)) for p, _ in NUMBERS])
def test_the_schema_ranges_are_the_ranges_the_front_door_accepts(path, schema):
    """Each number's bounds in the schema are where the parsers start to refuse: the bound itself
    in, its next float out (exclusive: the other way round); no bound: any finite number is taken."""
    low, high = schema.get("minimum"), schema.get("maximum")
    if "exclusiveMinimum" in schema:
        low = schema["exclusiveMinimum"]
        assert not _accepted(path, low) and _accepted(path, math.nextafter(low, math.inf))
    elif low is not None:
        assert _accepted(path, low) and not _accepted(path, math.nextafter(low, -math.inf))
    else:
        assert _accepted(path, -1e300)
    if high is not None:
        assert _accepted(path, high) and not _accepted(path, math.nextafter(high, math.inf))
    else:
        assert _accepted(path, 1e300)


def test_a_spec_with_polar_wheels_validates_and_loads_the_same_robot(tmp_path):
    text = _polar(TEXT).replace("    seed: 0\n", "    seed: 0\n    slip_interval: 0.25\n")
    path = tmp_path / "polar.yaml"
    path.write_text(text, encoding="utf-8")
    VALIDATOR.validate(load_yaml(text).data)
    spec = load_spec(path)
    polar, cartesian = settings_of(spec).robot, settings_of(load_spec(ROOT / "specs" / "field_robot.yaml")).robot
    assert polar.names == cartesian.names
    assert polar.xs == pytest.approx(cartesian.xs, abs=1e-12)
    assert polar.ys == pytest.approx(cartesian.ys, abs=1e-12)
    assert settings_of(spec).simulation.realism.slip_interval == 0.25


def test_a_wheel_without_a_name_validates_and_takes_the_default_name():
    data = copy.deepcopy(BASE)
    data["robot"]["wheels"][2] = {"l": 0.5, "gamma": -1.0}
    VALIDATOR.validate(data)
    assert robot_spec.parse_robot(data["robot"])["names"][2] == "front_right"


def _with(section: str, change) -> dict:
    data = copy.deepcopy(BASE)
    change(data[section])
    return data


def _set(mapping: dict, key: str, value) -> None:
    mapping[key] = value


# Rejected by the parser and by the schema alike.
REJECTED = {
    "x, y and l": _with("robot", lambda r: r["wheels"][0].update(l=1.0)),
    "l without gamma": _with("robot", lambda r: r["wheels"].__setitem__(0, {"l": 1.0})),
    "negative l": _with("robot", lambda r: r["wheels"].__setitem__(0, {"l": -1.0, "gamma": 0.5})),
    "three wheels": _with("robot", lambda r: r["wheels"].pop()),
    "zero slip interval": _with("simulation", lambda s: _set(s["realism"], "slip_interval", 0.0)),
    "mass mismatch -1": _with("simulation", lambda s: _set(s["realism"], "mass_mismatch", -1.0)),
    "negative seed": _with("simulation", lambda s: _set(s["realism"], "seed", -1)),
    "negative lag": _with("simulation", lambda s: _set(s["realism"], "steering_lag", -1.0)),
}


@pytest.mark.parametrize("name", sorted(REJECTED))
def test_the_schema_rejects_what_the_parsers_reject(name):
    data = REJECTED[name]
    assert not VALIDATOR.is_valid(data)
    with pytest.raises(SpecError):
        _runtime(data)


def _runtime(data: dict) -> tuple[Robot, Realism]:
    """The robot and realism options the runtime reads from the spec ``data``."""
    spec = load_spec(yaml.safe_dump(data, sort_keys=False))
    settings = settings_of(spec)
    return settings.robot, settings.simulation.realism


def test_empty_realism_and_noise_sections_are_admitted_by_both():
    data = _with("simulation", lambda s: s["realism"].update(sensor_noise=None))
    VALIDATOR.validate(data)
    assert _runtime(data)[1].ideal
    data = _with("simulation", lambda s: _set(s, "realism", None))
    VALIDATOR.validate(data)
    assert _runtime(data)[1] == Realism()


def test_the_mode_settings_of_the_schema_are_the_kinds_types():
    """Each kind's ``settings`` in the schema is generated from its typed settings class, and the
    mode's ``allOf`` applies it to exactly the modes of that kind."""
    from hybrid.control.kinds import KINDS

    for name, kind in KINDS.items():
        assert SCHEMA["$defs"][f"settings_{name}"] == kind.settings.schema(), (
            f"regenerate $defs.settings_{name} from {kind.settings.__name__}.schema()")
        assert set(kind.settings.schema()["properties"]) == set(kind.settings.keys())
    applied = {rule["if"]["properties"]["controller"]["const"]: rule["then"]["properties"]["settings"]["$ref"]
               for rule in SCHEMA["$defs"]["mode"]["allOf"]}
    assert applied == {name: f"#/$defs/settings_{name}" for name in KINDS}


def _mode_values():
    """``(kind, key, value)``: per setting of every kind, values at and beyond its documented range."""
    from hybrid.control.kinds import KINDS

    edges = [True, None, "1", math.nan, math.inf, -math.inf, 0, -0.0, -1, 1, 2.5, 1e300]
    out = []
    for name, kind in KINDS.items():
        for key, node in kind.settings.schema()["properties"].items():
            values = list(edges)
            if node.get("type") == "number":
                low, high = node.get("exclusiveMinimum", node.get("minimum")), node["maximum"]
                values += [low, math.nextafter(low, -math.inf), math.nextafter(low, math.inf), high,
                           math.nextafter(high, math.inf), 5e-324]
            elif node.get("type") == "integer":
                values += [node["minimum"] - 1, node["minimum"], node["maximum"], node["maximum"] + 1, 2.0, 2.5]
            elif node.get("type") == "array":
                high = node["items"]["maximum"]
                values += [[1, 2], [1.0, 0.5], [0, 1], [1], [1, 2, 3], [high, 1], [math.nextafter(high, math.inf), 1],
                           [True, 1], [math.nan, 1], "ab"]
            else:
                values += [[1, 2], [3, 4], [1.0, 2.0], [2, 1], [1, 3], [True, 2], [1, 2, 3], [1.5, 2]]
            out += [(name, key, value) for value in values]
        out.append((name, "no_such_setting", 1.0))
    return out


MODE_VALUES = _mode_values()


@pytest.mark.parametrize("kind, key, value", MODE_VALUES,
                         ids=[f"{k}.{s}={v!r}" for k, s, v in MODE_VALUES])
def test_the_schema_admits_exactly_the_mode_settings_the_front_door_accepts(kind, key, value):
    """A mode of each kind with one setting: the schema and the kind's parser agree on it, and an
    accepted value is the value the parser keeps."""
    from hybrid.control.kinds import KINDS

    data = copy.deepcopy(BASE)
    data["modes"]["q1"] = {"controller": kind, "design": BASE["modes"]["q1"]["design"], "settings": {key: value}}
    try:
        parsed = KINDS[kind].settings.parse({key: value}, kind, lambda k: f"modes.q1.settings.{k}")
    except SpecError as exc:
        assert exc.where == f"modes.q1.settings.{key}" and ("found" in exc.message or "unknown" in exc.message)
        nan = isinstance(value, float) and math.isnan(value) or isinstance(value, list) and math.nan in value
        assert nan or not VALIDATOR.is_valid(data)       # JSON has no NaN, and a schema's bounds cannot refuse it
    else:
        assert VALIDATOR.is_valid(data)
        kept = getattr(parsed, key)
        assert kept == (tuple(value) if isinstance(value, list) else value)
        assert not isinstance(kept, bool) and not isinstance(kept, list)
