"""The linear designs against independent computations: LQR from SciPy's Riccati solver, the pinned
python-control backend, the chord bisection against a brute-force search, forged cache entries, and the
"P not positive definite" refusal."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.linalg import solve_continuous_are, solve_continuous_lyapunov

from automata.errors import SpecError
from automata.linear import SOLVER, Design
from verify import cache
from verify.cache import design_certificate
from verify.certificates import certify
from verify.errors import VerificationError

LQR = Design(axes=("x", "y"), method="lqr", q=(4.0, 1.0, 9.0, 2.0), r=(0.5, 2.0))


def test_lqr_gain_is_the_riccati_solution():
    a, b = LQR.matrices
    q, r = np.diag(LQR.q), np.diag(LQR.r)
    x = solve_continuous_are(a, b, q, r)
    np.testing.assert_allclose(LQR.gain, np.linalg.solve(r, b.T @ x), rtol=1e-9, atol=1e-12)
    assert np.max(np.linalg.eigvals(LQR.closed_loop).real) < 0.0


def test_lqr_of_one_double_integrator_has_the_closed_form():
    # x'' = u with cost q1 x^2 + q2 x'^2 + r u^2: K = [sqrt(q1/r), sqrt(q2/r + 2 sqrt(q1/r))]
    q1, q2, r = 4.0, 3.0, 0.25
    design = Design(axes=("x",), method="lqr", q=(q1, q2), r=(r,))
    k1 = np.sqrt(q1 / r)
    np.testing.assert_allclose(design.gain, [[k1, np.sqrt(q2 / r + 2.0 * k1)]], rtol=1e-10)


def test_lyapunov_matrix_solves_the_lyapunov_equation():
    acl = LQR.closed_loop
    np.testing.assert_allclose(LQR.lyapunov, solve_continuous_lyapunov(acl.T, -np.eye(4)), rtol=1e-9, atol=1e-12)


def test_lqr_with_a_zero_input_weight_is_a_located_error():
    design = Design(axes=("x",), method="lqr", q=(1.0, 1.0), r=(0.0,), where="s.yaml:3: modes.q1.design")
    with pytest.raises(SpecError, match=r"^s\.yaml:3: modes\.q1\.design\.r: found r = \[0\.0\]; "
                                        r"expected finite, positive weights$"):
        _ = design.gain


def test_python_control_is_called_with_the_pinned_backend(monkeypatch):
    import control

    seen = []
    real_lyap, real_lqr = control.lyap, control.lqr

    def lyap(*args, **kwargs):
        seen.append(("lyap", kwargs.get("method")))
        return real_lyap(*args, **kwargs)

    def lqr(*args, **kwargs):
        seen.append(("lqr", kwargs.get("method")))
        return real_lqr(*args, **kwargs)

    monkeypatch.setattr(control, "lyap", lyap)
    monkeypatch.setattr(control, "lqr", lqr)
    design = Design(axes=("x",), method="lqr", q=(1.0, 2.0), r=(1.0,))
    assert design.lyapunov.shape == (2, 2)
    certify(design.closed_loop, design.matrices[1], design.gain, mode="m")
    assert SOLVER == "scipy"
    assert seen == [("lqr", "scipy"), ("lyap", "scipy"), ("lyap", "scipy")]


def _brute_chord_time(cert, ratio: float, grid: np.ndarray) -> float:
    """The smallest grid ``tau`` whose chord lies above the envelope on a fine sampling of ``[0, tau]``."""
    for tau in grid:
        s = np.linspace(0.0, tau, 4001)
        if np.all(cert.envelope(s) <= (1.0 - (1.0 - ratio) * s / tau) * (1 + 2e-9)):   # the envelope's guard
            return float(tau)
    raise AssertionError("no tau on the grid")


def _certificate(poles) -> object:
    design = Design(axes=("x",), method="place", poles=poles)
    return certify(design.closed_loop, design.matrices[1], design.gain, mode="m")


@pytest.mark.parametrize("rate, gain, modal_rate, ratio", [
    (None, None, None, 0.01),        # the design's own bounds: the chord to the settle time dominates
    (0.2, 3.0, -2.0, 0.01),          # a slow Lyapunov rate, a steep modal bound: bisection
    (0.5, 2.0, -1.5, 0.1),
    (0.1, 5.0, -3.0, 1e-3),
])
def test_chord_time_is_the_smallest_dominating_chord(rate, gain, modal_rate, ratio):
    import dataclasses

    cert = _certificate((-1.0, -2.0))
    if rate is not None:
        cert = dataclasses.replace(cert, rate=rate, modal_gain=gain, modal_rate=modal_rate)
    low, high = cert.settle_time(ratio), cert.lyapunov_time(ratio)
    tau = cert.chord_time(ratio)
    grid = np.linspace(low, high, 2001)
    brute = _brute_chord_time(cert, ratio, grid)
    assert brute - (grid[1] - grid[0]) <= tau <= brute + 1e-9
    if rate is not None:
        assert tau > low + 0.05 * (high - low)           # the bisection was needed


def _forge(entry: dict, **changes) -> dict:
    out = dict(entry, **changes)
    out["digest"] = cache._digest({"key": out["key"], "gain": out["gain"], "lyapunov": out["lyapunov"]})
    return out


@pytest.mark.parametrize("change", ["gain", "key", "nonfinite", "shape", "lyapunov"])
def test_forged_cache_entries_with_valid_digests_are_recomputed(tmp_path, monkeypatch, change):
    monkeypatch.setenv("HYBRIDCTL_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(cache, "KNOWN", tmp_path / "none.json")
    poles = (-1.0, -2.0)
    first = design_certificate(Design(axes=("x",), method="place", poles=poles), mode="m")
    (path,) = tmp_path.glob("cert-*.json")
    entry = json.loads(path.read_text())
    forged = {"gain": _forge(entry, gain=[[6.0, 5.0]]),                    # poles -2, -3: a different design
              "key": _forge(entry, key="0" * 64),
              "nonfinite": _forge(entry, gain=[[float("nan"), 3.0]]),
              "shape": _forge(entry, gain=[[2.0, 3.0, 0.0]]),
              "lyapunov": _forge(entry, lyapunov=[[2.0, 0.0], [0.0, 2.0]])}[change]
    path.write_text(json.dumps(forged))
    fresh = Design(axes=("x",), method="place", poles=poles)
    again = design_certificate(fresh, mode="m")
    np.testing.assert_allclose(fresh.gain, [[2.0, 3.0]], rtol=1e-12)   # s^2 + 3 s + 2
    np.testing.assert_allclose(again.lyapunov, first.lyapunov, rtol=1e-12)
    assert json.loads(path.read_text())["digest"] == entry["digest"]   # the forged entry was replaced


def test_p_not_positive_definite_is_refused():
    # a loop so stiff that flipping P's tiny eigenvalue stays within the residual tolerance
    acl = np.diag([-1.0, -1e10])
    exact = solve_continuous_lyapunov(acl.T, -np.eye(2))
    forged = exact.copy()
    forged[1, 1] = -exact[1, 1]
    smallest = np.linalg.eigvalsh(forged)[0]
    assert smallest < 0.0
    with pytest.raises(VerificationError, match=rf"^w: mode m: P is not positive definite: found the smallest "
                                                rf"eigenvalue {smallest:.3g}, expected a positive one$"):
        certify(acl, np.eye(2), np.zeros((2, 2)), forged, mode="m", where="w")
    assert certify(acl, np.eye(2), np.zeros((2, 2)), exact, mode="m").p_range[0] > 0.0
