"""Frozen per-tick records whose vector fields are kept as floats and read as numpy arrays.

The runtime's tick (controller output, supervisor command) works on 3- and
4-vectors, where building numpy arrays costs more than the arithmetic. A
record built on that path stores its vectors as the tuples of floats it
computed; a user who reads a vector field gets a numpy array, built on the
first read and cached. The tick path itself reads the stored floats with
:func:`floats_of`, without building an array.

* :class:`FrozenRecord` -- base of such records: attributes cannot be set or
  deleted after construction (as a frozen dataclass).
* :class:`FloatVector` -- the descriptor of one vector field; the record's
  ``__init__`` stores the given values (a sequence of floats, an array, or
  None) under the field's :func:`storage_name`.
"""

from __future__ import annotations

from dataclasses import FrozenInstanceError

import numpy as np

__all__ = ["FrozenRecord", "FloatVector", "DeferredVector", "floats_of", "storage_name"]



def storage_name(field: str) -> str:
    """Where a record keeps the values of its vector field ``field``."""
    return "_" + field


class FloatVector:
    """A record's vector field: stored as given, read as a float ndarray (or None), cached.

    Non-data descriptor: after the first read the array sits in the instance
    ``__dict__`` and later reads do not reach the descriptor. With ``part``
    ``(start, stop)``, a record that stores no values for the field reads them
    from its ``values`` (``values[start:stop]``): a record built from its floats
    on the tick path slices them only if someone reads the field.
    """

    __slots__ = ("name", "key", "part")

    def __init__(self, part: tuple[int, int] | None = None) -> None:
        self.part = part

    def __set_name__(self, owner, name: str) -> None:
        self.name, self.key = name, storage_name(name)

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        d = obj.__dict__
        part = self.part
        raw = d[self.key] if part is None or self.key in d else d["values"][part[0]:part[1]]
        value = None if raw is None else np.asarray(raw, dtype=float)
        d[self.name] = value
        return value


class DeferredVector(FloatVector):
    """A vector field a record may also be given as a function of no arguments, which the record's
    ``__init__`` stores under ``storage_name(field) + "_of"``: called on the first read (values the
    tick path computes for readers outside it)."""

    __slots__ = ()

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        d = obj.__dict__
        if self.key not in d:
            d[self.key] = d.pop(self.key + "_of")()
        return FloatVector.__get__(self, obj, owner)


class FrozenRecord:
    """Base of the float-backed records: no attribute can be set or deleted after ``__init__``.

    Subclasses fill ``self.__dict__`` in their ``__init__`` (vector fields under
    :func:`storage_name`).
    """

    #: The public fields, in constructor order (for ``repr``).
    _fields: tuple[str, ...] = ()

    def __repr__(self) -> str:
        return f"{type(self).__name__}(" + ", ".join(f"{n}={getattr(self, n)!r}" for n in self._fields) + ")"

    def __setattr__(self, name: str, value) -> None:
        raise FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        raise FrozenInstanceError(f"cannot delete field {name!r}")


def floats_of(record, field: str):
    """The values of vector field ``field`` of ``record`` as a sequence of floats (None stays None).

    For a :class:`FrozenRecord` built on the tick path these are its stored
    floats (no array is built); for any other object (an
    :class:`hybrid.plant.models.Actuation`, a record built from arrays) the
    attribute's values as a list.
    """
    try:
        raw = record.__dict__["_" + field]                   # storage_name(field), inlined: the tick calls this
    except (AttributeError, KeyError):
        raw = getattr(record, field)
    return raw.tolist() if isinstance(raw, np.ndarray) else raw
