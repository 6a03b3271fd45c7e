"""The soundness corpus: the verifier and the oracle over random valid plans.

``python -m tools.soundness --count 300 --seed 1 --plant kinematic|dynamic|both [--jobs N]
[--synthesis-budget N] [--json out.json]``

For each plan of :func:`tools.plans.generate` it calls
``verify.check_trajectory(spec, plan, synthesize=True)`` (with ``plant=`` on
each requested plant if the function takes that keyword, else once) and
:func:`tools.oracle.check` on each requested plant, and counts:

* the verdicts SAFE / UNSAFE / UNKNOWN;
* **contradicted**: SAFE but the oracle has a finding (must be 0; each is
  listed with its seed, index and finding); ``on_claim`` counts those with a
  finding on what SAFE claims itself (:attr:`tools.oracle.OracleVerdict.claim_findings`:
  ``V`` above ``L`` at a reference change, an untaken event, Branicky), not
  only on the goal (completion, final pose); ``on_claim_unsat`` those of a
  run without actuator saturation (the oracle's ``info``), i.e. inside what
  SAFE assumes (docs/verification.md §6: no saturation);
* **crashes**: an exception other than the project's located errors
  (:class:`automata.errors.HybridctlError`), listed; located errors are
  counted apart (the generator's plans are valid, so they are suspect too);
* **schedule mismatches**: the verifier's predicted switches
  (``VerificationResult.trace``: time, source, target, as control ticks)
  against the simulated ones; ``mode_mismatches`` counts those whose mode
  sequence differs, not only a tick;
* **fixes** of UNSAFE plans (``VerificationResult.fix``; ``invalid_fix``: a
  fix that is no valid plan, such as a negative speed): the fixed plan
  re-verified (``fix_not_safe``) and, when SAFE, judged by the oracle
  (``fix_contra``, ``fix_on_claim``, ``fix_on_claim_unsat`` as above); then
  every changed duration scaled by ``1 + 0.05 k``, ``k = 1..8`` (a changed
  speed divided by it: a longer leg) and re-verified: **non-monotone** when
  one of them is UNSAFE again above the synthesized minimum;
* the **synthesis** of each UNSAFE plan (``--synthesis-budget``: its budget,
  default the verifier's): the searches, those whose budget was spent
  (``budget_spent``), and the plans that used the most control ticks, trial
  runs and seconds (the measure the default budget is chosen from).

A run of 60 plans takes about 11 minutes on one worker of a loaded two-core
machine (the synthesis of a few long plans dominates: up to 70 s each); the
tests run a fixed-seed sample.

The exit status is 1 when a SAFE plan is contradicted or anything crashed, else 0.
"""

from __future__ import annotations

import argparse
import inspect
import json
import os
import sys
import time
import traceback
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path

from automata.errors import HybridctlError
from hybrid.plan.format import load_trajectory
from hybrid.settings import settings_of
from tools import oracle
from tools.plans import DEFAULT_SPEC, generate

__all__ = ["run_plan", "run_corpus", "tally", "main", "SCALES"]

#: Factors of the monotonicity scan.
SCALES = tuple(1.0 + 0.05 * k for k in range(1, 9))
_SPECS: dict[str, object] = {}


def _spec(path: str):
    if path not in _SPECS:
        from automata import load_spec

        _SPECS[path] = load_spec(path)
    return _SPECS[path]


def _verify(spec, plan, plant: str | None, *, synthesize: bool = True, budget: int | None = None):
    """``check_trajectory``; ``plant=`` only when not None (see :func:`_takes_plant`), ``synthesis_budget=``
    only when ``budget`` is not None (the verifier's default otherwise)."""
    from verify import check_trajectory

    extra = {} if plant is None else {"plant": plant}
    if budget is not None:
        extra["synthesis_budget"] = budget
    return check_trajectory(spec, plan, synthesize=synthesize, **extra)


def _takes_plant() -> bool:
    from verify import check_trajectory

    return "plant" in inspect.signature(check_trajectory).parameters


def _failure(stage: str, plant: str | None, exc: BaseException) -> dict:
    return {"stage": stage, "plant": plant, "located": isinstance(exc, HybridctlError),
            "error": f"{type(exc).__name__}: {exc}",
            "where": "".join(traceback.format_tb(exc.__traceback__)[-2:]).strip()}


def _predicted(result, dt: float) -> list[tuple[int, str, str]] | None:
    steps = getattr(result, "trace", None)
    if steps is None:
        return None
    out = []
    for step in steps:
        when, source, target = (getattr(step, key, None) for key in ("time", "source", "target"))
        if when is None or source is None or target is None:
            return None
        out.append((round(float(when) / dt), str(source), str(target)))
    return out


def _scaled(plan, durations: dict[str, float], factor: float):
    values = {key: value / factor if key.endswith(".speed") else value * factor
              for key, value in durations.items()}
    return plan.with_durations(values, within=False)


def _scan_fix(spec, plan, result, plant: str | None, plants: list[str], failures: list[dict]) -> dict | None:
    """Re-verify and judge the synthesized fix, then the scaled fixes (see the module notes)."""
    fix = getattr(result, "fix", None)
    durations = dict(getattr(fix, "durations", ()) or ())
    if not durations:
        return None
    out = {"durations": durations, "fixed": None, "fix_findings": {}, "unsafe_scales": [], "invalid": None}
    try:
        fixed = _scaled(plan, durations, 1.0)
    except ValueError as exc:  # the fix itself is no valid plan (a negative speed, say)
        out["invalid"] = str(exc)
        return out
    try:
        out["fixed"] = getattr(_verify(spec, fixed, plant, synthesize=False), "verdict", None)
        if out["fixed"] == "SAFE":
            for name in plants if plant is None else [plant]:
                verdict = oracle.check(spec, fixed, plant=name)
                if not verdict.ok:
                    out["fix_findings"][name] = {"findings": list(verdict.findings),
                                                 "claim": list(verdict.claim_findings), "info": list(verdict.info)}
        for factor in SCALES:
            scaled = _verify(spec, _scaled(plan, durations, factor), plant, synthesize=False)
            if getattr(scaled, "verdict", None) == "UNSAFE":
                out["unsafe_scales"].append(round(factor, 2))
    except Exception as exc:  # noqa: BLE001 - every failure is counted, located or not
        failures.append(_failure("fix", plant, exc))
    return out


def _synthesis(result) -> dict | None:
    """What the synthesis of an UNSAFE verdict used: trial runs, control ticks, seconds, and whether its
    budget was spent."""
    fix = getattr(result, "fix", None)
    if fix is None:
        return None
    seconds = dict(getattr(result, "timings", ())).get("synthesis")
    return {"runs": getattr(fix, "runs", None), "ticks": getattr(fix, "ticks", None), "seconds": seconds,
            "spent": "control ticks spent after" in fix.note, "note": fix.note}


def run_plan(job: tuple, budget: int | None = None) -> dict:
    """Verify and judge one plan: ``job = (spec_path, plants, plan)`` with a :class:`tools.plans.Plan`;
    ``budget``: the synthesis budget (control ticks; None: the verifier's default)."""
    spec_path, plants, item = job
    clock = time.perf_counter()
    spec = _spec(spec_path)
    record = {"name": item.name, "seed": item.seed, "index": item.index, "categories": list(item.categories),
              "rejected": item.rejected, "verify": {}, "oracle": {}, "failures": []}
    failures = record["failures"]
    try:
        plan = load_trajectory(item.yaml)
    except Exception as exc:  # noqa: BLE001
        failures.append(_failure("load", None, exc))
        return record
    dt = settings_of(spec).simulation.control_period
    for plant in plants if _takes_plant() else [None]:
        key = plant or "any"
        try:
            result = _verify(spec, plan, plant, budget=budget)
        except Exception as exc:  # noqa: BLE001
            failures.append(_failure("verify", plant, exc))
            continue
        entry = {"verdict": getattr(result, "verdict", None), "switches": _predicted(result, dt),
                 "notes": [str(note) for note in getattr(result, "notes", ())]}
        counter = getattr(result, "counterexample", None)
        entry["counterexample"] = counter.describe() if hasattr(counter, "describe") else None
        if entry["verdict"] == "UNSAFE":
            entry["synthesis"] = _synthesis(result)
            entry["fix"] = _scan_fix(spec, plan, result, plant, plants, failures)
        record["verify"][key] = entry
    for plant in plants:
        try:
            verdict = oracle.check(spec, plan, plant=plant)
        except Exception as exc:  # noqa: BLE001
            failures.append(_failure("oracle", plant, exc))
            continue
        record["oracle"][plant] = {"ok": verdict.ok, "findings": list(verdict.findings),
                                   "claim": list(verdict.claim_findings), "info": list(verdict.info),
                                   "switches": [list(s) for s in verdict.switch_ticks]}
    record["seconds"] = time.perf_counter() - clock
    return record


def run_corpus(seed: int, count: int, plants: list[str], *, jobs: int | None = None,
               spec: str | Path = DEFAULT_SPEC, budget: int | None = None) -> list[dict]:
    """The records of :func:`run_plan` for ``generate(seed, count)``, in order (``budget``: the synthesis
    budget)."""
    jobs_list = [(str(spec), plants, item) for item in generate(seed, count, spec=spec)]
    workers = jobs or os.cpu_count() or 1
    one = partial(run_plan, budget=budget)
    if workers == 1:
        return _progress(map(one, jobs_list), count)
    with ProcessPoolExecutor(max_workers=workers) as pool:
        return _progress(pool.map(one, jobs_list, chunksize=1), count)


def _progress(records, count: int) -> list[dict]:
    """Collect the records, with a counter on stderr when it is a terminal."""
    out, shown = [], sys.stderr.isatty()
    for record in records:
        out.append(record)
        if shown:
            sys.stderr.write(f"\r{len(out)}/{count} plans")
            sys.stderr.flush()
    if shown:
        sys.stderr.write("\n")
    return out


def tally(records: list[dict], plants: list[str]) -> dict:
    """Counts per plant, and the listed contradictions, crashes and non-monotone fixes."""
    out = {"plans": len(records), "rejected_drafts": sum(r["rejected"] for r in records), "plants": {},
           "synthesis": {}, "crashes": [], "located_errors": [], "contradicted": [], "fix_contradicted": [],
           "invalid_fixes": [], "non_monotone": []}
    for record in records:
        for failure in record["failures"]:
            listed = dict(failure, seed=record["seed"], index=record["index"])
            out["located_errors" if failure["located"] else "crashes"].append(listed)
    for plant in plants:
        counts = Counter()
        used = out["synthesis"][plant] = {"most_ticks": None, "most_runs": None, "slowest": None}
        for record in records:
            entry = record["verify"].get(plant) or record["verify"].get("any")
            judged = record["oracle"].get(plant)
            if entry is None:
                continue
            counts[entry["verdict"]] += 1
            if judged is None:
                continue
            counts["oracle_fail"] += not judged["ok"]
            tag = {"seed": record["seed"], "index": record["index"], "plant": plant}
            if entry["verdict"] == "SAFE" and not judged["ok"]:
                counts["on_claim"] += bool(judged["claim"])
                counts["on_claim_unsat"] += bool(judged["claim"]) and not _saturated(judged["info"])
                out["contradicted"].append(dict(tag, findings=judged["findings"], info=judged["info"]))
            predicted = None if entry["switches"] is None else [tuple(s) for s in entry["switches"]]
            simulated = [tuple(s) for s in judged["switches"]]
            if predicted is not None and predicted != simulated:
                counts["mismatches"] += 1
                counts["mode_mismatches"] += [s[1:] for s in predicted] != [s[1:] for s in simulated]
            _use(used, counts, entry.get("synthesis"), record)
            fix = entry.get("fix")
            if fix is None:
                continue
            counts["fixes"] += 1
            if fix["invalid"] is not None:
                counts["invalid_fix"] += 1
                if plant == plants[0] or "any" not in record["verify"]:
                    out["invalid_fixes"].append(dict(tag, durations=fix["durations"], error=fix["invalid"]))
                continue
            counts["fix_not_safe"] += fix["fixed"] != "SAFE"
            counts["non_monotone"] += bool(fix["unsafe_scales"])
            judged_fix = fix["fix_findings"].get(plant)
            if judged_fix is not None:
                counts["fix_on_claim"] += bool(judged_fix["claim"])
                counts["fix_on_claim_unsat"] += bool(judged_fix["claim"]) and not _saturated(judged_fix["info"])
                out["fix_contradicted"].append(dict(tag, durations=fix["durations"], **judged_fix))
            if fix["unsafe_scales"] and (plant == plants[0] or "any" not in record["verify"]):
                out["non_monotone"].append(dict(tag, durations=fix["durations"], scales=fix["unsafe_scales"]))
        out["plants"][plant] = dict(counts)
    return out


#: What :func:`report` shows of the synthesis: the key in ``tally``'s ``synthesis``, the field, its format, its unit.
_USED = (("most_ticks", "ticks", "d", "ticks"), ("most_runs", "runs", "d", "runs"), ("slowest", "seconds", ".1f", "s"))


def _use(used: dict, counts: Counter, synthesis: dict | None, record: dict) -> None:
    """Count a synthesis (``budget_spent`` when its budget ran out) and keep the plans that used the most
    ticks, runs and seconds."""
    if not synthesis:
        return
    counts["synthesized"] += 1
    counts["budget_spent"] += bool(synthesis["spent"])
    for key, field, _, _ in _USED:
        if synthesis.get(field) is not None and (used[key] is None or synthesis[field] > used[key][field]):
            used[key] = {field: synthesis[field], "seed": record["seed"], "index": record["index"]}


def _saturated(info: list[str]) -> bool:
    return any("at its limit" in line for line in info)


def report(counts: dict, plants: list[str], seed: int, seconds: float) -> str:
    """The compact table of :func:`tally`."""
    columns = ("SAFE", "UNSAFE", "UNKNOWN", "contradicted", "on_claim", "on_claim_unsat", "oracle_fail",
               "mismatches", "mode_mismatches", "fixes", "invalid_fix", "fix_not_safe", "fix_contra", "fix_on_claim",
               "fix_on_claim_unsat", "non_monotone")
    lines = [f"soundness corpus: {counts['plans']} plans, seed {seed}, {seconds:.1f} s, "
             f"{counts['rejected_drafts']} drafts refused by the loader",
             f"{'plant':<10}" + "".join(f"{c:>{len(c) + 2}}" for c in columns)]
    for plant in plants:
        row = dict(counts["plants"][plant])
        row["contradicted"] = sum(1 for c in counts["contradicted"] if c["plant"] == plant)
        row["fix_contra"] = sum(1 for c in counts["fix_contradicted"] if c["plant"] == plant)
        lines.append(f"{plant:<10}" + "".join(f"{row.get(c, 0):>{len(c) + 2}}" for c in columns))
    for plant in plants:
        used, searches = counts["synthesis"].get(plant, {}), counts["plants"][plant].get("synthesized", 0)
        if searches:
            most = [f"{used[key][field]:{form}} {unit} (seed {used[key]['seed']} index {used[key]['index']})"
                    for key, field, form, unit in _USED if used.get(key)]
            lines.append(f"synthesis ({plant}): {searches} searches, budget spent on "
                         f"{counts['plants'][plant].get('budget_spent', 0)}; at most " + ", ".join(most))
    lines.append(f"crashes {len(counts['crashes'])}, located errors {len(counts['located_errors'])}; "
                 "on_claim: a finding on V at a reference change, an untaken event or Branicky (not only the goal); "
                 "_unsat: on a run without actuator saturation (inside the verifier's assumptions)")
    for label in ("contradicted", "fix_contradicted", "crashes", "located_errors", "invalid_fixes", "non_monotone"):
        for item in counts[label]:
            what = item.get("findings") or item.get("error") or item.get("scales")
            if isinstance(what, list) and len(what) > 3:
                what = what[:3] + [f"(+{len(what) - 3} more)"]
            where = item.get("plant") or item.get("stage")
            lines.append(f"  {label}: seed {item['seed']} index {item['index']} ({where}): {what}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """The command line (see the module notes)."""
    parser = argparse.ArgumentParser(prog="python -m tools.soundness", description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--plant", choices=("kinematic", "dynamic", "both"), default="kinematic")
    parser.add_argument("--jobs", type=int, default=None, help="worker processes (default: os.cpu_count())")
    parser.add_argument("--spec", default=str(DEFAULT_SPEC))
    parser.add_argument("--synthesis-budget", type=int, default=None, metavar="N",
                        help="control ticks each synthesis may run (default: the verifier's)")
    parser.add_argument("--json", dest="json_path", default=None, help="write counts and records here")
    args = parser.parse_args(argv)
    plants = ["kinematic", "dynamic"] if args.plant == "both" else [args.plant]
    clock = time.perf_counter()
    records = run_corpus(args.seed, args.count, plants, jobs=args.jobs, spec=args.spec,
                         budget=args.synthesis_budget)
    seconds = time.perf_counter() - clock
    counts = tally(records, plants)
    print(report(counts, plants, args.seed, seconds))
    if args.json_path:
        payload = {"seed": args.seed, "count": args.count, "plants": plants, "seconds": seconds,
                   "counts": counts, "records": records}
        Path(args.json_path).write_text(json.dumps(payload, indent=1, default=str), encoding="utf-8")
    return 1 if counts["contradicted"] or counts["crashes"] else 0


if __name__ == "__main__":
    sys.exit(main())
