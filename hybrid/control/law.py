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

from hybrid.control.measurement import wrap_pi
from hybrid.records import FloatVector, FrozenRecord
from hybrid.robot.kinematics import as_floats

__all__ = ["ControlOutput", "AXIS_INDEX", "error_state", "error_values", "axis_positions", "field_velocity",
           "gain_rows", "gain_times", "linear_map", "quadratic_form",
           "body_to_field", "field_to_body", "common_wheel_angle"]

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
    nu: float
    singular: bool
    follow_twist: bool
    pair: tuple[int, int] | None
    eta: float
    twist_rate = FloatVector()
    steering_rates = FloatVector()
    error = FloatVector()
    zeta = FloatVector()

    def __init__(self, twist_rate, steering_rates, error, nu: float = 0.0, zeta=(0.0, 0.0),
                 singular: bool = False, follow_twist: bool = True, pair: tuple[int, int] | None = None,
                 eta: float = 0.0) -> None:
        d = self.__dict__                      # one store per field: cheaper than building a dict (every tick)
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


def linear_map(gain):
    """``x -> K x`` on a sequence of floats, the same sums as :func:`gain_times` on
    :func:`gain_rows` of ``K``; written out for the tracking designs' 3 x 6 gain (every tick of q1, q2)."""
    rows = gain_rows(gain)
    if len(rows) == 3 and all(len(r) == 6 for r in rows):
        (a0, a1, a2, a3, a4, a5), (b0, b1, b2, b3, b4, b5), (c0, c1, c2, c3, c4, c5) = rows

        def apply(x) -> list[float]:
            x0, x1, x2, x3, x4, x5 = x
            return [a0 * x0 + a1 * x1 + a2 * x2 + a3 * x3 + a4 * x4 + a5 * x5,
                    b0 * x0 + b1 * x1 + b2 * x2 + b3 * x3 + b4 * x4 + b5 * x5,
                    c0 * x0 + c1 * x1 + c2 * x2 + c3 * x3 + c4 * x4 + c5 * x5]
    else:
        def apply(x) -> list[float]:
            return gain_times(rows, x)
    return apply


def quadratic_form(matrix):
    """``x -> x^T P x`` on a sequence of floats: ``sum((P[:, j] . x) x_j for j)``, each dot product
    summed left to right as in :func:`gain_times` on the columns of ``P``, the outer sum left to right
    from ``0.0`` as :func:`sum` adds floats in Python 3.11 (written out for the designs' 4- and 6-vectors:
    the supervisor's ``V`` every tick)."""
    columns = gain_rows(np.asarray(matrix, dtype=float).T)
    if len(columns) == 6 and all(len(c) == 6 for c in columns):
        (a0, a1, a2, a3, a4, a5), (b0, b1, b2, b3, b4, b5), (c0, c1, c2, c3, c4, c5), \
            (d0, d1, d2, d3, d4, d5), (e0, e1, e2, e3, e4, e5), (f0, f1, f2, f3, f4, f5) = columns

        def form(x) -> float:
            x0, x1, x2, x3, x4, x5 = x
            return (0.0 + (a0 * x0 + a1 * x1 + a2 * x2 + a3 * x3 + a4 * x4 + a5 * x5) * x0
                    + (b0 * x0 + b1 * x1 + b2 * x2 + b3 * x3 + b4 * x4 + b5 * x5) * x1
                    + (c0 * x0 + c1 * x1 + c2 * x2 + c3 * x3 + c4 * x4 + c5 * x5) * x2
                    + (d0 * x0 + d1 * x1 + d2 * x2 + d3 * x3 + d4 * x4 + d5 * x5) * x3
                    + (e0 * x0 + e1 * x1 + e2 * x2 + e3 * x3 + e4 * x4 + e5 * x5) * x4
                    + (f0 * x0 + f1 * x1 + f2 * x2 + f3 * x3 + f4 * x4 + f5 * x5) * x5)
    elif len(columns) == 4 and all(len(c) == 4 for c in columns):
        (a0, a1, a2, a3), (b0, b1, b2, b3), (c0, c1, c2, c3), (d0, d1, d2, d3) = columns

        def form(x) -> float:
            x0, x1, x2, x3 = x
            return (0.0 + (a0 * x0 + a1 * x1 + a2 * x2 + a3 * x3) * x0 + (b0 * x0 + b1 * x1 + b2 * x2 + b3 * x3) * x1
                    + (c0 * x0 + c1 * x1 + c2 * x2 + c3 * x3) * x2 + (d0 * x0 + d1 * x1 + d2 * x2 + d3 * x3) * x3)
    else:
        def form(x) -> float:
            return sum(map(mul, gain_times(columns, x), x))
    return form


def field_velocity(values) -> tuple[float, float, float]:
    """``xi_dot = R(theta)^T twist`` of a measured state ``values`` (10 floats,
    :attr:`hybrid.control.measurement.Measurement.values`)."""
    theta, vx, vy, w = values[2], values[7], values[8], values[9]
    c, s = math.cos(theta), math.sin(theta)
    return (c * vx - s * vy, s * vx + c * vy, w)


def common_wheel_angle(beta) -> float:
    """Mean plane angle of the wheels, modulo π (the circular mean of ``2 beta_i``, halved)."""
    c = sum(math.cos(2.0 * float(b)) for b in beta)
    s = sum(math.sin(2.0 * float(b)) for b in beta)
    return 0.5 * math.atan2(s, c)

