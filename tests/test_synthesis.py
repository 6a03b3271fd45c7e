"""Synthesis: the minimum rest and driving durations, SAFE at the value and UNSAFE 10 % below."""

from __future__ import annotations

from _verify_support import analysis, plan
from verify.check import concrete_outcome
from verify.synthesis import synthesize_fix

SHORT_DRIVE = """\
hybridctl_trajectory: 1
name: short-drive
phases: {startup: 1.5, stop: 1.5}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 0.8, y: 0.0, heading: 0.0, time: 3.5, stop: 6.0}
  - {x: 4.0, y: 0.0, heading: 0.0, speed: 0.5, stop: 1.0}
"""


def _safe(p, values) -> bool:
    return concrete_outcome(analysis(), p.with_durations(values, within=False))[1].safe


def test_minimum_rest_after_a_stop():
    p = plan("stop_start")
    assert not concrete_outcome(analysis(), p)[1].safe
    fix = synthesize_fix(analysis(), p)
    values = dict(fix.durations)
    rest = values["waypoints[1].stop"]
    assert fix.minimum_rest == rest > 0.0
    assert _safe(p, values)
    assert not _safe(p, dict(values, **{"waypoints[1].stop": 0.9 * rest}))
    assert "10% below is UNSAFE" in fix.note
    dwells = dict(fix.dwells)
    assert dwells["q4"] > 0.0 and rest + p.stop.lo >= dwells["q4"] - 0.02   # the stop phase covers q4's dwell


def test_minimum_drive_after_a_start():
    from hybrid.trajectory import load_trajectory

    p = load_trajectory(SHORT_DRIVE)
    _, outcome = concrete_outcome(analysis(), p)
    assert outcome.violations and outcome.violations[0].event == "stop"
    fix = synthesize_fix(analysis(), p)
    values = dict(fix.durations)
    assert "waypoints[1].time" in values and values["waypoints[1].time"] > 3.5
    assert fix.minimum_drive > 0.0
    assert _safe(p, values)
    shorter = dict(values, **{"waypoints[1].time": values["waypoints[1].time"] - 0.1 * fix.minimum_drive})
    assert not _safe(p, shorter)
