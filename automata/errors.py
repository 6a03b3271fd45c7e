"""The error hierarchy for user input.

Every error a user can cause by a file or an argument derives from
:class:`HybridctlError`. Messages start with where (``file:line`` or a YAML
path such as ``transitions[3].guard``), then say what was found and what was
expected. The CLI prints ``str(error)`` and exits with status 2.
"""

from __future__ import annotations

__all__ = [
    "HybridctlError",
    "SpecError",
    "GuardError",
    "TrajectoryError",
    "SimulationError",
    "VerificationError",
    "CampaignError",
]


class HybridctlError(Exception):
    """Root of all errors caused by user input.

    Parameters
    ----------
    message : str
        What was found and what was expected.
    where : str, optional
        The location: ``file:line``, a YAML path, or both
        (``specs/field_robot.yaml:42: modes.q1.design.poles``).
    """

    def __init__(self, message: str, *, where: str | None = None) -> None:
        self.message = message
        self.where = where
        super().__init__(f"{where}: {message}" if where else message)


class SpecError(HybridctlError):
    """A spec file is malformed or semantically invalid."""


class GuardError(SpecError):
    """A guard expression does not parse or uses something not allowed."""


class TrajectoryError(HybridctlError):
    """A trajectory file is malformed or describes an impossible motion."""


class SimulationError(HybridctlError):
    """A simulation cannot be run with the given options."""


class VerificationError(HybridctlError):
    """A verification question cannot be answered for the given input."""


class CampaignError(HybridctlError):
    """A campaign file is malformed, or a campaign cannot be run or resumed as asked."""
