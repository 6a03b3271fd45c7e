"""Lagrangian dynamics and the torque plant against independent computations."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from hybrid.plant.models import BETA, TWIST, Actuation, TorquePlant, make_state
from hybrid.plant.realism import Realism
from hybrid.robot import dynamics as dyn
from hybrid.robot.kinematics import sliding_rows
from hybrid.robot.model import Limits, Robot

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"
ROBOT = Robot.from_spec(yaml.safe_load(SPEC.read_text())["robot"])
FREE = replace(ROBOT, limits=Limits())             # the default robot without actuator limits
# an asymmetric robot: M has off-diagonal terms
SKEW = Robot(xs=(0.7, -0.4, 0.5, -0.6), ys=(0.5, 0.3, -0.35, -0.45), frame_mass=90.0, wheel_mass=12.0)
angle = st.floats(-1.3, 1.3)


def rot(theta):
    """R(θ): field frame to vehicle frame (seed 002)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


@pytest.mark.parametrize("robot", [ROBOT, SKEW])
def test_mass_matrix_from_point_masses(robot):
    """Hessian of T = ½ m_f |v|² + ½ I_f ω² + Σ ½ m_w |v + ω × p_i|² (the corrected M33)."""
    def energy(w):
        total = 0.5 * robot.frame_mass * (w[0] ** 2 + w[1] ** 2) + 0.5 * robot.frame_inertia * w[2] ** 2
        for x, y in zip(robot.xs, robot.ys):
            total += 0.5 * robot.wheel_mass * ((w[0] - w[2] * y) ** 2 + (w[1] + w[2] * x) ** 2)
        return total

    basis = np.eye(3)
    hess = np.array([[energy(a + b) - energy(a) - energy(b) for b in basis] for a in basis])
    np.testing.assert_allclose(dyn.mass_matrix(robot), hess, atol=1e-12)
    assert dyn.mass_matrix(robot)[2, 2] == pytest.approx(
        robot.frame_inertia + robot.wheel_mass * sum(length ** 2 for length in robot.l))


def test_inertia_blocks():
    np.testing.assert_allclose(dyn.steering_inertia(ROBOT), 0.08 * np.eye(4))
    np.testing.assert_allclose(dyn.spin_inertia(ROBOT), 0.16 * np.eye(4))
    np.testing.assert_allclose(dyn.coupling(ROBOT)[2], [0.08] * 4)
    assert not np.any(dyn.coupling(ROBOT)[:2])


@settings(max_examples=30, deadline=None)
@given(st.floats(-3, 3), st.lists(st.floats(-2, 2), min_size=6, max_size=6))
def test_inertial_force_matches_field_frame_lagrangian(theta, values):
    """M ẇ − ad*_w(M w) equals R(θ) [d/dt ∂T/∂ξ̇ − ∂T/∂ξ] with T = ½ ξ̇ᵀ Rᵀ M R ξ̇."""
    m = dyn.mass_matrix(SKEW)
    w, w_rate = np.array(values[:3]), np.array(values[3:])
    xi_dot = rot(theta).T @ w
    h = 1e-6
    d_rot = (rot(theta + h) - rot(theta - h)) / (2 * h)
    xi_ddot = rot(theta).T @ (w_rate - d_rot @ xi_dot * w[2])

    def momentum(th, xd):
        return rot(th).T @ m @ rot(th) @ xd

    def energy(th):
        return 0.5 * xi_dot @ rot(th).T @ m @ rot(th) @ xi_dot

    d_momentum = (momentum(theta + h * w[2], xi_dot + h * xi_ddot)
                  - momentum(theta - h * w[2], xi_dot - h * xi_ddot)) / (2 * h)
    lagrange = d_momentum - np.array([0.0, 0.0, (energy(theta + h) - energy(theta - h)) / (2 * h)])
    np.testing.assert_allclose(dyn.inertial_force(SKEW, w, w_rate), rot(theta) @ lagrange, atol=1e-6)


def test_e_maps_torques_to_the_body_wrench_with_matching_power():
    beta = ROBOT.complete_angles(0.3, -0.2)
    w = ROBOT.sigma(0.3, -0.2) * 0.6
    tau = np.array([1.0, -2.0, 0.5, 3.0])
    spin = ROBOT.J1(beta) @ w / ROBOT.wheel_radius
    assert math.isclose(float((dyn.E_matrix(ROBOT, beta) @ tau) @ w), float(tau @ spin), rel_tol=1e-12)


@settings(max_examples=30, deadline=None)
@given(angle, angle)
def test_h1_phi1_and_d(b1, b2):
    beta = ROBOT.complete_angles(b1, b2)
    sig, n = ROBOT.sigma(b1, b2), ROBOT.sigma_derivative(b1, b2)
    d = dyn.D_matrix(ROBOT, beta)
    np.testing.assert_allclose(d, d.T)
    assert np.min(np.linalg.eigvalsh(d)) > 0
    e = dyn.E_matrix(ROBOT, beta)
    assert dyn.h1(ROBOT, beta, sig) == pytest.approx(sig @ (dyn.mass_matrix(ROBOT) + 0.16 * e @ e.T) @ sig)
    np.testing.assert_allclose(dyn.phi1(ROBOT, beta, sig, n), sig @ d @ n)
    if np.linalg.norm(sig) > 1e-3:
        assert dyn.h1(ROBOT, beta, sig) > 0


def test_distribute_is_sign_balanced():
    b = np.array([0.5, -2.0, 1.5, 0.0])
    tau = dyn.distribute(b, 8.0)
    np.testing.assert_allclose(np.abs(tau[:3]), 2.0)
    assert tau[3] == 0.0 and math.isclose(b @ tau, 8.0)
    np.testing.assert_array_equal(np.sign(tau), np.sign(b))
    np.testing.assert_array_equal(dyn.distribute(np.zeros(4), 5.0), 0.0)


def _eta_rate(robot, pair, s, ds):
    i, j = pair[0] - 1, pair[1] - 1
    beta, w = s[BETA], s[TWIST]
    sig = robot.sigma(beta[i], beta[j], pair)
    sig_dot = robot.sigma_derivative(beta[i], beta[j], pair) @ ds[BETA][[i, j]]
    sq = sig @ sig
    return (ds[TWIST] @ sig + w @ sig_dot) / sq - 2 * (w @ sig) * (sig @ sig_dot) / sq ** 2


def _pair_rates(robot, beta, pair, eta, zeta, nu):
    i, j = pair[0] - 1, pair[1] - 1
    sig = robot.sigma(beta[i], beta[j], pair)
    rate = sig * nu + robot.sigma_derivative(beta[i], beta[j], pair) @ zeta * eta
    rates = robot.wheel_angle_rates(beta, sig * eta, rate)
    rates[[i, j]] = zeta
    return rates


@settings(max_examples=40, deadline=None)
@given(angle, angle, st.floats(0.1, 2.0), st.floats(-2, 2), angle, angle,
       st.sampled_from([(1, 2), (3, 4)]), st.sampled_from([FREE, SKEW]))
def test_computed_torque_gives_eta_rate_nu(b1, b2, eta, nu, z1, z2, pair, robot):
    sig = robot.sigma(b1, b2, pair)
    if np.linalg.norm(sig) < 0.05:
        return
    beta = robot.complete_angles(b1, b2, pair)
    zeta = np.array([z1, z2])
    rates = _pair_rates(robot, beta, pair, eta, zeta, nu)
    tau = robot.computed_torque(beta, eta, zeta, nu, pair)
    s = make_state((0.0, 0.0, 0.3), beta, sig * eta)
    ds = TorquePlant(robot).derivative(0.0, s, Actuation(steering_rates=rates, torques=tau))
    assert abs(_eta_rate(robot, pair, s, ds) - nu) <= 1e-9


def test_computed_torque_along_a_simulated_motion():
    """Closed loop over 4 s: η(t) follows η0 + ∫ν and the wheels never slide."""
    plant = TorquePlant(ROBOT)
    pair, eta0 = (1, 2), 0.5

    def nu(t):
        return 0.2 * math.cos(t)

    def zeta(t):
        return np.array([0.3 * math.sin(0.8 * t), -0.2 * math.cos(0.5 * t)])

    def rhs(t, s):
        beta, w = s[BETA], s[TWIST]
        eta = ROBOT.eta(beta, w, pair)
        rates = _pair_rates(ROBOT, beta, pair, eta, zeta(t), nu(t))
        tau = ROBOT.computed_torque(beta, eta, zeta(t), nu(t), pair)
        return plant.derivative(t, s, Actuation(steering_rates=rates, torques=tau))

    beta0 = ROBOT.complete_angles(0.2, -0.1)
    s0 = make_state((0, 0, 0), beta0, ROBOT.sigma(0.2, -0.1) * eta0)
    sol = solve_ivp(rhs, (0.0, 4.0), s0, rtol=1e-11, atol=1e-12)
    end = sol.y[:, -1]
    assert abs(ROBOT.eta(end[BETA], end[TWIST], pair) - (eta0 + 0.2 * math.sin(4.0))) <= 1e-8
    assert max(plant.no_slip_residual(sol.y[:, k]) for k in range(sol.y.shape[1])) <= 1e-8


@pytest.mark.parametrize("robot", [ROBOT, SKEW])
@pytest.mark.parametrize("b1, b2, speed", [(0.3, -0.2, 0.8), (math.pi / 2, math.pi / 2, 0.6), (0.25, 0.25, 1.0)])
def test_zero_torque_frozen_steering_conserves_energy(robot, b1, b2, speed):
    if abs(b1 - math.pi / 2) < 1e-9:                    # cross driving: all wheels parallel
        beta = np.full(4, b1)
        w = np.array([0.0, speed, 0.0])
    else:
        beta = robot.complete_angles(b1, b2)
        sig = robot.sigma(b1, b2)
        w = sig / np.linalg.norm(sig) * speed
    plant = TorquePlant(robot)
    act = Actuation(torques=np.zeros(4))
    s0 = make_state((0, 0, 0), beta, w)
    sol = solve_ivp(lambda t, s: plant.derivative(t, s, act), (0.0, 20.0), s0, rtol=1e-10, atol=1e-12)
    energies = [plant.kinetic_energy(sol.y[:, k]) for k in range(sol.y.shape[1])]
    assert max(abs(e - energies[0]) for e in energies) <= 1e-8 * energies[0]
    assert plant.no_slip_residual(sol.y[:, -1]) <= 1e-9


@pytest.mark.parametrize("beta, w, rate", [
    ([math.pi / 2] * 4, [0.0, 0.5, 0.0], [0.0, 0.4, 0.0]),            # cross driving
    ([-0.7] * 4, [0.3 * math.cos(-0.7), 0.3 * math.sin(-0.7), 0.0], [0.2 * math.cos(-0.7), 0.2 * math.sin(-0.7), 0.0]),
])
def test_drive_torques_realize_the_twist_rate_in_translation(beta, w, rate):
    tau = ROBOT.drive_torques(beta, np.zeros(4), w, rate)
    np.testing.assert_allclose(np.abs(tau), np.abs(tau[0]))
    ds = TorquePlant(ROBOT).derivative(0.0, make_state((0, 0, 0), beta, w),
                                       Actuation(torques=tau))
    np.testing.assert_allclose(ds[TWIST], rate, atol=1e-12)


def test_drive_torques_with_turning_and_steering():
    beta = ROBOT.complete_angles(0.3, -0.2)
    sig, n = ROBOT.sigma(0.3, -0.2), ROBOT.sigma_derivative(0.3, -0.2)
    zeta = np.array([0.2, 0.1])
    w, rate = sig * 0.7, sig * 0.3 + n @ zeta * 0.7
    rates = ROBOT.wheel_angle_rates(beta, w, rate)
    tau = ROBOT.drive_torques(beta, rates, w, rate)
    ds = TorquePlant(ROBOT).derivative(0.0, make_state((0, 0, 0), beta, w),
                                       Actuation(steering_rates=rates, torques=tau))
    np.testing.assert_allclose(ds[TWIST], rate, atol=1e-10)


def test_mass_mismatch_scales_the_response():
    beta = np.zeros(4)
    w, rate = [0.5, 0.0, 0.0], [0.3, 0.0, 0.0]
    tau = ROBOT.drive_torques(beta, np.zeros(4), w, rate)
    plant = TorquePlant(ROBOT, Realism(mass_mismatch=0.1))
    ds = plant.derivative(0.0, make_state((0, 0, 0), beta, w), Actuation(torques=tau))
    assert ds[7] == pytest.approx(0.3 / 1.1, rel=1e-12)
    assert plant.true_robot.frame_mass == pytest.approx(132.0)


def test_kinetic_energy_with_steering_rates():
    beta, w, rates = np.zeros(4), np.array([0.5, 0.0, 0.2]), np.array([0.1, 0.2, 0.0, -0.1])
    base = dyn.kinetic_energy(ROBOT, beta, w)
    full = dyn.kinetic_energy(ROBOT, beta, w, rates)
    assert full - base == pytest.approx(0.2 * 0.08 * rates.sum() + 0.5 * 0.08 * rates @ rates)


def _multiplier_acceleration(robot, theta, beta, beta_rates, w, tau):
    """Independent method: Lagrange multipliers in q = (X, Y, θ, φ1..φ4) with β prescribed.

    T = ½ ξ̇ᵀ Rᵀ M R ξ̇ + ½ I_w |φ̇|², constraints J1(β) R ξ̇ − r φ̇ = 0 and C1(β) R ξ̇ = 0;
    the (redundant) KKT system is solved by least squares. Returns the body twist rate.
    """
    m = dyn.mass_matrix(robot)

    def mass(th):
        out = np.zeros((7, 7))
        out[:3, :3] = rot(th).T @ m @ rot(th)
        out[3:, 3:] = robot.wheel_inertia * np.eye(4)
        return out

    def constraints(th, b):
        a = np.zeros((8, 7))
        a[:4, :3] = robot.J1(b) @ rot(th)
        a[:4, 3:] = -robot.wheel_radius * np.eye(4)
        a[4:, :3] = robot.C1(b) @ rot(th)
        return a

    xi_dot = rot(theta).T @ w
    q_dot = np.concatenate((xi_dot, robot.J1(beta) @ w / robot.wheel_radius))
    h = 1e-6
    d_mass = (mass(theta + h) - mass(theta - h)) / (2 * h)
    d_energy = 0.5 * q_dot @ d_mass @ q_dot                     # ∂T/∂θ
    th_rate = w[2]
    d_constraints = (constraints(theta + h * th_rate, beta + h * beta_rates)
                     - constraints(theta - h * th_rate, beta - h * beta_rates)) / (2 * h)
    rhs = np.concatenate((np.concatenate(([0.0, 0.0, 0.0], tau)) - d_mass * th_rate @ q_dot
                          + np.array([0, 0, d_energy, 0, 0, 0, 0]), -d_constraints @ q_dot))
    a = constraints(theta, beta)
    kkt = np.block([[mass(theta), a.T], [a, np.zeros((8, 8))]])
    q_ddot = np.linalg.lstsq(kkt, rhs, rcond=1e-12)[0][:7]
    d_rot = (rot(theta + h) - rot(theta - h)) / (2 * h)
    return rot(theta) @ q_ddot[:3] + d_rot @ xi_dot * th_rate


@settings(max_examples=25, deadline=None)
@given(angle, angle, st.floats(-3, 3), st.floats(0.2, 1.5), angle, angle,
       st.lists(st.floats(-5, 5), min_size=4, max_size=4), st.sampled_from([FREE, SKEW]))
def test_torque_plant_matches_lagrange_multipliers(b1, b2, theta, eta, z1, z2, tau, robot):
    sig = robot.sigma(b1, b2)
    if np.linalg.norm(sig) < 0.1:
        return
    beta = robot.complete_angles(b1, b2)
    w = sig * eta
    rate = robot.sigma_derivative(b1, b2) @ np.array([z1, z2]) * eta
    rates = robot.wheel_angle_rates(beta, w, rate)            # the wheels follow the ICR
    ds = TorquePlant(robot).derivative(0.0, make_state((0.0, 0.0, theta), beta, w),
                                       Actuation(steering_rates=rates, torques=tau))
    expected = _multiplier_acceleration(robot, theta, beta, rates, w, np.array(tau))
    np.testing.assert_allclose(ds[TWIST], expected, atol=1e-6 * max(1.0, np.max(np.abs(expected))))


def _svd_terms(robot, beta, rates, w, k=dyn.BAUMGARTE):
    """The SVD method: u = smallest right singular vector, ẇ⊥ by the rank-2 pseudo-inverse."""
    c1, j1 = robot.C1(beta), robot.J1(beta)
    _, sv, vt = np.linalg.svd(c1)
    slide = c1 @ w
    rhs = rates * (j1 @ w) - k * slide
    w_perp = sum(vt[m] * ((c1 @ vt[m]) @ rhs) / sv[m] ** 2 for m in range(2))
    e = dyn.E_matrix(robot, beta)
    u = vt[2]
    d = dyn.D_matrix(robot, beta, e)
    bias = (u @ d @ w_perp + robot.wheel_inertia * (e.T @ u) @ (rates * slide / robot.wheel_radius)
            - u @ dyn.ad_star(w, dyn.mass_matrix(robot) @ w))
    return u, u @ d @ u, e.T @ u, w_perp, bias


def _special_angles():
    half = math.pi / 2
    return [np.full(4, half), np.full(4, -half), np.zeros(4), np.full(4, 0.4), np.array([half, half, 0.3, -0.3]),
            np.array([half, half + math.pi, -half, half]), ROBOT.complete_angles(half, half),
            ROBOT.complete_angles(1e-300, -1e-300), ROBOT.complete_angles(0.3, -0.2) + 1e-9,
            np.array([0.0, math.pi, 0.0, math.pi])]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.floats(-4, 4), min_size=4, max_size=4), st.sampled_from([ROBOT, SKEW]),
       st.sampled_from(["free", "consistent", "perturbed"]), st.floats(-12, -1))
def test_null_direction_matches_the_svd(angles, robot, kind, scale):
    """Random, ICR-consistent and slightly inconsistent wheel angles: u = ±(smallest right singular vector)."""
    beta = np.array(angles)
    if kind != "free":
        beta = robot.complete_angles(angles[0] % 3 - 1.5, angles[1] % 3 - 1.5)
        if kind == "perturbed":
            beta = beta + 10.0 ** scale * np.array(angles)
    c1 = robot.C1(beta)
    u = np.array(dyn.null_direction(c1.tolist()))
    _, sv, vt = np.linalg.svd(c1)
    assert abs(np.linalg.norm(u) - 1.0) <= 1e-14
    # the Gram matrix squares the conditioning: (σ1² / (σ2² − σ3²))² (about 10 for ICR-consistent wheels)
    assert _distance(u, vt[2]) <= 1e-13 * (sv[0] ** 2 / (sv[1] ** 2 - sv[2] ** 2)) ** 2


def _distance(u, v):
    """Distance of two unit vectors up to sign."""
    return min(np.linalg.norm(u - v), np.linalg.norm(u + v))


@pytest.mark.parametrize("k", range(10))
def test_null_direction_at_special_configurations(k):
    """Cross driving, Σ = 0 of a pair, wheels at 0 and π, near-singular: the SVD's null vector, never NaN."""
    beta = _special_angles()[k]
    c1 = ROBOT.C1(beta)
    u = np.array(dyn.null_direction(c1.tolist()))
    _, sv, vt = np.linalg.svd(c1)
    assert np.all(np.isfinite(u)) and abs(np.linalg.norm(u) - 1.0) <= 1e-14
    assert np.linalg.norm(c1 @ u) <= sv[2] + 1e-12
    assert _distance(u, vt[2]) <= 1e-12


@pytest.mark.parametrize("singular", [(2.0, 2.0, 0.5), (2.0, 2.0 * (1 + 1e-9), 1e-7), (3.0, 1.0, 1.0),
                                      (3.0, 1.0, 1.0 - 1e-13), (2.0, 1e-9, 0.0), (1.0, 0.0, 0.0),
                                      (1.0, 1.0, 1.0), (0.0, 0.0, 0.0)])
def test_null_direction_with_repeated_singular_values(singular):
    """σ1 = σ2, σ2 ≈ σ3 (where the arccosine loses accuracy), rank 1, G ∝ I, zero."""
    rng = np.random.default_rng(7)
    left, _ = np.linalg.qr(rng.standard_normal((4, 3)))
    right, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    rows = left @ np.diag(singular) @ right.T
    u = np.array(dyn.null_direction(rows.tolist()))
    assert np.all(np.isfinite(u)) and abs(np.linalg.norm(u) - 1.0) <= 1e-12
    # u lies in the right singular subspace of the smallest singular value
    assert np.linalg.norm(rows @ u) <= singular[2] + 1e-9 * max(1.0, singular[0])
    if singular[1] - singular[2] > 1e-6 * singular[0]:
        assert _distance(u, right[:, 2]) <= 1e-12


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-4, 4), min_size=4, max_size=4), st.lists(st.floats(-2, 2), min_size=4, max_size=4),
       st.lists(st.floats(-2, 2), min_size=3, max_size=3), st.sampled_from([FREE, SKEW]), st.booleans())
def test_constrained_terms_match_the_svd_method(angles, rates, w, robot, consistent):
    beta = robot.complete_angles(angles[0] % 3 - 1.5, angles[1] % 3 - 1.5) if consistent else np.array(angles)
    rates, w = np.array(rates), np.array(w)
    u, duu, b, w_perp, bias = dyn.constrained_terms(robot, beta, rates, w)
    ref_u, ref_duu, ref_b, ref_perp, ref_bias = _svd_terms(robot, beta, rates, w)
    sign = 1.0 if np.dot(u, ref_u) > 0 else -1.0
    np.testing.assert_allclose(np.array(u) * sign, ref_u, atol=1e-12)
    assert duu == pytest.approx(ref_duu, rel=1e-12)
    np.testing.assert_allclose(np.array(b) * sign, ref_b, atol=1e-11)
    np.testing.assert_allclose(w_perp, ref_perp, atol=1e-11 * max(1.0, np.max(np.abs(ref_perp))))
    assert bias * sign == pytest.approx(ref_bias, rel=1e-10, abs=1e-10)


@pytest.mark.parametrize("k", range(10))
def test_plant_and_torques_are_finite_at_special_configurations(k):
    beta = _special_angles()[k]
    w, rates = np.array([0.3, -0.2, 0.1]), np.array([0.1, -0.2, 0.3, 0.0])
    acc = dyn.acceleration(ROBOT, beta, rates, w, [1.0, -2.0, 0.5, 3.0])
    u, duu, b, w_perp, bias = _svd_terms(ROBOT, beta, rates, w)
    expected = w_perp + u * ((b @ np.array([1.0, -2.0, 0.5, 3.0]) - bias) / duu)
    np.testing.assert_allclose(acc, expected, atol=1e-11)
    assert np.all(np.isfinite(ROBOT.drive_torques(beta, rates, w, [0.1, 0.2, 0.3])))


def _bits(values):
    return [float(v).hex() for v in values]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-4, 4), min_size=4, max_size=4), st.lists(st.floats(-2, 2), min_size=4, max_size=4),
       st.lists(st.floats(-2, 2), min_size=3, max_size=3), st.sampled_from([ROBOT, SKEW]))
def test_wheel_geometry_is_the_gram_of_the_sliding_rows_and_reusable(angles, rates, w, robot):
    geometry = dyn.wheel_geometry(robot, angles)
    rows, gram = geometry[0], geometry[1]
    c1 = sliding_rows(angles, robot.xs, robot.ys)
    np.testing.assert_allclose(gram, (c1.T @ c1)[np.triu_indices(3)], rtol=1e-12, atol=1e-12)
    assert _bits(gram) == _bits(dyn._gram([(-s, c, k) for c, s, k, _ in rows]))
    # the terms with the geometry handed in are those computed afresh, bit for bit
    fresh = dyn.constrained_terms(robot, angles, rates, w)
    reused = dyn.constrained_terms(robot, angles, rates, w, geometry=geometry)
    flat = [fresh[0], (fresh[1],), fresh[2], fresh[3], (fresh[4],)]
    assert [_bits(v) for v in flat] == [_bits(v) for v in [reused[0], (reused[1],), reused[2], reused[3],
                                                           (reused[4],)]]


def test_torque_plant_reuses_geometry_and_held_commands_bit_for_bit():
    # one plant through an RK4-like sequence of calls against a fresh plant per call
    plant = TorquePlant(ROBOT)
    act = Actuation(steering_rates=[0.3, -0.2, 0.1, 0.0], torques=[100.0, -20.0, 5.0, 1.0])
    states = [make_state((0.1, 0.2, 0.3), (0.2, -0.1, 0.05, 0.0), (0.5, 0.02, 0.1)),
              make_state((0.1, 0.2, 0.3), (0.2, -0.1, 0.05, 0.0), (0.6, 0.01, 0.1)),     # same angles
              make_state((0.1, 0.2, 0.3), (0.2, -0.1, 0.05, 0.0), (3.0, 0.0, 0.1)),      # at the speed limit
              make_state((0.1, 0.2, 0.3), (0.2, -0.1, 0.05, 0.3), (0.5, 0.02, 0.1)),
              make_state((0.1, 0.2, 0.3), (0.2, -0.1, 0.05, -0.0), (0.5, 0.02, 0.1))]   # -0.0 is not 0.0
    for s in states + states[::-1]:
        values = s.tolist()
        assert _bits(plant.derivative_values(0.0, values, act)) == _bits(
            TorquePlant(ROBOT).derivative_values(0.0, values, act))
    other = Actuation(steering_rates=[0.0, 0.0, 0.0, 0.0], torques=[-1.0, 2.0, -3.0, 4.0])
    values = states[0].tolist()
    assert _bits(plant.derivative_values(0.0, values, other)) == _bits(
        TorquePlant(ROBOT).derivative_values(0.0, values, other))


def _apply_pinv(factors, u, l1, v):
    """:func:`dyn._pinv_factors` applied as its docstring says."""
    a00, a01, a02, a11, a12, a22, inv, rank2 = factors
    a = np.array([[a00, a01, a02], [a01, a11, a12], [a02, a12, a22]])
    out = (a @ v) * inv
    return out - np.array(u) * (np.dot(u, v) / l1) if rank2 else out


@pytest.mark.parametrize("singular", [(2.0, 1.0, 0.0), (3.0, 1.0, 0.5), (2.0, 2.0, 1e-7), (1.0, 0.3, 0.1),
                                      "rank 1"])
def test_pinv_factors_are_the_rank2_pseudo_inverse(singular):
    """``(A v) inv − u (u·v)/λ1`` is Σ_{k=1,2} v_k v_kᵀ v / λ_k of G = rowsᵀ rows (numpy's eigh);
    rank 1 (λ2 found zero) the pseudo-inverse of G (numpy's pinv)."""
    rng = np.random.default_rng(3)
    left, _ = np.linalg.qr(rng.standard_normal((4, 3)))
    right, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    rows = np.array([[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]) if singular == "rank 1" else left @ np.diag(singular) @ right.T
    g = dyn._gram(rows.tolist())
    u, l1, l2, l3 = dyn._gram_eigen(g)
    lam, vec = np.linalg.eigh(rows.T @ rows)
    assert dyn._pinv_factors(g, u, l1, l2, l3)[-1] is (singular != "rank 1")
    if singular != "rank 1":
        expected = sum(np.outer(vec[:, k], vec[:, k]) / lam[k] for k in (1, 2))
    else:
        expected = np.linalg.pinv(rows.T @ rows, rcond=1e-9)
    for v in rng.standard_normal((5, 3)):
        got = _apply_pinv(dyn._pinv_factors(g, u, l1, l2, l3), u, l1, v)
        np.testing.assert_allclose(got, expected @ v, rtol=1e-9, atol=1e-9 * np.linalg.norm(expected @ v))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-4, 4), min_size=4, max_size=4), st.lists(st.floats(-2, 2), min_size=4, max_size=4),
       st.lists(st.floats(-2, 2), min_size=3, max_size=3), st.lists(st.floats(-50, 50), min_size=4, max_size=4),
       st.sampled_from([ROBOT, SKEW]))
def test_reduced_acceleration_is_the_acceleration(angles, rates, w, tau, robot):
    """From the wheel geometry: ``acceleration_values`` bit for bit, ``b``, ``uᵀDu`` of the geometry as
    numpy computes ``Eᵀu`` and ``uᵀ D u``, and the SVD method's twist rate."""
    geometry = dyn.wheel_geometry(robot, angles)
    got = dyn.reduced_acceleration(geometry, rates, w, tau)
    assert _bits(got) == _bits(dyn.acceleration_values(robot, np.array(angles), np.array(rates), np.array(w),
                                                       np.array(tau)))
    u = np.array(geometry[2][0])
    e = dyn.E_matrix(robot, angles)
    np.testing.assert_allclose(geometry[4], e.T @ u, rtol=1e-12, atol=1e-12)
    assert geometry[5] == pytest.approx(u @ dyn.D_matrix(robot, angles, e) @ u, rel=1e-12)
    ref_u, ref_duu, ref_b, ref_perp, ref_bias = _svd_terms(robot, np.array(angles), np.array(rates), np.array(w))
    expected = ref_perp + ref_u * ((ref_b @ np.array(tau) - ref_bias) / ref_duu)
    np.testing.assert_allclose(got, expected, atol=1e-9 * max(1.0, np.max(np.abs(expected))))
