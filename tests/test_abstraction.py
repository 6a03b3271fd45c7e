"""The three-state abstraction: Lambda dominates V, T_stable, the automaton's shape."""

from __future__ import annotations

import numpy as np
from _verify_support import analysis, spec
from scipy.linalg import expm

from automata.graph import to_dot, to_json
from verify.abstraction import ERROR, abstract_mode, abstraction_automaton, state_name


def test_lambda_dominates_v_and_returns_to_the_entry_value():
    an = analysis()
    rng = np.random.default_rng(5)
    for name in ("q1", "q4"):
        cert = an.certificates[name]
        chol = np.linalg.cholesky(cert.lyapunov)
        for entry in (2 * an.level, 50 * an.level, 1e4 * an.level):
            ab = abstract_mode(cert, an.level, entry)
            assert ab.t_stable == ab.t_penalty + ab.dwell and ab.penalty == entry - an.level
            assert np.isclose(ab.alpha0 * ab.dwell, ab.penalty)
            for _ in range(40):
                z = rng.normal(size=len(cert.state_names))
                x0 = np.linalg.solve(chol.T, z / np.linalg.norm(z)) * np.sqrt(entry)   # V(x0) = entry
                for s in np.linspace(0.0, 1.2 * ab.dwell, 25):
                    x = expm(cert.closed_loop * s) @ x0
                    assert cert.value(x) <= ab.bound(s) * (1 + 1e-8)
            assert ab.bound(ab.dwell) == an.level


def test_entered_below_the_level_is_stabilized_at_once():
    an = analysis()
    ab = abstract_mode(an.certificates["q2"], an.level, 0.5 * an.level)
    assert ab.dwell == 0.0 and ab.penalty == 0.0 and ab.alpha0 == 0.0


def test_automaton_of_the_abstraction():
    an = analysis()
    abstractions = {n: abstract_mode(c, an.level, 10 * an.level) for n, c in an.certificates.items()}
    auto = abstraction_automaton(spec(), abstractions)
    assert len(auto.modes) == 3 * len(spec().automaton.modes) + 1
    assert auto.initial == state_name(spec().automaton.initial, "stabilized")
    edges = {(t.source, t.target, t.event) for t in auto.transitions}
    assert ("q1.active", ERROR, "stop") in edges and ("q1.entry", ERROR, "stop") in edges
    assert ("q1.stabilized", "q4.entry", "stop") in edges
    assert ("q1.active", "q3.entry", "switch6") in edges            # guard switches carry Lambda
    internal = [t for t in auto.transitions if t.source == "q1.entry" and t.target == "q1.active"][0]
    ab = abstractions["q1"]
    assert internal.guard({"T": ab.t_penalty}) and not internal.guard({"T": 0.99 * ab.t_penalty})
    assert '"error"' in to_dot(auto) and "q4.stabilized" in to_json(auto)
