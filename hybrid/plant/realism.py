"""Realism options of the simulated plant (all off by default) and the wheel-slip process.

Read from ``spec.simulation["realism"]``::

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
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hybrid.robot.settings import check_keys, locator, number

__all__ = ["Realism", "SlipProcess"]

_KEYS = ("mass_mismatch", "steering_lag", "slip", "slip_interval", "sensor_noise", "seed")
#: Documented ranges (low, high, unit): beyond them the plant's numbers overflow, not a robot.
RANGES = {"mass_mismatch": (-1.0, 10.0, ""), "steering_lag": (0.0, 10.0, " s"), "slip": (0.0, 10.0, ""),
          "slip_interval": (1e-3, 3600.0, " s"), "position_noise": (0.0, 100.0, " m"),
          "heading_noise": (0.0, math.pi, " rad")}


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
    def from_spec(cls, spec: Any) -> Realism:
        """From a Spec (``simulation.realism``) or a plain ``realism`` dict.

        Raises
        ------
        automata.errors.SpecError
            Unknown key, non-finite or out-of-range value, located at the key.
        """
        from automata.errors import SpecError

        if hasattr(spec, "simulation") and hasattr(spec, "where"):
            section, where = spec.simulation.get("realism", {}) or {}, spec.where
        else:
            section, where = locator(spec or {}, "realism")
        path = "simulation.realism"
        check_keys(section, _KEYS, path, where)
        out: dict[str, Any] = {}
        for key in ("mass_mismatch", "steering_lag", "slip", "slip_interval"):
            if key in section:
                out[key] = number(section[key], f"{path}.{key}", where,
                                  nonnegative=key != "mass_mismatch", positive=key == "slip_interval")
        if out.get("mass_mismatch", 0.0) <= -1.0:
            raise SpecError(f"expected a number greater than -1, found {out['mass_mismatch']!r}",
                            where=where(f"{path}.mass_mismatch"))
        noise = section.get("sensor_noise", {}) or {}
        check_keys(noise, ("position", "heading"), f"{path}.sensor_noise", where)
        for key in ("position", "heading"):
            if key in noise:
                out[f"{key}_noise"] = number(noise[key], f"{path}.sensor_noise.{key}", where, nonnegative=True)
        for key, (low, high, unit) in RANGES.items():
            value = out.get(key)
            if value is not None and not low <= value <= high:
                yaml_path = f"{path}.sensor_noise.{key[:-6]}" if key.endswith("_noise") else f"{path}.{key}"
                raise SpecError(f"{key} out of range: found {value:g}{unit}, expected a value in "
                                f"[{low:g}, {high:g}]{unit}", where=where(yaml_path))
        if "seed" in section:
            seed = section["seed"]
            if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                raise SpecError(f"expected a non-negative integer, found {seed!r}", where=where(f"{path}.seed"))
            out["seed"] = seed
        return cls(**out)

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
