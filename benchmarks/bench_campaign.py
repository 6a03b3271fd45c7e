"""The campaign executors' budgets (``python benchmarks/run.py campaign``); the ratios are in the notes.

* ``campaign.overhead``: 8 runs of a small campaign (the default spec on the
  ``straight`` plan with slip, 6 s each) through :func:`hybrid.campaign.runner.run_chunk`
  in this process — plan, perturbed spec, simulation, row — against the same
  8 simulations called directly (``simulate`` on the same perturbed inputs),
  measured in the setup. Budget: 1.05 x the direct runs (overhead <= 5 %).
* ``campaign.local2``: a 200-run campaign of short runs (2 s of simulated time
  each) on 2 local worker processes, pool start included. Budget: the serial
  time of the same campaign (measured in the setup) / 1.8 (speed-up >= 1.8).
  The note adds a control: the speed-up of two pure-Python loops on two
  processes, i.e. what the machine gives two workers at that moment.
* ``campaign.dask2``: the same campaign on a dask.distributed LocalCluster
  of 2 single-threaded worker processes, started in the setup (the
  ``--scheduler`` path). Budget: 1.3 x the local median. The note also gives
  the time with the cluster's start (``--executor dask``). Skipped without dask.
"""

from __future__ import annotations

import importlib.util
import statistics
import time
from pathlib import Path

from harness import Benchmark

ROOT = Path(__file__).resolve().parent.parent
CAMPAIGN = """\
hybridctl_campaign: 1
name: bench
spec: default
trajectories: [straight]
duration: {duration}
runs: {runs}
seed: 3
perturbations:
  realism.slip: {{uniform: [0.0, 0.05]}}
  limits.steering_rate: {{grid: [3.0, 2.0]}}
"""
_STATE: dict = {}


def _job(duration: float, runs: int):
    import tempfile

    from automata import load_spec
    from hybrid.campaign.runner import make_job
    from hybrid.campaign.schema import load_campaign
    from hybridctl.resources import default_spec_path, embedded_trajectories

    folder = Path(tempfile.mkdtemp(prefix="bench-campaign-"))
    (folder / "bench.yaml").write_text(CAMPAIGN.format(duration=duration, runs=runs), encoding="utf-8")
    campaign = load_campaign(folder / "bench.yaml", default_spec=default_spec_path(),
                             embedded=embedded_trajectories())
    return make_job(campaign, load_spec(default_spec_path()), level=5e-4)


def _direct(job, indices) -> None:
    """The same simulations without the campaign: plan drawn, inputs perturbed, simulate called."""
    from hybrid.campaign.runner import _context
    from hybrid.campaign.sampling import run_plan
    from hybrid.campaign.targets import apply
    from hybrid.simulator import simulate

    spec, plans, levels = _context(job)
    campaign = job.campaign
    for index in indices:
        plan = run_plan(campaign, index, levels)
        run_spec, run_plan_ = apply(spec, plans[plan.trajectory], plan.values)
        simulate(run_spec, run_plan_, seed=plan.seed, duration=campaign.duration, progress=False)


def _best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _overhead_setup():
    job = _job(6.0, 4)
    indices = list(range(8))
    _direct(job, indices)  # warm
    state = {"job": job, "indices": indices, "direct": _best(lambda: _direct(job, indices), 7), "times": []}
    _STATE["overhead"] = state
    return state


def _overhead_run(state) -> None:
    from hybrid.campaign.runner import run_chunk

    start = time.perf_counter()
    run_chunk(state["job"], state["indices"])
    state["times"].append(time.perf_counter() - start)


def _overhead_note() -> str:
    s = _STATE["overhead"]
    ratio = statistics.median(s["times"]) / s["direct"]
    return f"campaign / direct = {ratio:.3f} (overhead {100 * (ratio - 1):+.1f} %, direct {s['direct'] / 8:.3f} s/run)"


def _map(job, executor: str, **kw) -> int:
    from hybrid.campaign.executors import chunked, execute
    from hybrid.campaign.runner import run_chunk

    chunks = chunked(list(range(job.campaign.total)), kw.get("workers") or 1)
    return sum(len(rows) for _, rows in execute(run_chunk, job, chunks, executor=executor, **kw))


def _spin(n: int) -> int:
    """Pure-Python work for the control measurement."""
    total = 0
    for i in range(n):
        total += i * i
    return total


def _control() -> float:
    """Speed-up of two pure-Python loops on 2 processes: what the machine gives two workers now
    (1 on a machine whose cores other jobs keep busy, 2 on an idle one)."""
    from concurrent.futures import ProcessPoolExecutor

    n = 4_000_000
    start = time.perf_counter()
    _spin(n), _spin(n)
    serial = time.perf_counter() - start
    with ProcessPoolExecutor(2) as pool:
        start = time.perf_counter()
        list(pool.map(_spin, [n, n]))
        return serial / (time.perf_counter() - start)


def _local_setup():
    job = _job(2.0, 100)
    assert job.campaign.total == 200
    _map(job, "serial")  # warm
    state = {"job": job, "serial": _best(lambda: _map(job, "serial"), 2), "times": [], "control": _control()}
    _STATE["local"] = state
    return state


def _local_run(state) -> None:
    start = time.perf_counter()
    _map(state["job"], "local", workers=2)
    state["times"].append(time.perf_counter() - start)


def _local_note() -> str:
    s = _STATE["local"]
    return (f"speed-up on 2 workers = {s['serial'] / statistics.median(s['times']):.2f} (serial {s['serial']:.2f} s; "
            f"control: 2 pure-Python loops speed up {s['control']:.2f})")


def _dask_setup():
    import logging

    from distributed import Client, LocalCluster

    local = _STATE["local"] if "local" in _STATE else _local_setup()
    job = local["job"]
    while len(local["times"]) < 3:  # the local median, when only this benchmark runs
        _local_run(local)
    start = time.perf_counter()
    _map(job, "dask", workers=2)
    with_start = time.perf_counter() - start
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    client = Client(cluster)
    client.close()
    state = {"job": job, "cluster": cluster, "with_start": with_start, "times": []}
    _map(job, "dask", scheduler=cluster.scheduler_address)  # warm the workers
    _STATE["dask"] = state
    return state


def _dask_run(state) -> None:
    start = time.perf_counter()
    _map(state["job"], "dask", scheduler=state["cluster"].scheduler_address)
    state["times"].append(time.perf_counter() - start)


def _dask_budget(state) -> float:
    state["cluster"].close()
    return 1.3 * statistics.median(_STATE["local"]["times"])


def _dask_note() -> str:
    s, local = _STATE["dask"], statistics.median(_STATE["local"]["times"])
    return (f"dask / local = {statistics.median(s['times']) / local:.2f}; with the cluster's start "
            f"(--executor dask) {s['with_start']:.2f} s = {s['with_start'] / local:.2f} x local")


BENCHMARKS = [
    Benchmark("campaign.overhead", _overhead_run, budget=lambda s: 1.05 * s["direct"], setup=_overhead_setup,
              repeat=7, warmup=0, note=_overhead_note),
    Benchmark("campaign.local2", _local_run, budget=lambda s: s["serial"] / 1.8, setup=_local_setup,
              repeat=3, warmup=0, note=_local_note),
]
if importlib.util.find_spec("distributed") is not None:
    BENCHMARKS.append(Benchmark("campaign.dask2", _dask_run, budget=_dask_budget, setup=_dask_setup,
                                repeat=3, warmup=0, note=_dask_note))
