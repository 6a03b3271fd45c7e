"""The ``hybridctl`` command line: the one place that joins automata, hybrid and verify.

Each command lives in its own module under :mod:`hybridctl.commands` with two
functions: ``configure(parser)`` adds its arguments (light: no heavy
imports), ``run(args) -> int`` does the work and imports what it needs.
Exit status: 0 success, 1 findings (lints, UNSAFE), 2 bad input, 3 unknown.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from types import ModuleType

from automata.errors import HybridctlError

__all__ = ["main", "COMMANDS"]

# name -> (module, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "check": ("hybridctl.commands.check", "validate a spec and run its lints"),
    "graph": ("hybridctl.commands.graph", "draw a spec's automaton as DOT or JSON"),
    "simulate": ("hybridctl.commands.simulate", "simulate the supervisor over the robot"),
    "verify": ("hybridctl.commands.verify", "check a trajectory for switching stability"),
    "compare": ("hybridctl.commands.compare", "run specs and baseline controller kinds side by side"),
    "campaign": ("hybridctl.commands.campaign", "simulate many perturbed runs and summarize their robustness"),
    "mobility": ("hybridctl.commands.mobility", "degrees of mobility, steerability, maneuverability of a wheel set"),
}


class _Parser(argparse.ArgumentParser):
    """A usage error prints its one-line message first, then the usage, and exits 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n{self.format_usage()}")


class _Version(argparse.Action):
    """``--version``: the version (read from the installed metadata only when asked for) and whether the
    tick path runs compiled or interpreted."""

    def __init__(self, option_strings, dest, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        import importlib.machinery

        import hybrid.loop
        import hybridctl

        compiled = hybrid.loop.__file__.endswith(tuple(importlib.machinery.EXTENSION_SUFFIXES))
        sys.stdout.write(f"hybridctl {hybridctl.__version__} (tick path {'compiled' if compiled else 'interpreted'})\n")
        parser.exit()


def _parser() -> tuple[argparse.ArgumentParser, dict[str, ModuleType]]:
    parser = _Parser(
        prog="hybridctl",
        description="Hybrid-automaton supervisors for four-wheel-steered robots, and their verification.",
    )
    parser.add_argument("--version", action=_Version, help="show program's version number and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    modules: dict[str, ModuleType] = {}
    for name, (module_name, help_text) in COMMANDS.items():
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name != module_name:
                raise
            continue
        command = sub.add_parser(name, help=help_text, description=help_text)
        module.configure(command)
        modules[name] = module
    return parser, modules


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status (usage errors too: 2)."""
    # the commands' matrices are at most 6 x 6 (and banded): a BLAS thread pool only burns CPU at start-up,
    # and in every campaign worker. Set before numpy loads; an explicit setting is kept.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    parser, modules = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, a usage error: the status, not an exit
        return exc.code if isinstance(exc.code, int) else 0
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(modules[args.command].run(args))
    except HybridctlError as exc:
        print(f"hybridctl {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"hybridctl {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:                      # stdout's reader left (``| head``): no traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # the exit's flush writes nowhere
        print(f"hybridctl {args.command}: error: stdout: found the reader gone (broken pipe); "
              "expected one that reads the whole output", file=sys.stderr)
        return 2
