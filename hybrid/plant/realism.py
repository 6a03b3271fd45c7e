"""Realism options of the simulated plant (all off by default) and the wheel-slip process.

The ``simulation.realism`` section of a spec (read once, by :func:`hybrid.settings.settings_of`)::

    realism:
      mass_mismatch: 0.0     # plant masses and inertias = (1 + mismatch) x the controller's model
      steering_lag: 0.0      # s, first-order steering servo time constant (0: rate-commanded)
      slip: 0.0              # std of wheel slip, relative to the rolling speed
      slip_interval: 0.1     # s, the slip factors are redrawn every interval
      sensor_noise: {position: 0.0, heading: 0.0}   # std of measured X, Y (m) and theta (rad)
      seed: 0                # numpy Generator seed of slip and sensor noise
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from automata.errors import SpecError
from hybrid.robot.settings import check_keys, number

__all__ = ["Realism", "SlipProcess"]

_KEYS = ("mass_mismatch", "steering_lag", "slip", "slip_interval", "sensor_noise", "seed")
#: Documented ranges (low, high, unit): beyond them the plant's numbers overflow, not a robot.
RANGES = {"mass_mismatch": (-1.0, 10.0, ""), "steering_lag": (0.0, 10.0, " s"), "slip": (0.0, 10.0, ""),
          "slip_interval": (1e-3, 3600.0, " s"), "position_noise": (0.0, 100.0, " m"),
          "heading_noise": (0.0, math.pi, " rad")}
#: The YAML path of each field under ``simulation.realism``.
PATHS = {"mass_mismatch": "mass_mismatch", "steering_lag": "steering_lag", "slip": "slip",
         "slip_interval": "slip_interval", "position_noise": "sensor_noise.position",
         "heading_noise": "sensor_noise.heading"}


def _identity(path: str) -> str:
    return path


def _checked(key: str, value: Any, where: Callable[[str], str]) -> float:
    """The number of field ``key``: its sign, then its documented range (:data:`RANGES`)."""
    path = f"simulation.realism.{PATHS[key]}"
    value = number(value, path, where, nonnegative=key != "mass_mismatch", positive=key == "slip_interval")
    if key == "mass_mismatch" and value <= -1.0:
        raise SpecError(f"expected a number greater than -1, found {value!r}", where=where(path))
    low, high, unit = RANGES[key]
    if not low <= value <= high:
        raise SpecError(f"{key} out of range: found {value:g}{unit}, expected a value in "
                        f"[{low:g}, {high:g}]{unit}", where=where(path))
    return value


@dataclass(frozen=True)
class Realism:
    """Plant imperfections (frozen); the default is an ideal plant.

    Parameters
    ----------
    mass_mismatch : float
        Relative error of the controller's masses and inertias: the plant's are
        ``(1 + mass_mismatch)`` times the spec's. Greater than −1.
    steering_lag : float
        First-order steering servo time constant (s); 0 means the steering rates are
        applied directly.
    slip : float
        Standard deviation of the per-wheel slip, relative to the rolling speed.
    slip_interval : float
        Time (s) between redraws of the slip factors (piecewise constant, so the
        plant stays a deterministic function of time for the integrator).
    position_noise, heading_noise : float
        Standard deviation of the measured position (m) and heading (rad).
    seed : int
        Seed of the numpy Generators.
    """

    mass_mismatch: float = 0.0
    steering_lag: float = 0.0
    slip: float = 0.0
    slip_interval: float = 0.1
    position_noise: float = 0.0
    heading_noise: float = 0.0
    seed: int = 0

    @classmethod
    def from_spec(cls, section: Mapping[str, Any] | None,
                  where: Callable[[str], str] | None = None) -> Realism:
        """From a plain ``realism`` section (None or empty: the ideal plant); a loaded spec's
        is ``hybrid.settings.settings_of(spec).simulation.realism``.

        Parameters
        ----------
        section : mapping or None
            The ``simulation.realism`` section.
        where : callable, optional
            Locates a YAML path (``Spec.where``); default: the bare path.

        Raises
        ------
        automata.errors.SpecError
            Unknown key, non-finite or out-of-range value, located at the key.
        """
        where = where or _identity
        section = section or {}
        check_keys(section, _KEYS, "simulation.realism", where)
        noise = section.get("sensor_noise", {}) or {}
        check_keys(noise, ("position", "heading"), "simulation.realism.sensor_noise", where)
        given = {**{key: section[key] for key in _KEYS[:4] if key in section},
                 **{f"{key}_noise": noise[key] for key in ("position", "heading") if key in noise}}
        out: dict[str, Any] = {key: _checked(key, value, where) for key, value in given.items()}
        if "seed" in section:
            seed = section["seed"]
            if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                raise SpecError(f"expected a non-negative integer, found {seed!r}",
                                where=where("simulation.realism.seed"))
            out["seed"] = seed
        return cls(**out)

    def replaced(self, values: Mapping[str, float], where: Callable[[str], str] | None = None) -> Realism:
        """A copy with the fields ``values`` (field name to number) checked as the section's are.

        Raises
        ------
        automata.errors.SpecError
            A value of the wrong sign or out of range, located at its YAML path.
        """
        checked: dict[str, Any] = {key: _checked(key, value, where or _identity) for key, value in values.items()}
        return replace(self, **checked)

    @property
    def ideal(self) -> bool:
        """True when every option is off."""
        return (self.mass_mismatch == 0.0 and self.steering_lag == 0.0 and self.slip == 0.0
                and self.position_noise == 0.0 and self.heading_noise == 0.0)


@dataclass
class SlipProcess:
    """Piecewise-constant random slip factors ``1 + ε_i``, ``ε_i ~ N(0, std²)``.

    The factors of interval ``k = floor(t / interval)`` are drawn on first use from a
    Generator seeded by ``(seed, k)``, so they depend only on the seed and the time.
    """

    std: float
    interval: float
    seed: int
    _cache: dict[int, np.ndarray] = field(default_factory=dict, repr=False)

    def factors(self, t: float, n: int = 4) -> np.ndarray:
        """Slip factors (n,) at time ``t``; ones when ``std`` is 0."""
        if self.std == 0.0:
            return np.ones(n)
        k = int(np.floor(t / self.interval))
        if k not in self._cache:
            rng = np.random.default_rng([self.seed, k & 0x7FFFFFFF, 1 if k < 0 else 0])
            self._cache[k] = 1.0 + self.std * rng.standard_normal(n)
        return self._cache[k]
