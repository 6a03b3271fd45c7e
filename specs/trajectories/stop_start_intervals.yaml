# stop_start.yaml with the rest at the middle waypoint anywhere in [0, 4] s
# and the phases in intervals. q4 follows the decelerating reference into the
# waypoint, so no sampled timing in the box is unsafe (zero rest included):
# the symbolic verifier finds no violation in its sampled model, returns the
# re-checked invariant and answers UNKNOWN (an interval plan is never SAFE).
# early_stop_intervals.yaml is the interval plan with unsafe timings.
hybridctl_trajectory: 1
name: stop-start-intervals
description: a stop whose rest lies in [0, 4] s, then a start
speed: 0.5
phases: {startup: [1.5, 2.5], stop: [1.5, 2.5]}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 4.0, y: 0.0, heading: 0.0, stop: [0.0, 4.0]}
  - {x: 8.0, y: 0.0, heading: 0.0, stop: 1.0}
