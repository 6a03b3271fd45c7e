"""Trajectory files: loading, the schema, phases and events, interval plans, every error."""

from __future__ import annotations

import json
import math
import random
from pathlib import Path

import numpy as np
import pytest
import yaml

from automata import load_spec
from automata.errors import HybridctlError
from hybrid.errors import TrajectoryError
from hybrid.plan.format import load_trajectory
from hybrid.plan.reference import Reference
from hybrid.plan.trajectory import Interval, TrajectoryPlan, span

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "specs" / "trajectories").glob("*.yaml"))
SPEC = ROOT / "specs" / "field_robot.yaml"


@pytest.fixture(scope="module")
def plans() -> dict[str, TrajectoryPlan]:
    return {path.stem: load_trajectory(path) for path in EXAMPLES}


def test_examples_present(plans):
    assert {"default", "straight", "s_curve", "sideways", "field_survey",
            "field_survey_intervals", "stop_start"} <= set(plans)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_examples_valid_under_schema(path):
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads((ROOT / "specs" / "trajectory.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    errors = list(jsonschema.Draft202012Validator(schema).iter_errors(yaml.safe_load(path.read_text())))
    assert errors == []


def test_schema_rejects_what_the_loader_rejects():
    jsonschema = pytest.importorskip("jsonschema")
    validator = jsonschema.Draft202012Validator(json.loads((ROOT / "specs" / "trajectory.schema.json").read_text()))
    good = {"hybridctl_trajectory": 1, "waypoints": [{"x": 0, "y": 0}, {"x": 1, "y": 0, "speed": 0.5}]}
    assert validator.is_valid(good)
    for bad in ({"waypoints": good["waypoints"]},
                {**good, "waypoints": good["waypoints"][:1]},
                {**good, "waypoints": [{"x": 0, "y": 0}, {"x": 1, "y": 0, "heading": "tanget"}]},
                {**good, "waypoints": [{"x": 0, "y": 0}, {"x": 1, "y": 0, "speed": -1}]},
                {**good, "waypoints": [{"x": 0, "y": 0}, {"x": 1, "y": 0, "speed": 1, "time": 2}]},
                {**good, "speeed": 1}):
        assert not validator.is_valid(bad)


def test_default_is_the_seed_scenario(plans):
    plan = plans["default"]
    assert plan.start_pose == (0.0, -1.0, 0.0)
    first = plan.waypoints[0]
    assert first.y == 0.0 and abs(plan.start_pose[1] - first.y) == 1.0
    assert plan.waypoints[-1].stop is not None


def test_start_defaults_to_first_waypoint_with_reference_heading(plans):
    plan = plans["s_curve"]
    ref = Reference.of(plan)
    assert plan.start_pose[:2] == (plan.waypoints[0].x, plan.waypoints[0].y)
    assert plan.start_pose[2] == pytest.approx(ref.pose(0.0)[2], abs=1e-12)


def _planner_edges():
    spec = load_spec(SPEC)
    return spec.planner, {(t.source, t.target): t.event for t in spec.planner.transitions}


@pytest.mark.parametrize("name", ["default", "field_survey", "field_survey_intervals", "stop_start",
                                  "sideways"])
def test_phases_are_a_word_of_the_planner_automaton(plans, name):
    planner, edges = _planner_edges()
    phases = plans[name].phases()
    assert phases[0].state == planner.initial == "stop"
    for a, b in zip(phases, phases[1:]):
        assert (a.state, b.state) in edges
    segments = plans[name].segments
    assert len(phases) == 1 + 3 * len(segments)
    for number, (first, last) in enumerate(segments):
        startup, cruise, stop = phases[1 + 3 * number: 4 + 3 * number]
        assert (startup.waypoint, cruise.waypoint, stop.waypoint) == (first, last, last)
        assert stop.rest == plans[name].rest(last)


def test_events_are_cumulative_phase_durations(plans):
    planner, edges = _planner_edges()
    plan = plans["field_survey"]
    phases = plan.phases()
    times = np.cumsum([p.duration.lo for p in phases])
    events = plan.events()
    assert [e for _, e in events] == [edges[(a.state, b.state)] for a, b in zip(phases, phases[1:])]
    assert np.allclose([t for t, _ in events], times[:-1])


def test_stop_start_has_zero_rest_between_stop_and_start(plans):
    plan = plans["stop_start"]
    phases = plan.phases()
    middle = [p for p in phases if p.state == "stop" and p.waypoint == 1][0]
    assert middle.rest == Interval(0.0, 0.0) and middle.duration == plan.stop
    events = plan.events()
    stop_end = [t for t, e in events if e == "stop"][0] + plan.stop.lo
    assert any(e == "start" and t == pytest.approx(stop_end) for t, e in events)


def test_leg_duration_rule():
    plan = load_trajectory("hybridctl_trajectory: 1\nphases: {startup: 2, stop: 3}\nwaypoints:\n"
                           "  - {x: 0, y: 0}\n  - {x: 4, y: 0, speed: 0.5}\n  - {x: 8, y: 0, time: 9}\n"
                           "  - {x: 12, y: 0, speed: 0.8}\n")
    assert [leg.length for leg in plan.legs] == pytest.approx([4.0, 4.0, 4.0], abs=1e-9)
    assert plan.leg_duration(0).lo == pytest.approx(4 / 0.5 + 1.0)
    assert plan.leg_duration(1).lo == pytest.approx(9.0)
    assert plan.leg_duration(2).lo == pytest.approx(4 / 0.8 + 1.5)
    assert plan.cruise_duration(0).lo == pytest.approx(8 + 1 + 9 + 5 + 1.5 - 2 - 3)


def test_leg_lengths_are_arc_lengths(plans):
    plan = plans["s_curve"]
    ref = Reference.of(plan)
    for leg in plan.legs[2:6]:
        t = np.linspace(ref.arrivals[leg.index], ref.arrivals[leg.index + 1], 4001)
        xy = np.array([ref.pose(s)[:2] for s in t])
        polyline = float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))
        assert leg.length == pytest.approx(polyline, rel=1e-5)


def test_a_long_plan_fits_where_the_spline_underflows():
    """7000 zigzag waypoints: the fit's far coefficients underflow to subnormals, which is no failure
    (it was a located "cannot fit" error); the path still passes through every waypoint."""
    ys = (0.0, 0.3, 0.0, -0.3)
    points = [(2.0 * k, ys[k % 4]) for k in range(7000)]
    plan = load_trajectory("hybridctl_trajectory: 1\nspeed: 0.5\nwaypoints:\n"
                           + "".join(f"  - {{x: {x:.1f}, y: {y}}}\n" for x, y in points))
    ref = Reference.of(plan)
    for k in (0, 1, 2500, 3499, 6998, 6999):
        assert ref.pose(ref.arrivals[k])[:2] == pytest.approx(points[k], abs=1e-6)
    assert all(math.isfinite(leg.length) and leg.length > 2.0 for leg in plan.legs)


def test_interval_plan(plans):
    plan = plans["field_survey_intervals"]
    assert not plan.is_timed and plans["field_survey"].is_timed
    low, high = plan.with_durations(lambda iv: iv.lo), plan.with_durations(lambda iv: iv.hi)
    assert low.is_timed and high.is_timed
    assert Reference.of(low).duration < Reference.of(high).duration
    chosen = plan.with_durations({"phases.startup": 2.5, "waypoints[2].stop": 5.0,
                                  "waypoints[2].speed": 0.6})
    assert chosen.startup == Interval.point(2.5) and chosen.waypoints[2].stop == Interval.point(5.0)
    assert chosen.legs[1].speed == Interval.point(0.6)
    assert chosen.waypoints[1].stop == Interval.point(3.5)       # not mapped: lo
    with pytest.raises(ValueError, match="outside"):
        plan.with_durations({"phases.startup": 9.0})
    with pytest.raises(ValueError, match="unknown duration keys"):
        plan.with_durations({"phases.startp": 2.0})
    with pytest.raises(ValueError, match="interval durations"):
        plan.events()


def test_retiming_outside_the_intervals(plans):
    plan = plans["field_survey_intervals"]
    retimed = plan.with_durations({"waypoints[2].stop": 9.0, "phases.startup": 1.0}, within=False)
    assert retimed.is_timed and retimed.waypoints[2].stop == Interval.point(9.0)
    assert retimed.startup == Interval.point(1.0)
    assert Reference.of(retimed).duration > 0
    with pytest.raises(ValueError, match="not a valid rest time"):
        plan.with_durations({"waypoints[2].stop": -1.0}, within=False)
    with pytest.raises(ValueError, match="not a valid positive duration or speed"):
        plan.with_durations({"phases.stop": 0.0}, within=False)
    with pytest.raises(ValueError, match="too short for startup"):
        plan.with_durations({"phases.startup": 20.0}, within=False)


def test_interval_phases_contain_every_timed_choice(plans):
    plan = plans["field_survey_intervals"]
    word = plan.phases()
    rng = random.Random(4)
    for _ in range(20):
        values = {k: rng.uniform(iv.lo, iv.hi) for k, iv in plan.durations().items()}
        timed = plan.with_durations(values).phases()
        for symbolic, concrete in zip(word, timed):
            assert concrete.state == symbolic.state
            assert symbolic.duration.lo - 1e-9 <= concrete.duration.lo <= symbolic.duration.hi + 1e-9
    # the bound is attained (span is exact): fastest legs, longest startup and stop
    lo = plan.with_durations({k: (iv.hi if "speed" in k or "phases" in k else iv.lo)
                              for k, iv in plan.durations().items()}).phases()
    assert lo[2].duration.lo == pytest.approx(word[2].duration.lo)


def test_interval_refuses_reversed_or_non_finite_bounds():
    for lo, hi in ((2.0, 1.0), (0.0, math.inf), (math.nan, 1.0)):
        with pytest.raises(ValueError, match="finite lo <= hi"):
            Interval(lo, hi)


def test_span_is_exact():
    a, b = Interval(1.0, 2.0), Interval(-1.0, 3.0)
    assert span([(2.0, a), (-1.0, b)], 0.5) == Interval(2 - 3 + 0.5, 4 + 1 + 0.5)
    assert str(Interval(2.0, 2.0)) == "2" and str(Interval(1.5, 2.0)) == "[1.5, 2]"
    assert 1.5 in Interval(1.0, 2.0) and Interval.point(3).is_point


def test_heading_tangent_and_given():
    plan = load_trajectory("hybridctl_trajectory: 1\nspeed: 0.5\nwaypoints:\n"
                           "  - {x: 0, y: 0, heading: 0.5}\n  - {x: 3, y: 1}\n  - {x: 6, y: 0, heading: tangent}\n")
    assert plan.waypoints[0].heading == 0.5 and plan.waypoints[1].heading is None
    assert plan.waypoints[2].heading is None
    assert plan.waypoints[2].stop == Interval(0.0, 0.0) and plan.waypoints[1].stop is None


def test_source_name_and_where(tmp_path):
    path = tmp_path / "lane.yaml"
    path.write_text("hybridctl_trajectory: 1\nspeed: 0.5\nwaypoints:\n  - {x: 0, y: 0}\n  - {x: 3, y: 0}\n")
    plan = load_trajectory(path)
    assert plan.name == "lane" and plan.source == str(path)
    assert plan.where("waypoints[1].x") == f"{path}:5: waypoints[1].x"
    assert load_trajectory(str(path)) == plan


W0 = "  - {x: 0, y: 0}\n"
HEAD = "hybridctl_trajectory: 1\n"
BAD = [
    ("one waypoint", HEAD + "waypoints:\n" + W0, 2, "waypoints", "found 1 waypoint(s); expected at least two"),
    ("repeated waypoint", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 0, y: 0}\n", 5,
     "waypoints[1]", "found a repeat of waypoints[0] at (0, 0): a leg of zero length has zero duration; expected a "
                     "new point (to rest there use stop: on waypoints[0])"),
    ("negative time", HEAD + "waypoints:\n" + W0 + "  - {x: 3, y: 0, time: -2}\n", 4,
     "waypoints[1].time", "negative duration -2"),
    ("zero time", HEAD + "waypoints:\n" + W0 + "  - {x: 3, y: 0, time: 0}\n", 4,
     "waypoints[1].time", "found duration 0; expected a positive value"),
    ("negative speed", HEAD + "waypoints:\n" + W0 + "  - {x: 3, y: 0, speed: -0.5}\n", 4,
     "waypoints[1].speed", "negative speed -0.5"),
    ("zero speed", HEAD + "waypoints:\n" + W0 + "  - {x: 3, y: 0, speed: 0}\n", 4,
     "waypoints[1].speed", "found speed 0; expected a positive value"),
    ("negative rest", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0, stop: -1}\n", 5,
     "waypoints[1].stop", "negative rest time -1"),
    ("interval min > max", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0, stop: [5, 2]}\n",
     5, "waypoints[1].stop", "found the interval [5, 2]; expected min <= max"),
    ("interval of three", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0, stop: [1, 2, 3]}\n",
     5, "waypoints[1].stop", "expected an interval [min, max] of two numbers, found a list of 3"),
    ("negative interval", HEAD + "speed: [-1, 1]\nwaypoints:\n" + W0 + "  - {x: 3, y: 0}\n", 2,
     "speed", "negative speed [-1, 1]"),
    ("nan", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: .nan, y: 0}\n", 5,
     "waypoints[1].x", "non-finite number '.nan'; expected a finite number"),
    ("inf", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: .inf}\n", 5,
     "waypoints[1].y", "non-finite number '.inf'"),
    ("huge integer", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 1" + "0" * 400 + ", y: 0}\n", 5,
     "waypoints[1].x", "found an integer of 401 digits, which overflows a float"),
    ("unknown heading word", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0, heading: north}\n",
     5, "waypoints[1].heading", "unknown heading 'north' (expected a number in radians or 'tangent')"),
    ("phases not a mapping", HEAD + "speed: 0.5\nphases: 2\nwaypoints:\n" + W0 + "  - {x: 3, y: 0}\n",
     3, "phases", "expected a mapping with keys startup, stop, found 2 (int)"),
    ("start not a mapping", HEAD + "speed: 0.5\nstart: [0, 0]\nwaypoints:\n" + W0 + "  - {x: 3, y: 0}\n",
     3, "start", "expected a mapping with keys x, y, heading, found a list"),
    ("misspelled heading", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0, heading: tangnet}\n",
     5, "waypoints[1].heading", "unknown heading 'tangnet'; did you mean 'tangent'?"),
    ("heading not a number", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0, heading: [1]}\n",
     5, "waypoints[1].heading", "expected a number, found a list"),
    ("unknown waypoint key", HEAD + "waypoints:\n" + W0 + "  - {x: 3, y: 0, sped: 0.5}\n", 4,
     "waypoints[1].sped", "unknown key 'sped'; did you mean 'speed'?"),
    ("unknown top key", HEAD + "waypionts: []\n", 2, "waypionts",
     "unknown key 'waypionts'; did you mean 'waypoints'?"),
    ("unknown phase key", HEAD + "speed: 0.5\nphases: {startp: 1}\nwaypoints:\n" + W0 + "  - {x: 3, y: 0}\n",
     3, "phases.startp", "unknown key 'startp'; did you mean 'startup'?"),
    ("unknown start key", HEAD + "speed: 0.5\nstart: {x: 0, y: 0, theta: 1}\nwaypoints:\n" + W0
     + "  - {x: 3, y: 0}\n", 3, "start.theta", "unknown key 'theta'"),
    ("start heading tangent", HEAD + "speed: 0.5\nstart: {x: 0, y: 0, heading: tangent}\nwaypoints:\n"
     + W0 + "  - {x: 3, y: 0}\n", 3, "start.heading", "'tangent' applies to waypoints only"),
    ("string for a number", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: three, y: 0}\n", 5,
     "waypoints[1].x", "expected a number, found 'three' (str)"),
    ("bool for a number", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: true, y: 0}\n", 5,
     "waypoints[1].x", "expected a number, found True (bool)"),
    ("name not a string", HEAD + "name: 3\nspeed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0}\n", 2,
     "name", "expected a string, found 3 (int)"),
    ("waypoint not a mapping", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - [3, 0]\n", 5,
     "waypoints[1]", "expected a mapping with keys x, y, heading, speed, time, stop, found a list"),
    ("waypoints not a list", HEAD + "waypoints: {x: 1}\n", 2, "waypoints",
     "expected a list of waypoints, found a mapping"),
    ("missing y", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3}\n", 5, "waypoints[1]",
     "missing required key 'y'"),
    ("missing version", "waypoints: []\n", None, "(document)",
     "missing required key 'hybridctl_trajectory'"),
    ("wrong version", "hybridctl_trajectory: 2\nwaypoints: []\n", 1, "hybridctl_trajectory",
     "unsupported format version: found 2, expected 1"),
    ("document not a mapping", "- 1\n- 2\n", None, "(document)", "expected a mapping"),
    ("speed and time", HEAD + "waypoints:\n" + W0 + "  - {x: 3, y: 0, speed: 0.5, time: 4}\n", 4,
     "waypoints[1].time", "give either speed or time for a leg, not both"),
    ("timing on the first waypoint", HEAD + "waypoints:\n  - {x: 0, y: 0, speed: 0.5}\n  - {x: 3, y: 0, speed: 0.5}\n",
     3, "waypoints[0].speed", "found speed on the first waypoint, which starts the trajectory; expected it on a "
                              "waypoint a leg arrives at"),
    ("leg without timing", HEAD + "waypoints:\n" + W0 + "  - {x: 3, y: 0}\n", 4, "waypoints[1]",
     "the leg into this waypoint: found neither speed: nor time:; expected one of them (or a top-level speed:)"),
    ("zero phase", HEAD + "speed: 0.5\nphases: {startup: 0}\nwaypoints:\n" + W0 + "  - {x: 3, y: 0}\n",
     3, "phases.startup", "found duration 0; expected a positive value"),
    ("segment too short", HEAD + "speed: 1.0\nwaypoints:\n" + W0 + "  - {x: 1, y: 0}\n", 5,
     "waypoints[1]", "the segment waypoints[0]..[1] is too short for phases startup 2 s and stop 2 s: found its "
                     "constant_speed phase would last -1 s; expected legs with more time (a lower speed: or a longer "
                     "time:) or shorter phases"),
    ("interval segment can be too short", HEAD + "speed: [0.5, 4.0]\nwaypoints:\n" + W0 + "  - {x: 4, y: 0}\n",
     5, "waypoints[1]", "constant_speed phase would last -1 s"),
    ("cusp", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0}\n  - {x: 0.01, y: 0.01}\n", 4,
     "waypoints[0]", "the path from waypoints[0] to waypoints[2] doubles back on itself: found a cusp; expected more "
                     "waypoints or a stop where it turns"),
    ("duplicate key", HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, x: 4, y: 0}\n", 5,
     "waypoints[1].x", "found the key 'x' twice"),
    ("malformed YAML", HEAD + "waypoints:\n  - {x: 0, y: 0\n  - {x: 1}\n", 4, None, "malformed YAML"),
]


@pytest.mark.parametrize("text, line, path, message", [case[1:] for case in BAD],
                         ids=[case[0] for case in BAD])
def test_bad_input(text, line, path, message):
    with pytest.raises(TrajectoryError) as caught:
        load_trajectory(text)
    error = caught.value
    assert isinstance(error, HybridctlError)
    assert message in error.message
    prefix = "<string>" if line is None else f"<string>:{line}"
    assert error.where.startswith(prefix)
    if path is not None:
        assert error.where == f"{prefix}: {path}"
    assert str(error) == f"{error.where}: {error.message}"


def test_unreadable_file(tmp_path):
    missing = tmp_path / "missing.yaml"
    with pytest.raises(TrajectoryError, match="no such trajectory file") as caught:
        load_trajectory(missing)
    assert caught.value.where == str(missing)


def test_error_in_a_file_names_the_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(HEAD + "speed: 0.5\nwaypoints:\n" + W0 + "  - {x: 3, y: 0, heading: tangant}\n")
    with pytest.raises(TrajectoryError) as caught:
        load_trajectory(path)
    assert str(caught.value).startswith(f"{path}:5: waypoints[1].heading: unknown heading 'tangant'")


def test_a_leg_s_given_duration_is_its_time_or_its_speed():
    from hybrid.plan.trajectory import Interval, Leg, TrajectoryError

    timed = Leg(0, 2.0, None, Interval(4.0, 5.0), 0, True, True)
    paced = Leg(1, 2.0, Interval(0.5, 1.0), None, 0, True, True)
    assert timed.given == Interval(4.0, 5.0) and timed.cruise == Interval(4.0, 5.0)
    assert paced.given == Interval(0.5, 1.0) and paced.cruise == Interval(2.0, 4.0)    # length / speed
    with pytest.raises(TrajectoryError, match="found neither a speed nor a time") as info:
        _ = Leg(2, 2.0, None, None, 0, True, True).cruise
    assert info.value.where == "waypoints[3].speed"
