"""The predicted schedule against the runtime: same switches on every example trajectory.

The verifier's predictor (:mod:`verify.schedule`) and the runtime read the
same rules (:mod:`hybrid.mode_reference`: the wheels aligned toward the first
motion at t = 0, the stop mode's brake-and-align phase); on the nominal
kinematic plant the simulated supervisor must take the predicted switches, in
the same order, each within one control tick.
"""

from __future__ import annotations

import pytest

from _verify_support import SPEC, TRAJECTORIES, examples, plan


@pytest.mark.parametrize("name", examples())
def test_predicted_switches_are_the_simulated_ones(name):
    from automata import load_spec
    from hybrid.simulator import simulate
    from verify.schedule import predict_schedule

    spec = load_spec(SPEC)
    timed = plan(name)
    if not timed.is_timed:
        timed = timed.with_durations(lambda iv: iv.lo)      # the run the simulator drives
    predicted = predict_schedule(spec, timed)
    simulated = simulate(spec, timed, plant="kinematic").switches
    dt = predicted.dt
    pairs = [(s.source, s.target) for s in predicted.switches]
    assert pairs == [(s.source, s.target) for s in simulated], (
        [(s.source, s.target, round(s.time, 2)) for s in predicted.switches],
        [(s.source, s.target, round(s.time, 2)) for s in simulated])
    for p, s in zip(predicted.switches, simulated):
        assert abs(p.time - s.time) <= dt + 1e-9, (p.source, p.target, p.time, s.time)
        assert p.event == s.event


def test_predictor_starts_with_the_wheels_the_simulator_starts_with():
    """At t = 0 both put the wheels toward the first motion (here sideways: cross driving)."""
    from automata import load_spec
    from hybrid.simulator import simulate
    from verify.schedule import predict_schedule

    spec = load_spec(SPEC)
    predicted = predict_schedule(spec, plan("default"))
    assert [(s.source, s.target) for s in predicted.switches[:2]] == [("q4", "q0"), ("q0", "q3")]
    trace = simulate(spec, TRAJECTORIES / "default.yaml", plant="kinematic", duration=0.1).trace
    assert abs(abs(float(trace["beta1"][0])) - 1.5707963) < 0.2


_ARC_THEN_RESTART = """hybridctl_trajectory: 1
name: arc-then-restart
speed: 0.6
phases: {startup: 0.3, stop: 0.6}
waypoints:
  - {x: 0.0, y: 0.0}
  - {x: 2.0, y: 0.0}
  - {x: 2.8, y: 0.25}
  - {x: 3.2, y: 0.7, stop: 0.0}
  - {x: 3.2, y: 4.0, stop: 1.0}
"""


def test_yaw_rate_left_in_q4_delays_the_restart_as_in_simulation(tmp_path):
    """Stopping out of an arc leaves a yaw rate that q4 decays (omega_dot = -k omega): until it has,
    the wheels roll along their own velocities, not parallel, and the start guard
    (beta_spread <= parallel_tol) waits -- more than a second here; the predictor runs the decay."""
    from automata import load_spec
    from hybrid.simulator import simulate
    from hybrid.trajectory import load_trajectory
    from verify.schedule import predict_schedule

    path = tmp_path / "arc.yaml"
    path.write_text(_ARC_THEN_RESTART)
    spec, timed = load_spec(SPEC), load_trajectory(path)
    predicted = predict_schedule(spec, timed).switches
    simulated = simulate(spec, timed, plant="kinematic").switches
    assert [(s.source, s.target) for s in predicted] == [(s.source, s.target) for s in simulated]
    restart = [s for s in predicted if s.event == "start"][1]
    stop = [s for s in predicted if s.event == "stop"][0]
    assert restart.time - stop.time > 1.0
    for p, s in zip(predicted, simulated):
        assert abs(p.time - s.time) <= 1.0 / spec.simulation["control_rate"] + 1e-9
