"""The runtime's errors: trajectory files, simulations, campaigns.

All derive from :class:`automata.errors.HybridctlError`: located, printed by the CLI with exit status 2.
"""

from __future__ import annotations

from automata.errors import HybridctlError

__all__ = ["TrajectoryError", "SimulationError", "CampaignError"]


class TrajectoryError(HybridctlError):
    """A trajectory file is malformed or describes an impossible motion."""


class SimulationError(HybridctlError):
    """A simulation cannot be run with the given options."""


class CampaignError(HybridctlError):
    """A campaign file is malformed, or a campaign cannot be run or resumed as asked."""
