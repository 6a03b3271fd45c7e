"""The symbolic check: agreement with the concrete check, the invariant, counterexamples, UNKNOWN."""

from __future__ import annotations

import pytest
import z3

from _verify_support import SPEC, TRAJECTORIES, analysis, examples, plan
from verify.check import check_trajectory, concrete_outcome
from verify.result import SAFE, UNKNOWN, UNSAFE
from verify.symbolic import check_symbolic, symbolic_model


@pytest.mark.parametrize("name", [n for n in examples() if plan(n).is_timed])
def test_symbolic_and_concrete_agree_on_timed_examples(name):
    concrete = check_trajectory(SPEC, TRAJECTORIES / f"{name}.yaml")
    symbolic = check_trajectory(SPEC, TRAJECTORIES / f"{name}.yaml", symbolic=True)
    assert symbolic.verdict == concrete.verdict
    if symbolic.verdict == SAFE:
        assert symbolic.invariant is not None and symbolic.invariant.checked
    else:
        assert symbolic.counterexample.event == concrete.counterexample.event
        assert symbolic.counterexample.time == pytest.approx(concrete.counterexample.time)


def test_invariant_recheck_is_independent_and_can_fail():
    from verify.symbolic import _recheck

    model = symbolic_model(analysis(), plan("straight"))
    wrong = [z3.BoolVal(False)] + [z3.BoolVal(True)] * (len(model.predicates) - 1)
    inv = _recheck(model, wrong)
    assert not inv.initiation and not inv.safety and not inv.checked


def test_interval_plans_are_checked_symbolically():
    for name in [n for n in examples() if not plan(n).is_timed]:
        result = check_trajectory(SPEC, TRAJECTORIES / f"{name}.yaml")
        assert result.method == "symbolic" and result.verdict in (SAFE, UNSAFE)
        assert any("interval plan" in n for n in result.notes)
        if result.verdict == UNSAFE:
            # the solved durations replay as UNSAFE in the concrete check
            cex = result.counterexample
            timed = plan(name).with_durations(dict(cex.durations), within=False)
            assert not concrete_outcome(analysis(), timed)[1].safe
            for key, value in cex.durations:
                iv = plan(name).durations()[key]
                if key.endswith(".speed"):
                    continue
                assert iv.lo - 1e-9 <= value <= iv.hi + 1e-9


def test_solver_timeout_is_unknown_never_safe(monkeypatch):
    monkeypatch.setattr(z3.Fixedpoint, "query", lambda self, *q: z3.unknown)
    monkeypatch.setattr(z3.Fixedpoint, "reason_unknown", lambda self: "timeout")
    out = check_symbolic(analysis(), plan("straight"), timeout=0.01)
    assert out.verdict == UNKNOWN and any("timeout" in n for n in out.notes)
