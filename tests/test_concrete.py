"""The concrete check: the seed's results on the example trajectories, counterexamples, soundness."""

from __future__ import annotations

from pathlib import Path

import pytest

from _verify_support import SPEC, TRAJECTORIES, analysis, examples, plan
from verify.check import check_trajectory, concrete_outcome
from verify.result import SAFE, UNSAFE, VerificationResult


@pytest.mark.parametrize("name", ["straight", "s_curve", "default"])
def test_driving_only_trajectories_are_safe(name):
    result = check_trajectory(SPEC, TRAJECTORIES / f"{name}.yaml")
    assert result.verdict == SAFE and result.counterexample is None
    assert result.exit_code == 0


def test_stop_then_immediate_start_is_unsafe_naming_the_pair():
    result = check_trajectory(SPEC, TRAJECTORIES / "stop_start.yaml")
    assert result.verdict == UNSAFE and result.exit_code == 1
    cex = result.counterexample
    assert cex.event == "start" and cex.cause_event == "stop" and cex.mode == "q4"
    assert cex.state == "active" and cex.needed > 0.0
    assert cex.trace[-1].event == "start" and cex.time > cex.cause_time
    assert "start at t" in cex.describe() and "the stop at t" in cex.describe()


def test_needed_dwell_is_exact():
    p = plan("stop_start")
    _, outcome = concrete_outcome(analysis(), p)
    cex = outcome.violations[0]
    rest = "waypoints[1].stop"
    enough = p.with_durations({rest: cex.needed + 1e-6}, within=False)
    short = p.with_durations({rest: cex.needed - 0.05}, within=False)
    assert not any(v.event == "start" and v.mode == "q4" for v in concrete_outcome(analysis(), enough)[1].violations)
    assert concrete_outcome(analysis(), short)[1].violations[0].event == "start"


@pytest.mark.parametrize("name", ["straight", "stop_start", "default", "sideways"])
def test_bound_dominates_the_nominal_lyapunov_value(name):
    """Second method: V_j of the nominal run's exact error never exceeds the bound at a switch."""
    from verify.schedule import predict_schedule

    an = analysis()
    p = plan(name)
    schedule = predict_schedule(an.spec, p)
    _, outcome = concrete_outcome(an, p)
    previous = outcome.activations[0]
    for sw, act in zip(schedule.switches, outcome.activations[1:]):
        before = an.certificates[sw.source].value(sw.error_before)
        after = an.certificates[sw.target].value(sw.error_after)
        assert before <= previous.bound(sw.time) * (1 + 1e-6) + 1e-12
        assert after <= act.entry * (1 + 1e-6) + 1e-12
        previous = act


def test_result_serializes_to_json():
    import json

    result = check_trajectory(SPEC, TRAJECTORIES / "stop_start.yaml")
    data = json.loads(result.to_json())
    assert data["verdict"] == "UNSAFE" and data["counterexample"]["event"] == "start"
    assert {"numpy", "control", "z3-solver"} <= set(data["versions"])
    assert isinstance(result, VerificationResult)


#: Trajectories found in review that stress the claim: slow tight turns, a lane change through
#: cross driving, a restart after an arc, a start followed at once by a cruise.
SOUNDNESS_CASES = Path(__file__).parent / "data" / "soundness"


@pytest.mark.parametrize("path", [TRAJECTORIES / f"{name}.yaml" for name in examples()]
                         + sorted(SOUNDNESS_CASES.glob("*.yaml")), ids=lambda p: p.stem)
def test_soundness_safe_verdicts_hold_in_simulation(path):
    """Every example trajectory verify calls SAFE has, in simulation (nominal kinematic plant),
    V of the source mode at most L at every reference change -- what SAFE claims -- and keeps
    Branicky's per-visit condition (up to the spec's branicky_tolerance)."""
    simulator = pytest.importorskip("hybrid.simulator")
    from verify.replay import LEVEL_RTOL, reference_change_levels

    result = check_trajectory(SPEC, path)
    if result.verdict != SAFE:
        pytest.skip(f"{path.stem} is {result.verdict}")
    sim = simulator.simulate(SPEC, path, plant="kinematic")
    changes = reference_change_levels(sim)
    assert changes, "a SAFE plan has reference changes (at least its final stop)"
    level = analysis().level
    assert all(v <= level * (1.0 + LEVEL_RTOL) for _, _, _, v in changes), (level, changes)
    assert sim.branicky_ok, sim.branicky_violations()


def test_untaken_planner_events_are_noted(tmp_path):
    from _verify_support import spec_text

    path = tmp_path / "stuck.yaml"
    path.write_text(spec_text({'guard: "beta_spread <= parallel_tol"': 'guard: "beta_spread <= -1.0"'}))
    result = check_trajectory(path, TRAJECTORIES / "straight.yaml")
    assert any("never took the planner event(s) start at t = 0.000 s" in n for n in result.notes)
    assert all(s.source == "q4" for s in result.trace) or not result.trace


_Q4_DESIGN = "    controller: stop\n    design: {model: double_integrator, axes: [x, y], method: place, poles: [-1.2, -1.2, -1.8, -1.8]}\n"


def _q4_settings(tmp_path, settings: str):
    from _verify_support import spec_text

    path = tmp_path / "align.yaml"
    path.write_text(spec_text({_Q4_DESIGN: _Q4_DESIGN + f"    settings: {settings}\n"}))
    return path


def test_align_floor_bounds_v_over_the_states_q4_can_freeze(tmp_path):
    """The floor dominates V_q4 on sampled states of the align set (|e| <= tol + v t_align, |de| <= v)
    and is attained to within the cross term's slack; larger settings give a larger floor."""
    import numpy as np

    from automata import load_spec
    from verify.concrete import Analysis

    a = analysis()
    floor = a.floors["q4"]
    p_big = a.certificates["q4"].lyapunov
    p, s = 0.002 + 0.01 * 0.1, 0.01                   # the defaults of hybrid.mode_reference.RestSettings
    rng = np.random.default_rng(3)
    u, w = rng.uniform(0, 2 * np.pi, (2, 4000))
    rp, rs = np.sqrt(rng.uniform(0, 1, (2, 4000)))
    x = np.column_stack([p * rp * np.cos(u), p * rp * np.sin(u), s * rs * np.cos(w), s * rs * np.sin(w)])
    values = np.einsum("ij,jk,ik->i", x, p_big, x)
    assert values.max() <= floor and values.max() >= 0.9 * floor
    assert floor < a.level                            # the default spec can restart safely
    wide = Analysis.of(load_spec(_q4_settings(tmp_path, "{align_speed: 0.05, align_position_tol: 0.01}")))
    assert wide.floors["q4"] > wide.level > 0.0


def test_restart_from_a_stop_whose_align_floor_exceeds_L_is_refused(tmp_path):
    """q4 frozen above L: no rest makes a restart safe -- a located VerificationError, never SAFE;
    a plan without a restart is still checked."""
    from automata.errors import VerificationError

    path = _q4_settings(tmp_path, "{align_speed: 0.05, align_position_tol: 0.01}")
    with pytest.raises(VerificationError) as info:
        check_trajectory(path, TRAJECTORIES / "field_survey.yaml")
    message = str(info.value)
    assert "align_position_tol" in message and "no rest makes the start" in message
    assert "modes.q4" in message
    assert check_trajectory(path, TRAJECTORIES / "straight.yaml").verdict == SAFE


def test_safe_verdict_lists_its_assumptions_in_the_notes():
    result = check_trajectory(SPEC, TRAJECTORIES / "straight.yaml")
    assert result.verdict == SAFE
    note = next(n for n in result.notes if n.startswith("SAFE assumes"))
    a = analysis()
    for part in ("zero-order hold", "1/50 s", "speed_floor", "nominal plant", f"{a.yaw_drift:.3g} s",
                 f"q4 {a.floors['q4']:.3g}"):
        assert part in note, part
    unsafe = check_trajectory(SPEC, TRAJECTORIES / "stop_start.yaml", synthesize=False)
    assert not any(n.startswith("SAFE assumes") for n in unsafe.notes)
