# Seed 000: omni-steer, one steered standard wheel and two Swedish 45-degree wheels.
# Expected (delta_M, delta_m, delta_s) = (3, 2, 1).
hybridctl_wheelset: 1
name: omni-steer
description: a steered front wheel, two Swedish rear wheels with rollers at 45 degrees
wheels:
  - {kind: steered, name: front, x: 0.35, y: 0.0}
  - {kind: swedish, name: rear_left, x: -0.25, y: 0.25, angle: 0.0, roller: 0.7853981633974483}
  - {kind: swedish, name: rear_right, x: -0.25, y: -0.25, angle: 0.0, roller: -0.7853981633974483}
