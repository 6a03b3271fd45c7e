"""Trajectory reference at the control rate: pose + velocity + acceleration per tick.

The supervisor calls the reference once per control tick (50 Hz in the default
spec); one tick here is ``pose(t)``, ``velocity(t)`` and ``acceleration(t)``
at a new ``t``, stepping through the whole default scenario so every branch
(rests, startup, cruise, stop, each leg) is sampled. Loading (spline fitting)
is measured too: it happens once per trajectory, and the verifier does it for
every candidate plan.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
from harness import Benchmark

TRAJECTORIES = Path(__file__).resolve().parents[1] / "specs" / "trajectories"
TICKS = 1000


def _reference(name: str):
    from hybrid.plan.format import load_trajectory
    from hybrid.plan.reference import Reference

    ref = Reference.of(load_trajectory(TRAJECTORIES / f"{name}.yaml"))
    times = [float(t) for t in np.linspace(-0.5, ref.duration + 0.5, TICKS)]
    return ref, itertools.cycle(times)


def _tick(state) -> None:
    ref, times = state
    t = next(times)
    ref.pose(t)
    ref.velocity(t)
    ref.acceleration(t)


def _load(name: str):
    from hybrid.plan.format import load_trajectory
    from hybrid.plan.reference import Reference

    return lambda _: Reference.of(load_trajectory(TRAJECTORIES / f"{name}.yaml"))


def _waypoints(n: int):
    """A gently winding path of ``n`` waypoints 0.5 m apart (one driving segment)."""
    u = np.linspace(0.0, 0.5 * (n - 1), n)
    return np.column_stack([u, 0.3 * np.sin(u)]), [None] * n


def _knots(n: int):
    """``n`` knots 0.1 to 1 apart and normal values, for one spline solve."""
    rng = np.random.default_rng(n)
    return np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 1.0, n - 1))]), rng.normal(size=n)


def _spline(state) -> None:
    from hybrid.plan.path import _pieces

    knots, values = state
    _pieces(knots, values, (0.3, -0.7))


def _fit(state) -> None:
    from hybrid.plan.path import fit_segment

    points, headings = state
    fit_segment(points, headings)


BENCHMARKS = [
    Benchmark(name="reference.tick.default", setup=lambda: _reference("default"), run=_tick,
              budget=20e-6, number=TICKS, repeat=15, note="one tick: pose + velocity + acceleration"),
    Benchmark(name="reference.tick.field_survey", setup=lambda: _reference("field_survey"),
              run=_tick, budget=20e-6, number=TICKS, repeat=15,
              note="one tick: pose + velocity + acceleration"),
    Benchmark(name="reference.load.field_survey", run=_load("field_survey"), budget=0.25,
              number=1, repeat=7, note="parse, fit 7 segments, build the reference"),
    Benchmark(name="path.fit.1000_waypoints", setup=lambda: _waypoints(1000), run=_fit, budget=1.0,
              number=1, repeat=5, note="quintic spline (band LU) + arc-length refits, one segment"),
    Benchmark(name="path.fit.10000_waypoints", setup=lambda: _waypoints(10_000), run=_fit, budget=5.0,
              number=1, repeat=3, note="linear in n: about ten times the 1,000-point fit"),
    Benchmark(name="path.spline.1000_knots", setup=lambda: _knots(1000), run=_spline, budget=0.05,
              number=1, repeat=7, note="one quintic spline solve (clamped), plain floats"),
    Benchmark(name="path.spline.10000_knots", setup=lambda: _knots(10_000), run=_spline, budget=0.5,
              number=1, repeat=5, note="linear in n: about ten times the 1,000-knot solve"),
]
