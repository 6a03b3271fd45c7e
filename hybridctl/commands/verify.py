"""``hybridctl verify TRAJECTORY``: check a trajectory for switching stability.

Exit status: 0 SAFE, 1 UNSAFE, 2 bad input (printed by :func:`hybridctl.cli.main`),
3 UNKNOWN (the solver timed out or gave up: never read as SAFE).

Several TRAJECTORY arguments, a directory or a glob verify a batch of plans
on the campaign executors (:mod:`hybridctl.batch_verify`: one JSON line per
plan and a summary; exit status the worst verdict, 2 > 3 > 1 > 0).
"""

from __future__ import annotations

import argparse
import math

__all__ = ["configure", "run"]


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``verify`` (no heavy imports)."""
    parser.add_argument("trajectory", metavar="TRAJECTORY", nargs="+",
                        help="trajectory file, or the name of an embedded one (default, straight, ...); "
                             "several, a directory or a glob: a batch (one JSON line per plan)")
    parser.add_argument("--spec", metavar="SPEC", help="spec file (default: the embedded default spec)")
    parser.add_argument("--json", action="store_true",
                        help="print verdict, trace, invariant, timings and solver versions as JSON")
    parser.add_argument("--symbolic", action="store_true",
                        help="use the z3 model (automatic when durations are intervals)")
    parser.add_argument("--explain", action="store_true", help="print the timed trace and notes")
    parser.add_argument("--replay", action="store_true",
                        help="replay a counterexample in the simulator: real or spurious")
    parser.add_argument("--no-fix", action="store_true", help="do not synthesize a fix when UNSAFE")
    parser.add_argument("--composition", metavar="FILE",
                        help="write the abstraction x planner composition (.json or .dot)")
    parser.add_argument("--timeout", type=_seconds, default=10.0, metavar="S",
                        help="wall-clock timeout in seconds of the z3 solver of the symbolic check only (default "
                             "10); on timeout: UNKNOWN, exit 3 (the synthesis of a fix has --synthesis-budget)")
    parser.add_argument("--horizon", type=_span, default=None, metavar="S",
                        help="span above each synthesized minimum duration that the fix's threshold scan checks "
                             "SAFE at every control period (default 0.2 s, at most 60)")
    parser.add_argument("--synthesis-budget", type=_budget, default=None, metavar="N",
                        help="control ticks the synthesis of a fix may run in all its trial runs (default 1000000); "
                             "counted, not timed: the same plan gives the same fix on any machine")
    parser.add_argument("--max-ticks", type=_count, default=None, metavar="N",
                        help="largest run in control ticks (default 100000: 2000 s of plan at 50 Hz)")
    parser.add_argument("--plant", choices=("kinematic", "dynamic"),
                        help="the nominal plant the loop is verified on (default: the spec's simulation.plant)")
    from hybridctl.commands.campaign import add_executor_arguments

    add_executor_arguments(parser)  # used by a batch of plans


def _number(value: str) -> float:
    """``value`` as a float, NaN when it is none."""
    try:
        return float(value)
    except ValueError:
        return math.nan


def _seconds(value: str) -> float:
    """A positive finite number of seconds (argparse type: a usage error otherwise)."""
    seconds = _number(value)
    if not (math.isfinite(seconds) and seconds > 0.0):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, found {value!r}")
    return seconds


def _span(value: str) -> float:
    """A threshold-scan horizon (argparse type), checked by the synthesis' own rule (a usage error otherwise)."""
    from verify.errors import VerificationError
    from verify.synthesis import checked_horizon

    number = _number(value)
    try:
        return checked_horizon(value if math.isnan(number) else number)   # not a number: found as given
    except VerificationError as exc:
        raise argparse.ArgumentTypeError(exc.message) from None


def _budget(value: str) -> int:
    """A synthesis budget (argparse type), checked by the synthesis' own rule (a usage error otherwise)."""
    from verify.errors import VerificationError
    from verify.synthesis import checked_budget

    try:
        return checked_budget(int(value) if value.strip().lstrip("+-").isdigit() else value)  # else: found as given
    except VerificationError as exc:
        raise argparse.ArgumentTypeError(exc.message) from None


def _count(value: str) -> int:
    """A positive integer (argparse type: a usage error otherwise)."""
    try:
        count = int(value)
    except ValueError:
        count = 0
    if count < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, found {value!r}")
    return count


def _composition_path(target: str):
    """The ``--composition`` file, checked before the verification runs."""
    from pathlib import Path

    from verify.errors import VerificationError

    path = Path(target)
    if path.suffix not in (".json", ".dot"):
        raise VerificationError(f"found the composition file {path.name!r}; expected a name ending in .json or .dot",
                                where="--composition")
    if not path.absolute().parent.is_dir():
        raise VerificationError(f"found no parent directory of {target!r}; expected an existing directory",
                                where="--composition")
    if path.is_dir():
        raise VerificationError(f"found {target!r}, a directory; expected a file name", where="--composition")
    return path


def _export(spec, trajectory, path) -> None:
    """Write the composition, with each mode's constants from this trajectory's worst activation."""
    from hybridctl.commands.graph import write_atomically
    from verify.check import analysis_for, load_inputs
    from verify.composition import composition, composition_dot, composition_json, worst_abstractions
    from verify.timed import concrete_outcome

    spec, plan = load_inputs(spec, trajectory)
    analysis = analysis_for(spec)
    timed = plan if plan.is_timed else plan.with_durations(lambda iv: iv.lo)
    product = composition(analysis, worst_abstractions(analysis, concrete_outcome(analysis, timed)[1]))
    write_atomically(path, composition_json(product) if path.suffix == ".json" else composition_dot(product))


def run(args: argparse.Namespace) -> int:
    """Run ``verify``; return the exit status."""
    import dataclasses

    from hybridctl.batch_verify import is_batch, run_batch

    values = args.trajectory if isinstance(args.trajectory, list) else [args.trajectory]
    if is_batch(values):
        return run_batch(args, values)
    args.trajectory = values[0]
    from hybridctl.arguments import check_options, spec_argument
    from hybridctl.resources import trajectory_argument
    from verify.check import check_trajectory

    spec = spec_argument(args.spec)
    composition = None if args.composition is None else _composition_path(args.composition)
    result = check_trajectory(spec, trajectory_argument(args.trajectory), symbolic=args.symbolic,
                              synthesize=not args.no_fix, timeout=args.timeout, plant=args.plant,
                              **check_options(args))
    if args.replay and result.counterexample is not None:
        from hybrid.settings import settings_of
        from hybrid.sim.simulator import simulate
        from verify.replay import replay_counterexample

        result = dataclasses.replace(result, replay=replay_counterexample(
            spec, result.trajectory, result.counterexample, simulate=simulate,
            plant=args.plant or settings_of(spec).simulation.plant).describe())
    if composition is not None:
        _export(spec, result.trajectory, composition)
    if args.json:
        print(result.to_json(indent=2))
    else:
        from verify.report import format_report

        print(format_report(result, explain=args.explain))
    return result.exit_code
