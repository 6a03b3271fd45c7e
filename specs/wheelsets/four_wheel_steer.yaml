# The 4WS4WD field robot of seed 002 as a wheel set: four steered standard wheels
# (1 front-left, 2 rear-left, 3 front-right, 4 rear-right). Expected delta_M = 3 (3, 1, 2).
hybridctl_wheelset: 1
name: four-wheel-steer
description: the default robot of specs/field_robot.yaml
wheels:
  - {kind: steered, name: front_left, x: 0.5, y: 0.4, radius: 0.2}
  - {kind: steered, name: rear_left, x: -0.5, y: 0.4, radius: 0.2}
  - {kind: steered, name: front_right, x: 0.5, y: -0.4, radius: 0.2}
  - {kind: steered, name: rear_right, x: -0.5, y: -0.4, radius: 0.2}
