"""The reference at many times at once: :meth:`hybrid.reference.Reference.states`.

The same formulas as the scalar evaluation of :mod:`hybrid.reference` — the
warped time law, the quintic cruise law, the quintic arc-length path of
:mod:`hybrid.path` — applied to arrays of times with numpy (the polynomial and
smootherstep helpers are the scalar ones, which broadcast). For planners and
the verifier's nominal run, which need a whole stretch of ticks.
"""

from __future__ import annotations

import math

import numpy as np

from hybrid.path import quintic
from hybrid.reference import smootherstep

__all__ = ["states"]

_TWO_PI = 2.0 * math.pi


def _rows(c, j: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Value, first and second derivative of polynomial rows ``c[j]`` at ``s``."""
    return quintic(np.asarray(c)[j].T, s)[:3]


def _path(path, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pose (n, 3) and its derivative in arc length (n, 3) of a ``SegmentPath``."""
    knots = np.asarray(path.knots)
    u = np.clip(u, 0.0, knots[-1])
    j = np.minimum(np.searchsorted(knots, u, side="right") - 1, len(path.x) - 1)
    s = u - knots[j]
    x, dx, ddx = _rows(path.x, j, s)
    y, dy, ddy = _rows(path.y, j, s)
    d, dd, _ = _rows(path.offset, j, s)
    if not path.tangent:
        return np.column_stack((x, y, d)), np.column_stack((dx, dy, dd))
    unwrap = np.asarray(path.unwrap)
    samples = unwrap.shape[1]
    h = knots[j + 1] - knots[j]
    near = unwrap[j, np.minimum(np.floor(s / h * (samples - 1) + 0.5).astype(int), samples - 1)]
    raw = np.arctan2(dy, dx)
    phi = raw + _TWO_PI * np.round((near - raw) / _TWO_PI)
    dphi = (dx * ddy - dy * ddx) / (dx * dx + dy * dy)
    return np.column_stack((x, y, phi + d + path.shift)), np.column_stack((dx, dy, dphi + dd))


def _segment(seg, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pose and velocity along one driving segment at local times ``0 <= s < duration``."""
    ts, td, total = seg.startup, seg.stop, seg.duration
    tau, rate = s - 0.5 * ts, np.ones_like(s)
    up, down = s < ts, s > total - td
    i, r, _ = smootherstep(s[up] / ts)
    tau[up], rate[up] = ts * i, r
    i, r, _ = smootherstep((total - s[down]) / td)
    tau[down], rate[down] = total - 0.5 * ts - 0.5 * td - td * i, r
    taus = np.asarray(seg.taus)
    k = np.minimum(np.searchsorted(taus, tau, side="right") - 1, len(seg.cruise) - 1)
    width = taus[k + 1] - taus[k]
    big_u, d1, _ = _rows(seg.cruise, k, (tau - taus[k]) / width)
    pose, tangent = _path(seg.path, big_u)
    return pose, tangent * (d1 / width * rate)[:, None]


def states(reference, times) -> tuple[np.ndarray, np.ndarray]:
    """``(pose, velocity)``, (n, 3) each, of ``reference`` at ``times`` (see :meth:`Reference.states`)."""
    times = np.asarray(times, dtype=float)
    pose = np.tile(np.asarray(reference._first[:3]), (len(times), 1))
    vel = np.zeros((len(times), 3))
    which = np.searchsorted(np.asarray(reference._starts), times, side="right") - 1
    for i, seg in enumerate(reference._segments):
        rows = np.flatnonzero(which == i)
        if not len(rows):
            continue
        s = times[rows] - seg.t0
        moving = s < seg.duration
        pose[rows[~moving]] = reference._holds[i][:3]
        if moving.any():
            pose[rows[moving]], vel[rows[moving]] = _segment(seg, s[moving])
    return pose, vel
