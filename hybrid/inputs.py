"""The input checks of a supervisor tick: every measured and reference component a plausible number.

:meth:`hybrid.supervisor.Supervisor.step` refuses a measurement or reference
with a component that is not a finite number of magnitude at most
:data:`MAX_INPUT` (:class:`InputError`, a ``ValueError``), before anything
changes. The common case costs one call (:func:`plausible`); only a tick that
fails it looks for the component to name (:func:`check_inputs`).
"""

from __future__ import annotations

import math

from hybrid.control.measurement import Measurement, ReferenceSample
from hybrid.robot.kinematics import as_floats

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


def plausible(t: float, values, ref_values, variables) -> bool:
    """Whether ``t``, the measured ``values``, the reference ``ref_values`` and the guard valuation
    ``variables`` are all finite and at most :data:`MAX_INPUT` in magnitude (one call: the hypot of
    them all is not ``<=`` the bound for NaN, inf or any component beyond it)."""
    return _hypot(t, *values, *ref_values, *variables.values()) <= MAX_INPUT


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
