"""The spec, trajectory and wheel-set files embedded in the package."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from automata.errors import HybridctlError

__all__ = ["DEFAULT_SPEC", "default_spec_path", "trajectory_path", "embedded_trajectories", "wheelset_path",
           "embedded_wheelsets", "embedded_campaigns", "trajectory_argument"]

DEFAULT_SPEC = "field_robot.yaml"


def _specs_folder() -> Path:
    """``hybridctl.specs`` when installed; the source tree's ``specs/`` otherwise."""
    try:
        return Path(str(files("hybridctl.specs")))
    except ModuleNotFoundError:
        return Path(__file__).resolve().parent.parent / "specs"


def default_spec_path() -> Path:
    """Path of the embedded default spec."""
    return _specs_folder() / DEFAULT_SPEC


def _embedded(folder: str) -> dict[str, Path]:
    """Name (file stem) to path of every YAML file in the embedded folder ``folder``."""
    return {p.stem: p for p in (_specs_folder() / folder).iterdir() if p.suffix == ".yaml"}


def _named(folder: str, what: str, name: str) -> Path:
    known = _embedded(folder)
    if name not in known:
        raise HybridctlError(f"found no embedded {what} {name!r}; expected one of {sorted(known)}", where=name)
    return known[name]


def embedded_trajectories() -> dict[str, Path]:
    """Name to path of every embedded example trajectory."""
    return _embedded("trajectories")


def trajectory_path(name: str) -> Path:
    """Path of the embedded trajectory ``name`` (``default``, ``s_curve``, ...)."""
    return _named("trajectories", "trajectory", name)


def embedded_wheelsets() -> dict[str, Path]:
    """Name to path of every embedded wheel set (seed 000's robot types)."""
    return _embedded("wheelsets")


def wheelset_path(name: str) -> Path:
    """Path of the embedded wheel set ``name`` (``tricycle``, ``differential``, ...)."""
    return _named("wheelsets", "wheel set", name)


def embedded_campaigns() -> dict[str, Path]:
    """Name to path of every embedded campaign (``margins``)."""
    return _embedded("campaigns")


def trajectory_argument(value: str) -> Path:
    """A command's trajectory: the file ``value``, or the embedded trajectory of that name.

    Raises
    ------
    TrajectoryError
        No such file and no embedded trajectory of that name (located at ``TRAJECTORY``).
    """
    path = Path(value)
    if path.exists() or path.suffix in (".yaml", ".yml"):
        return path
    from hybrid.errors import TrajectoryError

    try:
        return trajectory_path(value)
    except HybridctlError as exc:
        raise TrajectoryError(exc.message, where="TRAJECTORY") from None
