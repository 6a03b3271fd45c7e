"""Penalties: transfer gains, the settled level, the common-P argument."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _verify_support import analysis, plan, spec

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
    assert not by_pair[("q1", "q4")].reference_step and by_pair[("q1", "q4")].common_p     # q4 follows the plan
    assert by_pair[("q0", "q3")].reference_step and by_pair[("q4", "q0")].reference_step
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


@pytest.mark.parametrize("name", ["early_stop", "stop_start", "default"])
def test_a_switch_without_a_reference_step_keeps_the_shared_error(name):
    """Measured on the run: where the report says no step, the target's error at the switch tick is
    the source's on their shared coordinates; the start line's switch into q3 does step."""
    from verify.run import nominal_run

    steps = {(p.source, p.target): p.reference_step for p in analysis().penalties}
    modes = spec().automaton.modes
    run = nominal_run(spec(), plan(name))
    jumps = {}
    for switch in run.switches:
        after, src = run.errors[run.tick(switch.time)], modes[switch.source].design.state_names
        jump = max(abs(after[k] - switch.error_before[src.index(state)])
                   for k, state in enumerate(modes[switch.target].design.state_names) if state in src)
        jumps[(switch.source, switch.target)] = max(jump, jumps.get((switch.source, switch.target), 0.0))
    assert all(jump <= 1e-12 for pair, jump in jumps.items() if not steps[pair]), jumps
    assert (name == "stop_start") or jumps[("q0", "q3")] > 0.5                # 1 m off the line
