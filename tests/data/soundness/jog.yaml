hybridctl_trajectory: 1
name: jog
description: lane change with heading held at 0, through cross driving
speed: 0.4
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: 0.0}
  - {x: 2.0, y: 0.0, heading: 0.0}
  - {x: 2.8, y: 0.3, heading: 0.0}
  - {x: 3.15, y: 0.9, heading: 0.0}
  - {x: 3.25, y: 1.5, heading: 0.0}
  - {x: 3.35, y: 2.1, heading: 0.0}
  - {x: 3.7, y: 2.7, heading: 0.0}
  - {x: 4.5, y: 3.0, heading: 0.0}
  - {x: 7.0, y: 3.0, heading: 0.0, stop: 2.0}
