"""The steering servo (hybrid/plant/servo.py): the model both plants share, its lead, and steering-lag robustness."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

from automata import load_spec
from hybrid import loop
from hybrid.plan.format import load_trajectory
from hybrid.plant.servo import SteeringServo
from hybrid.sim.simulator import simulate
from hybrid.supervisor import Supervisor

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"
TEXT = SPEC.read_text()
TRAJECTORIES = SPEC.parent / "trajectories"


def _spec_with_lag(lag: float):
    data = yaml.safe_load(TEXT)
    data["simulation"]["realism"]["steering_lag"] = lag
    return load_spec(yaml.safe_dump(data))


def test_ideal_servo_applies_the_rates_within_the_limit():
    servo = SteeringServo(0.0, 3.0)
    assert servo.rates([0.0] * 4, [5.0, -5.0, 1.0, -10.0], [9.0] * 4) == [3.0, -3.0, 1.0, -3.0]
    assert SteeringServo().rates([0.0] * 4, [5.0, 0.0, 0.0, 0.0], [0.0] * 4)[0] == 5.0
    assert servo.lead_gain(0.02) == 1.0


def test_lagged_servo_is_first_order_the_short_way_round():
    servo = SteeringServo(0.1, math.inf)
    assert servo.rates([0.2, 3.0, 0.0, 0.0], [0.0] * 4, [0.5, -3.0, 0.0, 0.0])[:2] == pytest.approx(
        [3.0, (2.0 * math.pi - 6.0) / 0.1])
    with pytest.raises(ValueError, match="lag must be a non-negative finite number"):
        SteeringServo(-0.1)


@pytest.mark.parametrize("lag", [0.02, 0.1, 0.5])
def test_the_lead_ends_the_hold_at_the_target(lag):
    """Independent check: integrate the lagged servo under the held lead command (solve_ivp)."""
    dt = 0.02
    servo = SteeringServo(lag, math.inf)
    beta, target = [0.1, -0.3, 2.0, 0.0], [0.13, -0.36, 2.05, 0.0]
    command = servo.lead(beta, target, servo.lead_gain(dt))
    sol = solve_ivp(lambda t, b: servo.rates(b.tolist(), [0.0] * 4, command), (0.0, dt), beta,
                    rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(sol.y[:, -1], target, atol=1e-10)
    # without the lead the servo covers only 1 - exp(-dt / lag) of the step
    lagged = beta[0] + (target[0] - beta[0]) * -math.expm1(-dt / lag)
    assert abs(lagged - target[0]) > 0.01


def test_the_lead_is_capped_within_the_servo_wrap():
    servo = SteeringServo(5.0, math.inf)
    out = servo.lead([0.0, 0.0, 0.0, 0.0], [0.3, -0.3, 0.0, 1e-3], servo.lead_gain(0.02))
    assert out[:3] == [math.pi / 2, -math.pi / 2, 0.0] and 0.0 < out[3] < math.pi / 2


def test_supervisor_leads_exactly_the_commands_of_an_ideal_servo():
    """The same ticks into a supervisor without and with a lead: the led command is the lead of the first."""
    spec = load_spec(SPEC)
    plain, led = Supervisor(spec), Supervisor(spec, steering_lag=0.1)
    run = loop.ClosedLoop(spec, load_trajectory(TRAJECTORIES / "s_curve.yaml"))
    gain = SteeringServo(0.1).lead_gain(plain.dt)
    checked = 0
    for tick in run.ticks(6.0):
        measured, sample = tick.measured, tick.reference
        a = plain.step(tick.time, measured, sample)
        b = led.step(tick.time, measured, sample)
        beta = list(measured.values[3:7])
        np.testing.assert_allclose(b.wheel_angles, SteeringServo(0.1).lead(beta, a.wheel_angles.tolist(), gain),
                                   atol=1e-12)
        np.testing.assert_array_equal(a.twist_rate, b.twist_rate)
        checked += any(abs(x - y) > 1e-6 for x, y in zip(a.wheel_angles, b.wheel_angles))
    assert checked > 50


def _run(name: str, lag: float, *, lead: bool = True):
    spec = _spec_with_lag(lag)
    if lead:
        return simulate(spec, TRAJECTORIES / f"{name}.yaml", plant="dynamic", progress=False).summary()
    original = loop.Supervisor
    try:
        loop.Supervisor = lambda s, **kw: original(s, **{**kw, "steering_lag": 0.0})
        return simulate(spec, TRAJECTORIES / f"{name}.yaml", plant="dynamic", progress=False).summary()
    finally:
        loop.Supervisor = original


@pytest.mark.parametrize("name", ["s_curve", "default", "field_survey_intervals"])
def test_every_goal_is_reached_with_100_ms_of_steering_lag(name):
    """Issue 10 item 3 on the torque plant: before the lead s_curve missed its goal from 40 ms on,
    default and field_survey_intervals at 100 ms."""
    summary = _run(name, 0.1)
    assert summary["completed"], summary
    nominal = _run(name, 0.0)
    assert summary["final_position_error_m"] <= 0.005
    assert abs(summary["final_heading_error_rad"] - nominal["final_heading_error_rad"]) <= 0.005


def test_the_lead_extends_the_lag_at_which_s_curve_reaches_its_goal():
    """Since the rest modes track the trajectory, s_curve reaches its goal without the lead at 100 ms
    (it missed from 40 ms on before); the lag at which it first misses, on a 100 ms grid, is reached
    with the lead."""
    lags = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
    missed = next((lag for lag in lags if not _run("s_curve", lag, lead=False)["completed"]), None)
    assert missed is not None and missed > 0.1
    summary = _run("s_curve", missed, lead=True)
    assert summary["completed"] and summary["final_position_error_m"] <= 0.005
