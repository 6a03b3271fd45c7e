"""The synthesis budget: counted in control ticks of the trial runs, so the fix is a function of the inputs."""

from __future__ import annotations

import dataclasses
import json
import time

import pytest
from _verify_support import SPEC, TRAJECTORIES, analysis

from hybridctl.cli import main
from verify.check import check_trajectory
from verify.errors import VerificationError
from verify.synthesis import BUDGET, checked_budget, synthesize_fix

EARLY_STOP = TRAJECTORIES / "early_stop.yaml"       # a stop too early: UNSAFE, fixed by a slower leg


def _plan():
    from hybrid.plan.format import load_trajectory

    return load_trajectory(EARLY_STOP)


def _spent(note: str, budget: int) -> bool:
    return (note.startswith(f"synthesis failed: {EARLY_STOP}: found the synthesis "
                            f"budget of {budget} control ticks spent after ")
            and note.endswith("ticks); expected a larger budget (--synthesis-budget) for the search"))


@pytest.fixture(scope="module")
def fix():
    return synthesize_fix(analysis(), _plan())


def test_the_ticks_counted_are_the_ticks_the_trial_runs_executed(fix, monkeypatch):
    """Counted from outside: every run of the loop the search makes, and the ticks it records."""
    import verify.run

    lengths = []
    real = verify.run.nominal_run

    def counted(*args, **kwargs):
        run = real(*args, **kwargs)
        lengths.append(len(run.times))
        return run

    monkeypatch.setattr(verify.run, "nominal_run", counted)
    again = synthesize_fix(analysis(), _plan())
    assert (again.runs, again.ticks) == (len(lengths), sum(lengths)) == (fix.runs, fix.ticks)
    assert fix.durations and 1 < fix.runs < fix.ticks <= BUDGET
    assert (f"({fix.runs} runs of the loop: {fix.ticks} control ticks, {100.0 * fix.ticks / BUDGET:.3g} % of the "
            f"synthesis budget of {BUDGET})") in fix.note


def test_the_same_plan_gives_the_same_fix_whatever_the_clock(fix, monkeypatch):
    """A clock that jumps an hour per reading (a machine under any load) changes nothing."""
    readings = iter(range(0, 10**9, 3600))
    monkeypatch.setattr(time, "perf_counter", lambda: float(next(readings)))
    assert synthesize_fix(analysis(), _plan()) == fix


def test_the_budget_is_exact_and_no_fix_is_found_beyond_it(fix):
    exact = synthesize_fix(analysis(), _plan(), budget=fix.ticks)
    assert dataclasses.replace(exact, note=fix.note) == fix
    assert exact.note.endswith(f"{fix.ticks} control ticks, 100 % of the synthesis budget of {fix.ticks})")
    short = synthesize_fix(analysis(), _plan(), budget=fix.ticks - 1)
    assert short.durations == () and short.runs == fix.runs and short.ticks == fix.ticks
    assert _spent(short.note, fix.ticks - 1), short.note


def test_a_budget_of_one_is_spent_on_the_first_run_and_the_verdict_stands():
    result = check_trajectory(SPEC, EARLY_STOP, synthesize=True, synthesis_budget=1)
    assert result.verdict == "UNSAFE" and result.fix.durations == () and result.fix.runs == 1
    assert _spent(result.fix.note, 1) and f"after 1 trial runs ({result.fix.ticks} ticks)" in result.fix.note


def test_the_solver_timeout_does_not_bound_the_synthesis(fix):
    result = check_trajectory(SPEC, EARLY_STOP, synthesize=True, timeout=1e-9)
    assert result.fix == fix


@pytest.mark.parametrize("budget", [0, -3, 1.5, 1e6, True, "100", None])
def test_a_bad_budget_is_a_located_error(budget):
    with pytest.raises(VerificationError, match=r"^synthesis_budget: found .*; expected a positive number of "
                                                r"control ticks for the synthesis' trial runs$"):
        check_trajectory(SPEC, EARLY_STOP, synthesize=True, synthesis_budget=budget)
    assert checked_budget(7) == 7


@pytest.mark.parametrize("value, found", [("0", "0"), ("-5", "-5"), ("1.5", "'1.5'"), ("x", "'x'"), ("", "''")])
def test_a_bad_synthesis_budget_is_a_usage_error(capsys, value, found):
    assert main(["verify", "early_stop", "--synthesis-budget", value]) == 2
    err = capsys.readouterr().err
    assert (f"argument --synthesis-budget: found {found}; expected a positive number of control ticks for the "
            "synthesis' trial runs") in err and "Traceback" not in err


def test_the_command_line_budget_reaches_the_synthesis(capsys):
    assert main(["verify", "early_stop", "--json", "--synthesis-budget", "1"]) == 1
    note = json.loads(capsys.readouterr().out)["fix"]["note"]
    assert "found the synthesis budget of 1 control ticks spent after 1 trial runs" in note


def test_a_batch_passes_the_budget_on_to_every_plan(capsys, fix):
    def batch(*argv):
        capsys.readouterr()
        status = main(["verify", "straight", "early_stop", "--executor", "serial", *argv])
        return status, [json.loads(line) for line in capsys.readouterr().out.splitlines()][:-1]

    status, lines = batch("--synthesis-budget", "1")
    assert status == 1 and [line["verdict"] for line in lines] == ["SAFE", "UNSAFE"] and "fix" not in lines[0]
    assert lines[1]["fix"]["durations"] == [] and lines[1]["fix"]["runs"] == 1
    assert "found the synthesis budget of 1 control ticks spent" in lines[1]["fix"]["note"]
    status, lines = batch("--synthesis-budget", str(fix.ticks))
    assert status == 1 and lines[1]["fix"]["durations"] == [list(d) for d in fix.durations]
    assert (lines[1]["fix"]["runs"], lines[1]["fix"]["ticks"]) == (fix.runs, fix.ticks)


def test_the_help_gives_the_default_budget(capsys):
    assert main(["verify", "--help"]) == 0
    assert f"(default {BUDGET})" in " ".join(capsys.readouterr().out.split())
