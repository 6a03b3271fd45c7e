"""hybridctl: hybrid-automaton supervisors for wheeled mobile robots, and their verification.

The command line lives in :mod:`hybridctl.cli`; the libraries are the
packages :mod:`automata` (the spec language), :mod:`hybrid` (the runtime)
and :mod:`verify` (the analysis).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("hybridctl")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
