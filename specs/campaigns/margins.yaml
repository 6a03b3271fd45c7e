# Robustness margins of the default spec on the shipped timed trajectories
# (docs/robustness.md). Each realism option and the steering-rate limit is
# swept alone (sweep: separate), its grid listed mildest first, on the torque
# plant (mass mismatch acts only there); every level runs twice per
# trajectory with independent slip and noise streams. The summary's margins
# give, per option, the last grid value at which every run still reached the
# goal and the first at which some run broke Branicky's condition.
#
#   hybridctl campaign margins --out margins
#
# (the interval variants of field_survey and stop_start simulate at their
# lower bounds, the same runs as the timed ones: left out.)
hybridctl_campaign: 1
name: margins
description: largest mass mismatch, steering lag, slip, noise and steering-rate limit at which the goal is reached
spec: default
trajectories: [default, field_survey, s_curve, sideways, stop_start, straight]
plant: dynamic
runs: 2
seed: 2026
sweep: separate
worst: 8
perturbations:
  realism.mass_mismatch: {grid: [0.0, 0.5, 1.0, 2.0, 3.0, 4.0]}
  realism.steering_lag: {grid: [0.0, 0.01, 0.02, 0.03, 0.05, 0.1]}
  realism.slip: {grid: [0.0, 0.05, 0.1, 0.2, 0.25, 0.3]}
  realism.sensor_noise.position: {grid: [0.0, 0.01, 0.02, 0.05, 0.1, 0.2]}
  realism.sensor_noise.heading: {grid: [0.0, 0.01, 0.02, 0.05, 0.1, 0.2]}
  limits.steering_rate: {grid: [3.0, 2.0, 1.5, 1.0, 0.75, 0.5]}
