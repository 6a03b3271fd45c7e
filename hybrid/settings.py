"""The front door of a spec's runtime settings: ``robot``, ``simulation`` and every mode's ``settings``, parsed once.

:func:`settings_of` is the one reader of those raw sections of a loaded
:class:`~automata.model.Spec`: it validates them (located errors saying what was found
and what was expected) into frozen typed objects, cached per spec object —
:class:`Settings` of the :class:`~hybrid.robot.model.Robot` (geometry, masses,
:class:`~hybrid.robot.settings.Limits`), the :class:`SimulationSettings` (plant,
duration, control rate, trajectory name, tolerances, :class:`~hybrid.plant.realism.Realism`)
and each mode's controller settings, an object of its kind's
:class:`~hybrid.control.settings.KindSettings` class (:mod:`hybrid.control.kinds`).
The supervisor, the loop, the simulator, the verifier, the campaigns and the CLI read
the typed fields; a campaign's run gets its overrides with :func:`dataclasses.replace`,
:func:`mode_override` and :func:`with_settings`. ``tests/test_spec_schema.py`` holds
``specs/spec.schema.json`` equal to these types.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

from automata.errors import SpecError
from hybrid.control.kinds import kind_of
from hybrid.control.settings import KindSettings
from hybrid.errors import SimulationError
from hybrid.outcome import BRANICKY_TOLERANCE, GOAL_TOLERANCE
from hybrid.plant.models import PLANTS, is_plant
from hybrid.plant.realism import Realism
from hybrid.robot.model import Robot
from hybrid.robot.settings import check_keys, is_finite_number

__all__ = ["Settings", "SimulationSettings", "settings_of", "with_settings", "mode_override", "control_rate",
           "SIMULATION_KEYS"]

#: The keys of the ``simulation`` section.
SIMULATION_KEYS = ("control_rate", "plant", "duration", "trajectory", "realism", "goal_tolerance",
                   "branicky_tolerance")


def _default_goal() -> Mapping[str, float]:
    return MappingProxyType(dict(GOAL_TOLERANCE))


@dataclass(frozen=True)
class SimulationSettings:
    """The ``simulation`` section, validated (frozen).

    Parameters
    ----------
    plant : str
        The plant of a run, a name of :data:`hybrid.plant.models.PLANTS`.
    duration : float
        Upper bound of a run's simulated time (s), positive.
    control_rate : float
        The supervisor's tick rate (Hz), positive.
    trajectory : str
        The name of the embedded trajectory a run tracks when none is given.
    goal_tolerance : mapping of str to float
        Final ``position`` (m) and ``heading`` (rad) error a completed run may keep.
    branicky_tolerance : float
        Rise of ``V_j`` within a visit that the simulator's Branicky diagnostic forgives (units of
        ``V``), non-negative; the verifier derives its tolerance per visit from the certificate.
    realism : Realism
        The plant's imperfections.
    """

    plant: str = "kinematic"
    duration: float = 60.0
    control_rate: float = 50.0
    trajectory: str = "default"
    goal_tolerance: Mapping[str, float] = field(default_factory=_default_goal)
    branicky_tolerance: float = BRANICKY_TOLERANCE
    realism: Realism = field(default_factory=Realism)

    @property
    def control_period(self) -> float:
        """``dt = 1 / control_rate`` (s): the supervisor's tick."""
        return 1.0 / self.control_rate

    def for_run(self, *, plant: str | None = None, duration: float | None = None) -> SimulationSettings:
        """These settings with a run's own plant and duration bound (options of a command).

        Raises
        ------
        SimulationError
            An unknown plant (located at ``--plant``) or a non-positive duration (at ``duration``).
        """
        if plant is not None and not is_plant(plant):
            raise SimulationError(f"unknown plant {plant!r}; expected one of {sorted(PLANTS)}", where="--plant")
        if duration is not None:
            duration = _positive(duration, "duration", "duration")
        return replace(self, plant=plant or self.plant, duration=self.duration if duration is None else duration)


@dataclass(frozen=True)
class Settings:
    """A spec's runtime settings (frozen): the robot, the simulation and the modes' controller settings.

    Parameters
    ----------
    robot : Robot
        The ``robot`` section: geometry, masses and actuator limits.
    simulation : SimulationSettings
        The ``simulation`` section.
    modes : mapping of str to KindSettings
        Mode name to its ``settings``, an object of its kind's class (:attr:`hybrid.control.kinds.Kind.settings`).
    """

    robot: Robot
    simulation: SimulationSettings
    modes: Mapping[str, KindSettings]


#: id of a spec -> its settings, dropped with the spec
_CACHE: dict[int, Settings] = {}


def settings_of(spec: Any) -> Settings:
    """The validated settings of a loaded spec (parsed on first use, then cached for that spec object).

    Raises
    ------
    SpecError
        An unknown key, a value of the wrong type, sign or range, coinciding wheels, an unknown
        controller kind or a certified kind without a design — located.
    SimulationError
        An unknown plant or a non-positive duration, located at the spec key.
    """
    found = _CACHE.get(id(spec))
    if found is None:
        found = Settings(robot=Robot.from_spec(spec.robot, spec.where), simulation=_simulation(spec),
                         modes=_modes(spec))
        _remember(spec, found)
    return found


def mode_override(spec: Any, mode: str, changes: Mapping[str, Any]) -> KindSettings:
    """The typed settings of ``mode`` with raw ``changes`` (setting name to value) checked into them.

    Raises
    ------
    SpecError
        An unknown setting of the mode's kind or a value it refuses, located at
        ``modes.<mode>.settings.<key>``.
    """
    return settings_of(spec).modes[mode].replaced(changes, spec.automaton.modes[mode].controller,
                                                  _setting_where(spec, mode))


def _setting_where(spec: Any, mode: str) -> Callable[[str], str]:
    return lambda key: spec.where(f"modes.{mode}.settings.{key}")


def _modes(spec: Any) -> Mapping[str, KindSettings]:
    out = {}
    for name, mode in spec.automaton.modes.items():
        out[name] = kind_of(mode, spec).settings.parse(mode.settings, mode.controller, _setting_where(spec, name))
    return MappingProxyType(out)


def with_settings(spec: Any, settings: Settings) -> Any:
    """A copy of ``spec`` whose :func:`settings_of` is ``settings`` (a campaign run's overrides)."""
    copy = replace(spec)
    _remember(copy, settings)
    return copy


def _remember(spec: Any, settings: Settings) -> None:
    if id(spec) not in _CACHE:
        weakref.finalize(spec, _CACHE.pop, id(spec), None)
    _CACHE[id(spec)] = settings


def control_rate(value: Any, where: Callable[[str], str]) -> float:
    """``simulation.control_rate`` (Hz): a positive finite number.

    Raises
    ------
    SpecError
        Located with ``where`` at ``simulation.control_rate``.
    """
    if not (is_finite_number(value) and value > 0):
        raise SpecError(f"control_rate: found {value!r}, expected a positive number (Hz)",
                        where=where("simulation.control_rate"))
    return float(value)


def _positive(value: Any, name: str, where: str) -> float:
    if not (is_finite_number(value) and value > 0):
        raise SimulationError(f"{name}: found {value!r}, expected a positive number", where=where)
    return float(value)


def _simulation(spec: Any) -> SimulationSettings:
    section, where = spec.simulation, spec.where
    check_keys(section, SIMULATION_KEYS, "simulation", where)
    plant = section.get("plant", "kinematic")
    if not is_plant(plant):
        raise SimulationError(f"unknown plant {plant!r}; expected one of {sorted(PLANTS)}",
                              where=where("simulation.plant"))
    duration = _positive(section.get("duration", 60.0), "duration", where("simulation.duration"))
    realism = Realism.from_spec(section.get("realism"), where)
    goal = _goal_tolerance(section.get("goal_tolerance"), where)
    branicky = section.get("branicky_tolerance", BRANICKY_TOLERANCE)
    if not (is_finite_number(branicky) and branicky >= 0):
        raise SpecError(f"branicky_tolerance: found {branicky!r}, expected a non-negative number (units of V)",
                        where=where("simulation.branicky_tolerance"))
    return SimulationSettings(plant=plant, duration=duration,
                              control_rate=control_rate(section.get("control_rate", 50.0), where),
                              trajectory=section.get("trajectory", "default"), goal_tolerance=goal,
                              branicky_tolerance=float(branicky), realism=realism)


def _goal_tolerance(given: Any, where: Callable[[str], str]) -> Mapping[str, float]:
    if given is None:
        return _default_goal()
    if not isinstance(given, Mapping):
        raise SpecError(f"goal_tolerance: found {given!r}, expected a mapping {{position: m, heading: rad}}",
                        where=where("simulation.goal_tolerance"))
    out = dict(GOAL_TOLERANCE)
    for key, value in given.items():
        located = where(f"simulation.goal_tolerance.{key}")
        if key not in GOAL_TOLERANCE:
            raise SpecError(f"unknown goal_tolerance key {key!r}; expected one of {sorted(GOAL_TOLERANCE)}",
                            where=located)
        if not (is_finite_number(value) and value > 0):
            raise SpecError(f"goal_tolerance.{key}: found {value!r}, expected a positive number", where=located)
        out[key] = float(value)
    return MappingProxyType(out)
