"""The soundness corpus (tools/): generator, oracle, and a fast fixed-seed sample of verify + oracle."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest

from hybrid.plan.format import load_trajectory
from tools import oracle, plans
from tools.soundness import main, run_plan, tally

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs" / "field_robot.yaml"
EXAMPLES = ROOT / "specs" / "trajectories"
#: (seed, index) of the fast sample: plans today's verifier calls SAFE (so the sample can fail), and
#: an UNSAFE one with a fix (1, 298: beyond the wheel-speed limit; its fix, a longer leg time, is
#: re-checked and scanned for monotonicity). (1, 223) was the UNSAFE one, a stop too early after
#: the start line's step; q0 now starts along the trajectory and it is SAFE.
SAMPLE = ((1, 120), (1, 163), (1, 292), (1, 82), (1, 165), (1, 270), (1, 223), (1, 298))
#: Budget of the fast sample (s); it takes about a third of it.
SAMPLE_BUDGET = 20.0


@pytest.fixture(scope="module")
def corpus():
    """200 plans of master seed 3."""
    return plans.generate(3, 200)


def test_generator_is_deterministic():
    first, again = plans.generate(11, 6), plans.generate(11, 6)
    assert [p.yaml for p in first] == [p.yaml for p in again]
    assert plans.make_plan(11, 4) == first[4]
    assert plans.generate(12, 6)[4].yaml != first[4].yaml


def test_generated_plans_are_valid(corpus):
    for plan in corpus:
        loaded = load_trajectory(plan.yaml)
        assert loaded.name == plan.name and loaded.is_timed
        assert 2 <= len(loaded.waypoints) <= 12
    assert sum(plan.rejected for plan in corpus) == 0


def test_generator_covers_the_categories(corpus):
    seen = Counter(tag for plan in corpus for tag in plan.categories)
    assert set(seen) == set(plans.CATEGORIES)
    for tag in ("sharp_turn", "reversal", "crab", "short_leg", "long_leg", "fast", "beyond_limits", "rest",
                "zero_rest", "given_heading", "tangent_heading", "time_leg"):
        assert seen[tag] >= 10, (tag, seen[tag])


def test_generator_reads_the_speed_limit_and_spans_the_speeds(corpus):
    limit = plans.wheel_speed_limit(SPEC)
    assert limit == 3.0
    speeds = [leg.length / leg.cruise.lo for plan in corpus for leg in load_trajectory(plan.yaml).legs]
    assert min(speeds) < 0.15 and max(speeds) > 4.5 and max(speeds) <= plans.MAX_SPEED * 1.01


def test_settled_level_is_recomputed(spec):
    # the box of docs/verification.md §2; q1's heading-rate coordinate is the tightest
    assert oracle.settled_level(spec) == pytest.approx(4.998651973174262e-4, rel=1e-9)
    wider = dict(oracle.TOLERANCE, position=0.1, speed=0.1, heading=0.1, heading_rate=0.1)
    assert oracle.settled_level(spec, wider) == pytest.approx(4 * oracle.settled_level(spec))


def test_oracle_does_not_import_verify():
    code = ("import sys\n"
            "from automata import load_spec\n"
            "from hybrid.plan.format import load_trajectory\n"
            "from tools import oracle, plans\n"
            "spec = load_spec('specs/field_robot.yaml')\n"
            "verdict = oracle.check(spec, load_trajectory('specs/trajectories/stop_start.yaml'))\n"
            "verdict = oracle.check(spec, load_trajectory(plans.make_plan(1, 0).yaml), plant='dynamic')\n"
            "print(sorted(m for m in sys.modules if m == 'verify' or m.startswith('verify.')))\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_oracle_flags_the_early_stop_example(spec):
    verdict = oracle.check(spec, load_trajectory(EXAMPLES / "early_stop.yaml"))
    assert not verdict.ok
    assert any(f.startswith("V above L at stop t=4.000") for f in verdict.findings), verdict.findings
    assert verdict.claim_findings == verdict.findings
    assert verdict.switch_ticks == ((0, "q4", "q0"), (26, "q0", "q3"), (43, "q3", "q1"), (200, "q1", "q4"))


def test_oracle_judges_branicky_up_to_the_floor_it_recomputes(spec):
    """The oracle's floor (errors rebuilt from the trace, Phi from the augmented exponential) agrees
    with the verifier's (the runtime's errors, Phi in closed form) on arcstop's first q1 visit, whose
    rise beyond the simulator's 1e-6 it excuses; raised to twice the floor's root, it is a finding."""
    from hybrid.plan.reference import Reference
    from hybrid.sim.simulator import simulate
    from verify.check import analysis_for
    from verify.timed import concrete_outcome

    arcstop = load_trajectory(ROOT / "tests" / "data" / "soundness" / "arcstop.yaml")
    sim = simulate(spec, arcstop, progress=False)
    assert not sim.branicky_ok and oracle.judge(spec, arcstop, sim).ok
    _, outcome = concrete_outcome(analysis_for(spec), arcstop)
    act = next(a for a in outcome.activations if a.mode == "q1")
    runs = sim.visits()
    index = next(i for i, v in enumerate(runs) if v["mode"] == "q1")
    visit = runs[index]
    ticks = [v["entry"] for v in runs]
    rebuilt = oracle._visit_values(spec, arcstop, Reference.of(arcstop), sim.trace, ticks, [v["mode"] for v in runs])
    x = rebuilt[1][index][:visit["exit"] - visit["entry"]]
    period = float(sim.trace["t"][1] - sim.trace["t"][0])
    assert oracle.disturbance_floor(spec.automaton.modes["q1"].design, period, x) == pytest.approx(act.floor, rel=1e-3)
    tampered = dict(sim.trace, V=sim.trace["V"].copy())          # V_q1 at the visit's exit: 2 floors up
    tampered["V"][visit["exit"] - 1] = (math.sqrt(tampered["V"][visit["entry"]]) + 2.0 * math.sqrt(act.floor)) ** 2
    finding = oracle.judge(spec, arcstop, dataclasses.replace(sim, trace=tampered)).findings
    assert any(f.startswith("Branicky broken in q1") and "certified floor" in f for f in finding), finding


def test_oracle_passes_the_stop_start_example(spec):
    """q4 tracks the reference into the waypoint: a stop with zero rest and a start keep V below L."""
    verdict = oracle.check(spec, load_trajectory(EXAMPLES / "stop_start.yaml"))
    assert verdict.ok, verdict.findings
    assert verdict.switch_ticks[:4] == ((0, "q4", "q0"), (25, "q0", "q1"), (400, "q1", "q4"), (500, "q4", "q0"))


@pytest.mark.parametrize("name", ["straight", "s_curve", "sideways"])
def test_oracle_passes_safe_examples_and_its_V_agrees_with_the_trace(spec, name):
    verdict = oracle.check(spec, load_trajectory(EXAMPLES / f"{name}.yaml"))
    assert verdict.ok, verdict.findings
    assert not any("recorded V differs" in line for line in verdict.info)


def test_oracle_reports_saturation_as_info(spec):
    verdict = oracle.check(spec, load_trajectory(EXAMPLES / "sideways.yaml"))
    assert any(line.startswith("info: steering rate at its limit") for line in verdict.info)


def test_fast_sample_has_no_contradicted_safe(spec):
    clock = time.perf_counter()
    records = [run_plan((str(SPEC), ["kinematic"], plans.make_plan(seed, index))) for seed, index in SAMPLE]
    counts = tally(records, ["kinematic"])
    elapsed = time.perf_counter() - clock
    verdicts = counts["plants"]["kinematic"]
    assert verdicts.get("SAFE", 0) >= 4 and verdicts.get("UNSAFE", 0) >= 1, verdicts  # SAFE ones can fail
    assert counts["contradicted"] == [], counts["contradicted"]
    assert counts["crashes"] == [] and counts["located_errors"] == []
    assert verdicts.get("fixes", 0) >= 1
    assert elapsed < SAMPLE_BUDGET, f"the fast sample took {elapsed:.1f} s"


def test_script_writes_counts_and_records(tmp_path, capsys):
    out = tmp_path / "corpus.json"
    status = main(["--count", "1", "--seed", "1", "--jobs", "1", "--json", str(out)])
    data = json.loads(out.read_text())
    assert status in (0, 1)
    assert [r["index"] for r in data["records"]] == [0]
    assert data["counts"]["plans"] == 1
    assert "soundness corpus: 1 plans" in capsys.readouterr().out


def _record(index, verdict, *, ok=True, claim=(), info=(), predicted=((0, "q4", "q0"),), simulated=((0, "q4", "q0"),),
            fix=None, failures=()):
    findings = list(claim) + ([] if ok or claim else ["not completed (at rest): final error 0 m, 0.1 rad"])
    entry = {"verdict": verdict, "switches": [list(s) for s in predicted], "notes": []}
    if fix is not None:
        entry["fix"] = dict({"durations": {"waypoints[1].stop": 2.0}, "fixed": "SAFE", "fix_findings": {},
                             "unsafe_scales": [], "invalid": None}, **fix)
    return {"name": f"corpus-9-{index}", "seed": 9, "index": index, "categories": [], "rejected": 0,
            "failures": list(failures), "verify": {"any": entry},
            "oracle": {"kinematic": {"ok": ok, "findings": findings, "claim": list(claim), "info": list(info),
                                     "switches": [list(s) for s in simulated]}}}


def test_tally_counts_each_kind():
    claim = ["V above L at start t=1.000 (raised): V_q4 = 1e-3 = 2 L"]
    records = [
        _record(0, "SAFE"),
        _record(1, "SAFE", ok=False, claim=claim, info=["info: wheel speed at its limit 3 on 2 ticks from t=1"]),
        _record(2, "SAFE", ok=False),
        _record(3, "UNSAFE", simulated=((1, "q4", "q0"),), fix={"unsafe_scales": [1.1]}),
        _record(4, "UNSAFE", predicted=((0, "q4", "q1"),), fix={"invalid": "waypoints[2].speed: -1 is not valid"}),
        _record(5, "UNSAFE", fix={"fix_findings": {"kinematic": {"findings": claim, "claim": claim, "info": []}}},
                failures=[{"stage": "verify", "plant": None, "located": False, "error": "KeyError: 'x'"}]),
    ]
    counts = tally(records, ["kinematic"])
    row = counts["plants"]["kinematic"]
    assert (row["SAFE"], row["UNSAFE"], row.get("UNKNOWN", 0)) == (3, 3, 0)
    assert [c["index"] for c in counts["contradicted"]] == [1, 2]
    assert (row["on_claim"], row["on_claim_unsat"]) == (1, 0)
    assert (row["mismatches"], row["mode_mismatches"]) == (2, 1)
    assert (row["fixes"], row["invalid_fix"], row["non_monotone"]) == (3, 1, 1)
    assert (row["fix_on_claim"], row["fix_on_claim_unsat"]) == (1, 1)
    assert [c["index"] for c in counts["crashes"]] == [5] and counts["located_errors"] == []
    assert [c["index"] for c in counts["invalid_fixes"]] == [4]


def test_tally_and_report_count_the_synthesis_budget_used():
    from tools.soundness import report

    records = [_record(0, "SAFE"), _record(1, "UNSAFE", fix={}), _record(2, "UNSAFE"), _record(3, "UNSAFE")]
    uses = {1: (30, 9000, 1.5, False), 2: (80, 70000, 4.0, False), 3: (2, 100, 0.1, True)}
    for index, (runs, ticks, seconds, spent) in uses.items():
        records[index]["verify"]["any"]["synthesis"] = {"runs": runs, "ticks": ticks, "seconds": seconds,
                                                        "spent": spent, "note": ""}
    counts = tally(records, ["kinematic"])
    row, used = counts["plants"]["kinematic"], counts["synthesis"]["kinematic"]
    assert (row["synthesized"], row["budget_spent"], row["fixes"]) == (3, 1, 1)
    assert used["most_ticks"] == {"ticks": 70000, "seed": 9, "index": 2}
    assert used["most_runs"]["runs"] == 80 and used["slowest"]["seconds"] == 4.0
    assert ("synthesis (kinematic): 3 searches, budget spent on 1; at most 70000 ticks (seed 9 index 2), 80 runs "
            "(seed 9 index 2), 4.0 s (seed 9 index 2)") in report(counts, ["kinematic"], 9, 1.0)
