# hybridctl spec: the supervisor of a four-wheel-steered, four-wheel-driven
# field robot (Bak, Bendtsen, Ravn 2003), with the corrections of DESIGN.md.
#
# Frames and units: REP-103 (x forward, y left, z up, counter-clockwise
# positive), SI units, angles in radians.
hybridctl: 1
name: field-robot-4ws4wd
description: >
  Six control modes in two super-modes. Rest = {q0 start, q4 stop},
  Driving = {q1 tracking with beta_c = (beta1, beta2), q2 tracking with
  beta_c = (beta3, beta4), q3 cross driving, q5 turn on the spot}.

# Signals the supervisor measures each tick; guards may read only these.
variables:
  beta1: {unit: rad, range: [-3.141592653589793, 3.141592653589793], description: plane angle of wheel 1 (front left)}
  beta2: {unit: rad, range: [-3.141592653589793, 3.141592653589793], description: plane angle of wheel 2 (rear left)}
  beta3: {unit: rad, range: [-3.141592653589793, 3.141592653589793], description: plane angle of wheel 3 (front right)}
  beta4: {unit: rad, range: [-3.141592653589793, 3.141592653589793], description: plane angle of wheel 4 (rear right)}
  eta12: {unit: 1/s, range: [-10.0, 10.0], description: "driving rate for the pair (beta1, beta2): R(theta) xi_dot = Sigma(beta1, beta2) eta12; 0 where Sigma vanishes"}
  eta34: {unit: 1/s, range: [-10.0, 10.0], description: "driving rate for the pair (beta3, beta4); 0 where Sigma vanishes"}
  speed: {unit: m/s, range: [0.0, 5.0], description: translational speed of the centre of mass}
  heading_error: {unit: rad, range: [-3.141592653589793, 3.141592653589793], description: "theta_ref - theta, wrapped to (-pi, pi]"}
  beta_spread: {unit: rad, range: [0.0, 3.141592653589793], description: "largest difference between two wheel plane angles (modulo pi): 0 when all wheels are parallel"}

# Named thresholds; expressions over parameters (and pi) are allowed.
parameters:
  e_beta: {value: 0.3, unit: rad, description: margin of the wheel guards from the cross-driving angle}
  B: {value: pi/2 - e_beta, unit: rad, description: wheel guard threshold}
  n: {value: 0.05, unit: 1/s, description: "rest guard: |eta| >= n keeps delta(chi) invertible"}
  a: {value: 0.1, unit: rad, description: largest heading error allowed when cross driving}
  v_go: {value: 0.05, unit: m/s, description: speed at which a start counts as driving}
  parallel_tol: {value: 0.02, unit: rad, description: wheels count as parallel below this spread}

supermodes:
  Rest: [q0, q4]
  Driving: [q1, q2, q3, q5]

# Each mode names its controller (a kind the runtime knows) and that
# controller's linear design: the error model is a double integrator on the
# listed axes, x = [e; e_dot] with e = xi_ref - xi, A = [[0, I], [0, 0]],
# B = [[0], [I]]; K comes from pole placement or LQR.
modes:
  q0:
    description: "start from rest with all wheels parallel: the trajectory as it leaves rest, or (off it) a start line along the wheels"
    controller: start
    design: {model: double_integrator, axes: [x, y, theta], method: place, poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}
    settings: {eta_ref_factor: 2.0}
  q1:
    description: trajectory tracking by feedback linearization, beta_c = (beta1, beta2)
    controller: feedback_linearization
    settings: {pair: [1, 2]}
    design: {model: double_integrator, axes: [x, y, theta], method: place, poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}
    min_dwell: 0.2
  q2:
    description: trajectory tracking by feedback linearization, beta_c = (beta3, beta4)
    controller: feedback_linearization
    settings: {pair: [3, 4]}
    design: {model: double_integrator, axes: [x, y, theta], method: place, poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}
    min_dwell: 0.2
  q3:
    description: cross driving, all wheels parallel, heading held (theta_dot = 0)
    controller: cross_driving
    design: {model: double_integrator, axes: [x, y], method: place, poles: [-1.2, -1.2, -1.8, -1.8]}
    min_dwell: 0.2
  q4:
    description: "stop at a waypoint: the trajectory as it decelerates into it, heading included, then its rest pose"
    controller: stop
    design: {model: double_integrator, axes: [x, y, theta], method: place, poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}
  q5:
    description: turn on the spot, wheels perpendicular to their position vectors, heading error under a PD law
    controller: spot_turn
    design: {model: double_integrator, axes: [theta], method: place, poles: [-1.2, -1.8]}
    min_dwell: 0.2

initial: q4

# Transitions out of one mode are tried in ascending priority (1 first); the
# first whose guard holds (and whose event, if any, is pending) fires.
# hysteresis {rad: h} tightens every comparison that reads an angle by h;
# min_dwell of the source mode must have passed before any transition out of
# it fires.
#
# Validity of the tracking modes: det[Sigma, N1, N2] of the pair (1, 2) is
# -((p1 - p2).u(beta1))((p1 - p2).u(beta2)), for this robot -cos(beta1)
# cos(beta2): the law of q1 is singular when EITHER wheel of its pair is at
# +-pi/2. So q1 is valid while abs(beta1) < B and abs(beta2) < B (q2 likewise
# with beta3, beta4), it is entered only when valid and left as soon as
# abs(beta1) >= B or abs(beta2) >= B: to q2 if q2 is valid (priority 2), else
# to q3 (priority 3). With the hysteresis, q1 stays only while both
# abs(beta1), abs(beta2) < B + 0.05, i.e. abs(cos(beta1) cos(beta2)) >
# sin(e_beta - 0.05)^2. Cross driving q3 needs the heading condition
# abs(heading_error) < a on every entry (seed 002 sec. 2.3).
#
# The turn on the spot q5 closes the remaining "no exit" gap: q1 invalid, q2
# not valid and the heading too far off for q3 (priority 4: exactly the
# complement of the q2 and q3 guards within "q1 invalid", with their
# hysteresis written out; q2 -> q5 likewise). q5 returns to a tracking mode
# once the heading is within a/2.
transitions:
  - {source: q4, target: q0, event: start, guard: "beta_spread <= parallel_tol", priority: 1}
  - {source: q0, target: q3, priority: 1, guard: "speed >= v_go and (abs(beta1) >= B or abs(beta2) >= B) and (abs(beta3) >= B or abs(beta4) >= B) and abs(heading_error) < a"}
  - {source: q0, target: q1, priority: 2, guard: "abs(eta12) >= n and abs(beta1) < B and abs(beta2) < B"}
  - {source: q0, target: q2, priority: 3, guard: "abs(eta34) >= n and abs(beta3) < B and abs(beta4) < B"}
  - {source: q1, target: q4, event: stop, priority: 1}
  - {source: q1, target: q2, priority: 2, hysteresis: {rad: 0.05}, guard: "(abs(beta1) >= B or abs(beta2) >= B) and abs(beta3) < B and abs(beta4) < B"}
  - {source: q1, target: q3, priority: 3, hysteresis: {rad: 0.05}, guard: "(abs(beta1) >= B or abs(beta2) >= B) and abs(heading_error) < a"}
  - {source: q1, target: q5, priority: 4, guard: "(abs(beta1) >= B + 0.05 or abs(beta2) >= B + 0.05) and (abs(beta3) >= B - 0.05 or abs(beta4) >= B - 0.05) and abs(heading_error) >= a - 0.05"}
  - {source: q2, target: q4, event: stop, priority: 1}
  - {source: q2, target: q1, priority: 2, hysteresis: {rad: 0.05}, guard: "(abs(beta3) >= B or abs(beta4) >= B) and abs(beta1) < B and abs(beta2) < B"}
  - {source: q2, target: q3, priority: 3, hysteresis: {rad: 0.05}, guard: "(abs(beta3) >= B or abs(beta4) >= B) and abs(heading_error) < a"}
  - {source: q2, target: q5, priority: 4, guard: "(abs(beta3) >= B + 0.05 or abs(beta4) >= B + 0.05) and (abs(beta1) >= B - 0.05 or abs(beta2) >= B - 0.05) and abs(heading_error) >= a - 0.05"}
  - {source: q3, target: q4, event: stop, priority: 1}
  - {source: q3, target: q1, priority: 2, hysteresis: {rad: 0.05}, guard: "abs(eta12) >= n and abs(beta1) < B and abs(beta2) < B"}
  - {source: q3, target: q2, priority: 3, hysteresis: {rad: 0.05}, guard: "abs(eta34) >= n and abs(beta3) < B and abs(beta4) < B"}
  - {source: q5, target: q4, event: stop, priority: 1}
  - {source: q5, target: q1, priority: 2, guard: "abs(heading_error) < a / 2 and abs(eta12) >= n and abs(beta1) < B and abs(beta2) < B"}
  - {source: q5, target: q2, priority: 3, guard: "abs(heading_error) < a / 2 and abs(eta34) >= n and abs(beta3) < B and abs(beta4) < B"}
  - {source: q5, target: q3, priority: 4, guard: "abs(heading_error) < a / 2"}

# The trajectory planner, in the same language: its transitions are the
# events the supervisor synchronizes on.
planner:
  description: phases of the reference between waypoints
  initial: stop
  modes:
    stop: {description: reference at rest at a waypoint}
    startup: {description: reference leaves the waypoint; the supervisor starts}
    constant_speed: {description: reference moves along the spline at its leg speed}
  transitions:
    - {source: stop, target: startup, event: start}
    - {source: startup, target: constant_speed, event: cruise}
    - {source: constant_speed, target: stop, event: stop}

# The robot (seed 002 Appendix A). Wheels 1, 2 on the left side, 3, 4 on the
# right: 1 front left, 2 rear left, 3 front right, 4 rear right. Positions in
# the vehicle frame, centre of mass at the origin.
robot:
  kind: four_wheel_steer
  wheel_radius: 0.2        # m
  frame_mass: 120.0        # m_f, kg
  wheel_mass: 8.0          # m_w, kg each
  frame_inertia: 25.0      # I_f, kg m^2 about the centre of mass
  wheel_inertia: 0.16      # I_w, kg m^2 about the axle (1/2 m_w r^2)
  wheels:
    - {name: front_left, x: 0.5, y: 0.4}
    - {name: rear_left, x: -0.5, y: 0.4}
    - {name: front_right, x: 0.5, y: -0.4}
    - {name: rear_right, x: -0.5, y: -0.4}
  limits:
    steering_rate: 3.0     # rad/s per wheel
    wheel_speed: 3.0       # m/s rolling speed per wheel
    drive_torque: 60.0     # N m per wheel
    wheel_angle_step: 0.2  # rad: largest step of a commanded wheel angle at a mode switch

simulation:
  control_rate: 50.0       # Hz, zero-order hold between ticks
  plant: kinematic         # kinematic | dynamic
  duration: 40.0           # s, upper bound; a run ends when the last stop settles
  trajectory: default      # embedded trajectory for `hybridctl simulate` with no arguments
  goal_tolerance: {position: 0.05, heading: 0.035}   # m, rad: final error of a completed run
  branicky_tolerance: 1.0e-6  # V: the simulator's diagnostic of rises within a visit (the verifier derives its own floor per visit)
  realism:                 # all off by default
    mass_mismatch: 0.0     # relative error of the controller's mass and inertia
    steering_lag: 0.0      # s, first-order steering servo time constant
    slip: 0.0              # std of wheel slip, relative to rolling speed
    sensor_noise: {position: 0.0, heading: 0.0}
    seed: 0
