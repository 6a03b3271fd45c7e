"""The robot: geometry and settings, rolling-constraint kinematics, Lagrangian dynamics, singular wheel
configurations, wheel sets."""
