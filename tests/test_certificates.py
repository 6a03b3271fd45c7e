"""Lyapunov certificates: residual, P > 0, one source with the runtime, sound decay bounds, cache."""

from __future__ import annotations

import json

import numpy as np
import pytest
from _verify_support import analysis, spec
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm, solve_continuous_lyapunov

from automata.linear import Design
from verify.cache import cache_dir, design_certificate
from verify.certificates import certify, relative_residual
from verify.errors import VerificationError


def test_every_mode_has_a_checked_certificate_from_its_design():
    for name, cert in analysis().certificates.items():
        design = spec().automaton.modes[name].design
        assert cert.residual <= 1e-9
        assert relative_residual(cert.closed_loop, cert.lyapunov) <= 1e-9
        assert np.all(np.linalg.eigvalsh(cert.lyapunov) > 0)
        np.testing.assert_allclose(cert.closed_loop, design.closed_loop, atol=1e-12)
        np.testing.assert_allclose(cert.lyapunov, design.lyapunov, atol=1e-12)
        # independent solver: scipy's Lyapunov solver on A^T X + X A = -I
        other = solve_continuous_lyapunov(cert.closed_loop.T, -np.eye(cert.closed_loop.shape[0]))
        np.testing.assert_allclose(cert.lyapunov, other, rtol=1e-9, atol=1e-12)


def test_state_space_is_the_closed_loop():
    cert = analysis().certificates["q1"]
    sys = cert.state_space()
    np.testing.assert_allclose(sys.A, cert.closed_loop)
    assert sys.B.shape == (6, 3)


def _sample_bound(cert, rng, n=300):
    worst = 0.0
    for _ in range(n):
        x0 = rng.normal(size=cert.closed_loop.shape[0]) * rng.uniform(0.01, 5.0)
        t = rng.uniform(0.0, 12.0)
        x = expm(cert.closed_loop * t) @ x0
        v = float(x @ cert.lyapunov @ x)
        bound = float(cert.bound(t, x0))
        env = float(cert.envelope(t)) * cert.value(x0)
        worst = max(worst, v / bound, v / env)
    return worst


@pytest.mark.parametrize("mode", ["q0", "q1", "q3"])
def test_sampled_states_never_exceed_the_decay_bounds(mode):
    rng = np.random.default_rng(7)
    assert _sample_bound(analysis().certificates[mode], rng) <= 1.0


def test_the_tighter_bound_is_kept_and_the_modal_one_wins_late():
    cert = analysis().certificates["q1"]
    x0 = np.ones(6)
    lyap = cert.value(x0) * np.exp(-cert.rate * 8.0)
    assert cert.bound(8.0, x0) < lyap          # modal bound tighter at long times
    assert cert.bound(0.0, x0) <= cert.value(x0) * (1 + 1e-8)


def test_defective_loop_is_bounded_soundly():
    # a Jordan block: A = [[-1, 1], [0, -1]] is defective
    acl = np.array([[-1.0, 1.0], [0.0, -1.0]])
    cert = certify(acl, np.eye(2), np.zeros((2, 2)), mode="jordan")
    assert _sample_bound(cert, np.random.default_rng(3)) <= 1.0


def test_chord_lies_above_the_envelope():
    cert = analysis().certificates["q1"]
    for ratio in (0.5, 0.1, 1e-3, 1e-5):
        tau = cert.chord_time(ratio)
        assert tau >= cert.settle_time(ratio) - 1e-12
        s = np.linspace(0.0, tau, 2001)
        chord = 1.0 - (1.0 - ratio) * s / tau
        assert np.all(cert.envelope(s) <= chord * (1 + 2e-9))   # the envelope carries a 1e-9 rounding guard
        assert cert.envelope(tau) <= ratio * (1 + 1e-9)


def test_non_hurwitz_loop_has_no_lyapunov_function():
    with pytest.raises(VerificationError, match="not Hurwitz.*no Lyapunov function"):
        certify(np.array([[0.0, 1.0], [0.0, 0.0]]), np.eye(2), np.zeros((2, 2)), mode="q9", where="x:1: modes.q9")


def test_bad_candidate_p_is_rejected():
    acl = np.array([[0.0, 1.0], [-2.0, -3.0]])
    with pytest.raises(VerificationError, match="residual"):
        certify(acl, np.eye(2), np.zeros((2, 2)), np.eye(2))
    with pytest.raises(VerificationError, match="expected a finite 2x2 P"):
        certify(acl, np.eye(2), np.zeros((2, 2)), np.eye(3))


def test_cache_entries_are_revalidated(tmp_path, monkeypatch):
    monkeypatch.setenv("HYBRIDCTL_CACHE_DIR", str(tmp_path))
    design = Design(axes=("x",), method="place", poles=(-1.0, -2.0))
    first = design_certificate(design, mode="m")
    (entry,) = list(tmp_path.glob("cert-*.json"))
    data = json.loads(entry.read_text())
    data["lyapunov"] = [[1.0, 0.0], [0.0, 1.0]]          # forged P, digest no longer matches
    entry.write_text(json.dumps(data))
    again = design_certificate(Design(axes=("x",), method="place", poles=(-1.0, -2.0)), mode="m")
    np.testing.assert_allclose(again.lyapunov, first.lyapunov)
    entry.write_text("{not json")
    third = design_certificate(Design(axes=("x",), method="place", poles=(-1.0, -2.0)), mode="m")
    np.testing.assert_allclose(third.lyapunov, first.lyapunov)
    assert cache_dir() == tmp_path
    monkeypatch.setenv("HYBRIDCTL_CACHE_DIR", "off")
    assert cache_dir() is None


@settings(max_examples=15, deadline=None)
@given(st.floats(0.3, 3.0), st.floats(0.3, 3.0), st.floats(1e-6, 0.9))
def test_random_designs_bounds_and_chords_are_sound(p1, p2, ratio):
    if abs(p1 - p2) < 1e-3:
        p2 = p1 + 0.5
    design = Design(axes=("x",), method="place", poles=(-p1, -p2))
    _, b = design.matrices
    cert = certify(design.closed_loop, b, design.gain, mode="m")
    assert _sample_bound(cert, np.random.default_rng(int(1e3 * p1)), n=60) <= 1.0
    tau = cert.chord_time(ratio)
    s = np.linspace(0.0, tau, 400)
    assert np.all(cert.envelope(s) <= (1.0 - (1.0 - ratio) * s / tau) * (1 + 2e-9))


def test_design_adopts_a_checked_solution_and_refuses_wrong_shapes():
    import numpy as np

    from automata.linear import Design

    fresh = Design(axes=("x",), method="place", poles=(-1.0, -2.0))
    solved = Design(axes=("x",), method="place", poles=(-1.0, -2.0))
    fresh.adopt(solved.gain, solved.lyapunov)
    assert np.array_equal(fresh.gain, solved.gain) and np.array_equal(fresh.lyapunov, solved.lyapunov)
    with pytest.raises(ValueError, match=r"expected K \(1, 2\)"):
        Design(axes=("x",), method="place", poles=(-1.0, -2.0)).adopt(np.zeros((2, 2)), np.eye(2))


# -- the table of the embedded specs' certificates shipped with the package ----------------------------------------

def _fresh(design: Design) -> Design:
    """The same design, nothing computed or adopted yet."""
    return Design(axes=design.axes, method=design.method, poles=design.poles, q=design.q, r=design.r,
                  model=design.model)


def test_the_shipped_table_is_bit_identical_to_python_control():
    """Every design of the default spec is in the table, with python-control's own K and P, bit for bit."""
    from verify.cache import KNOWN, design_key

    table = json.loads(KNOWN.read_text())
    for name, mode in spec().automaton.modes.items():
        design = _fresh(mode.design)
        key = design_key(design)
        assert key in table, f"mode {name} is missing from {KNOWN.name}: run python -m tools.certificates"
        entry = table[key]
        assert np.array_equal(np.array(entry["gain"]), design.gain)          # control.place
        assert np.array_equal(np.array(entry["lyapunov"]), design.lyapunov)  # control.lyap, unsymmetrized


def test_a_shipped_entry_is_checked_and_spares_the_design(tmp_path, monkeypatch):
    """With the cache off, a design of the table adopts K and P without computing them; a forged table
    entry is refused and the design is computed instead."""
    import verify.cache as cache

    monkeypatch.setenv("HYBRIDCTL_CACHE_DIR", "off")
    design = spec().automaton.modes["q1"].design
    expected = _fresh(design)
    expected_p = expected.lyapunov
    adopted = _fresh(design)
    monkeypatch.setattr(Design, "_place", lambda self, a, b: pytest.fail("K computed despite the table"))
    cert = design_certificate(adopted, mode="q1")
    assert np.array_equal(adopted.gain, expected.gain) and np.array_equal(adopted.lyapunov, expected_p)
    assert np.array_equal(cert.lyapunov, 0.5 * (expected_p + expected_p.T))
    monkeypatch.undo()

    monkeypatch.setenv("HYBRIDCTL_CACHE_DIR", "off")
    table = json.loads(cache.KNOWN.read_text())
    key = cache.design_key(design)
    forged = dict(table[key], lyapunov=np.eye(6).tolist())
    forged["digest"] = cache._digest({"key": key, "gain": forged["gain"], "lyapunov": forged["lyapunov"]})
    (tmp_path / "known.json").write_text(json.dumps({key: forged}))
    monkeypatch.setattr(cache, "KNOWN", tmp_path / "known.json")
    again = _fresh(design)
    design_certificate(again, mode="q1")                   # residual check fails: P recomputed
    assert np.array_equal(again.lyapunov, expected_p)


def test_a_cold_simulate_imports_no_python_control(tmp_path):
    """``hybridctl simulate`` on the default spec with an empty cache reads the shipped table."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    env = dict(os.environ, HYBRIDCTL_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(root))
    probe = ("import sys; from hybridctl.cli import main; status = main(['simulate']); "
             "print(status, 'control' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", probe], env=env, check=True, capture_output=True, text=True)
    assert out.stdout.split()[-2:] == ["0", "False"]
    # and the cache is filled: one entry per distinct design ([x, y, theta], [x, y] and q5's [theta])
    from automata import load_spec
    from verify.cache import design_key

    designs = {design_key(m.design) for m in load_spec(root / "specs" / "field_robot.yaml").automaton.modes.values()}
    assert len(designs) == 3 and len(list((tmp_path / "cache").glob("cert-*.json"))) == len(designs)


def test_control_version_is_the_installed_metadata():
    from importlib.metadata import version

    from verify.cache import control_version

    assert control_version() == version("control")
