# Seed 000: tricycle, two fixed rear wheels on one axle and a steered front wheel.
# Expected (delta_M, delta_m, delta_s) = (2, 1, 1).
hybridctl_wheelset: 1
name: tricycle
description: fixed rear axle, steered front wheel
wheels:
  - {kind: fixed, name: rear_left, x: -0.3, y: 0.25, angle: 0.0}
  - {kind: fixed, name: rear_right, x: -0.3, y: -0.25, angle: 0.0}
  - {kind: steered, name: front, x: 0.4, y: 0.0}
