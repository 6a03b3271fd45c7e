"""The Rest super-mode's controllers: start from rest (q0) and stop at a waypoint (q4).

Both reuse the cross-driving law (:func:`hybrid.cross_driving.translation_law`)
with the mode's own design on ``(x, y)``, as the seed does (§2.4), but with
their own reference, a :class:`hybrid.mode_reference.ModeReference` (the
verifier reads the same statement):

* **q0, start** (kind ``start``). At entry the wheels are parallel (the
  ``start`` guard checks ``beta_spread``); the reference is the straight line
  from the entry position along the wheels, ``p0 + d v_ref (t - t0)``, with
  velocity ``d v_ref``. The seed asks for ``eta_ref = 2 n``; Σ/η degenerate
  for cross driving, so we use the speed analogue ``v_ref = f n l12`` with
  ``f = settings.eta_ref_factor`` (default 2), ``n`` the spec parameter ``n``
  and ``l12`` the distance between wheels 1 and 2: the speed of a pair-(1, 2)
  motion at driving rate ``f n`` with the wheels straight. The sign of ``d``
  (wheel planes are defined modulo π) points toward the next motion.
* **q4, stop** (kind ``stop``). The reference is the hold point with
  ``xi_dot_ref = 0``: on entry by a transition, the waypoint where the
  reference comes to rest (a step in the reference, as in the seed's Fig. 5);
  on reset, the present position. Once slower than ``settings.align_speed``
  and within ``settings.align_position_tol`` of the hold point, with a
  further start planned, the robot brakes to rest (time constant
  ``settings.align_time``) and turns all wheels
  parallel toward the next motion, so that the ``start`` guard
  (``beta_spread <= parallel_tol``) can hold (rule:
  :func:`hybrid.mode_reference.stop_aligns`).

The next motion's direction: toward the pose where the reference next starts
if the robot is farther than ``settings.approach_tol`` from it, else along
the reference's first motion after that start.
"""

from __future__ import annotations

import math

import numpy as np

from hybrid.control_law import ControlOutput, error_values, field_velocity, gain_times
from hybrid.cross_driving import XY, TranslationController
from hybrid.mode_reference import (ModeReference, RestSettings, align_command, next_motion_direction,
                                   start_line, start_speed, stop_aligns)

__all__ = ["StartController", "StopController"]


class _RestController(TranslationController):
    """Shared by q0 and q4: the mode's :class:`RestSettings`, and the error against its own
    :class:`ModeReference`."""

    def __init__(self, mode, robot, spec) -> None:
        super().__init__(mode, robot, spec)
        self.rest = RestSettings.of(mode, spec)

    def error(self, t, measurement, reference, memory: ModeReference):
        """The error state on ``(x, y)`` against the memory's reference (its heading is not used)."""
        return np.array(self._error(t, measurement, memory))

    @staticmethod
    def _error(t, measurement, memory: ModeReference) -> list[float]:
        """:meth:`error` as a list of floats (the tick path)."""
        v, ref = measurement.values, memory.values(t)
        return error_values(XY, v[0:3], field_velocity(v), ref[0:3], ref[3:6])


class StartController(_RestController):
    """Controller kind ``start`` (mode q0).

    Parameters
    ----------
    mode : automata.model.Mode
        Design on ``[x, y]``; settings ``eta_ref_factor`` (default 2),
        ``approach_tol`` (m, default 0.1; read, like every :class:`RestSettings`
        key, by :meth:`RestSettings.of`), ``speed_floor``, ``omega_gain``.
    robot : hybrid.robot.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        Must define the parameter ``n``.
    """

    def __init__(self, mode, robot, spec) -> None:
        super().__init__(mode, robot, spec)
        self.speed = start_speed(robot, spec, mode)

    def enter(self, t, measurement, reference, *, initial: bool = False) -> ModeReference:
        """Fix the reference line along the wheels, pointing toward the next motion."""
        toward = next_motion_direction(measurement.pose, reference, self.rest.approach_tol)
        if toward is None:
            toward = reference.velocity[:2]
        return start_line(measurement.pose, measurement.beta, toward, t, self.speed)

    def command(self, t, measurement, reference, memory: ModeReference) -> ControlOutput:
        """Track the line with the cross-driving law."""
        x = self._error(t, measurement, memory)
        return self.realize(measurement, gain_times(self._gain_rows, x), x)


class StopController(_RestController):
    """Controller kind ``stop`` (mode q4).

    Parameters
    ----------
    mode : automata.model.Mode
        Design on ``[x, y]``; settings ``align_speed`` (m/s, default 0.01),
        ``align_position_tol`` (m, default 0.002),
        ``align_time`` (s, default 0.1: time constant of the wheel alignment),
        ``approach_tol`` (m, default 0.1), ``speed_floor``, ``omega_gain``.
    robot, spec
        As for :class:`StartController` (``spec`` for located errors).
    """

    def enter(self, t, measurement, reference, *, initial: bool = False) -> ModeReference:
        """The hold point: the present position on reset, else where the reference comes to rest."""
        return ModeReference.hold(measurement.pose if initial or reference.rest_pose is None
                                  else reference.rest_pose)

    def command(self, t, measurement, reference, memory: ModeReference) -> ControlOutput:
        """Brake toward the hold point; at rest, align the wheels for the next start."""
        x = self._error(t, measurement, memory)
        direction = next_motion_direction(measurement.pose, reference, self.rest.approach_tol)
        if stop_aligns(measurement.variables["speed"], direction, self.rest,
                       position_error=math.hypot(x[0], x[1])):
            twist_rate, rates = align_command(measurement.pose, measurement.beta, measurement.twist, direction,
                                              self.rest)
            return ControlOutput(twist_rate, rates, x, 0.0, follow_twist=False)
        return self.realize(measurement, gain_times(self._gain_rows, x), x)
