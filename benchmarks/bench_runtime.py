"""The runtime's speed: one supervisor tick, and the default scenario against real time.

* ``supervisor.step``: one :meth:`hybrid.supervisor.Supervisor.step` (guards,
  controller, limits, command), replaying the measurements and reference
  samples recorded along the default scenario (all five modes), in order.
  Budget 8 µs: the verifier runs this tick over the nominal plant at the
  control rate, so it is kept on plain floats (no small numpy arrays).
* ``simulate.kinematic`` / ``simulate.dynamic``: the default scenario (the
  embedded spec and trajectory, 20 s of simulated time) on the kinematic and
  on the torque-level plant, in **seconds per simulated second**: each sample
  simulates the 20 s once and the harness divides by ``number = 20``.
  Budgets 1 ms (1000 x real time) and 3.33 ms (300 x real time) per
  simulated second, one core.
* ``simulate.cli.cold``: CPU seconds (user + system) of the whole command
  ``python -m hybridctl simulate --out DIR`` on the embedded default, with an
  empty certificate cache for every run (the certificates come from the table
  shipped in ``verify/``, so no python-control import). Budget 0.4 s. The child
  may write bytecode (an installed package has it): the first, untimed run
  compiles the sources.
"""

from __future__ import annotations

import os
import resource
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from harness import Benchmark, command_cwd

ROOT = Path(__file__).resolve().parent.parent
WINDOW = 20                      # simulated seconds per scenario run


def _scenario_inputs():
    """The default scenario: the embedded spec and its default trajectory."""
    from automata import load_spec
    from hybrid.plan.format import load_trajectory

    return (load_spec(ROOT / "specs" / "field_robot.yaml"),
            load_trajectory(ROOT / "specs" / "trajectories" / "default.yaml"))


def _inputs():
    """Spec, plan, and the (t, measurement, sample) of every tick of the default scenario."""
    from hybrid.control.measurement import ReferenceSampler, measure
    from hybrid.plan.reference import Reference
    from hybrid.settings import settings_of
    from hybrid.sim.simulator import simulate

    spec, plan = _scenario_inputs()
    result = simulate(spec, plan)
    sampler = ReferenceSampler(Reference.of(plan))
    robot = settings_of(spec).robot
    tr = result.trace
    names = ("x", "y", "theta", "beta1", "beta2", "beta3", "beta4", "vx", "vy", "omega")
    ticks, previous = [], None
    for k, t in enumerate(tr["t"]):
        t = float(t)
        sample = sampler.sample(t, previous)
        ticks.append((t, measure([tr[c][k] for c in names], sample, robot), sample))
        previous = t
    return spec, plan, ticks


def _step_setup():
    from hybrid.supervisor import Supervisor

    spec, _, ticks = _inputs()
    return {"sup": Supervisor(spec), "ticks": ticks, "k": 0}


def _step(state) -> None:
    ticks, k = state["ticks"], state["k"]
    if k == len(ticks):
        state["sup"].reset()
        k = 0
    t, measured, sample = ticks[k]
    state["sup"].step(t, measured, sample)
    state["k"] = k + 1


def _scenario_setup(plant: str):
    def setup():
        spec, plan = _scenario_inputs()
        return {"spec": spec, "plan": plan, "plant": plant, "calls": 0}

    return setup


def _scenario(state) -> None:
    """Simulate the 20 s window on every WINDOW-th call (the harness divides by number = WINDOW)."""
    if state["calls"] % WINDOW == 0:
        from hybrid.sim.simulator import simulate

        simulate(state["spec"], state["plan"], plant=state["plant"], duration=float(WINDOW))
    state["calls"] += 1


def _children_cpu() -> float:
    """CPU seconds (user + system) of the finished child processes so far."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _cold_cli_setup():
    folder = Path(tempfile.mkdtemp(prefix="hybridctl-bench-"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    return {"folder": folder, "env": env, "runs": 0}


def _cold_cli(state) -> None:
    """One ``hybridctl simulate`` with a cache folder of its own (cold)."""
    state["runs"] += 1
    run = state["folder"] / str(state["runs"])
    run.mkdir()
    env = dict(state["env"], HYBRIDCTL_CACHE_DIR=str(run / "cache"))
    subprocess.run([sys.executable, "-m", "hybridctl", "simulate", "--out", str(run / "out")], cwd=command_cwd(),
                   env=env, check=True, stdout=subprocess.DEVNULL)
    shutil.rmtree(run)


BENCHMARKS = [
    Benchmark(name="supervisor.step", setup=_step_setup, run=_step, budget=8e-6, number=1000, repeat=15,
              warmup=1000, note="replays the default scenario's ticks"),
    Benchmark(name="simulate.kinematic", setup=_scenario_setup("kinematic"), run=_scenario, budget=1.0 / 1000,
              number=WINDOW, repeat=5, warmup=WINDOW, note="s per simulated s (1000x real time)"),
    Benchmark(name="simulate.dynamic", setup=_scenario_setup("dynamic"), run=_scenario, budget=1.0 / 300,
              number=WINDOW, repeat=3, warmup=WINDOW, note="s per simulated s (300x real time)"),
    Benchmark(name="simulate.cli.cold", setup=_cold_cli_setup, run=_cold_cli, budget=0.4, repeat=5, warmup=1,
              clock=_children_cpu, note="CPU s of the whole command, empty certificate cache"),
]
