"""Cubic via-point paths (``path: cubic``, seed 001) against independent computations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hybrid.errors import TrajectoryError
from hybrid.plan.format import load_trajectory
from hybrid.plan.path import cubic_pieces, fit_segment, quintic

ROOT = Path(__file__).resolve().parent.parent


def test_single_segment_is_the_hermite_cubic():
    """One piece: the coefficients solve the four end conditions (a second method: a linear solve)."""
    knots, values = np.array([0.0, 2.5]), np.array([1.0, -0.5])
    (c,) = cubic_pieces(knots, values, ends=(0.3, -1.2))
    h = 2.5
    conditions = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [1, h, h ** 2, h ** 3], [0, 1, 2 * h, 3 * h ** 2]], float)
    expected = np.linalg.solve(conditions, [1.0, 0.3, -0.5, -1.2])
    assert c[:4] == pytest.approx(expected.tolist(), rel=1e-12, abs=1e-12) and c[4:] == (0.0, 0.0)


def test_position_and_velocity_are_continuous_at_via_points():
    points = np.array([(0.0, 0.0), (1.5, 0.0), (3.0, 0.5), (4.5, 0.5), (6.0, 0.0)])
    path = fit_segment(points, [None] * 5, kind="cubic")
    for j, k in enumerate(path.knots[1:-1], start=1):
        left = [quintic(c[j - 1], k - path.knots[j - 1])[:2] for c in (path.x, path.y)]
        right = [quintic(c[j], 0.0)[:2] for c in (path.x, path.y)]
        assert np.array(left) == pytest.approx(np.array(right), abs=1e-12)
        assert (path.x[j][0], path.y[j][0]) == pytest.approx(tuple(points[j]), abs=1e-12)
    # the curvature steps somewhere (C1, not C2): unlike the quintic spline
    jumps = [abs(2 * path.y[j][2] - quintic(path.y[j - 1], path.knots[j] - path.knots[j - 1])[2])
             for j in range(1, 4)]
    assert max(jumps) > 1e-3


def test_trajectory_file_path_kind():
    plan = load_trajectory(ROOT / "specs" / "trajectories" / "via_points.yaml")
    quintic_plan = load_trajectory((ROOT / "specs" / "trajectories" / "via_points.yaml").read_text()
                                   .replace("path: cubic\n", ""))
    assert plan.paths[0].x != quintic_plan.paths[0].x
    assert all(c[4:] == (0.0, 0.0) for c in plan.paths[0].x)
    with pytest.raises(TrajectoryError, match="unknown path kind 'cubik'; expected one of quintic, cubic") as err:
        load_trajectory("hybridctl_trajectory: 1\npath: cubik\nspeed: 0.5\nwaypoints:\n  - {x: 0, y: 0}\n"
                        "  - {x: 5, y: 0}\n")
    assert ":2: path" in str(err.value)
