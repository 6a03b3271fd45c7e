"""The symbolic check: agreement with the concrete check, the invariant, counterexamples, UNKNOWN."""

from __future__ import annotations

import numpy as np
import pytest
import z3
from _verify_support import SPEC, TRAJECTORIES, analysis, examples, plan

from verify.check import check_trajectory
from verify.result import SAFE, UNKNOWN, UNSAFE
from verify.symbolic import check_symbolic, samples, symbolic_model
from verify.timed import concrete_outcome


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


INTERVALS = [n for n in examples() if not plan(n).is_timed]


def _inside(p, durations) -> bool:
    box = p.durations()
    return all(box[k].lo - 1e-9 <= v <= box[k].hi + 1e-9 for k, v in durations)


#: The verdict of every shipped interval example (docs/trajectories.md): never SAFE, since an interval
#: plan's run is not bounded soundly; UNSAFE where the box holds unsafe timings.
INTERVAL_VERDICTS = {"early_stop_intervals": UNSAFE, "field_survey_intervals": UNKNOWN,
                     "stop_start_intervals": UNKNOWN}
UNSAFE_INTERVALS = [name for name, verdict in INTERVAL_VERDICTS.items() if verdict == UNSAFE]


def test_every_interval_example_has_its_expected_verdict_stated():
    assert sorted(INTERVALS) == sorted(INTERVAL_VERDICTS)


@pytest.mark.parametrize("name", INTERVALS)
def test_genuine_interval_plans_are_never_called_safe(name):
    result = check_trajectory(SPEC, TRAJECTORIES / f"{name}.yaml", timeout=300.0)
    assert result.method == "symbolic" and result.verdict == INTERVAL_VERDICTS[name], result.notes
    assert any("interval plan" in n and "not bounded soundly" in n for n in result.notes)
    if result.verdict == UNKNOWN:
        # Spacer's invariant of the sampled model is still re-checked independently
        assert result.invariant is not None and result.invariant.checked


@pytest.mark.parametrize("name", UNSAFE_INTERVALS)
def test_unsafe_interval_verdicts_are_confirmed_inside_the_box(name):
    result = check_trajectory(SPEC, TRAJECTORIES / f"{name}.yaml", timeout=300.0)
    assert result.verdict == UNSAFE, result.notes
    cex = result.counterexample
    assert _inside(plan(name), cex.durations)
    timed = plan(name).with_durations(dict(cex.durations))
    replay = concrete_outcome(analysis(), timed)[1]
    assert not replay.safe and replay.violations[0].event == cex.event
    assert replay.violations[0].time == pytest.approx(cex.time)


@pytest.mark.parametrize("name", INTERVALS)
def test_random_timed_plans_in_the_box_agree_symbolically_and_concretely(name):
    """Points of the box are timed plans: there the symbolic model is exact (SAFE allowed)."""
    rng = np.random.default_rng(11)
    for _ in range(2):
        timed = plan(name).with_durations(lambda iv: float(rng.uniform(iv.lo, iv.hi)))
        concrete = check_trajectory(SPEC, timed)
        symbolic = check_trajectory(SPEC, timed, symbolic=True)
        assert symbolic.verdict == concrete.verdict
        if symbolic.verdict == SAFE:
            assert symbolic.invariant.checked


def test_samples_cover_the_box_corners_and_stay_inside():
    p = plan("stop_start_intervals")
    free = [k for k, iv in p.durations().items() if not iv.is_point]
    drawn = samples(p)
    for timed in drawn:
        assert timed.is_timed
        assert _inside(p, [(k, iv.lo) for k, iv in timed.durations().items()])
    corners = {tuple(timed.durations()[k].lo for k in free) for timed in drawn}
    every = {tuple(v) for v in np.array(np.meshgrid(*[[p.durations()[k].lo, p.durations()[k].hi]
                                                       for k in free])).reshape(len(free), -1).T}
    assert every <= {tuple(round(x, 12) for x in c) for c in corners}
    assert samples(plan("straight")) == [plan("straight")]


def test_solver_timeout_is_unknown_never_safe(monkeypatch):
    monkeypatch.setattr(z3.Fixedpoint, "query", lambda self, *q: z3.unknown)
    monkeypatch.setattr(z3.Fixedpoint, "reason_unknown", lambda self: "timeout")
    out = check_symbolic(analysis(), plan("straight"), timeout=0.01)
    assert out.verdict == UNKNOWN and any("timeout" in n for n in out.notes)
