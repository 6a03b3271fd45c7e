"""``hybridctl graph [SPEC] [--format dot|json] [--planner] [-o FILE]``: draw an automaton."""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

__all__ = ["configure", "run", "write_atomically"]


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``graph`` (no heavy imports)."""
    from hybridctl.arguments import add_spec_argument

    add_spec_argument(parser)
    parser.add_argument("--format", choices=("dot", "json"), default="dot", help="output format (default: dot)")
    parser.add_argument("--planner", action="store_true", help="draw the planner automaton instead")
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of standard output")


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to a temporary file beside ``path``, then rename it over ``path``."""
    from automata.errors import HybridctlError

    folder = path.parent if str(path.parent) else Path(".")
    try:
        fd, temp = tempfile.mkstemp(prefix=f".{path.name}.", dir=folder)
    except OSError as exc:
        raise HybridctlError(f"cannot write here: found {exc.strerror or exc}; expected a writable folder",
                             where=str(path)) from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as out:
            out.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
        os.replace(temp, path)
    except OSError as exc:
        Path(temp).unlink(missing_ok=True)
        raise HybridctlError(f"cannot write: found {exc.strerror or exc}; expected a writable file",
                             where=str(path)) from None
    except BaseException:
        Path(temp).unlink(missing_ok=True)
        raise


def run(args: argparse.Namespace) -> int:
    """Run ``graph``; return the exit status."""
    from automata.errors import SpecError
    from automata.graph import to_dot, to_json
    from hybridctl.arguments import spec_argument

    spec = spec_argument(args.spec, runtime=False)     # draws the automaton only
    automaton = spec.planner if args.planner else spec.automaton
    if automaton is None:
        raise SpecError("found no planner automaton in the spec; expected a planner: section "
                          "for --planner", where=spec.source)
    text = to_dot(automaton) if args.format == "dot" else to_json(automaton)
    if args.output is None:
        sys.stdout.write(text)
    else:
        write_atomically(Path(args.output), text)
    return 0
