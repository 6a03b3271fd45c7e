"""The Rest super-mode's controllers: start from rest (q0) and stop at a waypoint (q4).

Both track their own reference, a :class:`hybrid.control.mode_reference.ModeReference`
(the verifier reads the same statement), on the whole posture ``(x, y,
theta)`` with the holonomic law of :mod:`hybrid.control.holonomic`: feed-forward of
the reference's acceleration plus the mode's design ``K`` on the error, so
that on the nominal plant the error follows the design's linear model
``x_dot = (A - B K) x`` — the model the mode's certificate is built from.

* **q0, start** (kind ``start``). At entry the wheels are parallel (the
  ``start`` guard checks ``beta_spread``). On the reference (within
  ``settings.approach_tol`` of where it starts), q0 tracks the trajectory
  itself as it leaves rest (zero speed and acceleration at the start, the
  plan's startup phase), with no step. Off it (the seed's scenario, 1 m
  off the line), the start line from the entry pose along the wheels, its
  speed rising smoothly from rest to ``v0 = f n l12`` (the seed's
  ``eta_ref = 2 n``, :func:`hybrid.control.mode_reference.start_speed`) over
  ``settings.start_ramp``; the sign of its direction (wheel planes are
  defined modulo π) points toward the next motion.
* **q4, stop** (kind ``stop``). On entry by a transition, the trajectory as
  it decelerates into the waypoint where it comes to rest, and that rest
  pose (heading included) once the planner starts the next motion; on
  reset, the present pose. Once slower than ``settings.align_speed`` and
  within ``settings.align_position_tol`` and ``settings.align_heading_tol``
  of its reference, with a further
  start planned, the robot brakes to rest (time constant
  ``settings.align_time``) and turns all wheels parallel toward the next
  motion, so that the ``start`` guard (``beta_spread <= parallel_tol``) can
  hold (rule: :func:`hybrid.control.mode_reference.stop_aligns`).

The next motion's direction: toward the pose where the reference next starts
if the robot is farther than ``settings.approach_tol`` from it, else along
the reference's first motion after that start.
"""

from __future__ import annotations

import math

import numpy as np

from hybrid.control.holonomic import HolonomicLaw
from hybrid.control.law import ControlOutput, posture_error
from hybrid.control.mode_reference import (
    ModeReference,
    RestSettings,
    StartSettings,
    StopSettings,
    align_command,
    alignment_error,
    next_motion_direction,
    start_line,
    start_speed,
    stop_aligns,
)

__all__ = ["StartController", "StopController"]

_TRAJECTORY = ModeReference("trajectory")


class _RestController(HolonomicLaw):
    """Shared by q0 and q4: the mode's :class:`RestSettings`, and the error against its own
    :class:`ModeReference`."""

    def __init__(self, mode, robot, spec, settings: RestSettings) -> None:
        super().__init__(mode, robot, spec, settings)
        self.rest = settings

    def error(self, t, measurement, reference, memory: ModeReference):
        """The error state on ``(x, y, theta)`` against the memory's reference."""
        return np.array(posture_error(measurement.values, memory.values(t, reference.values)))


class StartController(_RestController):
    """Controller kind ``start`` (mode q0).

    Parameters
    ----------
    mode : automata.model.Mode
        Design on ``[x, y, theta]``.
    robot : hybrid.robot.model.Robot
        The controller's model of the robot.
    spec : automata.model.Spec
        Must define the parameter ``n``.
    settings : StartSettings
        ``eta_ref_factor``, ``approach_tol``, ``start_ramp``, ``speed_floor``.
    """

    rest: StartSettings

    def __init__(self, mode, robot, spec, settings: StartSettings) -> None:
        super().__init__(mode, robot, spec, settings)
        self.speed = start_speed(robot, spec, settings)

    def enter(self, t, measurement, reference, *, initial: bool = False) -> ModeReference:
        """The trajectory when the robot is where it starts, else the start line along the wheels."""
        pose, start = measurement.pose, reference.start_pose
        if start is not None and math.hypot(start[0] - pose[0], start[1] - pose[1]) <= self.rest.approach_tol:
            return _TRAJECTORY
        toward = next_motion_direction(pose, reference, self.rest.approach_tol)
        if toward is None:
            toward = reference.velocity[:2]
        return start_line(pose, measurement.beta, toward, t, self.speed, self.rest.start_ramp)

    def command(self, t, measurement, reference, memory: ModeReference) -> ControlOutput:
        """Track the start reference."""
        ref = memory.values(t, reference.values)
        values = measurement.values
        return self.law(values, ref, posture_error(values, ref))


class StopController(_RestController):
    """Controller kind ``stop`` (mode q4).

    Parameters
    ----------
    mode : automata.model.Mode
        Design on ``[x, y, theta]``.
    robot, spec
        As for :class:`StartController` (``spec`` for located errors).
    settings : StopSettings
        The alignment's (``align_speed``, ``align_position_tol``, ``align_heading_tol``,
        ``align_time``, ``align_wheel_tol``), ``approach_tol``, ``speed_floor``.
    """

    rest: StopSettings

    def enter(self, t, measurement, reference, *, initial: bool = False) -> ModeReference:
        """Into the rest pose along the trajectory until the next start; on reset, the present pose."""
        if initial or reference.rest_pose is None:
            return ModeReference.hold(measurement.pose)
        until = math.inf if reference.start_time is None else reference.start_time
        return ModeReference.hold(reference.rest_pose, until)

    def command(self, t, measurement, reference, memory: ModeReference) -> ControlOutput:
        """Track into the hold pose; at rest, align the wheels for the next start."""
        ref = memory.values(t, reference.values)
        v = measurement.values                   # floats: no arrays of the pose and the wheels on the tick path
        x = posture_error(v, ref)
        direction = next_motion_direction(v[0:3], reference, self.rest.approach_tol)
        wheels = 0.0 if direction is None else alignment_error(v[0:3], v[3:7], direction)
        if stop_aligns(measurement.variables["speed"], direction, self.rest,
                       position_error=math.hypot(x[0], x[1]), heading_error=x[2], wheel_error=wheels):
            twist_rate, rates = align_command(measurement.pose, measurement.beta, measurement.twist, direction,
                                              self.rest)
            return ControlOutput(twist_rate, rates, x, 0.0, follow_twist=False)
        return self.law(v, ref, x)
