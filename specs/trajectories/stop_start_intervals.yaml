# stop_start.yaml with the rest at the middle waypoint anywhere in [0, 4] s
# and the phases in intervals. Some timed trajectories inside are unsafe (a
# rest too short for q4's Lyapunov function to decay, zero included), some
# are safe: the symbolic verifier must report a counterexample (concretized
# to delays) and can compute the shortest safe rest.
hybridctl_trajectory: 1
name: stop-start-intervals
description: a stop whose rest lies in [0, 4] s, then a start
speed: 0.5
phases: {startup: [1.5, 2.5], stop: [1.5, 2.5]}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 4.0, y: 0.0, heading: 0.0, stop: [0.0, 4.0]}
  - {x: 8.0, y: 0.0, heading: 0.0, stop: 1.0}
