"""Shared pieces of the mode controllers: the tick's quadratic form against numpy and the generic sum."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from hybrid.control.law import (
    axis_positions,
    error_values,
    field_velocity,
    gain_rows,
    gain_times,
    linear_map,
    posture_error,
    quadratic_form,
)
from hybrid.robot.kinematics import float_literal


@pytest.mark.parametrize("n", [2, 4, 6])
def test_quadratic_form_is_x_p_x_to_rounding(n):
    rng = np.random.default_rng(n)
    a = rng.normal(size=(n, n))
    p = a @ a.T + n * np.eye(n) + 0.1 * rng.normal(size=(n, n))       # not symmetric, as control.lyap gives it
    form = quadratic_form(p)
    for _ in range(50):
        x = rng.normal(size=n).tolist()
        exact = sum(Fraction(p[i, j]) * Fraction(x[i]) * Fraction(x[j]) for i in range(n) for j in range(n))
        size = sum(abs(p[i, j] * x[i] * x[j]) for i in range(n) for j in range(n))
        assert abs(Fraction(form(x)) - exact) <= 4 * n * n * 2.0 ** -53 * size     # a few roundings per entry
        assert form(x) == pytest.approx(float(np.asarray(x) @ p @ np.asarray(x)), rel=1e-12)
    assert form([0.0] * n) == 0.0
    e = np.eye(n)
    for i in range(n):                                                  # each entry reached: P_ii, P_ij + P_ji
        assert form(e[i].tolist()) == p[i, i]
        for j in range(i + 1, n):
            assert form((e[i] + e[j]).tolist()) == pytest.approx(p[i, i] + p[j, j] + p[i, j] + p[j, i], rel=1e-14)


@pytest.mark.parametrize("shape", [(3, 6), (2, 4)])
def test_linear_map_is_gain_times_bit_for_bit(shape):
    rng = np.random.default_rng(shape[1])
    k = rng.normal(size=shape)
    apply = linear_map(k)
    for _ in range(50):
        x = rng.normal(size=shape[1]).tolist()
        assert apply(x) == gain_times(gain_rows(k), x)
        np.testing.assert_allclose(apply(x), k @ np.asarray(x), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("axes", [("x", "y", "theta"), ("x", "y"), ("theta",), ("y", "theta"), ("theta", "x")])
def test_error_values_is_the_reference_minus_the_state_with_the_heading_wrapped(axes):
    rng = np.random.default_rng(len(axes))
    index = axis_positions(axes)
    for _ in range(50):
        pose, velocity, ref_pose, ref_velocity = (rng.uniform(-20.0, 20.0, size=3).tolist() for _ in range(4))
        x = error_values(index, pose, velocity, ref_pose, ref_velocity)
        for k, i in enumerate(index):
            e = ref_pose[i] - pose[i]
            if i == 2:                                    # (-pi, pi] and the same angle modulo 2 pi
                assert -math.pi < x[k] <= math.pi and math.isclose(math.cos(x[k]), math.cos(e), abs_tol=1e-12)
                assert math.isclose(math.sin(x[k]), math.sin(e), abs_tol=1e-12)
            else:
                assert x[k] == e
            assert x[len(index) + k] == ref_velocity[i] - velocity[i]


def test_posture_error_is_error_values_of_the_pose_and_the_field_velocity():
    rng = np.random.default_rng(7)
    index = axis_positions(("x", "y", "theta"))
    for _ in range(50):
        values, ref = rng.normal(size=10).tolist(), rng.normal(size=9).tolist()
        theta, vx, vy, w = values[2], values[7], values[8], values[9]
        velocity = [math.cos(theta) * vx - math.sin(theta) * vy, math.sin(theta) * vx + math.cos(theta) * vy, w]
        assert field_velocity(values) == tuple(velocity)
        assert posture_error(values, ref) == error_values(index, values[0:3], velocity, ref[0:3], ref[3:6])


def test_float_literals_are_exact():
    for value in (0.1, -0.4, 2.1600000000000024, -9.064658947948671e-17, 5e-324, -0.0, 1e308, math.pi):
        text = float_literal(value)
        assert eval(text) == value and math.copysign(1.0, eval(text)) == math.copysign(1.0, value)
    assert eval(float_literal(math.inf)) == math.inf and math.isnan(eval(float_literal(math.nan)))
    assert eval(float_literal(-math.inf)) == -math.inf
    for value in (math.inf, -math.inf, math.nan):           # a constant of the code, not a call per evaluation
        code = compile(float_literal(value), "<literal>", "eval")
        assert not code.co_names and any(isinstance(c, float) for c in code.co_consts)
    assert eval("2.0 * " + float_literal(-0.5)) == -1.0


@pytest.mark.parametrize("mode", ["q0", "q4"])
def test_the_rest_modes_law_realizes_the_designed_acceleration(spec, robot, mode):
    """The rest modes' generated law (K x, the twist rate, the wheels' rates, V in one function) against
    holonomic_values (bit for bit), a finite difference of the field velocity R(theta)^T twist (the
    acceleration it realizes is xi_ddot_ref + K x), each wheel's rate (u x u_dot) / (|u|^2 + s^2), and
    the certificate's x^T P x."""
    from hybrid.control.holonomic import holonomic_values
    from hybrid.control.law import posture_error
    from hybrid.supervisor import Supervisor

    controller = Supervisor(spec).controller(mode)
    values = [1.0, 2.0, 0.5, 0.1, -0.2, 0.3, 0.05, 0.3, 0.1, 0.2]
    ref = (1.1, 1.9, 0.6, 0.25, 0.05, 0.1, 0.2, -0.1, 0.05)
    x = posture_error(values, ref)
    out = controller.law(values, ref, x)
    a = np.array(ref[6:9]) + np.asarray(controller.gain) @ np.array(x)
    twist_rate, rates = holonomic_values(robot, values[2], values[7:10], a.tolist(), controller.speed_floor)
    assert out.twist_rate.tolist() == list(twist_rate) and out.steering_rates.tolist() == rates
    theta, twist, h = values[2], np.array(values[7:10]), 1e-6

    def field(dt):
        c, s = math.cos(theta + dt * twist[2]), math.sin(theta + dt * twist[2])
        v = twist + dt * out.twist_rate
        return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])

    np.testing.assert_allclose((field(h) - field(-h)) / (2 * h), a, rtol=1e-6, atol=1e-8)
    floor = controller.speed_floor ** 2
    for k, (px, py) in enumerate(zip(robot.xs, robot.ys)):
        u = twist[:2] + twist[2] * np.array([-py, px])
        du = out.twist_rate[:2] + out.twist_rate[2] * np.array([-py, px])
        assert out.steering_rates[k] == pytest.approx((u[0] * du[1] - u[1] * du[0]) / (u @ u + floor), rel=1e-12)
    p = spec.automaton.modes[mode].design.lyapunov
    assert out.lyapunov == pytest.approx(float(np.array(x) @ p @ np.array(x)), rel=1e-12)
    assert out.nu == pytest.approx((out.twist_rate[0] * twist[0] + out.twist_rate[1] * twist[1])
                                   / math.hypot(twist[0], twist[1]), rel=1e-12)
