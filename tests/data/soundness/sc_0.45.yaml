# S-curve that forces q1 <-> q2. A tight left turn (radius 0.4 m = the half
# track) puts the instantaneous centre of rotation on the line through the
# left wheels: |beta1|, |beta2| >= B, pair (1, 2) is singular and tracking
# moves to the right pair (q1 -> q2). The tight right turn after it does the
# same to the right wheels (q2 -> q1). Each turn is a curvature profile
# 0 -> 2.5 1/m -> 0 (90 degrees) sampled at the waypoints.
hybridctl_trajectory: 1
name: s-curve
description: left then right 90-degree turns of radius 0.4 m; q1 -> q2 -> q1
speed: 0.5
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 1.0, y: 0.0}
  - {x: 2.0, y: 0.0}
  - {x: 2.2, y: 0.008, speed: 0.45}
  - {x: 2.39, y: 0.066, speed: 0.45}
  - {x: 2.481, y: 0.134, speed: 0.45}
  - {x: 2.549, y: 0.225, speed: 0.45}
  - {x: 2.606, y: 0.415, speed: 0.45}
  - {x: 2.615, y: 0.615, speed: 0.45}
  - {x: 2.615, y: 1.365}
  - {x: 2.616, y: 2.115}
  - {x: 2.624, y: 2.315, speed: 0.45}
  - {x: 2.682, y: 2.505, speed: 0.45}
  - {x: 2.75, y: 2.596, speed: 0.45}
  - {x: 2.841, y: 2.664, speed: 0.45}
  - {x: 3.032, y: 2.721, speed: 0.45}
  - {x: 3.231, y: 2.729, speed: 0.45}
  - {x: 4.231, y: 2.729}
  - {x: 5.231, y: 2.729, stop: 1.0}
