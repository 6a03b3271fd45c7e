"""The controller kinds a mode may name: one registry, read by the supervisor and the verifier.

Each kind is a controller class (built as ``controller(mode, robot, spec, settings)``; see
:mod:`hybrid.supervisor`), the frozen class of its mode's ``settings`` (a
:class:`~hybrid.control.settings.KindSettings`, declared next to the controller and parsed
once by the front door, :func:`hybrid.settings.settings_of`) and two facts about it:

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
from hybrid.control.cross_driving import CrossDrivingController, CrossDrivingSettings
from hybrid.control.guidance import L1Controller, L1Settings, PurePursuitController, PurePursuitSettings
from hybrid.control.master_slave import MasterSlaveController, MasterSlaveSettings
from hybrid.control.mode_reference import StartSettings, StopSettings
from hybrid.control.rest import StartController, StopController
from hybrid.control.settings import KindSettings
from hybrid.control.spot_turn import SpotTurnController, SpotTurnSettings
from hybrid.control.swerve import SwerveController, SwerveSettings
from hybrid.control.tracking import TrackingController, TrackingSettings

__all__ = ["Kind", "KINDS", "kind_of", "certified", "BASELINES"]


@dataclass(frozen=True)
class Kind:
    """A controller kind: its class, the class of its settings and what the rest of the toolkit may assume of it."""

    name: str
    controller: type
    settings: type[KindSettings]
    certified: bool = True
    completes: bool = False


KINDS = {k.name: k for k in (
    Kind("start", StartController, StartSettings),
    Kind("feedback_linearization", TrackingController, TrackingSettings),
    Kind("cross_driving", CrossDrivingController, CrossDrivingSettings),
    Kind("stop", StopController, StopSettings, completes=True),
    Kind("spot_turn", SpotTurnController, SpotTurnSettings),
    Kind("icr_master_slave", MasterSlaveController, MasterSlaveSettings, completes=True),
    Kind("swerve", SwerveController, SwerveSettings, completes=True),
    Kind("pure_pursuit", PurePursuitController, PurePursuitSettings, certified=False, completes=True),
    Kind("l1", L1Controller, L1Settings, certified=False, completes=True),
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
