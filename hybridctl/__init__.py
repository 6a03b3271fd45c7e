"""hybridctl: hybrid-automaton supervisors for wheeled mobile robots, and their verification.

The command line lives in :mod:`hybridctl.cli`; the libraries are the
packages :mod:`automata` (the spec language), :mod:`hybrid` (the runtime)
and :mod:`verify` (the analysis).
"""

__all__ = ["__version__"]


def __getattr__(name: str) -> str:
    """``__version__``, read from the installed metadata on first use (importlib.metadata is slow to import)."""
    if name != "__version__":
        raise AttributeError(f"module 'hybridctl' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        found = version("hybridctl")
    except PackageNotFoundError:  # running from a source tree that is not installed
        found = "0.0.0+unknown"
    globals()["__version__"] = found
    return found
