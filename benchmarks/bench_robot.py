"""Robot kinematics at the control rate: Σ + N + δ at one state, wheel states for one twist,
and the plants' right-hand sides (what the integrator calls)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml
from harness import Benchmark

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"


def _robot():
    from hybrid.robot.model import Robot

    return Robot.from_spec(yaml.safe_load(SPEC.read_text())["robot"])


def _sigma_n_delta(robot):
    b1, b2, eta, theta = 0.31, -0.22, 0.7, 0.4
    robot.sigma(b1, b2)
    robot.sigma_derivative(b1, b2)
    robot.delta(b1, b2, eta, theta)


def _plant(kind):
    from hybrid.plant import models as plants

    robot = _robot()
    beta = robot.complete_angles(0.31, -0.22)
    state = plants.make_state((0.0, 0.0, 0.4), beta, robot.sigma(0.31, -0.22) * 0.7)
    plant = getattr(plants, kind)(robot)
    act = plants.Actuation(steering_rates=np.full(4, 0.1), twist_rate=(0.1, 0.0, 0.05),
                           torques=np.full(4, 2.0) if kind == "TorquePlant" else None)
    return plant, state, act


BENCHMARKS = [
    Benchmark(name="robot.sigma_n_delta", setup=_robot, run=_sigma_n_delta, budget=20e-6,
              number=2000, repeat=15, note="Σ, N and δ(χ) at one state"),
    Benchmark(name="robot.wheel_states", setup=_robot,
              run=lambda robot: robot.wheel_states(0.6, 0.2, 0.3, current_angles=(0.1, 0.2, 0.3, 0.4)),
              budget=20e-6, number=2000, repeat=15, note="angles and speeds for one twist"),
    Benchmark(name="robot.kinematic_plant_rhs", setup=lambda: _plant("KinematicPlant"),
              run=lambda p: p[0].derivative(0.0, p[1], p[2]), budget=50e-6, number=1000, repeat=15),
    Benchmark(name="robot.torque_plant_rhs", setup=lambda: _plant("TorquePlant"),
              run=lambda p: p[0].derivative(0.0, p[1], p[2]), budget=200e-6, number=300, repeat=15,
              note="closed-form null vector of C1 and the reduced Lagrangian equation"),
]
