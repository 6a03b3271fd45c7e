# Seed 000: two-steer, two steered standard wheels, a castor and a ball.
# Expected (delta_M, delta_m, delta_s) = (3, 1, 2).
hybridctl_wheelset: 1
name: two-steer
description: steered front and rear wheels on the centre line, a side castor and a ball
wheels:
  - {kind: steered, name: front, x: 0.4, y: 0.0}
  - {kind: steered, name: rear, x: -0.4, y: 0.0}
  - {kind: castor, name: left, x: 0.0, y: 0.3, offset: 0.04}
  - {kind: spherical, name: right, x: 0.0, y: -0.3}
