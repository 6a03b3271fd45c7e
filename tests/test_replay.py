"""Replay: counterexamples simulated and labelled real or spurious (simulator injected)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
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


def test_with_realism_on_the_label_follows_the_simulator_s_branicky_diagnostic(tmp_path):
    """With slip the simulated run is not the nominal loop, whose error states the verifier's floor needs:
    the replay then uses the simulator's diagnostic, and says so."""
    from _verify_support import spec_text

    from verify.replay import DIAGNOSTIC_RULE

    path = tmp_path / "slip.yaml"
    path.write_text(spec_text({"slip: 0.0 ": "slip: 0.02 "}))
    result = check_trajectory(path, TRAJECTORIES / "early_stop.yaml")
    cex = result.counterexample
    calls = []

    def breaks(spec, plan, *, plant):
        calls.append(plant)
        return _FakeRun([{"mode": "q1", "entry_time": cex.cause_time, "exit_time": cex.time, "V_entry": 0.1,
                          "V_exit": 0.2}])

    real = replay_counterexample(path, TRAJECTORIES / "early_stop.yaml", cex, simulate=breaks)
    assert real.label == "real" and real.at_counterexample and calls == ["kinematic"]
    assert real.rule == DIAGNOSTIC_RULE and "real" in real.describe() and "diagnostic" in real.describe()
    fine = replay_counterexample(path, TRAJECTORIES / "early_stop.yaml", cex,
                                 simulate=lambda spec, plan, *, plant: _FakeRun([]))
    assert fine.label == "spurious" and "spurious" in fine.describe() and "diagnostic" in fine.describe()


def _small_box():
    from verify.penalties import Tolerance

    return Tolerance(**{name: value / 16.0 for name, value in vars(Tolerance()).items()})


def test_a_branicky_break_below_the_diagnostic_tolerance_replays_real():
    """s_curve with a settled box 16 times smaller (L 256 times smaller): the q1 and q2 floors lie outside
    {V <= L} and excuse nothing, so their rises (below 1e-6, which the simulator's diagnostic forgives)
    are the verifier's Branicky counterexamples; the replay judges them by the same rule: real."""
    from hybrid.outcome import BRANICKY_TOLERANCE
    from hybrid.sim import simulator
    from verify.replay import FLOOR_RULE

    small = _small_box()
    plan = TRAJECTORIES / "s_curve.yaml"
    result = check_trajectory(SPEC, plan, tolerance=small)
    branicky = [v for v in result.violations if v.kind == "branicky"]
    assert branicky
    simulated = simulator.simulate(SPEC, plan, plant="kinematic")
    assert simulated.branicky_ok                       # the diagnostic (1e-6) forgives every rise
    replay = replay_counterexample(SPEC, plan, branicky[0], simulate=simulator.simulate, tolerance=small)
    assert replay.label == "real" and replay.rule == FLOOR_RULE and replay.at_counterexample
    assert [(v[0], v[1], v[2]) for v in replay.violations] == [(v.mode, v.cause_time, v.time) for v in branicky]
    assert all(0.0 < v[4] - v[3] < BRANICKY_TOLERANCE for v in replay.violations)
    assert "certified floor breaks" in replay.describe()


def test_a_rise_within_the_visit_s_floor_does_not_make_the_replay_real():
    """via_points: V_q1 rises by 1.8e-5 over its visit, more than the diagnostic's 1e-6 (the simulator
    flags it) and within the floor the certificate derives from the disturbance the visit met (SAFE)."""
    from hybrid.sim import simulator
    from verify.result import Counterexample

    plan = TRAJECTORIES / "via_points.yaml"
    assert check_trajectory(SPEC, plan).safe
    simulated = simulator.simulate(SPEC, plan, plant="kinematic")
    assert [v["mode"] for v in simulated.branicky_violations()] == ["q1"]
    cex = Counterexample("stop", 10.0, "q1", "active", 0.0, None, 0.5, -1)
    replay = replay_counterexample(SPEC, plan, cex, simulate=simulator.simulate)
    assert replay.label == "spurious" and not replay.violations and not replay.above_level
    assert "up to each visit's certified floor" in replay.describe()


@pytest.mark.parametrize("name, plant", [("s_curve", "kinematic"), ("stop_start", "dynamic")])
def test_with_realism_off_the_simulation_is_the_nominal_run_the_rule_judges(name, plant):
    """What lets the replay judge the nominal run: the simulator's V and switches are the nominal loop's."""
    from hybrid.sim import simulator
    from verify.check import load_inputs
    from verify.run import nominal_run

    spec, plan = load_inputs(SPEC, TRAJECTORIES / f"{name}.yaml")
    simulated = simulator.simulate(spec, plan, plant=plant)
    run = nominal_run(spec, plan, plant=plant)
    assert np.array_equal(np.asarray(simulated.trace["V"]), run.lyapunov)
    assert [(s.time, s.source, s.target) for s in simulated.switches] == [(s.time, s.source, s.target)
                                                                           for s in run.switches]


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
