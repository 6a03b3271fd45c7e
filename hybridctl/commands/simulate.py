"""``hybridctl simulate [SPEC] [--trajectory FILE] [--out DIR] [--plot] [--json] [--plant P] [--seed N]``.

Runs the spec's supervisor over the robot along a trajectory and prints a
one-screen summary (``--json``: the summary as JSON). With no arguments: the
embedded default spec and the embedded trajectory its
``simulation.trajectory`` names — the seed's Fig. 4 scenario.

``--out DIR`` writes ``trace.csv``, ``summary.json`` and, with ``--plot``, the
figures (``path.png``, ``signals.png``). Everything is written into a
temporary directory beside ``DIR`` and moved into place only when complete:
on an error nothing is left behind, and an existing ``DIR`` is replaced only
by a complete new one — and only when it holds nothing but a previous run's
files (``OUTPUTS``): a directory of other files is refused (exit 2), untouched.
What ``DIR`` holds is recorded before the run and compared again at the
moment of the swap: a file written into it (or a ``DIR`` created) during the
run makes the swap refuse (exit 2) and leaves ``DIR`` as it is. SIGTERM or
SIGINT while writing removes the staging directory (exit 143, or the usual
interrupt); during
the swap itself they wait until it is done.

Exit status: 0 success, 2 bad input (located message on stderr).
"""

from __future__ import annotations

import argparse
import importlib.util
from typing import Any

__all__ = ["configure", "run", "OUTPUTS"]

FORMATS = ("png", "svg")
#: The files ``--out DIR`` may hold: a directory holding anything else is never replaced.
OUTPUTS = frozenset({"trace.csv", "summary.json"}
                    | {f"{stem}.{fmt}" for stem in ("path", "signals") for fmt in FORMATS})


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``simulate`` (no heavy imports)."""
    from hybridctl.arguments import add_spec_argument

    add_spec_argument(parser)
    parser.add_argument("--trajectory", metavar="FILE",
                        help="trajectory file or embedded name "
                             "(default: the embedded one named by simulation.trajectory)")
    parser.add_argument("--out", metavar="DIR", help="write trace.csv, summary.json (and figures) into DIR")
    parser.add_argument("--plot", action="store_true", help="also draw the figures (needs --out)")
    parser.add_argument("--format", choices=FORMATS, default="png", help="figure format (default png)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--plant", choices=("kinematic", "dynamic"),
                        help="plant model (default: simulation.plant of the spec)")
    parser.add_argument("--seed", type=int, metavar="N", help="seed of sensor noise and slip")
    parser.add_argument("--duration", type=float, metavar="S", help="upper bound of simulated time (s)")


def _target(out: str):
    """The output directory ``out``, checked before the run: its parent exists, and it is new
    or holds nothing but the files of a previous run (never a directory of other files).

    Returns
    -------
    (Path, dict or None)
        The absolute path and :func:`_snapshot` of what it holds now (None: it does not exist).
    """
    from hybrid.errors import SimulationError
    from hybrid.sim.folder import check_output_folder

    target = check_output_folder(out, own=lambda p: p.name in OUTPUTS and p.is_file(), whose="a simulation's",
                                 doing="replacing", error=SimulationError)
    return target, _snapshot(target)


def _snapshot(folder) -> dict | None:
    """What ``folder`` holds: ``{"": directory identity, name: (inode, size, mtime_ns, mode)}``, None if absent."""
    import os

    try:
        info = os.lstat(folder)
        entries = {entry.name: entry.stat(follow_symlinks=False) for entry in os.scandir(folder)}
    except FileNotFoundError:
        return None
    except NotADirectoryError:
        return {"": ("not a directory",)}
    out = {"": (info.st_dev, info.st_ino)}
    out.update({name: (e.st_ino, e.st_size, e.st_mtime_ns, e.st_mode) for name, e in entries.items()})
    return out


class _Terminated(BaseException):
    """SIGTERM arrived while the outputs were written."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


class _Signals:
    """SIGTERM raises :class:`_Terminated` and SIGINT ``KeyboardInterrupt`` while writing, but wait while ``critical``
    (between the two renames of the swap) so that the swap is never left half done."""

    def __init__(self) -> None:
        self.critical, self.pending = False, None
        self.saved: dict[int, Any] = {}

    def __enter__(self):
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            for signum in (signal.SIGTERM, signal.SIGINT):
                self.saved[signum] = signal.signal(signum, self._handle)
        return self

    def _handle(self, signum, frame) -> None:
        if self.critical:
            self.pending = signum
        else:
            self._raise(signum)

    @staticmethod
    def _raise(signum: int) -> None:
        import signal

        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise _Terminated(signum)

    def settle(self) -> None:
        """Leave the critical section; a signal that waited is raised now."""
        self.critical = False
        if self.pending is not None:
            self._raise(self.pending)

    def __exit__(self, *exc) -> None:
        import signal

        for signum, handler in self.saved.items():
            signal.signal(signum, handler)


def _changed(before: dict | None, target) -> str | None:
    """What differs between the pre-run snapshot ``before`` and ``target`` now, or None."""
    now = _snapshot(target)
    if now == before:
        return None
    if before is None:
        return "found it created during the run"
    if now is None:
        return "it was removed during the run"
    if now.get("") != before.get(""):
        return "it was replaced during the run"
    added = sorted(set(now) - set(before))
    if added:
        return f"{', '.join(added[:3])}{', ...' if len(added) > 3 else ''} appeared in it during the run"
    altered = sorted(name for name in now if now[name] != before.get(name))
    removed = sorted(set(before) - set(now))
    return f"{', '.join((altered + removed)[:3])} changed in it during the run"


def _write(result, target, before, *, plot: bool, fmt: str, robot) -> None:
    """Write the outputs into a temporary sibling of ``target``, then swap it into place.

    Nothing this run did not create is deleted or overwritten: at the swap ``target``
    must hold exactly what it held before the run (:func:`_snapshot`), else the swap is
    refused (exit 2) and ``target`` is left as it is. SIGTERM or SIGINT while writing
    removes the staging directory (exit 128 + signal); during the swap they wait for it.
    """
    import os
    import shutil
    import tempfile
    from pathlib import Path

    from hybrid.errors import SimulationError

    parent = target.parent
    with _Signals() as signals:
        try:
            staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=parent))
        except OSError as exc:
            raise SimulationError(f"cannot write here: found {exc.strerror or exc}; expected a writable folder",
                                  where=str(target)) from None
        swapped = False
        try:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(staging, 0o777 & ~umask)
            result.to_csv(staging / "trace.csv")
            (staging / "summary.json").write_text(result.to_json() + "\n", encoding="utf-8")
            if plot:
                from hybrid.sim.plotting import plot_result

                plot_result(result, staging, fmt=fmt, robot=robot)
            signals.critical = True
            _swap(staging, target, before)
            swapped = True
            signals.settle()
        except OSError as exc:
            shutil.rmtree(staging, ignore_errors=True)
            raise SimulationError(f"cannot write the output: found {exc.strerror or exc}; expected a writable folder",
                                  where=str(target)) from None
        except _Terminated as stop:
            import sys

            shutil.rmtree(staging, ignore_errors=True)
            state = "holds the complete new output" if swapped else "was left as it was"
            print(f"hybridctl simulate: terminated (signal {stop.signum}) while writing; "
                  f"{str(target)!r} {state}", file=sys.stderr)
            raise SystemExit(128 + stop.signum) from None
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise


def _swap(staging, target, before) -> None:
    """Move ``staging`` to ``target``, retiring a previous output that is exactly ``before``."""
    import os
    import tempfile
    from pathlib import Path

    from hybrid.errors import SimulationError

    def refuse(why: str) -> SimulationError:
        return SimulationError(f"not replacing {str(target)!r}: {why}; the run's output was not written "
                               "(expected the directory as it was when the run started)", where="--out")

    why = _changed(before, target)
    if why is not None:
        raise refuse(why)
    if before is None:
        if os.path.lexists(target):              # appeared since the check: never rename over it
            raise refuse("found it created during the run")
        staging.rename(target)
        return
    retired = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
    old = retired / target.name
    target.rename(old)
    why = _changed(before, old)                   # nothing can enter it under its retired name
    if why is not None:
        old.rename(target)
        os.rmdir(retired)
        raise refuse(why)
    try:
        staging.rename(target)
    except OSError:
        old.rename(target)                        # the previous output stays
        os.rmdir(retired)
        raise
    for name, identity in before.items():        # only the files of the snapshot, each unchanged
        if name and _snapshot_entry(old / name) == identity:
            os.unlink(old / name)
    try:
        os.rmdir(old)
        os.rmdir(retired)
    except OSError:
        raise SimulationError(f"the output was written, but found files that appeared in the previous "
                              f"{target.name!r} while it was replaced; they were kept in {str(old)!r} (expected "
                              "no writer in the folder during a run)", where="--out") from None


def _snapshot_entry(path):
    import os

    try:
        e = os.lstat(path)
    except FileNotFoundError:
        return None
    return (e.st_ino, e.st_size, e.st_mtime_ns, e.st_mode)


def run(args: argparse.Namespace) -> int:
    """Run ``simulate``; return the exit status."""
    from hybrid.errors import SimulationError
    from hybrid.settings import settings_of
    from hybrid.sim.simulator import simulate
    from hybridctl.arguments import spec_argument, spec_trajectory

    if args.plot and not args.out:
        raise SimulationError("found --plot without --out; expected --out DIR to write the figures into",
                              where="--plot")
    if args.plot and importlib.util.find_spec("matplotlib") is None:
        raise SimulationError("--plot needs matplotlib: found it not installed; "
                              "expected it installed, with: python3 -m pip install 'hybridctl[plot]'", where="--plot")
    target, before = (None, None) if args.out is None else _target(args.out)
    spec = spec_argument(args.spec)
    plan = spec_trajectory(spec, args.trajectory)
    from verify.cache import fill_cache

    # checked K and P from the cache or the shipped table (else designed now, and cached):
    # the run then needs no python-control, nor does the first `hybridctl verify`
    fill_cache(spec)
    for mode in spec.automaton.modes.values():
        if mode.design is not None:
            mode.design.gain  # noqa: B018 - an infeasible design fails here, before any output
    robot = settings_of(spec).robot
    result = simulate(spec, plan, plant=args.plant, seed=args.seed, duration=args.duration)
    if target is not None:
        _write(result, target, before, plot=args.plot, fmt=args.format, robot=robot)
    print(result.to_json() if args.json else result.text())
    return 0
