hybridctl_trajectory: 1
name: lost-start
speed: 0.6
phases: {startup: 0.3, stop: 0.6}
waypoints:
  - {x: 0.0, y: 0.0}
  - {x: 2.0, y: 0.0}
  - {x: 2.8, y: 0.25}
  - {x: 3.2, y: 0.7, stop: 0.0}
  - {x: 3.2, y: 4.0, stop: 1.0}
