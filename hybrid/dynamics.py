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
cross driving where Σ of both pairs can vanish). Kane's equation along ``u`` with
``ẇ = ẇ⊥ + u a`` (``ẇ⊥`` keeps the sliding constraints, Baumgarte-stabilized) gives::

    (uᵀ D u) a = uᵀ E τ − bias,   D = M + E J_φ Eᵀ,
    bias = uᵀ D ẇ⊥ + uᵀ E J_φ Ėᵀ w − uᵀ ad*_w(M w)

``ad*_w p = (ω p_y, −ω p_x, v_y p_x − v_x p_y)`` is the rigid-body (SE(2)) term; since
``wᵀ ad*_w p = 0`` it vanishes along admissible motions and acts only on a twist that
has left the null space (slip). For ``u = Σ/|Σ|`` this is the seed's
``h1 η̇ + Φ1 ζ η = Σᵀ E τ`` (``Ėᵀ w = 0`` when the wheels follow the ICR).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np

from hybrid import kinematics as kin

__all__ = ["mass_matrix", "steering_inertia", "spin_inertia", "coupling", "E_matrix", "D_matrix",
           "h1", "phi1", "ad_star", "inertial_force", "constrained_terms", "acceleration",
           "drive_torques", "computed_torque", "kinetic_energy", "distribute", "BAUMGARTE"]

#: Rate (1/s) at which a violation of the sliding constraints is driven back to zero.
BAUMGARTE = 20.0


@functools.lru_cache(maxsize=32)
def mass_matrix(robot) -> np.ndarray:
    """M (3x3, read-only, cached per robot) of the seed's (14) with the corrected
    ``M33 = I_f + m_w Σ l_i²``."""
    m = robot.frame_mass + 4.0 * robot.wheel_mass
    sx = robot.wheel_mass * sum(robot.xs)                  # m_w Σ l_i cos γ_i
    sy = robot.wheel_mass * sum(robot.ys)                  # m_w Σ l_i sin γ_i
    inertia = robot.frame_inertia + robot.wheel_mass * sum(x * x + y * y for x, y in zip(robot.xs, robot.ys))
    out = np.array([[m, 0.0, -sy], [0.0, m, sx], [-sy, sx, inertia]])
    out.setflags(write=False)
    return out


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


def constrained_terms(robot, beta, beta_rates, w, *, baumgarte: float = BAUMGARTE):
    """Terms of the reduced equation: ``(u, uᵀDu, b = Eᵀu, ẇ⊥, bias)``.

    ``ẇ⊥`` is the least-norm twist rate with ``C1 ẇ⊥ = β̇ ⊙ (J1 w) − k C1 w``, i.e.
    ``d/dt (C1 w) = −k C1 w``.
    """
    w = np.asarray(w, float)
    rates = np.asarray(beta_rates, float)
    c1 = kin.sliding_rows(beta, robot.xs, robot.ys)
    j1 = kin.rolling_rows(beta, robot.xs, robot.ys)
    _, sv, vt = np.linalg.svd(c1)
    u = vt[2]
    slide = c1 @ w
    rhs = rates * (j1 @ w) - baumgarte * slide
    w_perp = np.zeros(3)
    for k in range(2):                                         # rank-2 pseudo-inverse of C1
        if sv[k] > 1e-12:
            w_perp += vt[k] * (float((c1 @ vt[k]) @ rhs) / (sv[k] * sv[k]))
    e = j1.T / robot.wheel_radius
    d = D_matrix(robot, beta, e)
    m = mass_matrix(robot)
    b = e.T @ u
    spin_rate_drift = rates * slide / robot.wheel_radius       # Ėᵀ w (dJ1_i/dβ_i = C1_i)
    bias = (u @ d @ w_perp + robot.wheel_inertia * (b @ spin_rate_drift) - u @ ad_star(w, m @ w))
    return u, float(u @ d @ u), b, w_perp, float(bias)


def acceleration(robot, beta, beta_rates, w, torques, *, baumgarte: float = BAUMGARTE) -> np.ndarray:
    """Body twist rate ẇ (3,) of the torque-driven robot (Kane's equation along u)."""
    u, duu, b, w_perp, bias = constrained_terms(robot, beta, beta_rates, w, baumgarte=baumgarte)
    a = (float(b @ np.asarray(torques, float)) - bias) / duu
    return w_perp + u * a


def distribute(b: np.ndarray, force: float) -> np.ndarray:
    """Sign-balanced torques: ``τ_i = sign(b_i) F / Σ|b_j|`` so that ``b·τ = F`` with the
    smallest largest |τ_i|; zeros when ``b`` vanishes."""
    total = float(np.sum(np.abs(b)))
    if total < 1e-12:
        return np.zeros(len(b))
    return np.sign(b) * (force / total)


def drive_torques(robot, beta, beta_rates, w, w_rate) -> np.ndarray:
    """Torques (4,) realizing ``u·ẇ`` of the requested twist rate (see module doc)."""
    u, duu, b, _, bias = constrained_terms(robot, beta, beta_rates, w)
    return distribute(b, duu * float(u @ np.asarray(w_rate, float)) + bias)


def computed_torque(robot, beta, eta: float, zeta: Sequence[float], nu: float,
                    pair: tuple[int, int]) -> np.ndarray:
    """The seed's computed torque (22) for the pair (zero-based indices).

    ``L = h1 ν + Φ1 ζ η`` distributed with ``H_i = sign(a_i)/Σ|a_j|``, ``a = Σᵀ E``; then
    ``η̇ = ν`` when the other pair follows the ICR. (The rigid-body term
    ``Σᵀ ad*_Σ(·)`` of the general equation vanishes identically along Σ.)
    """
    i, j = pair
    p1, p2 = (robot.xs[i], robot.ys[i]), (robot.xs[j], robot.ys[j])
    sig = kin.sigma(beta[i], beta[j], p1, p2)
    n = kin.sigma_derivative(beta[i], beta[j], p1, p2)
    e = E_matrix(robot, beta)
    d = D_matrix(robot, beta, e)
    force = float(sig @ d @ sig) * nu + float(sig @ d @ n @ np.asarray(zeta, float)) * eta
    return distribute(sig @ e, force)


def kinetic_energy(robot, beta, w, beta_rates=None) -> float:
    """Total kinetic energy T (J) with rolling wheels (φ̇ = Eᵀ w)."""
    w = np.asarray(w, float)
    energy = 0.5 * float(w @ D_matrix(robot, beta) @ w)
    if beta_rates is not None:
        rates = np.asarray(beta_rates, float)
        energy += float(w @ coupling(robot) @ rates) + 0.5 * float(rates @ steering_inertia(robot) @ rates)
    return energy
