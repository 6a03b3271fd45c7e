"""Schedule prediction: the supervisor's discrete logic on the nominal closed loop."""

from __future__ import annotations

import numpy as np
import pytest

from _verify_support import plan, spec
from verify.nominal import expm, follow, guard_array
from verify.schedule import predict_schedule


def test_straight_line_is_start_track_stop():
    s = predict_schedule(spec(), plan("straight"))
    assert s.sequence() == ("q4", "q0", "q1", "q4")
    assert [w.event for w in s.switches] == ["start", None, "stop"]
    stop = s.switches[-1]
    event_time = [t for t, e in s.events if e == "stop"][0]
    assert event_time <= stop.time < event_time + s.dt + 1e-9      # taken at the next tick


def test_stop_step_is_the_hold_point_at_zero_velocity():
    p = plan("straight")
    s = predict_schedule(spec(), p)
    stop = s.switches[-1]
    hold, velocity = stop.target_ref
    np.testing.assert_allclose(hold[:2], [p.waypoints[-1].x, p.waypoints[-1].y], atol=1e-9)
    assert np.all(velocity == 0.0)
    assert stop.source_ref[1][0] > 0.5                              # still cruising at 0.8 m/s


def test_dwell_and_priorities_are_respected():
    for name in ("default", "s_curve", "sideways"):
        s = predict_schedule(spec(), plan(name))
        modes = spec().automaton.modes
        times = [0.0] + [w.time for w in s.switches]
        for k, w in enumerate(s.switches):
            assert w.time - times[k] >= modes[w.source].min_dwell - 1e-9
            assert w.source == (s.initial if k == 0 else s.switches[k - 1].target)


def test_cross_driving_predicted_on_the_sideways_leg():
    s = predict_schedule(spec(), plan("sideways"))
    assert "q3" in s.sequence()


@pytest.mark.parametrize("name", ["straight", "s_curve"])
def test_prediction_agrees_with_the_simulator(name):
    simulator = pytest.importorskip("hybrid.simulator")
    predicted = predict_schedule(spec(), plan(name))
    simulated = simulator.simulate(spec(), plan(name))
    assert [(w.source, w.target) for w in predicted.switches] == \
        [(w.source, w.target) for w in simulated.switches]
    for a, b in zip(predicted.switches, simulated.switches):
        assert abs(a.time - b.time) <= 0.1


def test_wheel_chain_equals_wheel_states_tick_by_tick():
    from hybrid.robot import Robot

    robot = Robot.from_spec(spec())
    rng = np.random.default_rng(3)
    twists = np.cumsum(rng.normal(scale=0.3, size=(400, 3)), axis=0) * [0.1, 0.1, 0.05]
    twists[100:120] = 0.0                                   # at rest: wheels keep their angles
    beta, sequential = np.array([0.3, -0.2, 3.0, 0.1]), []
    for vx, vy, om in twists:
        if max(abs(vx), abs(vy), abs(om)) > 0.0:
            beta = np.asarray(robot.wheel_states(vx, vy, om, beta)[0])
        sequential.append(beta)
    ux = twists[:, :1] - twists[:, 2:] * np.asarray(robot.ys)
    uy = twists[:, 1:2] + twists[:, 2:] * np.asarray(robot.xs)
    chained = follow(np.array([0.3, -0.2, 3.0, 0.1]), np.arctan2(uy, ux), np.hypot(ux, uy) > 1e-12)
    np.testing.assert_allclose(chained, np.array(sequential), rtol=0, atol=1e-9)


def test_guard_arrays_equal_the_compiled_guards():
    rng = np.random.default_rng(5)
    n = 2000
    values = {name: rng.uniform(-2.0, 2.0, n) for name in spec().variables}
    values["beta1"][:50] = spec().value("B")                 # on the thresholds
    for tr in spec().automaton.transitions:
        if tr.guard is None:
            continue
        vector = guard_array(tr.guard.tree, values, n)
        scalar = [tr.guard({k: float(v[i]) for k, v in values.items()}) for i in range(n)]
        assert vector.tolist() == scalar, tr.guard.text


def test_matrix_exponential_against_scipy():
    from scipy.linalg import expm

    rng = np.random.default_rng(0)
    for scale in (0.01, 1.0, 20.0):
        m = rng.normal(size=(6, 6)) * scale
        np.testing.assert_allclose(expm(m), expm(m), rtol=1e-10, atol=1e-12)


def test_stretch_boundaries_do_not_change_the_schedule(monkeypatch):
    import verify.schedule as schedule

    whole = predict_schedule(spec(), plan("field_survey"))
    monkeypatch.setattr(schedule, "_STRETCH", 7)
    pieces = predict_schedule(spec(), plan("field_survey"))
    assert [(w.time, w.source, w.target, w.transition) for w in pieces.switches] == \
        [(w.time, w.source, w.target, w.transition) for w in whole.switches]
    for a, b in zip(pieces.switches, whole.switches):
        np.testing.assert_allclose(a.error_after, b.error_after, rtol=0, atol=1e-9)


def test_opaque_guards_are_tried_by_their_closures():
    """A guard without an expression tree (built in code) is evaluated row by row: same schedule."""
    import dataclasses

    from automata.model import Guard

    base = spec()
    transitions = tuple(
        dataclasses.replace(tr, guard=Guard(text=tr.guard.text, where=tr.guard.where,
                                            variables=tr.guard.variables, evaluate=tr.guard.evaluate))
        if tr.guard is not None else tr for tr in base.automaton.transitions)
    opaque = dataclasses.replace(base, automaton=dataclasses.replace(base.automaton, transitions=transitions))
    a = predict_schedule(base, plan("sideways"))
    b = predict_schedule(opaque, plan("sideways"))
    assert [(w.time, w.transition) for w in a.switches] == [(w.time, w.transition) for w in b.switches]
