# The seed robot's job: survey a field lane by lane, stopping at measurement
# waypoints (3 s each: take the images of crop and weed density). Lane 1 runs
# along y = 0, a headland U-turn of radius 0.75 m (curvature ramped in and
# out) brings the robot onto lane 2 at y = 1.528 (heading pi), which it drives
# back. Stops at x = 3 and 6 on both lanes; the turn is driven through.
hybridctl_trajectory: 1
name: field-survey
description: two lanes with measurement stops, headland U-turn between them
speed: 0.5
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 3.0, y: 0.0, stop: 3.0}
  - {x: 6.0, y: 0.0, stop: 3.0}
  - {x: 7.0, y: 0.0}
  - {x: 8.0, y: 0.0}
  - {x: 8.494, y: 0.055, speed: 0.4}
  - {x: 8.86, y: 0.329, speed: 0.4}
  - {x: 8.999, y: 0.764, speed: 0.4}
  - {x: 8.859, y: 1.199, speed: 0.4}
  - {x: 8.494, y: 1.473, speed: 0.4}
  - {x: 7.999, y: 1.528, speed: 0.4}
  - {x: 6.999, y: 1.528}
  - {x: 5.999, y: 1.528, stop: 3.0}
  - {x: 3.0, y: 1.528, stop: 3.0}
  - {x: 0.0, y: 1.528, stop: 1.0}
