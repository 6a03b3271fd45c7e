# Cross driving: the heading is held at 0 throughout while the robot drives
# forward, then 1.5 m sideways (all wheels at +-pi/2: q3, heading held), then
# forward again. Each segment is straight and ends at a rest, so the wheels
# turn while the robot stands still.
hybridctl_trajectory: 1
name: sideways
description: forward 3 m, sideways 1.5 m (cross driving, q3), forward 3 m
speed: 0.4
phases: {startup: 1.5, stop: 1.5}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 3.0, y: 0.0, heading: 0.0, stop: 3.0}
  - {x: 3.0, y: 1.5, heading: 0.0, speed: 0.3, stop: 3.0}
  - {x: 6.0, y: 1.5, heading: 0.0, stop: 1.0}
