"""What each controller kind tracks: one statement for the runtime and the verifier."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from _verify_support import plan, spec_text

from automata import load_spec
from automata.errors import SpecError
from hybrid.control.mode_reference import (
    ModeReference,
    StartSettings,
    reference_kind,
    resets_position,
    start_line,
    start_speed,
    steps_reference,
)
from hybrid.control.rest import StartController
from hybrid.plan.reference import Reference
from hybrid.settings import mode_override, settings_of

# wheel 1 at (0.5, 0.4) and wheel 2 at (-0.5, 0.4), written in polar form (l, gamma)
POLAR = {"{name: front_left, x: 0.5, y: 0.4}": "{name: front_left, l: 0.6403124237, gamma: 0.6747409422}",
         "{name: rear_left, x: -0.5, y: 0.4}": "{name: rear_left, l: 0.6403124237, gamma: 2.4668517114}"}


def test_kinds_of_the_default_modes(spec):
    kinds = {name: reference_kind(mode) for name, mode in spec.automaton.modes.items()}
    assert kinds == {"q0": "start", "q1": "trajectory", "q2": "trajectory", "q3": "trajectory", "q4": "hold",
                     "q5": "trajectory"}                # q5 turns onto the trajectory's heading
    assert [name for name, mode in spec.automaton.modes.items() if resets_position(mode)] == ["q0"]
    modes = spec.automaton.modes
    stepping = {(t.source, t.target) for t in spec.automaton.transitions
                if steps_reference(modes[t.source], modes[t.target])}
    assert stepping == {("q4", "q0"), ("q0", "q1"), ("q0", "q2"), ("q0", "q3")}        # not into q4 at a stop


def test_start_speed_is_f_n_l12_for_cartesian_and_polar_wheels(spec, robot):
    q0 = spec.automaton.modes["q0"]
    w1, w2 = spec.robot["wheels"][:2]
    l12 = math.dist((w1["x"], w1["y"]), (w2["x"], w2["y"]))
    settings = settings_of(spec).modes["q0"]
    assert start_speed(robot, spec, settings) == pytest.approx(2.0 * spec.value("n") * l12, rel=1e-12)
    assert start_speed(robot, spec, settings) == StartController(q0, robot, spec, settings).speed
    polar = load_spec(spec_text(POLAR))
    assert "x" not in polar.robot["wheels"][0]
    assert start_speed(settings_of(polar).robot, polar, settings_of(polar).modes["q0"]) == pytest.approx(
        start_speed(robot, spec, settings), rel=1e-9)
    tripled = mode_override(spec, "q0", {"eta_ref_factor": 3})
    assert start_speed(robot, spec, tripled) == pytest.approx(1.5 * start_speed(robot, spec, settings))


def test_start_speed_errors_are_located(spec, robot):
    with pytest.raises(SpecError, match=r"modes\.q0\.settings\.eta_ref_factor.*positive number"):
        mode_override(spec, "q0", {"eta_ref_factor": 0})
    no_n = dataclasses.replace(spec, parameters={k: v for k, v in spec.parameters.items() if k != "n"})
    with pytest.raises(SpecError, match=r"parameters.*found no parameter 'n'"):
        start_speed(robot, no_n, StartSettings())


def test_start_line_points_toward_the_next_motion_and_integrates_its_velocity():
    pose, beta = (1.0, 2.0, 0.5), np.full(4, 0.3)
    ahead = start_line(pose, beta, (math.cos(0.8), math.sin(0.8)), 4.0, 0.2, 1.5)
    behind = start_line(pose, beta + math.pi, (-math.cos(0.8), -math.sin(0.8)), 4.0, 0.2, 1.5)
    assert ahead.kind == "start" and ahead.point == (1.0, 2.0, 0.5) and ahead.time == 4.0 and ahead.ramp == 1.5
    np.testing.assert_allclose(ahead.direction, (math.cos(0.8), math.sin(0.8)), atol=1e-12)
    np.testing.assert_allclose(behind.direction, (-math.cos(0.8), -math.sin(0.8)), atol=1e-12)
    ignored = tuple(range(9))
    np.testing.assert_allclose(ahead.values(4.0, ignored), (1.0, 2.0, 0.5) + (0.0,) * 6)   # at rest at entry
    h = 1e-5
    for t in (4.3, 5.0, 5.4, 6.0, 7.0):          # inside the ramp and after it: velocity and acceleration
        lo, mid, hi = (np.array(ahead.values(u, ignored)) for u in (t - h, t, t + h))
        np.testing.assert_allclose((hi[0:3] - lo[0:3]) / (2 * h), mid[3:6], atol=1e-8)
        np.testing.assert_allclose((hi[3:6] - lo[3:6]) / (2 * h), mid[6:9], atol=1e-6)
        assert mid[2] == 0.5 and mid[5] == mid[8] == 0.0                   # heading held
    assert math.hypot(*ahead.values(5.5, ignored)[3:5]) == pytest.approx(0.2)
    # the smootherstep's mean rate is one half: after the ramp the line lags a constant speed by ramp / 2
    assert math.hypot(ahead.values(7.0, ignored)[0] - 1.0, ahead.values(7.0, ignored)[1] - 2.0) == pytest.approx(
        0.2 * (3.0 - 0.75))


def test_hold_tracks_the_trajectory_until_the_next_start_then_its_pose():
    reference = Reference.of(plan("straight"))
    values = reference.values(3.0)
    hold = ModeReference.hold((5.0, -1.0, 0.25), until=4.0)
    assert hold.values(3.0, values) == values                            # before: the trajectory itself
    assert hold.values(4.0, values) == (5.0, -1.0, 0.25) + (0.0,) * 6    # from the start on: the pose
    assert ModeReference.hold((5.0, -1.0, 0.25)).values(0.0, values)[:3] == (5.0, -1.0, 0.25)
    assert ModeReference("trajectory").values(3.0, values) == values
    pose, velocity, acceleration = ModeReference("trajectory").state(3.0, reference)
    np.testing.assert_array_equal(np.concatenate([pose, velocity, acceleration]), values)


def test_verifier_runs_the_same_schedule_with_polar_wheels(spec):
    from verify.run import nominal_run

    polar = load_spec(spec_text(POLAR))
    cartesian = nominal_run(spec, plan("sideways"))
    assert "q0" in cartesian.modes
    assert [(s.time, s.target) for s in nominal_run(polar, plan("sideways")).switches] == \
        [(s.time, s.target) for s in cartesian.switches]


def test_angle_helpers_take_arrays_equal_to_their_scalar_values():
    """One copy of wrap_pi / wrap_half_pi / beta_spread for the runtime (floats) and the verifier (arrays)."""
    import math

    import numpy as np

    from hybrid.control import measurement as mr

    rng = np.random.default_rng(7)
    angles = np.concatenate([rng.uniform(-20, 20, 500), [math.pi, -math.pi, 0.5 * math.pi, -0.5 * math.pi, 0.0]])
    assert np.array_equal(mr.wrap_pi(angles), [mr.wrap_pi(float(a)) for a in angles])
    assert np.array_equal(mr.wrap_half_pi(angles), [mr.wrap_half_pi(float(a)) for a in angles])
    assert mr.wrap_pi(math.pi) == math.pi and mr.wrap_half_pi(-0.5 * math.pi) == 0.5 * math.pi
    rows = rng.uniform(-7, 7, (300, 4))
    rows[:50, 1:] = rows[:50, :1] + math.pi * rng.integers(-2, 3, (50, 3))     # parallel modulo pi
    spread = mr.beta_spread(rows)
    assert np.array_equal(spread, [mr.beta_spread(list(r)) for r in rows])
    assert np.all(spread[:50] < 1e-12) and np.all((spread >= 0) & (spread <= 0.5 * math.pi))


def test_initial_wheels_and_the_stop_alignment_rules():
    import math
    from types import SimpleNamespace

    import numpy as np

    from hybrid.control.mode_reference import (
        StopSettings,
        align_command,
        aligned_wheels,
        alignment_error,
        initial_wheels,
        next_motion_direction,
        stop_aligns,
    )

    start = SimpleNamespace(start_pose=np.array([0.0, 2.0, 0.0]), start_direction=np.array([1.0, 0.0]))
    pose = np.array([0.0, 0.0, 0.25])
    beta = initial_wheels(pose, start, 0.1)                # far from the start pose: toward it (+y)
    assert np.allclose(np.cos(beta + 0.25) * 1.0, 0.0, atol=1e-12)
    near = initial_wheels(np.array([0.0, 1.95, 0.0]), start, 0.1)
    assert np.allclose(near, 0.0)                           # near: along the first motion (+x)
    rows = next_motion_direction(np.array([[0.0, 0.0], [0.0, 1.95]]), start, 0.1)
    assert np.allclose(rows, [[0.0, 1.0], [1.0, 0.0]])
    assert next_motion_direction(pose, SimpleNamespace(start_pose=None, start_direction=None), 0.1) is None
    assert np.all(initial_wheels(pose, SimpleNamespace(start_pose=None, start_direction=None), 0.1) == 0.0)
    rest = StopSettings()
    slow, half, off = 0.5 * rest.align_speed, 0.5 * rest.align_heading_tol, 2.0 * rest.align_wheel_tol
    assert stop_aligns(slow, (1.0, 0.0), rest, position_error=0.5 * rest.align_position_tol, heading_error=-half,
                       wheel_error=off)
    assert not stop_aligns(slow, None, rest, position_error=0.0, heading_error=0.0, wheel_error=off)
    assert not stop_aligns(2.0 * rest.align_speed, (1.0, 0.0), rest, position_error=0.0, heading_error=0.0,
                           wheel_error=off)
    assert not stop_aligns(0.0, (1.0, 0.0), rest, position_error=2.0 * rest.align_position_tol, heading_error=0.0,
                           wheel_error=off)
    for heading in (-2.0 * rest.align_heading_tol, 2.0 * rest.align_heading_tol):   # q4 tracks theta too
        assert not stop_aligns(0.0, (1.0, 0.0), rest, position_error=0.0, heading_error=heading, wheel_error=off)
    # wheels already parallel to the next motion: nothing to align, q4 keeps holding its pose
    assert not stop_aligns(0.0, (1.0, 0.0), rest, position_error=0.0, heading_error=0.0,
                           wheel_error=0.5 * rest.align_wheel_tol)
    rng = np.random.default_rng(2)
    for _ in range(50):                                     # the float form against aligned_wheels
        p, b, d = rng.normal(size=3), rng.uniform(-3.0, 3.0, 4), rng.normal(size=2)
        assert alignment_error(p, b, d) == pytest.approx(float(np.max(np.abs(aligned_wheels(p, b, d) - b))), abs=1e-12)
    twist_rate, rates = align_command(np.zeros(3), np.array([0.1, -0.1, math.pi, 0.0]), np.array([0.01, 0.0, 0.02]),
                                      (1.0, 0.0), rest)
    assert np.allclose(twist_rate, [-0.1, 0.0, -0.2])
    assert np.allclose(rates, [-1.0, 1.0, 0.0, 0.0])       # each wheel to its nearest parallel representative
