"""The quintic spline of hybrid.plan.path equals the former scipy band solve, is C⁴, and reproduces quintics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import solve_banded

from hybrid.plan import path
from hybrid.plan.format import load_trajectory


def _derivative_rows() -> np.ndarray:
    """``rows[order, at_end]``: d^order/dσ^order of Σ a_i σ^i at σ = 0 (``at_end`` 0) or 1."""
    rows = np.zeros((5, 2, 6))
    for order in range(5):
        for i in range(order, 6):
            rows[order, 1, i] = math.factorial(i) / math.factorial(i - order)
        rows[order, 0, order] = math.factorial(order)
    return rows


DERIVATIVE = _derivative_rows()


def scipy_pieces(knots, values, ends=None):
    """The former solve: 6n normalized coefficients, a band system (7 either side) for scipy's solve_banded."""
    band_width = 7
    widths = np.diff(knots)
    pieces = len(widths)
    size = 6 * pieces
    band = np.zeros((2 * band_width + 1, size))
    rhs = np.zeros(size)

    def put(rows, piece, coefficients):
        cols = 6 * piece[:, None] + np.arange(6)
        band[band_width + rows[:, None] - cols, cols] = coefficients

    orders = (1, 2) if ends is not None else (2, 3)
    for k, order in enumerate(orders):
        put(np.array([k]), np.array([0]), DERIVATIVE[order, 0][None] / widths[0] ** order)
        put(np.array([size - 2 + k]), np.array([pieces - 1]), DERIVATIVE[order, 1][None] / widths[-1] ** order)
    rhs[[0, 1, size - 2, size - 1]] = (ends[0], 0.0, ends[1], 0.0) if ends is not None else 0.0
    piece = np.arange(pieces)
    base = 2 + 6 * piece
    put(base, piece, np.broadcast_to(DERIVATIVE[0, 0], (pieces, 6)))
    put(base + 1, piece, np.broadcast_to(DERIVATIVE[0, 1], (pieces, 6)))
    rhs[base], rhs[base + 1] = values[:-1], values[1:]
    for order in range(1, 5):
        row = base[:-1] + 1 + order
        put(row, piece[:-1], DERIVATIVE[order, 1][None] / widths[:-1, None] ** order)
        put(row, piece[:-1] + 1, -DERIVATIVE[order, 0][None] / widths[1:, None] ** order)
    normalized = solve_banded((band_width, band_width), band, rhs).reshape(pieces, 6)
    return normalized / widths[:, None] ** np.arange(6)


def random_spline(n, seed, shortest=0.1):
    """Knots with spacings in [shortest, 1] (ratio up to 1/shortest) and normal values."""
    rng = np.random.default_rng(seed)
    knots = np.concatenate([[0.0], np.cumsum(rng.uniform(shortest, 1.0, n - 1))]) * rng.uniform(0.2, 5.0)
    return knots, rng.normal(size=n) * 3


def normalized_error(knots, found, expected):
    """Largest difference of the pieces' normalized coefficients c_i h^i, relative to their largest."""
    scale = np.diff(knots)[:, None] ** np.arange(6)
    return np.max(np.abs((np.asarray(found) - expected) * scale)) / np.max(np.abs(expected * scale))


@pytest.mark.parametrize("n", [2, 3, 4, 5, 8, 17, 40, 200, 2000])
@pytest.mark.parametrize("ends", [None, (0.3, -0.7)])
def test_equals_the_scipy_band_solve(n, ends):
    for seed in range(4 if n < 1000 else 1):
        knots, values = random_spline(n, 100 * n + seed)
        expected = scipy_pieces(knots, values, ends)
        found = np.array(path._pieces(knots, values, ends))
        assert normalized_error(knots, found, expected) < 1e-12
        assert np.max(np.abs(found - expected) / (1.0 + np.abs(expected))) < 1e-10


@pytest.mark.parametrize("ends", [None, (0.3, -0.7)])
def test_derivatives_0_to_4_are_continuous_and_the_ends_hold(ends):
    knots, values = random_spline(30, 7)
    c = np.array(path._pieces(knots, values, ends))
    h = np.diff(knots)
    at_end = np.array([[DERIVATIVE[order, 1] @ (row * hj ** np.arange(6)) / hj ** order
                        for order in range(5)] for row, hj in zip(c, h)])
    at_start = np.array([[math.factorial(order) * row[order] for order in range(5)] for row in c])
    scale = np.max(np.abs(at_start), axis=0)
    assert np.all(np.abs(at_end[:-1] - at_start[1:]) <= 1e-11 * scale)
    assert np.allclose(at_start[:, 0], values[:-1], rtol=0, atol=1e-12)
    assert np.allclose(at_end[:, 0], values[1:], rtol=0, atol=1e-12)
    first, last = at_start[0], at_end[-1]
    if ends is None:
        assert np.allclose([first[2], first[3], last[2], last[3]], 0.0, atol=1e-11 * scale[3])
    else:
        assert np.allclose([first[1], first[2], last[1], last[2]], [ends[0], 0.0, ends[1], 0.0], atol=1e-11)


def test_a_quintic_with_matching_ends_is_reproduced():
    # p'' = s (s - L) (α s + β) vanishes at both ends: p is its own clamped spline
    length, alpha, beta, c0, c1 = 4.0, 0.7, -1.3, 0.4, -0.9
    second = np.polynomial.Polynomial([0.0, -length, 1.0]) * np.polynomial.Polynomial([beta, alpha])
    p = second.integ(2) + np.polynomial.Polynomial([c0, c1])
    spacings = np.random.default_rng(3).uniform(0.2, 1.0, 10)
    knots = np.concatenate([[0.0], np.cumsum(spacings)]) * length / np.sum(spacings)
    found = path._pieces(knots, p(knots), (p.deriv()(0.0), p.deriv()(length)))
    for k, row in zip(knots, found):       # Taylor coefficients of p at the piece's first knot
        expected = [p.deriv(i)(k) / math.factorial(i) for i in range(6)]
        assert np.allclose(row, expected, rtol=1e-12, atol=1e-12)
    # natural ends: p'' = p''' = 0 at both ends leaves only straight lines
    line = path._pieces(knots, 2.0 - 0.5 * knots)
    assert np.allclose(line, [(2.0 - 0.5 * k, -0.5, 0.0, 0.0, 0.0, 0.0) for k in knots[:-1]], atol=1e-12)


@pytest.mark.parametrize("knots", [[0.0, 1.0, 1.0, 2.0], [0.0, 1e-300, 2e-300], [0.0, 1e300, 2e300]])
def test_a_singular_or_overflowing_system_raises_linalgerror(knots):
    with pytest.raises(np.linalg.LinAlgError):
        path._pieces(np.array(knots), np.arange(len(knots), dtype=float))


def test_shipped_trajectories_fit_as_with_the_scipy_solve(monkeypatch):
    from hybridctl.resources import embedded_trajectories

    for name, file in sorted(embedded_trajectories().items()):
        new = load_trajectory(file)
        monkeypatch.setattr(path, "_pieces", lambda k, v, e=None: tuple(map(tuple, scipy_pieces(k, v, e))))
        old = load_trajectory(file)
        monkeypatch.undo()
        for a, b in zip(new.paths, old.paths):
            assert np.allclose(a.knots, b.knots, rtol=0, atol=1e-12), name
            for field in ("x", "y", "offset"):
                assert np.allclose(getattr(a, field), getattr(b, field), rtol=1e-10, atol=1e-12), (name, field)


def test_the_path_module_needs_no_scipy():
    import subprocess
    import sys

    code = ("import sys, numpy as np; from hybrid.plan import path; "
            "path.fit_segment(np.array([[0, 0], [1, 0.5], [2, 0]], float), [None] * 3); "
            "print('scipy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
