"""Synthesis: minimum rests and drives, SAFE from the minimum on (a threshold), never a traceback."""

from __future__ import annotations

import re

import pytest
from _verify_support import SPEC, TRAJECTORIES, analysis

from verify.check import check_trajectory
from verify.errors import VerificationError
from verify.synthesis import HORIZON, synthesize_fix
from verify.timed import concrete_outcome

#: early_stop.yaml with a leg time (6 s: its 2 m at 0.5 m/s): the stop comes while q1, entered after
#: reaching the line from 1 m off it, is still active.
SHORT_DRIVE = """\
hybridctl_trajectory: 1
name: short-drive
start: {x: 0.0, y: -1.0, heading: 0.0}
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 2.0, y: 0.0, time: 6.0, stop: 1.0}
"""

#: A last leg of 0.2 m after a stop: once a traceback in the 10 %-below check.
SHORT_LAST_LEG = """\
hybridctl_trajectory: 1
name: short-last-leg
phases: {startup: 0.5, stop: 0.5}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 2.0, y: 0.0, heading: 0.0, speed: 1.0, stop: 0.0}
  - {x: 2.2, y: 0.0, heading: 0.0, time: 1.2, stop: 1.0}
"""


#: Cross driving (q3 holds the heading) with the 0.08 rad heading error of its start, a stop with zero
#: rest, and a start: the switch into q4 adds that heading error to V_q4 (far above L), so the start
#: needs a rest in which q4 turns the robot back onto the reference.
HEADING_AT_THE_STOP = """\
hybridctl_trajectory: 1
name: heading-at-the-stop
start: {x: 0.0, y: -1.0, heading: 0.08}
speed: 0.5
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 0.0, y: 4.0, heading: 0.0, stop: 0.0}
  - {x: 0.0, y: 6.0, heading: 0.0, stop: 1.0}
"""


def _safe(p, values) -> bool:
    return concrete_outcome(analysis(), p.with_durations(values, within=False))[1].safe


def test_minimum_rest_after_a_stop_is_a_threshold():
    from hybrid.plan.format import load_trajectory

    p = load_trajectory(HEADING_AT_THE_STOP)
    first = concrete_outcome(analysis(), p)[1].violations[0]
    assert first.kind == "dwell" and first.event == "start" and first.mode == "q4"
    fix = synthesize_fix(analysis(), p)
    values = dict(fix.durations)
    key = "waypoints[1].stop"
    rest = values[key]
    assert fix.minimum_rest == rest > 0.0
    dt = analysis().sampled["q4"].period
    assert _safe(p, values)
    for extra in (0.5 * dt, 3.3 * dt, HORIZON):           # between and on the scanned grid
        assert _safe(p, dict(values, **{key: rest + extra}))
    assert not _safe(p, dict(values, **{key: rest - dt}))
    assert f"SAFE at every {dt:g} s of rest from {rest:.3f} s" in fix.note
    dwells = dict(fix.dwells)
    assert dwells["q4"] > 0.0


def test_minimum_drive_after_a_start():
    from hybrid.plan.format import load_trajectory

    p = load_trajectory(SHORT_DRIVE)
    _, outcome = concrete_outcome(analysis(), p)
    assert outcome.violations and outcome.violations[0].event == "stop"
    fix = synthesize_fix(analysis(), p)
    values = dict(fix.durations)
    assert "waypoints[1].time" in values and values["waypoints[1].time"] > 6.0
    assert fix.minimum_drive > 0.0
    assert _safe(p, values)
    shorter = dict(values, **{"waypoints[1].time": 6.0 + 0.9 * (values["waypoints[1].time"] - 6.0)})
    assert not _safe(p, shorter)
    longer = values["waypoints[1].time"] + 0.37
    assert _safe(p, dict(values, **{"waypoints[1].time": longer}))
    assert "waypoints[1].time: SAFE at every 0.02 s of leg time" in fix.note


def test_a_short_last_leg_gives_a_fix_or_a_reason_never_a_traceback():
    from hybrid.plan.format import load_trajectory

    p = load_trajectory(SHORT_LAST_LEG)
    fix = synthesize_fix(analysis(), p)
    if fix.durations:
        assert _safe(p, dict(fix.durations))
    else:
        assert fix.note


@pytest.mark.parametrize("kind", ["goal"])
def test_violations_no_duration_fixes_are_said_so(tmp_path, kind):
    from _verify_support import TRAJECTORIES, spec_text

    from verify.check import check_trajectory

    path = tmp_path / "strict.yaml"
    path.write_text(spec_text({"goal_tolerance: {position: 0.05,": "goal_tolerance: {position: 1.0e-9,"}))
    result = check_trajectory(path, TRAJECTORIES / "straight.yaml", synthesize=True)
    assert result.counterexample.kind == kind
    assert not result.fix.durations and f"no duration fixes the {kind} violation" in result.fix.note


#: Two drives, each beyond the 3 m/s wheel-speed limit: each is repaired in its own drive (the second
#: drive's limit once made the first drive's search fail: an actuator counted anywhere in the run).
TWO_FAST_DRIVES = """\
hybridctl_trajectory: 1
name: two-fast-drives
phases: {startup: 1.0, stop: 1.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 10.0, y: 0.0, heading: 0.0, speed: 4.0, stop: 2.0}
  - {x: 20.0, y: 0.0, heading: 0.0, speed: 4.0}
"""

#: 1 m off the path at a 0.2 m/s wheel-speed limit: the feedback on the offset alone demands more.
FAR_START = """\
hybridctl_trajectory: 1
name: far-start
start: {x: 0.0, y: -1.0, heading: 0.0}
phases: {startup: 1.0, stop: 1.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 4.0, y: 0.0, heading: 0.0, speed: 0.3}
"""


def test_an_actuator_fix_is_the_largest_speed_inside_the_limits_and_a_threshold():
    from _verify_support import BEYOND_LIMITS

    from hybrid.plan.format import load_trajectory

    p = load_trajectory(BEYOND_LIMITS)
    first = concrete_outcome(analysis(), p)[1].violations[0]
    assert first.kind == "actuator" and first.actuator == "wheel_speed"
    fix = synthesize_fix(analysis(), p)
    key = "waypoints[1].speed"
    speed = dict(fix.durations)[key]
    assert 2.0 < speed < 3.0 and dict(fix.durations).keys() == {key}
    assert _safe(p, {key: speed})
    length = p.legs[0].length
    for extra in (0.37 * 0.02, 0.1, HORIZON, 1.0):             # longer cruise times: slower speeds
        assert _safe(p, {key: length / (length / speed + extra)})
    assert not _safe(p, {key: speed * 1.03})
    assert f"{key}: SAFE at every 0.02 s of leg time from {length / speed:.3f} s" in fix.note


def test_each_fast_drive_is_slowed_in_its_own_drive():
    from hybrid.plan.format import load_trajectory

    p = load_trajectory(TWO_FAST_DRIVES)
    fix = synthesize_fix(analysis(), p)
    values = dict(fix.durations)
    assert values.keys() == {"waypoints[1].speed", "waypoints[2].speed"}
    assert all(2.0 < v < 3.0 for v in values.values())
    assert _safe(p, values)
    for key in values:                                         # either drive at its planned speed: UNSAFE
        assert not _safe(p, dict(values, **{key: 4.0}))
        assert _safe(p, dict(values, **{key: values[key] / 1.05}))


def test_an_actuator_demand_of_the_feedback_is_no_duration_fix(tmp_path):
    from _verify_support import spec_text

    from automata.loader import load_spec
    from hybrid.plan.format import load_trajectory
    from verify.concrete import Analysis

    path = tmp_path / "slow_wheels.yaml"
    path.write_text(spec_text({"wheel_speed: 3.0": "wheel_speed: 0.2"}))
    fix = synthesize_fix(Analysis.of(load_spec(path)), load_trajectory(FAR_START))
    assert fix.durations == ()
    assert fix.note.startswith("no duration fixes the actuator violation at t = ")
    assert "8 times slower, wheel_speed still demands" in fix.note
    assert "the feedback on the start offset (1 m from waypoints[0]) demands it, not the plan's speed" in fix.note


@pytest.mark.parametrize("horizon", [-0.1, float("nan"), float("inf"), 61.0, True, "1"])
def test_a_bad_horizon_is_a_located_error(horizon):
    with pytest.raises(VerificationError, match=r"horizon: found .*; expected a span from 0 to 60 s"):
        check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml", synthesize=True, horizon=horizon)


def test_the_horizon_is_the_span_the_threshold_scan_covers():
    fix = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml", synthesize=True, horizon=0.5).fix
    first, last = (float(v) for v in re.search(r"leg time from ([\d.]+) s to ([\d.]+) s", fix.note).groups())
    assert last - first == pytest.approx(0.5, abs=1e-9)


def test_every_raised_duration_lengthened_together_is_safe_too():
    """The joint scan of the fix, checked again from outside: each factor of JOINT on every changed
    duration (speeds divided) is SAFE."""
    from hybrid.plan.format import load_trajectory
    from verify.synthesis import JOINT

    fix = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml", synthesize=True).fix
    assert fix.durations and "lengthened together by 1.05 to 1.40 (steps of 0.05): SAFE" in fix.note
    plan = load_trajectory(TRAJECTORIES / "early_stop.yaml")
    for factor in JOINT:
        values = {k: v / factor if k.endswith(".speed") else v * factor for k, v in fix.durations}
        assert check_trajectory(SPEC, plan.with_durations(values, within=False)).verdict == "SAFE", factor


class _Stub:
    """A search whose verdict is a predicate of the rest ``r``: the joint scan's moves, without runs."""

    def __init__(self, safe, rest: float) -> None:
        self.dt, self.values, self.legs, self.plan = 0.02, {"r": rest}, {}, load_plan()
        self._safe = safe

    def safe(self, values) -> bool:
        return self._safe(values["r"])


def load_plan():
    from hybrid.plan.format import load_trajectory

    return load_trajectory(TRAJECTORIES / "stop_start.yaml")


def test_the_joint_scan_moves_every_raised_duration_past_an_unsafe_factor(monkeypatch):
    from verify import synthesis

    monkeypatch.setattr(synthesis, "_scan", lambda search, knob, steps: (False, search.values["r"]))
    knob = synthesis._Knob(("r",), True, "the rest")
    stub = _Stub(lambda r: not 2.08 < r < 2.12, 2.0)          # UNSAFE at 1.05 (2.10) only
    notes = synthesis._threshold(stub, [knob], 0.2)
    assert stub.values["r"] == pytest.approx(2.0 * 1.10) and notes[-1].startswith("all raised durations")
    stuck = _Stub(lambda r: r < 2.05, 2.0)                     # every longer rest UNSAFE
    with pytest.raises(VerificationError, match="lengthened together by 1.05 UNSAFE and no factor up to 1.40"):
        synthesis._threshold(stuck, [knob], 0.2)
