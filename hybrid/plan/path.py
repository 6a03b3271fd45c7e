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

from hybrid.robot.kinematics import wrap_angle

__all__ = ["SegmentPath", "fit_segment", "quintic", "cubic_pieces", "PATH_KINDS"]

#: The path kinds of the trajectory format (``path:``): the quintic spline (default) and cubic via points.
PATH_KINDS = ("quintic", "cubic")

_SAMPLES = 16          # unwrap samples per spline piece
_REFITS = 8            # arc-length reparametrization sweeps (converges in ~4)
_TWO_PI = 2.0 * math.pi


def _derivative_rows() -> np.ndarray:
    """``rows[order, at_end]``: d^order/dσ^order of Σ a_i σ^i at σ = 0 (``at_end`` 0) or 1."""
    rows = np.zeros((5, 2, 6))
    for order in range(5):
        for i in range(order, 6):
            rows[order, 1, i] = math.factorial(i) / math.factorial(i - order)
        rows[order, 0, order] = math.factorial(order)
    return rows


_DERIVATIVE = _derivative_rows()
_BAND = 7              # lower and upper bandwidth of the ordered spline system


def _pieces(knots: np.ndarray, values: np.ndarray, ends: tuple[float, float] | None = None
            ) -> tuple[tuple[float, ...], ...]:
    """Ascending coefficients (c0..c5) per piece of the interpolating quintic spline.

    The spline is C⁴ at the interior knots. With ``ends`` the first
    derivatives at both ends are clamped to them and the second derivatives
    vanish; without, the ends are natural (second and third derivatives
    vanish). The unknowns are the normalized coefficients ``a_i = c_i h^i`` of
    each piece (six per piece); the rows are ordered start conditions, then per
    piece its two interpolation rows and the four continuity rows to the next
    piece, then the end conditions — a banded system (bandwidth 7 either
    side) solved in O(n) time and memory by :func:`scipy.linalg.solve_banded`.

    Raises
    ------
    numpy.linalg.LinAlgError
        The system is singular (knot spacings that under- or overflow).
    """
    from scipy.linalg import solve_banded

    widths = np.diff(knots)
    pieces = len(widths)
    size = 6 * pieces
    band = np.zeros((2 * _BAND + 1, size))
    rhs = np.zeros(size)
    columns = np.arange(6)

    def put(rows: np.ndarray, piece: np.ndarray, coefficients: np.ndarray) -> None:
        """Row ``rows[m]`` gets ``coefficients[m]`` in the six columns of ``piece[m]``."""
        cols = 6 * piece[:, None] + columns
        band[_BAND + rows[:, None] - cols, cols] = coefficients

    orders = (1, 2) if ends is not None else (2, 3)
    values_at = (ends[0], 0.0, ends[1], 0.0) if ends is not None else (0.0, 0.0, 0.0, 0.0)
    first, last = np.array([0]), np.array([pieces - 1])
    for k, order in enumerate(orders):
        put(np.array([k]), first, _DERIVATIVE[order, 0][None] / widths[0] ** order)
        put(np.array([size - 2 + k]), last, _DERIVATIVE[order, 1][None] / widths[-1] ** order)
    rhs[[0, 1, size - 2, size - 1]] = values_at
    piece = np.arange(pieces)
    base = 2 + 6 * piece
    put(base, piece, np.broadcast_to(_DERIVATIVE[0, 0], (pieces, 6)))
    put(base + 1, piece, np.broadcast_to(_DERIVATIVE[0, 1], (pieces, 6)))
    rhs[base], rhs[base + 1] = values[:-1], values[1:]
    inner = piece[:-1]
    for order in range(1, 5):
        row = base[:-1] + 1 + order
        put(row, inner, _DERIVATIVE[order, 1][None] / widths[:-1, None] ** order)
        put(row, inner + 1, -_DERIVATIVE[order, 0][None] / widths[1:, None] ** order)
    normalized = solve_banded((_BAND, _BAND), band, rhs, check_finite=False).reshape(pieces, 6)
    if not np.all(np.isfinite(normalized)):
        raise np.linalg.LinAlgError("the spline system has no finite solution")
    scale = widths[:, None] ** np.arange(6)
    return tuple(tuple(float(c) for c in row) for row in normalized / scale)


def cubic_pieces(knots: np.ndarray, values: np.ndarray, ends: tuple[float, float] | None = None
                 ) -> tuple[tuple[float, ...], ...]:
    """Cubic via-point interpolation (seed 001), as quintic coefficients (c0..c5, c4 = c5 = 0) per piece.

    Each piece ``j`` is ``a0 + a1 s + a2 s^2 + a3 s^3`` with the value ``v_j`` and slope
    ``m_j`` at its start and ``v_{j+1}``, ``m_{j+1}`` at its end (``h`` its length):

        a0 = v_j, a1 = m_j, a2 = (3 (v_{j+1} - v_j) - (2 m_j + m_{j+1}) h) / h^2,
        a3 = (2 (v_j - v_{j+1}) + (m_j + m_{j+1}) h) / h^3,

    so position and slope are continuous at every via point (C¹; the second derivative
    jumps). The slopes are central differences ``(v_{j+1} - v_{j-1}) / (k_{j+1} - k_{j-1})``
    inside, ``ends`` (first, last) or the end chords' slopes at the ends.
    """
    knots, values = np.asarray(knots, dtype=float), np.asarray(values, dtype=float)
    h = np.diff(knots)
    slopes = np.empty(len(values))
    slopes[1:-1] = (values[2:] - values[:-2]) / (knots[2:] - knots[:-2])
    chords = np.diff(values) / h
    slopes[0], slopes[-1] = ends if ends is not None else (chords[0], chords[-1])
    out = []
    for j in range(len(h)):
        v0, v1, m0, m1, hj = values[j], values[j + 1], slopes[j], slopes[j + 1], h[j]
        a2 = (3.0 * (v1 - v0) - (2.0 * m0 + m1) * hj) / hj ** 2
        a3 = (2.0 * (v0 - v1) + (m0 + m1) * hj) / hj ** 3
        out.append((float(v0), float(m0), float(a2), float(a3), 0.0, 0.0))
    return tuple(out)


def quintic(c: Sequence[float], s: float) -> tuple[float, float, float, float]:
    """Value and first three derivatives of c0 + c1 s + ... + c5 s⁵."""
    c0, c1, c2, c3, c4, c5 = c
    return (c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5)))),
            c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5))),
            2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5)),
            6 * c3 + s * (24 * c4 + s * 60 * c5))


def _derivative_at(coefficients: Sequence[Sequence[float]] | np.ndarray, s: np.ndarray) -> np.ndarray:
    """First derivative of each piece's quintic (rows of ``coefficients``) at its row of ``s`` (Horner)."""
    c = np.asarray(coefficients)
    out = 5.0 * c[:, 5, None]
    for i in (4, 3, 2, 1):
        out = out * s + i * c[:, i, None]
    return out


_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(16)


def _piece_lengths(knots: np.ndarray, xs, ys) -> np.ndarray:
    """Arc length of every piece (16-point Gauss-Legendre), all pieces at once."""
    h = np.diff(knots)[:, None]
    s = 0.5 * h * (_NODES + 1.0)
    speed = np.hypot(_derivative_at(xs, s), _derivative_at(ys, s))
    return 0.5 * h[:, 0] * (speed @ _WEIGHTS)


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
                arrival: float | None = None, kind: str = "quintic") -> SegmentPath:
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
    kind : {"quintic", "cubic"}
        The interpolation of position and heading: the quintic spline (C⁴) or
        cubic via points (:func:`cubic_pieces`, C¹: the reference's
        acceleration jumps at interior waypoints).

    Returns
    -------
    SegmentPath
    """
    points = np.asarray(points, dtype=float)
    chords = np.hypot(*np.diff(points, axis=0).T)
    knots = np.concatenate([[0.0], np.cumsum(chords)])
    ends_x, ends_y = np.diff(points, axis=0)[[0, -1]].T / chords[[0, -1]]   # unit end chords
    pieces = cubic_pieces if kind == "cubic" else _pieces
    for _ in range(_REFITS):
        xs, ys = pieces(knots, points[:, 0], ends_x), pieces(knots, points[:, 1], ends_y)
        refit = np.concatenate([[0.0], np.cumsum(_piece_lengths(knots, xs, ys))])
        converged = np.max(np.abs(refit - knots)) <= 1e-10 * refit[-1]
        knots = refit
        if converged:
            break
    xs, ys = pieces(knots, points[:, 0], ends_x), pieces(knots, points[:, 1], ends_y)
    s = np.linspace(0.0, 1.0, _SAMPLES) * np.diff(knots)[:, None]
    dx, dy = _derivative_at(xs, s), _derivative_at(ys, s)
    stretch = np.hypot(dx, dy)
    phi = np.unwrap(np.arctan2(dy, dx).ravel()).reshape(len(xs), _SAMPLES)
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
                       offset=pieces(knots, values), tangent=tangent, unwrap=unwrap,
                       shift=float(shift), min_stretch=float(np.min(stretch)))
