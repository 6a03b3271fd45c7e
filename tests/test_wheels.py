"""General wheel constraints (seed 000): constraint rows and the maneuverability table."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from automata.errors import SpecError
from hybrid.robot.model import Robot
from hybrid.robot.wheels import Wheel, WheelSet, load_wheelset

ROOT = Path(__file__).resolve().parents[1]
WHEELSETS = ROOT / "specs" / "wheelsets"
ROBOT = Robot.from_spec(yaml.safe_load((ROOT / "specs" / "field_robot.yaml").read_text())["robot"])

# seed 000's table, (δ_M, δ_m, δ_s)
TABLE = {"omnidirectional": (3, 3, 0), "differential": (2, 2, 0), "omni_steer": (3, 2, 1),
         "tricycle": (2, 1, 1), "two_steer": (3, 1, 2)}


@pytest.mark.parametrize("name", sorted(TABLE))
def test_seed_000_maneuverability_table(name):
    degrees = load_wheelset(WHEELSETS / f"{name}.yaml").degrees()
    assert degrees.triple == TABLE[name]
    assert degrees.maneuverability == degrees.mobility + degrees.steerability


def test_the_4ws_robot_has_full_maneuverability():
    from_robot = WheelSet.from_robot(ROBOT).degrees()
    from_file = load_wheelset(WHEELSETS / "four_wheel_steer.yaml").degrees()
    assert from_robot.triple == from_file.triple == (3, 1, 2)


def test_degrees_at_given_configurations():
    wheels = WheelSet.from_robot(ROBOT)
    assert wheels.degrees([0.1, 0.5, -0.7, 1.2]).mobility == 0           # incompatible: cannot move
    cross = wheels.degrees([math.pi / 2] * 4)
    assert cross.triple == (3, 1, 2)
    turning = wheels.degrees(ROBOT.complete_angles(0.3, -0.2))
    assert turning.triple == (3, 1, 2)


def test_fixed_rows_match_seed_000_up_to_sign():
    """Seed 000 writes the wheel at polar (l, α) with plane angle β from the radius:
    sliding [cos(α+β), sin(α+β), l sin β], rolling [sin(α+β), −cos(α+β), −l cos β]."""
    length, alpha, beta = 0.4, 0.7, -0.3
    wheel = Wheel("fixed", length * math.cos(alpha), length * math.sin(alpha), angle=alpha + beta + math.pi / 2)
    wheels = WheelSet("one", (wheel,))
    np.testing.assert_allclose(wheels.sliding_rows()[0],
                               -np.array([math.cos(alpha + beta), math.sin(alpha + beta), length * math.sin(beta)]),
                               atol=1e-15)
    np.testing.assert_allclose(wheels.rolling_rows()[0],
                               -np.array([math.sin(alpha + beta), -math.cos(alpha + beta), -length * math.cos(beta)]),
                               atol=1e-15)


def test_differential_rows_match_the_seed_example():
    wheels = load_wheelset(WHEELSETS / "differential.yaml")
    rolling = wheels.rolling_rows()[:2]
    sliding = wheels.sliding_rows()[:2]
    length = 0.25
    # seed: right [1, 0, l], left [1, 0, −l] (rolling, up to the spin sign); sliding [0, 1, 0]
    np.testing.assert_allclose(np.abs(rolling), [[1, 0, length], [1, 0, length]], atol=1e-15)
    np.testing.assert_allclose(rolling[0], [1, 0, -length], atol=1e-15)
    np.testing.assert_allclose(np.abs(sliding), [[0, 1, 0], [0, 1, 0]], atol=1e-15)


def test_castor_sliding_constraint_is_absorbed_by_the_steering_rate():
    d, angle, w = 0.05, 0.6, np.array([0.4, -0.2, 0.7])
    castor = Wheel("castor", -0.3, 0.1, angle=angle, offset=d)
    row = WheelSet("c", (castor,)).sliding_rows()[0]
    beta_rate = float(row @ w) / d           # [..] w − d β̇ = 0

    def contact(t):
        """Contact point in the field frame; the body starts at the origin."""
        th = w[2] * t
        b = angle + beta_rate * t
        ax = np.array([castor.x, castor.y])
        c, s = math.cos(th), math.sin(th)
        rot = np.array([[c, -s], [s, c]])
        origin = np.array([w[0], w[1]]) * t       # first order in t suffices for the derivative
        return origin + rot @ (ax - d * np.array([math.cos(b), math.sin(b)]))

    h = 1e-6
    velocity = (contact(h) - contact(-h)) / (2 * h)
    normal = np.array([-math.sin(angle), math.cos(angle)])
    assert abs(velocity @ normal) < 1e-8


def test_swedish_rolling_row_is_the_velocity_along_the_roller_direction():
    gamma, angle, w = 0.4, 1.1, np.array([0.3, 0.5, -0.6])
    wheel = Wheel("swedish", 0.2, -0.3, angle=angle, roller=gamma)
    row = WheelSet("s", (wheel,)).rolling_rows()[0]
    centre = np.array([w[0] - w[2] * wheel.y, w[1] + w[2] * wheel.x])
    assert math.isclose(row @ w, centre @ [math.cos(angle + gamma), math.sin(angle + gamma)], abs_tol=1e-15)


def test_plain_dict_wheelset():
    wheels = load_wheelset({"name": "ball", "wheels": [{"kind": "spherical", "x": 0.0, "y": 0.0}]})
    assert wheels.degrees().triple == (3, 3, 0)


VALID = "hybridctl_wheelset: 1\nname: t\nwheels:\n  - {kind: fixed, x: 0.0, y: 0.2, angle: 0.0}\n"
BAD = [
    ("kind: fixed", "kind: fixd", "wheels[0].kind", "unknown wheel kind 'fixd' (did you mean 'fixed'?)"),
    ("kind: fixed", "kind: omni", "wheels[0].kind", "unknown wheel kind 'omni'; expected one of: fixed"),
    (", angle: 0.0", "", "wheels[0]", "a fixed wheel: found no 'angle'; expected the keys x, y, angle"),
    ("angle: 0.0", "angle: 0.0, offset: 0.1", "wheels[0].offset", "unknown key 'offset'"),
    ("{kind: fixed, x: 0.0, y: 0.2, angle: 0.0}", "{kind: swedish, x: 0.0, y: 0.2, angle: 0.0, roller: 2.0}",
     "wheels[0].roller", "found a Swedish roller angle 2.0; expected one in (-pi/2, pi/2)"),
    ("{kind: fixed, x: 0.0, y: 0.2, angle: 0.0}", "{kind: castor, x: 0.0, y: 0.2, offset: 0.0}",
     "wheels[0].offset", "expected a positive number, found 0.0"),
    ("{kind: fixed, x: 0.0, y: 0.2, angle: 0.0}", "{kind: castor, x: 0.0, y: 0.2}",
     "wheels[0]", "a castor wheel: found no 'offset'; expected the keys x, y, offset"),
    ("x: 0.0", "x: zero", "wheels[0].x", "expected a number, found 'zero'"),
    ("y: 0.2,", "y: 0.2, radius: -1,", "wheels[0].radius", "expected a positive number"),
    ("  - {kind: fixed, x: 0.0, y: 0.2, angle: 0.0}\n", "  - 5\n", "wheels[0]", "expected a mapping, found int"),
    ("name: t", "nam: t", "<string>:2: nam", "unknown key 'nam' (did you mean 'name'?)"),
    ("wheels:\n  - {kind: fixed, x: 0.0, y: 0.2, angle: 0.0}\n", "wheels: []\n", "wheels",
     "expected a non-empty list of wheels"),
    ("hybridctl_wheelset: 1", "hybridctl_wheelset: 2", "<string>:1: hybridctl_wheelset",
     "unsupported wheel-set format: found 2, expected 1"),
    ("hybridctl_wheelset: 1", "hybridctl_wheelset: true", "<string>:1: hybridctl_wheelset",
     "unsupported wheel-set format: found True, expected 1"),
]


@pytest.mark.parametrize("old, new, path, message", BAD, ids=[b[3][:30] for b in BAD])
def test_bad_wheelsets_raise_located_spec_errors(old, new, path, message):
    assert old in VALID
    with pytest.raises(SpecError) as info:
        load_wheelset(VALID.replace(old, new, 1))
    assert message in info.value.message
    assert info.value.where.startswith("<string>:") and info.value.where.endswith(path)


def test_top_level_must_be_a_mapping():
    with pytest.raises(SpecError, match="expected a mapping with a wheels list, found list") as info:
        load_wheelset("- 1\n- 2\n")
    assert info.value.where == "<string>"


def test_non_finite_number_in_a_dict():
    with pytest.raises(SpecError, match="expected a finite number, found nan") as info:
        load_wheelset({"wheels": [{"kind": "spherical", "x": math.nan, "y": 0.0}]})
    assert info.value.where == "wheels[0].x"
