"""Simulation outputs: the recording simulator, results and their files, figures."""
