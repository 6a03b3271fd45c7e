"""The spec and trajectory files embedded in the package."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from automata.errors import HybridctlError

__all__ = ["DEFAULT_SPEC", "default_spec_path", "trajectory_path", "embedded_trajectories"]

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


def embedded_trajectories() -> dict[str, Path]:
    """Name to path of every embedded example trajectory."""
    folder = _specs_folder() / "trajectories"
    return {p.stem: p for p in folder.iterdir() if p.suffix == ".yaml"}


def trajectory_path(name: str) -> Path:
    """Path of the embedded trajectory ``name`` (``default``, ``s_curve``, ...)."""
    known = embedded_trajectories()
    if name not in known:
        raise HybridctlError(f"no embedded trajectory {name!r}; expected one of {sorted(known)}")
    return known[name]
