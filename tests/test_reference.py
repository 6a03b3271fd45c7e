"""The smooth reference: derivatives, continuity, rests, schedule, headings, wheel guards."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from automata import load_spec
from hybrid.plan.format import load_trajectory
from hybrid.plan.path import fit_segment
from hybrid.plan.reference import Reference, smootherstep
from hybrid.robot.kinematics import wrap_angle
from hybrid.settings import settings_of

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "specs" / "trajectories").glob("*.yaml"))
SPEC = load_spec(ROOT / "specs" / "field_robot.yaml")


@pytest.fixture(scope="module")
def refs() -> dict[str, Reference]:
    return {path.stem: Reference.of(load_trajectory(path)) for path in EXAMPLES}


def _times(ref: Reference, n: int = 1500) -> np.ndarray:
    return np.linspace(-0.5, ref.duration + 0.5, n)


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_derivatives_match_central_differences(refs, name):
    ref, h = refs[name], 1e-5
    for t in _times(ref, 700):
        pose, vel, acc = ref.state(t)
        fd_vel = (ref.pose(t + h) - ref.pose(t - h)) / (2 * h)
        fd_acc = (ref.velocity(t + h) - ref.velocity(t - h)) / (2 * h)
        assert np.allclose(vel, fd_vel, atol=1e-6), t
        assert np.allclose(acc, fd_acc, atol=1e-5), t


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_continuous_at_every_join(refs, name):
    """Pose, velocity and acceleration agree on both sides of every knot, phase boundary, rest."""
    ref, eps = refs[name], 1e-9
    joins = set(ref.arrivals) | {t for t, _ in ref.events} | {ref.duration}
    # cubic via points (path: cubic) are C1 in position: the acceleration and, with a tangent heading, the
    # heading rate step at interior waypoints; the pose and the planar velocity stay continuous
    cubic = all(c[4:] == (0.0, 0.0) for c in ref.plan.paths[0].x)
    for t in sorted(joins):
        before, after = ref.state(t - eps), ref.state(t + eps)
        if cubic:
            before, after = (before[0], before[1][:2]), (after[0], after[1][:2])
        for a, b in zip(before, after):
            assert np.allclose(a, b, atol=1e-6), (t, a, b)


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_reaches_each_waypoint_at_its_scheduled_time(refs, name):
    ref = refs[name]
    for point, t in zip(ref.plan.waypoints, ref.arrivals):
        assert ref.pose(t)[:2] == pytest.approx([point.x, point.y], abs=1e-9)
        if point.heading is not None:
            assert wrap_angle(ref.pose(t)[2] - point.heading) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_at_rest_at_stops_and_outside_the_plan(refs, name):
    ref = refs[name]
    plan = ref.plan
    for k, t in enumerate(ref.arrivals):
        if plan.waypoints[k].stop is None:
            assert np.linalg.norm(ref.velocity(t)[:2]) > 0.05
            continue
        for s in (t, t + 0.5 * plan.rest(k).lo):
            assert np.allclose(ref.velocity(s), 0.0, atol=1e-12)
            assert np.allclose(ref.acceleration(s), 0.0, atol=1e-12)
    for t in (-3.0, ref.duration, ref.duration + 7.0):
        assert np.allclose(ref.velocity(t), 0.0) and np.allclose(ref.acceleration(t), 0.0)
    end = plan.waypoints[-1]
    assert ref.pose(ref.duration + 7.0)[:2] == pytest.approx([end.x, end.y], abs=1e-12)


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_moves_forward_along_the_path(refs, name):
    """The time law is monotone: the distance driven (∫|v| dt) equals the path's arc length."""
    from scipy.integrate import quad

    ref = refs[name]
    plan = ref.plan
    for first, last in plan.segments:
        t0, t1 = ref.arrivals[first] + plan.rest(first).lo, ref.arrivals[last]
        breaks = [t for t in ref.arrivals if t0 < t < t1]
        driven, _ = quad(lambda t: np.linalg.norm(ref.velocity(t)[:2]), t0, t1, points=breaks or None,
                         limit=400, epsabs=1e-10)
        assert driven == pytest.approx(sum(leg.length for leg in plan.legs[first:last]), rel=1e-6)


def test_straight_speed_profile(refs):
    ref = refs["straight"]
    (t_start, _), (t_cruise, _), (t_stop, _) = ref.events
    assert (t_start, t_cruise) == (0.0, 2.0)
    speeds = [ref.velocity(t)[0] for t in np.linspace(t_cruise, t_stop, 50)]
    assert speeds == pytest.approx([0.8] * 50, abs=1e-9)
    # startup: speed = 0.8 * smootherstep(t / 2), strictly increasing
    for t in np.linspace(0.0, 2.0, 21):
        assert ref.velocity(t)[0] == pytest.approx(0.8 * smootherstep(t / 2.0)[1], abs=1e-9)
    assert ref.pose(t_cruise)[0] == pytest.approx(0.8 * 1.0)          # half the phase at full speed
    assert ref.duration == pytest.approx(10 / 0.8 + 2.0 + 1.0)


def test_phase_at_events_between_next_stop(refs):
    ref = refs["stop_start"]
    assert ref.phase_at(-1.0).state == "stop" and ref.phase_at(0.0).state == "startup"
    assert ref.phase_at(3.0).state == "constant_speed"
    assert ref.phase_at(9.0).state == "stop" and ref.phase_at(10.0).state == "startup"
    assert ref.phase_at(100.0).state == "stop"
    assert ref.events_between(-math.inf, 0.0) == ("start",)
    assert ref.events_between(0.0, 2.0) == ("cruise",)
    assert ref.events_between(7.99, 10.0) == ("stop", "start")
    assert ref.next_stop(1.0)[:2] == pytest.approx([4.0, 0.0])
    assert ref.next_stop(10.5)[:2] == pytest.approx([8.0, 0.0])
    assert ref.next_stop(50.0)[:2] == pytest.approx([8.0, 0.0])


def test_tangent_heading_follows_the_velocity(refs):
    ref = refs["s_curve"]
    for t in np.linspace(0.5, ref.arrivals[-1] - 0.5, 300):
        vel = ref.velocity(t)
        assert wrap_angle(ref.pose(t)[2] - math.atan2(vel[1], vel[0])) == pytest.approx(0.0, abs=1e-9)


def test_heading_is_unwrapped_and_continuous(refs):
    ref = refs["field_survey"]
    headings = np.array([ref.pose(t)[2] for t in _times(ref, 4000)])
    assert np.max(np.abs(np.diff(headings))) < 0.05
    assert headings[-1] == pytest.approx(math.pi, abs=1e-6)       # lane 2 driven back


def test_given_heading_held_while_moving_sideways(refs):
    ref = refs["sideways"]
    start, end = ref.arrivals[1] + ref.plan.rest(1).lo, ref.arrivals[2]
    for t in np.linspace(start, end, 50):
        pose, vel, _ = ref.state(t)
        assert pose[2] == pytest.approx(0.0, abs=1e-12) and vel[2] == pytest.approx(0.0, abs=1e-12)
        assert vel[0] == pytest.approx(0.0, abs=1e-12)


def test_mixed_heading_blends_given_into_tangent():
    plan = load_trajectory("hybridctl_trajectory: 1\nspeed: 0.5\nwaypoints:\n"
                           "  - {x: 0, y: 0, heading: 0.8}\n  - {x: 3, y: 0}\n  - {x: 6, y: 0, heading: -0.4}\n")
    ref = Reference.of(plan)
    assert ref.pose(0.0)[2] == pytest.approx(0.8) and ref.pose(ref.duration)[2] == pytest.approx(-0.4)
    assert ref.pose(ref.arrivals[1])[2] == pytest.approx(0.0, abs=1e-9)   # tangent of the x axis


def test_heading_continuous_across_a_corner_stop():
    plan = load_trajectory("hybridctl_trajectory: 1\nspeed: 0.5\nwaypoints:\n"
                           "  - {x: 0, y: 0}\n  - {x: 3, y: 0, stop: 1}\n  - {x: 3, y: 3}\n")
    ref = Reference.of(plan)
    t = ref.arrivals[1]
    assert ref.pose(t + 0.5)[2] == pytest.approx(0.0, abs=1e-12)         # rest keeps the arrival heading
    assert ref.pose(ref.duration)[2] == pytest.approx(math.pi / 2, abs=1e-9)


def test_path_is_parametrized_by_arc_length():
    segment = fit_segment(np.array([[0, 0], [3, 0], [5, 2], [5, 5]], float), [None] * 4)
    assert segment.min_stretch > 0.9
    fd = [(np.hypot(*np.subtract(segment.evaluate(u + 1e-6)[:2], segment.evaluate(u - 1e-6)[:2])) / 2e-6)
          for u in np.linspace(0.1, segment.length - 0.1, 50)]
    assert np.mean(fd) == pytest.approx(1.0, abs=0.02)
    h = 1e-5
    for u in np.linspace(0.2, segment.length - 0.2, 40):
        a, b, c = (np.array(segment.evaluate(v)) for v in (u - h, u, u + h))
        assert np.allclose((c[:3] - a[:3]) / (2 * h), b[3:6], atol=1e-6)
        assert np.allclose((c[3:6] - a[3:6]) / (2 * h), b[6:9], atol=1e-5)


@pytest.mark.parametrize("clamped", [False, True])
def test_quintic_spline_matches_scipy(clamped):
    """The own C⁴ quintic spline solve against scipy's B-spline interpolation."""
    from scipy.interpolate import make_interp_spline

    from hybrid.plan.path import _pieces, quintic

    knots = np.array([0.0, 0.7, 2.1, 2.5, 4.0, 6.2])
    values = np.array([0.3, -1.0, 0.4, 2.0, 1.1, -0.5])
    ends = (0.8, -0.3) if clamped else None
    bc = (([(1, 0.8), (2, 0.0)], [(1, -0.3), (2, 0.0)]) if clamped
          else ([(2, 0.0), (3, 0.0)], [(2, 0.0), (3, 0.0)]))
    spline = make_interp_spline(knots, values, k=5, bc_type=bc)
    pieces = _pieces(knots, values, ends)
    for u in np.linspace(0.0, 6.2, 97):
        j = min(np.searchsorted(knots, u, "right") - 1, len(pieces) - 1)
        ours = quintic(pieces[j], u - knots[j])
        theirs = [float(spline(u, nu=d)) for d in range(4)]
        assert ours == pytest.approx(theirs, abs=1e-9)


def test_reference_needs_a_timed_plan(refs):
    plan = load_trajectory(ROOT / "specs" / "trajectories" / "field_survey_intervals.yaml")
    with pytest.raises(ValueError, match="timed plan"):
        Reference(plan)
    assert Reference.of(plan, lambda iv: iv.hi).duration > Reference.of(plan).duration


def _guard_windows(ref: Reference, dt: float = 0.02) -> dict[str, float]:
    """Seconds during which the reference's wheel angles make q1 / q2 invalid (and q3 valid)."""
    robot, bound = settings_of(SPEC).robot, SPEC.value("B")
    out = {"q1_invalid": 0.0, "q2_invalid": 0.0, "cross": 0.0}
    angles = None
    for t in np.arange(0.0, ref.duration, dt):
        pose, vel, _ = ref.state(t)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        vx, vy = c * vel[0] + s * vel[1], -s * vel[0] + c * vel[1]      # body twist = R(θ) ξ̇
        if math.hypot(vx, vy) + abs(vel[2]) < 1e-3:
            continue
        angles, _ = robot.wheel_states(vx, vy, vel[2], current_angles=angles)
        # independent check of the wheel angle: atan2 of the wheel velocity, modulo π
        x1, y1 = robot.xs[0], robot.ys[0]
        direct = math.atan2(vy + vel[2] * x1, vx - vel[2] * y1)
        assert wrap_angle(2 * (direct - angles[0])) == pytest.approx(0.0, abs=1e-9)
        big = np.abs(angles) >= bound
        q1_bad, q2_bad = big[0] and big[1], big[2] and big[3]
        out["q1_invalid"] += dt * (q1_bad and not q2_bad)
        out["q2_invalid"] += dt * (q2_bad and not q1_bad)
        out["cross"] += dt * (q1_bad and q2_bad)
    return out


def test_s_curve_forces_q1_to_q2_and_back(refs):
    windows = _guard_windows(refs["s_curve"])
    assert windows["q1_invalid"] > 0.5 and windows["q2_invalid"] > 0.5
    assert windows["cross"] == 0.0


def test_default_forces_q1_to_q2(refs):
    windows = _guard_windows(refs["default"])
    assert windows["q1_invalid"] > 0.5 and windows["q2_invalid"] == 0.0


def test_sideways_is_cross_driving(refs):
    windows = _guard_windows(refs["sideways"])
    assert windows["cross"] > 2.0 and windows["q1_invalid"] == windows["q2_invalid"] == 0.0


@pytest.mark.parametrize("name", ["straight", "field_survey", "stop_start"])
def test_tracking_examples_stay_in_q1(refs, name):
    assert _guard_windows(refs[name]) == {"q1_invalid": 0.0, "q2_invalid": 0.0, "cross": 0.0}


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_realistic_speeds(refs, name):
    ref = refs[name]
    speeds = [np.linalg.norm(ref.velocity(t)[:2]) for t in _times(ref)]
    assert 0.3 <= max(speeds) <= 1.0


def _random_plan_text(data) -> str:
    from hypothesis import strategies as st

    n = data.draw(st.integers(2, 6))
    points = [(0.0, 0.0)]
    for _ in range(n - 1):
        step = data.draw(st.floats(1.0, 4.0))
        turn = data.draw(st.floats(-1.2, 1.2))
        angle = (math.atan2(points[-1][1] - points[-2][1], points[-1][0] - points[-2][0])
                 if len(points) > 1 else 0.0) + turn
        points.append((points[-1][0] + step * math.cos(angle), points[-1][1] + step * math.sin(angle)))
    lines = ["hybridctl_trajectory: 1", "phases: {startup: 1.0, stop: 1.0}", "waypoints:"]
    for k, (x, y) in enumerate(points):
        keys = [f"x: {x!r}", f"y: {y!r}"]
        if data.draw(st.booleans()):
            keys.append(f"heading: {data.draw(st.floats(-3.0, 3.0))!r}")
        if k > 0:
            keys.append(f"speed: {data.draw(st.floats(0.3, 1.0))!r}")
            if data.draw(st.booleans()):
                keys.append(f"stop: {data.draw(st.floats(0.0, 2.0))!r}")
        lines.append("  - {" + ", ".join(keys) + "}")
    return "\n".join(lines) + "\n"


def test_random_plans_are_smooth_and_on_schedule():
    import hypothesis
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    from hybrid.errors import TrajectoryError

    @settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(st.data())
    def check(data):
        try:
            ref = Reference.of(load_trajectory(_random_plan_text(data)))
        except TrajectoryError as error:          # a cusp or a segment too short: refused, located
            assert "waypoints" in error.where
            hypothesis.assume(False)
        for point, t in zip(ref.plan.waypoints, ref.arrivals):
            assert ref.pose(t)[:2] == pytest.approx([point.x, point.y], abs=1e-8)
            if point.stop is not None:
                assert np.allclose(ref.velocity(t), 0.0, atol=1e-12)
        h = 1e-5
        for t in np.linspace(0.0, ref.duration, 60):
            _, vel, acc = ref.state(t)
            assert np.allclose(vel, (ref.pose(t + h) - ref.pose(t - h)) / (2 * h), atol=1e-5)
            assert np.allclose(acc, (ref.velocity(t + h) - ref.velocity(t - h)) / (2 * h), atol=1e-4)

    check()


def test_horner_forms_are_the_polynomial_and_its_derivatives():
    from numpy.polynomial import Polynomial

    from hybrid.plan.path import horner, quintic, slopes, value_slopes

    rng = np.random.default_rng(7)
    for _ in range(20):
        c = rng.normal(size=6)
        p = Polynomial(c)
        h = horner(c)
        for s in rng.uniform(-2.0, 2.0, 5):
            exact = [p(s), p.deriv(1)(s), p.deriv(2)(s), p.deriv(3)(s)]
            assert value_slopes(h, s) == pytest.approx(exact[:3], rel=1e-12, abs=1e-12)
            assert slopes(h, s) == pytest.approx(exact[1:], rel=1e-12, abs=1e-12)
            assert quintic(c, s) == (value_slopes(h, s)[0], *slopes(h, s))


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_a_tick_reads_pose_and_velocity_at_t_and_the_acceleration_at_the_mid_hold(refs, name):
    ref = refs[name]
    for t in _times(ref, 200):
        pose, vel, acc = ref.state(t)
        later = ref.state(t + 0.01)[2]
        assert ref.values(t, t + 0.01) == (*pose.tolist(), *vel.tolist(), *later.tolist())
        assert ref.values(t) == (*pose.tolist(), *vel.tolist(), *acc.tolist())
        assert ref.motion(t) == ref.values(t)[:6] and ref.acceleration_values(t) == ref.values(t)[6:]
    for segment in ref._segments:          # the path's two halves are the whole evaluation
        for u in np.linspace(-0.1, segment.path.length + 0.1, 30):
            full = segment.path.evaluate(u)
            assert segment.path.motion(u) == full[:6] and segment.path.bending(u)[3:] == full[6:]
            assert segment.path.bending(u)[:3] == full[3:6]


# --- the tick's evaluation, bit for bit --------------------------------------------------------------------
# Reference.values / SegmentPath.motion, bending inline the Horner forms and the piece lookup (the tick path).
# Two oracles: the step-by-step composition of the public pieces (bisect, _Segment.warp, value_slopes, slopes),
# which must agree to the bit, and numpy's polyval of the stored coefficients with the documented time law
# (a different order of operations: to 1e-9).


def _bits(values) -> list[str]:
    return [float(v).hex() for v in values]          # tells -0.0 from 0.0


def _stepwise_path(path, u: float) -> tuple[float, ...]:
    """``x, y, θ, x', y', θ', x'', y'', θ''`` of ``path`` at ``u`` from value_slopes and slopes, piece by bisect."""
    from bisect import bisect_right

    from hybrid.plan.path import horner, slopes, value_slopes

    knots = path.knots
    u = min(max(u, 0.0), knots[-1])
    j = min(bisect_right(knots, u) - 1, len(path.x) - 1)
    s = u - knots[j]
    (x, dx, ddx), (y, dy, ddy), (d, dd, _) = (value_slopes(horner(c[j]), s) for c in (path.x, path.y, path.offset))
    (_, _, dddx), (_, _, dddy), (_, ddd, _) = (slopes(horner(c[j]), s) for c in (path.x, path.y, path.offset))
    if not path.tangent:
        return x, y, d, dx, dy, dd, ddx, ddy, ddd
    near = path.unwrap[j][min(int(s / (knots[j + 1] - knots[j]) * 15 + 0.5), 15)]
    raw = math.atan2(dy, dx)
    phi = raw + 2.0 * math.pi * round((near - raw) / (2.0 * math.pi))
    den, num = dx * dx + dy * dy, dx * ddy - dy * ddx
    ddphi = ((dx * dddy - dy * dddx) * den - num * 2.0 * (dx * ddx + dy * ddy)) / (den * den)
    return x, y, phi + d + path.shift, dx, dy, (dx * ddy - dy * ddx) / (dx * dx + dy * dy) + dd, ddx, ddy, ddphi + ddd


def _stepwise(ref: Reference, t: float) -> tuple[float, ...]:
    """The reference's 9 floats at ``t``, step by step from the public pieces."""
    from bisect import bisect_right

    from hybrid.plan.path import horner, value_slopes

    i = bisect_right([s.t0 for s in ref._segments], t) - 1
    if i < 0 or t - ref._segments[i].t0 >= ref._segments[i].duration:
        seg = ref._segments[max(i, 0)]
        return (*_stepwise_path(seg.path, 0.0 if i < 0 else seg.path.length)[:3], *[0.0] * 6)
    seg = ref._segments[i]
    tau, dtau, ddtau = seg.warp(t - seg.t0)
    k = min(bisect_right(seg.taus, tau) - 1, len(seg.cruise) - 1)
    width = seg.taus[k + 1] - seg.taus[k]
    big_u, d1, d2 = value_slopes(horner(seg.cruise[k]), (tau - seg.taus[k]) / width)
    d1 /= width
    d2 /= width * width
    du, ddu = d1 * dtau, d2 * dtau * dtau + d1 * ddtau
    x, y, th, dx, dy, dth, ddx, ddy, ddth = _stepwise_path(seg.path, big_u)
    du2 = du * du
    return (x, y, th, dx * du, dy * du, dth * du, ddx * du2 + dx * ddu, ddy * du2 + dy * ddu, ddth * du2 + dth * ddu)


def _polyval_path(path, u: float) -> np.ndarray:
    """The 9 floats of :func:`_stepwise_path` from numpy's polyval and polyder; θ up to a multiple of 2π."""
    u = float(np.clip(u, 0.0, path.length))
    j = int(np.clip(np.searchsorted(path.knots, u, side="right") - 1, 0, len(path.x) - 1))
    s = u - path.knots[j]
    (x, x1, x2, x3), (y, y1, y2, y3), (d, d1, d2, _) = (
        [np.polyval(np.polyder(np.asarray(c[j])[::-1], n), s) for n in range(4)] for c in (path.x, path.y, path.offset))
    if not path.tangent:
        return np.array([x, y, d, x1, y1, d1, x2, y2, d2])
    speed2 = x1 * x1 + y1 * y1
    rate = (x1 * y2 - y1 * x2) / speed2
    bend = (x1 * y3 - y1 * x3) / speed2 - 2.0 * rate * (x1 * x2 + y1 * y2) / speed2
    return np.array([x, y, np.arctan2(y1, x1) + d + path.shift, x1, y1, rate + d1, x2, y2, bend + d2])


def _polyval(ref: Reference, t: float) -> np.ndarray:
    """The reference's 9 floats at ``t`` from the stored coefficients and the documented time law (numpy)."""
    starts = [s.t0 for s in ref._segments]
    i = int(np.searchsorted(starts, t, side="right")) - 1
    seg = ref._segments[max(i, 0)]
    s = t - seg.t0
    if i < 0 or s >= seg.duration:
        pose = _polyval_path(seg.path, 0.0 if i < 0 else seg.path.length)[:3]
        return np.concatenate([pose, np.zeros(6)])
    rise = np.array([6.0, -15.0, 10.0, 0.0, 0.0, 0.0])               # the smootherstep rate S(x)
    integral = np.polyint(rise)
    ts, td, total = seg.startup, seg.stop, seg.duration
    if s < ts:
        x = s / ts
        tau, dtau, ddtau = ts * np.polyval(integral, x), np.polyval(rise, x), np.polyval(np.polyder(rise), x) / ts
    elif s > total - td:
        x = (total - s) / td
        tau = total - 0.5 * ts - 0.5 * td - td * np.polyval(integral, x)
        dtau, ddtau = np.polyval(rise, x), -np.polyval(np.polyder(rise), x) / td
    else:
        tau, dtau, ddtau = s - 0.5 * ts, 1.0, 0.0
    k = int(np.clip(np.searchsorted(seg.taus, tau, side="right") - 1, 0, len(seg.cruise) - 1))
    width = seg.taus[k + 1] - seg.taus[k]
    sigma = (tau - seg.taus[k]) / width
    c = np.asarray(seg.cruise[k])[::-1]
    big_u = np.polyval(c, sigma)
    u1, u2 = np.polyval(np.polyder(c), sigma) / width, np.polyval(np.polyder(c, 2), sigma) / width ** 2
    du, ddu = u1 * dtau, u2 * dtau ** 2 + u1 * ddtau
    p = _polyval_path(seg.path, big_u)
    return np.concatenate([p[:3], p[3:6] * du, p[6:9] * du ** 2 + p[3:6] * ddu])


def _probe_times(ref: Reference) -> list[float]:
    """Random times and every boundary of the time law (starts, startup and stop phase ends, arrivals, ends),
    each with its neighbouring floats; before the start and after the end."""
    rng = np.random.default_rng(5)
    marks = [-1.0, -1e-300, -0.0, 0.0, ref.duration, ref.duration + 5.0, *ref.arrivals]
    for seg in ref._segments:
        marks += [seg.t0, seg.t0 + seg.startup, seg.t0 + seg.duration - seg.stop, seg.t0 + seg.duration]
    times = [float(t) for t in rng.uniform(-1.0, ref.duration + 1.0, 300)]
    for t in marks:
        times += [math.nextafter(t, -math.inf), t, math.nextafter(t, math.inf)]
    return times


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_the_tick_evaluation_is_the_stepwise_one_to_the_bit(refs, name):
    ref = refs[name]
    times = _probe_times(ref)
    for t, at in zip(times, times[1:] + times[:1]):          # ``at`` elsewhere, later or earlier
        expected = _stepwise(ref, t)
        assert _bits(ref.values(t)) == _bits(expected), t
        assert _bits(ref.motion(t)) == _bits(expected[:6]) and _bits(ref.acceleration_values(t)) == _bits(expected[6:])
        assert _bits(ref.values(t, at)) == _bits(expected[:6] + _stepwise(ref, at)[6:]), (t, at)
    rng = np.random.default_rng(6)
    for seg in ref._segments:
        path, knots = seg.path, seg.path.knots
        us = [-1.0, -0.0, path.length + 1.0, *rng.uniform(0.0, path.length, 100)]
        us += [v for k in knots for v in (math.nextafter(k, -math.inf), k, math.nextafter(k, math.inf))]
        for u in map(float, us):
            expected = _stepwise_path(path, u)
            assert _bits(path.motion(u)) == _bits(expected[:6]), u
            assert _bits(path.bending(u)) == _bits(expected[3:]), u
            assert _bits(path.evaluate(u)) == _bits(expected), u


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_the_tick_evaluation_matches_numpy_polyval_and_the_time_law(refs, name):
    ref = refs[name]
    for t in _probe_times(ref):
        found, expected = np.array(ref.values(t)), _polyval(ref, t)
        assert wrap_angle(found[2] - expected[2]) == pytest.approx(0.0, abs=1e-9), t
        found[2] = expected[2]
        assert np.allclose(found, expected, rtol=1e-9, atol=1e-9), (t, found - expected)
