# Start 1 m off the line (the seed's Fig. 4 start) and stop after only 2 m:
# UNSAFE. Reaching the line takes the start line, cross driving and q1
# (q0 -> q3 -> q1); the switch into q1 raises V_q1 far above the settled
# level L, and the stop event (t = 4 s, where the deceleration begins)
# arrives while q1 is still in its active state: its certificate asks for
# about 0.64 s more dwell before a reference change. The verifier names the
# stop, the mode and the missing dwell, and synthesizes the fix
# waypoints[1].speed = 0.432 (a slower, longer drive lets q1 settle).
hybridctl_trajectory: 1
name: early-stop
description: start 1 m off the line, stop after 2 m, before q1 has settled (unsafe)
start: {x: 0.0, y: -1.0, heading: 0.0}
speed: 0.5
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 2.0, y: 0.0, stop: 1.0}
