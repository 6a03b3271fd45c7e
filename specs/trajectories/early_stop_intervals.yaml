# early_stop.yaml with the time of its one leg (startup and stop included)
# anywhere in [6, 7.5] s; 6 s is early_stop.yaml's 2 m at 0.5 m/s. The
# shorter leg times in the box stop before q1 has settled (UNSAFE, as
# early_stop.yaml), the longer ones (from about 6.63 s) are safe: the
# symbolic verifier must report a counterexample inside the box
# (concretized to its durations), and the fix is the shortest safe time.
hybridctl_trajectory: 1
name: early-stop-intervals
description: start 1 m off the line, stop after 2 m, the leg lasting [6, 7.5] s
start: {x: 0.0, y: -1.0, heading: 0.0}
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 2.0, y: 0.0, time: [6.0, 7.5], stop: 1.0}
