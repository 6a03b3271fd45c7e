"""Feedback-linearizing tracking (q1, q2): the closed loop is exactly linear on the nominal plant."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from automata.errors import SpecError
from hybrid.control.law import body_to_field, error_state
from hybrid.control.tracking import TrackingController, TrackingSettings, tracking_law
from hybrid.settings import mode_override


def reference(t: float):
    """A smooth reference with translation and rotation (field frame)."""
    p = np.array([0.5 * t, 0.3 * math.sin(0.5 * t), 0.2 * math.sin(0.3 * t)])
    v = np.array([0.5, 0.15 * math.cos(0.5 * t), 0.06 * math.cos(0.3 * t)])
    a = np.array([0.0, -0.075 * math.sin(0.5 * t), -0.018 * math.sin(0.3 * t)])
    return p, v, a


def start_state(robot, twist, pose=(0.05, -0.04, 0.02)):
    beta, _ = robot.wheel_states(*twist)
    return np.concatenate([pose, beta, twist])


def closed_loop_error(robot, pair, gain, s0, horizon, law=tracking_law):
    """Integrate the nominal kinematic plant with the law evaluated inside the right-hand side."""

    def rhs(t, s):
        p, v, a = reference(t)
        out = law(robot, pair, gain, s[0:3], s[3:7], s[7:10], p, v, a)
        return np.concatenate([body_to_field(s[2], s[7:10]), out.steering_rates, out.twist_rate])

    sol = solve_ivp(rhs, (0.0, horizon), s0, rtol=1e-11, atol=1e-12, dense_output=True)

    def error(t):
        s = sol.sol(t)
        p, v, _ = reference(t)
        return error_state(("x", "y", "theta"), s[0:3], body_to_field(s[2], s[7:10]), p, v)

    return error, sol


@pytest.mark.parametrize("mode_name, pair, twist", [("q1", (1, 2), (0.45, 0.05, 0.03)),
                                                    ("q2", (3, 4), (0.40, -0.08, -0.05))])
def test_error_follows_the_linear_closed_loop(spec, robot, mode_name, pair, twist):
    design = spec.automaton.modes[mode_name].design
    error, sol = closed_loop_error(robot, pair, design.gain, start_state(robot, twist), 5.0)
    x0 = error(0.0)
    assert np.linalg.norm(x0) > 0.05
    worst = max(np.abs(error(t) - expm(design.closed_loop * t) @ x0).max() for t in np.linspace(0, 5, 26))
    assert worst < 1e-6
    # the wheels stay tangent to the ICR all along (no slip on the nominal plant)
    assert robot.no_slip_residual(sol.y[3:7, -1], sol.y[7:10, -1]) < 1e-8


def test_a_wrong_drift_sign_breaks_the_agreement(spec, robot):
    """Flip alpha_v's sign (a law with  + R^T alpha_v): the error no longer follows expm."""
    design = spec.automaton.modes["q1"].design

    def flipped(robot, pair, gain, pose, beta, twist, p, v, a):
        b1, b2 = beta[0], beta[1]
        eta = robot.eta(beta, twist, pair)
        twice = 2.0 * robot.drift(b1, b2, eta, pose[2], pair=pair)
        return tracking_law(robot, pair, gain, pose, beta, twist, p, v, np.asarray(a) + twice)

    s0 = start_state(robot, (0.45, 0.05, 0.3))
    error, _ = closed_loop_error(robot, (1, 2), design.gain, s0, 3.0, law=flipped)
    x0 = error(0.0)
    worst = max(np.abs(error(t) - expm(design.closed_loop * t) @ x0).max() for t in np.linspace(0, 3, 16))
    assert worst > 1e-3


def test_realized_acceleration_matches_the_desired_one(spec, robot):
    """Finite difference of xi_dot under the law's twist rate = xi_ddot_ref + K x (independent of alpha_v)."""
    gain = spec.automaton.modes["q1"].design.gain
    s = start_state(robot, (0.4, 0.1, 0.2), pose=(0.3, 0.1, 0.7))
    p, v, a = reference(1.0)
    out = tracking_law(robot, (1, 2), gain, s[0:3], s[3:7], s[7:10], p, v, a)
    h = 1e-6
    theta_h = s[2] + h * s[9] + 0.5 * h * h * out.twist_rate[2]
    xi_dot_h = body_to_field(theta_h, s[7:10] + h * out.twist_rate)
    xi_dot_0 = body_to_field(s[2], s[7:10])
    np.testing.assert_allclose((xi_dot_h - xi_dot_0) / h, a + gain @ out.error, atol=1e-5)


def test_inputs_solve_the_seed_system(spec, robot):
    """[nu; zeta] = delta^-1 (xi_ddot_ref + K x - R^T alpha_v) with the robot's own delta and drift."""
    gain = spec.automaton.modes["q2"].design.gain
    s = start_state(robot, (0.3, -0.2, 0.4), pose=(1.0, 2.0, -0.4))
    p, v, a = reference(2.0)
    out = tracking_law(robot, (3, 4), gain, s[0:3], s[3:7], s[7:10], p, v, a)
    eta = robot.eta(s[3:7], s[7:10], (3, 4))
    delta = robot.delta(s[5], s[6], eta, s[2], pair=(3, 4))
    target = a + gain @ out.error - robot.drift(s[5], s[6], eta, s[2], pair=(3, 4))
    np.testing.assert_allclose(np.concatenate([[out.nu], out.zeta]), np.linalg.solve(delta, target), atol=1e-9)
    # zeta is what keeps the control pair tangent to the moving ICR
    rates = robot.wheel_angle_rates(s[3:7], s[7:10], out.twist_rate)
    np.testing.assert_allclose(out.steering_rates, rates, atol=1e-9)
    assert not out.singular


def test_at_rest_the_law_is_singular_but_finite(spec, robot):
    gain = spec.automaton.modes["q1"].design.gain
    s = np.zeros(10)
    p, v, a = reference(0.0)
    out = tracking_law(robot, (1, 2), gain, s[0:3], s[3:7], s[7:10], p, v, a)
    assert out.singular
    assert np.all(np.isfinite(out.twist_rate)) and np.all(np.isfinite(out.steering_rates))


def test_bad_settings_are_located(spec, robot):
    q1 = spec.automaton.modes["q1"]
    with pytest.raises(SpecError, match=r"modes\.q1\.settings\.pair.*\[1, 2\] or \[3, 4\]"):
        mode_override(spec, "q1", {"pair": [1, 3]})
    q3 = spec.automaton.modes["q3"]
    with pytest.raises(SpecError, match=r"modes\.q1\.design.*expected one on \[x, y, theta\]"):
        TrackingController(dataclasses.replace(q1, design=q3.design), robot, spec, TrackingSettings())
