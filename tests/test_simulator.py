"""The closed loop: the default scenario (the seed's Fig. 4), integrators, realism, outputs."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from automata import load_spec
from hybrid.errors import SimulationError
from hybrid.plan.format import load_trajectory
from hybrid.sim.result import COLUMNS
from hybrid.sim.simulator import simulate

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs" / "field_robot.yaml"
DEFAULT = ROOT / "specs" / "trajectories" / "default.yaml"


@pytest.fixture(scope="module")
def plan():
    return load_trajectory(DEFAULT)


@pytest.fixture(scope="module")
def default_run(spec, plan):
    """The default scenario on the kinematic plant, simulated once for the module."""
    return simulate(spec, plan)


def _realistic(spec_text: str, **values) -> str:
    for key, value in values.items():
        old = f"{key}: 0.0"
        assert old in spec_text
        spec_text = spec_text.replace(old, f"{key}: {value}", 1)
    return spec_text


def is_subsequence(wanted, seq) -> bool:
    it = iter(seq)
    return all(any(w == s for s in it) for w in wanted)


def test_default_scenario_follows_the_seed_mode_sequence(default_run, spec):
    modes = default_run.summary()["modes_visited"]
    kinds = {name: m.controller for name, m in spec.automaton.modes.items()}
    assert modes[0] == spec.automaton.initial and kinds[modes[0]] == "stop"
    assert kinds[modes[1]] == "start" and modes[2] == "q3"
    assert is_subsequence(["q4", "q0", "q3", "q1", "q2", "q4"], modes)
    assert modes[-1] == "q4"
    assert set(modes) == set(spec.automaton.modes) - {"q5"}      # the turn on the spot closes a gap it never meets


def test_default_scenario_ends_at_rest_on_the_final_waypoint(default_run, plan):
    s = default_run.summary()
    assert s["completed"]
    assert s["final_position_error_m"] <= 0.05
    assert s["final_heading_error_rad"] <= math.radians(2.0)
    assert s["final_speed_m_s"] < 1e-2
    last = plan.waypoints[-1]
    tr = default_run.trace
    assert math.hypot(tr["x"][-1] - last.x, tr["y"][-1] - last.y) <= 0.05


def test_trace_is_finite_and_commands_within_limits(default_run, spec):
    s = default_run.summary()
    assert s["finite"]
    for column in COLUMNS:
        if column != "mode":
            assert np.all(np.isfinite(default_run.trace[column])), column
    limits = spec.robot["limits"]
    assert s["max_steering_rate_rad_s"] <= limits["steering_rate"] + 1e-12
    assert s["max_wheel_angle_step_rad"] <= limits["wheel_angle_step"] + 1e-12
    assert s["max_wheel_speed_m_s"] <= limits["wheel_speed"]
    assert s["max_slip_m_s"] < 1e-3          # the wheels stay tangent to the ICR


def test_no_chattering(default_run, spec):
    s = default_run.summary()
    assert s["dwell_ok"] and not default_run.dwell_violations()
    dwell = min(m.min_dwell for m in spec.automaton.modes.values() if m.min_dwell > 0)
    # every driving mode waits its dwell, so at most one switch per dwell plus the two rest switches
    assert s["switches"] <= s["duration_s"] / dwell + 2
    times = [e["time"] for e in s["events"]]
    assert all(b > a for a, b in zip(times, times[1:]))


def test_branicky_condition_holds_on_the_default_trace(default_run):
    s = default_run.summary()
    assert s["branicky_ok"] and s["branicky_violations"] == []
    visits = default_run.visits()
    assert [v["mode"] for v in visits] == s["modes_visited"]
    assert visits[-1]["exit"] is None


def test_branicky_check_detects_a_rising_lyapunov_value(default_run):
    """Tamper with V inside one visit: the check must report that visit."""
    visit = next(v for v in default_run.visits() if v["mode"] == "q1")
    v = np.array(default_run.trace["V"])
    v[visit["exit"] - 1] = v[visit["entry"]] * 2.0 + 1.0
    tampered = dict(default_run.trace)
    tampered["V"] = v
    import dataclasses

    bad = dataclasses.replace(default_run, trace=tampered)
    assert not bad.branicky_ok
    assert bad.branicky_violations()[0]["mode"] == "q1"


@pytest.mark.parametrize("rise, ok", [(0.5, True), (2.0, False)])
def test_branicky_tolerance_bounds_the_rises_it_forgives(default_run, rise, ok):
    """A rise of half the tolerance is the control tick's hold; twice the tolerance is a violation."""
    import dataclasses

    visit = next(v for v in default_run.visits() if v["mode"] == "q1")
    v = np.array(default_run.trace["V"])
    v[visit["exit"] - 1] = v[visit["entry"]] + rise * default_run.branicky_tolerance
    tampered = dataclasses.replace(default_run, trace=dict(default_run.trace, V=v))
    assert default_run.branicky_tolerance == 1e-6
    assert tampered.branicky_ok is ok


def test_lyapunov_column_is_the_active_mode_quadratic_form(default_run, spec):
    tr = default_run.trace
    k = int(np.argmax(tr["mode"] == "q1")) + 40
    assert tr["mode"][k] == "q1"
    x = np.array([tr["e_x"][k], tr["e_y"][k], tr["e_theta"][k]])
    # the position part of x1 is the trace's error; V >= lambda_min(P) |e|^2
    p = spec.automaton.modes["q1"].design.lyapunov
    assert tr["V"][k] >= np.linalg.eigvalsh(p).min() * float(x @ x) - 1e-12


def test_exact_segments_agree_with_solve_ivp(spec, plan):
    exact = simulate(spec, plan, duration=4.0)
    reference = simulate(spec, plan, duration=4.0, integrator="solve_ivp")
    for column in ("x", "y", "theta", "beta1", "beta3", "speed"):
        np.testing.assert_allclose(exact.trace[column], reference.trace[column], atol=1e-9)
    assert exact.summary()["modes_visited"] == reference.summary()["modes_visited"]


def _radau_hold(robot, s0, rates, twist_rate, dt):
    """The exact hold written out from its definition: the wheel angles and drive twist at the Radau IIA
    nodes, the body twist from the documented RigidFit.rolling, heading and position by the Radau weights."""
    z = math.sqrt(6.0)
    nodes, weights = ((4.0 - z) / 10.0, (4.0 + z) / 10.0, 1.0), ((16.0 - z) / 36.0, (16.0 + z) / 36.0, 1.0 / 9.0)
    basis = [np.polyint(np.polyfit(nodes, np.eye(3)[k], 2)) for k in range(3)]
    top = robot.limits.steering_rate
    r = [min(max(v, -top), top) for v in rates]
    x, y, th0 = s0[0:3]
    twists = []
    for n in nodes:
        tau = n * dt
        a = [b + tau * v for b, v in zip(s0[3:7], r)]
        drive = [v + w * tau for v, w in zip(s0[7:10], twist_rate)]
        twists.append(robot.fit.rolling([math.cos(v) for v in a], [math.sin(v) for v in a], drive))
    for k, (q, u) in enumerate(zip(weights, nodes)):
        th = th0 + dt * sum(float(np.polyval(basis[j], u)) * twists[j][2] for j in range(3))
        x += q * dt * (math.cos(th) * twists[k][0] - math.sin(th) * twists[k][1])
        y += q * dt * (math.sin(th) * twists[k][0] + math.cos(th) * twists[k][1])
    return [x, y, th, *(b + dt * v for b, v in zip(s0[3:7], r)), *twists[2]]


@pytest.mark.parametrize("case", range(6))
def test_exact_hold_is_the_radau_formula_bit_for_bit(spec, case):
    from hybrid.loop import exact_hold
    from hybrid.settings import settings_of

    robot = settings_of(spec).robot
    rng = np.random.default_rng(case)
    s0 = [*rng.normal(size=3), *rng.uniform(-1.5, 1.5, 4), *rng.normal(scale=0.5, size=3)]
    rates = rng.normal(scale=2.0 * robot.limits.steering_rate, size=4).tolist()    # some beyond the limit
    twist_rate = rng.normal(size=3).tolist()
    if case == 0:
        rates, twist_rate = [0.0, -0.0, 0.0, -0.0], [0.0, -0.0, 0.0]
    got = exact_hold(robot, 0.02)(s0, rates, twist_rate)
    want = _radau_hold(robot, s0, rates, twist_rate, 0.02)
    assert [v.hex() for v in got] == [float(v).hex() for v in want]


def test_rk4_on_the_torque_plant_agrees_with_solve_ivp(spec, plan):
    fixed = simulate(spec, plan, plant="dynamic", duration=2.0)
    reference = simulate(spec, plan, plant="dynamic", duration=2.0, integrator="solve_ivp")
    for column in ("x", "y", "theta", "speed"):
        np.testing.assert_allclose(fixed.trace[column], reference.trace[column], atol=2e-5)
    # a wheel steered to its velocity's direction at a few cm/s (the start line's ramp) turns a velocity
    # difference of 1e-6 m/s into 1e-4 rad: the wheel angles agree to that conditioning
    np.testing.assert_allclose(fixed.trace["beta1"], reference.trace["beta1"], atol=2e-4)


def test_mass_mismatch_and_servo_lag_still_complete(spec, plan):
    text = _realistic(SPEC.read_text(encoding="utf-8"), mass_mismatch=0.1, steering_lag=0.05)
    result = simulate(load_spec(text), plan, plant="dynamic")
    s = result.summary()
    assert s["realism"]["mass_mismatch"] == 0.1 and s["realism"]["steering_lag"] == 0.05
    assert s["completed"] and s["finite"]
    assert is_subsequence(["q4", "q0", "q3", "q1", "q2", "q4"], s["modes_visited"])
    assert s["final_position_error_m"] <= 0.05
    assert s["tracking_error_bound_m"] is not None and s["tracking_error_bound_m"] < 0.2
    assert s["max_torque_nm"] <= spec.robot["limits"]["drive_torque"] + 1e-9


def test_sensor_noise_depends_on_the_seed(spec, plan):
    text = SPEC.read_text(encoding="utf-8").replace("sensor_noise: {position: 0.0, heading: 0.0}",
                                                    "sensor_noise: {position: 0.002, heading: 0.002}")
    noisy = load_spec(text)
    a = simulate(noisy, plan, duration=1.0, seed=1)
    b = simulate(noisy, plan, duration=1.0, seed=1)
    c = simulate(noisy, plan, duration=1.0, seed=2)
    np.testing.assert_array_equal(a.trace["x"], b.trace["x"])
    assert not np.array_equal(a.trace["x"], c.trace["x"])


def test_csv_and_json_outputs(default_run, tmp_path):
    path = tmp_path / "trace.csv"
    default_run.to_csv(path)
    with open(path, newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    assert tuple(rows[0]) == COLUMNS
    assert len(rows) - 1 == len(default_run.trace["t"])
    assert rows[1][1] == default_run.trace["mode"][0]
    assert float(rows[-1][2]) == pytest.approx(default_run.trace["x"][-1], rel=1e-8)
    summary = json.loads(default_run.to_json())
    for key in ("modes_visited", "switches", "final_position_error_m", "final_heading_error_rad",
                "max_tracking_error_m", "branicky_ok", "events"):
        assert key in summary
    assert summary["switches"] == len(summary["events"])
    full = json.loads(default_run.to_json(trace=True))
    assert len(full["trace"]["t"]) == len(default_run.trace["t"])
    assert "modes visited" in default_run.text()


def test_bad_simulation_options(spec, plan):
    with pytest.raises(SimulationError, match=r"--plant.*unknown plant 'wheelbarrow'"):
        simulate(spec, plan, plant="wheelbarrow")
    with pytest.raises(SimulationError, match=r"duration.*positive number"):
        simulate(spec, plan, duration=-1.0)
    with pytest.raises(SimulationError, match=r"--seed.*non-negative integer"):
        simulate(spec, plan, seed=-3)
    with pytest.raises(SimulationError, match=r"integrator.*unknown integrator"):
        simulate(spec, plan, integrator="euler")
    with pytest.raises(SimulationError, match=r"substeps.*positive integer"):
        simulate(spec, plan, substeps=0)


@pytest.mark.parametrize("name", sorted(p.stem for p in (ROOT / "specs" / "trajectories").glob("*.yaml")))
def test_every_example_trajectory_completes(spec, name):
    result = simulate(spec, ROOT / "specs" / "trajectories" / f"{name}.yaml")
    s = result.summary()
    assert s["completed"] and s["finite"]
    assert s["final_position_error_m"] <= 0.05 and s["final_heading_error_rad"] <= math.radians(2.0)
    assert s["dwell_ok"]
    # wheel commands never move faster than the steering-rate limit allows
    limits = spec.robot["limits"]
    step = min(limits["wheel_angle_step"], limits["steering_rate"] / spec.simulation["control_rate"])
    assert s["max_wheel_angle_step_rad"] <= step + 1e-12


@pytest.mark.parametrize("plant", ["kinematic", "dynamic"])
def test_sideways_plan_cross_drives_between_two_rests(spec, plant):
    s = simulate(spec, ROOT / "specs" / "trajectories" / "sideways.yaml", plant=plant).summary()
    modes = s["modes_visited"]
    k = modes.index("q3")
    # starts sideways, cross drives, stops. The start fires once the wheels are parallel (at 1.26 rad,
    # below B = 1.27): on the kinematic plant, whose wheels carry no sideways drift, q1's guard holds
    # for the 0.2 s until the wheels pass B
    start = k - 1 if modes[k - 1] == "q0" else k - 2
    assert modes[start] == "q0" and modes[k + 1] == "q4"
    if start == k - 2:
        assert plant == "kinematic" and modes[k - 1] == "q1"
        into_q3 = [e for e in s["events"] if e["to"] == "q3"][0]
        into_q1 = [e for e in s["events"] if e["to"] == "q1" and e["time"] < into_q3["time"]][-1]
        assert into_q3["time"] - into_q1["time"] <= 0.5
    assert s["max_slip_m_s"] < 2e-3


def test_progress_bar_only_when_asked(spec, plan, capsys):
    simulate(spec, plan, duration=0.5, progress=True)
    err = capsys.readouterr().err
    assert "simulating [" in err and "100%" in err
    simulate(spec, plan, duration=0.5)
    assert capsys.readouterr().err == ""          # stderr is not a terminal under pytest


def test_figures(default_run, tmp_path):
    pytest.importorskip("matplotlib")
    from hybrid.settings import settings_of
    from hybrid.sim.plotting import plot_result

    files = plot_result(default_run, tmp_path, fmt="svg", robot=settings_of(load_spec(SPEC)).robot)
    assert [f.name for f in files] == ["path.svg", "signals.svg"]
    assert all(f.read_text(encoding="utf-8").lstrip().startswith("<?xml") for f in files)
    with pytest.raises(SimulationError, match=r"--format.*unknown figure format 'bmp'"):
        plot_result(default_run, tmp_path, fmt="bmp")


def test_a_diverged_run_is_a_located_simulation_error(monkeypatch):
    """A state the supervisor refuses (here a NaN speed from t = 0.5 s) ends the run with a located error."""
    from hybrid.plant.models import KinematicPlant

    real = KinematicPlant.measure_values
    ticks = []

    def broken(self, s, rng=None):
        out = real(self, s, rng)
        ticks.append(len(ticks))
        if len(ticks) > 25:
            out[7] = math.nan
        return out

    monkeypatch.setattr(KinematicPlant, "measure_values", broken)
    with pytest.raises(SimulationError, match=r"default\.yaml.*diverged at t = 0\.500 s "
                                              r"\(Supervisor\.step: measurement\.twist\[0\] \(vx\): found nan; "
                                              r"expected a finite number\)"):
        simulate(SPEC, DEFAULT, duration=2.0)


def test_every_shipped_trajectory_gives_its_stored_trace_bit_for_bit():
    """The traces of the shipped trajectories on both plants hash to the digests stored in
    ``tests/data/trace_digests.json``: a speed-up of the tick path changes no bit of them (a change
    of behaviour rewrites the file with ``python -m tools.trace_digests --write``)."""
    import json

    from hybridctl.resources import embedded_trajectories
    from tools.trace_digests import FILE, digests

    stored = json.loads(FILE.read_text())
    found = digests()
    assert set(found) == set(stored) == {f"{name}/{plant}" for name in embedded_trajectories()
                                         for plant in ("kinematic", "dynamic")}
    assert [k for k in sorted(found) if found[k] != stored[k]] == []
