"""The verifier's budgets.

* ``verify.concrete.10wp``: the exact check (walk of the predicted switches against
  the abstraction, :func:`verify.concrete.check_schedule`) of a 10-waypoint
  trajectory, certificates and schedule prepared (a planner's inner loop
  re-checks timings on a known path).
* ``verify.concrete.10000wp``: the same check on 10 000 waypoints: the
  predicted schedule of the 10-waypoint plan tiled 1 111 times (time-shifted).
  The note prints the growth curve (waypoints: time).
* ``verify.predict.10wp``: prediction of the supervisor's schedule on the
  nominal closed loop (the part of ``check_trajectory`` that is not the check).
* ``verify.check.10wp``: ``check_trajectory(spec, plan)`` end to end in-process,
  warm (certificates cached): the exact prediction (guards tried at every tick,
  as the runtime) plus the check -- the planner's inner-loop setting.
* ``verify.symbolic.default``: the z3 check of the default spec with its
  planner on the default trajectory (Spacer plus the invariant re-check).
* ``verify.cli``: wall time of ``python -m hybridctl verify default`` (a subprocess,
  certificate cache warm).
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import time
from pathlib import Path

from harness import Benchmark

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
    from hybrid.trajectory import load_trajectory
    from verify.check import analysis_for
    from verify.schedule import predict_schedule

    spec = load_spec(SPEC)
    analysis = analysis_for(spec)
    plan = load_trajectory(TEN)
    loops = {n: c.closed_loop for n, c in analysis.certificates.items()}
    schedule = predict_schedule(spec, plan, closed_loops=loops)
    return spec, analysis, plan, schedule, loops


def _tiled(schedule, copies: int):
    period = schedule.duration
    switches = tuple(dataclasses.replace(s, time=s.time + k * period)
                     for k in range(copies) for s in schedule.switches)
    return dataclasses.replace(schedule, switches=switches, duration=period * copies)


def _tiled_10000():
    _, analysis, _, schedule, _ = _prepared()
    return analysis, _tiled(schedule, 1111)


def _check(state):
    from verify.concrete import check_schedule

    analysis, schedule = state
    return check_schedule(analysis, schedule)


def _growth() -> str:
    _, analysis, _, schedule, _ = _prepared()
    points = []
    for copies in (1, 10, 100, 1111):
        tiled = _tiled(schedule, copies)
        start = time.perf_counter()
        _check((analysis, tiled))
        points.append(f"{9 * copies + 1}wp {1e3 * (time.perf_counter() - start):.1f}ms")
    return "growth " + ", ".join(points)


def _predict(state):
    from verify.schedule import predict_schedule

    spec, _, plan, _, loops = state
    return predict_schedule(spec, plan, closed_loops=loops)


def _end_to_end(state):
    from verify.check import check_trajectory

    spec, _, plan, _, _ = state
    return check_trajectory(spec, plan)


def _symbolic_setup():
    from automata import load_spec
    from hybrid.trajectory import load_trajectory
    from verify.check import analysis_for

    return analysis_for(load_spec(SPEC)), load_trajectory(ROOT / "specs" / "trajectories" / "default.yaml")


def _symbolic(state):
    from verify.symbolic import check_symbolic

    analysis, plan = state
    return check_symbolic(analysis, plan)


def _cli(_state) -> None:
    subprocess.run([sys.executable, "-m", "hybridctl", "verify", "default"], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)


BENCHMARKS = [
    Benchmark(name="verify.concrete.10wp", setup=lambda: _prepared()[1::2], run=_check, budget=0.020,
              number=20, repeat=15),
    Benchmark(name="verify.concrete.10000wp", setup=_tiled_10000, run=_check,
              budget=2.0, number=1, repeat=5, note=_growth),
    Benchmark(name="verify.predict.10wp", setup=_prepared, run=_predict, budget=0.020, number=1, repeat=15),
    Benchmark(name="verify.check.10wp", setup=_prepared, run=_end_to_end, budget=0.020,
              number=1, repeat=15),
    Benchmark(name="verify.symbolic.default", setup=_symbolic_setup, run=_symbolic, budget=2.0,
              number=1, repeat=5),
    Benchmark(name="verify.cli", run=_cli, budget=1.5, number=1, repeat=5, warmup=1),
]
