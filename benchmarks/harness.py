"""A small benchmark harness: medians over repeated samples, compared with budgets."""

from __future__ import annotations

import statistics
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["Benchmark", "Measurement", "measure", "format_table", "command_cwd", "seconds_text"]


@dataclass(frozen=True)
class Benchmark:
    """One timed operation.

    Parameters
    ----------
    name : str
        Shown in the table (``guards.tick``).
    run : callable
        ``run(state)``: the operation timed.
    budget : float or callable
        Largest acceptable median, seconds per call; a callable ``budget(state) -> float``
        is called after ``setup`` (a budget relative to a baseline measured there).
    setup : callable, optional
        ``setup() -> state``, not timed.
    number : int
        Calls of ``run`` in one sample; the sample time is divided by it.
    repeat : int
        Samples taken; the median is reported.
    warmup : int
        Untimed calls before sampling.
    note : str or callable
        Printed beside the row (a growth curve, a size); a callable
        ``note() -> str`` is called only when the benchmark is measured.
    clock : callable
        Seconds read before and after a sample (default ``time.perf_counter``, wall time;
        e.g. the CPU time of finished child processes for a command's CPU budget).
    """

    name: str
    run: Callable[[Any], Any]
    budget: float | Callable[[Any], float]
    setup: Callable[[], Any] = field(default=lambda: None)
    number: int = 1
    repeat: int = 15
    warmup: int = 1
    note: str | Callable[[], str] = ""
    clock: Callable[[], float] = time.perf_counter


@dataclass(frozen=True)
class Measurement:
    """The result of one benchmark: median and spread of the per-call time."""

    name: str
    median: float
    low: float
    high: float
    budget: float
    note: str = ""

    @property
    def ratio(self) -> float:
        """median / budget: below 1 is within budget."""
        return self.median / self.budget

    @property
    def ok(self) -> bool:
        """Whether the median is within budget."""
        return self.median <= self.budget


def measure(bench: Benchmark) -> Measurement:
    """Time ``bench`` and return its median per-call time."""
    state = bench.setup()
    for _ in range(bench.warmup):
        bench.run(state)
    samples = []
    for _ in range(bench.repeat):
        start = bench.clock()
        for _ in range(bench.number):
            bench.run(state)
        samples.append((bench.clock() - start) / bench.number)
    note = bench.note() if callable(bench.note) else bench.note
    budget = bench.budget(state) if callable(bench.budget) else bench.budget
    return Measurement(bench.name, statistics.median(samples), min(samples), max(samples),
                       budget, note)


def command_cwd() -> Path:
    """Where a benchmark starts ``python -m hybridctl``: the source tree when this process imports it,
    else (``run.py --installed``) a folder outside it, so that the child imports the same package."""
    import hybrid

    root = Path(__file__).resolve().parent.parent
    return root if Path(hybrid.__file__).resolve().is_relative_to(root) else Path(tempfile.gettempdir())


def seconds_text(value: float) -> str:
    """A time with its unit (s, ms, µs, ns), 8 digits wide and two decimals."""
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if value >= scale:
            return f"{value / scale:8.2f} {unit}"
    return f"{value / 1e-9:8.2f} ns"


def format_table(rows: list[Measurement]) -> str:
    """The table printed by ``benchmarks/run.py``."""
    width = max([len(r.name) for r in rows] + [9])
    lines = [f"{'benchmark':<{width}}  {'median':>11}  {'min':>11}  {'budget':>11}  {'ratio':>6}  status"]
    for r in rows:
        status = "ok" if r.ok else "OVER"
        lines.append(f"{r.name:<{width}}  {seconds_text(r.median)}  {seconds_text(r.low)}  "
                     f"{seconds_text(r.budget)}  {r.ratio:6.2f}  {status}" + (f"  {r.note}" if r.note else ""))
    return "\n".join(lines)
