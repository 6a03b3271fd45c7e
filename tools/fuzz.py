"""Mutation fuzzing of the shipped inputs: no traceback, no hang, bounded memory.

``python -m tools.fuzz --cases 10000 --seed 1 [--cli 400] [--jobs 2]`` runs
seeded mutations (:mod:`tools.mutate`) of ``specs/field_robot.yaml``,
``specs/trajectories/*.yaml``, ``specs/wheelsets/*.yaml`` and
``specs/campaigns/*.yaml`` through the library — the loader of the kind, then
for specs and trajectories ``verify.check_trajectory`` and a short
``hybrid.sim.simulator.simulate`` (2 s), for wheel sets ``WheelSet.degrees``, for
campaigns the plans of their first and last runs — and prints the counts of
outcomes:

* ``accepted`` — every stage ran;
* ``located error`` — a :class:`~automata.errors.HybridctlError` whose message
  has a location and says what was found and what was expected (:data:`FOUND`,
  :data:`EXPECTED`; a warning's text is never such a message);
* ``unlocated error`` — a project error without a location, or without found or expected;
* ``uncaught`` — any other exception (its type and the innermost project frame);
* ``hang`` — the case took longer than ``--timeout`` (10 s); its worker is killed;
* ``memory`` — ``MemoryError`` under the worker's address-space limit
  (``RLIMIT_AS``, 1 GB), or the worker died.

Cases run in worker processes (``--jobs``); a fixed list of special paths
(``/dev/zero``, ``/dev/urandom``, a FIFO without a writer, a directory, a
300-character file name) runs first for every kind. ``--cli N`` runs N
sampled cases through ``python -m hybridctl`` (check, verify, simulate,
graph, mobility, campaign ``--run 0``) and counts tracebacks, exit codes outside {0, 1, 2, 3},
kills for time or memory, and stderr messages that are warnings rather than
located errors.
"""

from __future__ import annotations

import argparse
import collections
import multiprocessing
import os
import re
import sys
import tempfile
import time
import traceback
from multiprocessing.connection import wait
from pathlib import Path

from tools.mutate import ROOT, make_case

__all__ = ["run_library", "run_cli", "run_case", "main", "SPECIALS", "FOUND", "EXPECTED", "complete"]

TIMEOUT = 10.0
#: Control ticks a ``verify`` case's synthesis of a fix may run (a few seconds: a case measures the
#: input handling, not the search; the verifier's default budget can take a minute).
CLI_SYNTHESIS_BUDGET = 50_000
MEMORY = 1 << 30
SPECIALS = ("/dev/zero", "/dev/urandom", "<fifo>", "<directory>", "<long-name>")
OUTCOMES = ("accepted", "located error", "unlocated error", "uncaught", "hang", "memory")
#: The "found" half of a message: the word, or an "unknown NAME 'value'" that names what was found.
FOUND = re.compile(r"\bfound\b|\bunknown\b")
#: The "expected" half: the word, the limit, or a suggestion.
EXPECTED = re.compile(r"\bexpected\b|\bthe limit is\b|\bdid you mean\b")
_STATE: dict = {}


def _limit_worker(memory: int) -> None:
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[name] = "1"
    if memory:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))


def complete(message: str) -> bool:
    """Whether an error message says what was found and what was expected (and is no warning's text)."""
    return bool(FOUND.search(message) and EXPECTED.search(message)) and "Warning" not in message


def _where(exc: BaseException) -> str:
    """The innermost frame of the traceback inside the repository."""
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if f.filename.startswith(str(ROOT))
              and "/tools/" not in f.filename]
    if not frames:
        frames = traceback.extract_tb(exc.__traceback__)[-1:]
    if not frames:
        return "?"
    frame = frames[-1]
    return f"{os.path.relpath(frame.filename, ROOT)}:{frame.lineno} {frame.name}"


def run_case(kind: str, path: str) -> tuple[str, str]:
    """Run one input file through the library; return ``(outcome, detail)``.

    Parameters
    ----------
    kind : {"spec", "trajectory", "wheelset", "campaign"}
    path : str
        The input file.
    """
    import warnings

    from automata.errors import HybridctlError

    stage = "load"
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            if kind == "wheelset":
                from hybrid.robot.wheels import load_wheelset

                load_wheelset(Path(path)).degrees()
            elif kind == "campaign":
                from hybrid.campaign import load_campaign, run_plan
                from hybridctl.resources import default_spec_path, embedded_trajectories

                campaign = load_campaign(Path(path), default_spec=default_spec_path(),
                                         embedded=embedded_trajectories())
                stage = "run_plan"
                run_plan(campaign, 0)
                run_plan(campaign, campaign.total - 1)
            else:
                from automata import load_spec
                from hybrid.plan.format import load_trajectory
                from hybrid.sim.simulator import simulate
                from verify import check_trajectory

                if kind == "spec":
                    spec = load_spec(Path(path))
                    plan = _STATE.setdefault("plan", load_trajectory(ROOT / "specs/trajectories/straight.yaml"))
                else:
                    spec = _STATE.setdefault("spec", load_spec(ROOT / "specs/field_robot.yaml"))
                    plan = load_trajectory(Path(path))
                stage = "check_trajectory"
                check_trajectory(spec, plan, timeout=3.0)
                stage = "simulate"
                simulate(spec, plan, duration=2.0, progress=False)
        noisy = sorted({w.category.__name__ for w in caught if issubclass(w.category, RuntimeWarning)})
        return "accepted", ("warnings: " + ", ".join(noisy)) if noisy else ""
    except MemoryError:
        return "memory", f"MemoryError in {stage}"
    except HybridctlError as exc:
        clean = bool(exc.where) and complete(exc.message)
        return ("located error" if clean else "unlocated error"), f"{type(exc).__name__}: {str(exc)[:200]}"
    except Exception as exc:  # noqa: BLE001 - the point of the harness
        return "uncaught", f"{type(exc).__name__} in {stage} at {_where(exc)}: {str(exc)[:120]}"


def _special(kind: str, name: str, folder: str) -> str:
    if name == "<fifo>":
        path = os.path.join(folder, "fifo.yaml")
        if not os.path.exists(path):
            os.mkfifo(path)
        return path
    if name == "<directory>":
        return folder
    if name == "<long-name>":
        return os.path.join(folder, "x" * 300 + ".yaml")
    return name


def _peak_mb(who: int | None = None) -> float:
    """Peak resident memory (MB) of this process, or of its waited-for children (``RUSAGE_CHILDREN``)."""
    import resource

    return resource.getrusage(resource.RUSAGE_SELF if who is None else who).ru_maxrss / 1024.0


def _warm_up() -> None:
    """Import and exercise the library once (python-control, z3, the certificate cache), so that
    a case's time limit measures the case, not the worker's start."""
    for kind, source in (("trajectory", "specs/trajectories/straight.yaml"),
                         ("trajectory", "specs/trajectories/stop_start_intervals.yaml"),
                         ("spec", "specs/field_robot.yaml"), ("wheelset", "specs/wheelsets/tricycle.yaml"),
                         ("campaign", "specs/campaigns/margins.yaml")):
        run_case(kind, str(ROOT / source))


def _worker(conn, memory: int, cache: str) -> None:
    _limit_worker(memory)
    os.environ["HYBRIDCTL_CACHE_DIR"] = cache
    folder = tempfile.mkdtemp(prefix="hybridctl-fuzz-")
    _warm_up()
    conn.send("ready")
    while True:
        try:
            task = conn.recv()
        except EOFError:
            return
        if task is None:
            return
        seed, index, light = task
        if isinstance(index, tuple):
            kind, name = index
            path = _special(kind, name, folder)
        else:
            case = make_case(seed, index, light=light)
            kind, path = case.kind, os.path.join(folder, "case.yaml")
            with open(path, "wb") as handle:
                handle.write(case.data)
        conn.send((*run_case(kind, path), _peak_mb()))


class _Pool:
    """Worker processes with a per-case deadline: a late worker is killed and replaced."""

    def __init__(self, jobs: int, timeout: float, memory: int) -> None:
        # spawn, not fork: a worker starts small (RLIMIT_AS counts the address space a fork inherits)
        self.context = multiprocessing.get_context("spawn")
        self.timeout, self.memory = timeout, memory
        self.peak_mb = 0.0
        self.cache = tempfile.mkdtemp(prefix="hybridctl-fuzz-cache-")
        self.workers = [self._start() for _ in range(jobs)]

    def _start(self):
        ours, theirs = self.context.Pipe()
        process = self.context.Process(target=_worker, args=(theirs, self.memory, self.cache), daemon=True)
        process.start()
        theirs.close()
        if not ours.poll(300) or ours.recv() != "ready":
            raise RuntimeError("a fuzz worker did not start")
        return {"process": process, "conn": ours, "task": None, "deadline": 0.0}

    def run(self, tasks):
        """Yield ``(task, outcome, detail, seconds)`` for every task (in completion order); the
        workers' peak resident memory is kept in ``self.peak_mb``."""
        pending = list(reversed(tasks))
        busy = 0
        while pending or busy:
            for worker in self.workers:
                if worker["task"] is None and pending:
                    worker["task"], worker["start"] = pending.pop(), time.monotonic()
                    worker["deadline"] = worker["start"] + self.timeout
                    worker["conn"].send(worker["task"])
                    busy += 1
            live = {w["conn"]: w for w in self.workers if w["task"] is not None}
            soonest = min(w["deadline"] for w in live.values())
            ready = wait(list(live), timeout=max(0.0, soonest - time.monotonic()))
            for k, worker in enumerate(self.workers):
                if worker["task"] is None:
                    continue
                task, spent = worker["task"], time.monotonic() - worker["start"]
                if worker["conn"] in ready:
                    try:
                        outcome, detail, peak = worker["conn"].recv()
                        self.peak_mb = max(self.peak_mb, peak)
                    except (EOFError, OSError):
                        code = worker["process"].exitcode
                        outcome, detail = "memory", f"worker died (exit {code})"
                        worker = self._replace(k)
                elif time.monotonic() >= worker["deadline"]:
                    outcome, detail = "hang", f"over {self.timeout:g} s"
                    worker = self._replace(k)
                else:
                    continue
                worker["task"] = None
                busy -= 1
                yield task, outcome, detail, spent

    def _replace(self, k: int):
        old = self.workers[k]
        old["process"].kill()
        old["process"].join()
        old["conn"].close()
        self.workers[k] = self._start()
        return self.workers[k]

    def close(self) -> None:
        import shutil

        for worker in self.workers:
            try:
                worker["conn"].send(None)
            except OSError:
                pass
            worker["process"].join(timeout=5)
            if worker["process"].is_alive():
                worker["process"].kill()
        shutil.rmtree(self.cache, ignore_errors=True)


def run_library(cases: int, seed: int, *, jobs: int = 2, timeout: float = TIMEOUT, memory: int = MEMORY,
                specials: bool = True, light: bool = False) -> dict:
    """Run ``cases`` seeded cases (and the special paths) through the library.

    ``light``: smaller waypoint-count mutations (:func:`tools.mutate.make_case`), for the test suite.

    Returns
    -------
    dict
        ``counts`` (outcome -> number), ``failures`` (outcome -> list of
        ``(case, detail)``), ``seconds``.
    """
    tasks = [(seed, (kind, name), light) for kind in ("spec", "trajectory", "wheelset", "campaign")
             for name in SPECIALS] \
        if specials else []
    tasks += [(seed, index, light) for index in range(cases)]
    counts = collections.Counter({name: 0 for name in OUTCOMES})
    failures: dict = collections.defaultdict(list)
    warned = 0
    began = time.monotonic()
    pool = _Pool(jobs, timeout, memory)
    try:
        for (_, index, _), outcome, detail, _ in pool.run(tasks):
            counts[outcome] += 1
            warned += detail.startswith("warnings:")
            if outcome not in ("accepted", "located error"):
                failures[outcome].append((index, detail))
    finally:
        pool.close()
    return {"counts": dict(counts), "failures": dict(failures), "warned": warned,
            "seconds": time.monotonic() - began, "peak_mb": pool.peak_mb}


def run_cli(cases: int, seed: int, *, jobs: int = 2, timeout: float = TIMEOUT, memory: int = MEMORY) -> dict:
    """Run ``cases`` sampled cases through ``python -m hybridctl``; count what a user would see."""
    import subprocess
    from concurrent.futures import ThreadPoolExecutor

    folder = Path(tempfile.mkdtemp(prefix="hybridctl-fuzz-cli-"))
    env = dict(os.environ, HYBRIDCTL_CACHE_DIR=str(folder / "cache"), PYTHONPATH=str(ROOT),
               OPENBLAS_NUM_THREADS="1")
    bounds = ("--timeout", "3", "--synthesis-budget", str(CLI_SYNTHESIS_BUDGET))
    commands = {"spec": (("check", "{}"), ("verify", str(ROOT / "specs/trajectories/straight.yaml"), "--spec", "{}",
                                           *bounds),
                         ("simulate", "{}", "--duration", "2"), ("graph", "{}")),
                "trajectory": (("verify", "{}", *bounds), ("simulate", "--trajectory", "{}", "--duration", "2")),
                "wheelset": (("mobility", "{}"),),
                "campaign": (("campaign", "{}", "--run", "0", "--json"),)}

    def limit() -> None:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    def one(index: int):
        case = make_case(seed, 7_000_000 + index)
        path = folder / f"case{index}.yaml"
        path.write_bytes(case.data)
        choices = commands[case.kind]
        argv = [a.replace("{}", str(path)) for a in choices[index % len(choices)]]
        try:
            done = subprocess.run([sys.executable, "-m", "hybridctl", *argv], cwd=folder, env=env,
                                  capture_output=True, text=True, errors="replace", timeout=timeout,
                                  preexec_fn=limit)
        except subprocess.TimeoutExpired:
            return "killed", (index, argv[0], "timeout")
        finally:
            path.unlink(missing_ok=True)
        if "Traceback (most recent call last)" in done.stderr:
            last = done.stderr.strip().splitlines()[-1][:160]
            return "traceback", (index, argv[0], f"exit {done.returncode}: {last}")
        if done.returncode not in (0, 1, 2, 3):
            return "bad exit", (index, argv[0], f"exit {done.returncode}")
        if "Warning" in done.stderr:
            return "warning message", (index, argv[0], done.stderr.strip()[:160])
        first = (done.stderr.strip().splitlines() or [""])[0]
        if done.returncode == 2 and not (first.startswith(f"hybridctl {argv[0]}: error: ") and complete(first)):
            return "unlocated message", (index, argv[0], first[:160])
        return f"exit {done.returncode}", None

    counts = collections.Counter()
    failures: dict = collections.defaultdict(list)
    began = time.monotonic()
    with ThreadPoolExecutor(jobs) as executor:
        for outcome, detail in executor.map(one, range(cases)):
            counts[outcome] += 1
            if detail is not None:
                failures[outcome].append(detail)
    import shutil

    shutil.rmtree(folder, ignore_errors=True)
    import resource

    return {"counts": dict(counts), "failures": dict(failures), "seconds": time.monotonic() - began,
            "peak_mb": _peak_mb(resource.RUSAGE_CHILDREN)}


def _table(title: str, counts: dict) -> str:
    rows = [f"| {title} | count |", "| --- | --- |"]
    rows += [f"| {name} | {count} |" for name, count in counts.items()]
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    """Command line of the fuzzer; exit 1 when any case was not accepted or a clean located error."""
    parser = argparse.ArgumentParser(prog="python -m tools.fuzz", description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1000, help="library cases (default 1000)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--cli", type=int, default=0, metavar="N", help="also run N cases through the CLI")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--timeout", type=float, default=TIMEOUT, help="seconds per case (default 10)")
    parser.add_argument("--memory", type=int, default=MEMORY >> 20, help="MB per worker (default 1024)")
    parser.add_argument("--show", type=int, default=5, help="failures listed per outcome (default 5)")
    args = parser.parse_args(argv)
    library = run_library(args.cases, args.seed, jobs=args.jobs, timeout=args.timeout, memory=args.memory << 20)
    print(_table("library outcome", library["counts"]))
    print(f"\n{sum(library['counts'].values())} cases in {library['seconds']:.1f} s; "
          f"{library['warned']} accepted with a RuntimeWarning; peak worker memory {library['peak_mb']:.0f} MB")
    bad = sum(library["counts"][k] for k in ("uncaught", "hang", "memory", "unlocated error"))
    for outcome, items in library["failures"].items():
        kinds = collections.Counter(re.sub(r":\d+ ", " ", d.split(": ")[0]) for _, d in items)
        print(f"\n{outcome}: {len(items)}")
        for what, count in kinds.most_common(args.show * 3):
            print(f"  {count:5d}  {what}")
        for index, detail in items[:args.show]:
            print(f"    case {index}: {detail}")
    if args.cli:
        cli = run_cli(args.cli, args.seed, jobs=args.jobs, timeout=args.timeout, memory=args.memory << 20)
        print("\n" + _table("CLI outcome", dict(sorted(cli["counts"].items()))))
        print(f"\n{args.cli} CLI runs in {cli['seconds']:.1f} s; peak memory of a run {cli['peak_mb']:.0f} MB")
        for outcome, items in cli["failures"].items():
            print(f"\n{outcome}: {len(items)}")
            for detail in items[:args.show]:
                print(f"    {detail}")
        bad += sum(len(v) for k, v in cli["failures"].items())
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
