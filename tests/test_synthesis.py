"""Synthesis: minimum rests and drives, SAFE from the minimum on (a threshold), never a traceback."""

from __future__ import annotations

import pytest
from _verify_support import analysis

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
    assert f"SAFE at every {dt:g} s of duration from {rest:.3f} s" in fix.note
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
    assert "waypoints[1].time: SAFE at every 0.02 s of duration" in fix.note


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
