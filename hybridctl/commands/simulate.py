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

Exit status: 0 success, 2 bad input (located message on stderr).
"""

from __future__ import annotations

import argparse
import importlib.util

__all__ = ["configure", "run", "trajectory_argument", "OUTPUTS"]

FORMATS = ("png", "svg")
#: The files ``--out DIR`` may hold: a directory holding anything else is never replaced.
OUTPUTS = frozenset({"trace.csv", "summary.json"} | {f"{stem}.{fmt}" for stem in ("path", "signals") for fmt in FORMATS})


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``simulate`` (no heavy imports)."""
    from hybridctl.commands.check import add_spec_argument

    add_spec_argument(parser)
    parser.add_argument("--trajectory", metavar="FILE",
                        help="trajectory file (default: the embedded one named by simulation.trajectory)")
    parser.add_argument("--out", metavar="DIR", help="write trace.csv, summary.json (and figures) into DIR")
    parser.add_argument("--plot", action="store_true", help="also draw the figures (needs --out)")
    parser.add_argument("--format", choices=FORMATS, default="png", help="figure format (default png)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--plant", choices=("kinematic", "dynamic"),
                        help="plant model (default: simulation.plant of the spec)")
    parser.add_argument("--seed", type=int, metavar="N", help="seed of sensor noise and slip")
    parser.add_argument("--duration", type=float, metavar="S", help="upper bound of simulated time (s)")


def trajectory_argument(spec, value: str | None):
    """Load the trajectory file ``value``, or the embedded one the spec's ``simulation.trajectory`` names."""
    from hybrid.trajectory import load_trajectory

    if value is not None:
        from pathlib import Path

        return load_trajectory(Path(value))
    from automata.errors import SpecError
    from hybridctl.resources import embedded_trajectories

    name = spec.simulation.get("trajectory", "default")
    known = embedded_trajectories()
    if name not in known:
        raise SpecError(f"no embedded trajectory {name!r}; expected one of {sorted(known)} "
                        "(or pass --trajectory FILE)", where=spec.where("simulation.trajectory"))
    return load_trajectory(known[name])


def _target(out: str):
    """The output directory ``out``, checked before the run: its parent exists, and it is new
    or holds nothing but the files of a previous run (never a directory of other files)."""
    import os
    from pathlib import Path

    from automata.errors import SimulationError

    if not out:
        raise SimulationError("expected a directory name, found an empty one", where="--out")
    target = Path(os.path.abspath(out))  # "." and ".." resolved, symbolic links kept
    if not target.name:
        raise SimulationError("cannot write into the root directory; name a new directory", where="--out")
    if not target.parent.is_dir():
        raise SimulationError(f"the parent directory of the output {out!r} does not exist", where="--out")
    if target.exists() and not target.is_dir():
        raise SimulationError(f"{out!r} exists and is not a directory", where="--out")
    if target.is_dir():
        others = sorted(p.name for p in target.iterdir() if p.name not in OUTPUTS or not p.is_file())
        if others:
            raise SimulationError(f"{out!r} holds files that are not a simulation's output ({', '.join(others[:3])}"
                                  f"{', ...' if len(others) > 3 else ''}); not replacing it", where="--out")
    return target


def _write(result, target, *, plot: bool, fmt: str, robot) -> None:
    """Write the outputs into a temporary sibling of ``target``, then move it into place."""
    import os
    import shutil
    import tempfile
    from pathlib import Path

    from automata.errors import SimulationError

    parent = target.parent
    try:
        staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=parent))
    except OSError as exc:
        raise SimulationError(f"cannot write here: {exc.strerror or exc}", where=str(target)) from None
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.chmod(staging, 0o777 & ~umask)
        result.to_csv(staging / "trace.csv")
        (staging / "summary.json").write_text(result.to_json() + "\n", encoding="utf-8")
        if plot:
            from hybrid.plotting import plot_result

            plot_result(result, staging, fmt=fmt, robot=robot)
        if target.exists():
            retired = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=parent))
            try:
                target.rename(retired / target.name)
                try:
                    staging.rename(target)
                except OSError:
                    (retired / target.name).rename(target)  # the previous output stays
                    raise
            finally:
                shutil.rmtree(retired, ignore_errors=True)
        else:
            staging.rename(target)
    except OSError as exc:
        shutil.rmtree(staging, ignore_errors=True)
        raise SimulationError(f"cannot write the output: {exc.strerror or exc}", where=str(target)) from None
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def run(args: argparse.Namespace) -> int:
    """Run ``simulate``; return the exit status."""
    from automata.errors import SimulationError
    from hybrid.robot import Robot
    from hybrid.simulator import simulate
    from hybridctl.commands.check import spec_argument

    if args.plot and not args.out:
        raise SimulationError("--plot needs --out DIR to write the figures into", where="--plot")
    if args.plot and importlib.util.find_spec("matplotlib") is None:
        raise SimulationError("--plot needs matplotlib, which is not installed; "
                              "install it with: python3 -m pip install 'hybridctl[plot]'", where="--plot")
    target = None if args.out is None else _target(args.out)
    spec = spec_argument(args.spec)
    plan = trajectory_argument(spec, args.trajectory)
    for mode in spec.automaton.modes.values():
        if mode.design is not None:
            mode.design.gain  # noqa: B018 - an infeasible design fails here, before any output
    robot = Robot.from_spec(spec)
    result = simulate(spec, plan, plant=args.plant, seed=args.seed, duration=args.duration)
    from verify.cache import fill_cache

    fill_cache(spec)  # the run designed every mode: spare the first `hybridctl verify` python-control
    if target is not None:
        _write(result, target, plot=args.plot, fmt=args.format, robot=robot)
    print(result.to_json() if args.json else result.text())
    return 0
