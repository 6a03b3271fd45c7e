"""Plants and realism: state layout, no-slip motion, limits, servo lag, slip, sensor noise."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

from automata import load_spec
from automata.errors import SpecError
from hybrid.plant.models import BETA, POSE, STATE_SIZE, TWIST, Actuation, KinematicPlant, TorquePlant, make_state
from hybrid.plant.realism import Realism, SlipProcess
from hybrid.robot.model import Robot
from hybrid.settings import settings_of

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"
TEXT = SPEC.read_text()
ROBOT = Robot.from_spec(yaml.safe_load(TEXT)["robot"])
FREE = Robot(xs=ROBOT.xs, ys=ROBOT.ys)                       # no limits


def test_state_layout():
    s = make_state((1.0, 2.0, 0.3), (0.1, 0.2, 0.3, 0.4), (0.5, 0.6, 0.7))
    assert s.shape == (STATE_SIZE,)
    np.testing.assert_array_equal(s[POSE], [1.0, 2.0, 0.3])
    np.testing.assert_array_equal(s[BETA], [0.1, 0.2, 0.3, 0.4])
    np.testing.assert_array_equal(s[TWIST], [0.5, 0.6, 0.7])


def test_actuation_shapes():
    act = Actuation(steering_rates=[1, 2, 3, 4], twist_rate=(0, 0, 1))
    assert act.steering_rates.dtype == float and act.torques is None
    with pytest.raises(ValueError, match=r"steering_rates: expected shape \(4,\), found \(3,\)"):
        Actuation(steering_rates=[1, 2, 3])
    with pytest.raises(ValueError, match=r"twist_rate: expected shape \(3,\)"):
        Actuation(twist_rate=[1, 2])
    with pytest.raises(ValueError, match=r"torques: expected shape \(4,\)"):
        Actuation(torques=[1.0])


def test_pose_rate_is_the_rotated_twist():
    theta = 0.7
    s = make_state((0, 0, theta), FREE.wheel_states(0.5, 0.2, 0.1)[0], (0.5, 0.2, 0.1))
    ds = KinematicPlant(FREE).derivative(0.0, s, Actuation(twist_rate=(0.1, 0.2, 0.3)))
    c, sn = math.cos(theta), math.sin(theta)
    np.testing.assert_allclose(ds[POSE], [c * 0.5 - sn * 0.2, sn * 0.5 + c * 0.2, 0.1])
    np.testing.assert_allclose(ds[TWIST], [0.1, 0.2, 0.3])


def _twist_rate(t):
    """A smooth body-twist rate: the motion both kinematic tests follow."""
    return np.array([0.2 * math.cos(t), 0.3 * math.sin(0.5 * t), 0.2 * math.cos(0.7 * t)])


def _consistent_motion(plant):
    """``(rhs, s0)``: the plant driven by :func:`_twist_rate` with steering rates consistent with it."""
    def rhs(t, s):
        rate = _twist_rate(t)
        act = Actuation(steering_rates=FREE.wheel_angle_rates(s[BETA], s[TWIST], rate), twist_rate=rate)
        return plant.derivative(t, s, act)

    w0 = np.array([0.5, 0.1, 0.2])
    return rhs, make_state((0, 0, 0), FREE.wheel_states(*w0)[0], w0)


def test_no_slip_along_a_kinematic_motion():
    plant = KinematicPlant(FREE)
    rhs, s0 = _consistent_motion(plant)
    sol = solve_ivp(rhs, (0.0, 10.0), s0, rtol=1e-10, atol=1e-12, dense_output=True)
    residuals = [plant.no_slip_residual(sol.sol(t)) for t in np.linspace(0, 10, 101)]
    assert max(residuals) <= 1e-7
    # the same motion without steering slides: the residual is a real measure
    frozen = solve_ivp(lambda t, s: plant.derivative(t, s, Actuation(twist_rate=_twist_rate(t))),
                       (0.0, 2.0), s0, rtol=1e-8)
    assert plant.no_slip_residual(frozen.y[:, -1]) > 1e-3


def test_steering_rate_limit():
    plant = KinematicPlant(ROBOT)
    ds = plant.derivative(0.0, make_state(), Actuation(steering_rates=[5.0, -5.0, 1.0, -10.0]))
    np.testing.assert_allclose(ds[BETA], [3.0, -3.0, 1.0, -3.0])


def test_steering_lag_is_a_first_order_servo():
    lag = 0.2
    plant = KinematicPlant(FREE, Realism(steering_lag=lag))
    target = np.array([0.3, -0.2, 0.1, 0.5])
    act = Actuation(steering_angles=target, steering_rates=np.full(4, 100.0))
    sol = solve_ivp(lambda t, s: plant.derivative(t, s, act), (0.0, 0.5), make_state(), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(sol.y[BETA, -1], target * (1 - math.exp(-0.5 / lag)), atol=1e-8)
    wrapped = plant.steering_rates(np.array([3.0, 0, 0, 0]), Actuation(steering_angles=[-3.0, 0, 0, 0]))
    assert wrapped[0] == pytest.approx((2 * math.pi - 6.0) / lag)       # the short way round


def test_wheel_speed_limit_in_the_kinematic_plant():
    plant = KinematicPlant(ROBOT)
    fast = make_state(twist=(3.0, 0.0, 0.0))
    ds = plant.derivative(0.0, fast, Actuation(twist_rate=(1.0, 0.5, 0.0)))
    np.testing.assert_allclose(ds[TWIST], [0.0, 0.5, 0.0])
    slow = make_state(twist=(1.0, 0.0, 0.0))
    np.testing.assert_allclose(plant.derivative(0.0, slow, Actuation(twist_rate=(1.0, 0.5, 0.0)))[TWIST],
                               [1.0, 0.5, 0.0])
    braking = plant.derivative(0.0, fast, Actuation(twist_rate=(-1.0, 0.0, 0.0)))
    np.testing.assert_allclose(braking[TWIST], [-1.0, 0.0, 0.0])


def test_drive_torque_and_wheel_speed_limits_in_the_torque_plant():
    plant = TorquePlant(ROBOT)
    s = make_state(twist=(1.0, 0.0, 0.0))
    np.testing.assert_allclose(plant.torques(s, np.zeros(4), Actuation(torques=[100, -100, 30, 0])),
                               [60, -60, 30, 0])
    fast = make_state(twist=(3.0, 0.0, 0.0))
    np.testing.assert_allclose(plant.torques(fast, np.zeros(4), Actuation(torques=[10, -10, 10, -10])),
                               [0, -10, 0, -10])


def test_torque_plant_realizes_twist_rate_without_torques():
    beta = np.zeros(4)
    s = make_state(beta=beta, twist=(0.5, 0.0, 0.0))
    ds = TorquePlant(FREE).derivative(0.0, s, Actuation(twist_rate=(0.4, 0.0, 0.0)))
    np.testing.assert_allclose(ds[TWIST], [0.4, 0.0, 0.0], atol=1e-12)


def test_slip_perturbs_the_motion_reproducibly():
    s = make_state(beta=FREE.wheel_states(0.5, 0.0, 0.2)[0], twist=(0.5, 0.0, 0.2))
    ideal = KinematicPlant(FREE).derivative(0.3, s, Actuation())
    first = KinematicPlant(FREE, Realism(slip=0.1, seed=3)).derivative(0.3, s, Actuation())
    again = KinematicPlant(FREE, Realism(slip=0.1, seed=3)).derivative(0.3, s, Actuation())
    other = KinematicPlant(FREE, Realism(slip=0.1, seed=4)).derivative(0.3, s, Actuation())
    np.testing.assert_array_equal(first, again)
    assert not np.allclose(first[POSE], ideal[POSE]) and not np.allclose(first[POSE], other[POSE])
    np.testing.assert_array_equal(first[TWIST], ideal[TWIST])


def test_slip_process_statistics_and_piecewise_constancy():
    slip = SlipProcess(std=0.05, interval=0.1, seed=1)
    np.testing.assert_array_equal(slip.factors(0.01), slip.factors(0.09))
    assert not np.array_equal(slip.factors(0.01), slip.factors(0.11))
    draws = np.array([slip.factors(0.1 * k + 0.05) for k in range(-200, 800)])
    assert abs(draws.mean() - 1.0) < 0.005 and abs(draws.std() - 0.05) < 0.005
    np.testing.assert_array_equal(SlipProcess(0.0, 0.1, 0).factors(1.0), np.ones(4))


def test_measure_adds_seeded_sensor_noise_and_wraps_angles():
    plant = KinematicPlant(FREE, Realism(position_noise=0.02, heading_noise=0.01))
    s = make_state((1.0, 2.0, 0.5), (4.0, -4.0, math.pi, 0.0), (0.1, 0.2, 0.3))
    first = plant.measure(s, np.random.default_rng(7))
    np.testing.assert_array_equal(first, plant.measure(s, np.random.default_rng(7)))
    np.testing.assert_allclose(first[BETA], [4.0 - 2 * math.pi, 2 * math.pi - 4.0, math.pi, 0.0])
    np.testing.assert_array_equal(first[TWIST], s[TWIST])
    samples = np.array([plant.measure(s, None)[:3] for _ in range(4000)])
    np.testing.assert_allclose(samples.std(axis=0), [0.02, 0.02, 0.01], rtol=0.06)
    quiet = KinematicPlant(FREE).measure(s, np.random.default_rng(0))
    np.testing.assert_array_equal(quiet[POSE], s[POSE])


def test_realism_from_the_default_spec_is_ideal():
    realism = settings_of(load_spec(SPEC)).simulation.realism
    assert realism == Realism() and realism.ideal
    full = Realism.from_spec({"mass_mismatch": -0.2, "steering_lag": 0.1, "slip": 0.05,
                              "sensor_noise": {"position": 0.01, "heading": 0.002}, "seed": 5})
    assert (full.mass_mismatch, full.steering_lag, full.position_noise, full.seed) == (-0.2, 0.1, 0.01, 5)
    assert not full.ideal


BAD = [
    ("steering_lag: 0.0", "steering_lag: -0.1", "simulation.realism.steering_lag", "expected a non-negative number"),
    ("slip: 0.0 ", "slip: -1.0 ", "simulation.realism.slip", "expected a non-negative number"),
    ("mass_mismatch: 0.0", "mass_mismatch: -1.0", "simulation.realism.mass_mismatch",
     "expected a number greater than -1"),
    ("mass_mismatch: 0.0", "mass_mismatch: heavy", "simulation.realism.mass_mismatch", "expected a number"),
    ("seed: 0", "seed: 1.5", "simulation.realism.seed", "expected a non-negative integer, found 1.5"),
    ("steering_lag: 0.0", "steering_lagg: 0.0", "simulation.realism.steering_lagg",
     "unknown key 'steering_lagg' (did you mean 'steering_lag'?)"),
    ("{position: 0.0, heading: 0.0}", "{position: 0.0, headin: 0.0}", "simulation.realism.sensor_noise.headin",
     "unknown key 'headin' (did you mean 'heading'?)"),
    ("{position: 0.0, heading: 0.0}", "{position: -0.1, heading: 0.0}", "simulation.realism.sensor_noise.position",
     "expected a non-negative number"),
    ("seed: 0", "seed: 0\n    slip_interval: 0.0", "simulation.realism.slip_interval", "expected a positive number"),
]


@pytest.mark.parametrize("old, new, path, message", BAD, ids=[b[2].rsplit(".", 1)[1] + ":" + b[3][:20] for b in BAD])
def test_bad_realism_raises_located_spec_errors(old, new, path, message):
    assert old in TEXT
    spec = load_spec(TEXT.replace(old, new, 1))
    with pytest.raises(SpecError) as info:
        settings_of(spec)
    assert message in info.value.message
    assert info.value.where.startswith("<string>:") and info.value.where.endswith(f": {path}")


def test_realism_plain_dict_errors():
    with pytest.raises(SpecError, match="expected a finite number") as info:
        Realism.from_spec({"slip": math.nan})
    assert info.value.where == "simulation.realism.slip"


# -- plants that obey the wheels ----------------------------------------------------------

TRAJECTORIES = sorted((SPEC.parent / "trajectories").glob("*.yaml"))


def _rigid_rhs(plant, twist_rate):
    """Today's rule, written out: the body moves with the drive twist, the wheels follow the ICR."""
    def rhs(t, s):
        rate = twist_rate(t)
        c, sn = math.cos(s[2]), math.sin(s[2])
        w = s[TWIST]
        return np.concatenate(([c * w[0] - sn * w[1], sn * w[0] + c * w[1], w[2]],
                               FREE.wheel_angle_rates(s[BETA], w, rate), rate))
    return rhs


def test_consistent_commands_reproduce_the_rigid_motion():
    plant = KinematicPlant(FREE)
    rhs, s0 = _consistent_motion(plant)
    grid = np.linspace(0.0, 10.0, 51)
    wheels = solve_ivp(rhs, (0.0, 10.0), s0, rtol=1e-12, atol=1e-12, t_eval=grid)
    rigid = solve_ivp(_rigid_rhs(plant, _twist_rate), (0.0, 10.0), s0, rtol=1e-12, atol=1e-12, t_eval=grid)
    assert np.max(np.abs(wheels.y - rigid.y)) <= 1e-9
    assert max(plant.body_twist(0.0, wheels.y[:, k])[1] for k in range(len(grid))) <= 1e-9


def test_body_twist_and_misfit():
    plant = KinematicPlant(FREE)
    w = (0.6, -0.2, 0.3)
    agree = make_state(beta=FREE.wheel_states(*w)[0], twist=w)
    twist, misfit = plant.body_twist(0.0, agree)
    np.testing.assert_allclose(twist, w, atol=1e-14)
    assert misfit <= 1e-14
    # wheels straight ahead: only the rolling parts of the drive twist's wheel velocities survive
    straight = make_state(twist=w)
    twist, misfit = plant.body_twist(0.0, straight)
    v = np.array([[w[0] - w[2] * y, 0.0] for y in FREE.ys]).ravel()
    rows = np.array([r for x, y in zip(FREE.xs, FREE.ys) for r in ((1.0, 0.0, -y), (0.0, 1.0, x))])
    fit, res, *_ = np.linalg.lstsq(rows, v, rcond=None)
    np.testing.assert_allclose(twist, fit, atol=1e-14)
    assert misfit == pytest.approx(math.sqrt(res[0]), abs=1e-12) and misfit > 0.1
    ds = plant.derivative(0.0, straight, Actuation())
    np.testing.assert_allclose(ds[POSE], twist, atol=1e-14)             # heading 0: the pose rate is that twist
    # the torque plant's twist is the body twist (the dynamics keep the sliding constraints)
    np.testing.assert_allclose(TorquePlant(FREE).body_twist(0.0, straight)[0], w)


def test_a_steering_rate_limit_changes_the_kinematic_motion():
    """The wheels must turn by pi/2 to drive sideways: a slower servo takes the robot less far sideways."""
    def run(robot, lag=0.0):
        plant = KinematicPlant(robot, Realism(steering_lag=lag))
        act = Actuation(steering_rates=np.full(4, 20.0), steering_angles=np.full(4, math.pi / 2))

        def rhs(t, s):
            rates = np.where(s[BETA] < math.pi / 2, 20.0, 0.0)         # turn to pi/2, then hold
            return plant.derivative(t, s, Actuation(steering_rates=rates, steering_angles=act.steering_angles))

        s0 = make_state(twist=(0.0, 0.5, 0.0))
        return solve_ivp(rhs, (0.0, 1.0), s0, rtol=1e-9, atol=1e-12, max_step=0.005).y[:, -1]

    fast, limited, lagged = run(FREE), run(ROBOT), run(FREE, lag=0.2)
    # closed form: parallel wheels turning at rate r realize 0.5 sin(b) (cos b, sin b) while b = r t < pi/2,
    # so x(1) = 0.25 / r and y(1) = 0.5 (1 - pi / (4 r)); the limit cuts r from 20 to 3 rad/s
    for state, r in ((fast, 20.0), (limited, ROBOT.limits.steering_rate)):
        assert state[0] == pytest.approx(0.25 / r, abs=1e-6)
        assert state[1] == pytest.approx(0.5 * (1.0 - math.pi / (4.0 * r)), abs=1e-6)
        assert state[2] == pytest.approx(0.0, abs=1e-12)
    assert lagged[1] < fast[1] - 0.05                                  # the lagged servo also holds it back


@pytest.mark.parametrize("path", TRAJECTORIES, ids=[p.stem for p in TRAJECTORIES])
def test_nominal_runs_reproduce_the_drive_twist_rule(path, monkeypatch):
    """Every shipped trajectory on the nominal kinematic plant: the wheels' forward kinematics against
    the former rule (the body moves with the drive twist; the rigid run reproduces the former traces to
    1e-14).

    The two rules coincide where the commanded twist runs across the commanded wheels. Two things break
    that, by design, and the test allows exactly these two: (1) the rest modes' steering rates are
    regularized below their wheel-speed floor (``hybrid.control.holonomic``: ``s`` = 0.01 m/s keeps a wheel at
    rest where it points), so while a rest mode starts or stops slowly the wheels do not follow the drive
    twist; (2) a steering-rate limit that acts in a hold clips wheel by wheel, which leaves them off one
    ICR (early_stop's start 1 m off the line). Elsewhere the wheel-obeying plant's misfit stays at
    1e-6 m/s. Where the former run's
    commands were consistent at every tick (its ``slip`` at most 1e-6 m/s) the runs agree tick for tick;
    elsewhere the wheels lose the sideways part the former rule realized and the paths differ by up to
    2 cm. Both rules reach the goal within the rest modes' targets (1 cm, 0.5 deg)."""
    from hybrid.control.holonomic import DEFAULT_SPEED_FLOOR
    from hybrid.robot import kinematics
    from hybrid.sim.simulator import simulate

    spec = load_spec(SPEC)
    wheels = simulate(spec, path, plant="kinematic", progress=False)
    monkeypatch.setattr(kinematics.RigidFit, "rolling", lambda self, c, s, drive, factors=None: tuple(drive))
    monkeypatch.setattr(kinematics.RigidFit, "rolling4", lambda self, *cs_and_drive: tuple(cs_and_drive[8:]))
    monkeypatch.setattr(kinematics, "ROLLING4_CODE", "rx, ry, rw = vx, vy, om\n")     # the exact hold's fit
    rigid = simulate(spec, path, plant="kinematic", progress=False)
    a, b = wheels.trace, rigid.trace
    new, old = wheels.summary(), rigid.summary()
    assert new["completed"] and old["completed"] and new["modes_visited"] == old["modes_visited"]
    for s in (new, old):
        assert s["final_position_error_m"] <= 0.01 and s["final_heading_error_rad"] <= math.radians(0.5)
    limit = ROBOT.limits.steering_rate
    rates = np.column_stack([a[f"steering_rate{i}"] for i in range(1, 5)])
    speeds = np.column_stack([a[f"wheel_speed{i}"] for i in range(1, 5)])
    limited = np.max(np.abs(rates), axis=1) >= limit * (1 - 1e-9)
    slow = (np.min(np.abs(speeds), axis=1) < DEFAULT_SPEED_FLOOR) & np.isin(a["mode"], ["q0", "q4"])
    excused = limited[:-1] | slow[:-1] | slow[1:]           # row k + 1 is the state after the hold of row k
    assert np.max(a["misfit"][1:][~excused], initial=0.0) <= 1e-6
    n = min(len(a["t"]), len(b["t"]))
    gap = max(np.max(np.abs(a[c][:n] - b[c][:n])) for c in ("x", "y", "theta"))
    if np.max(b["slip"]) <= 1e-6:
        assert [(e.time, e.target) for e in wheels.switches] == [(e.time, e.target) for e in rigid.switches]
        assert len(a["t"]) == len(b["t"]) and gap <= 5e-5
        assert abs(new["final_position_error_m"] - old["final_position_error_m"]) <= 1e-6
        assert abs(new["final_heading_error_rad"] - old["final_heading_error_rad"]) <= 1e-6
    else:
        assert gap <= 0.02


def test_end_hold_sets_the_twist_the_wheels_realize():
    plant = KinematicPlant(FREE)
    w = (0.6, -0.2, 0.3)
    agree = make_state((1.0, 2.0, 0.3), FREE.wheel_states(*w)[0], w)
    np.testing.assert_allclose(plant.end_hold(0.0, agree), agree, atol=1e-14)
    crossed = make_state((1.0, 2.0, 0.3), np.zeros(4), w)
    settled = plant.end_hold(0.0, crossed)
    np.testing.assert_array_equal(settled[:7], crossed[:7])
    np.testing.assert_allclose(settled[TWIST], plant.body_twist(0.0, crossed)[0], atol=1e-15)
    assert settled[8] == pytest.approx(0.0, abs=1e-15)                 # straight wheels: no sideways motion
    np.testing.assert_array_equal(TorquePlant(FREE).end_hold(0.0, crossed), crossed)


def test_the_float_rk4_is_numpy_rk4_bit_for_bit_and_of_order_four():
    """The loop's RK4 on floats gives the same bits as the classical RK4 written on arrays,
    and its error on ``s' = A s`` (closed form by the matrix exponential) falls as h^4."""
    from scipy.linalg import expm

    from hybrid.loop import _rk4_values, rk4_segment

    a = np.array([[0.0, 1.0, 0.0], [-4.0, -0.3, 0.2], [0.1, 0.0, -1.0]])

    def numpy_rk4(s, h, n):
        for _ in range(n):
            k1 = a @ s
            k2 = a @ (s + (0.5 * h) * k1)
            k3 = a @ (s + (0.5 * h) * k2)
            k4 = a @ (s + h * k3)
            s = s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return s

    s0 = np.array([1.0, -0.5, 0.25])
    floats = _rk4_values(lambda t, s: (a @ np.array(s)).tolist(), 0.0, s0.tolist(), 0.7, 7)
    assert floats == numpy_rk4(s0, 0.7 / 7, 7).tolist()
    assert rk4_segment(lambda t, s: a @ s, 0.0, s0, 0.7, 7).tolist() == floats
    exact = expm(0.7 * a) @ s0
    errors = [np.linalg.norm(rk4_segment(lambda t, s: a @ s, 0.0, s0, 0.7, n) - exact) for n in (8, 16)]
    assert 12.0 < errors[0] / errors[1] < 20.0                  # 2^4 = 16


@pytest.mark.parametrize("plant_type", [KinematicPlant, TorquePlant])
def test_the_float_plant_methods_are_the_array_methods(plant_type):
    """derivative_values / measure_values / end_hold_values on lists give the array methods' values,
    and an Actuation from floats builds the same arrays when they are read."""
    plant = plant_type(ROBOT, Realism(position_noise=0.01, heading_noise=0.02, seed=3))
    s = make_state((1.0, -2.0, 0.4), (0.1, 0.2, -0.1, 7.0), (0.4, 0.05, 0.2))
    act = Actuation.of_values([0.1, -0.2, 0.3, 0.0], [0.2, 0.3, 0.0, 7.1], [0.3, -0.1, 0.05],
                              None if plant_type is KinematicPlant else [2.0, -1.0, 0.5, 1.5])
    assert "steering_rates" not in act.__dict__                 # built on first read
    full = Actuation(act.values[0], act.values[1], act.values[2], act.values[3])
    np.testing.assert_array_equal(act.steering_angles, full.steering_angles)
    assert act.twist_rate.tolist() == act.values[2] and act.steering_rates is act.steering_rates
    with pytest.raises(AttributeError):
        _ = act.nonexistent
    assert list(plant.derivative_values(0.0, s.tolist(), act)) == plant.derivative(0.0, s, full).tolist()
    assert plant.end_hold_values(0.02, s.tolist()) == plant.end_hold(0.02, s).tolist()
    first = plant.measure(s, np.random.default_rng(5))
    assert plant.measure_values(s.tolist(), np.random.default_rng(5)) == first.tolist()


def test_the_float_rk4_of_a_plant_state_is_numpy_rk4_bit_for_bit():
    """A state of 10 floats (the plant's, written out in ``_rk4_step10``) gives the bits of the
    classical RK4 on arrays, for a nonlinear, time-dependent right-hand side."""
    from hybrid.loop import _rk4_values

    a = np.random.default_rng(11).standard_normal((10, 10)) * 0.5

    def rhs(t, s):
        return a @ np.sin(s) + math.cos(3.0 * t)

    def numpy_rk4(s, h, n):
        t = 0.1
        for _ in range(n):
            k1 = rhs(t, s)
            k2 = rhs(t + 0.5 * h, s + (0.5 * h) * k1)
            k3 = rhs(t + 0.5 * h, s + (0.5 * h) * k2)
            k4 = rhs(t + h, s + h * k3)
            s = s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            t += h
        return s

    s0 = np.linspace(-1.0, 1.3, 10)
    floats = _rk4_values(lambda t, s: rhs(t, np.array(s)).tolist(), 0.1, s0.tolist(), 0.3, 3)
    assert floats == numpy_rk4(s0, 0.3 / 3, 3).tolist()
