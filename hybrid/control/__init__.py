"""The mode controllers and what each tracks: measured variables, the control law's error state, tracking,
cross driving, start and stop."""
