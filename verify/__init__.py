"""verify: Lyapunov certificates, the constant-rate abstraction, composition and checks.

Heavy modules load on first use, so ``import verify`` stays cheap.
"""

from importlib import import_module

__all__ = ["check_trajectory", "VerificationResult"]

_HOME = {
    "check_trajectory": "verify.check",
    "VerificationResult": "verify.result",
}


def __getattr__(name: str):
    if name in _HOME:
        return getattr(import_module(_HOME[name]), name)
    raise AttributeError(f"module 'verify' has no attribute {name!r}")
