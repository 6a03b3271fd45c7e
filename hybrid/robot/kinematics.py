"""Kinematics of a robot with independently steered wheels (seed 002 Appendix A, seed 003).

Conventions (derived, see ``docs/robot-model.md``):

* wheel i sits at ``p_i = (x_i, y_i) = l_i (cos γ_i, sin γ_i)`` in the vehicle frame;
* ``β_i`` is the angle of the wheel plane from the vehicle x axis;
* the body twist ``w = (vx, vy, ω)`` is expressed in the vehicle frame, ``ξ̇ = Rᵀ(θ) w``;
* rolling row ``J1_i = [cos β_i, sin β_i, l_i sin(β_i − γ_i)]`` (rolling speed ``J1_i w``),
  sliding row ``C1_i = [−sin β_i, cos β_i, l_i cos(β_i − γ_i)]`` (lateral slip ``C1_i w``);
* for the control pair ``(i, j)``: ``Σ = C1_j × C1_i`` (the seed's Σ), so that
  ``w = Σ η`` satisfies both sliding constraints; ``N = ∂Σ/∂(β_i, β_j)``;
* the drift of ``ξ̈ = Rᵀ[Σ ν + N ζ η] + Rᵀ α_v`` is ``α_v = Σ3 η² (−Σ2, Σ1, 0)``.

Scalar functions use the :mod:`math` module (small arrays are dominated by numpy
overhead); ``sigma`` and ``sigma_derivative`` also accept numpy arrays of angles.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from automata.kernels import compile_function, float_literal

__all__ = [
    "as_floats",
    "wrap_angle",
    "sigma",
    "sigma_derivative",
    "sigma_terms",
    "SIGMA_CODE",
    "SIGMA_DERIVATIVE_CODE",
    "WHEEL_RATE_CODE",
    "ROLLING4_CODE",
    "compile_function",
    "float_literal",
    "FORMULA_NAMES",
    "alpha_v",
    "delta",
    "icr",
    "wheel_velocities",
    "wheel_states",
    "wheel_angle_rates",
    "wheel_angle_rate_values",
    "rolling_rows",
    "sliding_rows",
    "RigidFit",
]

_ONES = (1.0,) * 16
#: Below this speed (m/s) a wheel's direction of motion is undetermined.
SPEED_EPS = 1e-12
_HALF_PI = 0.5 * math.pi


def as_floats(values):
    """A numpy vector as a list of Python floats; lists and tuples as they are.

    The runtime's per-tick arithmetic on 3- and 4-vectors is faster on plain floats
    than through numpy.
    """
    return values.tolist() if isinstance(values, np.ndarray) else values


def wrap_angle(angle: float) -> float:
    """Wrap an angle to (−π, π]."""
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


_SCALARS = (float, int)


def _trig(b1, b2):
    b1, b2 = np.broadcast_arrays(np.asarray(b1, float), np.asarray(b2, float))
    return np.cos(b1), np.sin(b1), np.cos(b2), np.sin(b2)


def sigma(b1, b2, p1: Sequence[float], p2: Sequence[float]) -> np.ndarray:
    """Σ(β_c) for the control pair of wheels at ``p1 = (x1, y1)`` and ``p2 = (x2, y2)``.

    Parameters
    ----------
    b1, b2 : float or array_like
        Plane angles of the pair (rad).
    p1, p2 : sequence of two floats
        Wheel positions in the vehicle frame (m).

    Returns
    -------
    numpy.ndarray
        Shape (3,) for scalar angles, (3, ...) for arrays.
    """
    if isinstance(b1, _SCALARS) and isinstance(b2, _SCALARS):
        return np.array(sigma_terms(b1, b2, p1, p2)[0])
    c1, s1, c2, s2 = _trig(b1, b2)
    k1 = p1[0] * c1 + p1[1] * s1          # l1 cos(β1 − γ1)
    k2 = p2[0] * c2 + p2[1] * s2
    return np.stack((k1 * c2 - k2 * c1, k1 * s2 - k2 * s1, s1 * c2 - c1 * s2))


def sigma_derivative(b1, b2, p1: Sequence[float], p2: Sequence[float]) -> np.ndarray:
    """N(β_c) = ∂Σ/∂β_c, columns (∂/∂β1, ∂/∂β2); shape (3, 2) (or (3, 2, ...))."""
    if isinstance(b1, _SCALARS) and isinstance(b2, _SCALARS):
        return np.array(sigma_terms(b1, b2, p1, p2)[1])
    c1, s1, c2, s2 = _trig(b1, b2)
    k1 = p1[0] * c1 + p1[1] * s1
    k2 = p2[0] * c2 + p2[1] * s2
    d1 = p1[1] * c1 - p1[0] * s1          # −l1 sin(β1 − γ1) = ∂k1/∂β1
    d2 = p2[1] * c2 - p2[0] * s2
    cos12 = c1 * c2 + s1 * s2
    rows = ((d1 * c2 + k2 * s1, -k1 * s2 - d2 * c1),
            (d1 * s2 - k2 * c1, k1 * c2 - d2 * s1),
            (cos12, -cos12))
    return np.stack([np.stack(r) for r in rows])


#: Σ of the pair at ``(x1, y1)``, ``(x2, y2)`` with plane angles ``b1``, ``b2`` as statements (``cos`` and
#: ``sin`` in scope; results ``g0, g1, g2``), then N = ∂Σ/∂(β1, β2) from what they leave (results
#: ``n00, n01, n10, n11, n20, n21``, row-major): the one statement of the formulas, compiled into
#: :func:`sigma_terms` and into the tracking law (:func:`hybrid.control.tracking.pair_law`).
SIGMA_CODE = """\
c1, s1, c2, s2 = cos(b1), sin(b1), cos(b2), sin(b2)
k1 = x1 * c1 + y1 * s1
k2 = x2 * c2 + y2 * s2
g0, g1, g2 = k1 * c2 - k2 * c1, k1 * s2 - k2 * s1, s1 * c2 - c1 * s2
"""
SIGMA_DERIVATIVE_CODE = """\
d1 = y1 * c1 - x1 * s1
d2 = y2 * c2 - x2 * s2
cos12 = c1 * c2 + s1 * s2
n00, n01 = d1 * c2 + k2 * s1, -k1 * s2 - d2 * c1
n10, n11 = d1 * s2 - k2 * c1, k1 * c2 - d2 * s1
n20, n21 = cos12, -cos12
"""
#: The steering rate ``rate`` of the wheel at ``(x, y)`` that follows its velocity under the twist
#: ``(vx, vy, om)`` and the twist rate ``(ax, ay, aw)`` (0 at rest), as statements: compiled into
#: :func:`wheel_angle_rate_values` and into the tracking law.
WHEEL_RATE_CODE = """\
ux, uy = vx - om * y, vy + om * x
dx, dy = ax - aw * y, ay + aw * x
sq = ux * ux + uy * uy
rate = 0.0 if sq <= SPEED_EPS_SQ else (ux * dy - uy * dx) / sq
"""
#: :meth:`RigidFit.rolling` of four wheels without slip, unrolled, as statements: from the cosines
#: ``c1..c4`` and sines ``s1..s4`` of the wheel angles and the drive twist ``(vx, vy, om)`` to the realized
#: body twist ``(rx, ry, rw)``; the fit's wheel positions ``{x1}..{y4}`` and normal-equation inverse
#: ``{g00}..{g22}`` are written in (:meth:`RigidFit.rolling4_code`). Compiled into
#: :attr:`RigidFit.rolling4` and into the exact kinematic hold (:func:`hybrid.loop.exact_hold`).
ROLLING4_CODE = """\
speed = c1 * (vx - om * {y1}) + s1 * (vy + om * {x1})
px1, py1 = speed * c1, speed * s1
speed = c2 * (vx - om * {y2}) + s2 * (vy + om * {x2})
px2, py2 = speed * c2, speed * s2
speed = c3 * (vx - om * {y3}) + s3 * (vy + om * {x3})
px3, py3 = speed * c3, speed * s3
speed = c4 * (vx - om * {y4}) + s4 * (vy + om * {x4})
px4, py4 = speed * c4, speed * s4
bx = 0.0 + px1 + px2 + px3 + px4
by = 0.0 + py1 + py2 + py3 + py4
bw = 0.0 + ({x1} * py1 - {y1} * px1) + ({x2} * py2 - {y2} * px2) + ({x3} * py3 - {y3} * px3) + ({x4} * py4 - {y4} * px4)
rx = {g00} * bx + {g01} * by + {g02} * bw
ry = {g10} * bx + {g11} * by + {g12} * bw
rw = {g20} * bx + {g21} * by + {g22} * bw
"""


#: The names the formula statements read besides their inputs (a namespace for :func:`compile_function`).
FORMULA_NAMES = {"cos": math.cos, "sin": math.sin, "SPEED_EPS_SQ": SPEED_EPS * SPEED_EPS}

sigma_terms = compile_function(
    "sigma_terms", "b1, b2, p1, p2, *, derivative=True",
    "x1, y1 = p1\nx2, y2 = p2\n" + SIGMA_CODE + "if not derivative:\n    return (g0, g1, g2), None\n"
    + SIGMA_DERIVATIVE_CODE + "return (g0, g1, g2), ((n00, n01), (n10, n11), (n20, n21))", FORMULA_NAMES,
    """Σ and N for scalar angles as plain tuples (one set of trigonometric calls; :data:`SIGMA_CODE`).

    Parameters
    ----------
    b1, b2 : float
        Plane angles of the pair (rad).
    p1, p2 : sequence of two floats
        Wheel positions in the vehicle frame (m).
    derivative : bool
        Also N.

    Returns
    -------
    sig : tuple of 3 floats
    n : tuple of 3 (∂/∂β1, ∂/∂β2) tuples, or None when ``derivative`` is False
    """)


def alpha_v(sig: Sequence[float] | np.ndarray, eta: float) -> np.ndarray:
    """Drift of the posture acceleration in the vehicle frame: ``Σ3 η² (−Σ2, Σ1, 0)``."""
    scale = sig[2] * eta * eta
    return np.array((-sig[1] * scale, sig[0] * scale, 0.0))


def delta(sig: Sequence[float], n, eta: float, theta: float) -> np.ndarray:
    """δ(χ) = Rᵀ(θ) [Σ, N1 η, N2 η] (3x3), mapping (ν, ζ1, ζ2) to ξ̈ minus the drift.

    ``n`` is N as a (3, 2) array or nested sequence.
    """
    c, s = math.cos(theta), math.sin(theta)
    cols = ((sig[0], sig[1], sig[2]), (n[0][0] * eta, n[1][0] * eta, n[2][0] * eta),
            (n[0][1] * eta, n[1][1] * eta, n[2][1] * eta))
    return np.array([[c * a[0] - s * a[1] for a in cols],
                     [s * a[0] + c * a[1] for a in cols],
                     [a[2] for a in cols]])


def icr(sig: Sequence[float] | np.ndarray, *, tol: float = 1e-12) -> tuple[float, float] | None:
    """Instantaneous centre of rotation in the vehicle frame, ``(−Σ2/Σ3, Σ1/Σ3)``.

    Returns ``None`` when the ICR is at infinity (pure translation, ``|Σ3|`` at most
    ``tol`` times ``|Σ|``) or undetermined (``Σ = 0``).
    """
    scale = math.sqrt(sig[0] * sig[0] + sig[1] * sig[1] + sig[2] * sig[2])
    if scale == 0.0 or abs(sig[2]) <= tol * scale:
        return None
    return (float(-sig[1] / sig[2]), float(sig[0] / sig[2]))


def wheel_velocities(twist: Sequence[float] | np.ndarray, xs: Sequence[float], ys: Sequence[float]):
    """Rigid-body velocity ``(vx − ω y_i, vy + ω x_i)`` of each wheel centre: two lists."""
    vx, vy, om = as_floats(twist)
    return [vx - om * y for y in ys], [vy + om * x for x in xs]


def wheel_states(twist: Sequence[float] | np.ndarray, xs: Sequence[float], ys: Sequence[float],
                 current: Sequence[float] | np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Plane angle and signed rolling speed of every wheel for a body twist.

    The 180° rule: of the two plane angles that roll along the wheel's velocity,
    the one nearest ``current`` (default 0, i.e. a value in (−π/2, π/2]) is kept and
    the rolling speed is negative when the wheel rolls backwards. A wheel whose
    centre does not move keeps its current angle, with speed 0.

    Returns
    -------
    angles, speeds : numpy.ndarray
        Shape (n,) each; ``angles[i] − current[i]`` lies in (−π/2, π/2].
    """
    ux, uy = wheel_velocities(twist, xs, ys)
    n = len(xs)
    angles = [0.0] * n
    speeds = [0.0] * n
    for i in range(n):
        cur = 0.0 if current is None else float(current[i])
        speed = math.hypot(ux[i], uy[i])
        if speed <= SPEED_EPS:
            angles[i] = cur
            continue
        d = wrap_angle(math.atan2(uy[i], ux[i]) - cur)
        if d > _HALF_PI:
            d, speed = d - math.pi, -speed
        elif d <= -_HALF_PI:
            d, speed = d + math.pi, -speed
        angles[i] = cur + d
        speeds[i] = speed
    return np.array(angles), np.array(speeds)


def wheel_angle_rates(twist: Sequence[float], twist_rate: Sequence[float],
                      xs: Sequence[float], ys: Sequence[float]) -> np.ndarray:
    """Time derivative of the wheel plane angles that follow the wheel velocities.

    With ``u_i`` the velocity of wheel centre i, ``β̇_i = (u_x u̇_y − u_y u̇_x)/|u_i|²``
    (independent of the 180° representative). Wheels at rest get rate 0.
    """
    return np.array(wheel_angle_rate_values(as_floats(twist), as_floats(twist_rate), xs, ys))


wheel_angle_rate_values = compile_function(
    "wheel_angle_rate_values", "twist, twist_rate, xs, ys",
    "vx, vy, om = twist\nax, ay, aw = twist_rate\nrates = []\nfor x, y in zip(xs, ys):\n"
    + "".join(f"    {line}\n" for line in WHEEL_RATE_CODE.splitlines()) + "    rates.append(rate)\nreturn rates",
    FORMULA_NAMES, """:func:`wheel_angle_rates` of float sequences, as a list (the tick path;
    :data:`WHEEL_RATE_CODE`).""")


def rolling_rows(beta, xs, ys) -> np.ndarray:
    """J1(β): rows ``[cos β_i, sin β_i, l_i sin(β_i − γ_i)]``, shape (n, 3)."""
    b = np.asarray(beta, float)
    c, s = np.cos(b), np.sin(b)
    return np.column_stack((c, s, np.asarray(xs) * s - np.asarray(ys) * c))


def sliding_rows(beta, xs, ys) -> np.ndarray:
    """C1(β): rows ``[−sin β_i, cos β_i, l_i cos(β_i − γ_i)]``, shape (n, 3)."""
    b = np.asarray(beta, float)
    c, s = np.cos(b), np.sin(b)
    return np.column_stack((-s, c, np.asarray(xs) * c + np.asarray(ys) * s))


class RigidFit:
    """Least-squares rigid-body twist of measured wheel-centre velocities (forward kinematics).

    The velocity of wheel centre i under the twist ``w`` is ``A_i w`` with
    ``A_i = [[1, 0, −y_i], [0, 1, x_i]]``; the twist that best explains wheel velocities
    ``v_i`` solves the normal equations ``(Σ A_iᵀ A_i) w = Σ A_iᵀ v_i``, whose 3x3 matrix
    depends only on the geometry: its inverse is computed once. The residual
    ``(Σ |v_i − A_i w|²)^½`` is the rolling-constraint misfit (m/s): 0 exactly when the
    wheels agree with one rigid motion.

    The methods take plain floats (the tick path) or numpy arrays of equal shape
    (one entry per sample, the trace).

    Parameters
    ----------
    xs, ys : sequence of float
        Wheel positions in the vehicle frame (m), at least two distinct.
    """

    __slots__ = ("xs", "ys", "_positions", "_inverse", "_rolling4")

    def __init__(self, xs: Sequence[float], ys: Sequence[float]) -> None:
        self.xs, self.ys = tuple(float(x) for x in xs), tuple(float(y) for y in ys)
        self._positions = tuple(zip(self.xs, self.ys))
        sx, sy = sum(self.xs), sum(self.ys)
        s2 = sum(x * x + y * y for x, y in zip(self.xs, self.ys))
        n = float(len(self.xs))
        gram = np.array([[n, 0.0, -sy], [0.0, n, sx], [-sy, sx, s2]])
        self._inverse = tuple(map(tuple, np.linalg.inv(gram).tolist()))
        self._rolling4 = None

    def twist(self, ux: Sequence, uy: Sequence) -> tuple:
        """The least-squares twist ``(vx, vy, ω)`` of wheel-centre velocities ``(ux_i, uy_i)``."""
        bx, by = sum(ux), sum(uy)
        bw = sum(x * b - y * a for x, y, a, b in zip(self.xs, self.ys, ux, uy))
        (g00, g01, g02), (g10, g11, g12), (g20, g21, g22) = self._inverse
        return (g00 * bx + g01 * by + g02 * bw, g10 * bx + g11 * by + g12 * bw, g20 * bx + g21 * by + g22 * bw)

    def residual(self, ux: Sequence, uy: Sequence, twist: Sequence):
        """``(Σ |u_i − A_i w|²)^½`` (m/s) of the wheel velocities against the twist ``w``."""
        vx, vy, om = twist
        return sum((a - vx + om * y) ** 2 + (b - vy - om * x) ** 2
                   for x, y, a, b in zip(self.xs, self.ys, ux, uy)) ** 0.5

    def rolling_velocities(self, cos_beta: Sequence, sin_beta: Sequence, drive: Sequence,
                           factors: Sequence | None = None) -> tuple[list, list]:
        """Wheel-centre velocities ``(ux_i, uy_i)`` when each wheel rolls at the speed a drive twist asks of it.

        Wheel i, its plane along ``(cos β_i, sin β_i)``, rolls at ``J1_i(β) w_d`` (times
        ``factors[i]`` when given: slip) and moves along its plane only.

        Parameters
        ----------
        cos_beta, sin_beta : sequence of 4 floats or arrays
            Cosines and sines of the wheel plane angles.
        drive : sequence of 3 floats or arrays
            The drive twist ``w_d``.
        factors : sequence of 4 floats, optional
            Rolling-speed factors (slip).
        """
        vx, vy, om = drive
        ux, uy = [], []
        for i, (x, y, c, s) in enumerate(zip(self.xs, self.ys, cos_beta, sin_beta)):
            speed = c * (vx - om * y) + s * (vy + om * x)
            if factors is not None:
                speed = speed * factors[i]
            ux.append(speed * c)
            uy.append(speed * s)
        return ux, uy

    def rolling(self, cos_beta: Sequence, sin_beta: Sequence, drive: Sequence, factors: Sequence | None = None):
        """The body twist the rolling wheels realize: ``twist(*rolling_velocities(...))`` in one pass (the
        tick path); ``w_d`` itself when every wheel is tangent to its velocity under ``w_d``."""
        vx, vy, om = drive
        bx = by = bw = 0.0
        for (x, y), c, s, f in zip(self._positions, cos_beta, sin_beta, _ONES if factors is None else factors):
            speed = (c * (vx - om * y) + s * (vy + om * x)) * f
            px, py = speed * c, speed * s
            bx += px
            by += py
            bw += x * py - y * px
        (g00, g01, g02), (g10, g11, g12), (g20, g21, g22) = self._inverse
        return (g00 * bx + g01 * by + g02 * bw, g10 * bx + g11 * by + g12 * bw, g20 * bx + g21 * by + g22 * bw)

    @property
    def rolling4(self):
        """:meth:`rolling` of four wheels without slip as a function ``rolling4(c1, c2, c3, c4, s1, s2, s3, s4,
        vx, vy, om) -> (vx, vy, omega)``: the cosines ``c_i``, sines ``s_i`` of the wheel angles and the drive
        twist as scalars, the same floating-point operations in the same order (bit-identical;
        ``tests/test_kinematics.py``); :data:`ROLLING4_CODE` compiled for this fit on first use.

        Raises
        ------
        ValueError
            The fit is not of four wheels.
        """
        if self._rolling4 is None:
            self._rolling4 = compile_function("rolling4", "c1, c2, c3, c4, s1, s2, s3, s4, vx, vy, om",
                                              self.rolling4_code() + "return rx, ry, rw", {},
                                              "The body twist four rolling wheels realize (:attr:`RigidFit.rolling4`).")
        return self._rolling4

    def rolling4_code(self) -> str:
        """:data:`ROLLING4_CODE` with this fit's wheel positions and normal-equation inverse written in as
        exact constants (statements to splice into a generated function).

        Raises
        ------
        ValueError
            The fit is not of four wheels.
        """
        if len(self.xs) != 4:
            raise ValueError(f"rolling4 needs four wheels, the fit has {len(self.xs)}")
        constants = {f"{axis}{i + 1}": float_literal(v) for axis, vs in (("x", self.xs), ("y", self.ys))
                     for i, v in enumerate(vs)}
        constants.update({f"g{i}{j}": float_literal(v) for i, row in enumerate(self._inverse)
                          for j, v in enumerate(row)})
        return ROLLING4_CODE.format(**constants)
