"""The front door: a spec's robot and simulation sections parsed once into frozen typed settings."""

from __future__ import annotations

import dataclasses
import gc
from pathlib import Path

import pytest
import yaml

from automata import load_spec
from automata.errors import SpecError
from hybrid import settings as front_door
from hybrid.errors import SimulationError
from hybrid.plant.realism import Realism
from hybrid.robot.model import Robot
from hybrid.settings import SimulationSettings, settings_of, with_settings
from hybrid.supervisor import Supervisor

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "field_robot.yaml"
TEXT = SPEC.read_text(encoding="utf-8")


def test_the_settings_are_the_raw_sections_typed():
    """Compared with the YAML read independently (PyYAML, not the project's loader)."""
    raw = yaml.safe_load(TEXT)
    settings = settings_of(load_spec(SPEC))
    assert settings.robot == Robot.from_spec(raw["robot"])
    sim, section = settings.simulation, raw["simulation"]
    assert (sim.plant, sim.duration, sim.control_rate, sim.trajectory) == (
        section["plant"], section["duration"], section["control_rate"], section["trajectory"])
    assert dict(sim.goal_tolerance) == section["goal_tolerance"]
    assert sim.branicky_tolerance == section["branicky_tolerance"]
    assert sim.realism == Realism.from_spec(section["realism"]) and sim.control_period == 1.0 / section["control_rate"]


def test_parsed_once_per_spec_object_and_dropped_with_it():
    spec = load_spec(SPEC)
    first = settings_of(spec)
    assert settings_of(spec) is first
    other = load_spec(SPEC)
    assert settings_of(other) == first and settings_of(other) is not first
    held = len(front_door._CACHE)
    del other
    gc.collect()
    assert len(front_door._CACHE) == held - 1


def test_frozen():
    settings = settings_of(load_spec(SPEC))
    with pytest.raises(dataclasses.FrozenInstanceError):
        settings.simulation.control_rate = 10.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        settings.simulation.goal_tolerance["position"] = 1.0  # type: ignore[index]


def test_an_empty_simulation_section_takes_the_defaults():
    text = TEXT[:TEXT.index("simulation:")]
    assert settings_of(load_spec(text)).simulation == SimulationSettings()


def test_with_settings_gives_a_copy_its_own_settings():
    spec = load_spec(SPEC)
    base = settings_of(spec)
    changed = dataclasses.replace(base, simulation=dataclasses.replace(base.simulation, control_rate=20.0))
    copy = with_settings(spec, changed)
    assert copy is not spec and settings_of(copy) is changed and settings_of(spec) is base
    assert Supervisor(copy).dt == 1.0 / 20.0 and Supervisor(spec).dt == 1.0 / 50.0


def test_a_run_overrides_plant_and_duration_checked():
    sim = settings_of(load_spec(SPEC)).simulation
    assert sim.for_run(plant="dynamic", duration=5).plant == "dynamic"
    assert sim.for_run(duration=5).duration == 5.0 and sim.for_run().duration == sim.duration
    with pytest.raises(SimulationError, match="unknown plant 'torque'") as info:
        sim.for_run(plant="torque")
    assert info.value.where == "--plant"
    with pytest.raises(SimulationError, match="duration: found -1, expected a positive number"):
        sim.for_run(duration=-1)


@pytest.mark.parametrize("old, new, error, path, message", [
    ("plant: kinematic", "plant: torque", SimulationError, "simulation.plant", "unknown plant 'torque'"),
    ("control_rate: 50.0", "control_rate: -5", SpecError, "simulation.control_rate",
     "control_rate: found -5, expected a positive number (Hz)"),
    ("control_rate: 50.0", "control_rat: 50.0", SpecError, "simulation.control_rat", "unknown key 'control_rat'"),
    ("branicky_tolerance: 1.0e-6", "branicky_tolerance: -1", SpecError, "simulation.branicky_tolerance",
     "branicky_tolerance: found -1, expected a non-negative number"),
])
def test_bad_simulation_settings_are_located(old, new, error, path, message):
    assert TEXT.count(old) == 1
    with pytest.raises(error) as info:
        settings_of(load_spec(TEXT.replace(old, new)))
    assert message in info.value.message and info.value.where.endswith(f": {path}")


@pytest.mark.parametrize("value", ["{a: 1}", "[kinematic]", "3"])
def test_a_plant_that_is_no_name_is_a_located_error(tmp_path, value):
    """A mapping, a list or a number where a plant name belongs is a located error, never a TypeError."""
    path = tmp_path / "spec.yaml"
    path.write_text(TEXT.replace("  plant: kinematic ", f"  plant: {value} ", 1), encoding="utf-8")
    with pytest.raises(SpecError, match="expected a string, found") as info:
        settings_of(load_spec(path))
    assert ":157: simulation.plant:" in str(info.value)


def test_every_mode_s_settings_are_its_kind_s_typed_object():
    """Compared with the YAML read independently: the given keys are the raw values, the rest defaults."""
    from hybrid.control.kinds import KINDS

    raw = yaml.safe_load(TEXT)["modes"]
    modes = settings_of(load_spec(SPEC)).modes
    assert set(modes) == set(raw)
    for name, entry in raw.items():
        cls = KINDS[entry["controller"]].settings
        assert type(modes[name]) is cls
        given = entry.get("settings", {})
        for f in dataclasses.fields(cls):
            expected = given.get(f.name, f.default)
            assert getattr(modes[name], f.name) == (tuple(expected) if isinstance(expected, list) else expected)
    assert modes["q0"].eta_ref_factor == 2.0 and modes["q1"].pair == (1, 2) and modes["q2"].pair == (3, 4)
    with pytest.raises(dataclasses.FrozenInstanceError):
        modes["q1"].pair = (3, 4)  # type: ignore[misc]
    with pytest.raises(TypeError):
        modes["q1"] = modes["q2"]  # type: ignore[index]


@pytest.mark.parametrize("old, new, path, message", [
    ("settings: {eta_ref_factor: 2.0}", "settings: {eta_ref_fator: 2.0}", "modes.q0.settings.eta_ref_fator",
     "unknown setting 'eta_ref_fator' of controller 'start' (did you mean 'eta_ref_factor'?); expected one of: "
     "speed_floor, approach_tol, eta_ref_factor, start_ramp"),
    ("settings: {pair: [1, 2]}", "settings: {pair: [1, 2], lookahead: 1.0}", "modes.q1.settings.lookahead",
     "unknown setting 'lookahead' of controller 'feedback_linearization'; expected one of: pair"),
    ("settings: {eta_ref_factor: 2.0}", "settings: {eta_ref_factor: two}", "modes.q0.settings.eta_ref_factor",
     "eta_ref_factor: found 'two', expected a positive number of at most 1000"),
    ("settings: {eta_ref_factor: 2.0}", "settings: {eta_ref_factor: true}", "modes.q0.settings.eta_ref_factor",
     "eta_ref_factor: found True, expected a positive number of at most 1000"),
    ("settings: {eta_ref_factor: 2.0}", "settings: {eta_ref_factor: 2.0, start_ramp: 1e6}",
     "modes.q0.settings.start_ramp", "start_ramp: found 1000000.0, expected a positive number of at most 86400 s"),
    ("settings: {pair: [3, 4]}", "settings: {pair: [3, true]}", "modes.q2.settings.pair",
     "pair: found [3, True], expected two wheels on one side ([1, 2] or [3, 4])"),
    ("controller: cross_driving", "controller: cross_driving\n    settings: {omega_gain: -3}",
     "modes.q3.settings.omega_gain", "omega_gain: found -3, expected a positive number of at most 10000 1/s"),
])
def test_bad_mode_settings_are_located_at_the_front_door(old, new, path, message):
    assert TEXT.count(old) == 1
    with pytest.raises(SpecError) as info:
        settings_of(load_spec(TEXT.replace(old, new)))
    assert info.value.message == message and info.value.where.endswith(f": {path}")


def test_a_kind_without_settings_refuses_any():
    from hybrid.control.swerve import SwerveSettings

    with pytest.raises(SpecError, match=r"unknown setting 'gain' of controller 'swerve'; expected none") as info:
        SwerveSettings.parse({"gain": 1.0}, "swerve", lambda key: f"modes.s.settings.{key}")
    assert info.value.where == "modes.s.settings.gain"
    assert SwerveSettings.parse({}, "swerve", str) == SwerveSettings()


def test_mode_overrides_are_checked_like_the_spec_s_own():
    from hybrid.settings import mode_override

    spec = load_spec(SPEC)
    assert mode_override(spec, "q4", {"align_speed": 0.02}) == dataclasses.replace(
        settings_of(spec).modes["q4"], align_speed=0.02)
    assert mode_override(spec, "q1", {"pair": [3.0, 4.0]}).pair == (3, 4)
    with pytest.raises(SpecError, match="align_speed: found -0.5, expected a positive number") as info:
        mode_override(spec, "q4", {"align_speed": -0.5})
    assert info.value.where.endswith(": modes.q4.settings.align_speed")
    with pytest.raises(SpecError, match="unknown setting 'pair' of controller 'stop'"):
        mode_override(spec, "q4", {"pair": [1, 2]})
