"""The banded spline fit of hybrid.plan.path equals the dense 6n×6n solve it replaced, and is linear in n."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from hybrid.plan import path
from hybrid.plan.format import load_trajectory


def dense_pieces(knots, values, ends=None):
    """The former dense solve of hybrid.plan.path._pieces, kept as the reference."""
    widths = np.diff(knots)
    pieces = len(widths)
    rows = np.zeros((6 * pieces, 6 * pieces))
    rhs = np.zeros(6 * pieces)

    def derivative(order, at_end):
        row = np.zeros(6)
        for i in range(order, 6):
            if at_end or i == order:
                row[i] = math.factorial(i) / math.factorial(i - order)
        return row

    r = 0
    for j in range(pieces):
        rows[r, 6 * j:6 * j + 6], rhs[r] = derivative(0, False), values[j]
        rows[r + 1, 6 * j:6 * j + 6], rhs[r + 1] = derivative(0, True), values[j + 1]
        r += 2
    for j in range(1, pieces):
        for order in range(1, 5):
            rows[r, 6 * (j - 1):6 * j] = derivative(order, True) / widths[j - 1] ** order
            rows[r, 6 * j:6 * j + 6] = -derivative(order, False) / widths[j] ** order
            r += 1
    conditions = ([(1, ends[0], False), (2, 0.0, False), (1, ends[1], True), (2, 0.0, True)]
                  if ends is not None else
                  [(2, 0.0, False), (3, 0.0, False), (2, 0.0, True), (3, 0.0, True)])
    for order, value, at_end in conditions:
        j, h = (pieces - 1, widths[-1]) if at_end else (0, widths[0])
        rows[r, 6 * j:6 * j + 6], rhs[r] = derivative(order, at_end) / h ** order, value
        r += 1
    normalized = np.linalg.solve(rows, rhs).reshape(pieces, 6)
    return normalized / widths[:, None] ** np.arange(6)


@pytest.mark.parametrize("n", [2, 3, 4, 5, 8, 17, 40])
@pytest.mark.parametrize("ends", [None, (0.3, -0.7)])
def test_banded_equals_dense(n, ends):
    rng = np.random.default_rng(n)
    for _ in range(5):
        knots = np.concatenate([[0.0], np.cumsum(rng.uniform(0.01, 3.0, n - 1))])
        values = rng.normal(size=n) * 3
        expected = dense_pieces(knots, values, ends)
        found = np.array(path._pieces(knots, values, ends))
        assert np.max(np.abs(found - expected) / (1.0 + np.abs(expected))) < 1e-9


def test_shipped_trajectories_fit_as_with_the_dense_solve(monkeypatch):
    from hybridctl.resources import embedded_trajectories

    for name, file in sorted(embedded_trajectories().items()):
        banded = load_trajectory(file)
        monkeypatch.setattr(path, "_pieces", lambda k, v, e=None: tuple(map(tuple, dense_pieces(k, v, e))))
        dense = load_trajectory(file)
        monkeypatch.undo()
        for a, b in zip(banded.paths, dense.paths):
            assert np.allclose(a.knots, b.knots, rtol=0, atol=1e-9), name
            for field in ("x", "y", "offset"):
                assert np.allclose(getattr(a, field), getattr(b, field), rtol=1e-9, atol=1e-9), (name, field)


def test_the_fit_is_linear_in_the_waypoints():
    def fit(n):
        u = np.linspace(0.0, n * 0.5, n)
        points = np.column_stack([u, 0.3 * np.sin(u)])
        began = time.perf_counter()
        segment = path.fit_segment(points, [None] * n)
        return time.perf_counter() - began, segment

    small, _ = fit(500)
    large, segment = fit(5000)
    assert len(segment.x) == 4999
    assert large < 20 * small + 0.5     # ten times the points: about ten times the time, not a thousand
