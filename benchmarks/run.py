"""Run the benchmarks: ``python benchmarks/run.py [NAME-FILTER ...]``.

Prints a table of medians, budgets and ratios; exits 1 if a median is over
its budget.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

from harness import format_table, measure  # noqa: E402


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main(argv: list[str]) -> int:
    rows = []
    for path in sorted(HERE.glob("bench_*.py")):
        for bench in _load(path).BENCHMARKS:
            if argv and not any(word in bench.name for word in argv):
                continue
            rows.append(measure(bench))
            print(f"  {bench.name}: {rows[-1].median:.3g} s", file=sys.stderr, flush=True)
    print(format_table(rows))
    return 0 if all(r.ok for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
