"""The verifier's run is the runtime's: same switches on the same ticks, same V, on every example.

:func:`verify.run.nominal_run` executes :class:`hybrid.loop.ClosedLoop`, the loop
:func:`hybrid.sim.simulator.simulate` records, so the predicted schedule is not a
prediction: switch ticks, events and ``V`` agree exactly (not within a tick), on
both plants, saturated plans included.
"""

from __future__ import annotations

import numpy as np
import pytest
from _verify_support import BEYOND_LIMITS, examples, plan, spec


def _timed(name):
    timed = plan(name)
    return timed if timed.is_timed else timed.with_durations(lambda iv: iv.lo)


def _same(run, sim):
    assert [(s.time, s.source, s.target, s.transition, s.event) for s in run.switches] == \
        [(s.time, s.source, s.target, s.transition, s.event) for s in sim.switches]
    assert len(run.times) == len(sim.trace["t"])
    np.testing.assert_array_equal(run.lyapunov, sim.trace["V"])
    assert list(run.modes) == list(sim.trace["mode"])


@pytest.mark.parametrize("name", examples())
def test_the_verified_run_is_the_simulated_one(name):
    from hybrid.sim.simulator import simulate
    from verify.run import nominal_run

    timed = _timed(name)
    _same(nominal_run(spec(), timed), simulate(spec(), timed, plant="kinematic"))


@pytest.mark.parametrize("name", ["straight", "stop_start"])
def test_the_verified_run_is_the_simulated_one_on_the_torque_plant(name):
    from hybrid.sim.simulator import simulate
    from verify.run import nominal_run

    timed = _timed(name)
    _same(nominal_run(spec(), timed, plant="dynamic"), simulate(spec(), timed, plant="dynamic"))


def test_a_saturated_run_is_the_simulated_one(tmp_path):
    from hybrid.plan.format import load_trajectory
    from hybrid.sim.simulator import simulate
    from verify.run import nominal_run

    timed = load_trajectory(BEYOND_LIMITS)
    sim = simulate(spec(), timed, plant="kinematic")
    assert sim.summary()["max_wheel_speed_m_s"] <= spec().robot["limits"]["wheel_speed"] + 1e-9
    _same(nominal_run(spec(), timed), sim)


def test_the_run_records_the_left_mode_s_v_at_each_switch():
    """lyapunov_before is x^T P x of the left mode's error at the switch tick, from the design's P."""
    from verify.run import nominal_run

    run = nominal_run(spec(), _timed("stop_start"))
    modes = spec().automaton.modes
    for s in run.switches:
        x = np.asarray(s.error_before)
        assert s.lyapunov_before == pytest.approx(float(x @ np.asarray(modes[s.source].design.lyapunov) @ x),
                                                  rel=1e-12, abs=1e-15)
    assert run.completed and run.tick(run.switches[-1].time) < len(run.times)


def test_the_run_keeps_each_tick_s_error_state_and_its_v():
    """errors[k] is the active mode's x at tick k (one read-only array per visit): x^T P x is that tick's V."""
    from hybrid.loop import ClosedLoop
    from hybrid.records import floats_of
    from verify.run import nominal_run

    timed = _timed("stop_start")
    run = nominal_run(spec(), timed)
    loop = ClosedLoop(spec(), timed)
    ticks = list(loop.ticks(loop.sampler.duration + 10.0))
    assert len(ticks) == len(run.errors)
    modes = spec().automaton.modes
    for k, (tick, x) in enumerate(zip(ticks, run.errors)):
        assert x.tolist() == list(floats_of(tick.command, "error")) and not x.flags.writeable
        p = np.asarray(modes[run.modes[k]].design.lyapunov)
        assert float(x @ p @ x) == pytest.approx(run.lyapunov[k], rel=1e-9, abs=1e-15)
    from verify.run import _vectors

    # rows of mixed sizes (q3: 4, q5: 2) keep theirs
    rows = [(1.0, 2.0), (3.0, 4.0), (5.0, 6.0, 7.0, 8.0), (-0.0, 1e-300), (9.0, 10.0, 11.0, 12.0)]
    assert [x.tolist() for x in _vectors(rows)] == [list(r) for r in rows]
