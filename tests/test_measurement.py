"""The supervisor's inputs: guard valuation from a plant state, reference samples and their events."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from automata import load_spec
from hybrid.control.measurement import ReferenceSample, ReferenceSampler, beta_spread, measure, wrap_half_pi, wrap_pi
from hybrid.plan.format import load_trajectory
from hybrid.plan.reference import Reference
from hybrid.settings import settings_of

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs" / "field_robot.yaml"
angles = st.floats(min_value=-20.0, max_value=20.0, allow_nan=False)


@pytest.fixture(scope="module")
def robot():
    return settings_of(load_spec(SPEC)).robot


@given(angles)
def test_wraps_keep_the_angle_modulo_their_period(a):
    w = wrap_pi(a)
    assert -math.pi < w <= math.pi and math.isclose(math.cos(w), math.cos(a), abs_tol=1e-9)
    assert math.isclose(math.sin(w), math.sin(a), abs_tol=1e-9)
    h = wrap_half_pi(a)
    assert -0.5 * math.pi < h <= 0.5 * math.pi + 1e-12
    assert math.isclose(abs(math.sin(h - a)), 0.0, abs_tol=1e-9)          # equal modulo pi


@given(st.lists(angles, min_size=4, max_size=4))
def test_beta_spread_is_the_largest_pairwise_difference_modulo_pi(beta):
    def brute(a, b):
        return min(abs(a - b - k * math.pi) for k in range(-20, 21))

    expected = max(brute(a, b) for a, b in itertools.combinations(beta, 2))
    assert beta_spread(beta) == pytest.approx(expected, abs=1e-9)
    assert 0.0 <= beta_spread(beta) <= 0.5 * math.pi + 1e-12


def test_valuation_of_a_driving_state(robot):
    twist = np.array([0.4, 0.1, 0.3])
    beta, _ = robot.wheel_states(*twist)
    beta = beta + np.array([math.pi, 0.0, -math.pi, 0.0])         # other representatives of the planes
    state = np.concatenate([[1.0, 2.0, 0.5], beta, twist])
    ref = ReferenceSample.at_rest((0.0, 0.0, 0.5 + 2 * math.pi + 0.1))
    m = measure(state, ref, robot)
    v = m.variables
    for i in range(4):
        assert v[f"beta{i + 1}"] == pytest.approx(wrap_half_pi(beta[i]))
    # eta of each pair: the twist is Sigma * eta exactly
    for name, pair in (("eta12", (1, 2)), ("eta34", (3, 4))):
        i, j = pair[0] - 1, pair[1] - 1
        sigma = robot.sigma(beta[i], beta[j], pair=pair)
        np.testing.assert_allclose(sigma * v[name], twist, atol=1e-9)
        assert v[name] == pytest.approx(robot.eta(beta, twist, pair))
    assert v["speed"] == pytest.approx(math.hypot(0.4, 0.1))
    assert v["heading_error"] == pytest.approx(0.1)
    assert v["beta_spread"] == pytest.approx(beta_spread(beta))
    np.testing.assert_allclose(m.velocity[:2], [0.4 * math.cos(0.5) - 0.1 * math.sin(0.5),
                                                0.4 * math.sin(0.5) + 0.1 * math.cos(0.5)])


def test_eta_is_zero_where_sigma_vanishes(robot):
    state = np.concatenate([[0.0, 0.0, 0.0], np.full(4, 0.5 * math.pi), [0.0, 0.3, 0.0]])
    v = measure(state, ReferenceSample.at_rest(np.zeros(3)), robot).variables
    assert v["eta12"] == 0.0 and v["eta34"] == 0.0 and v["beta_spread"] == 0.0


def test_measurements_of_robots_of_other_geometries_alternate(robot):
    """Each robot's measurement uses its own wheel positions (one generated function per geometry), also
    when two robots' states are measured in turn: eta of each pair against robot.eta, and the rest."""
    import dataclasses

    wide = dataclasses.replace(robot, xs=tuple(1.5 * x for x in robot.xs), ys=tuple(1.2 * y for y in robot.ys))
    twist = np.array([0.4, 0.1, 0.3])
    ref = ReferenceSample.at_rest((0.0, 0.0, 0.2))
    for _ in range(2):
        for r in (robot, wide, robot):
            beta, _ = r.wheel_states(*twist)
            v = measure(np.concatenate([[1.0, 2.0, 0.5], beta, twist]), ref, r).variables
            for name, pair in (("eta12", (1, 2)), ("eta34", (3, 4))):
                assert v[name] == pytest.approx(r.eta(beta, twist, pair), rel=1e-12)
                i, j = pair[0] - 1, pair[1] - 1
                np.testing.assert_allclose(r.sigma(beta[i], beta[j], pair=pair) * v[name], twist, atol=1e-12)
            assert v["heading_error"] == pytest.approx(-0.3) and v["beta_spread"] == beta_spread(beta)


def test_sampler_events_windows_and_start_poses():
    plan = load_trajectory(ROOT / "specs" / "trajectories" / "stop_start.yaml")
    ref = Reference.of(plan)
    sampler = ReferenceSampler(ref)
    starts = [t for t, e in ref.events if e == "start"]
    assert len(starts) >= 2
    first = sampler.sample(0.0, None)
    assert "start" in first.events
    np.testing.assert_allclose(first.start_pose, ref.pose(starts[0]))
    # each event is raised in exactly one tick of a 50 Hz run
    dt, seen, t_prev = 0.02, [], None
    for k in range(int(ref.duration / dt) + 2):
        s = sampler.sample(k * dt, t_prev)
        seen.extend(s.events)
        t_prev = k * dt
    assert seen == [e for _, e in ref.events]
    # during the first stop the next start (and rest pose) is the second one
    stop_time = next(t for t, e in ref.events if e == "stop")
    mid = sampler.sample(stop_time + 0.1, stop_time + 0.08)
    np.testing.assert_allclose(mid.start_pose, ref.pose(starts[1]))
    np.testing.assert_allclose(mid.rest_pose, ref.pose(starts[1]))
    d = mid.start_direction
    assert d is not None and math.isclose(float(np.hypot(*d)), 1.0)
    # after the last start, no start is planned; the rest pose is the end of the plan
    end = sampler.sample(ref.duration, ref.duration - dt)
    assert end.start_pose is None and end.start_direction is None
    np.testing.assert_allclose(end.rest_pose, ref.pose(ref.duration))


@pytest.mark.parametrize("name", ["s_curve", "via_points"])
def test_the_held_feed_forward_is_the_mean_acceleration_over_the_hold(name):
    """With a period T, a sample's acceleration is the mean over [t, t + T] of the reference's pointwise
    acceleration (Gauss-Legendre quadrature of ``acceleration``, 8 nodes, an independent evaluation):
    to 1e-4 in every hold where that acceleration is continuous, to one side of a step where it steps.
    On s_curve the velocity is continuous, and the mean is also the velocity difference over the hold;
    on via_points the tangent heading's yaw rate jumps where the cubic's curvature steps, and the
    velocity difference over the hold would turn that jump into an acceleration of jump / T (which
    saturated the steering for a tick at every via point), which the feed-forward does not contain."""
    ref = Reference.of(load_trajectory(ROOT / "specs" / "trajectories" / f"{name}.yaml"))
    dt = 0.02
    sampler = ReferenceSampler(ref, period=dt)
    nodes, weights = np.polynomial.legendre.leggauss(8)
    smooth = stepped = worst_difference = 0.0
    for t in np.arange(0.0, ref.duration - dt, dt):
        held = np.asarray(sampler.sample(t, None).acceleration)
        inside = [np.asarray(ref.acceleration(t + dt * (1 + x) / 2)) for x in nodes]
        mean = sum(w * a for a, w in zip(inside, weights)) / 2
        error = float(np.max(np.abs(held - mean)))
        step = float(np.max(np.abs(np.diff(inside, axis=0))))
        if step < 1e-3:
            smooth = max(smooth, error)
        else:
            stepped = max(stepped, error / (2.0 * step))
        difference = (np.asarray(ref.velocity(t + dt)) - np.asarray(ref.velocity(t))) / dt
        worst_difference = max(worst_difference, float(np.max(np.abs(difference - mean))))
    assert smooth <= 1e-4 and stepped <= 1.0
    if name == "s_curve":
        assert worst_difference <= 1e-3
    else:
        assert worst_difference > 5.0
