"""Schedule prediction: the supervisor's discrete logic on the nominal closed loop."""

from __future__ import annotations

import numpy as np
import pytest

from _verify_support import plan, spec
from verify.schedule import _expm, predict_schedule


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


@pytest.mark.parametrize("name", ["default", "sideways", "field_survey"])
def test_strided_prediction_matches_the_exact_one(name):
    exact = predict_schedule(spec(), plan(name))
    for stride in (5, 10):
        fast = predict_schedule(spec(), plan(name), stride=stride)
        assert [(w.time, w.source, w.target) for w in fast.switches] == \
            [(w.time, w.source, w.target) for w in exact.switches]


def test_matrix_exponential_against_scipy():
    from scipy.linalg import expm

    rng = np.random.default_rng(0)
    for scale in (0.01, 1.0, 20.0):
        m = rng.normal(size=(6, 6)) * scale
        np.testing.assert_allclose(_expm(m), expm(m), rtol=1e-10, atol=1e-12)
