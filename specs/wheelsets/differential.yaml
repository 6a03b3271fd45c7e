# Seed 000: differential drive, two fixed coaxial wheels and a castor.
# Expected (delta_M, delta_m, delta_s) = (2, 2, 0).
hybridctl_wheelset: 1
name: differential
description: left and right fixed wheels on one axle, a rear castor
wheels:
  - {kind: fixed, name: left, x: 0.0, y: 0.25, angle: 0.0, radius: 0.1}
  - {kind: fixed, name: right, x: 0.0, y: -0.25, angle: 3.141592653589793, radius: 0.1}
  - {kind: castor, name: rear, x: -0.3, y: 0.0, offset: 0.05, radius: 0.04}
