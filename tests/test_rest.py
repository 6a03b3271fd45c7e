"""Start and stop that track: the targets of the rest modes on every shipped timed trajectory."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hybrid.plan.format import load_trajectory
from hybrid.sim.result import ACQUIRED_M, acquisition_tick
from hybrid.sim.simulator import simulate

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs" / "field_robot.yaml"
TIMED = ("default", "s_curve", "field_survey", "stop_start", "straight", "sideways")


@pytest.fixture(scope="module", params=TIMED)
def run(request):
    return request.param, simulate(SPEC, load_trajectory(ROOT / "specs" / "trajectories" / f"{request.param}.yaml"),
                                   plant="kinematic")


def test_targets_after_acquisition_and_at_the_goal(run):
    """After acquisition (every mode, stops and starts included) at most 1 cm; final 1 cm and 0.5 deg."""
    name, result = run
    s = result.summary()
    assert s["completed"] and s["branicky_ok"], name
    assert s["tracking_error_bound_m"] <= 0.01, (name, s["tracking_error_bound_m"])
    assert s["final_position_error_m"] <= 0.01 and s["final_heading_error_rad"] <= math.radians(0.5), name
    assert s["max_wheel_speed_m_s"] <= result.limits["wheel_speed"]
    # a plan that starts on its reference is acquired from the first tick; the default starts 1 m off
    assert (s["acquired_at_s"] == 0.0) is (name != "default")


def test_summary_figures_are_recomputed_from_the_trace(run):
    """Second method: the acquisition tick, bound and RMS from the trace columns by hand."""
    _, result = run
    tr, s = result.trace, result.summary()
    e = np.hypot(np.asarray(tr["x_ref"]) - tr["x"], np.asarray(tr["y_ref"]) - tr["y"])
    first = next(k for k, v in enumerate(e) if v <= ACQUIRED_M)
    assert acquisition_tick(tr["e_pos"]) == first and s["acquired_at_s"] == tr["t"][first]
    assert s["tracking_error_bound_m"] == pytest.approx(max(e[first:]), rel=1e-12, abs=1e-15)
    assert s["tracking_error_rms_m"] == pytest.approx(math.sqrt(sum(v * v for v in e[first:]) / len(e[first:])),
                                                      rel=1e-9)


def test_acquisition_tick_is_the_first_within_5_mm():
    assert acquisition_tick(np.array([0.2, 0.1, 0.006])) == 3            # never: past the end
    assert acquisition_tick(np.array([0.2, 0.004, 0.3])) == 1
