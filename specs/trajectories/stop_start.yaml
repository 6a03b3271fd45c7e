# A stop followed at once by a start: the reference comes to rest at the
# middle waypoint and leaves it again with zero rest time. The stop mode q4
# is left from its entry state, before its Lyapunov function has decayed:
# the verifier must call this trajectory UNSAFE (the seed: stop and start
# must be separated by a driving period).
hybridctl_trajectory: 1
name: stop-start
description: a stop with zero rest, then an immediate start (unsafe)
speed: 0.5
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 4.0, y: 0.0, heading: 0.0, stop: 0.0}
  - {x: 8.0, y: 0.0, heading: 0.0, stop: 1.0}
