"""``hybridctl simulate [SPEC] [--trajectory FILE] [--out DIR] [--plot] [--json] [--plant P] [--seed N]``.

Runs the spec's supervisor over the robot along a trajectory and prints a
one-screen summary (``--json``: the summary as JSON). With no arguments: the
embedded default spec and the embedded trajectory its
``simulation.trajectory`` names — the seed's Fig. 4 scenario.

``--out DIR`` writes ``trace.csv``, ``summary.json`` and, with ``--plot``, the
figures (``path.png``, ``signals.png``). Everything is written into a
temporary directory beside ``DIR`` and moved into place only when complete:
on an error nothing is left behind, and an existing ``DIR`` is replaced only
by a complete new one.

Exit status: 0 success, 2 bad input (located message on stderr).
"""

from __future__ import annotations

import argparse

__all__ = ["configure", "run", "trajectory_argument"]


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``simulate`` (no heavy imports)."""
    parser.add_argument("spec", nargs="?", metavar="SPEC", help="spec file (default: the embedded default spec)")
    parser.add_argument("--trajectory", metavar="FILE",
                        help="trajectory file (default: the embedded one named by simulation.trajectory)")
    parser.add_argument("--out", metavar="DIR", help="write trace.csv, summary.json (and figures) into DIR")
    parser.add_argument("--plot", action="store_true", help="also draw the figures (needs --out)")
    parser.add_argument("--format", choices=("png", "svg"), default="png", help="figure format (default png)")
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


def _write(result, out: str, *, plot: bool, fmt: str, robot) -> None:
    """Write the outputs into a temporary sibling of ``out``, then move it into place."""
    import os
    import shutil
    import tempfile
    from pathlib import Path

    from automata.errors import SimulationError

    target = Path(out)
    parent = target.resolve().parent
    if not parent.is_dir():
        raise SimulationError(f"the parent directory of the output {str(target)!r} does not exist", where="--out")
    if target.exists() and not target.is_dir():
        raise SimulationError(f"{str(target)!r} exists and is not a directory", where="--out")
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(staging, 0o777 & ~umask)
    try:
        result.to_csv(staging / "trace.csv")
        (staging / "summary.json").write_text(result.to_json() + "\n", encoding="utf-8")
        if plot:
            from hybrid.plotting import plot_result

            plot_result(result, staging, fmt=fmt, robot=robot)
        if target.exists():
            retired = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=parent))
            target.rename(retired / target.name)
            staging.rename(target)
            shutil.rmtree(retired, ignore_errors=True)
        else:
            staging.rename(target)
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
    spec = spec_argument(args.spec)
    for mode in spec.automaton.modes.values():
        if mode.design is not None:
            mode.design.gain  # noqa: B018 - an infeasible design fails here, before any output
    plan = trajectory_argument(spec, args.trajectory)
    robot = Robot.from_spec(spec)
    result = simulate(spec, plan, plant=args.plant, seed=args.seed, duration=args.duration)
    if args.out:
        _write(result, args.out, plot=args.plot, fmt=args.format, robot=robot)
    print(result.to_json() if args.json else result.text())
    return 0
