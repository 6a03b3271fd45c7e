"""Hypothesis strategies for the settings of every input kind, through every loader.

Each property draws a shipped input with some of its numbers, strings and
lists replaced by hostile values (NaN, infinities, 1e308, subnormals, huge
integers, wrong types, empty and long strings), loads it with the library's
own loader and what reads it next (the runtime's parsers, a short run, a
reference, a wheel set's degrees, a campaign's run plans), and asserts the one
contract: it works, or it raises a project error that is located and says
what was found and what was expected (:func:`tools.fuzz.complete`). Fixed
seeds (``derandomize``): the same examples on every run.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from automata.errors import HybridctlError
from hybrid.plan.reference import Reference
from tools.fuzz import complete

ROOT = Path(__file__).resolve().parent.parent
SPEC = yaml.safe_load((ROOT / "specs" / "field_robot.yaml").read_text(encoding="utf-8"))
CAMPAIGN = yaml.safe_load((ROOT / "specs" / "campaigns" / "margins.yaml").read_text(encoding="utf-8"))
RUN = settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))

#: Numbers at and beyond the edges of every documented range.
EDGES = (0, -1, 1, 0.5, -0.0, 1e-308, 5e-324, 1e308, -1e308, 1e9, 1e-9, 2 ** 63, 10 ** 30, math.pi / 2,
         86_400, 86_401, 10_000, 10_001, math.nan, math.inf, -math.inf)
#: Values a user would write, so that the properties reach the code after the loaders too.
plausible = st.one_of(st.floats(0.01, 10.0), st.floats(-20.0, 20.0), st.integers(0, 10))
numbers = st.one_of(plausible, plausible, plausible, st.sampled_from(EDGES),
                    st.floats(allow_nan=True, allow_infinity=True), st.integers(-(10 ** 40), 10 ** 40))
hostile = st.one_of(numbers, numbers, numbers, st.text(max_size=12), st.booleans(), st.none(),
                    st.lists(numbers, max_size=3), st.dictionaries(st.text(max_size=4), numbers, max_size=2))

# the settings a user tunes: (section path, keys)
SPEC_SETTINGS = {
    ("robot",): ("wheel_radius", "frame_mass", "wheel_mass", "frame_inertia", "wheel_inertia", "kind"),
    ("robot", "limits"): ("steering_rate", "wheel_speed", "drive_torque", "wheel_angle_step"),
    ("simulation",): ("control_rate", "duration", "plant", "trajectory", "branicky_tolerance"),
    ("simulation", "goal_tolerance"): ("position", "heading"),
    ("simulation", "realism"): ("mass_mismatch", "steering_lag", "slip", "seed"),
    ("simulation", "realism", "sensor_noise"): ("position", "heading"),
}
SPEC_PLACES = [(section, key) for section, keys in SPEC_SETTINGS.items() for key in keys]
SPEC_PLACES += [(("robot", "wheels", k), axis) for k in range(4) for axis in ("x", "y")]
SPEC_PLACES += [(("parameters", name), "value") for name, entry in SPEC.get("parameters", {}).items()
                if isinstance(entry, dict)]


def _node(tree, path):
    for key in path:
        tree = tree[key]
    return tree


def _set(tree, section, key, value):
    import copy

    tree = copy.deepcopy(tree)
    node = tree
    for part in section:
        if isinstance(node, dict):
            node = node.setdefault(part, {})
        else:
            node = node[part]
    node[key] = value
    return tree


def _dump(tree) -> str:
    return yaml.safe_dump(tree, sort_keys=False, allow_unicode=True, width=1 << 20)


def _holds(call) -> None:
    """``call()`` works or raises a located project error with found and expected; nothing else."""
    try:
        call()
    except HybridctlError as exc:
        event(f"refused: {type(exc).__name__}")
        assert exc.where, f"unlocated: {exc}"
        assert complete(exc.message), f"incomplete: {exc}"
    else:
        event("accepted")


@RUN
@given(st.lists(st.tuples(st.sampled_from(SPEC_PLACES), hostile), min_size=1, max_size=2))
def test_spec_settings(changes):
    from automata.loader import load_spec
    from hybrid.plan.format import load_trajectory
    from hybrid.sim.simulator import simulate
    from hybridctl.commands.check import _check_runtime

    tree = SPEC
    for (section, key), value in changes:
        tree = _set(tree, section, key, value)
    text = _dump(tree)
    plan = load_trajectory(ROOT / "specs" / "trajectories" / "straight.yaml")

    def run():
        spec = load_spec(text)
        _check_runtime(spec)
        result = simulate(spec, plan, duration=0.3, progress=False)
        assert all(np.isfinite(result.trace[k]).all() for k in ("x", "y", "theta", "vx", "vy", "omega"))
        assert np.isfinite(result.final_pose).all()

    _holds(run)


def _kind_settings(controller: str):
    from hybrid.control.kinds import KINDS

    return KINDS[controller].settings


#: Every mode's controller settings: each key of its kind, and one key no kind has.
MODE_PLACES = [(("modes", name, "settings"), key) for name, mode in SPEC["modes"].items()
               for key in (*_kind_settings(mode["controller"]).keys(), "bogus")]


@RUN
@given(st.lists(st.tuples(st.sampled_from(MODE_PLACES), hostile), min_size=1, max_size=2))
def test_mode_settings(changes):
    """Hostile values in the modes' ``settings``: the front door refuses them located, or a short run works."""
    test_spec_settings.hypothesis.inner_test(changes)


def _admitted(node: dict):
    """The values a setting's JSON Schema admits (:meth:`hybrid.control.settings.KindSettings.schema`)."""
    if "enum" in node:
        return st.sampled_from(node["enum"])
    if node["type"] == "integer":
        return st.integers(node["minimum"], node["maximum"])
    if node["type"] == "array":
        return st.lists(_admitted(node["items"]), min_size=node["minItems"], max_size=node["maxItems"])
    low, high = node.get("minimum", 0.0), node["maximum"]
    return st.one_of(st.floats(low, high, exclude_min="exclusiveMinimum" in node), st.integers(1, int(high)),
                     st.sampled_from([low, high] if "minimum" in node else [high]))


def _typed(name: str):
    schema = _kind_settings(SPEC["modes"][name]["controller"]).schema()["properties"]
    return st.tuples(st.just(name), st.fixed_dictionaries({}, optional={k: _admitted(n) for k, n in schema.items()}))


@RUN
@given(st.sampled_from(sorted(SPEC["modes"])).flatmap(_typed))
def test_typed_mode_settings(drawn):
    """Settings the schema admits: the front door takes each as given, and a short run works or refuses located."""
    from automata.loader import load_spec
    from hybrid.plan.format import load_trajectory
    from hybrid.settings import settings_of
    from hybrid.sim.simulator import simulate

    name, values = drawn
    spec = load_spec(_dump(_set(SPEC, ("modes", name), "settings", values)))
    typed = settings_of(spec).modes[name]
    for key, value in values.items():
        assert getattr(typed, key) == (tuple(value) if isinstance(value, list) else value)
    plan = load_trajectory(ROOT / "specs" / "trajectories" / "straight.yaml")
    _holds(lambda: simulate(spec, plan, duration=0.3, progress=False))


step = st.tuples(st.floats(0.5, 10.0), st.floats(-3.0, 3.0))
waypoint_change = st.tuples(st.integers(0, 5), st.sampled_from(["x", "y", "speed", "stop", "heading", "time"]),
                            st.one_of(hostile, st.sampled_from(["tangent", "tangnet"])))


@RUN
@given(st.lists(step, min_size=1, max_size=5), st.lists(st.floats(0.0, 3.0), min_size=6, max_size=6),
       st.floats(0.1, 2.0), st.lists(waypoint_change, max_size=2),
       st.one_of(st.none(), st.fixed_dictionaries({}, optional={"startup": hostile, "stop": hostile})))
def test_trajectory_settings(steps, rests, speed, changes, phases):
    """A plan that goes forward leg by leg, with rests, then up to two hostile values anywhere in it."""
    from hybrid.plan.format import load_trajectory

    waypoints, x, y = [{"x": 0.0, "y": 0.0}], 0.0, 0.0
    for k, (dx, dy) in enumerate(steps):
        x, y = x + dx, y + dy
        waypoints.append({"x": x, "y": y, **({"stop": rests[k]} if rests[k] > 2.0 else {})})
    for index, key, value in changes:
        waypoints[index % len(waypoints)][key] = value
    tree = {"hybridctl_trajectory": 1, "speed": speed, "waypoints": waypoints}
    if phases is not None:
        tree["phases"] = phases

    def run():
        plan = load_trajectory(_dump(tree))
        if plan.is_timed:
            reference = Reference.of(plan)
            for t in (0.0, 0.5 * reference.duration, reference.duration):
                assert np.isfinite(reference.values(t)).all()

    _holds(run)


WHEELSETS = {p.stem: yaml.safe_load(p.read_text(encoding="utf-8"))
             for p in sorted((ROOT / "specs" / "wheelsets").glob("*.yaml"))}
wheel_change = st.tuples(st.integers(0, 4), st.sampled_from(["kind", "x", "y", "angle", "offset", "roller", "radius"]),
                         st.one_of(hostile, st.sampled_from(["fixed", "steered", "castor", "swedish", "spherical",
                                                             "fixd"])))


@RUN
@given(st.sampled_from(sorted(WHEELSETS)), st.lists(wheel_change, max_size=2))
def test_wheelset_settings(name, changes):
    """A shipped wheel set with up to two of its wheels' settings replaced."""
    import copy

    from hybrid.robot.wheels import load_wheelset

    tree = copy.deepcopy(WHEELSETS[name])
    for index, key, value in changes:
        tree["wheels"][index % len(tree["wheels"])][key] = value
    _holds(lambda: load_wheelset(_dump(tree)).degrees())


OPTIONS = ("realism.slip", "realism.steering_lag", "realism.mass_mismatch", "realism.sensor_noise.position",
           "limits.steering_rate", "initial.y", "modes.q1.min_dwell")
distribution = st.one_of(
    st.fixed_dictionaries({"grid": st.lists(numbers, max_size=4)}),
    st.fixed_dictionaries({"uniform": st.lists(numbers, max_size=3)}),
    st.fixed_dictionaries({"normal": st.fixed_dictionaries({"mean": numbers, "std": numbers},
                                                           optional={"clip": st.lists(numbers, max_size=3)})}),
    hostile)


@RUN
@given(st.dictionaries(st.sampled_from(OPTIONS), distribution, max_size=2),
       st.fixed_dictionaries({}, optional={"runs": hostile, "seed": hostile, "duration": hostile,
                                           "confidence": hostile, "worst": hostile,
                                           "sweep": st.sampled_from(["product", "separate", "other"])}))
def test_campaign_settings(perturbations, top):
    from hybrid.campaign import load_campaign, run_plan
    from hybridctl.resources import default_spec_path, embedded_trajectories

    tree = {**CAMPAIGN, **top, "perturbations": perturbations}

    def run():
        campaign = load_campaign("campaign.yaml", text=_dump(tree), default_spec=default_spec_path(),
                                 embedded=embedded_trajectories())
        for index in {0, campaign.total - 1}:
            plan = run_plan(campaign, index)
            assert plan is not None

    _holds(run)


def test_the_strategies_reach_both_outcomes():
    """The properties are not vacuous: the shipped inputs load, and a hostile value is refused located."""
    from automata.errors import SpecError
    from automata.loader import load_spec

    load_spec(_dump(SPEC))
    with pytest.raises(SpecError) as info:
        load_spec(_dump(_set(SPEC, ("simulation",), "control_rate", math.nan)))
    assert info.value.where and complete(info.value.message)
