"""Example trajectories embedded in the hybridctl package."""
