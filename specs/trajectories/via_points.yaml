# Cubic via-point path (seed 001): position and slope continuous at every via
# point, the curvature (and the reference's acceleration) steps there. A gentle
# left-right weave at 0.4 m/s, heading along the path, ending on a straight
# line (the stop mode holds position, not heading).
hybridctl_trajectory: 1
name: via-points
description: cubic via-point weave (path cubic), tangent heading
path: cubic
speed: 0.4
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 1.5, y: 0.0}
  - {x: 3.0, y: 0.5}
  - {x: 4.5, y: 0.5}
  - {x: 6.0, y: 0.0}
  - {x: 7.5, y: 0.0}
  - {x: 9.0, y: 0.0, stop: 1.0}
