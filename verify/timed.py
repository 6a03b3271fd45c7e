"""The exact check of one timed plan: run the loop the robot runs, then judge the run.

:func:`concrete_outcome` is what every verdict on a timed plan rests on: the
library check, the symbolic check's replay of a counterexample and the fix
synthesis all call it.
"""

from __future__ import annotations

from hybrid.settings import settings_of
from verify.cache import uncertified_modes
from verify.concrete import Analysis, Outcome, check_run
from verify.errors import VerificationError
from verify.result import Schedule, Switch

__all__ = ["concrete_outcome", "tick_budget", "no_certificate", "MAX_TICKS"]


#: Control ticks one run may take by default (2,000 s of plan at 50 Hz, a few seconds of work).
MAX_TICKS = 100_000


def tick_budget(spec, plan, *, max_ticks: int = MAX_TICKS) -> int:
    """The control ticks a run of ``plan`` needs, refused above ``max_ticks`` before any work.

    Raises
    ------
    VerificationError
        Located at the trajectory: the ticks needed (duration × control rate) and the limit.
    """
    rate = 1.0 / settings_of(spec).simulation.control_period
    ticks = plan.longest_duration * rate
    if not ticks <= max_ticks:
        raise VerificationError(f"found a run that would need {ticks:.3g} control ticks ({plan.longest_duration:.6g} s "
                                f"at {rate:g} Hz), the limit is {max_ticks}; expected a shorter plan or a "
                                "lower simulation.control_rate", where=plan.where("waypoints"))
    return int(ticks)


def concrete_outcome(analysis: Analysis, plan, *, plant: str = "kinematic", max_ticks: int = MAX_TICKS):
    """Run the loop on a timed plan and judge the run: ``(schedule, outcome)``.

    Raises
    ------
    VerificationError
        When the run would take more than ``max_ticks`` control ticks.
    """
    from verify.run import nominal_run

    tick_budget(analysis.spec, plan, max_ticks=max_ticks)
    run = nominal_run(analysis.spec, plan, plant=plant)
    switches = tuple(Switch(s.time, s.source, s.target, s.transition, s.event, s.lyapunov_before,
                            float(run.lyapunov[run.tick(s.time)])) for s in run.switches)
    schedule = Schedule(run.initial, switches, tuple(sorted(run.planner_events)), float(run.times[-1]), run.dt)
    visited = dict.fromkeys((run.initial, *(s.target for s in run.switches)))
    blind = uncertified_modes(analysis.spec)
    unjudged = [no_certificate(name, blind[name]) for name in visited if name in blind]
    if unjudged:
        return schedule, Outcome((), (), (), undecided=tuple(unjudged))
    return schedule, check_run(analysis, run)


def no_certificate(mode: str, kind: str) -> str:
    """The note of a visited mode whose controller kind has no certificate."""
    return (f"mode {mode} (controller {kind!r}) has no certificate: its kind has no linear error design, so "
            "the run through it cannot be judged (UNKNOWN, not a guessed certificate)")
