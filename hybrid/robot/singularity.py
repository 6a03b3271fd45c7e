"""Singular configurations of the tracking model, reported (a flag and the reasons), never NaN."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hybrid.robot import kinematics as kin

__all__ = ["Singularity", "diagnose"]


@dataclass(frozen=True)
class Singularity:
    """Report on the singular configurations of the tracking model at one state.

    Parameters
    ----------
    singular : bool
        True when the tracking law cannot be applied (δ(χ) not invertible or Σ = 0).
    reason : str
        Human-readable reasons, ``""`` when regular.
    flags : tuple of str
        Machine-readable reasons: ``sigma_zero``, ``rest``, ``ill_conditioned``,
        ``icr_on_wheel_<k>`` (singular) and ``pure_translation`` (informational).
    sigma_norm : float
        ``|Σ(β_c)|``.
    condition : float
        Condition number of δ(χ); ``inf`` when singular.
    icr : tuple of float or None
        ICR in the vehicle frame, None at infinity.
    """

    singular: bool
    reason: str
    flags: tuple[str, ...]
    sigma_norm: float
    condition: float
    icr: tuple[float, float] | None


def diagnose(robot, beta: Sequence[float], eta: float, theta: float, pair: tuple[int, int], *,
             sigma_tol: float = 1e-6, eta_tol: float = 1e-6, max_condition: float = 1e8) -> Singularity:
    """Report the singularities of the tracking model of ``pair`` at one state.

    Parameters
    ----------
    robot : hybrid.robot.model.Robot
    beta : sequence of 4 floats
        Wheel plane angles (rad).
    eta : float
        Driving rate of the pair (1/s).
    theta : float
        Heading (rad), for δ(χ).
    pair : tuple of int
        Control pair, wheel numbers (``(1, 2)`` or ``(3, 4)``).
    sigma_tol, eta_tol : float
        ``|Σ|`` and ``|η|`` below these are singular.
    max_condition : float
        δ(χ) with a larger condition number is singular.

    Returns
    -------
    Singularity
    """
    i, j = pair[0] - 1, pair[1] - 1
    sig = robot.sigma(beta[i], beta[j], pair)
    norm = float(np.linalg.norm(sig))
    flags: list[str] = []
    texts: list[str] = []
    if norm < sigma_tol:
        flags.append("sigma_zero")
        others = [k + 1 for k in range(4) if k not in (i, j)]
        texts.append(f"Σ vanishes: the ICR lies on the line through wheels {i + 1} and {j + 1}, "
                     f"wheels {others[0]} and {others[1]} are undetermined")
    if abs(eta) < eta_tol:
        flags.append("rest")
        texts.append("η ≈ 0: at rest, δ(χ) loses rank")
    centre = kin.icr(sig) if norm >= sigma_tol else None
    if centre is None and norm >= sigma_tol:
        flags.append("pure_translation")
    for k in range(4):
        if centre is not None and math.hypot(centre[0] - robot.xs[k], centre[1] - robot.ys[k]) < sigma_tol:
            flags.append(f"icr_on_wheel_{k + 1}")
            texts.append(f"the ICR lies on wheel {k + 1}: its plane angle is undetermined")
    condition = math.inf
    if "sigma_zero" not in flags and "rest" not in flags:
        condition = float(np.linalg.cond(robot.delta(beta[i], beta[j], eta, theta, pair)))
        if not condition <= max_condition:             # also catches inf
            flags.append("ill_conditioned")
            texts.append(f"δ(χ) is ill-conditioned (condition number {condition:.3g})")
    return Singularity(bool(texts), "; ".join(texts), tuple(flags), norm, condition, centre)

