"""Plants the supervisor drives: the kinematic and the torque-level robot, realism (lag, slip, noise, mismatch)."""
