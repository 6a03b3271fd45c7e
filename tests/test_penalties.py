"""Penalties: transfer gains, the settled level, sound entry bounds, the common-P argument."""

from __future__ import annotations

import math

import numpy as np

from _verify_support import analysis, spec
from verify.penalties import (Tolerance, axis_spread, entry_bound, settled_level, shared_rows,
                              step_value, transfer_gain)


def _pi(source, target):
    certs = analysis().certificates
    pi = np.zeros((len(certs[target].state_names), len(certs[source].state_names)))
    for k, j in shared_rows(spec(), source, target):
        if j is not None:
            pi[k, j] = 1.0
    return pi


def test_transfer_gain_is_the_largest_ratio():
    certs = analysis().certificates
    rng = np.random.default_rng(1)
    for source, target in [("q4", "q0"), ("q1", "q3"), ("q3", "q1"), ("q1", "q4")]:
        c = transfer_gain(spec(), certs, source, target)
        pi = _pi(source, target)
        ratios = []
        for _ in range(4000):
            x = rng.normal(size=len(certs[source].state_names))
            ratios.append(certs[target].value(pi @ x) / certs[source].value(x))
        assert max(ratios) <= c * (1 + 1e-9)
        assert max(ratios) >= 0.95 * c                   # attained up to sampling


def test_common_p_zero_penalty_between_driving_modes():
    by_pair = {(p.source, p.target): p for p in analysis().penalties}
    for pair in [("q1", "q2"), ("q2", "q1"), ("q1", "q3"), ("q2", "q3")]:
        assert by_pair[pair].common_p and "zero penalty" in by_pair[pair].reason
    assert by_pair[("q3", "q1")].new_axes == ("theta",)
    assert by_pair[("q1", "q4")].reference_step
    assert math.isclose(by_pair[("q4", "q0")].gain, transfer_gain(spec(), analysis().certificates, "q4", "q0"))


def test_settled_level_fits_the_tolerance_box():
    certs = analysis().certificates
    tol = Tolerance()
    level = settled_level(certs, tol)
    rng = np.random.default_rng(2)
    for cert in certs.values():
        chol = np.linalg.cholesky(cert.lyapunov)
        for _ in range(500):
            z = rng.normal(size=len(cert.state_names))
            x = np.linalg.solve(chol.T, z / np.linalg.norm(z)) * math.sqrt(level)   # V(x) = level
            assert math.isclose(cert.value(x), level, rel_tol=1e-9)
            for k, name in enumerate(cert.state_names):
                assert abs(x[k]) <= tol.of(name) * (1 + 1e-9)
        e, de = axis_spread(cert, level, "x")
        assert e <= tol.position * (1 + 1e-9) and de <= tol.speed * (1 + 1e-9)


def test_entry_bound_is_sound_for_steps():
    certs = analysis().certificates
    rng = np.random.default_rng(4)
    source, target = "q1", "q4"
    c = transfer_gain(spec(), certs, source, target)
    pi = _pi(source, target)
    delta = np.array([0.4, -0.1, -0.5, 0.2])
    for _ in range(2000):
        x = rng.normal(size=6)
        b = certs[source].value(x)
        assert certs[target].value(pi @ x + delta) <= entry_bound(c, b, step_value(certs[target], [delta])) * (1 + 1e-12)


def test_step_value_takes_the_worst_vertex():
    cert = analysis().certificates["q4"]
    a, b = np.array([0.1, 0, 0, 0]), np.array([0, 0, -0.5, 0])
    assert step_value(cert, [a, b]) == max(cert.value(a), cert.value(b))
    assert step_value(cert, []) == 0.0


def test_yaw_drift_is_the_turn_of_the_decaying_yaw_rate_under_the_hold():
    """yaw_drift against the tick-by-tick turn of omega_dot = -k omega (k: the slowest heading-free mode)."""
    from hybrid.mode_reference import yaw_gain
    from verify.penalties import yaw_drift

    s = spec()
    dt = 1.0 / s.simulation["control_rate"]
    k = min(yaw_gain(m, s) for m in s.automaton.modes.values() if "theta" not in m.design.axes)
    omega, turn = 1.0, 0.0
    for _ in range(20000):                       # the exact hold segment: theta quadratic, omega linear
        turn += dt * omega - 0.5 * k * omega * dt * dt
        omega *= 1.0 - k * dt
    assert math.isclose(yaw_drift(s, dt), turn, rel_tol=1e-9)
    assert yaw_drift(s, 2.5 / k) == math.inf    # k dt >= 2: the decay does not converge


def test_yaw_drift_widens_the_held_heading_at_a_cross_driving_takeover():
    """sideways: q1 is left at 7.5 s and takes the heading up again at 21.72 s (after q4, q0, q3,
    q4, q0, which hold it); that entry bound grows with the yaw drift (0: the e_theta spread alone)."""
    import dataclasses

    from _verify_support import plan
    from verify.concrete import check_schedule
    from verify.schedule import predict_schedule

    a = analysis()
    schedule = predict_schedule(a.spec, plan("sideways"))
    entry = {}
    for drift in (0.0, a.yaw_drift, 10 * a.yaw_drift):
        out = check_schedule(dataclasses.replace(a, yaw_drift=drift), schedule, initial_heading=0.0)
        entry[drift] = [act.entry for act in out.activations if act.mode == "q1"][-1]
    assert a.yaw_drift > 0.0
    assert entry[0.0] < entry[a.yaw_drift] < entry[10 * a.yaw_drift]
