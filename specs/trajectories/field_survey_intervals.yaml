# The field survey of field_survey.yaml, symbolically: each measurement
# takes 3.5 to 6 s, startup and stop take 1.5 to 2.5 s, the lanes are driven at
# 0.4 to 0.6 m/s. The verifier checks every timed trajectory in these
# intervals at once; plan.with_durations(...) fixes one of them.
hybridctl_trajectory: 1
name: field-survey-intervals
description: the field survey with interval durations, for the symbolic verifier
speed: [0.4, 0.6]
phases: {startup: [1.5, 2.5], stop: [1.5, 2.5]}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 3.0, y: 0.0, stop: [3.5, 6.0]}
  - {x: 6.0, y: 0.0, stop: [3.5, 6.0]}
  - {x: 7.0, y: 0.0}
  - {x: 8.0, y: 0.0}
  - {x: 8.494, y: 0.055, speed: 0.4}
  - {x: 8.86, y: 0.329, speed: 0.4}
  - {x: 8.999, y: 0.764, speed: 0.4}
  - {x: 8.859, y: 1.199, speed: 0.4}
  - {x: 8.494, y: 1.473, speed: 0.4}
  - {x: 7.999, y: 1.528, speed: 0.4}
  - {x: 6.999, y: 1.528}
  - {x: 5.999, y: 1.528, stop: [3.5, 6.0]}
  - {x: 3.0, y: 1.528, stop: [3.5, 6.0]}
  - {x: 0.0, y: 1.528, stop: 1.0}
