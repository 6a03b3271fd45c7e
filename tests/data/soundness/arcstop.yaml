hybridctl_trajectory: 1
name: arc-stop
speed: 0.7
phases: {startup: 2.0, stop: 1.0}
waypoints:
  - {x: 0.0, y: 0.0}
  - {x: 2.0, y: 0.0}
  - {x: 2.8, y: 0.2}
  - {x: 3.3, y: 0.6}
  - {x: 3.55, y: 1.1, stop: 6.0}
  - {x: 3.7, y: 4.0, stop: 1.0}
