"""The controller kinds a mode may name: one registry, read by the supervisor and the verifier.

Each kind is a controller class (built as ``kind(mode, robot, spec)``; see
:mod:`hybrid.supervisor`) and two facts about it:

* ``certified`` -- the kind realizes its mode's linear design exactly on the
  nominal plant, so the design's Lyapunov certificate applies (the verifier
  uses it); kinds without a linear error design (the geometric baselines) are
  "no certificate": their mode needs no ``design``, ``V = 0`` is reported
  there, and the verifier answers UNKNOWN for a plan that visits them;
* ``completes`` -- a run may end in this mode once the reference is over and
  the robot is at rest (the stop mode of a supervisor, a mode-free tracker).

=====================  ===========  =====================================================
kind                   certificate  what
=====================  ===========  =====================================================
``start``              yes          q0: start from rest along the wheels (:mod:`hybrid.control.rest`)
``feedback_linearization`` yes      q1/q2: Σ/η tracking of one wheel pair (:mod:`hybrid.control.tracking`)
``cross_driving``      yes          q3: parallel wheels, heading held (:mod:`hybrid.control.cross_driving`)
``stop``               yes          q4: stop at a waypoint (:mod:`hybrid.control.rest`)
``spot_turn``          yes          turn on the spot, heading PD (:mod:`hybrid.control.spot_turn`)
``icr_master_slave``   yes          seed 001's master wheel and ICR (:mod:`hybrid.control.master_slave`)
``swerve``             yes          mode-free swerve tracker (:mod:`hybrid.control.swerve`)
``pure_pursuit``       no           seed 000's pure pursuit (:mod:`hybrid.control.guidance`)
``l1``                 no           L1 guidance (:mod:`hybrid.control.guidance`)
=====================  ===========  =====================================================
"""

from __future__ import annotations

from dataclasses import dataclass

from automata.errors import SpecError
from hybrid.control.cross_driving import CrossDrivingController
from hybrid.control.guidance import L1Controller, PurePursuitController
from hybrid.control.master_slave import MasterSlaveController
from hybrid.control.rest import StartController, StopController
from hybrid.control.spot_turn import SpotTurnController
from hybrid.control.swerve import SwerveController
from hybrid.control.tracking import TrackingController

__all__ = ["Kind", "KINDS", "kind_of", "certified", "BASELINES"]


@dataclass(frozen=True)
class Kind:
    """A controller kind: its class and what the rest of the toolkit may assume of it."""

    name: str
    controller: type
    certified: bool = True
    completes: bool = False


KINDS = {k.name: k for k in (
    Kind("start", StartController),
    Kind("feedback_linearization", TrackingController),
    Kind("cross_driving", CrossDrivingController),
    Kind("stop", StopController, completes=True),
    Kind("spot_turn", SpotTurnController),
    Kind("icr_master_slave", MasterSlaveController, completes=True),
    Kind("swerve", SwerveController, completes=True),
    Kind("pure_pursuit", PurePursuitController, certified=False, completes=True),
    Kind("l1", L1Controller, certified=False, completes=True),
)}

#: The kinds that track a whole trajectory as a single mode (``hybridctl compare``'s baselines).
BASELINES = ("swerve", "icr_master_slave", "pure_pursuit", "l1")


def kind_of(mode, spec) -> Kind:
    """The :class:`Kind` a mode names.

    Raises
    ------
    SpecError
        An unknown kind, or a certified kind without a design (located at the mode).
    """
    kind = KINDS.get(mode.controller)
    if kind is None:
        raise SpecError(f"unknown controller kind {mode.controller!r}; expected one of {sorted(KINDS)}",
                        where=spec.where(f"modes.{mode.name}.controller"))
    if kind.certified and mode.design is None:
        raise SpecError(f"controller {mode.controller!r}: found no linear design; expected one (poles or lqr)",
                        where=spec.where(f"modes.{mode.name}"))
    return kind


def certified(mode) -> bool:
    """Whether the mode's kind has a Lyapunov certificate (its design); False for unknown kinds."""
    kind = KINDS.get(mode.controller)
    return kind is not None and kind.certified and mode.design is not None
