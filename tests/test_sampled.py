"""Sampled-data certificates: the held loop against independent computations."""

from __future__ import annotations

import numpy as np
import pytest
from _verify_support import analysis, spec

from verify.sampled import certify_sampled, held_transition


def _design(mode="q1"):
    design = spec().automaton.modes[mode].design
    a, b = design.matrices
    return a, b, np.asarray(design.gain), np.asarray(design.lyapunov)


@pytest.mark.parametrize("tau", [0.0, 0.007, 0.02, 0.35])
def test_held_transition_is_the_exponential_of_the_augmented_matrix(tau):
    """Closed form (A^2 = 0) against scipy's expm of [[A, B], [0, 0]] tau."""
    from scipy.linalg import expm

    a, b, k, _ = _design()
    n, m = b.shape
    aug = np.zeros((n + m, n + m))
    aug[:n, :n], aug[:n, n:] = a, b
    e = expm(aug * tau)
    np.testing.assert_allclose(held_transition(a, b, k, tau), e[:n, :n] - e[:n, n:] @ k, rtol=0, atol=1e-13)


def test_held_transition_matches_integrating_the_held_loop():
    """Second method: x' = A x - B K x0 integrated by solve_ivp over one period."""
    from scipy.integrate import solve_ivp

    a, b, k, _ = _design()
    x0 = np.random.default_rng(5).normal(size=a.shape[0])
    u = -k @ x0
    sol = solve_ivp(lambda t, x: a @ x + b @ u, (0.0, 0.02), x0, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(held_transition(a, b, k, 0.02) @ x0, sol.y[:, -1], rtol=0, atol=1e-10)


def test_discrete_lyapunov_matrix_agrees_with_python_control():
    import control

    cert = analysis().sampled["q1"]
    phi = cert.phi
    np.testing.assert_allclose(cert.discrete_lyapunov, control.dlyap(phi.T, np.eye(len(phi))), rtol=1e-9)
    assert cert.residual < 1e-12 and cert.rho < 1.0


@pytest.mark.parametrize("mode", ["q0", "q1", "q4"])
def test_per_tick_and_state_bounds_hold_on_sampled_runs(mode):
    cert = analysis().sampled[mode]
    p, phi = cert.lyapunov, cert.phi
    rng = np.random.default_rng(7)
    ticks = np.arange(400)
    for _ in range(40):
        x0 = rng.normal(size=len(phi)) * rng.uniform(0.01, 3.0)
        xs = [x0]
        for _ in ticks[1:]:
            xs.append(phi @ xs[-1])
        values = np.array([x @ p @ x for x in xs])
        v0 = values[0]
        assert np.all(values <= v0 * cert.envelope(ticks) * (1 + 1e-12))
        assert np.all(values <= cert.bound_from(x0, ticks) * (1 + 1e-12))
        assert np.all(values[1:] <= cert.rho_p * values[:-1] * (1 + 1e-12))
    assert cert.ticks_to(0.01) == int(np.argmax(cert.envelope(np.arange(1000)) <= 0.01))


def test_the_state_bound_is_tight_where_the_worst_case_is_not():
    """From an actual error the modal bound stays near the true V; the worst-case envelope does not."""
    cert = analysis().sampled["q1"]
    x0 = np.array([0.3, -0.2, 0.1, 0.0, 0.0, 0.0])
    xn = np.linalg.matrix_power(cert.phi, 200) @ x0
    true = xn @ cert.lyapunov @ xn
    assert cert.bound_from(x0, np.array([200]))[0] <= 3.0 * true
    assert (x0 @ cert.lyapunov @ x0) * cert.envelope(200) > 3.0 * true


def test_intersample_factor_bounds_v_between_ticks():
    """The exact worst ratio V(M(tau) x) / V(x) (a generalized eigenvalue) at random tau stays below mu."""
    from scipy.linalg import eigh

    a, b, k, p = _design("q3")
    cert = analysis().sampled["q3"]
    taus = np.random.default_rng(9).uniform(0.0, cert.period, 300)
    worst = max(float(eigh(m.T @ p @ m, p, eigvals_only=True)[-1])
                for m in (held_transition(a, b, k, float(tau)) for tau in taus))
    assert worst <= cert.mu < worst + 0.01


def test_a_rate_too_low_for_the_gains_is_refused():
    from verify.errors import VerificationError

    a, b, k, p = _design()
    with pytest.raises(VerificationError, match="unstable.*raise simulation.control_rate"):
        certify_sampled(a, b, k, p, 2.0, mode="q1")


@pytest.mark.parametrize("mode", ["q1", "q3"])
def test_bound_over_a_range_is_bound_from_bit_for_bit_and_reuses_its_tables(mode):
    cert = analysis().sampled[mode]
    rng = np.random.default_rng(7)
    for first, count in ((0, 256), (256, 256), (512, 17), (0, 5000)):
        for _ in range(3):
            x = rng.normal(size=cert.lyapunov.shape[0])
            assert np.array_equal(cert.bound_over(x, first, count), cert.bound_from(x, np.arange(first, first + count)))
    assert (256, 256) in cert._tables and (0, 5000) not in cert._tables       # long ranges are not kept


@pytest.mark.parametrize("mode", ["q1", "q3"])
def test_disturbance_floor_bounds_the_disturbed_part_of_a_simulated_held_loop(mode):
    """x_{k+1} = Phi x_k + d_k with random bounded d_k: at every n the V of x_n - Phi^n x_0 (the part
    the disturbance made, simulated from zero) is at most the floor of x_0..x_n, and the floor is at
    most the ultimate ball c_up (max |d|_{P_d} / (1 - rho^(1/2)))^2; the full state obeys the ISS bound."""
    a, b, k, p = _design(mode)
    cert = analysis().sampled[mode]
    rng = np.random.default_rng(11)
    n = 400
    d = rng.uniform(-1.0, 1.0, size=(n, a.shape[0])) * 1e-3 * rng.uniform(0.0, 1.0, size=(n, 1))
    x, z = [rng.normal(size=a.shape[0]) * 0.05], [np.zeros(a.shape[0])]
    for dk in d:
        x.append(cert.phi @ x[-1] + dk)
        z.append(cert.phi @ z[-1] + dk)
    x = np.array(x)
    pd = cert.discrete_lyapunov
    w = float(np.sqrt(np.max(np.einsum("ij,jk,ik->i", d, pd, d))))
    ball = cert.c_up * (w / (1.0 - np.sqrt(cert.rho))) ** 2
    for m in (1, 2, 17, 150, n):
        floor = cert.disturbance_floor(x[:m + 1])
        assert float(z[m] @ p @ z[m]) <= floor <= ball
        start = float(np.sqrt(x[0] @ pd @ x[0])) * np.sqrt(cert.rho) ** m
        assert float(np.sqrt(x[m] @ pd @ x[m])) <= start + np.sqrt(floor / cert.c_up) * (1 + 1e-12)
    assert cert.disturbance_floor(x[:1]) == 0.0
    assert cert.disturbance_floor(np.array([x[0], cert.phi @ x[0]])) <= 1e-30       # no disturbance: no floor


def test_disturbance_floor_is_exact_for_a_constant_push_on_a_scalar_loop():
    """Closed form: x' = u, u = -k x held for T, so Phi = 1 - kT, P = 1/(2k), P_d = 1/(1 - Phi^2),
    rho = Phi^2, c_up = P / P_d; a constant d from x_0 = 0 gives x_n = d (1 - Phi^n)/(1 - Phi) and the
    floor c_up sigma_n^2 equals V(x_n) = P x_n^2 (the triangle inequality is tight: all terms align)."""
    gain, period, push = 2.0, 0.1, 3e-3
    cert = certify_sampled(np.zeros((1, 1)), np.ones((1, 1)), np.array([[gain]]), np.array([[1.0 / (2.0 * gain)]]),
                           period)
    phi = 1.0 - gain * period
    assert cert.phi[0, 0] == pytest.approx(phi, rel=1e-15)
    assert cert.discrete_lyapunov[0, 0] == pytest.approx(1.0 / (1.0 - phi ** 2), rel=1e-12)
    assert cert.rho == pytest.approx(phi ** 2, rel=1e-8)
    for n in (1, 5, 40):
        x = np.array([[push * (1.0 - phi ** m) / (1.0 - phi)] for m in range(n + 1)])
        value = float(x[-1, 0] ** 2 / (2.0 * gain))
        assert cert.disturbance_floor(x) == pytest.approx(value, rel=1e-8)
        assert cert.disturbance_floor(x) >= value


@pytest.mark.parametrize("mode", ["q1", "q3", "q4"])
def test_disturbance_floors_of_many_visits_are_the_floor_of_each(mode):
    """disturbance_floors (all visits at once: one pass, faded sums per visit) against disturbance_floor of
    each visit, on random visits of every length (none, one tick, two, long ones past a chunk), with
    disturbances from none to large; a visit after a large one carries nothing of it.

    The two may differ by the order of the summation (relative (n + 1) u each) and by the rounding of
    ``d_k = x_{k+1} - Phi x_k`` where the BLAS rounds a row of a product of one row otherwise than of many
    (at most ~16 u |P_d^(1/2)| (|x_{k+1}| + |Phi| |x_k|) per row, absolute: both are roundings of the same
    exact d); beyond that the fast floor is never below the reference one."""
    from verify import sampled

    cert = analysis().sampled[mode]
    rng = np.random.default_rng(7)
    dim = cert.phi.shape[0]
    u = np.finfo(float).eps / 2
    lengths = [0, 1, 2, 2, 3, 5000, 1, 40, sampled._CHUNK + 7, 2, 300] + [int(n) for n in rng.integers(0, 900, 30)]
    visits, scales = [], []
    for length in lengths:
        scale = 10.0 ** rng.uniform(-6, 1)
        x = [rng.normal(size=dim) * 0.1]
        for _ in range(max(0, length - 1)):
            x.append(cert.phi @ x[-1] + rng.normal(size=dim) * scale * rng.uniform(0.0, 1.0))
        visits.append(np.array(x[:length]).reshape(length, dim))
        scales.append(scale)
    tiny = [rng.normal(size=dim)]
    for _ in range(60):
        tiny.append(cert.phi @ tiny[-1] + rng.normal(size=dim) * 1e-13)
    visits += [visits[5] * 1e6, np.zeros((50, dim)), np.array(tiny)]       # loud, at rest, d far below x
    fast = cert.disturbance_floors(visits)
    reference = np.array([cert.disturbance_floor(x) for x in visits])
    assert fast.shape == (len(visits),) and np.all(np.isfinite(fast))
    assert np.array_equal(fast == 0.0, reference == 0.0) and fast[-2] == 0.0

    half = float(np.sqrt(np.linalg.eigvalsh(cert.discrete_lyapunov)[-1]))
    norm_phi = float(np.linalg.norm(cert.phi, 2))
    for x, f, r in zip(visits, fast, reference, strict=True):
        if len(x) < 2:
            continue
        size = np.linalg.norm(x, axis=1)
        fade = np.sqrt(cert.rho) ** np.arange(len(x) - 2, -1, -1.0)
        rounding = float(fade @ (16.0 * u * half * (size[1:] + norm_phi * size[:-1])))
        room = np.sqrt(cert.c_up * sampled._SAFETY) * rounding + 4.0 * len(x) * u * np.sqrt(r)
        assert abs(np.sqrt(f) - np.sqrt(r)) <= room
    judged = reference[:len(lengths)] > 0.0                # random disturbances >= 1e-6 of x: rounding is small
    gap = (fast[:len(lengths)][judged] - reference[:len(lengths)][judged]) / reference[:len(lengths)][judged]
    assert np.max(np.abs(gap)) < 1e-9
    assert cert.disturbance_floors([]).shape == (0,)
