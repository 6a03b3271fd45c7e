"""``hybridctl mobility WHEELSET [--json]``: seed 000's degrees of a wheel set.

``WHEELSET`` is a wheel-set YAML file (``specs/wheelsets/*.yaml``, format in
:mod:`hybrid.robot.wheels`) or the name of an embedded one (``tricycle``,
``differential``, ...). Prints the degree of mobility ``delta_m = 3 - rank C1*``,
of steerability ``delta_s = rank C1s`` and of maneuverability
``delta_M = delta_m + delta_s``, at the wheel angles the file gives, else at a
generic configuration in which the robot can move (:meth:`hybrid.robot.wheels.WheelSet.degrees`).

Exit status: 0, 2 bad input (located message on stderr).
"""

from __future__ import annotations

import argparse
import json

__all__ = ["configure", "run", "wheelset_argument"]


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``mobility`` (no heavy imports)."""
    parser.add_argument("wheelset", metavar="WHEELSET",
                        help="wheel-set file, or the name of an embedded one (tricycle, differential, ...)")
    parser.add_argument("--json", action="store_true", help="print the degrees as JSON")


def wheelset_argument(value: str):
    """The path of the wheel set named on the command line: a file, or an embedded name."""
    from pathlib import Path

    from automata.errors import SpecError
    from hybridctl.resources import embedded_wheelsets

    if not value:
        raise SpecError("expected a wheel-set file or the name of an embedded one, found ''", where="WHEELSET")
    path = Path(value)
    if path.exists() or path.suffix in (".yaml", ".yml"):
        return path
    embedded = embedded_wheelsets()
    if value not in embedded:
        raise SpecError(f"no such wheel-set file, nor an embedded wheel set: found neither; "
                        f"expected a file or one of {', '.join(sorted(embedded))}",
                        where=value)
    return embedded[value]


def _report(wheels, degrees, source: str) -> dict:
    kinds: dict[str, int] = {}
    for wheel in wheels.wheels:
        kinds[wheel.kind] = kinds.get(wheel.kind, 0) + 1
    return {"wheelset": wheels.name, "source": source, "wheels": len(wheels.wheels), "kinds": kinds,
            "mobility": degrees.mobility, "steerability": degrees.steerability,
            "maneuverability": degrees.maneuverability,
            "angles": {w.name: a for w, a in zip(wheels.wheels, degrees.angles)}}


def run(args: argparse.Namespace) -> int:
    """Run ``mobility``; return the exit status."""
    from hybrid.robot.wheels import load_wheelset

    path = wheelset_argument(args.wheelset)
    wheels = load_wheelset(path)
    report = _report(wheels, wheels.degrees(), str(path))
    if args.json:
        print(json.dumps(report, indent=2, sort_keys=True))
        return 0
    kinds = ", ".join(f"{n} {kind}" for kind, n in report["kinds"].items())
    print(f"{path}: {wheels.name or path.stem}: {report['wheels']} wheel{'s' * (report['wheels'] != 1)} ({kinds})")
    print(f"  degree of mobility         delta_m = {report['mobility']}")
    print(f"  degree of steerability     delta_s = {report['steerability']}")
    print(f"  degree of maneuverability  delta_M = {report['maneuverability']}  (delta_m + delta_s)")
    return 0
