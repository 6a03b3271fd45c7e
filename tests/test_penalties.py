"""Penalties: transfer gains, the settled level, the common-P argument."""

from __future__ import annotations

import math

import numpy as np

from _verify_support import analysis, spec
from verify.penalties import Tolerance, settled_level, shared_rows, transfer_gain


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
