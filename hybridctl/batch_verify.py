"""``hybridctl verify PLAN PLAN ...``: many plans (files, directories, globs) on the campaign executors.

A batch is any ``verify`` with more than one TRAJECTORY, or one that is a
directory (its ``*.yaml`` and ``*.yml`` files; a directory named like a plan,
``x.yaml``, stays a bad plan file as for a single plan) or a glob pattern
(``plans/**/*.yaml``) that names no file.
Each plan is checked by :func:`verify.check.check_trajectory` on a worker
(local processes by default, ``--executor dask`` or ``--scheduler``: see
:mod:`hybrid.campaign.executors`; a remote cluster reads the files at the same
paths). Output: on stdout one JSON line per plan, in the order the plans were
given — ``plan``, ``verdict`` (SAFE, UNSAFE, UNKNOWN, or INVALID for a file
that cannot be read or checked, with its located ``error``), ``exit_code``,
``method``, ``seconds``, and an UNSAFE plan's ``counterexample`` and synthesized ``fix`` (unless
``--no-fix``; with the synthesis budget it used) — then one line ``{"summary": ...}`` (counts by
verdict, the slowest plans); on stderr the summary as text.

Exit status, the worst verdict: 2 if any plan is invalid, else 3 if any is
UNKNOWN, else 1 if any is UNSAFE, else 0.
"""

from __future__ import annotations

import argparse
import glob
import json
import sys
import time
from pathlib import Path

__all__ = ["is_batch", "expand", "run_batch", "verify_chunk", "exit_status", "SINGLE_ONLY"]

_GLOB = set("*?[")
#: Options of the single-plan ``verify`` a batch refuses.
SINGLE_ONLY = ("explain", "replay", "composition")
#: How many of the slowest plans the summary lists.
SLOWEST = 5


def is_batch(values: list[str]) -> bool:
    """Whether the TRAJECTORY arguments ask for a batch."""
    if len(values) != 1:
        return True
    path = Path(values[0])
    return _folder(path) or (not path.exists() and bool(_GLOB & set(values[0])))


def _folder(path: Path) -> bool:
    """A directory of plans (one named like a plan file, ``x.yaml``, is a bad plan, as for one plan)."""
    return path.is_dir() and path.suffix not in (".yaml", ".yml")


def expand(values: list[str]) -> list[str]:
    """The plans named by files, embedded names, directories and globs, in order (duplicates once).

    Raises
    ------
    VerificationError
        A directory without plans, or a pattern matching nothing (located at ``TRAJECTORY``).
    """
    from verify.errors import VerificationError

    out: list[str] = []
    for value in values:
        path = Path(value)
        if _folder(path):
            found = sorted(str(p) for p in path.iterdir() if p.suffix in (".yaml", ".yml") and p.is_file())
            if not found:
                raise VerificationError(f"found no .yaml or .yml plans in the directory {value!r}; "
                                        "expected at least one", where="TRAJECTORY")
        elif not path.exists() and _GLOB & set(value):
            found = sorted(p for p in glob.glob(value, recursive=True) if Path(p).is_file())
            if not found:
                raise VerificationError(f"found no file matching the pattern {value!r}; expected at least one",
                                        where="TRAJECTORY")
        else:
            found = [value]
        out += [p for p in found if p not in out]
    return out


_SPECS: dict = {}


def _spec(path: str | None):
    if path not in _SPECS:
        from hybridctl.arguments import spec_argument

        _SPECS.clear()
        _SPECS[path] = spec_argument(path)
    return _SPECS[path]


def verify_chunk(job: dict, plans: list[str]) -> list[dict]:
    """One line per plan of ``plans`` (a worker's task); ``job`` holds the spec path and the options."""
    from automata.errors import HybridctlError
    from hybridctl.resources import trajectory_argument
    from verify.check import check_trajectory

    lines = []
    for plan in plans:
        clock = time.perf_counter()
        try:
            result = check_trajectory(_spec(job["spec"]), trajectory_argument(plan), symbolic=job["symbolic"],
                                      synthesize=job["synthesize"], timeout=job["timeout"], plant=job["plant"],
                                      **job["options"])
        except HybridctlError as exc:
            lines.append({"plan": plan, "verdict": "INVALID", "exit_code": 2, "error": str(exc),
                          "seconds": time.perf_counter() - clock})
            continue
        line = {"plan": plan, "verdict": result.verdict, "exit_code": result.exit_code, "method": result.method,
                "seconds": time.perf_counter() - clock}
        data = result.to_dict()
        line.update({key: data[key] for key in ("counterexample", "fix") if data[key] is not None})
        lines.append(line)
    return lines


def exit_status(lines: list[dict]) -> int:
    """The worst verdict: 2 invalid > 3 UNKNOWN > 1 UNSAFE > 0 SAFE."""
    codes = {line["exit_code"] for line in lines}
    for code in (2, 3, 1):
        if code in codes:
            return code
    return 0


def summary(lines: list[dict], wall: float) -> dict:
    """Counts by verdict, the slowest plans, and the batch's wall time."""
    counts: dict[str, int] = {}
    for line in lines:
        counts[line["verdict"]] = counts.get(line["verdict"], 0) + 1
    slowest = sorted(lines, key=lambda line: -line["seconds"])[:SLOWEST]
    return {"plans": len(lines), "verdicts": counts, "exit_code": exit_status(lines), "wall_s": wall,
            "slowest": [{"plan": line["plan"], "seconds": line["seconds"], "verdict": line["verdict"]}
                        for line in slowest]}


def run_batch(args: argparse.Namespace, values: list[str]) -> int:
    """Run a batch ``verify``; return the exit status."""
    from hybrid.campaign.executors import chunked, default_workers, execute
    from verify.errors import VerificationError

    for name in SINGLE_ONLY:
        if getattr(args, name, None):
            raise VerificationError(f"found --{name} with a batch of plans; expected one plan (--{name} "
                                    "checks one)",
                                    where=f"--{name}")
    from hybridctl.arguments import check_options

    _spec(args.spec)  # an invalid spec: exit 2 before any plan runs
    plans = expand(values)
    job = {"spec": args.spec, "symbolic": args.symbolic, "synthesize": not args.no_fix, "timeout": args.timeout,
           "plant": args.plant, "options": check_options(args)}
    workers = default_workers() if args.workers is None else args.workers
    clock = time.perf_counter()
    order = {plan: k for k, plan in enumerate(plans)}
    lines: list[dict | None] = [None] * len(plans)
    shown = 0
    for _, chunk in execute(verify_chunk, job, chunked(plans, workers, per_worker=4, largest=4),
                            executor=args.executor, workers=workers, scheduler=args.scheduler):
        for line in chunk:
            lines[order[line["plan"]]] = line
        while shown < len(lines) and lines[shown] is not None:
            print(json.dumps(lines[shown]), flush=True)
            shown += 1
    done = [line for line in lines if line is not None]
    result = summary(done, time.perf_counter() - clock)
    print(json.dumps({"summary": result}), flush=True)
    counts = ", ".join(f"{n} {verdict}" for verdict, n in sorted(result["verdicts"].items()))
    print(f"verified {result['plans']} plans in {result['wall_s']:.2f} s: {counts}; exit status {result['exit_code']}",
          file=sys.stderr)
    for line in result["slowest"]:
        print(f"  {line['seconds']:8.3f} s  {line['verdict']:<8} {line['plan']}", file=sys.stderr)
    return result["exit_code"]
