"""Shared pieces of the mode controllers: error coordinates and the control output.

Every mode's controller works on the error model of its linear design
(:class:`automata.linear.Design`): ``x = [e; e_dot]`` with ``e = xi_ref - xi``
on the design's axes (field frame; the heading error wrapped to (−π, π]).
The linear law ``u = -K x`` in error form asks for the posture acceleration

    xi_ddot_desired = xi_ddot_ref + K x          (since e_ddot = xi_ddot_ref - xi_ddot),

so that on the nominal plant ``x_dot = (A - B K) x``. Each controller turns
that desired acceleration into a :class:`ControlOutput`: the body-frame twist
rate and the four steering rates that realize it without wheel slip.
"""

from __future__ import annotations

import math
from operator import mul
import numpy as np

from automata.errors import SpecError

from hybrid.kinematics import as_floats
from hybrid.measurement import wrap_pi
from hybrid.records import FloatVector, FrozenRecord
from hybrid.robot_spec import is_finite_number

__all__ = ["ControlOutput", "AXIS_INDEX", "error_state", "error_values", "axis_positions", "field_velocity",
           "gain_rows", "gain_times",
           "body_to_field", "field_to_body", "common_wheel_angle", "positive_setting"]

#: Position of a design axis in the posture ``xi = (X, Y, theta)``.
AXIS_INDEX = {"x": 0, "y": 1, "theta": 2}
_THETA = AXIS_INDEX["theta"]
_XY, _XYT = (0, 1), (0, 1, 2)


class ControlOutput(FrozenRecord):
    """What a mode's controller asks of the robot for one tick (frozen).

    The vector fields are kept as the floats the controller computed and read
    as numpy arrays (:mod:`hybrid.records`); the supervisor reads the floats.

    Parameters
    ----------
    twist_rate : sequence of float, shape (3,)
        Desired body-frame twist derivative ``(vx_dot, vy_dot, omega_dot)``.
    steering_rates : sequence of float, shape (4,)
        Wheel steering rates (rad/s) consistent with ``twist_rate``.
    error : sequence of float
        The mode's error state ``x`` in its design's coordinates.
    nu : float
        Driving-rate input (``eta_dot``) of the tracking modes; the signed
        acceleration along the wheels otherwise.
    zeta : sequence of float, shape (2,)
        Steering rates of the control pair (tracking modes), else zeros.
    singular : bool
        The law met a singular configuration and used a regularized inverse.
    follow_twist : bool
        Let the supervisor steer each moving wheel to end the hold tangent to
        its velocity (False while the stop controller turns the wheels at rest).
    pair : tuple of int or None
        The control pair of a tracking law (its drive torques are the seed's
        computed torque (22) for that pair), else None.
    eta : float
        The pair's driving rate (tracking laws).
    """

    _fields = ("twist_rate", "steering_rates", "error", "nu", "zeta", "singular", "follow_twist", "pair", "eta")
    twist_rate = FloatVector()
    steering_rates = FloatVector()
    error = FloatVector()
    zeta = FloatVector()

    def __init__(self, twist_rate, steering_rates, error, nu: float = 0.0, zeta=(0.0, 0.0),
                 singular: bool = False, follow_twist: bool = True, pair: tuple[int, int] | None = None,
                 eta: float = 0.0) -> None:
        d = self.__dict__
        d["_twist_rate"], d["_steering_rates"], d["_error"], d["_zeta"] = twist_rate, steering_rates, error, zeta
        d["nu"], d["singular"], d["follow_twist"], d["pair"], d["eta"] = nu, singular, follow_twist, pair, eta


def field_to_body(theta: float, vector) -> np.ndarray:
    """``R(theta) v`` for the planar part of ``v`` (the third entry is kept)."""
    c, s = math.cos(theta), math.sin(theta)
    out = np.array(vector, dtype=float)
    out[0], out[1] = c * vector[0] + s * vector[1], -s * vector[0] + c * vector[1]
    return out


def body_to_field(theta: float, vector) -> np.ndarray:
    """``R(theta)^T v`` for the planar part of ``v`` (the third entry is kept)."""
    c, s = math.cos(theta), math.sin(theta)
    out = np.array(vector, dtype=float)
    out[0], out[1] = c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]
    return out


def error_state(axes, pose, velocity, ref_pose, ref_velocity) -> np.ndarray:
    """``x = [xi_ref - xi; xi_dot_ref - xi_dot]`` on ``axes`` (heading error wrapped).

    Parameters
    ----------
    axes : sequence of str
        Design axes (``x``, ``y``, ``theta``).
    pose, velocity, ref_pose, ref_velocity : array_like, shape (3,)
        Field-frame posture and posture rate of the robot and the reference.
    """
    return np.array(error_values(axis_positions(axes), as_floats(pose), as_floats(velocity),
                                 as_floats(ref_pose), as_floats(ref_velocity)), dtype=float)


def axis_positions(axes) -> tuple[int, ...]:
    """The positions in the posture ``(X, Y, theta)`` of design axes (:data:`AXIS_INDEX`)."""
    return tuple(AXIS_INDEX[axis] for axis in axes)


def error_values(index, pose, velocity, ref_pose, ref_velocity) -> list[float]:
    """:func:`error_state` on sequences of floats, ``index`` from :func:`axis_positions` (the tick path)."""
    if index == _XY:                                   # the designs' two cases, written out
        return [ref_pose[0] - pose[0], ref_pose[1] - pose[1], ref_velocity[0] - velocity[0],
                ref_velocity[1] - velocity[1]]
    if index == _XYT:
        return [ref_pose[0] - pose[0], ref_pose[1] - pose[1], wrap_pi(ref_pose[2] - pose[2]),
                ref_velocity[0] - velocity[0], ref_velocity[1] - velocity[1], ref_velocity[2] - velocity[2]]
    x = [ref_pose[i] - pose[i] for i in index]
    if _THETA in index:
        k = index.index(_THETA)
        x[k] = wrap_pi(x[k])
    x += [ref_velocity[i] - velocity[i] for i in index]
    return x


def gain_rows(gain) -> tuple[tuple[float, ...], ...]:
    """A design's gain matrix ``K`` as rows of floats (for :func:`gain_times`)."""
    return tuple(tuple(row) for row in np.asarray(gain, dtype=float).tolist())


def gain_times(rows, x) -> list[float]:
    """``K x`` for ``K`` as rows of floats (:func:`gain_rows`) and ``x`` a sequence of floats.

    Each entry is summed left to right (unrolled for the designs' 4- and 6-vectors).
    """
    if len(x) == 6:
        x0, x1, x2, x3, x4, x5 = x
        return [k0 * x0 + k1 * x1 + k2 * x2 + k3 * x3 + k4 * x4 + k5 * x5 for k0, k1, k2, k3, k4, k5 in rows]
    if len(x) == 4:
        x0, x1, x2, x3 = x
        return [k0 * x0 + k1 * x1 + k2 * x2 + k3 * x3 for k0, k1, k2, k3 in rows]
    return [sum(map(mul, row, x)) for row in rows]


def field_velocity(values) -> tuple[float, float, float]:
    """``xi_dot = R(theta)^T twist`` of a measured state ``values`` (10 floats,
    :attr:`hybrid.measurement.Measurement.values`)."""
    theta, vx, vy, w = values[2], values[7], values[8], values[9]
    c, s = math.cos(theta), math.sin(theta)
    return (c * vx - s * vy, s * vx + c * vy, w)


def common_wheel_angle(beta) -> float:
    """Mean plane angle of the wheels, modulo π (the circular mean of ``2 beta_i``, halved)."""
    c = sum(math.cos(2.0 * float(b)) for b in beta)
    s = sum(math.sin(2.0 * float(b)) for b in beta)
    return 0.5 * math.atan2(s, c)


def positive_setting(mode, spec, key: str) -> float:
    """The setting ``key`` of ``mode`` as a positive finite float (located SpecError otherwise)."""
    value = mode.settings[key]
    if not (is_finite_number(value) and value > 0):
        raise SpecError(f"setting {key!r}: found {value!r}, expected a positive number",
                        where=spec.where(f"modes.{mode.name}.settings.{key}"))
    return float(value)
