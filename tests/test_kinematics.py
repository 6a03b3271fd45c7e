"""Kinematics of the 4WS robot against independent computations (cross products, the
seed's printed formulas, finite differences, rigid-body velocities)."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from hybrid.robot import kinematics as kin
from hybrid.robot.model import Robot

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"
ROBOT = Robot.from_spec(yaml.safe_load(SPEC.read_text())["robot"])
PAIRS = [(1, 2), (3, 4)]

angle = st.floats(-1.4, 1.4)
speed = st.floats(-2.0, 2.0)


def sliding_row(robot, k, b):
    """C1 row of wheel k (zero-based) from l and γ, as printed in seed 002 (12)."""
    return np.array([-math.sin(b), math.cos(b), robot.l[k] * math.cos(b - robot.gamma[k])])


def seed_sigma(robot, b1, b2, i, j):
    """Σ as printed in seed 002 Appendix A, in l and γ."""
    l1, g1, l2, g2 = robot.l[i], robot.gamma[i], robot.l[j], robot.gamma[j]
    return np.array([l1 * math.cos(b2) * math.cos(b1 - g1) - l2 * math.cos(b1) * math.cos(b2 - g2),
                     l1 * math.sin(b2) * math.cos(b1 - g1) - l2 * math.sin(b1) * math.cos(b2 - g2),
                     math.sin(b1 - b2)])


@settings(max_examples=60, deadline=None)
@given(angle, angle, st.sampled_from(PAIRS))
def test_sigma_orthogonal_to_all_sliding_rows_with_other_pair_from_icr(b1, b2, pair):
    sig = ROBOT.sigma(b1, b2, pair)
    beta = ROBOT.complete_angles(b1, b2, pair)
    rows = np.array([sliding_row(ROBOT, k, beta[k]) for k in range(4)])
    assert np.max(np.abs(rows @ sig)) <= 1e-12 * max(1.0, np.linalg.norm(sig))


@settings(max_examples=40, deadline=None)
@given(angle, angle, st.sampled_from(PAIRS))
def test_sigma_matches_seed_formula_and_cross_product(b1, b2, pair):
    i, j = pair[0] - 1, pair[1] - 1
    sig = ROBOT.sigma(b1, b2, pair)
    np.testing.assert_allclose(sig, seed_sigma(ROBOT, b1, b2, i, j), atol=1e-14)
    np.testing.assert_allclose(sig, np.cross(sliding_row(ROBOT, j, b2), sliding_row(ROBOT, i, b1)), atol=1e-14)


@pytest.mark.parametrize("b1, b2", [(math.pi / 2, math.pi / 2), (-math.pi / 2, math.pi / 2),
                                    (-math.pi / 2, -math.pi / 2)])
@pytest.mark.parametrize("pair", PAIRS)
def test_sigma_vanishes_in_cross_driving(b1, b2, pair):
    assert np.linalg.norm(ROBOT.sigma(b1, b2, pair)) < 1e-15


def test_sigma_vectorized_matches_scalar():
    b1 = np.linspace(-1.5, 1.5, 7)
    b2 = np.linspace(1.0, -1.2, 7)
    sig = ROBOT.sigma(b1, b2)
    n = ROBOT.sigma_derivative(b1, b2)
    assert sig.shape == (3, 7) and n.shape == (3, 2, 7)
    for k in range(7):
        np.testing.assert_allclose(sig[:, k], ROBOT.sigma(b1[k], b2[k]), atol=1e-15)
        np.testing.assert_allclose(n[:, :, k], ROBOT.sigma_derivative(b1[k], b2[k]), atol=1e-15)


@settings(max_examples=60, deadline=None)
@given(st.floats(-3.1, 3.1), st.floats(-3.1, 3.1), st.sampled_from(PAIRS))
def test_sigma_derivative_matches_central_differences(b1, b2, pair):
    h = 1e-5
    n = ROBOT.sigma_derivative(b1, b2, pair)
    fd1 = (ROBOT.sigma(b1 + h, b2, pair) - ROBOT.sigma(b1 - h, b2, pair)) / (2 * h)
    fd2 = (ROBOT.sigma(b1, b2 + h, pair) - ROBOT.sigma(b1, b2 - h, pair)) / (2 * h)
    assert np.max(np.abs(n - np.column_stack((fd1, fd2)))) <= 1e-7


def test_sigma_derivative_matches_seed_20_21():
    b1, b2 = 0.4, -0.25
    l1, g1, l2, g2 = ROBOT.l[0], ROBOT.gamma[0], ROBOT.l[1], ROBOT.gamma[1]
    n1 = [-l1 * math.cos(b2) * math.sin(b1 - g1) + l2 * math.sin(b1) * math.cos(b2 - g2),
          -l1 * math.sin(b2) * math.sin(b1 - g1) - l2 * math.cos(b1) * math.cos(b2 - g2),
          math.cos(b1 - b2)]
    n2 = [-l1 * math.sin(b2) * math.cos(b1 - g1) + l2 * math.cos(b1) * math.sin(b2 - g2),
          l1 * math.cos(b2) * math.cos(b1 - g1) + l2 * math.sin(b1) * math.sin(b2 - g2),
          -math.cos(b1 - b2)]
    np.testing.assert_allclose(ROBOT.sigma_derivative(b1, b2), np.column_stack((n1, n2)), atol=1e-14)


@settings(max_examples=40, deadline=None)
@given(angle, angle)
def test_icr_is_the_point_at_rest(b1, b2):
    sig = ROBOT.sigma(b1, b2)
    centre = ROBOT.icr(b1, b2)
    if centre is None:
        assert abs(sig[2]) <= 1e-12 * np.linalg.norm(sig)
        return
    px, py = centre
    assert abs(sig[0] - sig[2] * py) + abs(sig[1] + sig[2] * px) <= 1e-9 * max(1.0, abs(px) + abs(py))


def test_icr_at_infinity_for_pure_translation_and_undetermined_sigma():
    assert ROBOT.icr(0.3, 0.3) is None
    assert ROBOT.icr(math.pi / 2, math.pi / 2) is None


@settings(max_examples=80, deadline=None)
@given(speed, speed, speed)
def test_twist_wheel_states_round_trip_and_rigid_body_velocities(vx, vy, om):
    angles, speeds = ROBOT.wheel_states(vx, vy, om)
    for k in range(4):
        rigid = np.array([vx, vy, 0.0]) + np.cross([0.0, 0.0, om], [ROBOT.xs[k], ROBOT.ys[k], 0.0])
        wheel = speeds[k] * np.array([math.cos(angles[k]), math.sin(angles[k])])
        np.testing.assert_allclose(wheel, rigid[:2], atol=1e-12)
        assert -math.pi / 2 < angles[k] <= math.pi / 2 or speeds[k] == 0.0
    twist, residual = ROBOT.twist_from_wheels(angles, speeds)
    assert np.max(np.abs(twist - [vx, vy, om])) <= 1e-12
    assert residual <= 1e-12


@settings(max_examples=60, deadline=None)
@given(speed, speed, speed, st.lists(st.floats(-6.0, 6.0), min_size=4, max_size=4))
def test_180_degree_rule_keeps_nearest_representative(vx, vy, om, current):
    angles, speeds = ROBOT.wheel_states(vx, vy, om, current_angles=current)
    reference, ref_speeds = ROBOT.wheel_states(vx, vy, om)
    for k in range(4):
        assert -math.pi / 2 - 1e-12 <= angles[k] - current[k] <= math.pi / 2 + 1e-12
        if speeds[k] != 0.0:
            same = math.isclose(math.cos(angles[k] - reference[k]), 1.0, abs_tol=1e-9)
            flipped = math.isclose(math.cos(angles[k] - reference[k]), -1.0, abs_tol=1e-9)
            assert (same and math.isclose(speeds[k], ref_speeds[k], abs_tol=1e-12)) or \
                (flipped and math.isclose(speeds[k], -ref_speeds[k], abs_tol=1e-12))


def test_180_degree_rule_flips_rolling_speed():
    angles, speeds = ROBOT.wheel_states(1.0, 0.0, 0.0, current_angles=[3.0, -3.0, 3.1, 0.1])
    np.testing.assert_allclose(angles, [math.pi, -math.pi, math.pi, 0.0], atol=1e-15)
    np.testing.assert_allclose(speeds, [-1.0, -1.0, -1.0, 1.0])


def test_wheel_at_rest_keeps_current_angle():
    angles, speeds = ROBOT.wheel_states(0.0, 0.0, 0.0, current_angles=[0.1, 0.2, 0.3, 0.4])
    np.testing.assert_array_equal(angles, [0.1, 0.2, 0.3, 0.4])
    np.testing.assert_array_equal(speeds, 0.0)


@settings(max_examples=40, deadline=None)
@given(speed, speed, speed, speed, speed, speed)
def test_wheel_angle_rates_are_the_time_derivative_of_wheel_states(vx, vy, om, ax, ay, aw):
    twist, rate = np.array([vx, vy, om]), np.array([ax, ay, aw])
    angles, speeds = ROBOT.wheel_states(*twist)
    if np.min(np.abs(speeds)) < 0.05:
        return
    h = 1e-6
    plus, _ = ROBOT.wheel_states(*(twist + h * rate), current_angles=angles)
    minus, _ = ROBOT.wheel_states(*(twist - h * rate), current_angles=angles)
    fd = (plus - minus) / (2 * h)
    scale = max(1.0, float(np.max(np.abs(fd))))
    assert np.max(np.abs(ROBOT.wheel_angle_rates(angles, twist, rate) - fd)) <= 1e-5 * scale


@settings(max_examples=40, deadline=None)
@given(angle, angle, st.floats(0.2, 2.0), st.floats(-1.0, 1.0), angle, angle, st.sampled_from(PAIRS))
def test_pair_rates_consistent_with_zeta(b1, b2, eta, nu, z1, z2, pair):
    sig = ROBOT.sigma(b1, b2, pair)
    if np.linalg.norm(sig) < 0.1:
        return
    beta = ROBOT.complete_angles(b1, b2, pair)
    zeta = np.array([z1, z2])
    rate = sig * nu + ROBOT.sigma_derivative(b1, b2, pair) @ zeta * eta
    rates = ROBOT.wheel_angle_rates(beta, sig * eta, rate)
    i, j = pair[0] - 1, pair[1] - 1
    np.testing.assert_allclose(rates[[i, j]], zeta, atol=1e-9)


@settings(max_examples=40, deadline=None)
@given(angle, angle, st.floats(-3.0, 3.0), st.floats(0.2, 2.0), st.floats(-1.0, 1.0), angle, angle)
def test_delta_and_drift_give_the_posture_acceleration(b1, b2, theta, eta, nu, z1, z2):
    """ξ̈ = δ [ν; ζ] + Rᵀ α_v against a central difference of ξ̇(t) = Rᵀ(θ(t)) Σ(β_c(t)) η(t)."""
    def xi_dot(t):
        sig0 = ROBOT.sigma(b1, b2)
        th = theta + sig0[2] * eta * t        # θ(t) to first order, exact for the derivative at 0
        c, s = math.cos(th), math.sin(th)
        rt = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return rt @ ROBOT.sigma(b1 + z1 * t, b2 + z2 * t) * (eta + nu * t)

    h = 1e-5
    fd = (xi_dot(h) - xi_dot(-h)) / (2 * h)
    model = ROBOT.delta(b1, b2, eta, theta) @ [nu, z1, z2] + ROBOT.drift(b1, b2, eta, theta)
    assert np.max(np.abs(fd - model)) <= 1e-7


def test_alpha_v_sign():
    sig = ROBOT.sigma(0.3, -0.2)
    np.testing.assert_allclose(kin.alpha_v(sig, 2.0), 4.0 * sig[2] * np.array([-sig[1], sig[0], 0.0]))


def test_delta_determinant():
    b1, b2, eta = 0.3, -0.4, 0.8
    sig, n = ROBOT.sigma(b1, b2), ROBOT.sigma_derivative(b1, b2)
    det = np.linalg.det(np.column_stack((sig, n)))
    assert math.isclose(np.linalg.det(ROBOT.delta(b1, b2, eta, 1.1)), eta ** 2 * det, rel_tol=1e-12)


@settings(max_examples=30, deadline=None)
@given(speed, speed, speed)
def test_rolling_and_sliding_rows(vx, vy, om):
    angles, speeds = ROBOT.wheel_states(vx, vy, om)
    twist = np.array([vx, vy, om])
    np.testing.assert_allclose(ROBOT.J1(angles) @ twist, speeds, atol=1e-12)
    np.testing.assert_allclose(ROBOT.C1(angles) @ twist, 0.0, atol=1e-12)
    assert ROBOT.no_slip_residual(angles, twist) <= 1e-12


def test_wrap_angle():
    assert kin.wrap_angle(math.pi) == math.pi
    assert kin.wrap_angle(-math.pi) == math.pi
    assert math.isclose(kin.wrap_angle(3 * math.pi / 2), -math.pi / 2)


@settings(max_examples=30, deadline=None)
@given(st.floats(-3.1, 3.1))
def test_sigma_with_parallel_wheels(b):
    """DESIGN.md: all wheels parallel at β gives Σ = (x1 − x2) cos β (cos β, sin β, 0)."""
    expected = (ROBOT.xs[0] - ROBOT.xs[1]) * math.cos(b) * np.array([math.cos(b), math.sin(b), 0.0])
    np.testing.assert_allclose(ROBOT.sigma(b, b), expected, atol=1e-15)
    if abs(math.cos(b)) > 1e-3:                  # the other pair follows, parallel (mod π)
        others = ROBOT.complete_angles(b, b)[2:]
        np.testing.assert_allclose(np.sin(others - b), 0.0, atol=1e-12)


# -- forward kinematics (RigidFit) ------------------------------------------------------

FIT = ROBOT.fit


def _rolling(beta, drive, fit=FIT):
    return fit.rolling([math.cos(b) for b in beta], [math.sin(b) for b in beta], drive)


def _misfit(beta, drive, fit=FIT):
    ux, uy = fit.rolling_velocities([math.cos(b) for b in beta], [math.sin(b) for b in beta], drive)
    return fit.residual(ux, uy, fit.twist(ux, uy))


def test_forward_kinematics_closed_forms():
    # pure rotation: every wheel perpendicular to its radius, rolling at omega * l_i
    om = 0.7
    beta = [math.atan2(x, -y) for x, y in zip(ROBOT.xs, ROBOT.ys)]
    np.testing.assert_allclose(_rolling(beta, (0.0, 0.0, om)), (0.0, 0.0, om), atol=1e-15)
    # crab: all wheels at b, the drive's component along b survives, the sideways part is lost
    b = 0.4
    got = _rolling([b] * 4, (0.5, 0.3, 0.0))
    along = 0.5 * math.cos(b) + 0.3 * math.sin(b)
    np.testing.assert_allclose(got, (along * math.cos(b), along * math.sin(b), 0.0), atol=1e-15)
    assert _misfit([b] * 4, (0.5, 0.3, 0.0)) <= 1e-15            # parallel wheels: a rigid translation
    # a known ICR at (cx, cy): w = omega (cy, -cx, 1); wheels tangent to circles about it
    cx, cy, om = 0.3, 2.0, -0.4
    beta = [math.atan2(x - cx, -(y - cy)) for x, y in zip(ROBOT.xs, ROBOT.ys)]
    drive = (om * cy, -om * cx, om)
    np.testing.assert_allclose(_rolling(beta, drive), drive, atol=1e-14)
    assert _misfit(beta, drive) <= 1e-14


@settings(max_examples=60, deadline=None)
@given(speed, speed, speed, st.lists(st.floats(-3.2, 3.2), min_size=4, max_size=4))
def test_forward_kinematics_is_the_least_squares_fit(vx, vy, om, beta):
    # independent: numpy's least squares on the 8x3 system of the wheel-centre velocities
    rows, v = [], []
    for x, y, b in zip(ROBOT.xs, ROBOT.ys, beta):
        e = np.array([math.cos(b), math.sin(b)])
        u = np.array([vx - om * y, vy + om * x])
        v += list((e @ u) * e)
        rows += [(1.0, 0.0, -y), (0.0, 1.0, x)]
    twist, res, *_ = np.linalg.lstsq(np.array(rows), np.array(v), rcond=None)
    np.testing.assert_allclose(_rolling(beta, (vx, vy, om)), twist, atol=1e-12)
    expected = math.sqrt(res[0]) if len(res) else 0.0
    assert abs(_misfit(beta, (vx, vy, om)) - expected) <= 1e-9
    # an asymmetric geometry (sum of positions not zero) exercises the full normal matrix
    odd = kin.RigidFit((0.9, -0.4, 0.7, -0.6), (0.5, 0.45, -0.3, -0.55))
    rows = [r for x, y in zip(odd.xs, odd.ys) for r in ((1.0, 0.0, -y), (0.0, 1.0, x))]
    ux, uy = odd.rolling_velocities([math.cos(b) for b in beta], [math.sin(b) for b in beta], (vx, vy, om))
    v = [c for pair in zip(ux, uy) for c in pair]
    np.testing.assert_allclose(odd.twist(ux, uy), np.linalg.lstsq(np.array(rows), np.array(v), rcond=None)[0],
                               atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(speed, speed, speed, st.lists(st.floats(-6.0, 6.0), min_size=4, max_size=4))
def test_no_slip_when_the_wheels_agree(vx, vy, om, current):
    """Invariant: wheels tangent to their velocities (either representative) realize the drive twist exactly."""
    angles, _ = ROBOT.wheel_states(vx, vy, om, current_angles=current)
    np.testing.assert_allclose(_rolling(angles, (vx, vy, om)), (vx, vy, om), atol=1e-12)
    assert _misfit(angles, (vx, vy, om)) <= 1e-12


def test_forward_kinematics_vectorized_matches_scalar():
    rng = np.random.default_rng(3)
    beta, drive = rng.uniform(-3, 3, (50, 4)), rng.uniform(-1, 1, (50, 3))
    twist = FIT.rolling(np.cos(beta).T, np.sin(beta).T, drive.T)
    for k in range(50):
        np.testing.assert_allclose([c[k] for c in twist], _rolling(beta[k].tolist(), drive[k].tolist()), atol=1e-14)


@settings(max_examples=40, deadline=None)
@given(speed, speed, speed, st.lists(st.floats(-3.2, 3.2), min_size=4, max_size=4),
       st.lists(st.floats(0.5, 1.5), min_size=4, max_size=4))
def test_rolling_is_the_fit_of_the_rolling_velocities(vx, vy, om, beta, factors):
    c, s = [math.cos(b) for b in beta], [math.sin(b) for b in beta]
    for f in (None, factors):
        np.testing.assert_allclose(FIT.rolling(c, s, (vx, vy, om), f),
                                   FIT.twist(*FIT.rolling_velocities(c, s, (vx, vy, om), f)), atol=1e-13)


def _bits(values):
    """The IEEE bit patterns of floats (tells -0.0 from 0.0)."""
    return [math.copysign(1.0, v) for v in values], [float(v).hex() for v in values]


@settings(max_examples=80, deadline=None)
@given(st.lists(st.floats(-4, 4), min_size=4, max_size=4), st.lists(speed, min_size=3, max_size=3),
       st.sampled_from([ROBOT, Robot(xs=(0.7, -0.4, 0.5, -0.6), ys=(0.5, 0.3, -0.35, -0.45))]))
def test_rolling4_is_rolling_bit_for_bit(beta, drive, robot):
    # the exact hold's unrolled fit is the documented RigidFit.rolling, operation for operation
    cos, sin = [math.cos(b) for b in beta], [math.sin(b) for b in beta]
    fit = robot.fit
    assert _bits(fit.rolling4(*cos, *sin, *drive)) == _bits(fit.rolling(cos, sin, drive))
    assert _bits(fit.rolling4(*cos, *sin, 0.0, -0.0, 0.0)) == _bits(fit.rolling(cos, sin, (0.0, -0.0, 0.0)))


def test_rolling4_needs_four_wheels():
    with pytest.raises(ValueError, match="four wheels"):
        kin.RigidFit((0.5, -0.5, 0.0), (0.3, 0.3, -0.3)).rolling4(1, 1, 1, 1, 0, 0, 0, 0, 1.0, 0.0, 0.0)
