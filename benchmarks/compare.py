"""The interpreted and the compiled tick path side by side.

``python benchmarks/compare.py [--rounds N] [NAME-FILTER ...]``

Runs ``benchmarks/run.py --json`` on this source tree (interpreted) and with
``--installed`` (the installed package, tick path compiled: ``pip install .``)
in alternating order, ``--rounds`` times each (default 2), each in a process of
its own, so both see the same machine. Prints per benchmark the median of the
round medians of both, their ratio (interpreted / compiled: the speed-up) and
the compiled build against the budget. Exits 1 if a compiled median is over
its budget, 2 when the installed package is missing or built from other sources.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from harness import seconds_text  # noqa: E402

VARIANTS = {"interpreted": [], "compiled": ["--installed"]}


def _rows(flags: list[str], names: list[str]) -> dict[str, dict]:
    done = subprocess.run([sys.executable, str(HERE / "run.py"), "--json", *flags, *names],
                          capture_output=True, text=True)
    if done.returncode not in (0, 1):
        sys.stderr.write(done.stderr)
        raise SystemExit(2)
    return {row["name"]: row for row in json.loads(done.stdout)}


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python benchmarks/compare.py", description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=2, help="runs of each variant (default 2)")
    parser.add_argument("names", nargs="*", help="only benchmarks whose name contains one of these")
    args = parser.parse_args(argv)
    medians: dict[str, dict[str, list[float]]] = {}
    budgets: dict[str, float] = {}
    for k in range(args.rounds):
        order = list(VARIANTS) if k % 2 == 0 else list(reversed(VARIANTS))
        for variant in order:
            print(f"  round {k + 1}: {variant}", file=sys.stderr, flush=True)
            for name, row in _rows(VARIANTS[variant], args.names).items():
                medians.setdefault(name, {v: [] for v in VARIANTS})[variant].append(row["median"])
                budgets[name] = row["budget"]
    width = max([len(n) for n in medians] + [9])
    print(f"{'benchmark':<{width}}  {'interpreted':>11}  {'compiled':>11}  {'speed-up':>8}  {'budget':>11}  status")
    over = False
    for name, by in medians.items():
        pure, compiled = statistics.median(by["interpreted"]), statistics.median(by["compiled"])
        ok = compiled <= budgets[name]
        over |= not ok
        print(f"{name:<{width}}  {seconds_text(pure)}  {seconds_text(compiled)}  {pure / compiled:7.2f}x  "
              f"{seconds_text(budgets[name])}  {'ok' if ok else 'OVER'}")
    return 1 if over else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
