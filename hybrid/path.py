"""The geometric path of a driving segment, and the heading along it.

A driving segment runs from one rest (a stop waypoint, or the first waypoint)
to the next. Its path is a quintic interpolating spline (C⁴) through the
segment's waypoints, leaving its first waypoint toward the second and arriving
at its last from the one before (end tangents along the end chords, zero
curvature there: a start from rest begins on a straight line), parametrized
by arc length: the knots are refitted until each knot spacing is
the arc length of its piece. The heading is either

* the path tangent plus a smooth offset (when any waypoint of the segment says
  ``tangent``): ``θ(u) = φ(u) + δ(u)``, φ the unwrapped tangent angle, δ a
  quintic spline through 0 at tangent waypoints and the wrapped difference at
  waypoints with a given heading; or
* a quintic spline through the given headings, each unwrapped to the nearest
  representative of the previous one (all headings given: the robot may hold a
  heading while moving sideways).

Being C⁴ in ``u``, the path makes θ(u) C², so a C² time law gives a C²
reference. Evaluation uses precomputed polynomial coefficients and plain
floats: it is called every control tick.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hybrid.kinematics import wrap_angle

__all__ = ["SegmentPath", "fit_segment", "quintic"]

_SAMPLES = 16          # unwrap samples per spline piece
_REFITS = 8            # arc-length reparametrization sweeps (converges in ~4)
_TWO_PI = 2.0 * math.pi


def _pieces(knots: np.ndarray, values: np.ndarray, ends: tuple[float, float] | None = None
            ) -> tuple[tuple[float, ...], ...]:
    """Ascending coefficients (c0..c5) per piece of the interpolating quintic spline.

    The spline is C⁴ at the interior knots. With ``ends`` the first
    derivatives at both ends are clamped to them and the second derivatives
    vanish; without, the ends are natural (second and third derivatives
    vanish). Solved as one linear system in the normalized coefficients
    ``a_i = c_i h^i`` of each piece (small: six unknowns per piece).
    """
    widths = np.diff(knots)
    pieces = len(widths)
    rows = np.zeros((6 * pieces, 6 * pieces))
    rhs = np.zeros(6 * pieces)

    def derivative(order: int, at_end: bool) -> np.ndarray:
        """Row of d^order/dσ^order of Σ a_i σ^i at σ = 0 or 1."""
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
    first, last = widths[0], widths[-1]
    conditions = ([(1, ends[0], False), (2, 0.0, False), (1, ends[1], True), (2, 0.0, True)]
                  if ends is not None else
                  [(2, 0.0, False), (3, 0.0, False), (2, 0.0, True), (3, 0.0, True)])
    for order, value, at_end in conditions:
        j, h = (pieces - 1, last) if at_end else (0, first)
        rows[r, 6 * j:6 * j + 6], rhs[r] = derivative(order, at_end) / h ** order, value
        r += 1
    normalized = np.linalg.solve(rows, rhs).reshape(pieces, 6)
    scale = widths[:, None] ** np.arange(6)
    return tuple(tuple(float(c) for c in row) for row in normalized / scale)


def quintic(c: Sequence[float], s: float) -> tuple[float, float, float, float]:
    """Value and first three derivatives of c0 + c1 s + ... + c5 s⁵."""
    c0, c1, c2, c3, c4, c5 = c
    return (c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5)))),
            c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5))),
            2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5)),
            6 * c3 + s * (24 * c4 + s * 60 * c5))


def _piece_lengths(knots: np.ndarray, xs, ys) -> np.ndarray:
    nodes, weights = np.polynomial.legendre.leggauss(16)
    out = np.empty(len(xs))
    for j, (cx, cy) in enumerate(zip(xs, ys)):
        h = knots[j + 1] - knots[j]
        s = 0.5 * h * (nodes + 1.0)
        dx = np.polyval(np.polyder(cx[::-1]), s)
        dy = np.polyval(np.polyder(cy[::-1]), s)
        out[j] = 0.5 * h * float(np.dot(weights, np.hypot(dx, dy)))
    return out


@dataclass(frozen=True)
class SegmentPath:
    """One driving segment's path and heading, as functions of arc length ``u``.

    Parameters
    ----------
    knots : tuple of float
        Arc length at each waypoint of the segment (``knots[0] == 0``).
    x, y, offset : tuple of tuple of float
        Per piece, ascending quintic coefficients in ``u - knots[j]`` of the
        position and of the heading offset (or of the heading itself when
        ``tangent`` is false).
    tangent : bool
        True when the heading is the tangent angle plus ``offset``.
    unwrap : tuple of tuple of float
        Per piece, the unwrapped tangent angle at ``_SAMPLES`` equally spaced
        points, which selects the branch of ``atan2``.
    shift : float
        Multiple of 2π added to the heading to join the previous segment.
    min_stretch : float
        Smallest ``|dP/du|`` seen (1 for a perfect arc-length parametrization).
    """

    knots: tuple[float, ...]
    x: tuple[tuple[float, ...], ...]
    y: tuple[tuple[float, ...], ...]
    offset: tuple[tuple[float, ...], ...]
    tangent: bool
    unwrap: tuple[tuple[float, ...], ...]
    shift: float
    min_stretch: float

    @property
    def length(self) -> float:
        """Arc length of the whole segment (m)."""
        return self.knots[-1]

    @property
    def leg_lengths(self) -> tuple[float, ...]:
        """Arc length of each leg (between consecutive waypoints)."""
        return tuple(b - a for a, b in zip(self.knots, self.knots[1:]))

    def evaluate(self, u: float) -> tuple[float, ...]:
        """Pose and its first two derivatives in ``u``.

        Returns
        -------
        tuple of 9 floats
            ``x, y, θ, x', y', θ', x'', y'', θ''`` (``'`` = d/du). ``u`` is
            clamped to ``[0, length]``.
        """
        knots = self.knots
        u = min(max(u, 0.0), knots[-1])
        j = min(bisect_right(knots, u) - 1, len(self.x) - 1)
        s = u - knots[j]
        x, dx, ddx, dddx = quintic(self.x[j], s)
        y, dy, ddy, dddy = quintic(self.y[j], s)
        d, dd, ddd, _ = quintic(self.offset[j], s)
        if not self.tangent:
            return x, y, d, dx, dy, dd, ddx, ddy, ddd
        h = knots[j + 1] - knots[j]
        samples = self.unwrap[j]
        near = samples[min(int(s / h * (_SAMPLES - 1) + 0.5), _SAMPLES - 1)]
        raw = math.atan2(dy, dx)
        phi = raw + _TWO_PI * round((near - raw) / _TWO_PI)
        den = dx * dx + dy * dy
        num = dx * ddy - dy * ddx
        dphi = num / den
        ddphi = ((dx * dddy - dy * dddx) * den - num * 2.0 * (dx * ddx + dy * ddy)) / (den * den)
        return (x, y, phi + d + self.shift, dx, dy, dphi + dd, ddx, ddy, ddphi + ddd)


def fit_segment(points: np.ndarray, headings: Sequence[float | None], *,
                arrival: float | None = None) -> SegmentPath:
    """Fit the path and heading of one driving segment.

    Parameters
    ----------
    points : (n, 2) array
        Waypoint positions, ``n >= 2``, consecutive points distinct.
    headings : sequence of float or None
        Heading of each waypoint (rad), None for ``tangent``.
    arrival : float, optional
        The (unwrapped) heading the reference has on arrival at the first
        point; when given it replaces ``headings[0]`` so the heading is
        continuous across the rest.

    Returns
    -------
    SegmentPath
    """
    points = np.asarray(points, dtype=float)
    chords = np.hypot(*np.diff(points, axis=0).T)
    knots = np.concatenate([[0.0], np.cumsum(chords)])
    ends_x, ends_y = np.diff(points, axis=0)[[0, -1]].T / chords[[0, -1]]   # unit end chords
    for _ in range(_REFITS):
        xs, ys = _pieces(knots, points[:, 0], ends_x), _pieces(knots, points[:, 1], ends_y)
        refit = np.concatenate([[0.0], np.cumsum(_piece_lengths(knots, xs, ys))])
        converged = np.max(np.abs(refit - knots)) <= 1e-10 * refit[-1]
        knots = refit
        if converged:
            break
    xs, ys = _pieces(knots, points[:, 0], ends_x), _pieces(knots, points[:, 1], ends_y)
    fraction = np.linspace(0.0, 1.0, _SAMPLES)
    raw, stretch = [], []
    for j, (cx, cy) in enumerate(zip(xs, ys)):
        s = fraction * (knots[j + 1] - knots[j])
        dx = np.polyval(np.polyder(cx[::-1]), s)
        dy = np.polyval(np.polyder(cy[::-1]), s)
        raw.append(np.arctan2(dy, dx))
        stretch.append(np.hypot(dx, dy))
    phi = np.unwrap(np.concatenate(raw)).reshape(len(xs), _SAMPLES)
    unwrap = tuple(tuple(float(v) for v in row) for row in phi)
    phi_at = np.append(phi[:, 0], phi[-1, -1])            # tangent angle at each knot
    given = list(headings)
    if arrival is not None:
        given[0] = arrival
    tangent = any(h is None for h in given)
    shift = 0.0
    if tangent:
        values = np.array([0.0 if h is None else wrap_angle(h - p) for h, p in zip(given, phi_at)])
        if arrival is not None:
            shift = arrival - (phi_at[0] + values[0])
    else:
        values = np.empty(len(given))
        values[0] = given[0]
        for j in range(1, len(given)):
            values[j] = values[j - 1] + wrap_angle(given[j] - values[j - 1])
    return SegmentPath(knots=tuple(float(k) for k in knots), x=xs, y=ys,
                       offset=_pieces(knots, values), tangent=tangent, unwrap=unwrap,
                       shift=float(shift), min_stretch=float(np.min(stretch)))
