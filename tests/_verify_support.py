"""Shared fixtures of the verifier's tests: the real spec, the example trajectories, a private cache."""

from __future__ import annotations

import os
import re
import tempfile
from functools import cache
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "field_robot.yaml"
TRAJECTORIES = ROOT / "specs" / "trajectories"

#: 20 m at 5 m/s: beyond the default robot's 3 m/s wheel-speed limit.
BEYOND_LIMITS = """\
hybridctl_trajectory: 1
name: beyond-the-wheel-speed-limit
speed: 5.0
phases: {startup: 1.0, stop: 1.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 20.0, y: 0.0}
"""

os.environ.setdefault("HYBRIDCTL_CACHE_DIR", tempfile.mkdtemp(prefix="hybridctl-test-cache-"))


@cache
def spec():
    from automata import load_spec

    return load_spec(SPEC)


@cache
def analysis():
    from verify.check import analysis_for

    return analysis_for(spec())


def plan(name: str):
    from hybrid.plan.format import load_trajectory

    return load_trajectory(TRAJECTORIES / f"{name}.yaml")


def examples() -> list[str]:
    return sorted(p.stem for p in TRAJECTORIES.glob("*.yaml"))


def spec_text(replace: dict[str, str]) -> str:
    """The default spec's text with each ``old`` substring (which must occur) replaced once by ``new``."""
    text = SPEC.read_text()
    for old, new in replace.items():
        if old not in text:
            raise KeyError(old)
        text = text.replace(old, new, 1)
    return text


def patch_line(text: str, path: str, old: str, new: str) -> str:
    """``text`` with ``old`` replaced by ``new`` once on the line of the YAML ``path`` of the default spec.

    ``text`` is the default spec's text or a copy with that line in place; ``old`` must occur on the
    line. A literal that several modes share (their designs) so patches the one the path names.
    """
    line = int(re.search(r":(\d+): \S+$", spec().where(path)).group(1)) - 1
    lines = text.splitlines(keepends=True)
    if old not in lines[line]:
        raise KeyError(f"{old!r} not on line {line + 1} ({path})")
    lines[line] = lines[line].replace(old, new, 1)
    return "".join(lines)
