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




