"""The verifier's budgets.

* ``verify.walk.10wp``: the check of an executed run (:func:`verify.concrete.check_run`:
  the sampled-data bound along every visit, counterexamples, guard margins) of a
  10-waypoint trajectory, the run prepared.
* ``verify.walk.10000wp``: the same check on 10 000 waypoints: the run of the
  10-waypoint plan tiled 1 111 times (time-shifted). The note prints the growth
  curve (waypoints: time).
* ``verify.run.10wp``: the runtime's closed loop on the nominal plant
  (:func:`verify.run.nominal_run`), the part of ``check_trajectory`` that is not the check.
* ``verify.check.10wp``: ``check_trajectory(spec, plan)`` end to end in-process,
  warm (certificates cached): the run plus the check -- the planner's inner-loop setting.
* ``verify.symbolic.default``: the z3 check of the default spec with its
  planner on the default trajectory (Spacer plus the invariant re-check).
* ``verify.cli``: wall time of ``python -m hybridctl verify default`` (a subprocess,
  certificate cache warm).
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
import time
from pathlib import Path

from harness import Benchmark, command_cwd

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "field_robot.yaml"

TEN = """\
hybridctl_trajectory: 1
name: ten-waypoints
speed: 0.5
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 2.0, y: 0.3}
  - {x: 4.0, y: 0.0}
  - {x: 6.0, y: -0.3}
  - {x: 8.0, y: 0.0, stop: 4.0}
  - {x: 10.0, y: 0.3}
  - {x: 12.0, y: 0.0}
  - {x: 14.0, y: -0.3}
  - {x: 16.0, y: 0.0}
  - {x: 18.0, y: 0.0, stop: 1.0}
"""


def _prepared():
    from automata import load_spec
    from hybrid.plan.format import load_trajectory
    from verify.check import analysis_for
    from verify.run import nominal_run

    spec = load_spec(SPEC)
    analysis = analysis_for(spec)
    plan = load_trajectory(TEN)
    return spec, analysis, plan, nominal_run(spec, plan)


def _tiled(run, copies: int):
    """The run repeated ``copies`` times, each copy shifted by the run's span."""
    import numpy as np

    period = float(run.times[-1]) + run.dt
    def shift(k, items):
        return tuple(dataclasses.replace(s, time=s.time + k * period) for s in items)

    return dataclasses.replace(
        run, times=np.concatenate([run.times + k * period for k in range(copies)]),
        modes=run.modes * copies, lyapunov=np.tile(run.lyapunov, copies), errors=run.errors * copies,
        switches=sum((shift(k, run.switches) for k in range(copies)), ()),
        planner_events=tuple((t + k * period, e) for k in range(copies) for t, e in run.planner_events),
        decisions=tuple((t + k * period, tried, v) for k in range(copies) for t, tried, v in run.decisions),
        saturation=tuple((t + k * period, *rest) for k in range(copies) for t, *rest in run.saturation))


def _walk_10():
    _, analysis, _, run = _prepared()
    return analysis, run


def _tiled_10000():
    _, analysis, _, run = _prepared()
    return analysis, _tiled(run, 1111)


def _check(state):
    from verify.concrete import check_run

    analysis, run = state
    return check_run(analysis, run)


def _growth() -> str:
    """The growth curve, and its exponent ``log(t2 / t1) / log(n2 / n1)`` from 901 to 10 000 waypoints."""
    _, analysis, _, run = _prepared()
    points, seconds = [], []
    for copies in (1, 10, 100, 1111):
        tiled = _tiled(run, copies)
        start = time.perf_counter()
        _check((analysis, tiled))
        seconds.append(time.perf_counter() - start)
        points.append(f"{9 * copies + 1}wp {1e3 * seconds[-1]:.1f}ms")
    exponent = math.log(seconds[-1] / seconds[-2]) / math.log((9 * 1111 + 1) / (9 * 100 + 1))
    return "growth " + ", ".join(points) + f"; exponent {exponent:.2f}"


def _run(state):
    from verify.run import nominal_run

    spec, _, plan, _ = state
    return nominal_run(spec, plan)


def _end_to_end(state):
    from verify.check import check_trajectory

    spec, _, plan, _ = state
    return check_trajectory(spec, plan)


def _symbolic_setup():
    from automata import load_spec
    from hybrid.plan.format import load_trajectory
    from verify.check import analysis_for

    return analysis_for(load_spec(SPEC)), load_trajectory(ROOT / "specs" / "trajectories" / "default.yaml")


def _symbolic(state):
    from verify.symbolic import check_symbolic

    analysis, plan = state
    return check_symbolic(analysis, plan)


def _cli(_state) -> None:
    subprocess.run([sys.executable, "-m", "hybridctl", "verify", "default"], cwd=command_cwd(), check=True,
                   stdout=subprocess.DEVNULL)


BENCHMARKS = [
    Benchmark(name="verify.walk.10wp", setup=_walk_10, run=_check, budget=0.020, number=5, repeat=15),
    Benchmark(name="verify.walk.10000wp", setup=_tiled_10000, run=_check,
              budget=2.0, number=1, repeat=3, note=_growth),
    Benchmark(name="verify.run.10wp", setup=_prepared, run=_run, budget=0.020, number=1, repeat=15),
    Benchmark(name="verify.check.10wp", setup=_prepared, run=_end_to_end, budget=0.020,
              number=1, repeat=15),
    Benchmark(name="verify.symbolic.default", setup=_symbolic_setup, run=_symbolic, budget=2.0,
              number=1, repeat=5),
    Benchmark(name="verify.cli", run=_cli, budget=1.5, number=1, repeat=5, warmup=1),
]
