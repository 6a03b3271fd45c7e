# Seed 000: three Swedish 90-degree wheels (rollers across the wheel plane) at 120 degrees.
# Expected (delta_M, delta_m, delta_s) = (3, 3, 0).
hybridctl_wheelset: 1
name: omnidirectional
description: three Swedish wheels, planes tangent to a circle of radius 0.3 m
wheels:
  - {kind: swedish, name: front, x: 0.3, y: 0.0, angle: 1.5707963267948966, roller: 0.0}
  - {kind: swedish, name: rear_left, x: -0.15, y: 0.2598076211353316, angle: 3.665191429188092, roller: 0.0}
  - {kind: swedish, name: rear_right, x: -0.15, y: -0.2598076211353316, angle: 5.759586531581287, roller: 0.0}
