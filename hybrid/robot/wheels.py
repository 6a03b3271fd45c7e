"""General wheel constraints and the degrees of mobility, steerability, maneuverability (seed 000).

A wheel set is described in YAML (``specs/wheelsets/*.yaml``)::

    hybridctl_wheelset: 1
    name: tricycle
    wheels:
      - {kind: fixed, x: -0.3, y: 0.25, angle: 0.0}
      - {kind: fixed, x: -0.3, y: -0.25, angle: 0.0}
      - {kind: steered, x: 0.4, y: 0.0}        # angle: optional current steering angle

Kinds and keys (positions in the vehicle frame, m; ``angle`` is the wheel plane's
direction from the vehicle x axis, rad — seed 000's ``α + β + π/2``):

* ``fixed``: x, y, angle. Rolling ``[c, s, x s − y c] w = r φ̇``, sliding
  ``[−s, c, x c + y s] w = 0``.
* ``steered``: x, y, angle optional (a time-varying β).
* ``castor``: x, y (steering axis), ``offset`` d > 0, angle optional. Sliding
  ``[−s, c, x c + y s − d] w − d β̇ = 0``: β̇ absorbs it, no constraint on the chassis.
* ``swedish``: x, y, angle, ``roller`` γ in (−π/2, π/2). Rolling along the plane turned by γ,
  ``[cos(β+γ), sin(β+γ), x sin(β+γ) − y cos(β+γ)] w = r φ̇ cos γ``; the rollers free the rest.
* ``spherical``: x, y. No constraint.

Every wheel also takes ``name`` and ``radius``. Only fixed and steered wheels
constrain the chassis: ``δ_m = 3 − rank [C1f; C1s(β_s)]``, ``δ_s = rank C1s(β_s)``,
``δ_M = δ_m + δ_s``. Steered wheels without an ``angle`` are set to a generic
configuration in which the robot can move (every steered wheel along the velocity
of a generic admissible twist of the fixed wheels), the configuration the seed's
table assumes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from automata.errors import SpecError
from hybrid.robot import kinematics as kin
from hybrid.robot.settings import ROBOT_RANGES, check_keys, number, suggest

__all__ = ["Wheel", "WheelSet", "Degrees", "load_wheelset", "KINDS", "FORMAT_VERSION"]

FORMAT_VERSION = 1

KINDS = ("fixed", "steered", "castor", "swedish", "spherical")
_KEYS = {"fixed": ("angle",), "steered": ("angle",), "castor": ("angle", "offset"),
         "swedish": ("angle", "roller"), "spherical": ()}
_REQUIRED = {"fixed": ("angle",), "steered": (), "castor": ("offset",), "swedish": ("angle", "roller"),
             "spherical": ()}
_RANK_TOL = 1e-9


@dataclass(frozen=True)
class Wheel:
    """One wheel (frozen); see the module doc for the kinds."""

    kind: str
    x: float
    y: float
    angle: float | None = None
    offset: float = 0.0
    roller: float = 0.0
    radius: float = 0.1
    name: str = ""


@dataclass(frozen=True)
class Degrees:
    """Seed 000's degrees of a wheel set at one configuration (frozen).

    Parameters
    ----------
    mobility, steerability, maneuverability : int
        δ_m, δ_s, δ_M.
    angles : tuple of float
        Plane angle of every wheel used (NaN-free; spherical wheels 0).
    """

    mobility: int
    steerability: int
    maneuverability: int
    angles: tuple[float, ...]

    @property
    def triple(self) -> tuple[int, int, int]:
        """(δ_M, δ_m, δ_s), the order of seed 000's table."""
        return self.maneuverability, self.mobility, self.steerability


@dataclass(frozen=True)
class WheelSet:
    """A set of wheels (frozen)."""

    name: str
    wheels: tuple[Wheel, ...]

    @classmethod
    def from_robot(cls, robot) -> WheelSet:
        """The 4WS robot as four steered wheels."""
        return cls(robot.kind, tuple(Wheel("steered", x, y, radius=robot.wheel_radius, name=n)
                                     for x, y, n in zip(robot.xs, robot.ys, robot.names)))

    def _angles(self, angles) -> list[float]:
        out = [0.0 if w.angle is None else w.angle for w in self.wheels]
        if angles is not None:
            out = [float(a) for a in angles]
        return out

    def sliding_rows(self, angles=None) -> np.ndarray:
        """Chassis part of the sliding constraint of every wheel (n, 3); castor rows include
        the offset (their ``d β̇`` term is not a chassis constraint)."""
        b = self._angles(angles)
        rows = kin.sliding_rows(b, [w.x for w in self.wheels], [w.y for w in self.wheels])
        rows[:, 2] -= [w.offset for w in self.wheels]
        return rows

    def rolling_rows(self, angles=None) -> np.ndarray:
        """Rolling direction rows (n, 3) (Swedish wheels: the roller-turned direction)."""
        b = [a + w.roller for a, w in zip(self._angles(angles), self.wheels)]
        return kin.rolling_rows(b, [w.x for w in self.wheels], [w.y for w in self.wheels])

    def degrees(self, angles=None, *, samples: int = 3, seed: int = 0) -> Degrees:
        """δ_m, δ_s, δ_M at ``angles`` (all wheels), or at a generic movable configuration.

        Without ``angles``, steered and castor wheels that have no ``angle`` follow the
        velocity of a generic twist admissible for the fixed wheels; the largest δ_s of
        ``samples`` seeded draws is kept (degenerate draws have measure zero).
        """
        fixed = [k for k, w in enumerate(self.wheels) if w.kind == "fixed"]
        steered = [k for k, w in enumerate(self.wheels) if w.kind == "steered"]
        if angles is not None:
            return self._degrees(self._angles(angles), fixed, steered)
        if samples < 1:
            raise ValueError(f"samples must be at least 1, got {samples}")
        base = self.sliding_rows()[fixed]
        basis = _null_space(base)
        rng = np.random.default_rng(seed)
        xs, ys = [w.x for w in self.wheels], [w.y for w in self.wheels]

        def draw() -> Degrees:
            twist = basis @ rng.standard_normal(basis.shape[1])
            moving, _ = kin.wheel_states(twist, xs, ys)
            trial = [float(moving[k]) if w.kind in ("steered", "castor") and w.angle is None
                     else (w.angle or 0.0) for k, w in enumerate(self.wheels)]
            return self._degrees(trial, fixed, steered)

        return max((draw() for _ in range(samples)), key=lambda result: result.steerability)

    def _degrees(self, angles, fixed, steered) -> Degrees:
        rows = self.sliding_rows(angles)
        rank_all = _rank(rows[fixed + steered])
        rank_s = _rank(rows[steered])
        return Degrees(3 - rank_all, rank_s, 3 - rank_all + rank_s, tuple(float(a) for a in angles))


def _rank(rows: np.ndarray) -> int:
    return int(np.linalg.matrix_rank(rows, tol=_RANK_TOL)) if len(rows) else 0


def _null_space(rows: np.ndarray) -> np.ndarray:
    """Orthonormal basis (3, k) of the twists satisfying ``rows``."""
    if not len(rows):
        return np.eye(3)
    _, sv, vt = np.linalg.svd(rows)
    rank = int(np.sum(sv > _RANK_TOL))
    return vt[rank:].T


def load_wheelset(source: Any) -> WheelSet:
    """Load a wheel set from a YAML path, YAML text or a plain dict.

    Raises
    ------
    automata.errors.SpecError
        Unreadable file, unknown wheel kind or key, missing or bad number, located
        ``file:line: path``.
    """
    from automata.yamlsafe import load_yaml, read_file

    if isinstance(source, dict):
        data, where, name = source, (lambda path: path), "wheelset"
    else:
        text, name = (source, "<string>") if isinstance(source, str) and "\n" in source else \
            (read_file(source, what="wheel-set"), str(source))
        doc = load_yaml(text, source=name)
        data, where = doc.data, doc.where
    if not isinstance(data, dict):
        found = "nothing (an empty file)" if data is None else type(data).__name__
        raise SpecError(f"expected a mapping with a wheels list, found {found}", where=name)
    check_keys(data, ("hybridctl_wheelset", "name", "description", "wheels"), "", where)
    version = data.get("hybridctl_wheelset", FORMAT_VERSION)
    if isinstance(version, bool) or version != FORMAT_VERSION:
        raise SpecError(f"unsupported wheel-set format: found {version!r}, expected {FORMAT_VERSION}",
                        where=where("hybridctl_wheelset"))
    wheels = data.get("wheels")
    if not isinstance(wheels, list) or not wheels:
        raise SpecError(f"expected a non-empty list of wheels, found {wheels!r}", where=where("wheels"))
    return WheelSet(str(data.get("name", "")), tuple(_wheel(w, k, where) for k, w in enumerate(wheels)))


def _wheel(entry: Any, k: int, where) -> Wheel:
    path = f"wheels[{k}]"
    if not isinstance(entry, dict):
        raise SpecError(f"expected a mapping, found {type(entry).__name__}", where=where(path))
    kind = entry.get("kind")
    if kind not in KINDS:
        raise SpecError(f"unknown wheel kind {kind!r}{suggest(kind, KINDS)}; expected one of: "
                        f"{', '.join(KINDS)}", where=where(f"{path}.kind"))
    check_keys(entry, ("kind", "name", "x", "y", "radius") + _KEYS[kind], path, where)
    for key in ("x", "y") + _REQUIRED[kind]:
        if key not in entry:
            raise SpecError(f"a {kind} wheel: found no {key!r}; expected the keys "
                            f"{', '.join(('x', 'y') + _REQUIRED[kind])}", where=where(path))
    most = {"x": ROBOT_RANGES["position"], "y": ROBOT_RANGES["position"], "angle": (1e4, "rad")}
    values = {key: number(entry[key], f"{path}.{key}", where, most=most[key]) for key in ("x", "y", "angle")
              if key in entry}
    if "offset" in entry:
        values["offset"] = number(entry["offset"], f"{path}.offset", where, positive=True,
                                  most=ROBOT_RANGES["position"])
    if "radius" in entry:
        values["radius"] = number(entry["radius"], f"{path}.radius", where, positive=True,
                                  most=ROBOT_RANGES["wheel_radius"])
    if "roller" in entry:
        values["roller"] = number(entry["roller"], f"{path}.roller", where)
        if not abs(values["roller"]) < math.pi / 2:
            raise SpecError(f"found a Swedish roller angle {values['roller']!r}; expected one in (-pi/2, pi/2)",
                            where=where(f"{path}.roller"))
    return Wheel(kind, name=str(entry.get("name", f"wheel{k + 1}")), **values)
