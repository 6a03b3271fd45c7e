"""Float-backed records: the tick's floats stored, numpy arrays for users, frozen."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hybrid.control.law import ControlOutput
from hybrid.control.measurement import Measurement, ReferenceSample, measure
from hybrid.records import floats_of
from hybrid.supervisor import Supervisor


def test_command_fields_are_arrays_for_users_and_floats_for_the_tick(spec, robot):
    ref = ReferenceSample.at_rest((0.0, 0.0, 0.0))
    cmd = Supervisor(spec).step(0.0, measure(np.zeros(10), ref, robot), ref)
    for name, size in (("zeta", 2), ("steering_rates", 4), ("wheel_angles", 4), ("wheel_speeds", 4),
                       ("twist_rate", 3), ("error", len(spec.automaton.modes[cmd.mode].design.state_names))):
        value = getattr(cmd, name)
        assert isinstance(value, np.ndarray) and value.shape == (size,) and value.dtype == float, name
        assert getattr(cmd, name) is value                          # built once
        assert list(floats_of(cmd, name)) == value.tolist()
    assert cmd.torques is None and floats_of(cmd, "torques") is None
    with pytest.raises(dataclasses.FrozenInstanceError):
        cmd.mode = "q1"
    with pytest.raises(dataclasses.FrozenInstanceError):
        del cmd.time
    act = cmd.actuation
    np.testing.assert_array_equal(act.steering_rates, cmd.steering_rates)
    assert act.values[0] == cmd.steering_rates.tolist()


def test_measurement_and_reference_sample_from_floats_or_arrays(spec, robot):
    state = np.arange(10, dtype=float) / 10.0
    ref = ReferenceSample.of_values(tuple(range(9)), frozenset({"stop"}))
    assert isinstance(ref.pose, np.ndarray) and ref.acceleration.tolist() == [6.0, 7.0, 8.0]
    assert ref.events == {"stop"} and ref.rest_pose is None
    m = measure(state, ref, robot)
    np.testing.assert_array_equal(np.concatenate([m.pose, m.beta, m.twist]), state)
    assert list(m.values) == state.tolist()
    given = Measurement(state[0:3], state[3:7], state[7:10], m.variables)
    assert np.shares_memory(given.pose, state)                                    # stored as given
    assert given.values == tuple(state.tolist())
    np.testing.assert_allclose(given.velocity, m.velocity)
    arrays = ReferenceSample(np.ones(3), np.zeros(3), np.zeros(3))
    assert arrays.values == (1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        arrays.pose = np.zeros(3)


def test_floats_of_reads_any_object_with_array_attributes():
    out = ControlOutput(np.array([1.0, 2.0, 3.0]), [0.0] * 4, [0.5, 0.5])
    assert floats_of(out, "twist_rate") == [1.0, 2.0, 3.0] and out.zeta.tolist() == [0.0, 0.0]

    class Plain:
        twist_rate = np.array([4.0, 5.0, 6.0])

    assert floats_of(Plain(), "twist_rate") == [4.0, 5.0, 6.0]


def test_a_tick_carries_the_loops_floats_and_shows_an_array(spec):
    """The loop's Tick keeps the state as the 10 floats the loop carries; ``state`` is their array,
    and the measurement is that of the plant's sensor reading of it (the nominal plant: no noise)."""
    from hybrid.loop import ClosedLoop
    from hybrid.plan.format import load_trajectory
    from hybrid.settings import settings_of

    plan = load_trajectory("hybridctl_trajectory: 1\nwaypoints: [{x: 0, y: 0}, {x: 2, y: 0, speed: 0.5}]\n")
    loop = ClosedLoop(spec, plan)
    robot = settings_of(spec).robot
    for _, tick in zip(range(40), loop.ticks(5.0)):
        raw = floats_of(tick, "state")
        assert isinstance(raw, list) and len(raw) == 10
        assert isinstance(tick.state, np.ndarray) and tick.state.tolist() == raw
        assert measure(loop.model.measure(tick.state), tick.reference, robot).variables == tick.measured.variables
    with pytest.raises(dataclasses.FrozenInstanceError):
        tick.state = None


def test_a_deferred_vector_is_computed_on_the_first_read_only(spec, robot):
    ref = ReferenceSample.at_rest((0.0, 0.0, 0.0))
    cmd = Supervisor(spec).step(0.0, measure(np.zeros(10), ref, robot), ref)
    assert "_wheel_speeds" not in cmd.__dict__                     # the supervisor leaves them to the reader
    calls = []

    def speeds():
        calls.append(1)
        return [0.5, -0.5, 0.25, 0.0]

    from hybrid.supervisor import Command

    deferred = Command(0.0, "q4", 0.0, (0.0, 0.0), [0.0] * 4, [0.0] * 4, speeds, (0.0, 0.0, 0.0), None,
                       [0.0] * 6, 0.0, False, None)
    assert calls == [] and floats_of(deferred, "wheel_speeds") == [0.5, -0.5, 0.25, 0.0] and calls == [1]
    assert deferred.wheel_speeds.tolist() == [0.5, -0.5, 0.25, 0.0] and calls == [1]
    given = Command(0.0, "q4", 0.0, (0.0, 0.0), [0.0] * 4, [0.0] * 4, [1.0, 2.0, 3.0, 4.0], (0.0, 0.0, 0.0),
                    None, [0.0] * 6, 0.0, False, None)
    assert floats_of(given, "wheel_speeds") == [1.0, 2.0, 3.0, 4.0]
