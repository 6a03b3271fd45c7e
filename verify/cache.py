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

Behind the cache stands a read-only table shipped with the package,
``verify/known_certificates.json``: the entries of the embedded specs' designs,
computed by python-control (``python -m tools.certificates`` writes it), under
the same keys and checked on load in the same way. A cold cache then costs no
python-control import either for the shipped specs (``hybridctl simulate`` on
the default spec); an entry of another python-control version has another key
and is not used.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
from pathlib import Path

import numpy as np

from automata.errors import SpecError
from automata.linear import Design
from verify.certificates import Certificate, certify
from verify.errors import VerificationError

__all__ = ["cache_dir", "design_certificate", "spec_certificates", "uncertified_modes", "fill_cache", "cache_entry",
           "design_key", "KNOWN"]

KNOWN = Path(__file__).with_name("known_certificates.json")


def cache_dir() -> Path | None:
    """The cache folder, or None when caching is off."""
    explicit = os.environ.get("HYBRIDCTL_CACHE_DIR")
    if explicit is not None:
        return None if explicit.lower() in ("", "off", "0", "none") else Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "hybridctl"


def control_version() -> str:
    """The installed python-control's version ("unknown" when it is not installed).

    Read from the ``Version:`` line of the ``control-*.dist-info/METADATA`` next to the
    package when there is exactly one; else from :mod:`importlib.metadata`, whose import
    alone costs a cold ``hybridctl simulate`` a tenth of its budget.
    """
    spec = importlib.util.find_spec("control")
    if spec is None:
        return "unknown"
    if spec.origin:
        found = list(Path(spec.origin).parent.parent.glob("control-*.dist-info/METADATA"))
        if len(found) == 1:
            try:
                header = found[0].read_text(encoding="utf-8").split("\n\n", 1)[0]
            except (OSError, UnicodeDecodeError):
                header = ""
            versions = [line[8:].strip() for line in header.splitlines() if line.startswith("Version:")]
            if len(versions) == 1 and versions[0]:
                return versions[0]
    from importlib import metadata

    try:
        return metadata.version("control")
    except metadata.PackageNotFoundError:
        return "unknown"


def design_key(design: Design) -> str:
    """A hash of everything ``K`` and ``P`` of ``design`` depend on (python-control's version included)."""
    poles = None if design.poles is None else [[complex(p).real, complex(p).imag] for p in design.poles]
    data = {"model": design.model, "axes": list(design.axes), "method": design.method, "poles": poles,
            "q": None if design.q is None else list(design.q),
            "r": None if design.r is None else list(design.r), "control": control_version(),
            "stored": "unsymmetrized P"}
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()


def _digest(payload: dict) -> str:
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def _poles_match(design: Design, acl: np.ndarray) -> bool:
    eig = np.sort_complex(np.linalg.eigvals(acl))
    if design.method != "place" or design.poles is None:
        return bool(np.max(eig.real) < 0.0)
    want = np.sort_complex(np.asarray(design.poles, dtype=complex))
    return bool(np.allclose(eig, want, rtol=1e-6, atol=1e-6))


def _checked(entry: dict | None, design: Design, key: str, name: str, where: str) -> Certificate | None:
    """The certificate of a stored entry of ``design``, or None unless every check passes."""
    if entry is None:
        return None
    try:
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
    except (ValueError, KeyError, TypeError, VerificationError):
        return None


def _read(path: Path) -> dict | None:
    """The JSON object in ``path``, or None (missing, unreadable, not an object)."""
    try:
        entry = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return entry if isinstance(entry, dict) else None


def _known(key: str) -> dict | None:
    """The shipped table's entry under ``key``, if any."""
    table = _read(KNOWN)
    entry = None if table is None else table.get(key)
    return entry if isinstance(entry, dict) else None


def cache_entry(design: Design) -> dict:
    """The stored form of ``design``'s ``K`` and ``P`` (as python-control gave them, ``P`` not
    symmetrized) under its key, with their digest."""
    key = design_key(design)
    payload = {"key": key, "gain": np.asarray(design.gain).tolist(), "lyapunov": np.asarray(design.lyapunov).tolist()}
    return dict(payload, digest=_digest(payload))


def _store(path: Path, design: Design) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(cache_entry(design)))
        os.replace(tmp, path)
    except OSError:
        pass                                   # a read-only cache only costs speed


def design_certificate(design: Design, *, mode: str = "", where: str | None = None) -> Certificate:
    """The checked certificate of one design, from the cache or the shipped table when a valid entry exists.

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
    key = design_key(design)
    where = where or design.where
    path = None if folder is None else folder / f"cert-{key[:32]}.json"
    cached = None if path is None else _read(path)
    for entry in (cached, _known(key)):
        found = _checked(entry, design, key, mode, where)
        if found is not None and entry is not None:
            # checked: later readers of design.gain (the controllers' settings defaults,
            # the supervisor's P) then need no python-control either
            design.adopt(np.asarray(entry["gain"], dtype=float), np.asarray(entry["lyapunov"], dtype=float))
            if entry is not cached and path is not None:
                _store(path, design)
            return found
    a, b = design.matrices
    k = design.gain
    cert = certify(a - b @ k, b, k, design.lyapunov, mode=mode, state_names=design.state_names, where=where)
    if path is not None:
        _store(path, design)
    return cert


def spec_certificates(spec) -> dict[str, Certificate]:
    """Certificates of every mode of ``spec.automaton`` whose controller kind has one, by mode name.

    A mode of a kind without a linear error design (:func:`hybrid.control.kinds.certified`:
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
            raise VerificationError(f"mode {name}: found no linear design, so no Lyapunov certificate; expected a "
                                    "design (poles or lqr weights)",
                                    where=where)
        try:
            certs[name] = design_certificate(mode.design, mode=name, where=where)
        except SpecError as exc:
            raise VerificationError(f"mode {name}: {exc.message}: no stable closed loop A - B K, so no "
                                    "Lyapunov function P > 0 exists", where=exc.where) from None
    return certs


def uncertified_modes(spec) -> dict[str, str]:
    """Mode name to controller kind, for every mode whose kind has no certificate (:mod:`hybrid.control.kinds`)."""
    from hybrid.control.kinds import KINDS

    return {name: mode.controller for name, mode in spec.automaton.modes.items()
            if mode.controller in KINDS and not KINDS[mode.controller].certified}


def fill_cache(spec) -> int:
    """Give every mode of ``spec`` its checked ``K`` and ``P`` and cache them; the number stored.

    Each design adopts its certificate's ``K`` and ``P`` (:func:`design_certificate`:
    the cache, the shipped table, else python-control), so the caller's runtime
    needs no python-control for a shipped or cached design, and the first
    ``hybridctl verify`` of the spec none at all. A mode without a design or
    without a certificate is skipped (reporting it is the caller's business);
    nothing is stored when caching is off.
    """
    stored = 0
    for name, mode in spec.automaton.modes.items():
        if mode.design is None:
            continue
        try:
            design_certificate(mode.design, mode=name, where=spec.where(f"modes.{name}.design"))
        except (SpecError, VerificationError):
            continue
        stored += 1
    return 0 if cache_dir() is None else stored
