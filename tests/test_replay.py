"""Replay: counterexamples simulated and labelled real or spurious (simulator injected)."""

from __future__ import annotations

from types import SimpleNamespace

from _verify_support import SPEC, TRAJECTORIES

from verify.check import check_trajectory
from verify.replay import replay_counterexample


class _FakeRun:
    """A simulated run with given Branicky breaks and V values at the reference changes."""

    def __init__(self, violations, changes=(), completed=True):
        self._v = violations
        self._completed = completed
        self.trace = {"t": [0.02 * k for k in range(1001)], "V": [0.0] * 1001}
        self.switches = []
        for event, source, t, v in changes:
            self.switches.append(SimpleNamespace(event=event, source=source, target="q0", time=t,
                                                 lyapunov_before=v))

    def branicky_violations(self):
        return self._v

    def summary(self):
        return {"completed": self._completed}


def test_label_follows_branicky_in_the_injected_simulator():
    result = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml")
    cex = result.counterexample
    calls = []

    def breaks(spec, plan, *, plant):
        calls.append(plant)
        return _FakeRun([{"mode": "q1", "entry_time": cex.cause_time, "exit_time": cex.time, "V_entry": 0.1,
                          "V_exit": 0.2}])

    real = replay_counterexample(SPEC, TRAJECTORIES / "early_stop.yaml", cex, simulate=breaks)
    assert real.label == "real" and real.at_counterexample and calls == ["kinematic"]
    assert "real" in real.describe()
    fine = replay_counterexample(SPEC, TRAJECTORIES / "early_stop.yaml", cex,
                                 simulate=lambda spec, plan, *, plant: _FakeRun([]))
    assert fine.label == "spurious" and "spurious" in fine.describe()


def test_label_is_real_when_v_exceeds_the_settled_level_at_a_reference_change():
    """SAFE claims V_source <= L at every reference change: a run with more is real, Branicky or not."""
    from _verify_support import analysis

    from verify.replay import LEVEL_RTOL

    result = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml")
    cex = result.counterexample
    level = analysis().level
    high = replay_counterexample(SPEC, TRAJECTORIES / "early_stop.yaml", cex, simulate=lambda spec, plan, *, plant:
                                 _FakeRun([], [("stop", "q1", cex.time, 6.8 * level)]))
    assert high.label == "real" and high.at_counterexample and not high.violations
    assert high.above_level[0][:2] == ("stop", "q1") and "6.8 L" in high.describe()
    within = replay_counterexample(SPEC, TRAJECTORIES / "early_stop.yaml", cex, simulate=lambda spec, plan, *, plant:
                                   _FakeRun([], [("stop", "q1", cex.time, level * (1.0 + 0.5 * LEVEL_RTOL))]))
    assert within.label == "spurious"


def test_replay_in_the_real_simulator():
    from hybrid.sim import simulator

    result = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml")
    replay = replay_counterexample(SPEC, TRAJECTORIES / "early_stop.yaml", result.counterexample,
                                   simulate=simulator.simulate)
    # the verified run is the nominal simulation: the reference change above L is there too
    assert replay.label == "real" and replay.above_level
    assert replay.above_level[0][:2] == ("stop", "q1") and replay.above_level[0][3] > replay.level


def test_label_is_real_when_the_simulated_run_misses_the_goal():
    result = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml")
    cex = result.counterexample
    missed = replay_counterexample(SPEC, TRAJECTORIES / "early_stop.yaml", cex,
                                   simulate=lambda spec, plan, *, plant: _FakeRun([], completed=False))
    assert missed.label == "real" and missed.missed_goal and "does not complete" in missed.describe()
