"""``hybridctl check [SPEC]``: validate a spec, design every mode, run the lints.

Exit status: 0 clean, 1 lint findings, 2 invalid spec (the error printed by
:func:`hybridctl.cli.main`).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

__all__ = ["configure", "run", "spec_argument"]


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``check`` (no heavy imports)."""
    parser.add_argument("spec", nargs="?", metavar="SPEC",
                        help="spec file (default: the embedded default spec)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def spec_argument(value: str | None):
    """Load the spec named on the command line, or the embedded default one."""
    from automata.loader import load_spec

    if value is None:
        from hybridctl.resources import default_spec_path

        return load_spec(default_spec_path())
    return load_spec(Path(value))


def _check_robot(spec) -> bool:
    """Validate the robot section with the runtime's robot model, if it is installed."""
    try:
        from hybrid.robot import Robot
    except ModuleNotFoundError as exc:
        if exc.name != "hybrid.robot":
            raise
        return False
    Robot.from_spec(spec)
    return True


def _validate(value: str | None):
    """Load the spec, force every design and check the robot; raise on invalid input."""
    spec = spec_argument(value)
    for mode in spec.automaton.modes.values():
        if mode.design is not None:
            mode.design.gain  # noqa: B018 - forces the design, raising SpecError if it fails
            mode.design.lyapunov  # noqa: B018
    return spec, _check_robot(spec)


def run(args: argparse.Namespace) -> int:
    """Run ``check``; return the exit status."""
    from automata.errors import HybridctlError
    from automata.lints import lint_spec

    try:
        spec, robot_checked = _validate(args.spec)
    except HybridctlError as exc:
        if args.json:  # a JSON answer on stdout too; the CLI prints the error and exits 2
            print(json.dumps({"valid": False, "error": str(exc), "findings": []}, indent=2, sort_keys=True))
        raise
    findings = lint_spec(spec)
    if args.json:
        print(json.dumps({"spec": spec.name, "source": spec.source, "valid": True,
                          "robot_checked": robot_checked,
                          "modes": len(spec.automaton.modes),
                          "transitions": len(spec.automaton.transitions),
                          "findings": [f.to_dict() for f in findings]}, indent=2, sort_keys=True))
    else:
        for finding in findings:
            print(finding)
        planner = "" if spec.planner is None else f"; planner {len(spec.planner.modes)} modes"
        verdict = "ok" if not findings else f"{len(findings)} finding{'s' * (len(findings) != 1)}"
        print(f"{spec.source}: {spec.name}: {len(spec.automaton.modes)} modes, "
              f"{len(spec.automaton.transitions)} transitions{planner}: {verdict}")
    return 1 if findings else 0
