"""Replay: counterexamples simulated and labelled real or spurious (simulator injected)."""

from __future__ import annotations

import pytest

from _verify_support import SPEC, TRAJECTORIES
from verify.check import check_trajectory
from verify.replay import replay_counterexample


class _FakeRun:
    def __init__(self, violations):
        self._v = violations

    def branicky_violations(self):
        return self._v


def test_label_follows_branicky_in_the_injected_simulator():
    result = check_trajectory(SPEC, TRAJECTORIES / "stop_start.yaml")
    cex = result.counterexample
    calls = []

    def breaks(spec, plan, *, plant):
        calls.append(plant)
        return _FakeRun([{"mode": "q4", "entry_time": 8.0, "exit_time": cex.time, "V_entry": 0.1, "V_exit": 0.2}])

    real = replay_counterexample(SPEC, TRAJECTORIES / "stop_start.yaml", cex, simulate=breaks)
    assert real.label == "real" and real.at_counterexample and calls == ["kinematic"]
    assert "real" in real.describe()
    fine = replay_counterexample(SPEC, TRAJECTORIES / "stop_start.yaml", cex,
                                 simulate=lambda spec, plan, *, plant: _FakeRun([]))
    assert fine.label == "spurious" and "spurious" in fine.describe()


def test_replay_in_the_real_simulator():
    simulator = pytest.importorskip("hybrid.simulator")
    result = check_trajectory(SPEC, TRAJECTORIES / "stop_start.yaml")
    replay = replay_counterexample(SPEC, TRAJECTORIES / "stop_start.yaml", result.counterexample,
                                   simulate=simulator.simulate)
    assert replay.label in ("real", "spurious")
    assert (replay.label == "real") == bool(replay.violations)
