"""The four-wheel-steered, four-wheel-driven robot: geometry, kinematics and dynamics facade.

Wheel numbering (seed 002): 1 front-left, 2 rear-left, 3 front-right, 4 rear-right;
wheels 1 and 2 share the left side. The maths lives in :mod:`hybrid.kinematics` and
:mod:`hybrid.dynamics`; the spec section is read by :mod:`hybrid.robot_spec`.

Examples
--------
>>> robot = Robot.from_spec({"wheels": [{"x": 0.5, "y": 0.4}, {"x": -0.5, "y": 0.4},
...                                     {"x": 0.5, "y": -0.4}, {"x": -0.5, "y": -0.4}]})
>>> angles, speeds = robot.wheel_states(1.0, 0.0, 0.0)
>>> float(speeds[0])
1.0
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from hybrid import dynamics, kinematics as kin

__all__ = ["Robot", "Limits", "Singularity"]

_PAIRS = {(i, j): (i - 1, j - 1) for i in range(1, 5) for j in range(1, 5) if i != j}


@dataclass(frozen=True)
class Limits:
    """Actuator limits; ``inf`` means no limit.

    Parameters
    ----------
    steering_rate : float
        Largest steering rate per wheel (rad/s).
    wheel_speed : float
        Largest rolling speed per wheel (m/s).
    drive_torque : float
        Largest drive torque per wheel (N m).
    wheel_angle_step : float
        Largest step of a commanded wheel angle at a mode switch (rad).
    """

    steering_rate: float = math.inf
    wheel_speed: float = math.inf
    drive_torque: float = math.inf
    wheel_angle_step: float = math.inf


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


@dataclass(frozen=True)
class Robot:
    """A robot with four independently steered and driven wheels (frozen).

    Parameters
    ----------
    xs, ys : tuple of float
        Wheel positions in the vehicle frame (m), centre of mass at the origin.
    names : tuple of str
        Wheel names.
    wheel_radius, frame_mass, wheel_mass, frame_inertia, wheel_inertia : float
        r (m), m_f, m_w (kg), I_f about the centre of mass, I_w about the axle (kg m²).
    limits : Limits
        Actuator limits.
    kind : str
        Robot kind (``four_wheel_steer``).
    """

    xs: tuple[float, ...]
    ys: tuple[float, ...]
    names: tuple[str, ...] = ("front_left", "rear_left", "front_right", "rear_right")
    wheel_radius: float = 0.2
    frame_mass: float = 120.0
    wheel_mass: float = 8.0
    frame_inertia: float = 25.0
    wheel_inertia: float = 0.16
    limits: Limits = field(default_factory=Limits)
    kind: str = "four_wheel_steer"
    _pinv: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        rows = []
        for x, y in zip(self.xs, self.ys):
            rows += [(1.0, 0.0, -y), (0.0, 1.0, x)]
        object.__setattr__(self, "_pinv", np.linalg.pinv(np.array(rows)))

    # -- construction -------------------------------------------------------------
    @classmethod
    def from_spec(cls, spec: Any) -> Robot:
        """Build the robot from a loaded ``Spec`` or a plain ``robot`` section dict.

        Raises
        ------
        automata.errors.SpecError
            Located at the offending key: unknown key or kind, non-finite or
            non-positive number, coinciding wheels, wrong wheel count.
        """
        from hybrid.robot_spec import parse_robot

        return cls(**parse_robot(spec))

    def with_mass_scale(self, factor: float) -> Robot:
        """A copy with every mass and inertia multiplied by ``factor`` (model mismatch)."""
        return replace(self, frame_mass=self.frame_mass * factor, wheel_mass=self.wheel_mass * factor,
                       frame_inertia=self.frame_inertia * factor,
                       wheel_inertia=self.wheel_inertia * factor)

    # -- geometry -----------------------------------------------------------------
    @property
    def l(self) -> tuple[float, ...]:
        """Distances l_i of the wheels from the centre of mass (m)."""
        return tuple(math.hypot(x, y) for x, y in zip(self.xs, self.ys))

    @property
    def gamma(self) -> tuple[float, ...]:
        """Directions γ_i of the wheels from the centre of mass (rad)."""
        return tuple(math.atan2(y, x) for x, y in zip(self.xs, self.ys))

    def _pair(self, pair: Sequence[int]) -> tuple[int, int]:
        index = _PAIRS.get(pair if isinstance(pair, tuple) else tuple(pair))
        if index is None:
            raise ValueError(f"pair must be two different wheel numbers in 1..4, got {tuple(pair)!r}")
        return index

    def _positions(self, pair):
        i, j = self._pair(pair)
        return (self.xs[i], self.ys[i]), (self.xs[j], self.ys[j])

    # -- kinematics ---------------------------------------------------------------
    def sigma(self, b1, b2, pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """Σ(β_c) for the control pair (default wheels 1, 2): ``w = Σ η``; shape (3,)."""
        return kin.sigma(b1, b2, *self._positions(pair))

    def sigma_derivative(self, b1, b2, pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """N(β_c) = ∂Σ/∂β_c, shape (3, 2) (columns: ∂/∂b1, ∂/∂b2)."""
        return kin.sigma_derivative(b1, b2, *self._positions(pair))

    def icr(self, b1: float, b2: float, pair: Sequence[int] = (1, 2)) -> tuple[float, float] | None:
        """ICR in the vehicle frame for the pair's angles; None at infinity or undetermined."""
        return kin.icr(self.sigma(b1, b2, pair))

    def complete_angles(self, b1: float, b2: float, pair: Sequence[int] = (1, 2),
                        current: Sequence[float] | None = None) -> np.ndarray:
        """All four plane angles: the pair's, and the others' from the ICR (180° rule).

        Where Σ vanishes the other wheels are undetermined and keep ``current``
        (default 0); :meth:`singularity` reports it.
        """
        i, j = self._pair(pair)
        sig = self.sigma(b1, b2, pair)
        cur = np.zeros(4) if current is None else np.array(current, float)
        cur[i], cur[j] = b1, b2
        angles, _ = kin.wheel_states(sig, self.xs, self.ys, cur)
        angles[i], angles[j] = b1, b2
        return angles

    def other_pair(self, b1: float, b2: float, pair: Sequence[int] = (1, 2),
                   current: Sequence[float] | None = None) -> np.ndarray:
        """The two other wheels' plane angles from the ICR (each axle through it), shape (2,).

        ``current`` holds the present angles of those two wheels (in wheel order).
        """
        i, j = self._pair(pair)
        others = [k for k in range(4) if k not in (i, j)]
        full = None
        if current is not None:
            full = np.zeros(4)
            full[others] = current
        return self.complete_angles(b1, b2, pair, full)[others]

    def wheel_states(self, vx: float, vy: float, omega: float,
                     current_angles: Sequence[float] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Plane angles (rad) and signed rolling speeds (m/s) of the four wheels for a twist.

        180° rule: each angle is the representative nearest ``current_angles``
        (default: in (−π/2, π/2]); the rolling speed is negative for backward rolling.
        """
        return kin.wheel_states((vx, vy, omega), self.xs, self.ys, current_angles)

    def twist_from_wheels(self, angles: Sequence[float], speeds: Sequence[float]) -> tuple[np.ndarray, float]:
        """Least-squares body twist from four wheel states, and the residual (m/s).

        The residual is the norm of the wheel velocity vectors not explained by a
        rigid-body motion: a slip measure, 0 for consistent wheels.
        """
        b = np.asarray(angles, float)
        sp = np.asarray(speeds, float)
        v = np.column_stack((sp * np.cos(b), sp * np.sin(b))).ravel()
        twist = self._pinv @ v
        rows = np.array(kin.wheel_velocities(twist, self.xs, self.ys)).T.ravel()
        return twist, float(np.linalg.norm(v - rows))

    def J1(self, beta: Sequence[float]) -> np.ndarray:
        """Rolling rows J1(β), shape (4, 3): rolling speeds are ``J1 w``."""
        return kin.rolling_rows(beta, self.xs, self.ys)

    def C1(self, beta: Sequence[float]) -> np.ndarray:
        """Sliding rows C1(β), shape (4, 3): lateral slip velocities are ``C1 w``."""
        return kin.sliding_rows(beta, self.xs, self.ys)

    def sliding_velocities(self, beta: Sequence[float], twist: Sequence[float]) -> np.ndarray:
        """Lateral velocity of each wheel centre across its plane, ``C1(β) w`` (m/s)."""
        return self.C1(beta) @ np.asarray(twist, float)

    def no_slip_residual(self, beta: Sequence[float], twist: Sequence[float]) -> float:
        """Largest lateral (sliding) wheel velocity (m/s): 0 when no wheel slides."""
        return float(np.max(np.abs(self.sliding_velocities(beta, twist))))

    def eta(self, beta: Sequence[float], twist: Sequence[float], pair: Sequence[int] = (1, 2)) -> float:
        """Driving rate of a pair, ``w·Σ/|Σ|²``; 0 where ``|Σ|`` ≈ 0."""
        i, j = self._pair(pair)
        sig = self.sigma(beta[i], beta[j], pair)
        sq = float(sig @ sig)
        return 0.0 if sq < 1e-12 else float(np.dot(twist, sig)) / sq

    def wheel_angle_rates(self, beta: Sequence[float], twist: Sequence[float],
                          twist_rate: Sequence[float]) -> np.ndarray:
        """β̇ (4,) keeping every wheel tangent to the moving ICR (``beta`` is not needed
        by the formula, which is independent of the 180° representative; it is
        accepted so callers pass the state they have)."""
        del beta
        return kin.wheel_angle_rates(twist, twist_rate, self.xs, self.ys)

    def delta(self, b1: float, b2: float, eta: float, theta: float,
              pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """δ(χ) = Rᵀ(θ) [Σ, N1 η, N2 η], shape (3, 3): ``ξ̈ = δ [ν; ζ] + drift``."""
        sig, n = kin.sigma_terms(float(b1), float(b2), *self._positions(pair))
        return kin.delta(sig, n, eta, theta)

    def drift(self, b1: float, b2: float, eta: float, theta: float,
              pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """Drift term in the field frame, ``Rᵀ(θ) α_v`` with ``α_v = Σ3 η² (−Σ2, Σ1, 0)``."""
        a = kin.alpha_v(self.sigma(b1, b2, pair), eta)
        c, s = math.cos(theta), math.sin(theta)
        return np.array((c * a[0] - s * a[1], s * a[0] + c * a[1], a[2]))

    def singularity(self, beta: Sequence[float], eta: float, theta: float = 0.0,
                    pair: Sequence[int] = (1, 2), *, sigma_tol: float = 1e-6,
                    eta_tol: float = 1e-6, max_condition: float = 1e8) -> Singularity:
        """Report whether the tracking model of ``pair`` is singular at a state (never NaN)."""
        i, j = self._pair(pair)
        sig = self.sigma(beta[i], beta[j], pair)
        norm = float(np.linalg.norm(sig))
        flags, texts = [], []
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
            if centre is not None and math.hypot(centre[0] - self.xs[k], centre[1] - self.ys[k]) < sigma_tol:
                flags.append(f"icr_on_wheel_{k + 1}")
                texts.append(f"the ICR lies on wheel {k + 1}: its plane angle is undetermined")
        condition = math.inf
        if "sigma_zero" not in flags and "rest" not in flags:
            condition = float(np.linalg.cond(self.delta(beta[i], beta[j], eta, theta, pair)))
            if not math.isfinite(condition) or condition > max_condition:
                flags.append("ill_conditioned")
                texts.append(f"δ(χ) is ill-conditioned (condition number {condition:.3g})")
                condition = condition if math.isfinite(condition) else math.inf
        return Singularity(bool(texts), "; ".join(texts), tuple(flags), norm, condition, centre)

    # -- dynamics -----------------------------------------------------------------
    def drive_torques(self, beta: Sequence[float], beta_rates: Sequence[float], twist: Sequence[float],
                      twist_rate: Sequence[float], *, model: Robot | None = None) -> np.ndarray:
        """Wheel torques (4,) realizing the component of ``twist_rate`` along the admissible
        direction (the unit null vector of C1(β)), sign-balanced over the wheels.

        ``model`` is the robot model the controller believes in (default: this robot).
        """
        return dynamics.drive_torques(model or self, beta, beta_rates, twist, twist_rate)

    def computed_torque(self, beta: Sequence[float], eta: float, zeta: Sequence[float], nu: float,
                        pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """The seed's computed torque (22): torques (4,) that give ``η̇ = ν`` for ``pair``."""
        return dynamics.computed_torque(self, beta, eta, zeta, nu, self._pair(pair))
