"""Certificates of a spec's modes, with a content-addressed on-disk cache.

Computing a gain and ``P`` needs python-control, whose import alone takes
more than a second -- too slow for ``hybridctl verify`` (budget 1.5 s) and for a
planner that verifies in its inner loop. The cache stores ``K`` and ``P`` of a
design under a key that hashes everything the design depends on: the model,
axes, method, poles or weights, and the installed python-control version (the
runtime reads ``K`` from the same :class:`automata.linear.Design` through
python-control, so a cached ``K`` is the runtime's ``K``).

A cache entry is never trusted: on load it must carry a matching digest of
its own numbers, ``A - B K`` must have the requested poles (``place``) or be
Hurwitz (``lqr``), and ``P`` must pass :func:`verify.certificates.certify`
(residual <= 1e-9 relative, ``P > 0``) -- all with numpy alone. A stale,
corrupt or forged entry fails one of these and is recomputed, so the cache can
make a verdict slower, never unsound.

Location: ``$HYBRIDCTL_CACHE_DIR``, else ``$XDG_CACHE_HOME/hybridctl``, else
``~/.cache/hybridctl``. ``HYBRIDCTL_CACHE_DIR=off`` disables it.
"""

from __future__ import annotations

import hashlib
import json
import os
from importlib import metadata
from pathlib import Path

import numpy as np

from automata.errors import SpecError, VerificationError
from automata.linear import Design
from verify.certificates import Certificate, certify

__all__ = ["cache_dir", "design_certificate", "spec_certificates", "uncertified_modes", "fill_cache"]


def cache_dir() -> Path | None:
    """The cache folder, or None when caching is off."""
    explicit = os.environ.get("HYBRIDCTL_CACHE_DIR")
    if explicit is not None:
        return None if explicit.lower() in ("", "off", "0", "none") else Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "hybridctl"


def _control_version() -> str:
    try:
        return metadata.version("control")
    except metadata.PackageNotFoundError:
        return "unknown"


def _design_key(design: Design) -> str:
    """A hash of everything ``K`` and ``P`` of ``design`` depend on."""
    poles = None if design.poles is None else [[complex(p).real, complex(p).imag] for p in design.poles]
    data = {"model": design.model, "axes": list(design.axes), "method": design.method, "poles": poles,
            "q": None if design.q is None else list(design.q),
            "r": None if design.r is None else list(design.r), "control": _control_version()}
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()


def _digest(payload: dict) -> str:
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def _poles_match(design: Design, acl: np.ndarray) -> bool:
    eig = np.sort_complex(np.linalg.eigvals(acl))
    if design.method != "place" or design.poles is None:
        return bool(np.max(eig.real) < 0.0)
    want = np.sort_complex(np.asarray(design.poles, dtype=complex))
    return bool(np.allclose(eig, want, rtol=1e-6, atol=1e-6))


def _load(path: Path, design: Design, key: str, name: str, where: str) -> Certificate | None:
    try:
        entry = json.loads(path.read_text())
        payload = {"key": entry["key"], "gain": entry["gain"], "lyapunov": entry["lyapunov"]}
        if entry["key"] != key or entry["digest"] != _digest(payload):
            return None
        a, b = design.matrices
        k = np.asarray(entry["gain"], dtype=float)
        p = np.asarray(entry["lyapunov"], dtype=float)
        if k.shape != (design.n_inputs, design.n_states) or not np.all(np.isfinite(k)):
            return None
        acl = a - b @ k
        if not _poles_match(design, acl):
            return None
        return certify(acl, b, k, p, mode=name, state_names=design.state_names, where=where)
    except (OSError, ValueError, KeyError, TypeError, VerificationError):
        return None


def _store(path: Path, key: str, cert: Certificate) -> None:
    payload = {"key": key, "gain": cert.gain.tolist(), "lyapunov": cert.lyapunov.tolist()}
    entry = dict(payload, digest=_digest(payload))
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(entry))
        os.replace(tmp, path)
    except OSError:
        pass                                   # a read-only cache only costs speed


def design_certificate(design: Design, *, mode: str = "", where: str | None = None) -> Certificate:
    """The checked certificate of one design, from the cache when a valid entry exists.

    Parameters
    ----------
    design : automata.linear.Design
    mode : str
        The mode's name, for the certificate and error messages.
    where : str, optional
        Location of error messages (default ``design.where``).

    Raises
    ------
    SpecError
        If the design itself is invalid (from :attr:`Design.gain`).
    VerificationError
        If the closed loop has no Lyapunov certificate.
    """
    folder = cache_dir()
    key = _design_key(design)
    path = None if folder is None else folder / f"cert-{key[:32]}.json"
    if path is not None and path.exists():
        cached = _load(path, design, key, mode, where or design.where)
        if cached is not None:
            # checked above: later readers of design.gain (the controllers' settings
            # defaults) then need no python-control either
            design.adopt(cached.gain, cached.lyapunov)
            return cached
    a, b = design.matrices
    k = design.gain
    cert = certify(a - b @ k, b, k, design.lyapunov, mode=mode, state_names=design.state_names,
                   where=where or design.where)
    if path is not None:
        _store(path, key, cert)
    return cert


def spec_certificates(spec) -> dict[str, Certificate]:
    """Certificates of every mode of ``spec.automaton`` whose controller kind has one, by mode name.

    A mode of a kind without a linear error design (:func:`hybrid.kinds.certified`:
    ``pure_pursuit``, ``l1``) gets none -- never a guessed one; the caller answers
    UNKNOWN for a plan that visits it (:func:`uncertified_modes`).

    Raises
    ------
    VerificationError
        If a mode of a certified kind has no linear design, or its loop has no Lyapunov
        certificate (also when the design itself fails: non-Hurwitz poles, a failed LQR).
    """
    certs = {}
    skip = uncertified_modes(spec)
    for name, mode in spec.automaton.modes.items():
        where = spec.where(f"modes.{name}.design")
        if name in skip:
            continue
        if mode.design is None:
            raise VerificationError(f"mode {name} has no linear design: no Lyapunov certificate",
                                    where=where)
        try:
            certs[name] = design_certificate(mode.design, mode=name, where=where)
        except SpecError as exc:
            raise VerificationError(f"mode {name}: {exc.message}: no stable closed loop A - B K, so no "
                                    "Lyapunov function P > 0 exists", where=exc.where) from None
    return certs


def uncertified_modes(spec) -> dict[str, str]:
    """Mode name to controller kind, for every mode whose kind has no certificate (:mod:`hybrid.kinds`)."""
    from hybrid.kinds import KINDS

    return {name: mode.controller for name, mode in spec.automaton.modes.items()
            if mode.controller in KINDS and not KINDS[mode.controller].certified}


def fill_cache(spec) -> int:
    """Store the certificate of every mode of ``spec`` that has one; the number stored.

    For commands that design the modes anyway (``hybridctl check`` and
    ``hybridctl simulate`` import python-control to compute ``K`` and ``P``): with their results cached, the
    first ``hybridctl verify`` of the spec needs no python-control import. A mode
    without a design or without a certificate is skipped (reporting it is the
    caller's business); nothing is stored when caching is off.
    """
    if cache_dir() is None:
        return 0
    stored = 0
    for name, mode in spec.automaton.modes.items():
        if mode.design is None:
            continue
        try:
            design_certificate(mode.design, mode=name, where=spec.where(f"modes.{name}.design"))
        except (SpecError, VerificationError):
            continue
        stored += 1
    return stored
