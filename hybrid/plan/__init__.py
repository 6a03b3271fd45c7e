"""Trajectory plans: waypoints and phases, the file format, spline paths, the time-parametrized reference."""
