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

import functools
import math
from operator import mul

import numpy as np

from hybrid.records import FloatVector, FrozenRecord
from hybrid.robot.kinematics import FORMULA_NAMES, as_floats, compile_function, float_literal

__all__ = ["ControlOutput", "AXIS_INDEX", "error_state", "error_values", "error_code", "axis_positions",
           "field_velocity", "FIELD_VELOCITY_CODE", "posture_error", "gain_rows", "gain_times", "linear_code",
           "linear_map", "quadratic_code", "quadratic_form", "body_to_field", "field_to_body", "common_wheel_angle"]

#: Position of a design axis in the posture ``xi = (X, Y, theta)``.
AXIS_INDEX = {"x": 0, "y": 1, "theta": 2}
_THETA = AXIS_INDEX["theta"]
_XY, _XYT = (0, 1), (0, 1, 2)
_PI, _TWO_PI = float_literal(math.pi), float_literal(2.0 * math.pi)     # exact, in generated code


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
    lyapunov : float or None
        ``V = x^T P x`` of the mode's certificate for ``error`` when the controller computed it
        (:func:`quadratic_code`, the tracking laws), else None (the supervisor computes it).
    """

    _fields = ("twist_rate", "steering_rates", "error", "nu", "zeta", "singular", "follow_twist", "pair", "eta",
               "lyapunov")
    nu: float
    singular: bool
    follow_twist: bool
    pair: tuple[int, int] | None
    eta: float
    lyapunov: float | None
    twist_rate = FloatVector()
    steering_rates = FloatVector()
    error = FloatVector()
    zeta = FloatVector()

    def __init__(self, twist_rate, steering_rates, error, nu: float = 0.0, zeta=(0.0, 0.0),
                 singular: bool = False, follow_twist: bool = True, pair: tuple[int, int] | None = None,
                 eta: float = 0.0, lyapunov: float | None = None) -> None:
        d = self.__dict__              # one statement per field: no dict and no tuples built (every tick)
        d["_twist_rate"] = twist_rate
        d["_steering_rates"] = steering_rates
        d["_error"] = error
        d["_zeta"] = zeta
        d["nu"] = nu
        d["singular"] = singular
        d["follow_twist"] = follow_twist
        d["pair"] = pair
        d["eta"] = eta
        d["lyapunov"] = lyapunov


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


def error_code(index, pose, velocity, ref_pose, ref_velocity) -> str:
    """Statements that set ``e0, e1, ...`` to the error state ``x = [xi_ref - xi; xi_dot_ref - xi_dot]``
    on the axes at positions ``index`` (:func:`axis_positions`; the heading error wrapped to (−π, π]
    as :func:`hybrid.control.measurement.wrap_pi` does).

    ``pose``, ``velocity``, ``ref_pose``, ``ref_velocity``: the source expressions of the three
    components of each (``["v[0]", "v[1]", "v[2]"]``). The one statement of the error, compiled
    into :func:`error_values` and into the tracking law (:func:`hybrid.control.tracking.pair_law`).
    """
    lines = []
    for k, i in enumerate(index):
        if i == _THETA:
            lines += [f"e{k} = ({ref_pose[i]} - {pose[i]}) % {_TWO_PI}",
                      f"e{k} = e{k} - {_TWO_PI} if e{k} > {_PI} else e{k}"]
        else:
            lines.append(f"e{k} = {ref_pose[i]} - {pose[i]}")
    lines += [f"e{len(index) + k} = {ref_velocity[i]} - {velocity[i]}" for k, i in enumerate(index)]
    return "\n".join(lines) + "\n"


def _components(name: str) -> list[str]:
    return [f"{name}[{i}]" for i in range(3)]


def _error_body(index) -> str:
    """:func:`error_code` of ``index`` over the arguments of :func:`error_values`, and its ``return``."""
    code = error_code(index, *map(_components, ("pose", "velocity", "ref_pose", "ref_velocity")))
    return code + "return [" + ", ".join(f"e{k}" for k in range(2 * len(index))) + "]"


@functools.cache
def _error_function(index):
    """:func:`error_values` of one ``index``, generated (axes other than the designs' two cases)."""
    return compile_function("error", "pose, velocity, ref_pose, ref_velocity", _error_body(index), _NAMES)


_NAMES = {"XY": _XY, "XYT": _XYT, "error_function": _error_function}

error_values = compile_function(
    "error_values", "index, pose, velocity, ref_pose, ref_velocity",
    "".join(f"if index == {case}:\n" + "".join(f"    {line}\n" for line in _error_body(index).splitlines())
            for case, index in (("XYT", _XYT), ("XY", _XY)))          # the designs' two cases, written out
    + "return error_function(tuple(index))(pose, velocity, ref_pose, ref_velocity)", _NAMES,
    """:func:`error_state` on sequences of floats, ``index`` from :func:`axis_positions` (the tick path;
    :func:`error_code`).""")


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


def linear_code(gain, inputs, outputs) -> str:
    """Statements that set the names ``outputs`` to ``K x`` for the inputs ``x`` named ``inputs``, each
    entry summed left to right as in :func:`gain_times`, the entries of ``K`` exact constants: the one
    statement of the products, compiled into :func:`linear_map` and into the tracking law
    (:func:`hybrid.control.tracking.pair_law`)."""
    return _linear_code(gain_rows(gain), tuple(inputs), tuple(outputs))


@functools.lru_cache(maxsize=256)
def _linear_code(rows, inputs, outputs) -> str:
    """:func:`linear_code` of ``K`` as rows of floats (written once per gain: every supervisor of a spec
    generates the same statements)."""
    return "".join(f"{out} = " + " + ".join(f"{float_literal(k)} * {x}" for k, x in zip(row, inputs)) + "\n"
                   for row, out in zip(rows, outputs))


def linear_map(gain):
    """``x -> K x`` on a sequence of floats, the same sums as :func:`gain_times` on :func:`gain_rows` of
    ``K``: one generated function (:func:`linear_code`; the tracking designs' 3 x 6 gain every tick of
    q1, q2)."""
    shape = np.shape(gain)
    inputs, outputs = [f"x{c}" for c in range(shape[1])], [f"k{r}" for r in range(shape[0])]
    unpack = ", ".join(inputs) + (",", "")[len(inputs) > 1]
    return compile_function("apply", "x", f"{unpack} = x\n{linear_code(gain, inputs, outputs)}"
                            f"return [{', '.join(outputs)}]", {}, "``K x`` (:func:`linear_map`).")


def quadratic_code(matrix, inputs, output: str) -> str:
    """The statement that sets ``output`` to ``x^T P x`` for the inputs ``x`` named ``inputs``, in the
    symmetric form ``sum_i (P_ii x_i + sum_{j>i} (P_ij + P_ji) x_j) x_i``, summed left to right:
    ``n (n + 1) / 2`` products with the entries instead of ``n^2`` (exact in real arithmetic for any
    ``P``; ``control.lyap`` does not return it exactly symmetric), the entries exact constants. The one
    statement of ``V``, compiled into :func:`quadratic_form` and into the mode laws
    (:func:`hybrid.control.tracking.pair_law`, :attr:`hybrid.control.holonomic.HolonomicLaw.law`)."""
    return _quadratic_code(gain_rows(matrix), tuple(inputs), output)


@functools.lru_cache(maxsize=256)
def _quadratic_code(p, inputs, output: str) -> str:
    """:func:`quadratic_code` of ``P`` as rows of floats (``P_ij + P_ji`` rounds as in numpy), written
    once per matrix."""
    n = len(p)
    terms = ["(" + " + ".join(f"{float_literal(p[i][i] if i == j else p[i][j] + p[j][i])} * {inputs[j]}"
                              for j in range(i, n)) + f") * {inputs[i]}" for i in range(n)]
    return f"{output} = {' + '.join(terms)}\n"


def quadratic_form(matrix):
    """``x -> x^T P x`` on a sequence of floats (:func:`quadratic_code`): one generated function, the
    supervisor's ``V`` of a mode whose controller does not compute it."""
    n = len(np.asarray(matrix, dtype=float))
    inputs = [f"x{i}" for i in range(n)]
    unpack = ", ".join(inputs) + (",", "")[n > 1]
    return compile_function("form", "x", f"{unpack} = x\n{quadratic_code(matrix, inputs, 'v')}return v", {},
                            "``x^T P x`` (:func:`quadratic_form`).")


#: ``xi_dot = R(theta)^T twist`` of the measured state ``values`` (10 floats) as statements: ``theta``,
#: ``vx``, ``vy``, ``w`` read from it, ``c, s`` the cosine and sine of the heading, and the field velocity
#: ``(v0, v1, w)`` (``cos``, ``sin`` in scope): compiled into :func:`field_velocity`,
#: :func:`posture_error` and the tracking law (:func:`hybrid.control.tracking.pair_law`).
FIELD_VELOCITY_CODE = """\
theta, vx, vy, w = values[2], values[7], values[8], values[9]
c, s = cos(theta), sin(theta)
v0, v1 = c * vx - s * vy, s * vx + c * vy
"""

field_velocity = compile_function(
    "field_velocity", "values", FIELD_VELOCITY_CODE + "return (v0, v1, w)", FORMULA_NAMES,
    """``xi_dot = R(theta)^T twist`` of a measured state ``values`` (10 floats,
    :attr:`hybrid.control.measurement.Measurement.values`; :data:`FIELD_VELOCITY_CODE`).""")

posture_error = compile_function(
    "posture_error", "values, ref",
    FIELD_VELOCITY_CODE + error_code(_XYT, _components("values"), ["v0", "v1", "w"], _components("ref"),
                                     [f"ref[{i}]" for i in range(3, 6)]) + "return [e0, e1, e2, e3, e4, e5]",
    FORMULA_NAMES,
    """The error state on ``(x, y, theta)`` of a measured state ``values`` (10 floats) against tracked
    values ``ref`` (9 floats: pose, velocity, acceleration): :func:`error_values` of the pose and
    :func:`field_velocity` in one generated function (the rest controllers' tick).""")


def common_wheel_angle(beta) -> float:
    """Mean plane angle of the wheels, modulo π (the circular mean of ``2 beta_i``, halved)."""
    c = sum(math.cos(2.0 * float(b)) for b in beta)
    s = sum(math.sin(2.0 * float(b)) for b in beta)
    return 0.5 * math.atan2(s, c)

