"""What a campaign may perturb, the range of each option, and how a value is put into a run.

A perturbation names one option by a dotted path:

* ``realism.mass_mismatch`` (greater than −1), ``realism.steering_lag``,
  ``realism.slip``, ``realism.sensor_noise.position``,
  ``realism.sensor_noise.heading`` (non-negative), ``realism.slip_interval``
  (positive) — the plant's :class:`hybrid.plant.realism.Realism` options (the
  spec's ``simulation.realism``);
* ``limits.steering_rate``, ``limits.wheel_speed``, ``limits.drive_torque``,
  ``limits.wheel_angle_step`` (positive) — the robot's actuator limits
  (``robot.limits``);
* ``control_rate`` (positive, Hz) — ``simulation.control_rate``;
* ``modes.<mode>.settings.<key>`` — a controller setting of a mode (checked as the
  spec's own, by its kind's settings class: :func:`hybrid.settings.mode_override`),
  and ``modes.<mode>.min_dwell`` (non-negative);
* ``initial.x``, ``initial.y`` (m), ``initial.heading`` (rad) — offsets added to
  the trajectory's start pose (the robot still starts at rest, wheels aligned).

The realism ``seed`` is not an option: every run draws its own (see
:mod:`hybrid.campaign.sampling`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Any

from hybrid.robot.settings import limit
from hybrid.settings import control_rate, mode_override, settings_of, with_settings

__all__ = ["Target", "target", "apply", "validate", "TARGETS"]


@dataclass(frozen=True)
class Target:
    """One perturbable option and its range.

    Parameters
    ----------
    name : str
        The dotted path (``realism.slip``).
    low, high : float
        The range of the option.
    open_low : bool
        ``low`` itself is outside the range (a positive number: ``low = 0``, open).
    """

    name: str
    low: float = -math.inf
    high: float = math.inf
    open_low: bool = False

    def admits(self, value: float) -> bool:
        """Whether ``value`` lies in the option's range."""
        above = value > self.low if self.open_low else value >= self.low
        return above and value <= self.high

    def describe(self) -> str:
        """The range in interval notation (``(0, inf)``)."""
        return f"{'(' if self.open_low else '['}{self.low:g}, {self.high:g}{']' if math.isfinite(self.high) else ')'}"


_NONNEG: dict[str, Any] = {"low": 0.0}
_POSITIVE: dict[str, Any] = {"low": 0.0, "open_low": True}
_FIXED: dict[str, dict[str, Any]] = {
    "realism.mass_mismatch": {"low": -1.0, "open_low": True},
    "realism.steering_lag": _NONNEG,
    "realism.slip": _NONNEG,
    "realism.slip_interval": _POSITIVE,
    "realism.sensor_noise.position": _NONNEG,
    "realism.sensor_noise.heading": _NONNEG,
    "limits.steering_rate": _POSITIVE,
    "limits.wheel_speed": _POSITIVE,
    "limits.drive_torque": _POSITIVE,
    "limits.wheel_angle_step": _POSITIVE,
    "control_rate": _POSITIVE,
    "initial.x": {},
    "initial.y": {},
    "initial.heading": {},
}
#: The fixed options (mode options are matched by pattern in :func:`target`).
TARGETS = {name: Target(name, **kw) for name, kw in _FIXED.items()}


def target(name: str, spec) -> Target | None:
    """The option ``name`` of ``spec``, or None when there is no such option.

    Parameters
    ----------
    name : str
        A dotted path of the module notes.
    spec : automata.model.Spec
        Its modes decide which ``modes.<mode>...`` names exist.
    """
    if name in TARGETS:
        return TARGETS[name]
    parts = name.split(".")
    if len(parts) >= 3 and parts[0] == "modes" and parts[1] in spec.automaton.modes:
        if len(parts) == 3 and parts[2] == "min_dwell":
            return Target(name, **_NONNEG)
        if len(parts) == 4 and parts[2] == "settings" and parts[3].isidentifier():
            return Target(name)
    return None


def apply(spec, plan, values) -> tuple[Any, Any]:
    """The spec and plan of one run: ``values`` (option name to number) put into their typed settings.

    The robot's limits, the realism, the control rate and the modes' controller settings
    are replaced in the spec's :class:`~hybrid.settings.Settings` (each value checked as the
    spec's own is), a mode's ``min_dwell`` in its automaton.

    Parameters
    ----------
    spec : automata.model.Spec
    plan : hybrid.plan.trajectory.TrajectoryPlan
    values : mapping of str to float
        Options of :func:`target` (unknown names raise ``KeyError``).

    Returns
    -------
    (Spec, TrajectoryPlan)
        New objects (the inputs are not changed); those without any value are
        returned as they are.

    Raises
    ------
    SpecError
        A value the spec's section would refuse, located at its key there.
    """
    if not values:
        return spec, plan
    settings = settings_of(spec)
    realism: dict[str, float] = {}
    limits: dict[str, float] = {}
    rate = settings.simulation.control_rate
    modes = dict(spec.automaton.modes)
    mode_settings: dict[str, dict[str, float]] = {}
    pose = list(plan.start_pose)
    for name, value in values.items():
        head, _, rest = name.partition(".")
        if name.startswith("realism.sensor_noise."):
            realism[f"{name.rsplit('.', 1)[1]}_noise"] = value
        elif head == "realism":
            realism[rest] = value
        elif head == "limits":
            limits[rest] = limit(rest, value, spec.where)
        elif name == "control_rate":
            rate = control_rate(value, spec.where)
        elif head == "initial":
            pose[("x", "y", "heading").index(rest)] += value
        elif head == "modes":
            mode, _, option = rest.partition(".")
            if option == "min_dwell":
                modes[mode] = replace(modes[mode], min_dwell=float(value))
            else:
                mode_settings.setdefault(mode, {})[option.split(".", 1)[1]] = value
        else:
            raise KeyError(name)
    robot, simulation = settings.robot, settings.simulation
    if limits:
        robot = replace(robot, limits=replace(robot.limits, **limits))
    simulation = replace(simulation, realism=simulation.realism.replaced(realism, spec.where), control_rate=rate)
    typed_modes = dict(settings.modes)
    for mode, changes in mode_settings.items():
        typed_modes[mode] = mode_override(spec, mode, changes)
    automaton = replace(spec.automaton, modes=MappingProxyType(modes))
    spec = with_settings(replace(spec, automaton=automaton),
                         replace(settings, robot=robot, simulation=simulation, modes=MappingProxyType(typed_modes)))
    if pose != list(plan.start_pose):
        plan = replace(plan, start_pose=tuple(pose))
    return spec, plan


def validate(campaign, spec, plans) -> None:
    """Try every value a campaign can give each option (grid values, range bounds, corners) before any run.

    Each is written into the spec and plans (:func:`apply`) and the run's parts
    are built — realism, robot, supervisor, simulation settings — as
    :func:`hybrid.sim.simulator.simulate` builds them.

    Raises
    ------
    CampaignError
        Located at the campaign's option or corner, with the runtime's message.
    """
    from automata.errors import HybridctlError
    from hybrid.errors import CampaignError

    probes = []
    for dist in campaign.perturbations:
        path = f"perturbations.{dist.name}.{dist.kind}"
        values = dist.values if dist.kind == "grid" else sorted({v for v in (dist.low, dist.high, dist.mean)
                                                                 if math.isfinite(v)})
        probes += [({dist.name: v}, path) for v in values]
    probes += [(dict(corner), f"corners[{k}]") for k, corner in enumerate(campaign.corners)]
    for values, path in probes:
        for plan in plans:
            try:
                _build(*apply(spec, plan, values), campaign.plant, campaign.duration)
            except HybridctlError as exc:
                shown = ", ".join(f"{k} = {v!r}" for k, v in values.items())
                raise CampaignError(f"{shown} is refused: {exc}", where=campaign.where(path)) from None


def _build(spec, plan, plant: str | None, duration: float | None) -> None:
    from hybrid.supervisor import Supervisor

    simulation = settings_of(spec).simulation.for_run(plant=plant, duration=duration)
    Supervisor(spec, torques=simulation.plant == "dynamic")
