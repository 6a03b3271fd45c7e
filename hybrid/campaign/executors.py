"""Where a batch runs: worker processes of this machine, or a Dask cluster.

:func:`execute` maps a task function over chunks of work and yields each
chunk's result as it completes, on one of:

* ``local`` (default) — a :class:`concurrent.futures.ProcessPoolExecutor`
  with one worker per core (no dependency beyond the standard library);
* ``dask`` — a ``dask.distributed`` ``LocalCluster`` started for the batch
  (one single-threaded worker process per core), or, with ``scheduler``,
  an existing cluster (``tcp://HOST:PORT``); needs the ``dask`` extra;
* ``serial`` — this process, one chunk after the other (replays, tests).

The task function must be importable by the workers (a module-level
function); its job argument is sent with each chunk (Dask: scattered once to
every worker). Workers ignore Ctrl-C: an interrupt reaches the caller, which
stops handing out work and stops the workers (local worker processes are
terminated: the chunks they were running are lost, the finished ones kept).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Generator, Sequence
from typing import Any

from hybrid.errors import CampaignError

__all__ = ["execute", "chunked", "EXECUTORS", "default_workers"]

EXECUTORS = ("local", "dask", "serial")


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


def chunked(items: Sequence, workers: int, *, per_worker: int = 16, largest: int = 4) -> list[list]:
    """``items`` cut into consecutive chunks: about ``per_worker`` chunks per worker, none above ``largest``."""
    size = max(1, min(largest, len(items) // max(1, workers * per_worker)))
    return [list(items[k:k + size]) for k in range(0, len(items), size)]


def _ignore_interrupts() -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def execute(fn: Callable[[Any, list], Any], job: Any, chunks: Sequence[list], *, executor: str = "local",
            workers: int | None = None, scheduler: str | None = None) -> Generator[tuple[list, Any], None, None]:
    """Run ``fn(job, chunk)`` for every chunk; yield ``(chunk, result)`` in order of completion.

    Parameters
    ----------
    fn : callable
        A module-level function (pickled by reference).
    job : object
        Its first argument, the same for every chunk (picklable).
    chunks : sequence of list
        The work (see :func:`chunked`).
    executor : {"local", "dask", "serial"}
    workers : int, optional
        Worker processes (default: every core); not used with ``scheduler``.
    scheduler : str, optional
        Address of an existing Dask scheduler (implies ``executor="dask"``).

    Raises
    ------
    CampaignError
        An unknown executor, dask missing, a scheduler that cannot be reached (raised by
        this call, before any chunk runs; a Dask cluster is started or joined here).
    """
    if scheduler is not None:
        executor = "dask"
    if executor not in EXECUTORS:
        raise CampaignError(f"unknown executor {executor!r}; expected one of {list(EXECUTORS)}", where="--executor")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise CampaignError(f"expected a positive number of workers, found {workers!r}", where="--workers")
    workers = workers or default_workers()
    if executor == "serial":
        return ((chunk, fn(job, chunk)) for chunk in chunks)
    if executor == "local":
        return _local(fn, job, chunks, workers)
    client, cluster = dask_client(workers, scheduler)  # now, not on the first result: errors come first
    return _dask(fn, job, chunks, client, cluster)


def _local(fn, job, chunks, workers: int):
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    pool = ProcessPoolExecutor(max_workers=min(workers, max(1, len(chunks))), initializer=_ignore_interrupts)
    try:
        pending = {pool.submit(fn, job, chunk): chunk for chunk in chunks}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                yield pending.pop(future), future.result()
    except BaseException:  # Ctrl-C, or the consumer gave up: the running chunks' rows are not wanted
        for process in list((getattr(pool, "_processes", None) or {}).values()):
            process.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def dask_client(workers: int, scheduler: str | None):
    """A ``distributed.Client``: of the cluster at ``scheduler``, or of a new LocalCluster; and the cluster."""
    try:
        import logging

        from distributed import Client, LocalCluster
    except ImportError:
        raise CampaignError("the dask executor needs dask.distributed: found it not installed; "
                            "expected it installed, with: python3 -m pip install 'hybridctl[dask]'",
                            where="--scheduler" if scheduler else "--executor") from None
    if scheduler is not None:
        try:
            return Client(scheduler, timeout=10), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise CampaignError(f"cannot reach the Dask scheduler {scheduler!r}: found {exc}; "
                                f"expected a running scheduler at that address", where="--scheduler") from None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def _dask(fn, job, chunks, client, cluster):
    futures = []
    try:
        from distributed import as_completed

        shared = client.scatter(job, broadcast=True)
        futures = [client.submit(fn, shared, chunk, pure=False) for chunk in chunks]
        owner = {future.key: chunk for future, chunk in zip(futures, chunks)}
        for future in as_completed(futures):
            yield owner[future.key], future.result()
    finally:
        if futures:
            client.cancel(futures)
        client.close()
        if cluster is not None:
            cluster.close()
