"""The four-wheel-steered, four-wheel-driven robot: geometry, kinematics and dynamics facade.

Wheel numbering (seed 002): 1 front-left, 2 rear-left, 3 front-right, 4 rear-right;
wheels 1 and 2 share the left side. The maths lives in :mod:`hybrid.robot.kinematics` and
:mod:`hybrid.robot.dynamics`, the singularity report in :mod:`hybrid.robot.singularity`; the spec
section is read by :mod:`hybrid.robot.settings`.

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
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np

from hybrid.robot import dynamics
from hybrid.robot import kinematics as kin
from hybrid.robot.settings import Limits
from hybrid.robot.singularity import Singularity, diagnose

__all__ = ["Robot", "Limits", "Singularity"]

_PAIRS: dict[tuple[int, ...], tuple[int, int]] = {(i, j): (i - 1, j - 1)
                                                   for i in range(1, 5) for j in range(1, 5) if i != j}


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

    Attributes
    ----------
    fit : hybrid.robot.kinematics.RigidFit
        The wheels' forward kinematics (least squares, derived from ``xs``, ``ys``).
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
    fit: kin.RigidFit = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "fit", kin.RigidFit(self.xs, self.ys))

    # -- construction -------------------------------------------------------------
    @classmethod
    def from_spec(cls, section: Any, where: Callable[[str], str] | None = None) -> Robot:
        """Build the robot from a plain ``robot`` section (a loaded spec's robot is
        ``hybrid.settings.settings_of(spec).robot``).

        Parameters
        ----------
        section : mapping
            The ``robot`` section.
        where : callable, optional
            Locates a YAML path (``Spec.where``); default: the bare path.

        Raises
        ------
        automata.errors.SpecError
            Located at the offending key: unknown key or kind, non-finite or
            non-positive number, coinciding wheels, wrong wheel count.
        """
        from hybrid.robot.settings import parse_robot

        return cls(**parse_robot(section, where))

    def with_mass_scale(self, factor: float) -> Robot:
        """A copy with every mass and inertia multiplied by ``factor`` (model mismatch)."""
        return replace(self, frame_mass=self.frame_mass * factor, wheel_mass=self.wheel_mass * factor,
                       frame_inertia=self.frame_inertia * factor,
                       wheel_inertia=self.wheel_inertia * factor)

    # -- geometry -----------------------------------------------------------------
    @property
    def l(self) -> tuple[float, ...]:  # noqa: E743 - the papers' symbol l_i, public API
        """Distances l_i of the wheels from the centre of mass (m)."""
        return tuple(math.hypot(x, y) for x, y in zip(self.xs, self.ys))

    @property
    def gamma(self) -> tuple[float, ...]:
        """Directions γ_i of the wheels from the centre of mass (rad)."""
        return tuple(math.atan2(y, x) for x, y in zip(self.xs, self.ys))

    @cached_property
    def inertia_terms(self) -> tuple[float, float, float, float]:
        """``(m, s_x, s_y, M33)`` (cached): the mass matrix is
        ``M = [[m, 0, −s_y], [0, m, s_x], [−s_y, s_x, M33]]`` with ``m = m_f + 4 m_w``,
        ``s_x = m_w Σ x_i``, ``s_y = m_w Σ y_i``, ``M33 = I_f + m_w Σ l_i²``."""
        mw = self.wheel_mass
        return (self.frame_mass + 4.0 * mw, mw * sum(self.xs), mw * sum(self.ys),
                self.frame_inertia + mw * sum(x * x + y * y for x, y in zip(self.xs, self.ys)))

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
        """Σ(β_c): the admissible twist direction of the control pair, ``w = Σ η``.

        Parameters
        ----------
        b1, b2 : float or array_like
            Plane angles of the pair's first and second wheel (rad).
        pair : sequence of two ints
            Wheel numbers of the control pair: ``(1, 2)`` (mode q1) or ``(3, 4)`` (q2).

        Returns
        -------
        numpy.ndarray
            Shape (3,) (vehicle frame, (m, m, 1) per unit η), or (3, ...) for arrays.
            Zero when the ICR lies on the line through the pair (``b1 = b2 = ±π/2``).

        Raises
        ------
        ValueError
            ``pair`` is not two different wheel numbers in 1..4.
        """
        return kin.sigma(b1, b2, *self._positions(pair))

    def sigma_derivative(self, b1, b2, pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """N(β_c) = ∂Σ/∂β_c (the seed's (20), (21)).

        Parameters
        ----------
        b1, b2 : float or array_like
            Plane angles of the pair (rad).
        pair : sequence of two ints
            Control pair, as for :meth:`sigma`.

        Returns
        -------
        numpy.ndarray
            Shape (3, 2), columns ∂Σ/∂b1 and ∂Σ/∂b2 (or (3, 2, ...) for arrays).
        """
        return kin.sigma_derivative(b1, b2, *self._positions(pair))

    def icr(self, b1: float, b2: float, pair: Sequence[int] = (1, 2)) -> tuple[float, float] | None:
        """The instantaneous centre of rotation ``(−Σ2/Σ3, Σ1/Σ3)`` in the vehicle frame (m).

        Returns None at infinity (pure translation) or where Σ vanishes.
        """
        return kin.icr(self.sigma(b1, b2, pair))

    def complete_angles(self, b1: float, b2: float, pair: Sequence[int] = (1, 2),
                        current: Sequence[float] | np.ndarray | None = None) -> np.ndarray:
        """All four plane angles: the pair's, and the others' with their axles through the ICR.

        Parameters
        ----------
        b1, b2 : float
            Plane angles of the pair (rad).
        pair : sequence of two ints
            Control pair.
        current : sequence of 4 floats, optional
            Present angles of all wheels: the other wheels keep the representative
            nearest them (180° rule); where Σ vanishes they are undetermined and keep
            ``current`` (default 0) — :meth:`singularity` reports it.

        Returns
        -------
        numpy.ndarray
            Shape (4,), in wheel order.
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
        """The two other wheels' plane angles from the ICR (seed 003's compatibility condition).

        Parameters
        ----------
        b1, b2, pair
            As for :meth:`complete_angles`.
        current : sequence of 2 floats, optional
            Present angles of the other two wheels, in wheel order (180° rule).

        Returns
        -------
        numpy.ndarray
            Shape (2,), in wheel order (wheels 3, 4 for pair (1, 2)).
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
        """Plane angles and signed rolling speeds of the four wheels for a body twist.

        Parameters
        ----------
        vx, vy, omega : float
            Body twist in the vehicle frame (m/s, m/s, rad/s).
        current_angles : sequence of 4 floats, optional
            Present plane angles. 180° rule: each returned angle is the representative
            nearest its current angle (default: in (−π/2, π/2]); the rolling speed is
            negative when the wheel rolls backwards. A wheel whose centre is at rest
            keeps its current angle, speed 0.

        Returns
        -------
        angles : numpy.ndarray
            Shape (4,), rad, wheel order 1 front-left, 2 rear-left, 3 front-right, 4 rear-right.
        speeds : numpy.ndarray
            Shape (4,), m/s.
        """
        return kin.wheel_states((vx, vy, omega), self.xs, self.ys, current_angles)

    def twist_from_wheels(self, angles: Sequence[float], speeds: Sequence[float]) -> tuple[np.ndarray, float]:
        """Body twist from four wheel states by least squares (the inverse of :meth:`wheel_states`).

        Parameters
        ----------
        angles, speeds : sequence of 4 floats
            Plane angles (rad) and signed rolling speeds (m/s).

        Returns
        -------
        twist : numpy.ndarray
            Shape (3,), ``(vx, vy, omega)`` in the vehicle frame.
        residual : float
            Norm (m/s) of the wheel velocity vectors that no rigid-body motion explains:
            a slip measure, 0 for consistent wheels.
        """
        b = np.asarray(angles, float)
        sp = np.asarray(speeds, float)
        ux, uy = (sp * np.cos(b)).tolist(), (sp * np.sin(b)).tolist()
        twist = self.fit.twist(ux, uy)
        return np.array(twist), float(self.fit.residual(ux, uy, twist))

    def J1(self, beta: Sequence[float]) -> np.ndarray:
        """Rolling rows J1(β), shape (4, 3): rolling speeds are ``J1 w``."""
        return kin.rolling_rows(beta, self.xs, self.ys)

    def C1(self, beta: Sequence[float]) -> np.ndarray:
        """Sliding rows C1(β), shape (4, 3): lateral slip velocities are ``C1 w``."""
        return kin.sliding_rows(beta, self.xs, self.ys)

    def sliding_velocities(self, beta: Sequence[float], twist: Sequence[float]) -> np.ndarray:
        """Lateral velocity of each wheel centre across its plane, ``C1(β) w`` (m/s), shape (4,)."""
        return self.C1(beta) @ np.asarray(twist, float)

    def no_slip_residual(self, beta: Sequence[float], twist: Sequence[float]) -> float:
        """Largest lateral (sliding) wheel velocity (m/s): 0 when no wheel slides."""
        return float(np.max(np.abs(self.sliding_velocities(beta, twist))))

    def eta(self, beta: Sequence[float], twist: Sequence[float], pair: Sequence[int] = (1, 2)) -> float:
        """Driving rate of a pair, ``w·Σ/|Σ|²`` (1/s); 0 where ``|Σ|² < 1e-12``."""
        i, j = self._pair(pair)
        sig = self.sigma(beta[i], beta[j], pair)
        sq = float(sig @ sig)
        return 0.0 if sq < 1e-12 else float(np.dot(twist, sig)) / sq

    def wheel_angle_rates(self, beta: Sequence[float], twist: Sequence[float],
                          twist_rate: Sequence[float]) -> np.ndarray:
        """Steering rates that keep every wheel tangent to the moving ICR.

        The time derivative of the angles of :meth:`wheel_states` along
        ``twist(t)``: with ``u`` a wheel centre's velocity, ``β̇ = (u × u̇)/|u|²``.

        Parameters
        ----------
        beta : sequence of 4 floats
            Present plane angles (the rates do not depend on the 180° representative,
            so they are not needed by the formula; accepted so callers pass their state).
        twist, twist_rate : sequence of 3 floats
            Body twist and its time derivative (vehicle frame).

        Returns
        -------
        numpy.ndarray
            Shape (4,), rad/s; 0 for a wheel whose centre is at rest.
        """
        del beta
        return kin.wheel_angle_rates(twist, twist_rate, self.xs, self.ys)

    def delta(self, b1: float, b2: float, eta: float, theta: float,
              pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """δ(χ) = Rᵀ(θ) [Σ, N1 η, N2 η], shape (3, 3).

        The posture acceleration is ``ξ̈ = δ(χ) [ν; ζ1; ζ2] + drift`` (field frame),
        with ``ν = η̇`` and ``ζ`` the pair's steering rates; ``det δ = η² det[Σ, N]``.
        """
        sig, n = kin.sigma_terms(float(b1), float(b2), *self._positions(pair))
        return kin.delta(sig, n, eta, theta)

    def drift(self, b1: float, b2: float, eta: float, theta: float,
              pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """Drift of the posture acceleration in the field frame, ``Rᵀ(θ) α_v``, shape (3,).

        ``α_v = Σ3 η² (−Σ2, Σ1, 0)`` (vehicle frame): rotating the twist with the body.
        """
        a = kin.alpha_v(self.sigma(b1, b2, pair), eta)
        c, s = math.cos(theta), math.sin(theta)
        return np.array((c * a[0] - s * a[1], s * a[0] + c * a[1], a[2]))

    def singularity(self, beta: Sequence[float], eta: float, theta: float = 0.0,
                    pair: Sequence[int] = (1, 2), *, sigma_tol: float = 1e-6,
                    eta_tol: float = 1e-6, max_condition: float = 1e8) -> Singularity:
        """Report whether the tracking model of ``pair`` is singular at a state (never NaN).

        See :func:`hybrid.robot.singularity.diagnose` for the parameters.
        """
        i, j = self._pair(pair)
        return diagnose(self, beta, eta, theta, (i + 1, j + 1),
                        sigma_tol=sigma_tol, eta_tol=eta_tol, max_condition=max_condition)

    # -- dynamics -----------------------------------------------------------------
    def drive_torques(self, beta: Sequence[float], beta_rates: Sequence[float], twist: Sequence[float],
                      twist_rate: Sequence[float], *, model: Robot | None = None) -> np.ndarray:
        """Wheel torques realizing the admissible part of a requested twist rate.

        Parameters
        ----------
        beta, beta_rates : sequence of 4 floats
            Plane angles (rad) and steering rates (rad/s).
        twist, twist_rate : sequence of 3 floats
            Body twist and the requested twist rate (vehicle frame).
        model : Robot, optional
            The robot model the controller believes in (default: this robot).

        Returns
        -------
        numpy.ndarray
            Shape (4,), N m, sign-balanced (equal magnitudes), realizing ``u·twist_rate``
            along the unit null vector ``u`` of C1(β) — valid in cross driving too.
        """
        return dynamics.drive_torques(model or self, beta, beta_rates, twist, twist_rate)

    def computed_torque(self, beta: Sequence[float], eta: float, zeta: Sequence[float], nu: float,
                        pair: Sequence[int] = (1, 2)) -> np.ndarray:
        """The seed's computed torque (22): wheel torques that give ``η̇ = ν``.

        Parameters
        ----------
        beta : sequence of 4 floats
            Plane angles; the other pair must follow the ICR.
        eta : float
            Driving rate of the pair (1/s).
        zeta : sequence of 2 floats
            Steering rates of the pair (rad/s).
        nu : float
            Desired η̇ (1/s²).
        pair : sequence of two ints
            Control pair.

        Returns
        -------
        numpy.ndarray
            Shape (4,), N m (zeros where ``Σᵀ E`` vanishes).
        """
        return dynamics.computed_torque(self, beta, eta, zeta, nu, self._pair(pair))
