"""Reading and validating the ``robot`` section of a spec (located :class:`SpecError`).

The front door (:func:`hybrid.settings.settings_of`) calls :func:`parse_robot` once per spec.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from automata.errors import SpecError

__all__ = ["Limits", "parse_robot", "limit", "number", "check_keys", "is_finite_number"]

KINDS = ("four_wheel_steer",)
ROBOT_KEYS = ("kind", "wheel_radius", "frame_mass", "wheel_mass", "frame_inertia",
              "wheel_inertia", "wheels", "limits")
WHEEL_KEYS = ("name", "x", "y", "l", "gamma")
LIMIT_KEYS = ("steering_rate", "wheel_speed", "drive_torque", "wheel_angle_step")
DEFAULT_NAMES = ("front_left", "rear_left", "front_right", "rear_right")
#: Wheels closer than this (m) coincide.
COINCIDE_TOL = 1e-6
#: Largest value (and unit) of each robot number: beyond it no field robot, and the dynamics overflow.
ROBOT_RANGES = {"wheel_radius": (10.0, "m"), "frame_mass": (1e6, "kg"), "wheel_mass": (1e5, "kg"),
                "frame_inertia": (1e7, "kg m^2"), "wheel_inertia": (1e5, "kg m^2"), "position": (100.0, "m"),
                "steering_rate": (1e4, "rad/s"), "wheel_speed": (1e3, "m/s"), "drive_torque": (1e6, "N m"),
                "wheel_angle_step": (2.0 * math.pi, "rad")}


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


def suggest(word: object, choices) -> str:
    """A did-you-mean hint (empty when nothing is close)."""
    close = difflib.get_close_matches(str(word), list(choices), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def check_keys(mapping: Any, allowed, path: str, where) -> None:
    """Raise a located SpecError unless ``mapping`` is a mapping with only ``allowed`` keys."""
    if not isinstance(mapping, Mapping):
        raise SpecError(f"expected a mapping, found {type(mapping).__name__}", where=where(path))
    for key in mapping:
        if key not in allowed:
            raise SpecError(f"unknown key {key!r}{suggest(key, allowed)}; expected one of: "
                            f"{', '.join(allowed)}", where=where(f"{path}.{key}" if path else str(key)))


def is_finite_number(value: Any) -> bool:
    """True for a finite int or float (a bool is not a number here)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def number(value: Any, path: str, where, *, positive: bool = False, nonnegative: bool = False,
           most: tuple[float, str] | None = None) -> float:
    """A finite float from a spec value, of magnitude at most ``most`` (value, unit) if given;
    raise a located SpecError otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(f"expected a number, found {value!r}", where=where(path))
    value = float(value)
    if not math.isfinite(value):
        raise SpecError(f"expected a finite number, found {value!r}", where=where(path))
    if positive and value <= 0.0:
        raise SpecError(f"expected a positive number, found {value!r}", where=where(path))
    if nonnegative and value < 0.0:
        raise SpecError(f"expected a non-negative number, found {value!r}", where=where(path))
    if most is not None and not abs(value) <= most[0]:
        raise SpecError(f"out of range: found {value:g} {most[1]}, expected a magnitude of at most {most[0]:g} "
                        f"{most[1]}", where=where(path))
    return value


def _wheel(entry: Any, k: int, where) -> tuple[str, float, float]:
    path = f"robot.wheels[{k}]"
    check_keys(entry, WHEEL_KEYS, path, where)
    cartesian = "x" in entry or "y" in entry
    polar = "l" in entry or "gamma" in entry
    if cartesian == polar:
        raise SpecError("found the keys "
                        f"{', '.join(sorted(k for k in entry if k in ('x', 'y', 'l', 'gamma'))) or 'none'}; "
                        "expected the wheel position as x and y, or as l and gamma (exactly one pair)",
                        where=where(path))
    keys = ("x", "y") if cartesian else ("l", "gamma")
    for key in keys:
        if key not in entry:
            raise SpecError(f"missing key {key!r}: found {key!r} absent; expected both {keys[0]} and {keys[1]}",
                            where=where(path))
    a = number(entry[keys[0]], f"{path}.{keys[0]}", where, nonnegative=not cartesian,
               most=ROBOT_RANGES["position"])
    b = number(entry[keys[1]], f"{path}.{keys[1]}", where,
               most=ROBOT_RANGES["position"] if cartesian else (1e4, "rad"))
    x, y = (a, b) if cartesian else (a * math.cos(b), a * math.sin(b))
    name = entry.get("name", DEFAULT_NAMES[k] if k < len(DEFAULT_NAMES) else f"wheel{k + 1}")
    if not isinstance(name, str):
        raise SpecError(f"expected a string, found {name!r}", where=where(f"{path}.name"))
    return name, x, y


def _identity(path: str) -> str:
    return path


def limit(key: str, value: Any, where: Callable[[str], str] | None = None) -> float:
    """The actuator limit ``robot.limits.<key>``: a positive number within :data:`ROBOT_RANGES`.

    Raises
    ------
    automata.errors.SpecError
        Located with ``where`` at ``robot.limits.<key>``.
    """
    return number(value, f"robot.limits.{key}", where or _identity, positive=True, most=ROBOT_RANGES.get(key))


def parse_robot(section: Any, where: Callable[[str], str] | None = None) -> dict[str, Any]:
    """Validated keyword arguments for :class:`hybrid.robot.model.Robot`.

    Parameters
    ----------
    section : mapping
        The ``robot`` section of a spec.
    where : callable, optional
        Locates a YAML path (``Spec.where``); default: the bare path.
    """
    where = where or _identity
    check_keys(section, ROBOT_KEYS, "robot", where)
    kind = section.get("kind", KINDS[0])
    if kind not in KINDS:
        raise SpecError(f"unknown robot kind {kind!r}{suggest(kind, KINDS)}; expected one of: "
                        f"{', '.join(KINDS)}", where=where("robot.kind"))
    out: dict[str, Any] = {"kind": kind}
    for key in ("wheel_radius", "frame_mass", "wheel_mass", "frame_inertia", "wheel_inertia"):
        if key in section:
            out[key] = number(section[key], f"robot.{key}", where, positive=True, most=ROBOT_RANGES[key])
    wheels = section.get("wheels")
    if not isinstance(wheels, list) or len(wheels) != 4:
        found = f"{len(wheels)} wheels" if isinstance(wheels, list) else repr(wheels)
        raise SpecError(f"a {kind} robot: found {found}, expected a list of 4 wheels (1 front-left, "
                        f"2 rear-left, 3 front-right, 4 rear-right)", where=where("robot.wheels"))
    parsed = [_wheel(entry, k, where) for k, entry in enumerate(wheels)]
    for k, (name, x, y) in enumerate(parsed):
        for m in range(k):
            if math.hypot(x - parsed[m][1], y - parsed[m][2]) < COINCIDE_TOL:
                raise SpecError(f"wheel {k + 1} ({name}) coincides with wheel {m + 1} ({parsed[m][0]}) "
                                f"at ({x:g}, {y:g}): found them together; expected distinct wheel positions",
                                where=where(f"robot.wheels[{k}]"))
    out["names"] = tuple(p[0] for p in parsed)
    out["xs"] = tuple(p[1] for p in parsed)
    out["ys"] = tuple(p[2] for p in parsed)
    limits = section.get("limits", {})
    check_keys(limits, LIMIT_KEYS, "robot.limits", where)
    out["limits"] = Limits(**{key: limit(key, value, where) for key, value in limits.items()})
    return out
