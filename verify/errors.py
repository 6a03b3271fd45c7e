"""The verifier's errors.

All derive from :class:`automata.errors.HybridctlError`: located, printed by the CLI with exit status 2.
"""

from __future__ import annotations

from automata.errors import HybridctlError

__all__ = ["VerificationError"]


class VerificationError(HybridctlError):
    """A verification question cannot be answered for the given input."""
