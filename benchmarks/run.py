"""Run the benchmarks: ``python benchmarks/run.py [--installed] [--json] [NAME-FILTER ...]``.

Prints a table of medians, budgets and ratios; exits 1 if a median is over
its budget. ``--installed`` times the installed package (``pip install .``,
with the compiled tick path) instead of this source tree; it exits 2 when
that package is missing or was built from other sources. ``--json`` prints
the rows as JSON (for ``benchmarks/compare.py``).
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import importlib.util
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
PACKAGES = ("automata", "hybrid", "verify", "hybridctl")


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _sources(top: Path) -> dict[str, str]:
    """SHA-256 of every ``.py`` and ``.pyx`` file of the four packages under ``top``."""
    return {str(p.relative_to(top)): hashlib.sha256(p.read_bytes()).hexdigest()
            for name in PACKAGES for suffix in ("*.py", "*.pyx") for p in sorted((top / name).rglob(suffix))}


def installed_root() -> Path:
    """The folder the installed packages are in; exit 2 when they are not installed or not from this tree."""
    spec = importlib.util.find_spec("hybrid")
    if spec is None or spec.origin is None or Path(spec.origin).resolve().is_relative_to(ROOT):
        sys.exit(_refuse("--installed needs hybridctl installed outside this tree (pip install .)"))
    top = Path(spec.origin).resolve().parent.parent
    installed = _sources(top)
    if any(installed.get(name) != digest for name, digest in _sources(ROOT).items()):
        sys.exit(_refuse(f"the package installed in {top} was built from other sources than {ROOT}; "
                         "install this tree again (pip install .)"))
    return top


def _refuse(message: str) -> int:
    print(f"benchmarks: {message}", file=sys.stderr)
    return 2


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python benchmarks/run.py", description=__doc__.splitlines()[0])
    parser.add_argument("--installed", action="store_true", help="time the installed package, not this tree")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")
    parser.add_argument("names", nargs="*", help="run only benchmarks whose name contains one of these")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(HERE))
    if args.installed:
        installed_root()
    else:
        sys.path.insert(0, str(ROOT))
    from harness import format_table, measure

    rows = []
    for path in sorted(HERE.glob("bench_*.py")):
        for bench in _load(path).BENCHMARKS:
            if args.names and not any(word in bench.name for word in args.names):
                continue
            rows.append(measure(bench))
            print(f"  {bench.name}: {rows[-1].median:.3g} s", file=sys.stderr, flush=True)
    print(json.dumps([dataclasses.asdict(r) for r in rows]) if args.json else format_table(rows))
    return 0 if all(r.ok for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
