"""Campaigns embedded in the hybridctl package, for ``hybridctl campaign NAME`` (``margins``)."""
