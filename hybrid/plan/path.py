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
from functools import cached_property

import numpy as np

from automata.kernels import compile_function, float_literal
from hybrid.robot.kinematics import wrap_angle

__all__ = ["SegmentPath", "fit_segment", "quintic", "cubic_pieces", "PATH_KINDS"]

#: The path kinds of the trajectory format (``path:``): the quintic spline (default) and cubic via points.
PATH_KINDS = ("quintic", "cubic")

_SAMPLES = 16          # unwrap samples per spline piece
_REFITS = 8            # arc-length reparametrization sweeps (converges in ~4)
_TWO_PI = 2.0 * math.pi


def _band_solve(rows: list[list[float]], rhs: list[float]) -> list[float]:
    """Solve a band system (3 sub- and 3 superdiagonals) by LU with partial pivoting, O(n).

    ``rows[i]`` holds the entries of row ``i`` in columns ``i - 3 .. i + 3``
    (entries outside the matrix are zero). Elimination of column ``k`` looks
    at the (at most four) rows still active there, pivots on the largest, and
    the pivot row keeps columns ``k .. k + 6`` (the fill of row exchanges).

    Raises
    ------
    numpy.linalg.LinAlgError
        A zero or non-finite pivot (the system is singular or overflows).
    """
    size = len(rows)
    active = [rows[i][3 - i:] + [0.0] * (3 - i) + [rhs[i]] for i in range(min(4, size))]
    upper: list[float] = []
    for k in range(size):
        if k and k + 3 < size:
            active.append(rows[k + 3] + [rhs[k + 3]])
        pivot = active[0]
        largest = abs(pivot[0])
        for row in active:
            if abs(row[0]) > largest:
                pivot, largest = row, abs(row[0])
        if not largest > 0.0 or largest == math.inf:
            raise np.linalg.LinAlgError("the spline system is singular")
        p0, p1, p2, p3, p4, p5, p6, b = pivot
        upper += pivot
        reduced = []
        for row in active:
            if row is not pivot:
                r0, r1, r2, r3, r4, r5, r6, c = row
                f = r0 / p0
                reduced.append([r1 - f * p1, r2 - f * p2, r3 - f * p3, r4 - f * p4, r5 - f * p5,
                                r6 - f * p6, 0.0, c - f * b])
        active = reduced
    x = [0.0] * (size + 6)
    for k in range(size - 1, -1, -1):
        row = upper[8 * k:8 * k + 8]                # named: Cython 3.3 cannot unpack a slice expression
        p0, p1, p2, p3, p4, p5, p6, b = row
        x[k] = (b - p1 * x[k + 1] - p2 * x[k + 2] - p3 * x[k + 3] - p4 * x[k + 4] - p5 * x[k + 5]
                - p6 * x[k + 6]) / p0
    return x[:size]


def _pieces(knots: np.ndarray, values: np.ndarray, ends: tuple[float, float] | None = None
            ) -> tuple[tuple[float, ...], ...]:
    r"""Ascending coefficients (c0..c5) per piece of the interpolating quintic spline.

    The spline is C⁴ at the interior knots. With ``ends`` the first
    derivatives at both ends are clamped to them and the second derivatives
    vanish; without, the ends are natural (second and third derivatives
    vanish).

    The unknowns are the first and second derivatives ``m_j, q_j`` at every
    knot. On piece ``j`` (width ``h``, rise ``d = v_{j+1} - v_j``) the spline
    is the quintic Hermite interpolant of ``(v, m, q)`` at both ends; in
    ``t = s/h`` its normalized coefficients ``a_i = c_i h^i`` are

        a0 = v_j, a1 = h m_j, a2 = h² q_j / 2,
        a3 = 10 d - 6 h m_j - 4 h m_{j+1} - (3 q_j - q_{j+1}) h² / 2,
        a4 = -15 d + 8 h m_j + 7 h m_{j+1} + (3 q_j / 2 - q_{j+1}) h²,
        a5 = 6 d - 3 h (m_j + m_{j+1}) + (q_{j+1} - q_j) h² / 2,

    so values, first and second derivatives are continuous by construction,
    and its third and fourth derivatives at its left (+) and right (−) end are

        h³ f'''₊ = 60 d - 36 h m_j - 24 h m_{j+1} - 9 h² q_j + 3 h² q_{j+1},
        h³ f'''₋ = 60 d - 24 h m_j - 36 h m_{j+1} - 3 h² q_j + 9 h² q_{j+1},
        h⁴ f''''₊ = -360 d + 192 h m_j + 168 h m_{j+1} + 36 h² q_j - 24 h² q_{j+1},
        h⁴ f''''₋ = 360 d - 168 h m_j - 192 h m_{j+1} - 24 h² q_j + 36 h² q_{j+1}.

    At an interior knot ``j`` (widths ``a`` left, ``b`` right; rises ``d₋, d₊``)
    f''''₋ = f''''₊ and f'''₋ = f'''₊ read

        -168 m_{j-1}/a³ - 24 q_{j-1}/a² - 192 (1/a³ + 1/b³) m_j + 36 (1/a² - 1/b²) q_j
            - 168 m_{j+1}/b³ + 24 q_{j+1}/b² = -360 (d₋/a⁴ + d₊/b⁴),
        -24 m_{j-1}/a² - 3 q_{j-1}/a + 36 (1/b² - 1/a²) m_j + 9 (1/a + 1/b) q_j
            + 24 m_{j+1}/b² - 3 q_{j+1}/b = 60 (d₊/b³ - d₋/a³);

    clamped ends give ``m = ends``, ``q = 0``; natural ends ``q = 0`` and
    f''' = 0 (the first or last row above, with the other side dropped). In
    the order ``m_0, q_0, m_1, q_1, ...`` this is block tridiagonal with 2×2
    blocks, but not block diagonally dominant: on equal widths ``h`` and with
    ``s q_j`` as unknown, the f''' row is dominant only for ``s > 4 h`` and the
    f'''' row only for ``s < h``. So it is solved as a band system with partial
    pivoting (:func:`_band_solve`): O(n) time and memory, plain floats, no
    scipy. The unknowns solved for are ``m_j`` and ``s_j q_j`` (``s_j`` the
    shorter adjacent width), each row is scaled to a unit diagonal, and the
    known end values are moved to the right-hand side. The normalized
    coefficients ``a_i`` are then as accurate as the 6n-coefficient solve for
    width ratios up to about 30 (≈ 4e-13 relative); beyond, the error grows
    about as the ratio squared (≈ 3e-12 at 100, 6e-11 at 300).

    Raises
    ------
    numpy.linalg.LinAlgError
        The system is singular or its solution not finite (knot spacings that
        under- or overflow).
    """
    k, v = [float(t) for t in knots], [float(t) for t in values]
    widths = [b - a for a, b in zip(k, k[1:])]
    rises = [b - a for a, b in zip(v, v[1:])]
    pieces = len(widths)
    scale = [widths[0]] + [min(a, b) for a, b in zip(widths, widths[1:])] + [widths[-1]]
    unit = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    try:
        inv = [1.0 / h for h in widths]
        w = [1.0 / s for s in scale]            # the unknowns are m_j and s_j q_j
        rows: list[list[float]] = [[0.0, 0.0, 0.0, -1.0, -0.25 * widths[0] * w[0], -2.0 / 3.0,
                                    widths[0] * w[1] / 12.0], unit]
        rhs = [-5.0 / 3.0 * rises[0] * inv[0], 0.0]
        for j in range(1, pieces):
            a1, b1, wl, wj, wr = inv[j - 1], inv[j], w[j - 1], w[j], w[j + 1]
            a2, b2 = a1 * a1, b1 * b1
            a3, b3 = a2 * a1, b2 * b1
            g = 1.0 / (192.0 * (a3 + b3))      # rows scaled to a unit diagonal (pivot choice)
            rows.append([0.0, -168.0 * a3 * g, -24.0 * a2 * wl * g, -1.0, 36.0 * (a2 - b2) * wj * g,
                         -168.0 * b3 * g, 24.0 * b2 * wr * g])
            rhs.append(-360.0 * (rises[j - 1] * a3 * a1 + rises[j] * b3 * b1) * g)
            g = 1.0 / (9.0 * (a1 + b1) * wj)
            rows.append([-24.0 * a2 * g, -3.0 * a1 * wl * g, 36.0 * (b2 - a2) * g, 1.0, 24.0 * b2 * g,
                         -3.0 * b1 * wr * g, 0.0])
            rhs.append(60.0 * (rises[j] * b3 - rises[j - 1] * a3) * g)
        rows += [[0.0, -2.0 / 3.0, -widths[-1] * w[-2] / 12.0, -1.0, 0.25 * widths[-1] * w[-1], 0.0, 0.0],
                 unit]
        rhs += [-5.0 / 3.0 * rises[-1] * inv[-1], 0.0]
    except ZeroDivisionError:
        raise np.linalg.LinAlgError("the spline system is singular (a knot spacing is zero)") from None
    size = len(rows)
    known = {1: 0.0, size - 1: 0.0}
    if ends is not None:
        rows[0], rows[-2] = unit, unit
        known.update({0: float(ends[0]), size - 2: float(ends[1])})
    for col, value in known.items():       # rows[col] is the unit row of a known unknown
        rhs[col] = value
        for i in range(max(col - 3, 0), min(col + 4, size)):
            if i != col and rows[i][col - i + 3]:
                rows[i] = list(rows[i])
                rhs[i] -= rows[i][col - i + 3] * value
                rows[i][col - i + 3] = 0.0
    x = _band_solve(rows, rhs)
    out = []
    for j in range(pieces):
        h, d, i1 = widths[j], rises[j], inv[j]
        m0, q0, m1, q1 = x[2 * j], x[2 * j + 1] * w[j], x[2 * j + 2], x[2 * j + 3] * w[j + 1]
        hm0, hm1, hhq0, hhq1 = h * m0, h * m1, h * h * q0, h * h * q1
        i3 = i1 * i1 * i1
        c = (v[j], m0, 0.5 * q0,
             (10.0 * d - 6.0 * hm0 - 4.0 * hm1 - 1.5 * hhq0 + 0.5 * hhq1) * i3,
             (-15.0 * d + 8.0 * hm0 + 7.0 * hm1 + 1.5 * hhq0 - hhq1) * i3 * i1,
             (6.0 * d - 3.0 * (hm0 + hm1) + 0.5 * (hhq1 - hhq0)) * i3 * i1 * i1)
        if not all(map(math.isfinite, c)):
            raise np.linalg.LinAlgError("the spline system has no finite solution")
        out.append(c)
    return tuple(out)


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
    h = horner(c)
    return (value_slopes(h, s)[0], *slopes(h, s))


def horner(c: Sequence[float]) -> tuple[float, ...]:
    """The coefficients ``c0..c5`` of a quintic and the products its derivatives' Horner forms use,
    ``2 c2, 3 c3, 4 c4, 6 c3, 12 c4, 24 c4`` (computed once per piece, not per evaluation)."""
    c0, c1, c2, c3, c4, c5 = (float(v) for v in c)
    return (c0, c1, c2, c3, c4, c5, 2 * c2, 3 * c3, 4 * c4, 6 * c3, 12 * c4, 24 * c4)


#: The first two derivatives of the quintic, the statements :data:`VALUE_SLOPES_CODE` and :data:`SLOPES_CODE`
#: share (written once).
_DERIVATIVES_CODE = """\
{d1} = c1 + s * (k2 + s * (k3 + s * (k4 + s * 5 * c5)))
{d2} = k2 + s * (l3 + s * (l4 + s * 20 * c5))
"""
#: The value and first two derivatives at ``s`` of the quintic of :func:`horner` coefficients ``{h}``, as
#: statements setting ``{v}``, ``{d1}``, ``{d2}`` (Horner forms, ``s`` in scope): compiled into
#: :func:`value_slopes`, into :meth:`SegmentPath.motion` and into the reference's time law.
VALUE_SLOPES_CODE = """\
c0, c1, c2, c3, c4, c5, k2, k3, k4, l3, l4, _ = {h}
{v} = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
""" + _DERIVATIVES_CODE
#: The first three derivatives at ``s`` of the quintic of :func:`horner` coefficients ``{h}``, as statements
#: setting ``{d1}``, ``{d2}``, ``{d3}``: compiled into :func:`slopes` and :meth:`SegmentPath.bending`.
SLOPES_CODE = """\
_, c1, _, _, _, c5, k2, k3, k4, l3, l4, m4 = {h}
""" + _DERIVATIVES_CODE + """\
{d3} = l3 + s * (m4 + s * 60 * c5)
"""

value_slopes = compile_function(
    "value_slopes", "h, s", "s: float\n" + VALUE_SLOPES_CODE.format(h="h", v="v", d1="d1", d2="d2")
    + "return v, d1, d2", {},
    """Value and first two derivatives at ``s`` of the quintic of :func:`horner` coefficients ``h``
(:data:`VALUE_SLOPES_CODE`).""")

slopes = compile_function(
    "slopes", "h, s", "s: float\n" + SLOPES_CODE.format(h="h", d1="d1", d2="d2", d3="d3")
    + "return d1, d2, d3", {},
    """First three derivatives at ``s`` of the quintic of :func:`horner` coefficients ``h``
(:data:`SLOPES_CODE`).""")

#: The piece of ``u`` of a path's :attr:`SegmentPath.table` (``knots, end, last, hx, hy, hd, tangent,
#: unwrap, shift``): ``u`` clamped to ``[0, end]``, its piece ``j`` (the last one at the end) and the
#: offset ``s`` in it, as statements.
PIECE_CODE = """\
knots, end, last, hx, hy, hd, tangent, unwrap, shift = table
u = 0.0 if 0.0 > u else end if end < u else u
j = bisect_right(knots, u) - 1
if last < j:
    j = last
s = u - knots[j]
"""
#: :meth:`SegmentPath.motion` at ``u`` as statements (after :data:`PIECE_CODE`): the pose and its first
#: derivative ``x, y, th, dx, dy, dth`` (the tangent heading's branch of ``atan2`` chosen by the stored
#: unwrapped samples).
MOTION_CODE = PIECE_CODE + VALUE_SLOPES_CODE.format(h="hx[j]", v="x", d1="dx", d2="ddx") \
    + VALUE_SLOPES_CODE.format(h="hy[j]", v="y", d1="dy", d2="ddy") \
    + VALUE_SLOPES_CODE.format(h="hd[j]", v="d", d1="dd", d2="ddd") + f"""\
if not tangent:
    th, dth = d, dd
else:
    h = knots[j + 1] - knots[j]
    sample = int(s / h * {_SAMPLES - 1} + 0.5)
    near = unwrap[j][{_SAMPLES - 1} if {_SAMPLES - 1} < sample else sample]
    raw = atan2(dy, dx)
    th = raw + {float_literal(_TWO_PI)} * round((near - raw) / {float_literal(_TWO_PI)}) + d + shift
    dth = (dx * ddy - dy * ddx) / (dx * dx + dy * dy) + dd
"""
#: :meth:`SegmentPath.bending` at ``u`` as statements (after :data:`PIECE_CODE`): ``dx, dy, dth, ddx, ddy,
#: ddth``.
BENDING_CODE = PIECE_CODE + SLOPES_CODE.format(h="hx[j]", d1="dx", d2="ddx", d3="dddx") \
    + SLOPES_CODE.format(h="hy[j]", d1="dy", d2="ddy", d3="dddy") \
    + SLOPES_CODE.format(h="hd[j]", d1="dd", d2="ddd", d3="_") + """\
if not tangent:
    dth, ddth = dd, ddd
else:
    den = dx * dx + dy * dy
    num = dx * ddy - dy * ddx
    dth = num / den + dd
    ddth = ((dx * dddy - dy * dddx) * den - num * 2.0 * (dx * ddx + dy * ddy)) / (den * den) + ddd
"""
#: The float locals of :data:`PIECE_CODE`, :data:`MOTION_CODE`, :data:`BENDING_CODE` (declarations: no
#: code in Python; the compiled kernels' C doubles).
PATH_FLOATS = "u: float\nend: float\ns: float\nshift: float\nh: float\nnear: float\nraw: float\n"
#: The names the path statements read besides their inputs.
PATH_NAMES = {"bisect_right": bisect_right, "atan2": math.atan2}

path_motion = compile_function("path_motion", "table, u", PATH_FLOATS + MOTION_CODE
                               + "return x, y, th, dx, dy, dth", PATH_NAMES,
                               ":meth:`SegmentPath.motion` of a path's table (:data:`MOTION_CODE`).")

path_bending = compile_function("path_bending", "table, u", PATH_FLOATS + BENDING_CODE
                                + "return dx, dy, dth, ddx, ddy, ddth", PATH_NAMES,
                                ":meth:`SegmentPath.bending` of a path's table (:data:`BENDING_CODE`).")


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
        return self.motion(u) + self.bending(u)[3:]

    @cached_property
    def _horner(self) -> tuple[tuple[tuple[float, ...], ...], ...]:
        """:func:`horner` of every piece of ``x``, ``y`` and ``offset``."""
        return tuple(tuple(horner(c) for c in pieces) for pieces in (self.x, self.y, self.offset))

    @cached_property
    def table(self) -> tuple:
        """What the path statements read (:data:`PIECE_CODE`): ``knots``, the length, the last piece's
        index, :attr:`_horner`'s three, ``tangent``, ``unwrap`` and ``shift``."""
        return (self.knots, self.knots[-1], len(self.x) - 1, *self._horner, self.tangent, self.unwrap, self.shift)

    def motion(self, u: float) -> tuple[float, float, float, float, float, float]:
        """Pose and its first derivative in ``u``: ``x, y, θ, x', y', θ'`` (the first six of :meth:`evaluate`).

        The reference's pose and velocity at a tick (the tangent heading's branch of
        ``atan2`` is chosen here; no third derivative is computed; :data:`MOTION_CODE`).
        """
        return path_motion(self.table, u)

    def bending(self, u: float) -> tuple[float, float, float, float, float, float]:
        """The first two derivatives of the pose in ``u``: ``x', y', θ', x'', y'', θ''`` (the last six of
        :meth:`evaluate`; what the reference's acceleration needs, without the pose; :data:`BENDING_CODE`)."""
        return path_bending(self.table, u)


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
