"""Cross driving (q3) and the rest controllers (q0 start, q4 stop)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from automata.errors import SpecError
from hybrid.control.cross_driving import CrossDrivingController, CrossDrivingSettings, translation_law
from hybrid.control.law import body_to_field, error_state
from hybrid.control.measurement import ReferenceSample, measure
from hybrid.control.mode_reference import (
    ModeReference,
    StartSettings,
    StopSettings,
    aligned_wheels,
    next_motion_direction,
)
from hybrid.control.rest import StartController, StopController
from hybrid.settings import mode_override, settings_of


def moving_state(robot, speed, angle, pose=(0.0, 0.0, 0.3)):
    twist = (speed * math.cos(angle), speed * math.sin(angle), 0.0)
    beta, _ = robot.wheel_states(*twist)
    return np.concatenate([pose, beta, twist])


def test_translation_law_realizes_the_field_acceleration(robot):
    s = moving_state(robot, 0.6, 1.4)
    accel = np.array([0.3, -0.2])
    twist_rate, rates, along = translation_law(robot, s[0:3], s[3:7], s[7:10], accel,
                                               speed_floor=1e-4, omega_gain=2.0)
    realized = body_to_field(s[2], twist_rate)[:2]
    np.testing.assert_allclose(realized, accel, atol=1e-7)
    assert twist_rate[2] == 0.0
    # all wheels turn together and stay parallel to the velocity
    np.testing.assert_allclose(rates, rates[0], atol=1e-12)
    np.testing.assert_allclose(rates, robot.wheel_angle_rates(s[3:7], s[7:10], twist_rate), atol=1e-12)
    assert along == pytest.approx(float(np.dot(realized, body_to_field(s[2], s[7:10])[:2])) / 0.6)


def test_translation_law_at_rest_has_no_division_by_zero(robot):
    pose = np.array([0.0, 0.0, 0.0])
    beta = np.full(4, 0.5 * math.pi)
    twist_rate, rates, along = translation_law(robot, pose, beta, np.zeros(3), np.array([1.0, 2.0]),
                                               speed_floor=0.05, omega_gain=2.0)
    # at rest only the component along the wheels (the y axis) can be realized
    np.testing.assert_allclose(twist_rate, [0.0, 2.0, 0.0], atol=1e-12)
    assert along == pytest.approx(2.0)
    np.testing.assert_array_equal(rates, np.zeros(4))
    # slowly moving across: the steering rate is bounded by |a_perp| / (2 s)
    slow = np.array([0.0, 1e-3, 0.0])
    _, rates, _ = translation_law(robot, pose, beta, slow, np.array([5.0, 0.0]), speed_floor=0.05, omega_gain=2.0)
    assert np.all(np.isfinite(rates)) and np.max(np.abs(rates)) <= 5.0 / (2 * 0.05) + 1e-9


def test_residual_yaw_rate_decays(robot):
    twist = np.array([0.0, 0.5, 0.2])
    beta, _ = robot.wheel_states(*twist)
    twist_rate, rates, _ = translation_law(robot, np.zeros(3), beta, twist, np.zeros(2),
                                           speed_floor=0.05, omega_gain=3.0)
    assert twist_rate[2] == pytest.approx(-0.6)
    np.testing.assert_allclose(rates, robot.wheel_angle_rates(beta, twist, twist_rate), atol=1e-12)


def test_cross_driving_error_follows_the_linear_closed_loop(spec, robot):
    mode = spec.automaton.modes["q3"]
    ctrl = CrossDrivingController(mode, robot, spec, CrossDrivingSettings(speed_floor=1e-9))

    def ref(t):
        return (np.array([0.1 + 0.2 * t, 1.0 + 0.5 * t, 0.3]), np.array([0.2, 0.5, 0.0]), np.zeros(3))

    def rhs(t, s):
        p, v, a = ref(t)
        sample = ReferenceSample(p, v, a)
        out = ctrl.command(t, measure(s, sample, robot), sample, None)
        return np.concatenate([body_to_field(s[2], s[7:10]), out.steering_rates, out.twist_rate])

    s0 = moving_state(robot, 0.5, 1.5)
    sol = solve_ivp(rhs, (0.0, 4.0), s0, rtol=1e-10, atol=1e-12, dense_output=True)

    def error(t):
        s = sol.sol(t)
        p, v, _ = ref(t)
        return error_state(("x", "y"), s[0:3], body_to_field(s[2], s[7:10]), p, v)

    x0 = error(0.0)
    worst = max(np.abs(error(t) - expm(mode.design.closed_loop * t) @ x0).max() for t in np.linspace(0, 4, 21))
    assert worst < 1e-5
    assert abs(sol.y[2, -1] - 0.3) < 1e-9          # heading held


def _sample_with_start(start_pose, direction):
    zero = np.zeros(3)
    return ReferenceSample(np.asarray(start_pose, float), zero, zero, frozenset({"start"}),
                           np.asarray(start_pose, float), np.asarray(start_pose, float), np.asarray(direction, float))


def test_next_motion_direction_and_alignment():
    sample = _sample_with_start((0.0, 0.0, 0.0), (1.0, 0.0))
    far = next_motion_direction(np.array([0.0, -1.0, 0.0]), sample, 0.1)
    np.testing.assert_allclose(far, [0.0, 1.0])
    near = next_motion_direction(np.array([0.0, -0.05, 0.0]), sample, 0.1)
    np.testing.assert_allclose(near, [1.0, 0.0])
    assert next_motion_direction(np.zeros(3), ReferenceSample.at_rest(np.zeros(3)), 0.1) is None
    # heading pi/2, field direction +x: the wheels point at -pi/2 in the body, nearest representative
    angles = aligned_wheels(np.array([0.0, 0.0, 0.5 * math.pi]), np.array([0.0, 3.0, -3.0, 1.5]), (1.0, 0.0))
    np.testing.assert_allclose(np.remainder(angles + 0.5 * math.pi, math.pi), 0.0, atol=1e-12)
    assert np.all(np.abs(angles - np.array([0.0, 3.0, -3.0, 1.5])) <= 0.5 * math.pi + 1e-12)


def test_start_controller_leaves_rest_along_the_wheels_toward_the_next_motion(spec, robot):
    mode = spec.automaton.modes["q0"]
    ctrl = StartController(mode, robot, spec, settings_of(spec).modes["q0"])
    # the speed analogue of eta_ref = 2 n: 2 * 0.05 1/s * 1.0 m (wheels 1, 2 are 1 m apart)
    assert ctrl.speed == pytest.approx(2.0 * spec.value("n") * 1.0)
    sample = _sample_with_start((0.0, 0.0, 0.0), (1.0, 0.0))
    state = np.concatenate([[0.0, -1.0, 0.0], np.full(4, -0.5 * math.pi), np.zeros(3)])
    m = measure(state, sample, robot)
    memory = ctrl.enter(0.0, m, sample)
    assert memory.kind == "start"
    np.testing.assert_allclose(memory.direction, (0.0, 1.0), atol=1e-12)   # flipped toward +y
    out = ctrl.command(0.0, m, sample, memory)
    np.testing.assert_allclose(out.error, np.zeros(6), atol=1e-15)          # at rest on the line's start
    np.testing.assert_allclose(out.twist_rate, np.zeros(3), atol=1e-15)      # which leaves rest smoothly
    later = ctrl.command(0.5, m, sample, memory)                              # mid-ramp: feed-forward + K x
    ref = memory.values(0.5, sample.values)
    expected = np.array(ref[6:9]) + mode.design.gain @ later.error
    np.testing.assert_allclose(body_to_field(0.0, later.twist_rate), expected, atol=1e-12)
    # where the reference starts (within approach_tol): the trajectory itself
    near = measure(np.concatenate([[0.0, -0.05, 0.0], np.zeros(4), np.zeros(3)]), sample, robot)
    assert ctrl.enter(0.0, near, sample) == ModeReference("trajectory")


def test_stop_controller_tracks_into_the_rest_then_aligns(spec, robot):
    mode = spec.automaton.modes["q4"]
    ctrl = StopController(mode, robot, spec, settings_of(spec).modes["q4"])
    rest = np.array([2.0, 0.0, 0.1])
    ref = np.array([1.6, 0.0, 0.1])
    sample = ReferenceSample(ref, np.array([0.4, 0.0, 0.0]), np.array([-0.2, 0.0, 0.0]), frozenset({"stop"}),
                             rest, rest, np.array([0.0, 1.0]), 9.0)
    moving = moving_state(robot, 0.5, 0.0, pose=(1.5, 0.0, 0.0))
    m = measure(moving, sample, robot)
    memory = ctrl.enter(3.0, m, sample)
    assert memory == ModeReference.hold(rest, until=9.0)
    assert ctrl.enter(3.0, m, sample, initial=True) == ModeReference.hold((1.5, 0.0, 0.0))
    out = ctrl.command(3.0, m, sample, memory)            # before the next start: the decelerating trajectory
    np.testing.assert_allclose(out.error, [0.1, 0.0, 0.1, -0.1, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(body_to_field(0.0, out.twist_rate), np.array([-0.2, 0.0, 0.0])
                               + mode.design.gain @ out.error, atol=1e-12)
    assert out.follow_twist
    held = ctrl.command(9.5, m, sample, memory)           # after it: the rest pose
    np.testing.assert_allclose(held.error, [0.5, 0.0, 0.1, -0.5, 0.0, 0.0], atol=1e-12)
    # at rest with a start ahead: brake, turn the wheels toward the next motion
    ahead = _sample_with_start((2.0, 0.0, 0.0), (0.0, 1.0))
    still = np.concatenate([[2.0, 0.0, 0.0], np.zeros(4), np.zeros(3)])
    out = ctrl.command(1.0, measure(still, ahead, robot), ahead, ModeReference.hold((2.0, 0.0, 0.0)))
    assert not out.follow_twist
    np.testing.assert_allclose(out.steering_rates, np.full(4, 0.5 * math.pi / ctrl.rest.align_time))
    np.testing.assert_array_equal(out.twist_rate, np.zeros(3))


def test_stop_controller_keeps_holding_until_the_position_is_settled(spec, robot):
    mode = spec.automaton.modes["q4"]
    ctrl = StopController(mode, robot, spec, settings_of(spec).modes["q4"])
    tol = ctrl.rest.align_position_tol
    assert 0.0 < tol <= 0.005
    hold = ModeReference.hold((2.0, 0.0, 0.0))
    ahead = _sample_with_start((2.0, 0.0, 0.0), (0.0, 1.0))
    for offset, aligns in ((0.9 * tol, True), (1.1 * tol, False), (0.05, False)):
        still = np.concatenate([[2.0 - offset, 0.0, 0.0], np.zeros(4), np.zeros(3)])
        m = measure(still, ahead, robot)
        assert m.variables["speed"] < ctrl.rest.align_speed
        out = ctrl.command(1.0, m, ahead, hold)
        assert out.follow_twist is not aligns, offset
        if not aligns:  # the linear law: accelerate toward the hold point with K x
            np.testing.assert_allclose(body_to_field(0.0, out.twist_rate), mode.design.gain @ out.error, atol=1e-12)
    loose = StopController(mode, robot, spec, StopSettings(align_position_tol=0.1))
    still = np.concatenate([[1.95, 0.0, 0.0], np.zeros(4), np.zeros(3)])
    assert not loose.command(1.0, measure(still, ahead, robot), ahead, hold).follow_twist


@pytest.mark.parametrize("name", ["q0", "q4"])
def test_rest_error_follows_the_designed_linear_closed_loop(spec, robot, name):
    """Second method: the holonomic law on the kinematic model gives x(t) = expm((A - B K) t) x(0)
    on (x, y, theta), the model the mode's certificate is built from (no settings: no alignment)."""
    mode = spec.automaton.modes[name]
    ctrl = (StartController(mode, robot, spec, StartSettings()) if name == "q0"
            else StopController(mode, robot, spec, StopSettings()))

    def ref(t):
        return (np.array([0.1 + 0.2 * t + 0.05 * t * t, 1.0 + 0.5 * t, 0.3 + 0.1 * t]),
                np.array([0.2 + 0.1 * t, 0.5, 0.1]), np.array([0.1, 0.0, 0.0]))

    memory = ModeReference("trajectory") if name == "q0" else ModeReference.hold((9.0, 9.0, 0.0), until=math.inf)

    def rhs(t, s):
        sample = ReferenceSample(*ref(t))
        out = ctrl.command(t, measure(s, sample, robot), sample, memory)
        return np.concatenate([body_to_field(s[2], s[7:10]), out.steering_rates, out.twist_rate])

    s0 = moving_state(robot, 0.4, 1.2, pose=(0.0, 1.2, 0.0))
    s0[9] = -0.2
    sol = solve_ivp(rhs, (0.0, 4.0), s0, rtol=1e-10, atol=1e-12, dense_output=True)

    def error(t):
        s = sol.sol(t)
        p, v, _ = ref(t)
        return error_state(("x", "y", "theta"), s[0:3], body_to_field(s[2], s[7:10]), p, v)

    x0 = error(0.0)
    assert np.abs(x0).max() > 0.1
    worst = max(np.abs(error(t) - expm(mode.design.closed_loop * t) @ x0).max() for t in np.linspace(0, 4, 21))
    assert worst < 1e-6


def test_bad_rest_settings_are_located(spec, robot):
    for mode, key, value in (("q4", "align_speed", -1), ("q4", "align_position_tol", 0), ("q4", "speed_floor", 0),
                             ("q0", "eta_ref_factor", "two"), ("q0", "approach_tol", -0.1)):
        pattern = rf"modes\.{mode}\.settings\.{key}: {key}: found .*expected a (positive )?number"
        with pytest.raises(SpecError, match=pattern):
            mode_override(spec, mode, {key: value})
    q0, q1, q3 = (spec.automaton.modes[name] for name in ("q0", "q1", "q3"))
    with pytest.raises(SpecError, match=r"modes\.q0\.design.*expected one on \[x, y, theta\]"):
        StartController(dataclasses.replace(q0, design=q3.design), robot, spec, StartSettings())
    with pytest.raises(SpecError, match=r"modes\.q3\.design.*expected one on \[x, y\]"):
        CrossDrivingController(dataclasses.replace(q3, design=q1.design), robot, spec, CrossDrivingSettings())
    no_n = dataclasses.replace(spec, parameters={k: v for k, v in spec.parameters.items() if k != "n"})
    with pytest.raises(SpecError, match=r"parameters.*found no parameter 'n'"):
        StartController(q0, robot, no_n, StartSettings())
