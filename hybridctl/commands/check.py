"""``hybridctl check [SPEC]``: validate a spec, design every mode, run the lints.

Everything the runtime reads is validated by the runtime's own parsers: the
robot section, the control rate, every mode's controller settings, the
realism options, the goal tolerance and the embedded trajectory
``simulation.trajectory`` names.

Exit status: 0 clean, 1 lint findings, 2 invalid spec (the error printed by
:func:`hybridctl.cli.main`).
"""

from __future__ import annotations

import argparse
import json

__all__ = ["configure", "run"]


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``check`` (no heavy imports)."""
    from hybridctl.arguments import add_spec_argument

    add_spec_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def _check_runtime(spec) -> None:
    """Validate what the runtime reads from the spec, with the runtime's own parsers.

    The robot and simulation sections went through the front door as the spec was loaded
    (:func:`hybrid.settings.settings_of`: robot, plant, duration, control rate, realism,
    tolerances); here every mode's controller settings (constructing the
    :class:`~hybrid.supervisor.Supervisor`) and the embedded trajectory ``simulation.trajectory``
    names (loaded as ``hybridctl simulate`` would).
    """
    from hybrid.supervisor import Supervisor
    from hybridctl.arguments import spec_trajectory

    Supervisor(spec)
    spec_trajectory(spec, None)


def _validate(value: str | None):
    """Load the spec, force every design and check what the runtime reads; raise on invalid input."""
    from hybridctl.arguments import spec_argument

    spec = spec_argument(value)
    for mode in spec.automaton.modes.values():
        if mode.design is not None:
            mode.design.gain  # noqa: B018 - forces the design, raising SpecError if it fails
            mode.design.lyapunov  # noqa: B018
    _check_runtime(spec)
    from verify.cache import fill_cache

    fill_cache(spec)  # python-control is loaded now: spare the first `hybridctl verify` its import
    return spec


def run(args: argparse.Namespace) -> int:
    """Run ``check``; return the exit status."""
    from automata.errors import HybridctlError
    from automata.lints import lint_spec

    try:
        spec = _validate(args.spec)
    except HybridctlError as exc:
        if args.json:  # a JSON answer on stdout too; the CLI prints the error and exits 2
            print(json.dumps({"valid": False, "error": str(exc), "findings": []}, indent=2, sort_keys=True))
        raise
    findings = lint_spec(spec)
    from verify.cache import uncertified_modes

    blind = uncertified_modes(spec)
    if args.json:
        print(json.dumps({"spec": spec.name, "source": spec.source, "valid": True,
                          "modes": len(spec.automaton.modes),
                          "transitions": len(spec.automaton.transitions),
                          "no_certificate": sorted(blind),
                          "findings": [f.to_dict() for f in findings]}, indent=2, sort_keys=True))
    else:
        for finding in findings:
            print(finding)
        for name, kind in blind.items():
            print(f"{spec.where(f'modes.{name}.controller')}: no certificate: controller {kind!r} has no linear "
                  "error design; the verifier answers UNKNOWN for plans that visit this mode")
        planner = "" if spec.planner is None else f"; planner {len(spec.planner.modes)} modes"
        verdict = "ok" if not findings else f"{len(findings)} finding{'s' * (len(findings) != 1)}"
        print(f"{spec.source}: {spec.name}: {len(spec.automaton.modes)} modes, "
              f"{len(spec.automaton.transitions)} transitions{planner}: {verdict}")
    return 1 if findings else 0
