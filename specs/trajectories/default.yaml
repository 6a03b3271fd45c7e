# The seed's Fig. 4 scenario (Bak, Bendtsen, Ravn 2003): the robot stands at
# rest 1 m off the trajectory in y (start pose (0, -1, 0), first waypoint on
# y = 0). After the start it reaches the line sideways (cross driving, q3),
# tracks it (q1), and a tight left turn of radius 0.4 m (the instantaneous
# centre of rotation on the line through the left wheels 1 and 2, |beta1|,
# |beta2| >= B) makes the supervisor hand tracking to the right pair (q2). It
# ends with a stop at the final waypoint (q4).
#
# The turn is a clothoid-like curvature profile 0 -> 2.5 1/m -> 0 sampled at
# the waypoints below; the spline through them reaches curvature 2.5 1/m.
hybridctl_trajectory: 1
name: default
description: start 1 m off the line, track it, tight left turn (q1 -> q2), stop
start: {x: 0.0, y: -1.0, heading: 0.0}
speed: 0.5                       # m/s, every leg without its own speed/time
phases: {startup: 2.0, stop: 2.0}
waypoints:
  - {x: 0.0, y: 0.0, heading: tangent}
  - {x: 1.5, y: 0.0}
  - {x: 3.0, y: 0.0}
  - {x: 3.2, y: 0.008, speed: 0.4}
  - {x: 3.39, y: 0.066, speed: 0.4}
  - {x: 3.481, y: 0.134, speed: 0.4}
  - {x: 3.549, y: 0.225, speed: 0.4}
  - {x: 3.606, y: 0.415, speed: 0.4}
  - {x: 3.615, y: 0.615, speed: 0.4}
  - {x: 3.616, y: 2.087}
  - {x: 3.617, y: 3.615, stop: 1.0}
