"""The supervisor's tick: events, priorities, dwell, hysteresis, bumpless wheel commands, limits."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from automata import load_spec
from automata.errors import SpecError
from hybrid.control.measurement import Measurement, ReferenceSample, measure
from hybrid.plan.reference import Reference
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
    # q3 needs the heading; with q2 not valid either, the turn on the spot (priority 4) takes over
    assert sup.step(1.0, with_variables(only_q3, heading_error=0.5), sample()).mode == "q5"
    sup = settled_in(spec, robot, "q1")
    near_b = with_variables(only_q3, beta1=b + 0.04, heading_error=0.5)   # inside q1's hysteresis band
    assert sup.step(1.0, near_b, sample()).mode == "q1"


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


def test_every_mode_reports_the_v_of_its_certificate(spec, robot):
    """Along the default scenario, each command's V is x^T P x of the active mode's certificate for its
    error: the one the supervisor's form gives bit for bit (the tracking laws compute it themselves), and
    the numpy product to rounding."""
    from hybrid.control.law import quadratic_form
    from hybrid.control.measurement import ReferenceSampler
    from hybrid.plan.format import load_trajectory
    from hybrid.sim.simulator import simulate

    plan = load_trajectory(SPEC.parent / "trajectories" / "default.yaml")
    trace = simulate(spec, plan).trace
    sup = Supervisor(spec, robot=robot)
    sampler = ReferenceSampler(Reference.of(plan), period=sup.dt)
    forms = {name: quadratic_form(m.design.lyapunov) for name, m in spec.automaton.modes.items()}
    seen, previous = set(), None
    for k, t in enumerate(trace["t"]):
        ref = sampler.sample(float(t), previous)
        m = measure([trace[c][k] for c in STATE], ref, robot)
        cmd = sup.step(float(t), m, ref)
        previous = float(t)
        p = spec.automaton.modes[cmd.mode].design.lyapunov
        assert cmd.lyapunov == forms[cmd.mode](cmd.error.tolist())
        assert cmd.lyapunov == pytest.approx(float(cmd.error @ p @ cmd.error), rel=1e-12, abs=1e-15)
        assert sup.lyapunov(float(t), m, ref) == cmd.lyapunov
        if sup.controller(cmd.mode).command(float(t), m, ref, sup._memory).lyapunov is not None:
            seen.add(cmd.mode)
    assert seen >= {"q1", "q2"}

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


# -- saturation report ----------------------------------------------------------------------------------------

def limited(robot, **limits):
    """``robot`` with some of its actuator limits replaced."""
    return dataclasses.replace(robot, limits=dataclasses.replace(robot.limits, **limits))


def kinds(cmd):
    return {(s.actuator, s.wheel) for s in cmd.saturation}


def test_saturation_wheel_speed(spec, robot):
    """Near the wheel-speed limit, a demand to speed up loses its part along the twist: one entry per fast wheel."""
    sup = Supervisor(starting_in(spec, "q3"))
    state = driving_state(robot, (2.99, 0.0, 0.0))
    far = ReferenceSample(np.array([10.0, 0.0, 0.0]), np.array([3.5, 0.0, 0.0]), np.zeros(3))
    cmd = sup.step(0.0, measure(state, far, robot), far)
    assert cmd.mode == "q3"
    assert kinds(cmd) == {("wheel_speed", i) for i in range(4)}
    unlimited = Supervisor(starting_in(spec, "q3"), robot=limited(robot, wheel_speed=float("inf")))
    raw = unlimited.step(0.0, measure(state, far, robot), far)
    assert raw.saturation == ()
    next_twist = state[7:10] + sup.dt * raw.twist_rate
    xs, ys = np.array(robot.xs), np.array(robot.ys)
    speeds = np.hypot(next_twist[0] - next_twist[2] * ys, next_twist[1] + next_twist[2] * xs)
    for s in cmd.saturation:
        assert s.allowed == robot.limits.wheel_speed and s.demanded == pytest.approx(speeds[s.wheel], rel=1e-12)
        assert s.demanded > s.allowed
    # the limit removed the twist rate's part along the twist (the controller asked to speed up)
    assert float(raw.twist_rate @ state[7:10]) > 0.0
    assert abs(float(cmd.twist_rate @ state[7:10])) <= 1e-12


def crooked_q3(spec, robot, beta, *, robot_model=None):
    """A q3 supervisor moving straight ahead at 0.5 m/s, its wheels at ``beta``: they are steered along the motion."""
    sup = Supervisor(starting_in(spec, "q3"), robot=robot_model or robot)
    state = np.concatenate([[0.0, 0.0, 0.0], beta, [0.5, 0.0, 0.0]])
    ref = ReferenceSample(np.zeros(3), np.array([0.5, 0.0, 0.0]), np.zeros(3))
    return sup, sup.step(0.0, measure(state, ref, robot), ref)


def test_saturation_steering_rate(spec, robot):
    """Wheels 0.5 rad off the motion must turn 0.5 rad in one period: 25 rad/s demanded, 3 allowed."""
    sup, cmd = crooked_q3(spec, robot, [0.5, -0.5, 0.0, 0.0])
    top = robot.limits.steering_rate
    assert kinds(cmd) == {("steering_rate", 0), ("steering_rate", 1)}
    for s in cmd.saturation:
        assert s.allowed == top and s.demanded == pytest.approx(0.5 / sup.dt, rel=1e-6)
        assert abs(cmd.steering_rates[s.wheel]) == top
    # the steering rate, not the larger angle-step limit, bounded the step: no wheel_angle_step entry
    assert robot.limits.wheel_angle_step > top * sup.dt


def test_saturation_wheel_angle_step(spec, robot):
    """With an angle-step limit below steering_rate * dt it, not the rate, bounds the step; both are reported
    when both acted, and only it when the rate is within its limit."""
    tight = limited(robot, wheel_angle_step=0.01)
    sup, cmd = crooked_q3(spec, robot, [0.5, 0.03, 0.0, 0.0], robot_model=tight)
    assert kinds(cmd) == {("steering_rate", 0), ("wheel_angle_step", 0), ("wheel_angle_step", 1)}
    step = {s.wheel: s for s in cmd.saturation if s.actuator == "wheel_angle_step"}
    assert step[1].allowed == 0.01 and step[1].demanded == pytest.approx(0.03, rel=1e-6)
    assert step[0].demanded == pytest.approx(0.5, rel=1e-6)      # the angle command steps toward the motion
    np.testing.assert_allclose(np.abs(cmd.wheel_angles - [0.5, 0.03, 0.0, 0.0])[:2], 0.01, rtol=1e-12)
    assert [s.actuator for s in cmd.saturation] == ["steering_rate", "wheel_angle_step", "wheel_angle_step"]


def test_saturation_drive_torque(spec, robot):
    """The violent demand of test_torques_are_scaled_into_the_limit: each wheel beyond 60 N m is reported with
    its unlimited torque."""
    far = ReferenceSample(np.array([10.0, 0.0, 0.0]), np.array([0.5, 0.0, 0.0]), np.zeros(3))
    for mode in ("q1", "q3"):
        m = measure(driving_state(robot), far, robot)
        cmd = Supervisor(starting_in(spec, mode), torques=True).step(0.0, m, far)
        free = limited(robot, drive_torque=float("inf"))
        raw = Supervisor(starting_in(spec, mode), robot=free, torques=True).step(0.0, m, far).torques
        over = {i for i in range(4) if abs(raw[i]) > robot.limits.drive_torque}
        torque = [s for s in cmd.saturation if s.actuator == "drive_torque"]
        assert over and {s.wheel for s in torque} == over
        for s in torque:
            assert s.allowed == robot.limits.drive_torque and s.demanded == pytest.approx(abs(raw[s.wheel]))


def test_saturation_reports_only_limits_that_acted(spec, robot):
    """A demand at the limit (within the relative 1e-9) is no saturation; at rest nothing saturates."""
    sup, cmd = crooked_q3(spec, robot, [0.0, 0.0, 0.0, 0.0])
    assert cmd.saturation == ()
    ref = sample()
    assert Supervisor(spec).step(0.0, measure(np.zeros(10), ref, robot), ref).saturation == ()
    demand = 0.5 / sup.dt                          # wheel 1 must turn 0.5 rad in one period
    for factor in (1.0 + 1e-10, 1.0 - 1e-10):      # at the limit, or beyond it by less than the relative 1e-9
        edge = limited(robot, steering_rate=demand * factor, wheel_angle_step=1.0)
        assert crooked_q3(spec, robot, [0.5, 0.0, 0.0, 0.0], robot_model=edge)[1].saturation == ()
    beyond = limited(robot, steering_rate=demand * (1.0 - 1e-8), wheel_angle_step=1.0)
    assert kinds(crooked_q3(spec, robot, [0.5, 0.0, 0.0, 0.0], robot_model=beyond)[1]) == {("steering_rate", 0)}


def test_saturation_is_exported():
    import hybrid
    from hybrid.actuation import Saturation

    assert hybrid.Saturation is Saturation and "Saturation" in hybrid.__all__
    s = Saturation("drive_torque", 2, 70.0, 60.0)
    assert s.to_dict() == {"actuator": "drive_torque", "wheel": 2, "demanded": 70.0, "allowed": 60.0}
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.wheel = 1


# -- the default scenario against frozen commands (re-frozen with the rest modes' holonomic law) ------------------

FROZEN = Path(__file__).resolve().parent / "data" / "default_scenario_ticks.npz"
EVERY = 10          # the frozen file keeps every 10th tick
STATE = ("x", "y", "theta", "beta1", "beta2", "beta3", "beta4", "vx", "vy", "omega")
TRACE = STATE + ("beta_cmd1", "beta_cmd2", "beta_cmd3", "beta_cmd4", "steering_rate1", "steering_rate2",
                 "steering_rate3", "steering_rate4", "torque1", "torque2", "torque3", "torque4", "V")


def command_row(c):
    """A command's fields as one row (the layout of the frozen file)."""
    tq = np.zeros(4) if c.torques is None else c.torques
    err = np.pad(np.asarray(c.error, float), (0, 6 - len(c.error)), constant_values=np.nan)
    return np.concatenate([[c.time, c.nu, c.lyapunov, float(c.singular)], c.zeta, c.steering_rates, c.wheel_angles,
                           c.wheel_speeds, c.twist_rate, tq, err])


@pytest.mark.parametrize("plant", ["kinematic", "dynamic"])
def test_default_scenario_replays_the_frozen_commands(spec, robot, plant, monkeypatch):
    """The default scenario (simulated, then its ticks replayed through a fresh supervisor) gives the trace and
    the commands recorded by the numpy implementation of the tick (to 1e-12), and on the nominal plant no
    actuator limit ever acts. The kinematic plant runs under the rule of the time of freezing (the body moves
    with the drive twist; tests/test_plants.py bounds what the wheels' forward kinematics change)."""
    from hybrid.control.measurement import ReferenceSampler
    from hybrid.plan.format import load_trajectory
    from hybrid.robot import kinematics
    from hybrid.sim.simulator import simulate

    if plant == "kinematic":
        monkeypatch.setattr(kinematics.RigidFit, "rolling", lambda self, c, s, drive, factors=None: tuple(drive))
        monkeypatch.setattr(kinematics.RigidFit, "rolling4", lambda self, *cs_and_drive: tuple(cs_and_drive[8:]))
        monkeypatch.setattr(kinematics, "ROLLING4_CODE", "rx, ry, rw = vx, vy, om\n")     # the exact hold's fit

    frozen = np.load(FROZEN)
    plan = load_trajectory(SPEC.parent / "trajectories" / "default.yaml")
    trace = simulate(spec, plan, plant=plant).trace
    assert list(trace["mode"]) == list(frozen[f"{plant}_modes"])
    np.testing.assert_allclose(np.column_stack([trace[c] for c in TRACE])[::EVERY], frozen[f"{plant}_trace"],
                               rtol=1e-12, atol=1e-12)
    sup = Supervisor(spec, robot=robot, torques=plant == "dynamic")
    sampler = ReferenceSampler(Reference.of(plan), period=sup.dt)
    rows, previous = [], None
    for k, t in enumerate(trace["t"]):
        t = float(t)
        ref = sampler.sample(t, previous)
        cmd = sup.step(t, measure([trace[c][k] for c in STATE], ref, robot), ref)
        assert cmd.saturation == (), (t, cmd.saturation)
        rows.append(command_row(cmd))
        previous = t
    np.testing.assert_allclose(np.array(rows)[::EVERY], frozen[f"{plant}_commands"], rtol=1e-12, atol=1e-12)


# -- inputs that are not finite numbers ---------------------------------------------------------------------------

@pytest.mark.parametrize(("where", "index", "label"), [
    ("state", 1, r"measurement\.pose\[1\] \(Y\)"),
    ("state", 5, r"measurement\.beta\[2\] \(beta3\)"),
    ("state", 9, r"measurement\.twist\[2\] \(omega\)"),
    ("pose", 2, r"reference\.pose\[2\] \(theta\)"),
    ("velocity", 0, r"reference\.velocity\[0\] \(x_dot\)"),
    ("acceleration", 1, r"reference\.acceleration\[1\] \(y_ddot\)"),
])
@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf"), 3e12])
def test_non_finite_or_absurd_input_is_a_located_value_error(spec, robot, where, index, label, bad):
    from hybrid.inputs import InputError

    sup = settled_in(spec, robot, "q1")
    state = driving_state(robot)
    vectors = {"pose": np.zeros(3), "velocity": np.array([0.5, 0.0, 0.2]), "acceleration": np.zeros(3)}
    if where == "state":
        state[index] = bad
    else:
        vectors[where][index] = bad
    ref = ReferenceSample(vectors["pose"], vectors["velocity"], vectors["acceleration"])
    m = Measurement(state[0:3], state[3:7], state[7:10], measure(driving_state(robot), ref, robot).variables)
    before = (sup.mode, sup.switches, list(sup._wheel_command))
    expected = "finite number" if math.isfinite(bad) else r": found -?(nan|inf); expected a finite number"
    with pytest.raises(ValueError, match=label + ".*" + expected) as info:
        sup.step(1.0, m, ref)
    assert isinstance(info.value, InputError)
    assert (sup.mode, sup.switches, list(sup._wheel_command)) == before


@pytest.mark.parametrize("bad", [float("nan"), 2e12])
def test_non_finite_guard_variable_is_a_located_value_error(spec, robot, bad):
    m = with_variables(measure(driving_state(robot), sample(), robot), eta12=bad)
    with pytest.raises(ValueError, match=r"measurement\.variables\['eta12'\]: found "):
        settled_in(spec, robot, "q1").step(1.0, m, sample())


def test_large_but_plausible_inputs_pass(spec, robot):
    """Components near the bound (whose norm exceeds it) are accepted: only a component beyond 1e12 is refused."""
    state = driving_state(robot)
    state[0:2] = 0.9e12
    ref = ReferenceSample(np.array([0.9e12, 0.9e12, 0.0]), np.array([0.5, 0.0, 0.2]), np.zeros(3))
    cmd = settled_in(spec, robot, "q1").step(1.0, measure(state, ref, robot), ref)
    assert np.isfinite(cmd.twist_rate).all()


def test_supervisors_of_one_spec_share_generated_code_not_state(spec):
    """Generated tick functions are compiled once per source text (automata.expressions.compiled): a second
    supervisor of the spec reuses the code objects, yet each function reads its own supervisor's objects."""
    from automata.expressions import compiled

    a, b = Supervisor(spec), Supervisor(spec)
    assert a._actuator.apply.__code__ is b._actuator.apply.__code__
    assert a._actuator.apply.__globals__["speeds"].__self__ is a._actuator
    assert b._actuator.apply.__globals__["speeds"].__self__ is b._actuator
    for name, (_, _, first, _, _) in a._outgoing.items():
        assert first.__code__ is b._outgoing[name][2].__code__
    assert compiled("x = 1\n", "<t>") is compiled("x = 1\n", "<t>")
    assert compiled("x = 1\n", "<t>") is not compiled("x = 2\n", "<t>")
