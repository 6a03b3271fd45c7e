"""The concrete check: verdicts on the example trajectories, counterexamples of every kind, soundness."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from _verify_support import BEYOND_LIMITS, SPEC, TRAJECTORIES, analysis, examples, patch_line, plan, spec, spec_text

from verify.check import check_trajectory
from verify.result import SAFE, UNKNOWN, UNSAFE, VerificationResult
from verify.timed import concrete_outcome

#: Trajectories found in review that stress the claim: slow tight turns, a lane change through
#: cross driving, a restart after an arc, a start followed at once by a cruise.
SOUNDNESS_CASES = Path(__file__).parent / "data" / "soundness"

#: The verdict of every example and review case on the default spec (interval plans: symbolic).
#: ``stop_start`` is SAFE: q4 tracks the reference as it decelerates into the waypoint (no step at
#: the stop), so V_q4 stays far below L even with zero rest; its interval variant has no violation
#: in the sampled box, which is UNKNOWN (SAFE is never claimed for a box).
#: ``via_points`` is SAFE: q0 leaves rest along the trajectory and enters q1 at V_q1 ~ 2e-9; the tangent
#: heading's yaw rate jumps at every via point (the cubic's curvature steps), and the heading error of
#: the last one has not decayed when the stop comes 1.5 m later: V_q1 ends its visit at ~1.8e-5, above
#: its entry value but within the visit's certified floor (the disturbance those jumps put on the held
#: loop, delta ~ 3.6e-4 = 0.71 L). It was UNSAFE for the former constant tolerance (1e-6).
EXPECTED = {"default": SAFE, "early_stop": UNSAFE, "early_stop_intervals": UNSAFE, "field_survey": SAFE,
            "field_survey_intervals": UNKNOWN, "s_curve": SAFE, "sideways": SAFE, "stop_start": SAFE,
            "stop_start_intervals": UNKNOWN, "straight": SAFE, "via_points": SAFE}

#: Review cases that are not SAFE, and the one kind of violation each has (None: any). ``arcstop`` and
#: ``sc_0.45`` (q1 entered at V ~ 1e-10, left at ~1.5e-6 after a tight turn: the held command's floor
#: of about 1 mm) are SAFE now that Branicky's tolerance is the visit's certified floor (delta ~ 1.4e-5
#: and 4.4e-6) instead of the constant 1e-6.
REVIEW_NOT_SAFE = {"lost_start": (UNSAFE, None)}


def plan_of(path: Path):
    from hybrid.plan.format import load_trajectory

    return load_trajectory(path)


@pytest.mark.parametrize("name", ["straight", "s_curve", "default", "sideways", "field_survey"])
def test_example_trajectories_are_safe(name):
    result = check_trajectory(SPEC, TRAJECTORIES / f"{name}.yaml")
    assert result.verdict == SAFE and result.counterexample is None
    assert result.exit_code == 0


def test_a_stop_before_q1_settles_is_unsafe_naming_the_switch():
    result = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml")
    assert result.verdict == UNSAFE and result.exit_code == 1
    cex = result.counterexample
    assert cex.kind == "dwell" and cex.event == "stop" and cex.cause_event is None and cex.mode == "q1"
    assert cex.state == "active" and cex.needed > 0.0
    assert cex.time == pytest.approx(plan("early_stop").events()[-1][0])      # the stop event
    into_q1 = [step for step in cex.trace if step.target == "q1"]
    assert into_q1 and cex.cause_time == pytest.approx(into_q1[-1].time) and cex.time > cex.cause_time
    assert cex.trace[-1].event == "stop" and cex.trace[-1].target == "q4"
    assert "stop at t" in cex.describe() and "the switch into q1 at t" in cex.describe()


def test_the_certificate_s_dwell_is_enough():
    """The needed dwell comes from the certificate's bound: a drive that much longer settles q1 before
    the stop (the leg's duration length / speed is the stop event's time)."""
    p = plan("early_stop")
    cex = concrete_outcome(analysis(), p)[1].violations[0]
    key = "waypoints[1].speed"
    speed = p.durations()[key].lo
    duration = 2.0 / speed
    enough = p.with_durations({key: 2.0 / (duration + cex.needed + 0.02)}, within=False)
    assert enough.events()[-1][0] == pytest.approx(p.events()[-1][0] + cex.needed + 0.02)
    assert not any(v.kind == "dwell" for v in concrete_outcome(analysis(), enough)[1].violations)


@pytest.mark.parametrize("name", ["straight", "stop_start", "early_stop", "default", "sideways"])
def test_bound_dominates_v_recomputed_from_the_design(name):
    """Second method: x^T P x from the design's P and the run's errors never exceeds the bound."""
    from verify.run import nominal_run

    run = nominal_run(spec(), plan(name))
    _, outcome = concrete_outcome(analysis(), plan(name))
    modes = spec().automaton.modes
    values = np.array([float(x @ np.asarray(modes[m].design.lyapunov) @ x) for m, x in zip(run.modes, run.errors)])
    assert np.all(values <= outcome.bounds * (1 + 1e-9))
    np.testing.assert_allclose(values, run.lyapunov, rtol=1e-12, atol=1e-15)


def test_result_serializes_to_json():
    import json

    result = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml")
    data = json.loads(result.to_json())
    assert data["verdict"] == "UNSAFE" and data["counterexample"]["event"] == "stop"
    assert data["counterexample"]["kind"] == "dwell"
    assert {"numpy", "control", "z3-solver"} <= set(data["versions"])
    assert isinstance(result, VerificationResult)


@pytest.mark.parametrize("path", [TRAJECTORIES / f"{name}.yaml" for name in examples()]
                         + sorted(SOUNDNESS_CASES.glob("*.yaml")), ids=lambda p: p.stem)
def test_verdicts_and_their_soundness_in_simulation(path):
    """Each case has its expected verdict (review cases: SAFE unless listed); a SAFE one has, in
    simulation (nominal kinematic plant), V of the source mode at most L at every reference
    change, Branicky's condition, and the goal reached."""
    from hybrid.sim.simulator import simulate
    from tools.oracle import judge
    from verify.replay import reference_change_levels

    result = check_trajectory(SPEC, path, timeout=300.0)
    expected, kind = REVIEW_NOT_SAFE.get(path.stem, (EXPECTED.get(path.stem, SAFE), None))
    assert result.verdict == expected, [v.describe() for v in result.violations] + list(result.notes)
    if kind is not None:
        assert {v.kind for v in result.violations} == {kind}, [v.describe() for v in result.violations]
    if expected != SAFE:
        return
    sim = simulate(SPEC, path, plant="kinematic")
    changes = reference_change_levels(sim)
    assert changes, "a SAFE plan has reference changes (at least its final stop)"
    level = analysis().level
    assert all(v <= level for _, _, _, v in changes), (level, changes)
    # Branicky up to the floor the oracle recomputes from the trace
    assert not [f for f in judge(spec(), plan_of(path), sim).findings if f.startswith("Branicky")]
    assert sim.summary()["completed"]


@pytest.mark.parametrize("path, plant", [(TRAJECTORIES / "via_points.yaml", "kinematic"),
                                         (TRAJECTORIES / "s_curve.yaml", "dynamic"),
                                         (SOUNDNESS_CASES / "arcstop.yaml", "kinematic")], ids=lambda p: str(p)[-14:])
def test_a_rise_within_the_certified_floor_is_safe_and_noted(path, plant):
    """The formerly UNSAFE-for-Branicky cases: V_q1 rises above its entry by more than the constant 1e-6,
    within the floor the certificate derives from the visit's disturbance; the note names the floor."""
    from hybrid.outcome import BRANICKY_TOLERANCE

    _, outcome = concrete_outcome(analysis(), plan_of(path), plant=plant)
    assert outcome.safe
    rises = [note for note in outcome.excused if note.startswith("Branicky: V_q1 rose")]
    assert rises and "certified floor delta" in rises[0]
    first = next(act for act in outcome.activations if act.mode == "q1")
    assert first.entry < 1e-6 and BRANICKY_TOLERANCE < first.floor <= analysis().level


def _tampered(name: str, mode: str, value) -> tuple:
    """The nominal run of ``name`` with ``V`` at the last tick of the first visit of ``mode`` set to
    ``value(entry V, floor)``, and the analysis's activation of that visit."""
    import dataclasses

    from hybrid.outcome import visits
    from verify.concrete import check_run
    from verify.run import nominal_run

    run = nominal_run(spec(), plan(name))
    act = next(a for a in check_run(analysis(), run).activations if a.mode == mode)
    visit = next(v for v in visits(run.times, run.initial, run.switches) if v["mode"] == mode)
    v = run.lyapunov.copy()
    v[visit["exit"] - 1] = value(float(v[visit["entry"]]), act.floor)
    return check_run(analysis(), dataclasses.replace(run, lyapunov=v)), act


@pytest.mark.parametrize("share, broken", [(0.9, False), (1.2, True)])
def test_a_rise_beyond_the_certified_floor_is_a_branicky_counterexample(share, broken):
    """On straight's q1 visit (entered at V ~ 5e-11): an exit with V^(1/2) = V_entry^(1/2) + 0.9 delta^(1/2)
    passes; 1.2 delta^(1/2) is a violation whose counterexample reports the floor (both far below the
    former constant tolerance 1e-6, which forgave them; the simulator's diagnostic flags neither, so
    there is no note)."""
    outcome, act = _tampered("straight", "q1", lambda v_in, floor: (math.sqrt(v_in) + share * math.sqrt(floor)) ** 2)
    assert 0.0 < act.floor and (math.sqrt(act.entry) + 1.2 * math.sqrt(act.floor)) ** 2 < 1e-6
    kinds = [v for v in outcome.violations if v.kind == "branicky"]
    assert bool(kinds) is broken
    if broken:
        assert kinds[0].mode == "q1" and f"certified floor delta = {act.floor:.4g}" in kinds[0].describe()
    assert not outcome.excused


def test_the_allowed_rise_is_the_triangle_inequality_of_the_p_norm():
    """Closed form: (sqrt(V_entry) + sqrt(delta))^2 - V_entry, and 0 without a floor."""
    from verify.branicky import allowed_rise

    assert allowed_rise(4e-6, 1e-6) == pytest.approx((2e-3 + 1e-3) ** 2 - 4e-6, rel=1e-8)
    assert allowed_rise(0.0, 2.5e-7) == pytest.approx(2.5e-7) and allowed_rise(3e-6, 0.0) == 0.0


def test_a_certified_floor_outside_the_settled_set_excuses_nothing():
    """A tolerance box 4 times smaller in every axis makes L 16 times smaller: via_points' q1 floor
    (0.71 L of the default box) then lies outside {V <= L}, and its rise is a Branicky violation."""
    from verify.penalties import Tolerance

    small = Tolerance(**{name: value / 4.0 for name, value in vars(Tolerance()).items()})
    result = check_trajectory(SPEC, TRAJECTORIES / "via_points.yaml", tolerance=small)
    bad = [v for v in result.violations if v.kind == "branicky"]
    assert result.verdict == UNSAFE and bad and bad[0].mode == "q1"
    assert "lies outside the settled set" in bad[0].describe() and "excuses nothing" in bad[0].describe()


def test_untaken_planner_events_are_unsafe(tmp_path):
    path = tmp_path / "stuck.yaml"
    path.write_text(spec_text({'guard: "beta_spread <= parallel_tol"': 'guard: "beta_spread <= -1.0"'}))
    result = check_trajectory(path, TRAJECTORIES / "straight.yaml")
    assert result.verdict == UNSAFE
    kinds = {v.kind for v in result.violations}
    assert {"untaken", "goal"} <= kinds
    untaken = next(v for v in result.violations if v.kind == "untaken")
    assert untaken.event == "start" and "never took the planner's start at t = 0.000 s" in untaken.describe()


def test_a_run_that_stops_off_the_goal_is_unsafe(tmp_path):
    path = tmp_path / "strict.yaml"
    path.write_text(spec_text({"goal_tolerance: {position: 0.05,": "goal_tolerance: {position: 1.0e-9,"}))
    result = check_trajectory(path, TRAJECTORIES / "straight.yaml")
    assert result.verdict == UNSAFE
    goal = next(v for v in result.violations if v.kind == "goal")
    assert "final position error" in goal.describe() and "tolerance 1e-09" in goal.describe()


def test_a_guard_decided_at_its_threshold_is_unknown(tmp_path):
    """At t = 0 the wheels are exactly parallel: beta_spread <= 0 is decided by rounding."""
    path = tmp_path / "edge.yaml"
    path.write_text(spec_text({'guard: "beta_spread <= parallel_tol"': 'guard: "beta_spread <= 0.0"'}))
    result = check_trajectory(path, TRAJECTORIES / "straight.yaml")
    assert result.verdict == UNKNOWN and result.exit_code == 3
    assert any("beta_spread <= 0.0" in n and "threshold" in n for n in result.notes)


def test_a_stop_mode_frozen_above_l_cannot_restart_safely(tmp_path):
    """q4 stops controlling the position far from its hold point to turn its wheels: V_q4 stays above
    L and the restart is UNSAFE whatever the rest; synthesis finds no duration. On sideways, whose stops
    turn the wheels a quarter turn (on stop_start the wheels already point along the next motion, and
    q4 keeps holding its pose: there is nothing to align)."""
    path = tmp_path / "align.yaml"
    path.write_text(patch_line(SPEC.read_text(), "modes.q4.controller", "controller: stop",
                               "controller: stop\n    settings: {align_speed: 0.5, align_position_tol: 0.5}"))
    assert check_trajectory(path, TRAJECTORIES / "stop_start.yaml", synthesize=False).verdict == SAFE
    result = check_trajectory(path, TRAJECTORIES / "sideways.yaml", synthesize=True)
    assert result.verdict == UNSAFE
    assert any(v.kind == "dwell" and v.event == "start" and v.mode == "q4" for v in result.violations)
    assert result.fix is not None and not result.fix.durations


def test_safe_verdict_states_what_it_covers():
    result = check_trajectory(SPEC, TRAJECTORIES / "straight.yaml")
    assert result.verdict == SAFE
    note = next(n for n in result.notes if n.startswith("SAFE covers"))
    worst = max(c.mu for c in analysis().sampled.values())
    for part in ("held for 1/50 s", "nominal kinematic plant", "actuator limits", f"{worst:.6g} L",
                 "1e-9", "no mass mismatch"):
        assert part in note, part
    unsafe = check_trajectory(SPEC, TRAJECTORIES / "early_stop.yaml", synthesize=False)
    assert not any(n.startswith("SAFE covers") for n in unsafe.notes)


def test_the_dynamic_plant_is_verified_on_request():
    result = check_trajectory(SPEC, TRAJECTORIES / "straight.yaml", plant="dynamic")
    assert result.verdict == SAFE
    assert "nominal dynamic plant" in next(n for n in result.notes if n.startswith("SAFE covers"))
    assert math.isfinite(result.level)


def test_a_plan_beyond_the_wheel_speed_limit_is_unsafe_with_its_fix():
    """20 m at 5 m/s with a 3 m/s wheel-speed limit: the first violation is the actuator's; the fix
    is the largest leg speed inside the limits, and it is SAFE."""
    from hybrid.plan.format import load_trajectory

    p = load_trajectory(BEYOND_LIMITS)
    result = check_trajectory(SPEC, p, synthesize=True)
    assert result.verdict == UNSAFE
    cex = result.counterexample
    assert cex.kind == "actuator" and cex.actuator == "wheel_speed" and cex.mode == "q1"
    assert cex.demanded > cex.allowed == spec().robot["limits"]["wheel_speed"]
    assert "robot.limits.wheel_speed" in cex.describe()
    speed = dict(result.fix.durations)["waypoints[1].speed"]
    assert 1.0 < speed < 3.0
    assert concrete_outcome(analysis(), p.with_durations({"waypoints[1].speed": speed}, within=False))[1].safe


@pytest.mark.parametrize("name, plant", [("via_points", "kinematic"), ("field_survey", "kinematic"),
                                         ("s_curve", "dynamic"), ("default", "dynamic")])
def test_each_visit_s_floor_is_disturbance_floor_of_its_errors(name, plant):
    """The check's floors (all visits of a mode at once, errors read as views of the run's block) against
    the reference definition on each visit's stacked errors; the same outcome from a run whose error rows
    are separate arrays (no block to view)."""
    import dataclasses

    from hybrid.outcome import visits
    from verify.branicky import visit_rows
    from verify.concrete import check_run
    from verify.run import nominal_run

    run = nominal_run(spec(), plan(name), plant=plant)
    outcome = check_run(analysis(), run)
    judged = 0
    for visit, act in zip(visits(run.times, run.initial, run.switches), outcome.activations, strict=True):
        a, b = visit["entry"], visit["exit"]
        if b is None:
            assert act.floor == 0.0
            continue
        x = np.array(run.errors[a:b], dtype=float)
        reference = analysis().sampled[act.mode].disturbance_floor(x)
        assert act.floor == pytest.approx(reference, rel=1e-12, abs=0.0)
        judged += reference > 0.0
    assert judged >= 2
    longest = max((v for v in visits(run.times, run.initial, run.switches) if v["exit"] is not None),
                  key=lambda v: v["exit"] - v["entry"])
    assert np.shares_memory(visit_rows(run.errors, longest["entry"], longest["exit"]), run.errors[longest["entry"]])
    copied = dataclasses.replace(run, errors=tuple(np.array(e) for e in run.errors))
    again = check_run(analysis(), copied)
    assert [a.floor for a in again.activations] == [a.floor for a in outcome.activations]
    assert np.array_equal(again.bounds, outcome.bounds) and again.violations == outcome.violations


def test_a_visit_s_errors_are_its_rows_view_or_copy():
    """visit_rows: a view of the block where the run's rows are consecutive rows of one block, else a stack;
    the same values either way."""
    from verify.branicky import visit_rows

    block = np.array(np.arange(40.0).reshape(10, 4))                 # owns its rows, as nominal_run's blocks
    block.setflags(write=False)
    rows = tuple(block)
    view = visit_rows(rows, 2, 7)
    assert np.shares_memory(view, block) and np.array_equal(view, block[2:7])
    mixed = rows[:5] + tuple(np.array(r) for r in rows[5:])          # the last rows in arrays of their own
    assert not np.shares_memory(visit_rows(mixed, 2, 7), block) and np.array_equal(visit_rows(mixed, 2, 7), block[2:7])
    tiled = rows * 2                                                  # a visit across the copies: not one block run
    assert np.array_equal(visit_rows(tiled, 8, 13), np.concatenate([block[8:], block[:3]]))
    assert visit_rows(rows, 4, 4).shape[0] == 0


def test_guards_near_their_threshold_are_noted_at_the_first_tick_per_transition():
    """_undecided against a per-decision brute force: default's run with beta1 set to its threshold B on one
    tick deep in q1's long group of decisions (and on a tick of a later group), every tried transition."""
    import dataclasses
    import re

    from automata.expressions import Call, Compare, Var
    from verify.concrete import _undecided
    from verify.margins import REACH, guard_margins
    from verify.run import nominal_run

    def thresholds(node):                       # the right sides of the comparisons abs(beta1) <op> number
        if isinstance(node, Compare):
            left = node.left
            if isinstance(left, Call) and left.args == (Var("beta1"),):
                yield node.right.value
        for child in getattr(node, "items", ()):
            yield from thresholds(child)

    run = nominal_run(spec(), plan("default"))
    decisions = list(run.decisions)
    q1 = [i for i, d in enumerate(decisions) if any(tr.source == "q1" for tr in d[1])]
    assert len(q1) > 200
    tried = decisions[q1[0]][1]
    threshold = next(value for tr in tried for value in thresholds(tr.guard.tree))
    picks = (q1[150], q1[-3])
    for k in picks:
        t, tried, valuation = decisions[k]
        decisions[k] = (t, tried, {**valuation, "beta1": float(threshold)})
    tampered = dataclasses.replace(run, decisions=tuple(decisions))
    first: dict[int, float] = {}
    for t, tried, valuation in tampered.decisions:
        for tr in tried:
            if tr.guard is None or tr.guard.tree is None or tr.index in first:
                continue
            margin = guard_margins(tr.guard.tree, {n: np.array([valuation[n]]) for n in tr.guard.variables}, 1)
            if margin[0] < REACH:
                first[tr.index] = t
    found = {int(re.search(r"of transition (\d+)", n).group(1)): float(re.search(r"at t = ([\d.]+) s", n).group(1))
             for n in _undecided(tampered)}
    assert found.keys() == first.keys() and len(found) >= 2
    assert all(abs(found[i] - first[i]) < 5e-4 for i in first)
    assert min(found.values()) == pytest.approx(decisions[picks[0]][0], abs=5e-4)
