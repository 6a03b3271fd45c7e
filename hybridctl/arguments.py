"""The arguments several commands share: the spec, and the trajectory a spec runs."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["add_spec_argument", "spec_argument", "spec_trajectory", "check_options"]


def add_spec_argument(parser: argparse.ArgumentParser) -> None:
    """Add the optional positional ``SPEC`` that :func:`spec_argument` loads."""
    parser.add_argument("spec", nargs="?", metavar="SPEC", help="spec file (default: the embedded default spec)")


def spec_argument(value: str | None, *, runtime: bool = True):
    """Load the spec named on the command line, or the embedded default one.

    Parameters
    ----------
    value : str or None
        The ``SPEC`` argument.
    runtime : bool
        Also pass its robot and simulation sections through the front door
        (:func:`hybrid.settings.settings_of`); False for a command that only reads the automaton.

    Raises
    ------
    SpecError, SimulationError
        An invalid spec, located.
    """
    from automata.loader import load_spec

    if value is None:
        from hybridctl.resources import default_spec_path

        spec = load_spec(default_spec_path())
    else:
        spec = load_spec(Path(value))
    if runtime:
        from hybrid.settings import settings_of

        settings_of(spec)
    return spec


def spec_trajectory(spec, value: str | None):
    """Load the trajectory ``value`` (a file or an embedded name), or the embedded one the spec's
    ``simulation.trajectory`` names.

    Raises
    ------
    TrajectoryError, SpecError
        No such file or embedded trajectory, an invalid file, or a ``simulation.trajectory``
        that names no embedded trajectory — located.
    """
    from hybrid.plan.format import load_trajectory
    from hybridctl.resources import embedded_trajectories, trajectory_argument

    if value is not None:
        return load_trajectory(trajectory_argument(value))
    from automata.errors import SpecError
    from hybrid.settings import settings_of

    name = settings_of(spec).simulation.trajectory
    known = embedded_trajectories()
    if name not in known:
        raise SpecError(f"found no embedded trajectory {name!r}; expected one of {sorted(known)} "
                        "(or pass --trajectory FILE)", where=spec.where("simulation.trajectory"))
    return load_trajectory(known[name])


def check_options(args) -> dict:
    """The optional limits of ``verify`` given on the command line (``--max-ticks``, ``--horizon``,
    ``--synthesis-budget``), as keywords of :func:`verify.check.check_trajectory`."""
    return {key: getattr(args, key) for key in ("max_ticks", "horizon", "synthesis_budget")
            if getattr(args, key, None) is not None}
