"""The controller kinds of hybrid.control.kinds against closed forms, and what the verifier says of them."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from automata import load_spec
from hybrid.control.baselines import baseline_spec
from hybrid.control.guidance import goal_point, l1_acceleration, pursuit_curvature
from hybrid.control.kinds import KINDS, certified
from hybrid.control.master_slave import gain_bound, master_icr, master_velocity, slave_velocities
from hybrid.control.measurement import ReferenceSample, measure
from hybrid.control.spot_turn import spot_angles
from hybrid.sim.simulator import simulate
from hybrid.supervisor import Supervisor

ROOT = Path(__file__).resolve().parent.parent
SPEC_PATH = ROOT / "specs" / "field_robot.yaml"
TEXT = SPEC_PATH.read_text(encoding="utf-8")
TRACKING_Q1 = ("    controller: feedback_linearization\n"
               "    settings: {pair: [1, 2]}\n"
               "    design: {model: double_integrator, axes: [x, y, theta], method: place, "
               "poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}")
PURSUIT_Q1 = TEXT.replace(TRACKING_Q1, "    controller: pure_pursuit\n    settings: {lookahead: 0.5}", 1)
assert PURSUIT_Q1 != TEXT


@pytest.fixture(scope="module")
def spec():
    return load_spec(SPEC_PATH)


def test_pure_pursuit_curvature_is_the_arc_through_the_goal():
    """kappa = 2 sin(alpha) / L_d, and the circle of radius 1/kappa tangent to the heading passes the goal."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        p, heading = rng.normal(size=2), rng.uniform(-math.pi, math.pi)
        alpha, distance = rng.uniform(-3.0, 3.0), rng.uniform(0.2, 2.0)
        goal = p + distance * np.array([math.cos(heading + alpha), math.sin(heading + alpha)])
        kappa, found_alpha, found_l = pursuit_curvature(p, heading, goal)
        assert kappa == pytest.approx(2.0 * math.sin(alpha) / distance, rel=1e-9, abs=1e-12)
        assert found_alpha == pytest.approx(alpha) and found_l == pytest.approx(distance)
        if abs(kappa) > 1e-6:
            normal = np.array([-math.sin(heading), math.cos(heading)])
            centre = p + normal / kappa
            assert np.linalg.norm(goal - centre) == pytest.approx(abs(1.0 / kappa), rel=1e-9)


def test_goal_point_lies_on_the_line_at_the_lookahead():
    g = goal_point((0.0, 0.3), (1.0, 0.0), (1.0, 0.0), 0.5)
    assert math.hypot(g[0], g[1] - 0.3) == pytest.approx(0.5) and g[1] == 0.0 and g[0] > 0.0
    assert goal_point((0.0, 2.0), (1.0, 0.0), (1.0, 0.0), 0.5) == (0.0, 0.0)     # circle misses: foot point


def _controller(spec, kind):
    sup = Supervisor(baseline_spec(spec, kind))
    return sup, sup.controller(kind)


def test_l1_lateral_acceleration_is_two_v_squared_sin_eta_over_l1(spec):
    """The controller's realized acceleration across the velocity equals 2 V^2 sin(eta) / L1 (eta from geometry)."""
    sup, ctl = _controller(spec, "l1")
    speed, theta = 0.8, 0.3
    twist = (speed * math.cos(-theta), speed * math.sin(-theta), 0.0)      # moving along field x
    state = [0.0, 0.25, theta, 0.0, 0.0, 0.0, 0.0, *twist]
    ref = ReferenceSample((0.0, 0.0, theta), (speed, 0.0, 0.0), (0.0, 0.0, 0.0))
    out = ctl.command(0.0, measure(state, ref, sup.robot), ref, None)
    l1 = ctl.lookahead(speed)
    assert l1 == pytest.approx(max(ctl.min_lookahead, ctl.damping * ctl.period * speed / math.pi))
    dx = math.sqrt(l1 * l1 - 0.25 ** 2)
    eta = math.atan2(-0.25, dx)                     # the goal seen from the velocity direction (+x)
    # the body twist rate back in the field frame, minus the frame rotation term (omega = 0 here)
    ax, ay, _ = out.twist_rate
    field_ay = math.sin(theta) * ax + math.cos(theta) * ay
    assert field_ay == pytest.approx(l1_acceleration(speed, eta, l1), rel=1e-9)
    assert l1_acceleration(speed, eta, l1) == pytest.approx(2 * speed ** 2 * math.sin(eta) / l1)


def test_master_slave_no_wheel_slips():
    """Every wheel's velocity from the master and omega is perpendicular to the line from the ICR."""
    xs, ys = (0.5, -0.5, 0.5, -0.5), (0.4, 0.4, -0.4, -0.4)
    rng = np.random.default_rng(7)
    for master in range(4):
        p = (xs[master], ys[master])
        for _ in range(20):
            twist = tuple(rng.normal(size=3))
            m = master_velocity(twist, p)
            c = master_icr(m, twist[2], p)
            for (ux, uy), x, y in zip(slave_velocities(m, twist[2], p, xs, ys), xs, ys):
                # rigid-body velocity of the wheel centre, computed directly from the twist
                assert (ux, uy) == pytest.approx((twist[0] - twist[2] * y, twist[1] + twist[2] * x))
                assert ux * (x - c[0]) + uy * (y - c[1]) == pytest.approx(0.0, abs=1e-9)
    assert master_icr((1.0, 0.0), 0.0, (0.5, 0.4)) is None                  # pure translation: no ICR needed


def test_master_slave_gain_bound_keeps_the_master_within_its_speed():
    """Seed 001's P loop x_dot = k_p e from a step error: the master wheel's largest speed is at t = 0."""
    p, limit = (0.5, 0.4), 1.5
    e = np.array([0.6, -0.3, 0.8])
    k = gain_bound(limit, p, math.hypot(e[0], e[1]), e[2])
    xdot = k * e                                                          # field rate at t = 0, theta = 0
    m = master_velocity((xdot[0], xdot[1], xdot[2]), p)
    assert math.hypot(*m) <= limit * (1 + 1e-12)
    assert gain_bound(limit, p, 0.0, 0.0) == math.inf


@pytest.mark.parametrize("kind", ["swerve", "icr_master_slave", "pure_pursuit", "l1"])
def test_a_straight_line_is_tracked(spec, kind):
    """Started on the straight reference, every baseline stays on it (no lateral error, small along-track lag)."""
    result = simulate(baseline_spec(spec, kind), ROOT / "specs" / "trajectories" / "straight.yaml")
    s = result.summary()
    assert s["completed"] and s["switches"] == 0
    assert float(np.max(np.abs(result.trace["e_y"]))) < 1e-9
    assert s["max_tracking_error_m"] < 0.005


def test_spot_turn_closes_the_no_exit_gap(spec):
    """q1 with both pairs invalid and the heading off by more than a: q5 fires; without it nothing does."""
    sup = Supervisor(spec)
    beta = [1.45, 1.45, 1.45, 1.45]
    state = [0.0, 0.0, 0.0, *beta, 0.0, 0.3, 0.0]
    ref = ReferenceSample((0.0, 0.0, 0.3), (0.0, 0.3, 0.0), (0.0, 0.0, 0.0))
    sup._mode = "q1"
    sup._started, sup._entered, sup._wheel_command = True, -1.0, list(beta)
    assert sup.step(0.0, measure(state, ref, sup.robot), ref).mode == "q5"
    old = load_spec(TEXT.replace("  - {source: q1, target: q5", "  # "))
    sup = Supervisor(old)
    sup._mode = "q1"
    sup._started, sup._entered, sup._wheel_command = True, -1.0, list(beta)
    assert sup.step(0.0, measure(state, ref, sup.robot), ref).mode == "q1"


def test_spot_turn_angles_and_heading_law(spec):
    """Spot-turn wheels are perpendicular to their position vectors; the heading error decays as expm(Acl t)."""
    from scipy.linalg import expm

    sup = Supervisor(spec)
    robot = sup.robot
    for b, x, y in zip(spot_angles(robot.xs, robot.ys), robot.xs, robot.ys):
        assert math.cos(b) * x + math.sin(b) * y == pytest.approx(0.0, abs=1e-12)
    ctl, design = sup.controller("q5"), spec.automaton.modes["q5"].design
    x0 = np.array([0.4, 0.0])
    theta, w, dt = 0.0, 0.0, 1e-3
    ref = ReferenceSample((0.0, 0.0, 0.4), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    beta = spot_angles(robot.xs, robot.ys)
    for _ in range(1000):                       # the law inside a fine explicit integration
        m = measure([0.0, 0.0, theta, *beta, 0.0, 0.0, w], ref, robot)
        aw = ctl.command(0.0, m, ref, None).twist_rate[2]
        theta, w = theta + dt * w + 0.5 * dt * dt * aw, w + dt * aw
    expected = expm(design.closed_loop * 1.0) @ x0
    assert [0.4 - theta, -w] == pytest.approx(expected.tolist(), abs=2e-3)


def test_registry_and_certificates(spec):
    assert {"swerve", "icr_master_slave", "spot_turn", "pure_pursuit", "l1"} <= set(KINDS)
    pursuit = load_spec(PURSUIT_Q1)
    assert not certified(pursuit.automaton.modes["q1"]) and certified(spec.automaton.modes["q5"])
    from verify.cache import spec_certificates

    assert "q1" not in spec_certificates(pursuit) and "q5" in spec_certificates(spec)


def test_a_certified_kind_without_design_is_located():
    from automata.errors import SpecError

    text = TEXT.replace(TRACKING_Q1, "    controller: swerve", 1)
    with pytest.raises(SpecError, match="found no linear design") as err:
        Supervisor(load_spec(text))
    assert "modes.q1" in str(err.value)
    with pytest.raises(SpecError, match="unknown controller kind 'warp'"):
        Supervisor(load_spec(TEXT.replace("controller: spot_turn", "controller: warp")))


def test_verifier_answers_unknown_for_a_plan_through_a_mode_without_certificate():
    from verify import check_trajectory

    pursuit = load_spec(PURSUIT_Q1)
    result = check_trajectory(pursuit, ROOT / "specs" / "trajectories" / "straight.yaml")
    assert result.verdict == "UNKNOWN"
    assert any("q1" in n and "no certificate" in n for n in result.notes)
    symbolic = check_trajectory(pursuit, ROOT / "specs" / "trajectories" / "stop_start_intervals.yaml")
    assert symbolic.verdict == "UNKNOWN"
