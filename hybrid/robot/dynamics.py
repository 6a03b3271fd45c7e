"""Lagrangian dynamics of the 4WS4WD robot (seed 002 Appendix A, corrected and generalized).

Kinetic energy (body twist ``w``, steering rates ``β̇``, wheel spin rates ``φ̇``)::

    T = ½ wᵀ M w + wᵀ V β̇ + ½ β̇ᵀ J_β β̇ + ½ φ̇ᵀ J_φ φ̇,   φ̇ = Eᵀ w,  E = J1ᵀ(β) J2⁻¹

with ``M`` of the seed's (14) but ``M33 = I_f + m_w Σ l_i²``, ``J_β = ½ I_w I₄``,
``J_φ = I_w I₄``, ``J2 = r I₄``. ``V`` couples the frame's yaw rate with the wheels'
steering rates; a wheel's yaw inertia about its steering axis is ``J_β``, so the
consistent coupling is ``V_3i = ½ I_w`` (the seed prints ``I_w``). Steering is
servo-driven (prescribed); its reaction on the frame (``V β̈``) is neglected, as in
the seed's (17).

Generalization of (17): the admissible twists are ``w = u s`` with ``u`` the unit
null vector of C1(β) (the smallest right singular vector, so the model also holds in
cross driving where Σ of both pairs can vanish; :func:`null_direction` computes it in
closed form from the 3x3 Gram matrix ``C1ᵀ C1``). Kane's equation along ``u`` with
``ẇ = ẇ⊥ + u a`` (``ẇ⊥`` keeps the sliding constraints, Baumgarte-stabilized) gives::

    (uᵀ D u) a = uᵀ E τ − bias,   D = M + E J_φ Eᵀ,
    bias = uᵀ D ẇ⊥ + uᵀ E J_φ Ėᵀ w − uᵀ ad*_w(M w)

``ad*_w p = (ω p_y, −ω p_x, v_y p_x − v_x p_y)`` is the rigid-body (SE(2)) term; since
``wᵀ ad*_w p = 0`` it vanishes along admissible motions and acts only on a twist that
has left the null space (slip). For ``u = Σ/|Σ|`` this is the seed's
``h1 η̇ + Φ1 ζ η = Σᵀ E τ`` (``Ėᵀ w = 0`` when the wheels follow the ICR).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from hybrid.robot import kinematics as kin

__all__ = ["mass_matrix", "steering_inertia", "spin_inertia", "coupling", "E_matrix", "D_matrix",
           "h1", "phi1", "ad_star", "inertial_force", "null_direction", "wheel_geometry", "constrained_terms",
           "acceleration", "acceleration_values", "reduced_acceleration",
           "drive_torques", "computed_torque", "kinetic_energy", "distribute", "BAUMGARTE"]

#: Rate (1/s) at which a violation of the sliding constraints is driven back to zero.
BAUMGARTE = 20.0
#: Relative size below which an eigenvalue gap or eigenvalue of C1ᵀ C1 counts as zero.
_EIGEN_TOL = 1e-10
_THIRD_TURN = 2.0 * math.pi / 3.0


def mass_matrix(robot) -> np.ndarray:
    """M (3x3) of the seed's (14) with the corrected ``M33 = I_f + m_w Σ l_i²``
    (entries from ``robot.inertia_terms``)."""
    m, sx, sy, izz = robot.inertia_terms
    return np.array([[m, 0.0, -sy], [0.0, m, sx], [-sy, sx, izz]])


def steering_inertia(robot) -> np.ndarray:
    """J_β = ½ I_w I₄."""
    return 0.5 * robot.wheel_inertia * np.eye(4)


def spin_inertia(robot) -> np.ndarray:
    """J_φ = I_w I₄."""
    return robot.wheel_inertia * np.eye(4)


def coupling(robot) -> np.ndarray:
    """V (3x4): yaw rate times steering rates, third row ``½ I_w``."""
    v = np.zeros((3, 4))
    v[2, :] = 0.5 * robot.wheel_inertia
    return v


def E_matrix(robot, beta: Sequence[float]) -> np.ndarray:
    """E = J1ᵀ(β) J2⁻¹ (3x4): body wrench of the drive torques, ``E τ``."""
    return kin.rolling_rows(beta, robot.xs, robot.ys).T / robot.wheel_radius


def D_matrix(robot, beta: Sequence[float], e: np.ndarray | None = None) -> np.ndarray:
    """D = M + E J_φ Eᵀ (3x3): frame, wheel masses and wheel spin inertia."""
    e = E_matrix(robot, beta) if e is None else e
    return mass_matrix(robot) + robot.wheel_inertia * (e @ e.T)


def h1(robot, beta: Sequence[float], sig: np.ndarray) -> float:
    """h1 = Σᵀ D Σ (18)."""
    return float(sig @ D_matrix(robot, beta) @ sig)


def phi1(robot, beta: Sequence[float], sig: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Φ1 = Σᵀ D N (19), shape (2,)."""
    return sig @ D_matrix(robot, beta) @ n


def ad_star(w: Sequence[float], p: Sequence[float]) -> np.ndarray:
    """Coadjoint action of SE(2): ``(ω p_y, −ω p_x, v_y p_x − v_x p_y)``."""
    return np.array((w[2] * p[1], -w[2] * p[0], w[1] * p[0] - w[0] * p[1]))


def inertial_force(robot, w: Sequence[float], w_rate: Sequence[float]) -> np.ndarray:
    """Body-frame inertial wrench of the rigid masses, ``M ẇ − ad*_w(M w)``."""
    m = mass_matrix(robot)
    return m @ np.asarray(w_rate, float) - ad_star(w, m @ np.asarray(w, float))


def null_direction(rows) -> tuple[float, float, float]:
    """Unit right singular vector of the smallest singular value of an (n, 3) matrix.

    The closed form that replaces an SVD of C1(β) in :func:`constrained_terms`: the
    eigenvector of the smallest eigenvalue of the Gram matrix ``G = rowsᵀ rows``. For a
    rank-2 C1 it is the unit null vector (the admissible twist direction), for
    inconsistent wheels (rank 3) the least-sliding direction, as the SVD's. The sign
    is arbitrary, as an SVD's; every use in this module is invariant under ``u → −u``.

    Parameters
    ----------
    rows : sequence of (float, float, float)
        The matrix rows, e.g. the sliding rows C1_i.

    Returns
    -------
    tuple of 3 floats
        A unit vector, never NaN for finite rows (where the smallest singular value
        is repeated, some unit vector of that singular subspace).
    """
    return _gram_eigen(_gram(rows))[0]


def _gram(rows):
    """The six entries ``(g00, g01, g02, g11, g12, g22)`` of ``rowsᵀ rows``."""
    g00 = g01 = g02 = g11 = g12 = g22 = 0.0
    for a, b, c in rows:
        g00 += a * a
        g01 += a * b
        g02 += a * c
        g11 += b * b
        g12 += b * c
        g22 += c * c
    return g00, g01, g02, g11, g12, g22


def _shifted_adjugate(g, lam):
    """Adjugate entries ``(A00, A01, A02, A11, A12, A22)`` of ``G − λI`` and ``det(G − λI)``."""
    g00, g01, g02, g11, g12, g22 = g
    d0, d1, d2 = g00 - lam, g11 - lam, g22 - lam
    a00, a01, a02 = d1 * d2 - g12 * g12, g02 * g12 - g01 * d2, g01 * g12 - g02 * d1
    a11, a12, a22 = d0 * d2 - g02 * g02, g01 * g02 - d0 * g12, d0 * d1 - g01 * g01
    return (a00, a01, a02, a11, a12, a22), d0 * a00 + g01 * a01 + g02 * a02


def _gram_eigen(g):
    """``(u, λ1, λ2, λ3)``: eigenvalues of the symmetric G (descending) and a unit
    eigenvector ``u`` of the smallest.

    The eigenvalues by the trigonometric solution of the characteristic cubic; λ3
    polished by one Newton step on ``det(G − λI)`` (the arccosine loses accuracy as
    λ2 → λ3). ``adj(G − λ3 I) = (λ1 − λ3)(λ2 − λ3) u uᵀ``: ``u`` is its column of
    largest diagonal entry, normalized. Accuracy ~ ε (λ1 / (λ2 − λ3))²; where
    λ2 ≈ λ3 the column is noise and ``u`` is a unit vector orthogonal to the
    dominant eigenvector instead.
    """
    g00, g01, g02, g11, g12, g22 = g
    q = (g00 + g11 + g22) / 3.0
    a, b, c = g00 - q, g11 - q, g22 - q
    p = math.sqrt((a * a + b * b + c * c + 2.0 * (g01 * g01 + g02 * g02 + g12 * g12)) / 6.0)
    if p <= _EIGEN_TOL * abs(q):
        return (0.0, 0.0, 1.0), q, q, q                         # G = q I: every direction
    det = a * (b * c - g12 * g12) - g01 * (g01 * c - g12 * g02) + g02 * (g01 * g12 - b * g02)
    cosine = det / (2.0 * p * p * p)
    cosine = cosine if cosine > -1.0 else -1.0                  # min(1, max(-1, ·)), NaN to −1 as they do
    phi = math.acos(cosine if cosine < 1.0 else 1.0) / 3.0
    l1 = q + 2.0 * p * math.cos(phi)
    l3 = q + 2.0 * p * math.cos(phi + _THIRD_TURN)
    adj, f = _shifted_adjugate(g, l3)
    slope = adj[0] + adj[3] + adj[5]                            # −d/dλ det(G − λI)
    if slope > 0.0:
        l3 += f / slope
        adj, _ = _shifted_adjugate(g, l3)
    l2 = 3.0 * q - l1 - l3
    a00, a01, a02, a11, a12, a22 = adj
    if a00 >= a11 and a00 >= a22:
        col, best = (a00, a01, a02), a00
    elif a11 >= a22:
        col, best = (a01, a11, a12), a11
    else:
        col, best = (a02, a12, a22), a22
    if best <= _EIGEN_TOL * l1 * l1:
        col = _orthogonal((g00 - l3, g01, g02), (g01, g11 - l3, g12), (g02, g12, g22 - l3))
    norm = math.sqrt(col[0] * col[0] + col[1] * col[1] + col[2] * col[2])
    return (col[0] / norm, col[1] / norm, col[2] / norm), l1, l2, l3


def _orthogonal(*rows):
    """A vector orthogonal to the longest of ``rows`` (``e_z`` if all vanish)."""
    row = max(rows, key=lambda r: r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    x, y, z = abs(row[0]), abs(row[1]), abs(row[2])
    if x + y + z == 0.0:
        return 0.0, 0.0, 1.0
    if x <= y and x <= z:                                       # row × e_x
        return 0.0, row[2], -row[1]
    if y <= z:                                                  # row × e_y
        return -row[2], 0.0, row[0]
    return row[1], -row[0], 0.0                                 # row × e_z


def _pinv_factors(g, u, l1, l2, l3):
    """``(a00, a01, a02, a11, a12, a22, inv, rank2)``: the rank-2 pseudo-inverse of G (its
    smallest eigenvalue dropped) applied to ``v`` is ``(A v) inv − u (u·v)/λ1`` when ``rank2``,
    ``(A v) inv`` otherwise (:func:`_pinv_apply`).

    Rank 2: ``A`` the adjugate of ``H = G + (λ1 − λ3) u uᵀ`` (eigenvalues λ1, λ2, λ1),
    ``inv = 1/det H``, so ``H⁻¹ v − u (u·v)/λ1`` is ``Σ_{k=1,2} v_k v_kᵀ v / λ_k``; rank ≤ 1
    (λ2 ≈ 0): ``A = G``, ``inv = 1/λ1²``. Depends on the wheel angles only
    (:func:`wheel_geometry` keeps it).
    """
    g00, g01, g02, g11, g12, g22 = g
    if l2 <= _EIGEN_TOL * l1:
        return g00, g01, g02, g11, g12, g22, 1.0 / (l1 * l1), False
    k = l1 - l3
    u0, u1, u2 = u
    h00, h01, h02 = g00 + k * u0 * u0, g01 + k * u0 * u1, g02 + k * u0 * u2
    h11, h12, h22 = g11 + k * u1 * u1, g12 + k * u1 * u2, g22 + k * u2 * u2
    a00, a01, a02 = h11 * h22 - h12 * h12, h02 * h12 - h01 * h22, h01 * h12 - h02 * h11
    a11, a12, a22 = h00 * h22 - h02 * h02, h01 * h02 - h00 * h12, h00 * h11 - h01 * h01
    return a00, a01, a02, a11, a12, a22, 1.0 / (h00 * a00 + h01 * a01 + h02 * a02), True


def _mass_times(robot, v):
    """``M v`` for a 3-vector (plain floats)."""
    m, sx, sy, izz = robot.inertia_terms
    return m * v[0] - sy * v[2], m * v[1] + sx * v[2], sx * v[1] - sy * v[0] + izz * v[2]


def wheel_geometry(robot, beta):
    """The part of :func:`constrained_terms` that depends on the wheel angles only (plain floats).

    Returns
    -------
    tuple
        ``(rows, gram, (u, l1, l2, l3), m_u, b, uᵀDu, stage)``: per wheel ``(cos β_i, sin β_i,
        l_i cos(β_i − γ_i), l_i sin(β_i − γ_i))``; :func:`_gram` of the sliding rows
        ``C1_i = (−sin β_i, cos β_i, l_i cos(β_i − γ_i))`` (inlined here, tested equal);
        :func:`_gram_eigen` of it (``u`` the unit null direction); ``M u``; ``b = Eᵀu`` and
        ``uᵀDu`` as :func:`constrained_terms` returns them; ``stage`` the flat tuple of floats
        its per-call part reads. A plant whose steering rates are held over a Runge–Kutta
        step meets the same angles at its two middle stages (at all four when the wheels do
        not turn) and reuses it.
    """
    cos, sin = math.cos, math.sin
    b0, b1, b2, b3 = kin.as_floats(beta)
    (x0, x1, x2, x3), (y0, y1, y2, y3) = robot.xs, robot.ys
    c0, s0, c1, s1, c2, s2, c3, s3 = cos(b0), sin(b0), cos(b1), sin(b1), cos(b2), sin(b2), cos(b3), sin(b3)
    k0, k1, k2, k3 = x0 * c0 + y0 * s0, x1 * c1 + y1 * s1, x2 * c2 + y2 * s2, x3 * c3 + y3 * s3
    h0, h1, h2, h3 = x0 * s0 - y0 * c0, x1 * s1 - y1 * c1, x2 * s2 - y2 * c2, x3 * s3 - y3 * c3
    gram = (s0 * s0 + s1 * s1 + s2 * s2 + s3 * s3, 0.0 - s0 * c0 - s1 * c1 - s2 * c2 - s3 * c3,
            0.0 - s0 * k0 - s1 * k1 - s2 * k2 - s3 * k3, c0 * c0 + c1 * c1 + c2 * c2 + c3 * c3,
            0.0 + c0 * k0 + c1 * k1 + c2 * k2 + c3 * k3, k0 * k0 + k1 * k1 + k2 * k2 + k3 * k3)
    eigen = u, l1, l2, l3 = _gram_eigen(gram)
    m_u = m0, m1, m2 = _mass_times(robot, u)
    u0, u1, u2 = u
    inv_r, iw = 1.0 / robot.wheel_radius, robot.wheel_inertia
    b = (c0 * u0 + s0 * u1 + h0 * u2) * inv_r, (c1 * u0 + s1 * u1 + h1 * u2) * inv_r, \
        (c2 * u0 + s2 * u1 + h2 * u2) * inv_r, (c3 * u0 + s3 * u1 + h3 * u2) * inv_r
    e0, e1, e2, e3 = iw * b[0], iw * b[1], iw * b[2], iw * b[3]
    duu = m0 * u0 + m1 * u1 + m2 * u2 + e0 * b[0] + e1 * b[1] + e2 * b[2] + e3 * b[3]
    m, sx, sy, _ = robot.inertia_terms
    stage = (c0, s0, -s0, k0, h0, c1, s1, -s1, k1, h1, c2, s2, -s2, k2, h2, c3, s3, -s3, k3, h3, u0, u1, u2,
             m0, m1, m2, e0, e1, e2, e3,
             inv_r, *_pinv_factors(gram, u, l1, l2, l3), l1, m, sx, sy)
    rows = [(c0, s0, k0, h0), (c1, s1, k1, h1), (c2, s2, k2, h2), (c3, s3, k3, h3)]
    return rows, gram, eigen, m_u, b, duu, stage


def _terms(geometry, rates, w, baumgarte):
    """:func:`constrained_terms` from the :func:`wheel_geometry` of the angles, the steering rates
    and the twist (sequences of floats)."""
    (c0, s0, n0, k0, h0, c1, s1, n1, k1, h1, c2, s2, n2, k2, h2, c3, s3, n3, k3, h3, u0, u1, u2, m0, m1, m2,
     e0, e1, e2, e3, inv_r, a00, a01, a02, a11, a12, a22, inv, rank2, l1, m, sx, sy) = geometry[6]
    vx, vy, om = w
    r0, r1, r2, r3 = rates
    # C1ᵀ (β̇ ⊙ J1 w − k C1 w); d_i = C1_i w the slides (n_i = −sin β_i)
    d0 = n0 * vx + c0 * vy + k0 * om
    f0 = r0 * (c0 * vx + s0 * vy + h0 * om) - baumgarte * d0
    d1 = n1 * vx + c1 * vy + k1 * om
    f1 = r1 * (c1 * vx + s1 * vy + h1 * om) - baumgarte * d1
    d2 = n2 * vx + c2 * vy + k2 * om
    f2 = r2 * (c2 * vx + s2 * vy + h2 * om) - baumgarte * d2
    d3 = n3 * vx + c3 * vy + k3 * om
    f3 = r3 * (c3 * vx + s3 * vy + h3 * om) - baumgarte * d3
    g0 = 0.0 - s0 * f0 - s1 * f1 - s2 * f2 - s3 * f3
    g1 = 0.0 + c0 * f0 + c1 * f1 + c2 * f2 + c3 * f3
    g2 = 0.0 + k0 * f0 + k1 * f1 + k2 * f2 + k3 * f3
    p0 = (a00 * g0 + a01 * g1 + a02 * g2) * inv                # ẇ⊥ (_pinv_factors)
    p1 = (a01 * g0 + a11 * g1 + a12 * g2) * inv
    p2 = (a02 * g0 + a12 * g1 + a22 * g2) * inv
    if rank2:
        along = (u0 * g0 + u1 * g1 + u2 * g2) / l1
        p0, p1, p2 = p0 - u0 * along, p1 - u1 * along, p2 - u2 * along
    # uᵀEJ_φ(Eᵀẇ⊥ + Ėᵀw): (Ėᵀ w)_i r = β̇_i C1_i w, as dJ1_i/dβ_i = C1_i
    coupled = (m0 * p0 + m1 * p1 + m2 * p2 + e0 * ((c0 * p0 + s0 * p1 + h0 * p2) + r0 * d0) * inv_r
               + e1 * ((c1 * p0 + s1 * p1 + h1 * p2) + r1 * d1) * inv_r
               + e2 * ((c2 * p0 + s2 * p1 + h2 * p2) + r2 * d2) * inv_r
               + e3 * ((c3 * p0 + s3 * p1 + h3 * p2) + r3 * d3) * inv_r)
    q0, q1 = m * vx - sy * om, m * vy + sx * om                 # M w (its first two entries)
    rigid = u0 * om * q1 - u1 * om * q0 + u2 * (vy * q0 - vx * q1)          # u · ad*_w(M w)
    return geometry[2][0], geometry[5], geometry[4], (p0, p1, p2), coupled - rigid


def constrained_terms(robot, beta, beta_rates, w, *, baumgarte: float = BAUMGARTE, geometry=None):
    """Terms of the reduced equation: ``(u, uᵀDu, b = Eᵀu, ẇ⊥, bias)``, plain floats.

    ``u`` is :func:`null_direction` of C1(β) (tuple of 3), ``b`` a tuple of 4, ``ẇ⊥``
    (tuple of 3) the rank-2 least-norm twist rate with ``C1 ẇ⊥ = β̇ ⊙ (J1 w) − k C1 w``,
    i.e. ``d/dt (C1 w) = −k C1 w``. ``geometry`` is :func:`wheel_geometry` of ``beta``
    when the caller has it.
    """
    return _terms(wheel_geometry(robot, beta) if geometry is None else geometry, kin.as_floats(beta_rates),
                  kin.as_floats(w), baumgarte)


def acceleration(robot, beta, beta_rates, w, torques, *, baumgarte: float = BAUMGARTE) -> np.ndarray:
    """Body twist rate ẇ (3,) of the torque-driven robot (Kane's equation along u)."""
    return np.array(acceleration_values(robot, beta, beta_rates, w, torques, baumgarte=baumgarte))


def acceleration_values(robot, beta, beta_rates, w, torques, *, baumgarte: float = BAUMGARTE,
                        geometry=None) -> tuple[float, float, float]:
    """:func:`acceleration` as a tuple of floats; ``geometry`` as in :func:`constrained_terms`."""
    return reduced_acceleration(wheel_geometry(robot, beta) if geometry is None else geometry,
                                kin.as_floats(beta_rates), kin.as_floats(w), kin.as_floats(torques), baumgarte)


def reduced_acceleration(geometry, beta_rates, w, torques, baumgarte: float = BAUMGARTE) -> tuple[float, float, float]:
    """:func:`acceleration_values` from the :func:`wheel_geometry` of the angles (the plant's right-hand side).

    Parameters
    ----------
    geometry : tuple
        :func:`wheel_geometry` of the robot at the wheel angles.
    beta_rates, w, torques : sequence of float
        Steering rates (4), body twist (3), drive torques (4), plain floats.
    baumgarte : float
        As in :func:`constrained_terms`.

    Returns
    -------
    tuple of 3 floats
        The body twist rate ẇ.
    """
    u, duu, (b0, b1, b2, b3), (p0, p1, p2), bias = _terms(geometry, beta_rates, w, baumgarte)
    t0, t1, t2, t3 = torques
    a = (b0 * t0 + b1 * t1 + b2 * t2 + b3 * t3 - bias) / duu
    return p0 + u[0] * a, p1 + u[1] * a, p2 + u[2] * a


def distribute(b, force: float) -> np.ndarray:
    """Sign-balanced torques: ``τ_i = sign(b_i) F / Σ|b_j|`` so that ``b·τ = F`` with the
    smallest largest |τ_i|; zeros when ``b`` vanishes."""
    b = kin.as_floats(b)
    total = sum(map(abs, b))
    if total < 1e-12:
        return np.zeros(len(b))
    f = force / total
    return np.array([f if v > 0.0 else -f if v < 0.0 else 0.0 for v in b])


def drive_torques(robot, beta, beta_rates, w, w_rate) -> np.ndarray:
    """Torques (4,) realizing ``u·ẇ`` of the requested twist rate (see module doc)."""
    u, duu, b, _, bias = constrained_terms(robot, beta, beta_rates, w)
    r0, r1, r2 = kin.as_floats(w_rate)
    return distribute(b, duu * (u[0] * r0 + u[1] * r1 + u[2] * r2) + bias)


def computed_torque(robot, beta, eta: float, zeta: Sequence[float], nu: float,
                    pair: tuple[int, int]) -> np.ndarray:
    """The seed's computed torque (22) for the pair (zero-based indices).

    ``L = h1 ν + Φ1 ζ η`` distributed with ``H_i = sign(a_i)/Σ|a_j|``, ``a = Σᵀ E``; then
    ``η̇ = ν`` when the other pair follows the ICR. (The rigid-body term
    ``Σᵀ ad*_Σ(·)`` of the general equation vanishes identically along Σ.)
    """
    i, j = pair
    angles = kin.as_floats(beta)
    sig, (n0, n1, n2) = kin.sigma_terms(angles[i], angles[j], (robot.xs[i], robot.ys[i]),
                                        (robot.xs[j], robot.ys[j]))
    z0, z1 = kin.as_floats(zeta)
    w0, w1, w2 = n0[0] * z0 + n0[1] * z1, n1[0] * z0 + n1[1] * z1, n2[0] * z0 + n2[1] * z1     # N ζ
    inv_r, iw = 1.0 / robot.wheel_radius, robot.wheel_inertia
    g0, g1, g2 = sig
    m0, m1, m2 = _mass_times(robot, sig)
    b0, b1, b2, b3 = angles
    (x0, x1, x2, x3), (y0, y1, y2, y3) = robot.xs, robot.ys
    cos, sin = math.cos, math.sin
    c0, s0, c1, s1, c2, s2, c3, s3 = cos(b0), sin(b0), cos(b1), sin(b1), cos(b2), sin(b2), cos(b3), sin(b3)
    j0, j1, j2, j3 = x0 * s0 - y0 * c0, x1 * s1 - y1 * c1, x2 * s2 - y2 * c2, x3 * s3 - y3 * c3   # J1_i = (c, s, j)
    a = ((c0 * g0 + s0 * g1 + j0 * g2) * inv_r, (c1 * g0 + s1 * g1 + j1 * g2) * inv_r,
         (c2 * g0 + s2 * g1 + j2 * g2) * inv_r, (c3 * g0 + s3 * g1 + j3 * g2) * inv_r)
    e0, e1, e2, e3 = iw * a[0], iw * a[1], iw * a[2], iw * a[3]
    h = m0 * g0 + m1 * g1 + m2 * g2 + e0 * a[0] + e1 * a[1] + e2 * a[2] + e3 * a[3]         # Σᵀ D Σ
    phi = (m0 * w0 + m1 * w1 + m2 * w2 + e0 * (c0 * w0 + s0 * w1 + j0 * w2) * inv_r             # Σᵀ D N ζ
           + e1 * (c1 * w0 + s1 * w1 + j1 * w2) * inv_r + e2 * (c2 * w0 + s2 * w1 + j2 * w2) * inv_r
           + e3 * (c3 * w0 + s3 * w1 + j3 * w2) * inv_r)
    return distribute(a, h * float(nu) + phi * float(eta))


def kinetic_energy(robot, beta, w, beta_rates=None) -> float:
    """Total kinetic energy T (J) with rolling wheels (φ̇ = Eᵀ w)."""
    w = np.asarray(w, float)
    energy = 0.5 * float(w @ D_matrix(robot, beta) @ w)
    if beta_rates is not None:
        rates = np.asarray(beta_rates, float)
        energy += float(w @ coupling(robot) @ rates) + 0.5 * float(rates @ steering_inertia(robot) @ rates)
    return energy
