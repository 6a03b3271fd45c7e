"""Guard evaluation of the default spec, and the start-up time of the command line.

* ``guards.tick``: one supervisor tick evaluates every guard out of the active
  mode; successive calls take the five modes in turn, with a realistic
  valuation (wheels turned a little, driving at 0.5 m/s). Every guard is
  called (no early exit at the first enabled one).
* ``guards.all``: every guard of the automaton in one call, a bound on any tick.
* ``spec.load``: loading and checking the default spec (guards compiled, no gains).
* ``cli.help``: wall time of ``python -m hybridctl --help`` (a subprocess).
"""

from __future__ import annotations

import itertools
import subprocess
import sys
from pathlib import Path

from harness import Benchmark, command_cwd

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "field_robot.yaml"
VALUATION = {"beta1": 0.21, "beta2": -0.12, "beta3": 0.25, "beta4": -0.1, "eta12": 0.8,
             "eta34": 0.75, "speed": 0.5, "heading_error": 0.03, "beta_spread": 0.37}


def _guards():
    from automata.loader import load_spec

    spec = load_spec(SPEC)
    automaton = spec.automaton
    per_mode = [tuple(t.guard for t in automaton.outgoing(m) if t.guard is not None)
                for m in automaton.modes]
    return itertools.cycle(per_mode), per_mode, dict(VALUATION)


def _tick(state) -> None:
    modes, _, valuation = state
    for guard in next(modes):
        guard(valuation)


def _all(state) -> None:
    _, per_mode, valuation = state
    for guards in per_mode:
        for guard in guards:
            guard(valuation)


def _load(_state) -> None:
    from automata.loader import load_spec

    load_spec(SPEC)


def _help(_state) -> None:
    subprocess.run([sys.executable, "-m", "hybridctl", "--help"], cwd=command_cwd(), check=True,
                   stdout=subprocess.DEVNULL)


BENCHMARKS = [
    Benchmark(name="guards.tick", setup=_guards, run=_tick, budget=5e-6, number=10_000, repeat=15,
              note="guards out of one mode, modes in turn"),
    Benchmark(name="guards.all", setup=_guards, run=_all, budget=5e-6, number=2000, repeat=15,
              note="every guard of the supervisor"),
    Benchmark(name="spec.load", run=_load, budget=0.05, number=5, repeat=7,
              note="specs/field_robot.yaml"),
    Benchmark(name="cli.help", run=_help, budget=0.3, number=1, repeat=7,
              note="python -m hybridctl --help, wall"),
]
