"""The campaign executors' budgets (``python benchmarks/run.py campaign``); the ratios are in the notes.

Each benchmark times a *pair* — a baseline and the thing measured, in
alternating order in every sample, so both see the same machine (shared
machines change speed from one second to the next). The table's median is
of the pair; the budget is ``median(baseline) x (1 + allowed ratio)``, so the
row is within budget exactly when the pair's measured part is within its
allowed ratio of the baseline (up to the medians). The notes give the ratio
itself, from the medians of the two parts.

* ``campaign.overhead``: 8 runs of a small campaign (the default spec on the
  ``straight`` plan with slip, 6 s each) through
  :func:`hybrid.campaign.runner.run_chunk` in this process — plan, perturbed
  spec, simulation, row — against the same 8 simulations called directly
  (``simulate`` on the same perturbed inputs). Allowed: campaign <= 1.05 x
  direct (overhead <= 5 %).
* ``campaign.local2``: a 200-run campaign of short runs (2 s of simulated time
  each) on 2 local worker processes, pool start included, against the same
  campaign in this process. Allowed: local <= serial / 1.8 (speed-up >= 1.8).
  The note adds a control: the speed-up of two CPU-bound loops on two
  processes, i.e. what the machine gives two workers at that moment.
* ``campaign.dask2``: the same campaign on a dask.distributed LocalCluster
  of 2 single-threaded worker processes, started in the setup (the
  ``--scheduler`` path), against the local executor. Allowed: dask <= 1.3 x
  local. The note also gives the time with the cluster's start
  (``--executor dask``). Skipped without dask.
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
    from hybrid.sim.simulator import simulate

    spec, plans, levels = _context(job)
    campaign = job.campaign
    for index in indices:
        plan = run_plan(campaign, index, levels)
        run_spec, run_plan_ = apply(spec, plans[plan.trajectory], plan.values)
        simulate(run_spec, run_plan_, seed=plan.seed, duration=campaign.duration, progress=False)


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def _pair(state) -> None:
    """One sample: baseline and measured part, in alternating order."""
    first = len(state["base"]) % 2 == 0
    for part in (("base", "measured") if first else ("measured", "base")):
        state[part].append(_timed(state[f"run_{part}"]))


def _budget(allowed: float):
    return lambda state: statistics.median(state["base"]) * (1.0 + allowed)


def _ratio(name: str) -> float:
    s = _STATE[name]
    return statistics.median(s["measured"]) / statistics.median(s["base"])


def _overhead_setup():
    from hybrid.campaign.runner import run_chunk

    job = _job(6.0, 4)
    indices = list(range(8))
    _direct(job, indices)  # warm
    state = {"base": [], "measured": [], "run_base": lambda: _direct(job, indices),
             "run_measured": lambda: run_chunk(job, indices)}
    _STATE["overhead"] = state
    return state


def _overhead_note() -> str:
    ratio = _ratio("overhead")
    per_run = statistics.median(_STATE["overhead"]["base"]) / 8
    return f"campaign / direct = {ratio:.3f} (overhead {100 * (ratio - 1):+.1f} %, direct {per_run:.3f} s/run)"


def _map(job, executor: str, **kw) -> int:
    from hybrid.campaign.executors import chunked, execute
    from hybrid.campaign.runner import run_chunk

    chunks = chunked(list(range(job.campaign.total)), kw.get("workers") or 1)
    return sum(len(rows) for _, rows in execute(run_chunk, job, chunks, executor=executor, **kw))


def _control() -> float:
    """Speed-up of two CPU-bound loops (``sum(range(n))``) on 2 processes: what the machine gives
    two workers now (1 on a machine whose cores other jobs keep busy, 2 on an idle one)."""
    from concurrent.futures import ProcessPoolExecutor

    work = [range(40_000_000)] * 2
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(sum, [range(10)] * 2))  # workers started
        serial = _timed(lambda: list(map(sum, work)))
        return serial / _timed(lambda: list(pool.map(sum, work)))


def _campaign_job():
    if "job" not in _STATE:
        job = _job(2.0, 100)
        assert job.campaign.total == 200
        _map(job, "serial")  # warm
        _STATE["job"] = job
    return _STATE["job"]


def _local_setup():
    job = _campaign_job()
    state = {"base": [], "measured": [], "run_base": lambda: _map(job, "serial"),
             "run_measured": lambda: _map(job, "local", workers=2), "control": [_control()]}
    _STATE["local"] = state
    return state


def _local_note() -> str:
    s = _STATE["local"]
    s["control"].append(_control())
    return (f"speed-up on 2 workers = {1 / _ratio('local'):.2f} (serial {statistics.median(s['base']):.2f} s; "
            f"control: 2 CPU-bound loops speed up {min(s['control']):.2f} to {max(s['control']):.2f})")


def _dask_setup():
    import logging

    from distributed import Client, LocalCluster

    job = _campaign_job()
    with_start = _timed(lambda: _map(job, "dask", workers=2))
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    Client(cluster).close()
    _map(job, "dask", scheduler=cluster.scheduler_address)  # warm the workers
    state = {"base": [], "measured": [], "run_base": lambda: _map(job, "local", workers=2),
             "run_measured": lambda: _map(job, "dask", scheduler=cluster.scheduler_address),
             "cluster": cluster, "with_start": with_start}
    _STATE["dask"] = state
    return state


def _dask_budget(state) -> float:
    state["cluster"].close()
    return _budget(1.3)(state)


def _dask_note() -> str:
    s = _STATE["dask"]
    local = statistics.median(s["base"])
    return (f"dask / local = {_ratio('dask'):.2f}; with the cluster's start (--executor dask) "
            f"{s['with_start']:.2f} s = {s['with_start'] / local:.2f} x local")


BENCHMARKS = [
    Benchmark("campaign.overhead", _pair, budget=_budget(1.05), setup=_overhead_setup, repeat=9, warmup=0,
              note=_overhead_note),
    Benchmark("campaign.local2", _pair, budget=_budget(1 / 1.8), setup=_local_setup, repeat=5, warmup=0,
              note=_local_note),
]
if importlib.util.find_spec("distributed") is not None:
    BENCHMARKS.append(Benchmark("campaign.dask2", _pair, budget=_dask_budget, setup=_dask_setup,
                                repeat=5, warmup=0, note=_dask_note))
