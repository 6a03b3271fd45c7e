"""General wheel sets (seed 000) embedded in the hybridctl package, for ``hybridctl mobility``."""
