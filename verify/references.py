"""What each controller kind tracks: the reference models the penalties are computed from.

The verifier does not import the runtime's controllers (the import direction
forbids it); it restates their references, as documented in
``hybrid/rest.py`` and ``docs/runtime.md``:

* ``feedback_linearization``, ``cross_driving`` -- the trajectory reference
  ``(xi_ref(t), xi_dot_ref(t))``;
* ``stop`` (q4) -- the hold point (the waypoint where the reference next comes
  to rest; the present position at reset) with zero velocity;
* ``start`` (q0) -- the line from the entry position along the wheels,
  ``p0 + d v0 (t - t0)``, ``v0 = f n l12`` (``f = settings.eta_ref_factor``,
  default 2, ``l12`` the distance between wheels 1 and 2), ``d`` pointing
  toward the next motion. Its position error is zero at entry by construction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["reference_kind", "ModeReference", "start_speed", "resets_position"]

_KINDS = {"stop": "hold", "start": "start"}


def reference_kind(mode) -> str:
    """``"hold"``, ``"start"`` or ``"trajectory"``: the reference a mode's controller tracks."""
    return _KINDS.get(mode.controller, "trajectory")


def resets_position(mode) -> bool:
    """True when entering the mode sets its position error to zero (the start line)."""
    return reference_kind(mode) == "start"


def start_speed(spec, mode, robot_section) -> float:
    """``v0 = f n l12`` of a ``start`` mode (m/s)."""
    factor = float(mode.settings.get("eta_ref_factor", 2.0))
    n = spec.value("n") if "n" in spec.parameters else 0.0
    wheels = robot_section.get("wheels", [])
    if len(wheels) < 2:
        return 0.0
    l12 = math.hypot(float(wheels[0]["x"]) - float(wheels[1]["x"]),
                     float(wheels[0]["y"]) - float(wheels[1]["y"]))
    return factor * n * l12


@dataclass(frozen=True)
class ModeReference:
    """The reference one activation of a mode tracks.

    Parameters
    ----------
    kind : str
        ``"trajectory"``, ``"hold"`` or ``"start"``.
    point : tuple of float
        Hold point, or the start line's origin (x, y).
    direction : tuple of float
        Unit direction of the start line.
    time : float
        Entry time (start line).
    speed : float
        ``v0`` of the start line.
    """

    kind: str
    point: tuple[float, float] = (0.0, 0.0)
    direction: tuple[float, float] = (1.0, 0.0)
    time: float = 0.0
    speed: float = 0.0

    def at(self, t: float, reference) -> tuple[np.ndarray, np.ndarray]:
        """``(pose, velocity)`` (field frame, (3,) each) tracked at time ``t``.

        For ``hold`` and ``start`` the heading entries are those of the
        trajectory reference (the modes do not control the heading; the
        penalties never read them).
        """
        pose, vel, _ = reference.state(t)
        if self.kind == "trajectory":
            return pose, vel
        if self.kind == "hold":
            return np.array([self.point[0], self.point[1], pose[2]]), np.array([0.0, 0.0, 0.0])
        s = self.speed * (t - self.time)
        dx, dy = self.direction
        return (np.array([self.point[0] + dx * s, self.point[1] + dy * s, pose[2]]),
                np.array([dx * self.speed, dy * self.speed, 0.0]))
