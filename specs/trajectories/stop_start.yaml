# A stop followed at once by a start: the reference comes to rest at the
# middle waypoint and leaves it again with zero rest time. With the seed's
# hold-point q4 (a step in the reference at the stop) q4 was left from its
# entry state and the verifier called this UNSAFE; q4 now tracks the
# decelerating reference into the waypoint (no step), V_q4 stays far below
# L and the verifier calls it SAFE.
hybridctl_trajectory: 1
name: stop-start
description: a stop with zero rest, then an immediate start
speed: 0.5
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 4.0, y: 0.0, heading: 0.0, stop: 0.0}
  - {x: 8.0, y: 0.0, heading: 0.0, stop: 1.0}
