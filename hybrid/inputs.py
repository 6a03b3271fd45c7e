"""The input checks of a supervisor tick: every measured and reference component a plausible number.

:meth:`hybrid.supervisor.Supervisor.step` refuses a measurement or reference
with a component that is not a finite number of magnitude at most
:data:`MAX_INPUT` (:class:`InputError`, a ``ValueError``), before anything
changes. The common case costs one call (:func:`plausible`); only a tick that
fails it looks for the component to name (:func:`check_inputs`).
"""

from __future__ import annotations

import math

from automata import kernels
from hybrid.control.measurement import VARIABLES, Measurement, ReferenceSample
from hybrid.robot.kinematics import as_floats, compile_function, float_literal

__all__ = ["InputError", "MAX_INPUT", "plausible", "check_inputs", "check_poses"]

#: Largest magnitude of an input component that :meth:`hybrid.supervisor.Supervisor.step` accepts.
MAX_INPUT = 1e12

#: The components of the inputs of a tick, named for :class:`InputError`.
_MEASURED = (("pose", ("X", "Y", "theta")), ("beta", ("beta1", "beta2", "beta3", "beta4")),
             ("twist", ("vx", "vy", "omega")))
_REFERENCED = (("pose", ("x", "y", "theta")), ("velocity", ("x_dot", "y_dot", "theta_dot")),
               ("acceleration", ("x_ddot", "y_ddot", "theta_ddot")))
_hypot = math.hypot


class InputError(ValueError):
    """A measurement or reference component given to :meth:`hybrid.supervisor.Supervisor.step` is not a
    finite number of magnitude at most :data:`MAX_INPUT`.

    Parameters
    ----------
    message : str
        What was found and what was expected.
    where : str
        The component: ``Supervisor.step: measurement.pose[2] (theta)``.
    """

    def __init__(self, message: str, *, where: str) -> None:
        self.message, self.where = message, where
        super().__init__(f"{where}: {message}")


def _plausible_any(t: float, values, ref_values, variables) -> bool:
    """:func:`plausible` of inputs of any lengths: the hypot of them all is not ``<=`` the bound for NaN, inf
    or a component beyond it (nor for some sets of plausible components: then :func:`check_inputs` passes)."""
    return _hypot(t, *values, *ref_values, *variables.values()) <= MAX_INPUT


def _plausible_code(measured: int, referenced: int, variables: int) -> str:
    """The statements of :func:`plausible` for inputs of these lengths (another length: :func:`_plausible_any`):
    each component unpacked into a local and compared with the bound (false for NaN)."""
    names = (["t"] + [f"x{k}" for k in range(measured)] + [f"r{k}" for k in range(referenced)]
             + [f"v{k}" for k in range(variables)])
    bound = float_literal(MAX_INPUT)
    return (f"if len(values) != {measured} or len(ref_values) != {referenced} or len(variables) != {variables}:\n"
            "    return plausible_any(t, values, ref_values, variables)\n"
            f"{', '.join(names[1:1 + measured])} = values\n"
            f"{', '.join(names[1 + measured:1 + measured + referenced])} = ref_values\n"
            f"{', '.join(names[1 + measured + referenced:])} = variables.values()\n"
            "return " + " and ".join(f"abs({name}) <= {bound}" for name in names))


#: :func:`plausible` for the tick's inputs as one generated function: its compiled kernel compares 29 typed
#: floats (a compiled install); interpreted, the comparisons cost more than one hypot call.
_plausible_unpacked = compile_function(
    "plausible", "t, values, ref_values, variables",
    _plausible_code(sum(len(n) for _, n in _MEASURED), sum(len(n) for _, n in _REFERENCED), len(VARIABLES)),
    {"plausible_any": _plausible_any},
    """:func:`plausible` of the tick's inputs (:func:`_plausible_code`).""")

#: ``plausible(t, values, ref_values, variables)``: whether ``t``, the measured ``values``, the reference
#: ``ref_values`` and the guard valuation ``variables`` (a mapping) are all finite and at most
#: :data:`MAX_INPUT` in magnitude (one call; False only when :func:`check_inputs` may find one that is not):
#: the kernel of the unpacked comparisons in a compiled install (:data:`automata.kernels.KERNELS`), else the
#: hypot of them all (:func:`_plausible_any`).
plausible = _plausible_unpacked if kernels.KERNELS else _plausible_any


def check_inputs(t: float, measurement: Measurement, reference: ReferenceSample) -> None:
    """Raise :class:`InputError` for the first input component that is not a finite number of
    magnitude at most :data:`MAX_INPUT` (the slow path of :func:`plausible`)."""
    found = [("t", t)]
    for owner, record, fields in (("measurement", measurement, _MEASURED), ("reference", reference, _REFERENCED)):
        for field, names in fields:
            values = as_floats(getattr(record, field))
            found += [(f"{owner}.{field}[{k}] ({name})", v) for k, (name, v) in enumerate(zip(names, values))]
    found += [(f"measurement.variables[{name!r}]", v) for name, v in measurement.variables.items()]
    _refuse_any(found)


def check_poses(poses) -> None:
    """:class:`InputError` unless the reference's ``rest_pose``, ``start_pose`` and
    ``start_direction`` (each None or 2 to 3 numbers) are finite and at most :data:`MAX_INPUT`."""
    found = []
    for name, pose in zip(("rest_pose", "start_pose", "start_direction"), poses):
        if pose is not None:
            found += [(f"reference.{name}[{k}]", v) for k, v in enumerate(as_floats(pose))]
    _refuse_any(found)


def _refuse_any(found) -> None:
    """:class:`InputError` for the first ``(label, value)`` that is not finite or beyond :data:`MAX_INPUT`."""
    for label, value in found:
        value = float(value)
        if not math.isfinite(value):
            raise InputError(f"found {value}; expected a finite number", where=f"Supervisor.step: {label}")
        if abs(value) > MAX_INPUT:
            raise InputError(f"found {value:g}, beyond the plausible magnitude {MAX_INPUT:g}; "
                             f"expected a finite number of magnitude at most {MAX_INPUT:g}",
                             where=f"Supervisor.step: {label}")
