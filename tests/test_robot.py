"""Robot construction from the real spec, every bad-input message, and singularity reports."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from automata import load_spec
from automata.errors import SpecError
from hybrid.robot.model import Limits, Robot
from hybrid.settings import settings_of

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"
TEXT = SPEC.read_text()
SECTION = yaml.safe_load(TEXT)["robot"]
ROBOT = Robot.from_spec(SECTION)


def test_from_loaded_spec_equals_from_plain_section():
    robot = settings_of(load_spec(SPEC)).robot
    assert robot == ROBOT
    assert robot.xs == (0.5, -0.5, 0.5, -0.5) and robot.ys == (0.4, 0.4, -0.4, -0.4)
    assert robot.names == ("front_left", "rear_left", "front_right", "rear_right")
    assert robot.limits == Limits(steering_rate=3.0, wheel_speed=3.0, drive_torque=60.0, wheel_angle_step=0.2)
    assert (robot.wheel_radius, robot.frame_mass, robot.wheel_mass) == (0.2, 120.0, 8.0)
    assert (robot.frame_inertia, robot.wheel_inertia) == (25.0, 0.16)


def test_wheels_1_and_2_share_the_left_side():
    assert ROBOT.ys[0] > 0 and ROBOT.ys[1] > 0 and ROBOT.ys[2] < 0 and ROBOT.ys[3] < 0
    assert ROBOT.xs[0] > ROBOT.xs[1] and ROBOT.xs[2] > ROBOT.xs[3]


def test_polar_wheel_positions():
    section = dict(SECTION)
    section["wheels"] = [{"l": ROBOT.l[k], "gamma": ROBOT.gamma[k]} for k in range(4)]
    robot = Robot.from_spec(section)
    np.testing.assert_allclose(robot.xs, ROBOT.xs, atol=1e-15)
    np.testing.assert_allclose(robot.ys, ROBOT.ys, atol=1e-15)
    assert robot.names == ROBOT.names


def test_defaults_without_optional_keys():
    robot = Robot.from_spec({"wheels": SECTION["wheels"]})
    assert robot.limits == Limits()
    assert math.isinf(robot.limits.drive_torque)
    assert robot.kind == "four_wheel_steer"


def test_with_mass_scale():
    heavy = ROBOT.with_mass_scale(1.5)
    assert heavy.frame_mass == 180.0 and heavy.wheel_inertia == pytest.approx(0.24)
    assert heavy.xs == ROBOT.xs


def _bad(old: str, new: str):
    assert old in TEXT
    return load_spec(TEXT.replace(old, new, 1))


BAD = [
    ("- {name: front_right, x: 0.5, y: -0.4}", "- {name: front_right, x: 0.5, y: 0.4}",
     "robot.wheels[2]", "wheel 3 (front_right) coincides with wheel 1 (front_left)"),
    ("wheel_radius: 0.2", "wheel_radius: 0.0", "robot.wheel_radius", "expected a positive number, found 0.0"),
    ("wheel_radius: 0.2", "wheel_radius: -0.2", "robot.wheel_radius", "expected a positive number"),
    ("frame_mass: 120.0", "frame_mass: -1", "robot.frame_mass", "expected a positive number, found -1.0"),
    ("wheel_mass: 8.0", "wheel_mass: 0", "robot.wheel_mass", "expected a positive number"),
    ("frame_inertia: 25.0", "frame_inertia: 0.0", "robot.frame_inertia", "expected a positive number"),
    ("wheel_inertia: 0.16", "wheel_inertia: -0.16", "robot.wheel_inertia", "expected a positive number"),
    ("- {name: rear_left, x: -0.5, y: 0.4}", "- {name: rear_left, x: abc, y: 0.4}",
     "robot.wheels[1].x", "expected a number, found 'abc'"),
    ("kind: four_wheel_steer", "kind: four_wheel_ster", "robot.kind",
     "unknown robot kind 'four_wheel_ster' (did you mean 'four_wheel_steer'?)"),
    ("wheel_mass: 8.0", "wheel_mas: 8.0", "robot.wheel_mas", "unknown key 'wheel_mas' (did you mean 'wheel_mass'?)"),
    ("- {name: rear_left, x: -0.5, y: 0.4}", "- {name: rear_left, x: -0.5, yy: 0.4}",
     "robot.wheels[1].yy", "unknown key 'yy' (did you mean 'y'?)"),
    ("- {name: rear_left, x: -0.5, y: 0.4}", "- {name: rear_left, x: -0.5, l: 0.4}",
     "robot.wheels[1]", "found the keys l, x; expected the wheel position as x and y, or as l and gamma (exactly one "
                        "pair)"),
    ("- {name: rear_left, x: -0.5, y: 0.4}", "- {name: rear_left, x: -0.5}",
     "robot.wheels[1]", "missing key 'y'"),
    ("- {name: rear_left, x: -0.5, y: 0.4}", "- {name: rear_left, l: -0.5, gamma: 0.4}",
     "robot.wheels[1].l", "expected a non-negative number"),
    ("- {name: rear_left, x: -0.5, y: 0.4}", "- {name: 7, x: -0.5, y: 0.4}",
     "robot.wheels[1].name", "expected a string, found 7"),
    ("    - {name: rear_right, x: -0.5, y: -0.4}\n", "", "robot.wheels", "found 3 wheels"),
    ("- {name: rear_left, x: -0.5, y: 0.4}", "- 3", "robot.wheels[1]", "expected a mapping, found int"),
    ("drive_torque: 60.0", "drive_torque: 0.0", "robot.limits.drive_torque", "expected a positive number"),
    ("drive_torque: 60.0", "drive_torq: 60.0", "robot.limits.drive_torq",
     "unknown key 'drive_torq' (did you mean 'drive_torque'?)"),
]


@pytest.mark.parametrize("old, new, path, message", BAD, ids=[b[3][:30] for b in BAD])
def test_bad_robot_sections_raise_located_spec_errors(old, new, path, message):
    spec = _bad(old, new)
    with pytest.raises(SpecError) as info:
        settings_of(spec)
    assert message in info.value.message
    assert info.value.where.startswith("<string>:")
    assert info.value.where.endswith(f": {path}")
    assert str(info.value).startswith(info.value.where)


def test_plain_dict_errors_carry_the_yaml_path():
    section = dict(SECTION, wheel_radius=-1.0)
    with pytest.raises(SpecError) as info:
        Robot.from_spec(section)
    assert info.value.where == "robot.wheel_radius"
    with pytest.raises(SpecError, match="expected a mapping, found list"):
        Robot.from_spec([1, 2])


@pytest.mark.parametrize("path, value", [("frame_mass", math.nan), ("wheel_radius", math.inf)])
def test_non_finite_numbers_in_a_plain_section(path, value):
    # the YAML loader already refuses .nan/.inf in files; a dict built in code may hold them
    with pytest.raises(SpecError, match=f"expected a finite number, found {value}") as info:
        Robot.from_spec(dict(SECTION, **{path: value}))
    assert info.value.where == f"robot.{path}"
    wheels = [dict(w) for w in SECTION["wheels"]]
    wheels[1]["x"] = value
    with pytest.raises(SpecError, match="expected a finite number") as info:
        Robot.from_spec(dict(SECTION, wheels=wheels))
    assert info.value.where == "robot.wheels[1].x"


def test_bad_pair_is_a_value_error():
    with pytest.raises(ValueError, match="pair must be two different wheel numbers"):
        ROBOT.sigma(0.1, 0.2, pair=(1, 1))
    with pytest.raises(ValueError, match="pair must be two different wheel numbers"):
        ROBOT.sigma(0.1, 0.2, pair=(0, 5))


def _finite(*values):
    return all(np.all(np.isfinite(np.asarray(v, dtype=float))) for v in values)


def test_cross_driving_is_reported_never_nan():
    beta = [math.pi / 2] * 4
    for pair in ((1, 2), (3, 4)):
        report = ROBOT.singularity(beta, eta=1.0, pair=pair)
        assert report.singular and "sigma_zero" in report.flags
        assert "undetermined" in report.reason
        assert math.isinf(report.condition) and report.icr is None
        b1, b2 = beta[pair[0] - 1], beta[pair[1] - 1]
        others = ROBOT.other_pair(b1, b2, pair, current=[1.0, 1.2])
        np.testing.assert_array_equal(others, [1.0, 1.2])          # undetermined: kept
        assert ROBOT.eta(beta, [0.0, 1.0, 0.0], pair) == 0.0
        assert _finite(ROBOT.sigma(b1, b2, pair), ROBOT.sigma_derivative(b1, b2, pair),
                       ROBOT.delta(b1, b2, 1.0, 0.0, pair), ROBOT.drift(b1, b2, 1.0, 0.0, pair))


def test_rest_is_reported():
    beta = ROBOT.complete_angles(0.3, -0.2)
    report = ROBOT.singularity(beta, eta=0.0)
    assert report.singular and report.flags == ("rest",) and "at rest" in report.reason
    assert math.isinf(report.condition)


def test_icr_on_a_wheel_is_reported():
    report = ROBOT.singularity([0.3, math.pi / 2, 0.0, 0.0], eta=1.0)
    assert "icr_on_wheel_1" in report.flags and report.singular
    np.testing.assert_allclose(report.icr, (ROBOT.xs[0], ROBOT.ys[0]), atol=1e-12)


def test_pure_translation_is_informational():
    report = ROBOT.singularity([0.2] * 4, eta=1.0)
    assert report.flags == ("pure_translation",) and not report.singular and report.reason == ""
    assert 1.0 <= report.condition < 1e8


def test_regular_state_and_ill_conditioning():
    beta = ROBOT.complete_angles(0.3, -0.2)
    report = ROBOT.singularity(beta, eta=0.8)
    assert not report.singular and report.flags == ()
    assert math.isclose(report.condition, np.linalg.cond(ROBOT.delta(0.3, -0.2, 0.8, 0.0)))
    tight = ROBOT.singularity(beta, eta=0.8, max_condition=1.0)
    assert tight.singular and tight.flags == ("ill_conditioned",)


def test_other_pair_follows_icr_and_180_rule():
    b1, b2 = 0.3, -0.2
    others = ROBOT.other_pair(b1, b2)
    shifted = ROBOT.other_pair(b1, b2, current=others + math.pi - 0.1)
    np.testing.assert_allclose(shifted, others + math.pi, atol=1e-12)
    back = ROBOT.other_pair(others[0], others[1], pair=(3, 4))
    np.testing.assert_allclose(back, [b1, b2], atol=1e-12)


def test_eta_recovers_the_driving_rate():
    beta = ROBOT.complete_angles(0.3, -0.2)
    sig = ROBOT.sigma(0.3, -0.2)
    assert math.isclose(ROBOT.eta(beta, 0.7 * sig), 0.7)


SPECIAL = [0.0, math.pi / 2, -math.pi / 2, math.pi, 1e-300]


@settings(max_examples=80, deadline=None)
@given(st.lists(st.one_of(st.sampled_from(SPECIAL), st.floats(-4.0, 4.0)), min_size=4, max_size=4),
       st.sampled_from([0.0, 1e-300, 0.5]), st.sampled_from([(1, 2), (3, 4)]),
       st.lists(st.sampled_from([0.0, 0.3, -1.0]), min_size=3, max_size=3))
def test_nothing_returns_nan_at_special_configurations(beta, eta, pair, twist):
    from hybrid.robot import dynamics

    i, j = pair[0] - 1, pair[1] - 1
    b1, b2 = beta[i], beta[j]
    report = ROBOT.singularity(beta, eta, 0.0, pair)
    assert isinstance(report.singular, bool) and not math.isnan(report.condition)
    assert not math.isnan(report.sigma_norm)
    assert _finite(ROBOT.sigma(b1, b2, pair), ROBOT.sigma_derivative(b1, b2, pair),
                   ROBOT.delta(b1, b2, eta, 0.3, pair), ROBOT.drift(b1, b2, eta, 0.3, pair),
                   ROBOT.complete_angles(b1, b2, pair, beta), ROBOT.eta(beta, twist, pair),
                   ROBOT.wheel_states(*twist, current_angles=beta), ROBOT.wheel_angle_rates(beta, twist, twist),
                   ROBOT.twist_from_wheels(beta, [0.0, 1.0, 0.0, 1.0])[0],
                   ROBOT.computed_torque(beta, eta, [0.1, 0.2], 0.3, pair),
                   ROBOT.drive_torques(beta, [0.1, 0.0, 0.0, 0.0], twist, twist),
                   dynamics.acceleration(ROBOT, beta, [0.1, 0.0, 0.0, 0.0], twist, [1.0, 0.0, 0.0, 0.0]))
    centre = ROBOT.icr(b1, b2, pair)
    assert centre is None or _finite(centre)
