"""The supervisor at the edges of its model (docs/runtime.md, "Edge behaviour").

Each case sets up the configuration, runs one tick of the shipped spec's
supervisor and asserts what the page documents: which mode, whether the law
flags itself singular, and that every command is finite and within the limits.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_supervisor import driving_state, sample, settled_in

from hybrid.control.measurement import ReferenceSample, measure
from hybrid.inputs import InputError


def _tick(spec, robot, mode, state, ref):
    sup = settled_in(spec, robot, mode)
    return sup.step(1.0, measure(state, ref, robot), ref)


def _finite_and_limited(command, robot):
    for field in ("twist_rate", "steering_rates", "wheel_angles", "wheel_speeds", "error"):
        assert np.isfinite(np.asarray(getattr(command, field), float)).all(), field
    assert np.all(np.abs(command.steering_rates) <= robot.limits.steering_rate * (1 + 1e-12))


@pytest.mark.parametrize("beta", [math.pi / 2, -math.pi / 2, math.pi / 2 - 1e-9])
@pytest.mark.parametrize("mode", ["q1", "q2", "q3"])
def test_wheels_at_a_right_angle_drive_across(spec, robot, mode, beta):
    """All wheels at +-pi/2, moving sideways: Sigma of both pairs vanishes; the supervisor is in q3."""
    state = np.array([0.0, 0.0, 0.0, beta, beta, beta, beta, 0.0, 0.5, 0.0])
    command = _tick(spec, robot, mode, state, sample())
    assert command.mode == "q3" and not command.singular
    _finite_and_limited(command, robot)


def test_at_rest_the_tracking_law_is_singular_and_damped(spec, robot):
    """eta = 0 exactly: det delta = eta^2 det[Sigma, N1, N2] = 0; flagged singular, bounded command."""
    state = np.concatenate([[0.0, 0.0, 0.0], np.zeros(4), [0.0, 0.0, 0.0]])
    command = _tick(spec, robot, "q1", state, sample(pose=(0.0, 0.5, 0.0)))
    assert command.mode == "q1" and command.singular
    _finite_and_limited(command, robot)
    # the lateral demand is out of reach at rest (the wheels point along x): the damped inverse gives nothing
    assert np.allclose(command.twist_rate, 0.0, atol=1e-9)


@pytest.mark.parametrize("eta", [1e-300, 1e-200, 1e-150, 1e-12, 1e-6, 1e-3])
def test_as_eta_tends_to_zero_steering_is_clipped_to_the_limit(spec, robot, eta):
    """0 < eta << 1: the exact inverse's zeta grows like 1/eta; the wheels' commands stay at the rate limit."""
    state = np.concatenate([[0.0, 0.0, 0.0], np.zeros(4), [eta, 0.0, 0.0]])
    command = _tick(spec, robot, "q1", state, sample(pose=(0.0, 0.5, 0.0)))
    assert command.mode == "q1"
    _finite_and_limited(command, robot)
    if not command.singular:     # eta^2 underflows below about 1e-160: then the damped inverse as at rest
        # the lateral error 0.5 m asks for y_ddot = kp * 0.5, reached by steering at zeta ~ y_ddot / eta
        assert abs(command.twist_rate[1]) > 0.1
        assert np.isclose(abs(command.zeta[0]) * eta, abs(command.twist_rate[1]), rtol=1e-6)
        assert {s.actuator for s in command.saturation} == {"steering_rate"}


def test_icr_on_a_wheel_stops_that_wheel_and_leaves_its_pair(spec, robot):
    """ICR at wheel 1: wheel 1 does not roll; wheel 2's axle through it is at pi/2, so q1 leaves for q2."""
    w = 0.4
    x1, y1 = robot.xs[0], robot.ys[0]
    twist = (w * y1, -w * x1, w)
    beta, speeds = robot.wheel_states(*twist)
    assert speeds[0] == pytest.approx(0.0, abs=1e-12)
    assert abs(abs(beta[1]) - math.pi / 2) < 1e-9
    state = np.concatenate([[0.0, 0.0, 0.0], beta, twist])
    for mode in ("q1", "q2", "q3"):
        command = _tick(spec, robot, mode, state, sample())
        assert command.mode == "q2" and not command.singular
        _finite_and_limited(command, robot)
        assert abs(command.wheel_speeds[0]) < 0.01       # the wheel at the ICR barely rolls


@pytest.mark.parametrize(("offset", "turn"), [(math.pi, +1), (-math.pi, +1), (math.pi - 1e-6, +1),
                                              (-math.pi + 1e-6, -1)])
def test_a_heading_error_of_pi_turns_counter_clockwise(spec, robot, offset, turn):
    """theta_ref - theta = +-pi wraps to +pi (the interval is (-pi, pi]): the law turns counter-clockwise;
    just inside -pi it turns clockwise. Either way a finite command of the same size."""
    state = driving_state(robot, twist=(0.5, 0.0, 0.0))
    ref = sample(pose=(0.0, 0.0, offset))
    m = measure(state, ref, robot)
    assert m.variables["heading_error"] == pytest.approx(offset if offset != -math.pi else math.pi, abs=1e-12)
    command = _tick(spec, robot, "q1", state, ref)
    assert command.mode == "q1"
    _finite_and_limited(command, robot)
    assert np.sign(command.twist_rate[2]) == turn
    assert abs(command.twist_rate[2]) == pytest.approx(
        abs(_tick(spec, robot, "q1", state, sample(pose=(0.0, 0.0, math.pi))).twist_rate[2]), rel=1e-5)


@pytest.mark.parametrize("field", ["rest_pose", "start_pose", "start_direction"])
@pytest.mark.parametrize("bad", [float("nan"), float("inf"), 2e12])
def test_a_bad_rest_or_start_pose_is_refused(spec, robot, field, bad):
    """The poses the rest controllers read are checked as the other inputs (when a new one arrives)."""
    sup = settled_in(spec, robot, "q4")
    poses = {"rest_pose": np.zeros(3), "start_pose": np.zeros(3), "start_direction": np.array([1.0, 0.0])}
    poses[field] = poses[field].copy()
    poses[field][1] = bad
    ref = ReferenceSample(np.zeros(3), np.zeros(3), np.zeros(3), frozenset(), **poses)
    with pytest.raises(InputError, match=rf"^Supervisor\.step: reference\.{field}\[1\]: found "):
        sup.step(1.0, measure(driving_state(robot), ref, robot), ref)


@pytest.mark.parametrize("t", [float("nan"), float("inf"), 1e13])
def test_a_bad_time_is_refused(spec, robot, t):
    sup = settled_in(spec, robot, "q1")
    with pytest.raises(InputError, match=r"^Supervisor\.step: t: found "):
        sup.step(t, measure(driving_state(robot), sample(), robot), sample())


_EDGES = (0.0, -0.0, 1e-300, 1.0, -1e12, 1e12, 1.0000000000000002e12, -1.0000000000000002e12, 1e300, math.inf,
          -math.inf, math.nan)


def _refused(t, values, ref_values, variables) -> bool:
    """The independent rule: some component is not finite or beyond the bound."""
    return any(not math.isfinite(x) or abs(x) > 1e12 for x in (t, *values, *ref_values, *variables.values()))


@pytest.mark.parametrize("form", ["plausible", "_plausible_unpacked", "_plausible_any"])
@pytest.mark.parametrize("where", range(29))
def test_the_one_call_input_check_passes_exactly_the_plausible_inputs(where, form):
    """hybrid.inputs.plausible (the generated comparisons, a kernel in a compiled install, or the hypot of the
    inputs) is False for every refused component, whichever component and edge value, and True when none
    is (one edge among ordinary values; also for inputs of other lengths)."""
    from hybrid import inputs
    from hybrid.control.measurement import VARIABLES

    plausible = getattr(inputs, form)

    rng = np.random.default_rng(where)
    for edge in _EDGES:
        parts = [rng.uniform(-5.0, 5.0, 29).tolist() for _ in range(2)]
        for base in parts:
            base[where] = edge
            t, values, ref_values = base[0], base[1:11], tuple(base[11:20])
            variables = dict(zip(VARIABLES, base[20:29]))
            assert bool(plausible(t, values, ref_values, variables)) is not _refused(t, values, ref_values,
                                                                                    variables)
            # other lengths: the hypot of them all, False for any refused component
            short = values[:9]
            if _refused(t, short, ref_values, variables):
                assert not plausible(t, short, ref_values, variables)
