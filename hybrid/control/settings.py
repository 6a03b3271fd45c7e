"""A controller kind's settings: typed fields declared once, parsed from a mode's ``settings`` mapping.

Each kind declares a frozen subclass of :class:`KindSettings` next to its controller, every
field made by :func:`setting` with a :class:`Check` (what is accepted, its unit and documented
range); the registry (:mod:`hybrid.control.kinds`) names the class. The front door
(:func:`hybrid.settings.settings_of`) parses each mode's mapping once (:meth:`KindSettings.parse`:
unknown keys, wrong types, out-of-range and non-finite values refused, located at
``modes.<mode>.settings.<key>``); a campaign's override goes through the same checks
(:meth:`KindSettings.replaced`). :meth:`KindSettings.schema` is the JSON Schema of a class, which
``specs/spec.schema.json`` holds (``tests/test_spec_schema.py``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any, Self

from automata.errors import SpecError
from hybrid.robot.settings import is_finite_number, suggest

__all__ = ["KindSettings", "Check", "setting", "positive", "positive_pair", "one_of", "wheel_number", "MAX_GAIN",
           "GAIN", "TIME", "DISTANCE", "SPEED", "SPEED_FLOOR", "ANGLE", "FACTOR"]


@dataclass(frozen=True)
class Check:
    """How the raw value of one setting is checked and converted.

    Parameters
    ----------
    expected : str
        What a refusal says is expected (``a positive number of at most 10 m``).
    convert : callable
        Raw value to the typed value, or None when it is refused.
    schema : mapping
        The JSON Schema of the accepted raw values.
    """

    expected: str
    convert: Callable[[Any], Any]
    schema: Mapping[str, Any]


def _range(high: float, unit: str) -> str:
    return f"of at most {high:g}{' ' + unit if unit else ''}"


def positive(high: float, unit: str = "", *, least: float = 0.0) -> Check:
    """A finite number in ``(0, high]``, or in ``[least, high]`` for a positive ``least``
    (``unit`` for the messages), as a float."""
    def convert(value: Any) -> float | None:
        if not is_finite_number(value):
            return None
        return float(value) if (value >= least if least > 0 else value > 0) and value <= high else None

    if least > 0:
        return Check(f"a number in [{least:g}, {high:g}]{' ' + unit if unit else ''}", convert,
                     {"type": "number", "minimum": least, "maximum": high})
    return Check(f"a positive number {_range(high, unit)}", convert,
                 {"type": "number", "exclusiveMinimum": 0, "maximum": high})


def positive_pair(names: str, high: float) -> Check:
    """Two finite numbers in ``(0, high]`` (named ``names``, e.g. ``[k_p, k_d]``), as a tuple of floats."""
    def convert(value: Any) -> tuple[float, float] | None:
        if isinstance(value, (list, tuple)) and len(value) == 2 and all(
                is_finite_number(v) and 0 < v <= high for v in value):
            return float(value[0]), float(value[1])
        return None

    return Check(f"two positive numbers {names}, each {_range(high, '')}", convert,
                 {"type": "array", "items": {"type": "number", "exclusiveMinimum": 0, "maximum": high},
                  "minItems": 2, "maxItems": 2})


def _integer(value: Any) -> int | None:
    if is_finite_number(value) and value == int(value):
        return int(value)
    return None


def one_of(options: tuple[tuple[int, ...], ...], meaning: str) -> Check:
    """One of the integer lists ``options`` (``meaning`` says what they are), as a tuple of ints."""
    shown = " or ".join(str(list(option)) for option in options)

    def convert(value: Any) -> tuple[int, ...] | None:
        if not isinstance(value, (list, tuple)):
            return None
        found = tuple(_integer(v) for v in value)
        return next((option for option in options if option == found), None)

    return Check(f"{meaning} ({shown})", convert, {"enum": [list(option) for option in options]})


def wheel_number(wheels: int) -> Check:
    """A wheel's number ``1..wheels`` (an integral number), as an int."""
    def convert(value: Any) -> int | None:
        number = _integer(value)
        return number if number is not None and 1 <= number <= wheels else None

    return Check(f"a wheel number 1..{wheels}", convert, {"type": "integer", "minimum": 1, "maximum": wheels})


#: The largest gain (1/s, 1/s^2) of a setting.
MAX_GAIN = 1e4
#: A gain (1/s), at most :data:`MAX_GAIN`.
GAIN = positive(MAX_GAIN, "1/s")
#: A time (s), at most a day (the longest run).
TIME = positive(86_400.0, "s")
#: A distance (m), at most 10 km.
DISTANCE = positive(1e4, "m")
#: A speed (m/s), at most the largest wheel-speed limit.
SPEED = positive(1e3, "m/s")
#: A regularizing speed floor ``s`` (m/s): at least 1e-9, so that ``s^2`` is a normal float.
SPEED_FLOOR = positive(1e3, "m/s", least=1e-9)
#: An angle (rad), at most pi.
ANGLE = positive(math.pi, "rad")
#: A dimensionless factor, at most 1000.
FACTOR = positive(1e3)


def setting(default: Any, check: Check, doc: str) -> Any:
    """A field of a :class:`KindSettings` class: its default, its :class:`Check` and what it means.

    ``default`` None means "derived from the mode's design" (the controller says how).
    """
    stored = tuple(default) if isinstance(default, list) else default
    return field(default=stored, metadata={"check": check, "doc": doc})


@dataclass(frozen=True)
class KindSettings:
    """Base of a kind's typed settings (frozen); a kind without settings uses it as it is."""

    @classmethod
    def keys(cls) -> tuple[str, ...]:
        """The setting names, in declaration order."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def parse(cls, raw: Mapping[str, Any], kind: str, located: Callable[[str], str]) -> Self:
        """The settings of a mode from its raw mapping (defaults where absent).

        Parameters
        ----------
        raw : mapping
            The mode's ``settings``.
        kind : str
            The mode's controller kind (for the messages).
        located : callable
            Setting name to its location (``modes.<mode>.settings.<key>`` of the spec).

        Raises
        ------
        SpecError
            An unknown key, or a value of the wrong type, sign or range (located at the key).
        """
        return cls().replaced(raw, kind, located)

    def replaced(self, changes: Mapping[str, Any], kind: str, located: Callable[[str], str]) -> Self:
        """These settings with ``changes`` (raw values) checked as :meth:`parse` checks them."""
        checks = {f.name: f.metadata["check"] for f in fields(self)}
        values = {}
        for key, value in changes.items():
            if key not in checks:
                expected = f"one of: {', '.join(checks)}" if checks else "none (the kind has no settings)"
                raise SpecError(f"unknown setting {key!r} of controller {kind!r}{suggest(key, checks)}; "
                                f"expected {expected}", where=located(str(key)))
            converted = checks[key].convert(value)
            if converted is None:
                raise SpecError(f"{key}: found {value!r}, expected {checks[key].expected}", where=located(key))
            values[key] = converted
        return replace(self, **values)

    @classmethod
    def schema(cls) -> dict[str, Any]:
        """The JSON Schema of the raw mapping: each key's accepted values, default and meaning."""
        properties = {}
        for f in fields(cls):
            node = dict(f.metadata["check"].schema)
            if f.default is not None:
                node["default"] = list(f.default) if isinstance(f.default, tuple) else f.default
            node["description"] = f.metadata["doc"]
            properties[f.name] = node
        return {"type": "object", "properties": properties, "additionalProperties": False}

