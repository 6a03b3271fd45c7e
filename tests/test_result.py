"""The run summary: ``completed`` asks for the goal within ``simulation.goal_tolerance`` and every
supervisor event taken; ``untaken_events`` lists the planner events the supervisor never acted on."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from automata import load_spec
from automata.errors import SpecError
from hybrid.plan.format import load_trajectory
from hybrid.settings import settings_of
from hybrid.sim.result import GOAL_TOLERANCE
from hybrid.sim.simulator import simulate

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"

#: The reviewer's plan: a rest of 0 s and a 0.3 s startup put ``cruise`` before the wheels are
#: parallel, which used to drop the pending ``start`` of the second segment.
LOST_START = Path(__file__).resolve().parent / "data" / "soundness" / "lost_start.yaml"

#: Start heading pi/2 with the path along x: q0 tracks the whole posture, so it turns the robot onto the
#: path's heading as it starts (the wheels turn meanwhile: the kinematic plant reports their slip).
SIDEWAYS_START = """
hybridctl_trajectory: 1
name: sideways-start
start: {x: 0.0, y: 0.0, heading: 1.5707963267948966}
speed: 0.5
waypoints:
  - {x: 0.0, y: 0.0}
  - {x: 6.0, y: 0.0, stop: 1.0}
"""


@pytest.fixture(scope="module")
def lost_start(spec):
    return simulate(spec, load_trajectory(LOST_START))


def test_a_start_raised_before_cruise_is_still_taken(lost_start):
    s = lost_start.summary()
    starts = [e["time"] for e in s["planner_events"] if e["event"] == "start"]
    taken = [e["time"] for e in s["events"] if e["event"] == "start"]
    assert len(starts) == 2 and len(taken) == 2
    assert all(a <= b < a + 3.0 for a, b in zip(starts, taken))
    assert s["untaken_events"] == [] and s["completed"] and s["at_rest"]
    assert s["final_position_error_m"] <= GOAL_TOLERANCE["position"]


def test_an_untaken_start_is_listed_and_the_run_not_completed(lost_start):
    second = [k for k, sw in enumerate(lost_start.switches) if sw.event == "start"][1]
    dropped = dataclasses.replace(lost_start, switches=lost_start.switches[:second])
    s = dropped.summary()
    start = [e for e in s["planner_events"] if e["event"] == "start"][1]
    assert {"time": start["time"], "event": "start"} in s["untaken_events"]
    assert s["at_rest"] and not s["completed"]
    assert "untaken events  start at" in dropped.text() and "NOT completed" in dropped.text()


def test_completed_needs_the_goal_within_the_tolerance(lost_start):
    pose = np.asarray(lost_start.final_pose, dtype=float)
    s = lost_start.summary()
    for offset, key in (((0.06, 0.0, 0.0), "position"), ((0.0, 0.0, 0.04), "heading")):
        off = dataclasses.replace(lost_start, final_pose=pose + np.array(offset)).summary()
        assert off["at_rest"] and not off["completed"], key
        loose = dataclasses.replace(lost_start, final_pose=pose + np.array(offset),
                                    goal_tolerance={**GOAL_TOLERANCE, key: 0.2})
        assert loose.summary()["completed"], key
    assert s["goal_tolerance"] == GOAL_TOLERANCE


def test_a_sideways_start_is_turned_onto_the_path_by_the_start_mode(spec):
    """The start mode turns the robot a quarter turn onto the path. The kinematic plant moves with its
    wheels, so while the wheels turn at the steering-rate limit from parallel into the turn (0.24 s) the
    body cannot follow the twist (slip) and lags its reference: with the shipped 3 rad/s the error peaks
    near 2.6 cm; with a servo that is never limited the wheels follow and the error stays near 1 mm."""
    result = simulate(spec, load_trajectory(SIDEWAYS_START), duration=15.0)
    s = result.summary()
    assert s["modes_visited"][:3] == ["q4", "q0", "q1"] and s["completed"]
    assert s["final_heading_error_rad"] < 1e-3 and s["tracking_error_bound_m"] < 0.03
    assert s["max_slip_m_s"] > 0.01            # the limited wheels were turned while the robot rotated
    text = SPEC.read_text(encoding="utf-8")
    assert text.count("steering_rate: 3.0 ") == 1
    free = simulate(load_spec(text.replace("steering_rate: 3.0 ", "steering_rate: 100.0 ")),
                    load_trajectory(SIDEWAYS_START), duration=15.0).summary()
    assert free["completed"] and free["max_steering_rate_rad_s"] < 100.0      # the limit never acted
    assert free["max_slip_m_s"] < 1e-6 and free["tracking_error_bound_m"] < 0.002
    assert free["tracking_error_bound_m"] < s["tracking_error_bound_m"] / 10


def test_goal_tolerance_of_the_default_spec(spec):
    assert spec.simulation["goal_tolerance"] == GOAL_TOLERANCE == settings_of(spec).simulation.goal_tolerance


def _spec_with(tolerance: str):
    text = SPEC.read_text(encoding="utf-8")
    old = "goal_tolerance: {position: 0.05, heading: 0.035}"
    assert old in text
    return load_spec(text.replace(old, f"goal_tolerance: {tolerance}"))


def test_goal_tolerance_defaults_and_overrides():
    assert settings_of(_spec_with("null")).simulation.goal_tolerance == GOAL_TOLERANCE
    assert settings_of(_spec_with("{position: 0.1}")).simulation.goal_tolerance == {**GOAL_TOLERANCE, "position": 0.1}


@pytest.mark.parametrize("tolerance, message", [
    ("[0.05, 0.035]", "goal_tolerance: found \\[0.05, 0.035\\], expected a mapping"),
    ("{distance: 0.05}", "unknown goal_tolerance key 'distance'"),
    ("{position: 0}", "goal_tolerance.position: found 0, expected a positive number"),
    ("{heading: small}", "goal_tolerance.heading: found 'small', expected a positive number"),
    ("{heading: true}", "goal_tolerance.heading: found True, expected a positive number"),
])
def test_bad_goal_tolerance_is_refused_before_the_run(tolerance, message):
    spec = _spec_with(tolerance)
    with pytest.raises(SpecError, match=message) as info:
        simulate(spec, load_trajectory(SIDEWAYS_START))
    assert "simulation.goal_tolerance" in str(info.value)
