"""The supervisor's tick: events, priorities, dwell, hysteresis, bumpless wheel commands, limits."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from automata import load_spec
from automata.errors import SpecError
from hybrid.measurement import Measurement, ReferenceSample, measure
from hybrid.supervisor import Supervisor

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"


def starting_in(spec, mode):
    return dataclasses.replace(spec, automaton=dataclasses.replace(spec.automaton, initial=mode))


def settled_in(spec, robot, mode):
    """A supervisor that entered ``mode`` at t = 0 (the initial mode's dwell runs from the first tick)."""
    sup = Supervisor(starting_in(spec, mode))
    sup.step(0.0, measure(driving_state(robot), sample(), robot), sample())
    assert sup.mode == mode
    return sup


def driving_state(robot, twist=(0.5, 0.0, 0.2)):
    beta, _ = robot.wheel_states(*twist)
    return np.concatenate([[0.0, 0.0, 0.0], beta, twist])


def with_variables(m: Measurement, **values) -> Measurement:
    return Measurement(m.pose, m.beta, m.twist, {**m.variables, **values})


def sample(events=(), pose=(0.0, 0.0, 0.0), start=None):
    p = np.asarray(pose, float)
    zero = np.zeros(3)
    if start is None:
        return ReferenceSample(p, zero, zero, frozenset(events), p, None, None)
    s = np.asarray(start, float)
    return ReferenceSample(p, zero, zero, frozenset(events), s, s, np.array([1.0, 0.0]))


def test_initial_mode_reset_and_rest(spec):
    sup = Supervisor.from_spec(SPEC)
    ref = sample()
    cmd = sup.step(0.0, sup.measure(np.zeros(10), ref), ref)
    assert sup.mode == "q4" == cmd.mode and cmd.switch is None and sup.switches == ()
    np.testing.assert_array_equal(cmd.twist_rate, np.zeros(3))
    sup.reset()
    assert sup.mode == spec.automaton.initial


def start_pending(spec, robot):
    """A supervisor still in q4 at t = 0, the ``start`` it got there pending: its wheels were not parallel."""
    sup = Supervisor(spec)
    ahead = sample(events=["start"], start=(1.0, 0.0, 0.0))
    crooked = np.zeros(10)
    crooked[3:7] = [0.0, 0.3, 0.0, 0.0]
    assert sup.step(0.0, measure(crooked, ahead, robot), ahead).mode == "q4"
    return sup


def test_start_waits_for_parallel_wheels_and_stays_pending(spec, robot):
    sup = start_pending(spec, robot)
    quiet = sample(start=(1.0, 0.0, 0.0))
    cmd = sup.step(0.02, measure(np.zeros(10), quiet, robot), quiet)
    assert cmd.mode == "q0"
    assert cmd.switch.event == "start" and cmd.switch.guard == "beta_spread <= parallel_tol"
    assert cmd.switch.transition == 0 and cmd.switch.where.endswith(": transitions[0]")


def test_events_no_transition_uses_are_ignored(spec, robot):
    # cruise labels no supervisor transition: a pending start survives it and is taken later
    assert "cruise" not in spec.automaton.events and "cruise" in spec.planner.events
    sup = start_pending(spec, robot)
    cruise = sample(events=["cruise"], start=(1.0, 0.0, 0.0))
    cmd = sup.step(0.02, measure(np.zeros(10), cruise, robot), cruise)
    assert cmd.mode == "q0" and cmd.switch.event == "start"


def test_a_later_event_supersedes_a_pending_one(spec, robot):
    sup = start_pending(spec, robot)
    stop = sample(events=["stop"], start=(1.0, 0.0, 0.0))
    assert sup.step(0.02, measure(np.zeros(10), stop, robot), stop).mode == "q4"
    quiet = sample(start=(1.0, 0.0, 0.0))
    assert sup.step(0.04, measure(np.zeros(10), quiet, robot), quiet).mode == "q4"


def test_priority_picks_the_first_enabled_transition(spec, robot):
    b = spec.value("B")
    base = measure(driving_state(robot), sample(), robot)
    both = with_variables(base, beta1=b + 0.1, beta2=0.3, beta3=0.5, beta4=0.5, eta34=0.5,
                          heading_error=0.0)
    sup = settled_in(spec, robot, "q1")
    assert sup.step(1.0, both, sample()).mode == "q2"          # q2 (priority 2) before q3 (priority 3)
    sup = settled_in(spec, robot, "q1")
    cmd = sup.step(1.0, both, sample(events=["stop"]))
    assert cmd.mode == "q4" and cmd.switch.event == "stop"    # the stop event (priority 1) first
    sup = settled_in(spec, robot, "q1")
    only_q3 = with_variables(both, beta4=b + 0.1)
    assert sup.step(1.0, only_q3, sample()).mode == "q3"
    sup = settled_in(spec, robot, "q1")
    assert sup.step(1.0, with_variables(only_q3, heading_error=0.5), sample()).mode == "q1"  # q3 needs the heading


def test_min_dwell_blocks_early_switches(spec, robot):
    b = spec.value("B")
    m = with_variables(measure(driving_state(robot), sample(), robot), beta1=b + 0.1, beta2=b + 0.1,
                       beta3=0.5, beta4=0.5, eta34=0.5, heading_error=0.5)
    sup = Supervisor(starting_in(spec, "q1"))
    dwell = spec.automaton.modes["q1"].min_dwell
    assert dwell > 0
    sup.step(0.0, m, sample())
    assert sup.step(0.5 * dwell, m, sample()).mode == "q1"
    cmd = sup.step(dwell, m, sample())
    assert cmd.mode == "q2" and cmd.switch.time == dwell


def test_hysteresis_holds_the_mode_inside_the_band(spec, robot):
    b = spec.value("B")
    m = measure(driving_state(robot), sample(), robot)
    inside = with_variables(m, beta1=b + 0.02, beta2=b + 0.02, beta3=0.5, beta4=0.5, eta34=0.5, heading_error=0.5)
    beyond = with_variables(inside, beta1=b + 0.06, beta2=b + 0.06)
    sup = settled_in(spec, robot, "q1")
    assert sup.step(1.0, inside, sample()).mode == "q1"
    assert sup.step(1.02, beyond, sample()).mode == "q2"


def test_wheel_commands_are_bumpless_and_within_limits(spec, robot):
    sup = Supervisor(starting_in(spec, "q3"), torques=True)
    limits = robot.limits
    state = driving_state(robot, (0.0, 0.4, 0.0))
    previous = None
    seen = set()
    for k in range(60):
        t = 0.02 * k
        # a reference that swings the motion from sideways to forward: q3 -> q1 (or q2)
        ref = ReferenceSample(np.array([2.0 * t, 0.2, 0.0]), np.array([2.0, 0.0, 0.0]), np.zeros(3))
        cmd = sup.step(t, measure(state, ref, robot), ref)
        seen.add(cmd.mode)
        assert np.max(np.abs(cmd.steering_rates)) <= limits.steering_rate + 1e-12
        assert np.max(np.abs(cmd.torques)) <= limits.drive_torque + 1e-9
        if previous is not None:
            assert np.max(np.abs(cmd.wheel_angles - previous)) <= limits.wheel_angle_step + 1e-12
        previous = cmd.wheel_angles
        state = state.copy()
        state[3:7] += 0.02 * cmd.steering_rates
        state[7:10] += 0.02 * cmd.twist_rate
        state[0:2] += 0.02 * state[7:9]
    assert "q3" in seen and len(seen) > 1


def test_same_ticks_give_the_same_commands(spec, robot):
    def run():
        sup = Supervisor(starting_in(spec, "q3"))
        out = []
        state = driving_state(robot, (0.1, 0.4, 0.0))
        for k in range(20):
            ref = ReferenceSample(np.array([0.1 * k, 0.5, 0.0]), np.array([0.5, 0.0, 0.0]), np.zeros(3))
            cmd = sup.step(0.02 * k, measure(state, ref, robot), ref)
            out.append(np.concatenate([cmd.twist_rate, cmd.steering_rates, cmd.wheel_angles, [cmd.lyapunov]]))
            state = state + 0.02 * np.concatenate([state[7:10], cmd.steering_rates, cmd.twist_rate])
        return np.array(out)

    np.testing.assert_array_equal(run(), run())


def test_lyapunov_value_uses_the_mode_design(spec, robot):
    sup = Supervisor(starting_in(spec, "q3"))
    ref = ReferenceSample(np.array([1.0, 0.5, 0.0]), np.array([0.3, 0.0, 0.0]), np.zeros(3))
    cmd = sup.step(0.0, measure(driving_state(robot, (0.2, 0.0, 0.0)), ref, robot), ref)
    p = spec.automaton.modes["q3"].design.lyapunov
    assert cmd.lyapunov == pytest.approx(float(cmd.error @ p @ cmd.error))
    np.testing.assert_allclose(cmd.error, [1.0, 0.5, 0.1, 0.0])


def _spec_text(old: str, new: str) -> str:
    text = SPEC.read_text(encoding="utf-8")
    assert old in text
    return text.replace(old, new, 1)


def test_unknown_controller_kind_is_located():
    spec = load_spec(_spec_text("controller: stop", "controller: brake"))
    with pytest.raises(SpecError, match=r"modes\.q4\.controller.*unknown controller kind 'brake'"):
        Supervisor(spec)


def test_bad_control_rate_is_located():
    spec = load_spec(_spec_text("control_rate: 50.0", "control_rate: -5"))
    with pytest.raises(SpecError, match=r"simulation\.control_rate.*positive number"):
        Supervisor(spec)


def test_infeasible_design_is_located():
    spec = load_spec(_spec_text("poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}\n    min_dwell: 0.2\n  q2",
                                "poles: [-1.2, -1.2, -1.2, -1.2, -1.8, -1.8]}\n    min_dwell: 0.2\n  q2"))
    with pytest.raises(SpecError, match=r"modes\.q1\.design.*repeated 4 times"):
        Supervisor(spec)


def test_control_period_comes_from_the_spec(spec):
    assert Supervisor(spec).dt == pytest.approx(1.0 / spec.simulation["control_rate"])


def test_torques_are_scaled_into_the_limit(spec, robot):
    """A violent demand (a reference 10 m ahead) in q1 and q3: torques stay within drive_torque."""
    for mode in ("q1", "q3"):
        sup = Supervisor(starting_in(spec, mode), torques=True)
        far = ReferenceSample(np.array([10.0, 0.0, 0.0]), np.array([0.5, 0.0, 0.0]), np.zeros(3))
        cmd = sup.step(0.0, measure(driving_state(robot), far, robot), far)
        assert cmd.mode == mode
        assert np.max(np.abs(cmd.torques)) == pytest.approx(robot.limits.drive_torque)
        # scaling keeps the direction of the unlimited torques
        unlimited = Supervisor(starting_in(spec, mode), robot=dataclasses.replace(
            robot, limits=dataclasses.replace(robot.limits, drive_torque=float("inf"))), torques=True)
        raw = unlimited.step(0.0, measure(driving_state(robot), far, robot), far).torques
        np.testing.assert_allclose(cmd.torques, raw * robot.limits.drive_torque / np.max(np.abs(raw)))


def test_lyapunov_of_another_measurement_leaves_the_supervisor_alone(spec, robot):
    sup = Supervisor(starting_in(spec, "q3"))
    ref = ReferenceSample(np.array([1.0, 0.5, 0.0]), np.array([0.3, 0.0, 0.0]), np.zeros(3))
    m = measure(driving_state(robot, (0.2, 0.0, 0.0)), ref, robot)
    cmd = sup.step(0.0, m, ref)
    assert sup.lyapunov(0.0, m, ref) == pytest.approx(cmd.lyapunov)
    shifted = measure(np.concatenate([[0.1, 0.0, 0.0], m.beta, m.twist]), ref, robot)
    p = spec.automaton.modes["q3"].design.lyapunov
    x = cmd.error - np.array([0.1, 0.0, 0.0, 0.0])
    assert sup.lyapunov(0.0, shifted, ref) == pytest.approx(float(x @ p @ x))
    assert sup.mode == "q3" and sup.switches == ()


def test_wheel_speed_commands_roll_with_the_next_twist(spec, robot):
    sup = Supervisor(starting_in(spec, "q1"))
    state = driving_state(robot, (0.5, 0.05, 0.2))
    ref = ReferenceSample(np.array([0.1, 0.0, 0.05]), np.array([0.5, 0.0, 0.2]), np.zeros(3))
    cmd = sup.step(0.0, measure(state, ref, robot), ref)
    next_twist = state[7:10] + sup.dt * cmd.twist_rate
    np.testing.assert_allclose(cmd.wheel_speeds, robot.J1(cmd.wheel_angles) @ next_twist, atol=1e-12)
    # the commanded angles are the planes of the wheel velocities at the end of the hold
    angles, _ = robot.wheel_states(*next_twist, cmd.wheel_angles)
    np.testing.assert_allclose(cmd.wheel_angles, angles, atol=1e-12)
