"""Spec files embedded in the hybridctl package (see README)."""
