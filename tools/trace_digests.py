"""Digests of the simulated traces of every shipped trajectory: ``tests/data/trace_digests.json``.

``python -m tools.trace_digests [--write]``

For each embedded trajectory (``specs/trajectories/*.yaml``) on the kinematic
and the torque-level plant, :func:`hybrid.sim.simulator.simulate` of the default
spec, and the SHA-256 of every trace column's bytes (``mode`` as text) and of
the switch list. ``tests/test_simulator.py`` compares them with the file: a
change of the tick path that is meant to be a pure speed-up must leave every
digest as it is. A change of behaviour rewrites the file with ``--write`` (and
says so in its commit). Without ``--write`` it prints the trajectories whose
digests differ and exits 1 if any does.
"""

from __future__ import annotations

import argparse
import hashlib
import json
from pathlib import Path

import numpy as np

from automata import load_spec
from hybrid.plan.format import load_trajectory
from hybrid.sim.simulator import simulate

ROOT = Path(__file__).resolve().parent.parent
FILE = ROOT / "tests" / "data" / "trace_digests.json"
PLANTS = ("kinematic", "dynamic")


def digest(result) -> str:
    """SHA-256 of a :class:`~hybrid.sim.result.SimulationResult`'s trace columns and switches."""
    h = hashlib.sha256()
    for name in sorted(result.trace):
        column = result.trace[name]
        h.update(name.encode())
        h.update("\n".join(map(str, column)).encode() if column.dtype == object
                 else np.ascontiguousarray(column, dtype=float).tobytes())
    for s in result.switches:
        h.update(repr((s.time, s.source, s.target, s.transition, s.error_before, s.lyapunov_before)).encode())
    return h.hexdigest()


def digests() -> dict[str, str]:
    """``"trajectory/plant"`` to its digest, for every shipped trajectory and plant."""
    spec = load_spec(ROOT / "specs" / "field_robot.yaml")
    out = {}
    for path in sorted((ROOT / "specs" / "trajectories").glob("*.yaml")):
        plan = load_trajectory(path)
        for plant in PLANTS:
            out[f"{path.stem}/{plant}"] = digest(simulate(spec, plan, plant=plant))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.trace_digests", description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help=f"rewrite {FILE.relative_to(ROOT)}")
    args = parser.parse_args(argv)
    found = digests()
    if args.write:
        FILE.write_text(json.dumps(found, indent=1, sort_keys=True) + "\n")
        print(f"wrote {len(found)} digests to {FILE}")
        return 0
    stored = json.loads(FILE.read_text()) if FILE.exists() else {}
    changed = sorted(k for k in found.keys() | stored.keys() if found.get(k) != stored.get(k))
    print("\n".join(changed) if changed else "every trace as stored")
    return 1 if changed else 0


if __name__ == "__main__":
    raise SystemExit(main())
