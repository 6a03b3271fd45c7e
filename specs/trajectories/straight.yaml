# A straight line along the field x axis at 0.8 m/s: start, cruise, stop.
# The wheels stay parallel to the body (beta = 0): q0 -> q1 -> q4.
hybridctl_trajectory: 1
name: straight
description: 10 m straight ahead at 0.8 m/s
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 10.0, y: 0.0, heading: 0.0, speed: 0.8, stop: 1.0}
