"""The runs of a campaign: the distributions, and which trajectory, level, values and stream each run gets.

Run ``i`` of a campaign with master seed ``s`` owns the numpy stream
``SeedSequence(s, spawn_key=(i,))`` — the ``i``-th child of
``SeedSequence(s).spawn(n)``, but computed without the other ``n − 1``, so any
run is replayed alone, on any executor, in any order. That child spawns two
streams of its own: the first draws the sampled (uniform, normal) options in
file order, the second gives the plant's seed (slip and sensor noise,
:attr:`hybrid.plant.realism.Realism.seed`), a 32-bit integer.

Runs are numbered trajectory-major: ``i = (trajectory × levels + level) × runs + repeat``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Distribution", "RunPlan", "run_plan", "run_stream"]


@dataclass(frozen=True)
class Distribution:
    """How one option is perturbed.

    Parameters
    ----------
    name : str
        The option (``realism.slip``).
    kind : {"grid", "uniform", "normal"}
    values : tuple of float
        The grid, mildest first (``grid`` only).
    low, high : float
        Bounds of ``uniform``; the clip of ``normal`` (infinite: none).
    mean, std : float
        Of ``normal``.
    """

    name: str
    kind: str
    values: tuple[float, ...] = ()
    low: float = -math.inf
    high: float = math.inf
    mean: float = 0.0
    std: float = 0.0

    def sample(self, rng) -> float:
        """One draw from the numpy Generator ``rng`` (``uniform``, ``normal``; clipped)."""
        if self.kind == "uniform":
            return float(rng.uniform(self.low, self.high))
        return float(min(max(rng.normal(self.mean, self.std), self.low), self.high))


@dataclass(frozen=True)
class RunPlan:
    """What one run simulates.

    Parameters
    ----------
    index : int
        The run's number in the campaign.
    trajectory : int
        Index into ``Campaign.trajectories``.
    level : int
        Index into ``Campaign.levels``.
    repeat : int
        Which of the level's ``runs`` repetitions.
    values : dict of str to float
        Every option the run sets (the level's, then the sampled ones).
    seed : int
        The plant's seed (slip, sensor noise).
    """

    index: int
    trajectory: int
    level: int
    repeat: int
    values: dict[str, float]
    seed: int


def run_stream(master: int, index: int) -> np.random.SeedSequence:
    """The run's own SeedSequence: ``SeedSequence(master).spawn(n)[index]`` for any ``n > index``."""
    return np.random.SeedSequence(master, spawn_key=(index,))


def run_plan(campaign, index: int, levels=None) -> RunPlan:
    """The :class:`RunPlan` of run ``index``.

    Parameters
    ----------
    campaign : hybrid.campaign.schema.Campaign
    index : int
        ``0 <= index < campaign.total``.
    levels : tuple of mapping, optional
        ``campaign.levels`` (pass it when planning many runs: it is rebuilt on each access).

    Raises
    ------
    IndexError
        ``index`` outside the campaign.
    """
    levels = campaign.levels if levels is None else levels
    per_trajectory = len(levels) * campaign.runs
    if not 0 <= index < per_trajectory * len(campaign.trajectories):
        raise IndexError(f"run {index} outside the campaign's {per_trajectory * len(campaign.trajectories)} runs")
    trajectory, rest = divmod(index, per_trajectory)
    level, repeat = divmod(rest, campaign.runs)
    draws, plant = run_stream(campaign.seed, index).spawn(2)
    rng = np.random.default_rng(draws)
    values = dict(levels[level])
    for dist in campaign.randoms:
        values[dist.name] = dist.sample(rng)
    return RunPlan(index=index, trajectory=trajectory, level=level, repeat=repeat,
                   values=values, seed=int(plant.generate_state(1, dtype=np.uint32)[0]))
