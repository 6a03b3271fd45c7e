"""The steering servo: how the wheel angles follow their commands, and the lead that undoes its lag.

Model (both plants, :mod:`hybrid.plant.models`): with time constant ``lag`` = 0 the
servo is ideal and turns each wheel at the commanded steering rate; with
``lag`` > 0 it is a first-order lag toward the commanded wheel angle,
``β̇_i = wrap(β_cmd,i − β_i) / lag``. Either way the rate is clipped to
``limits.steering_rate``. The time constant is the realism option
``simulation.realism.steering_lag``; the default 0 keeps the nominal plant.

Compensation (:meth:`SteeringServo.lead`): the supervisor wants each wheel at
a target angle at the end of the hold of length ``dt``. A constant command
``c`` held over the hold moves the lagged servo from ``β`` to
``c + (β − c) e^{−dt/lag}``; the command that ends the hold at the target is
``c = β + (target − β) / (1 − e^{−dt/lag})`` (the exact inverse of the
zero-order-hold discretization of the lag). Below the rate limit the lagged
servo then meets every target the ideal one meets, tick by tick, so every mode's
steering is compensated in one place (:meth:`hybrid.supervisor.Supervisor.step`).
The lead is capped at ±π/2 from ``β`` (within the servo's wrap).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["SteeringServo"]

_PI, _TWO_PI, _HALF_PI = math.pi, 2.0 * math.pi, 0.5 * math.pi


class SteeringServo:
    """A first-order steering servo with a rate limit (plain floats, the tick path).

    Parameters
    ----------
    lag : float
        Time constant (s), 0 for the ideal (rate-commanded) servo.
    rate_limit : float
        Largest steering rate (rad/s); ``inf`` for none.
    """

    __slots__ = ("lag", "rate_limit")

    def __init__(self, lag: float = 0.0, rate_limit: float = math.inf) -> None:
        if not (math.isfinite(lag) and lag >= 0.0):
            raise ValueError(f"SteeringServo: lag must be a non-negative finite number (s), found {lag!r}")
        self.lag, self.rate_limit = float(lag), float(rate_limit)

    def rates(self, beta: Sequence[float], rates: Sequence[float], angles: Sequence[float]) -> list[float]:
        """Realized steering rates (rad/s) at wheel angles ``beta``.

        Parameters
        ----------
        beta : sequence of 4 floats
            Present wheel angles.
        rates, angles : sequence of 4 floats
            Commanded steering rates (read by the ideal servo) and wheel angles (by the lagged one).
        """
        lag = self.lag
        if lag > 0.0:
            rates = [((a - b + _PI) % _TWO_PI - _PI) / lag for a, b in zip(angles, beta)]
        top = self.rate_limit
        if top == math.inf:
            return list(rates)
        return [top if r > top else -top if r < -top else r for r in rates]

    def lead_gain(self, dt: float) -> float:
        """``1 / (1 − e^{−dt/lag})``: the lead on the step of an angle command over a hold of ``dt``; 1 when ideal."""
        return 1.0 if self.lag == 0.0 else 1.0 / -math.expm1(-dt / self.lag)

    def lead(self, beta: Sequence[float], targets: Sequence[float], gain: float) -> list[float]:
        """The angle commands that bring the lagged servo from ``beta`` to ``targets`` in one hold.

        ``gain`` is :meth:`lead_gain` of the hold; each step ``target − β`` (wrapped to
        (−π, π]) is multiplied by it and capped at ±π/2.
        """
        out = []
        for b, target in zip(beta, targets):
            step = (target - b + _PI) % _TWO_PI - _PI
            step *= gain
            out.append(b + (_HALF_PI if step > _HALF_PI else -_HALF_PI if step < -_HALF_PI else step))
        return out
