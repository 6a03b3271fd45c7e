"""Numbers that size the work are finite and in their documented ranges, refused located otherwise."""

from __future__ import annotations

import pytest

from automata.errors import SpecError
from automata.loader import load_spec
from automata.yamlsafe import load_yaml
from hybrid.errors import TrajectoryError
from hybrid.plan.format import load_trajectory
from hybridctl.resources import default_spec_path

TWO = "hybridctl_trajectory: 1\nspeed: {speed}\nwaypoints:\n  - {{x: {x}, y: 0, stop: {stop}}}\n  - {{x: 5, y: 0}}\n"


def _plan(speed=0.5, x=0, stop=0):
    return load_trajectory(TWO.format(speed=speed, x=x, stop=stop))


def test_an_integer_too_large_for_a_float_is_refused_by_the_reader():
    with pytest.raises(SpecError) as info:
        load_yaml("a:\n  b: " + "9" * 400 + "\n", source="f.yaml")
    assert str(info.value) == ("f.yaml:2: a.b: found an integer of 400 digits, which overflows a float; "
                               "expected a finite number")


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"x": 1e9}, "<string>:4: waypoints[0].x: found 1e+09 m, expected a value in [-1e+06, 1e+06] m"),
    ({"speed": 1e-9}, "<string>:2: speed: speed out of range: found 1e-09 m/s, expected a value in [0.0001, 100] m/s"),
    ({"speed": 1e3}, "<string>:2: speed: speed out of range: found 1000 m/s, expected a value in [0.0001, 100] m/s"),
    ({"stop": 1e7}, "<string>:4: waypoints[0].stop: rest time out of range: found 1e+07 s, expected a value in "
                    "[0.001, 86400] s or 0"),
    ({"speed": 1e-4}, None),
])
def test_trajectory_numbers_out_of_range(kwargs, message):
    if message is None:
        _plan(**kwargs)          # 50,000 s: long, but inside the limit
        return
    with pytest.raises(TrajectoryError) as info:
        _plan(**kwargs)
    assert str(info.value) == message


def test_a_plan_longer_than_a_day_is_refused_with_its_length_and_the_limit():
    text = ("hybridctl_trajectory: 1\nspeed: 0.0001\nwaypoints:\n  - {x: 0, y: 0, stop: 80000}\n"
            "  - {x: 5, y: 0}\n")
    with pytest.raises(TrajectoryError) as info:
        load_trajectory(text)
    assert str(info.value) == ("<string>:3: waypoints: found a plan that would last 130002 s (legs at their speeds, "
                               "rests and phases), the limit is 86400 s; expected a shorter plan (split it, "
                               "or raise the speeds)")


def test_too_many_waypoints_are_refused_before_fitting():
    rows = "".join(f"  - {{x: {k}, y: 0}}\n" for k in range(10_001))
    with pytest.raises(TrajectoryError) as info:
        load_trajectory("hybridctl_trajectory: 1\nspeed: 0.5\nwaypoints:\n" + rows)
    assert str(info.value) == "<string>:3: waypoints: too many waypoints: found 10001, the limit is 10000"


def test_a_spline_that_cannot_be_fitted_is_located():
    text = ("hybridctl_trajectory: 1\nspeed: 0.5\nwaypoints:\n  - {x: 0, y: 0}\n  - {x: 1e-300, y: 1e-6}\n"
            "  - {x: 1e6, y: -1e6}\n")
    try:
        load_trajectory(text)
    except TrajectoryError as exc:
        assert str(exc).startswith("<string>:") and "expected" in str(exc)


@pytest.mark.parametrize(("key", "value", "message"), [
    ("control_rate", "1e6", "control_rate out of range: found 1e+06 Hz, expected a value in [1, 10000] Hz"),
    ("control_rate", "0.01", "control_rate out of range: found 0.01 Hz, expected a value in [1, 10000] Hz"),
    ("duration", "1e9", "duration out of range: found 1e+09 s, expected a value in [0.001, 86400] s"),
])
def test_simulation_numbers_out_of_range(key, value, message):
    text = default_spec_path().read_text(encoding="utf-8")
    marker = "\nsimulation:\n"
    assert marker in text
    text = text.replace(marker, f"{marker}  {key}: {value}\n", 1)
    lines = [line for line in text.splitlines() if line.strip().startswith(f"{key}:")]
    if len(lines) > 1:                     # the shipped spec sets it already: replace that line
        text = text.replace(lines[1] + "\n", "", 1)
    with pytest.raises(SpecError) as info:
        load_spec(text)
    assert str(info.value).endswith(f"simulation.{key}: {message}")


def test_a_run_above_the_tick_budget_is_refused_before_any_work():
    from verify import check_trajectory
    from verify.errors import VerificationError

    plan = load_trajectory("hybridctl_trajectory: 1\nspeed: 0.5\nwaypoints:\n  - {x: 0, y: 0, stop: 5000}\n"
                           "  - {x: 5, y: 0}\n")
    with pytest.raises(VerificationError) as info:
        check_trajectory(load_spec(default_spec_path()), plan)
    assert str(info.value) == ("<string>:3: waypoints: found a run that would need 2.51e+05 control ticks "
                               "(5012 s at 50 Hz), the limit is 100000; expected a shorter plan or a lower "
                               "simulation.control_rate")
    with pytest.raises(VerificationError, match="the limit is 1000;"):
        check_trajectory(load_spec(default_spec_path()), plan, max_ticks=1000)


def test_the_symbolic_check_honours_its_timeout_while_walking_the_samples():
    from verify.check import analysis_for
    from verify.symbolic import check_symbolic

    spec = load_spec(default_spec_path())
    plan = load_trajectory(default_spec_path().parent / "trajectories" / "stop_start_intervals.yaml")
    outcome = check_symbolic(analysis_for(spec), plan, timeout=0.0)
    assert outcome.verdict in ("UNKNOWN", "UNSAFE")
    assert any(note.startswith("time limit of 0 s reached after walking") for note in outcome.notes)


def _spec_with(old: str, new: str) -> str:
    text = default_spec_path().read_text(encoding="utf-8")
    assert old in text
    return text.replace(old, new, 1)


def test_a_parameter_out_of_range_is_refused():
    import re

    text = default_spec_path().read_text(encoding="utf-8")
    match = re.search(r"\n  n: \{value: ([^,}]+)", text)
    assert match, "the shipped spec no longer declares n as {value: ...}"
    with pytest.raises(SpecError, match=r"parameters\.n\.value: parameter 'n' out of range: found -1e\+308, "
                                        r"expected a value in \[-1e\+09, 1e\+09\]$"):
        load_spec(text.replace(match.group(0), match.group(0).replace(match.group(1), "-1e308"), 1))


def test_realism_out_of_range_is_refused():
    from hybrid.plant.realism import Realism

    with pytest.raises(SpecError, match=r"simulation\.realism\.sensor_noise\.heading: heading_noise out of range: "
                                        r"found 1e\+308 rad, expected a value in \[0, 3\.14159\] rad$"):
        Realism.from_spec({"sensor_noise": {"heading": 1e308}})


def test_an_unknown_design_axis_is_a_located_error_of_the_verifier():
    from verify import check_trajectory

    text = _spec_with("axes: [x, y, theta]", "axes: [x, '', theta]")
    with pytest.raises(SpecError, match=r"modes\.q\d\.design\.axes\[1\]: unknown design axis ''; "
                                        r"expected one of x, y, theta$"):
        check_trajectory(load_spec(text), default_spec_path().parent / "trajectories" / "straight.yaml")


def test_the_plant_name_must_be_a_string():
    text = _spec_with("\nsimulation:\n", "\nsimulation:\n  plant: {}\n")
    text_lines = [line for line in text.splitlines() if line.strip().startswith("plant:")]
    if len(text_lines) > 1:
        text = text.replace(text_lines[1] + "\n", "", 1)
    with pytest.raises(SpecError, match=r"simulation\.plant: expected a string, found a mapping$"):
        load_spec(text)


def test_a_vast_product_of_grids_is_counted_and_refused_before_it_is_built():
    """Four grids of 100 values: 10^8 levels; the limit is checked on the count, no level is built."""
    import time

    from hybrid.campaign import load_campaign
    from hybrid.errors import CampaignError
    from hybridctl.resources import embedded_trajectories

    grid = "{grid: [" + ", ".join(f"{0.001 * k:.3f}" for k in range(100)) + "]}"
    text = ("hybridctl_campaign: 1\nspec: default\ntrajectories: [straight]\nseed: 1\nperturbations:\n"
            + "".join(f"  {name}: {grid}\n" for name in ("realism.slip", "realism.steering_lag",
                                                          "realism.sensor_noise.position",
                                                          "realism.sensor_noise.heading")))
    began = time.perf_counter()
    with pytest.raises(CampaignError) as info:
        load_campaign("c.yaml", text=text, default_spec=default_spec_path(), embedded=embedded_trajectories())
    assert time.perf_counter() - began < 5.0
    assert str(info.value).endswith("runs: found a campaign of 100000000 runs; the limit is 1000000")


@pytest.mark.parametrize(("path", "value", "message"), [
    ("wheel_radius", 1e308, "robot.wheel_radius: out of range: found 1e+308 m, expected a magnitude of at most 10 m"),
    ("frame_mass", 1e7, "robot.frame_mass: out of range: found 1e+07 kg, expected a magnitude of at most 1e+06 kg"),
    ("limits.steering_rate", 1e9, "robot.limits.steering_rate: out of range: found 1e+09 rad/s, expected a "
                                  "magnitude of at most 10000 rad/s"),
    ("wheels[2].x", -1e6, "robot.wheels[2].x: out of range: found -1e+06 m, expected a magnitude of at most 100 m"),
    ("wheel_radius", 10.0, None),
])
def test_robot_numbers_out_of_range(path, value, message):
    import copy

    from hybrid.robot.settings import parse_robot

    section = copy.deepcopy(load_yaml(default_spec_path().read_text(encoding="utf-8"), source="s").data["robot"])
    node, *rest = path.replace("]", "").replace("[", ".").split(".")
    target = section
    for part in [node, *rest][:-1]:
        target = target[int(part)] if part.isdigit() else target[part]
    last = [node, *rest][-1]
    target[int(last) if last.isdigit() else last] = value
    if message is None:
        parse_robot(section)
        return
    with pytest.raises(SpecError) as info:
        parse_robot(section)
    assert str(info.value) == message


@pytest.mark.parametrize("lag", ["1.0e-9", "5.0e-324"])
def test_a_steering_lag_that_would_need_vast_substeps_is_refused_before_the_run(lag):
    """A first-order lag far below the control period needs dt / lag RK4 steps per period: counted first."""
    from hybrid.errors import SimulationError
    from hybrid.sim.simulator import simulate

    text = _spec_with("steering_lag: 0.0 ", f"steering_lag: {lag} ")
    plan = load_trajectory(default_spec_path().parent / "trajectories" / "straight.yaml")
    with pytest.raises(SimulationError, match=r"simulation\.realism\.steering_lag: found a steering lag of .* s, "
                                              r"which needs .* integration steps per control period of 0\.02 s; "
                                              r"the limit is 100 \(expected a lag of 0 or at least 0\.0002 s"):
        simulate(load_spec(text), plan, duration=0.3, progress=False)
