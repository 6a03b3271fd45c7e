"""The default spec's guards keep each tracking mode where its law is regular.

For the control pair (i, j), det[Sigma, N1, N2] = -((p_i - p_j).u(beta_i))((p_i - p_j).u(beta_j)):
q1's law (delta = R^T [Sigma, N1 eta, N2 eta]) is singular when EITHER wheel of its pair is
at +-pi/2. The guards must enter q1 only where both wheels are off +-pi/2 by the margin
e_beta, and leave it (to q2, or q3 when the heading allows cross driving, else the turn on the
spot q5) before either wheel comes within e_beta - h of +-pi/2 (h = the angle hysteresis 0.05 rad).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid.control.measurement import ReferenceSample, measure
from hybrid.control.tracking import tracking_law

PAIRS = {"q1": (1, 2), "q2": (3, 4)}
H = 0.05     # the spec's angle hysteresis on the tracking modes' transitions


def _valuations(spec, rng, count):
    """Random guard valuations over the variables' ranges (wheel angles as the guards see them)."""
    out = []
    for _ in range(count):
        v = {name: rng.uniform(var.low, var.high) for name, var in spec.variables.items()}
        for i in range(1, 5):
            v[f"beta{i}"] = rng.uniform(-0.5 * math.pi, 0.5 * math.pi)
        out.append(v)
    return out


def _det(robot, beta, pair):
    """det[Sigma, N1, N2] of the pair, from the robot's Sigma and N."""
    i, j = pair
    s = robot.sigma(beta[i - 1], beta[j - 1], pair=pair)
    n = robot.sigma_derivative(beta[i - 1], beta[j - 1], pair=pair)
    return float(np.linalg.det(np.column_stack([s, n])))


@pytest.mark.parametrize("mode", sorted(PAIRS))
def test_det_is_the_closed_form_of_the_pair(robot, mode):
    i, j = PAIRS[mode]
    d = np.array([robot.xs[i - 1] - robot.xs[j - 1], robot.ys[i - 1] - robot.ys[j - 1]])
    rng = np.random.default_rng(3)
    for beta in rng.uniform(-1.5, 1.5, (50, 4)):
        u = lambda b: np.array([math.cos(b), math.sin(b)])  # noqa: E731
        closed = -(d @ u(beta[i - 1])) * (d @ u(beta[j - 1]))
        assert _det(robot, beta, (i, j)) == pytest.approx(closed, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("mode", sorted(PAIRS))
def test_staying_in_a_tracking_mode_keeps_det_away_from_zero(spec, robot, mode):
    """Where no exit guard fires, both wheels of the pair are within B + h: |det| >= |p_i - p_j|^2
    sin(e_beta - h)^2, at any heading error (the turn on the spot q5 takes the headings q3 refuses)."""
    pair = PAIRS[mode]
    exits = [tr for tr in spec.automaton.outgoing(mode) if tr.event is None]
    assert {tr.target for tr in exits} == {"q3", "q5", "q1", "q2"} - {mode}
    i, j = pair
    scale = (robot.xs[i - 1] - robot.xs[j - 1]) ** 2 + (robot.ys[i - 1] - robot.ys[j - 1]) ** 2
    bound = scale * math.sin(spec.value("e_beta") - H) ** 2
    rng = np.random.default_rng(11)
    stays, smallest = 0, math.inf
    for v in _valuations(spec, rng, 6000):
        # concentrate half the samples near the singular angles of the pair
        if rng.random() < 0.5:
            k = (i, j)[int(rng.integers(2))]
            v[f"beta{k}"] = math.copysign(0.5 * math.pi - rng.uniform(0.0, 0.4), rng.uniform(-1, 1))
        if any(tr.guard(v) for tr in exits):
            continue
        stays += 1
        beta = [v[f"beta{k}"] for k in range(1, 5)]
        det = abs(_det(robot, beta, pair))
        smallest = min(smallest, det)
        assert det >= bound * (1 - 1e-9), (v, det, bound)
    assert stays > 1000 and smallest < 1.5 * bound   # the samples reach the boundary of the stay set


@pytest.mark.parametrize("mode", sorted(PAIRS))
def test_every_entry_into_a_tracking_mode_is_where_its_law_is_regular(spec, robot, mode):
    pair = PAIRS[mode]
    i, j = pair
    scale = (robot.xs[i - 1] - robot.xs[j - 1]) ** 2 + (robot.ys[i - 1] - robot.ys[j - 1]) ** 2
    bound = scale * math.sin(spec.value("e_beta")) ** 2
    entries = [tr for tr in spec.automaton.transitions if tr.target == mode]
    assert {tr.source for tr in entries} == {"q0", "q3", "q5", "q1", "q2"} - {mode}
    rng = np.random.default_rng(5)
    fired = 0
    for v in _valuations(spec, rng, 4000):
        for tr in entries:
            if tr.guard(v):
                fired += 1
                beta = [v[f"beta{k}"] for k in range(1, 5)]
                assert abs(_det(robot, beta, pair)) >= bound * (1 - 1e-9), (tr.where, v)
    assert fired > 100


def test_no_tracking_mode_keeps_a_wheel_of_its_pair_at_the_singular_angle(spec):
    """The reviewer's case: beta1 = pi/2 - eps, beta2 = 0.1 used to keep q1 for every eps."""
    exits = [tr for tr in spec.automaton.outgoing("q1") if tr.event is None]
    for eps in (0.1, 0.01, 0.001):
        for beta3 in (0.1, 1.4):
            v = {"beta1": 0.5 * math.pi - eps, "beta2": 0.1, "beta3": beta3, "beta4": 0.1, "eta12": 1.0,
                 "eta34": 1.0, "speed": 0.5, "heading_error": 0.0, "beta_spread": 1.0}
            fired = [tr.target for tr in exits if tr.guard(v)]
            assert fired and fired[0] == ("q2" if beta3 < 1.0 else "q3"), (eps, beta3, fired)


def test_the_tracking_law_stays_bounded_where_the_mode_stays(spec, robot):
    """|zeta| of q1's law at states the guards keep in q1 (driving, bounded error and
    reference) stays moderate; just outside (a wheel at pi/2 - 0.001) it would not."""
    gain = spec.automaton.modes["q1"].design.gain
    exits = [tr for tr in spec.automaton.outgoing("q1") if tr.event is None]
    rng = np.random.default_rng(7)

    def zeta(b1, b2, eta, err):
        beta = robot.complete_angles(b1, b2, (1, 2))
        twist = robot.sigma(b1, b2) * eta
        ref_pose = np.array(err[:3])
        ref_vel = twist + np.array(err[3:])
        out = tracking_law(robot, (1, 2), gain, np.zeros(3), beta, twist, ref_pose, ref_vel,
                           np.array([0.1, -0.1, 0.05]))
        state = np.concatenate([np.zeros(3), beta, twist])
        m = measure(state, ReferenceSample(ref_pose, ref_vel, np.zeros(3), frozenset(), None, None, None), robot)
        return out, m.variables

    worst, checked = 0.0, 0
    for _ in range(900):
        b1, b2 = rng.uniform(-1.55, 1.55, 2)
        eta = rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 1.5)
        out, v = zeta(b1, b2, eta, rng.uniform(-0.05, 0.05, 6))
        v = {**v, "heading_error": 0.0}
        if any(tr.guard(v) for tr in exits):
            continue
        checked += 1
        assert not out.singular and np.all(np.isfinite(out.zeta))
        worst = max(worst, float(np.max(np.abs(out.zeta))))
    assert checked > 300 and worst < 10.0, worst
    out, _ = zeta(0.5 * math.pi - 0.001, 0.1, 0.6, [0.02, 0.02, 0.01, 0.01, 0.01, 0.0])
    assert float(np.max(np.abs(out.zeta))) > 10.0 * worst
