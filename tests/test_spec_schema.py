"""``specs/spec.schema.json`` admits what the parsers accept and rejects what they reject
(robot and simulation sections: wheels as ``{x, y}`` or ``{l, gamma}``, every realism key)."""

from __future__ import annotations

import copy
import json
import math
import re
from pathlib import Path

import pytest
import yaml

from automata import load_spec
from automata.errors import SpecError
from automata.yamlsafe import load_yaml
from hybrid.plant import realism as realism_module
from hybrid.plant.realism import Realism
from hybrid.robot import settings as robot_spec
from hybrid.robot.model import Robot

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


def test_every_simulation_key_the_code_reads_is_in_the_schema():
    read = set()
    for folder in ("automata", "hybrid", "verify", "hybridctl"):
        for path in (ROOT / folder).rglob("*.py"):
            text = path.read_text(encoding="utf-8")
            read |= set(re.findall(r"simulation\.get\(\s*\"(\w+)\"", text))
            read |= set(re.findall(r"simulation\[\s*\"(\w+)\"\s*\]", text))
    assert {"control_rate", "plant", "duration", "trajectory", "realism"} <= read
    assert read <= _properties("$defs", "simulation")


def test_a_spec_with_polar_wheels_validates_and_loads_the_same_robot(tmp_path):
    text = _polar(TEXT).replace("    seed: 0\n", "    seed: 0\n    slip_interval: 0.25\n")
    path = tmp_path / "polar.yaml"
    path.write_text(text, encoding="utf-8")
    VALIDATOR.validate(load_yaml(text).data)
    spec = load_spec(path)
    polar, cartesian = Robot.from_spec(spec), Robot.from_spec(load_spec(ROOT / "specs" / "field_robot.yaml"))
    assert polar.names == cartesian.names
    assert polar.xs == pytest.approx(cartesian.xs, abs=1e-12)
    assert polar.ys == pytest.approx(cartesian.ys, abs=1e-12)
    assert Realism.from_spec(spec).slip_interval == 0.25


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
    return Robot.from_spec(spec), Realism.from_spec(spec)


def test_empty_realism_and_noise_sections_are_admitted_by_both():
    data = _with("simulation", lambda s: s["realism"].update(sensor_noise=None))
    VALIDATOR.validate(data)
    assert _runtime(data)[1].ideal
    data = _with("simulation", lambda s: _set(s, "realism", None))
    VALIDATOR.validate(data)
    assert _runtime(data)[1] == Realism()
