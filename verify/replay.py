"""Replay a counterexample in the simulator: is it real or only the abstraction's?

The abstraction is conservative: a counterexample says the Lyapunov *bound*
had not settled when the reference changed. Replaying the run in the
simulator shows what the system does. What SAFE claims is that at every
reference change (a switch labelled with a planner event, ``start`` or
``stop``) the source mode's ``V_j`` is at most the settled level ``L``, that the
run completes on the goal, and that Branicky's per-visit condition holds up to
each visit's certified floor; so the counterexample is **real** when the
simulated run breaks one of these (``V_source > L (1 + LEVEL_RTOL)`` at some
reference change, see :func:`reference_change_levels`; a missed goal or an
untaken event; a visit of a mode ``j`` that ends with ``V_j`` above what its
floor allows), and **spurious** when it breaks none (only the abstraction's
bound had not settled).

Branicky's condition is judged by the verifier's own rule
(:func:`verify.branicky.branicky_breaks`), which needs each tick's error state to
bound the disturbance the held loop met; the simulator's trace records ``V``,
not those states. With the spec's realism off (an ideal plant) the simulated
run *is* the runtime's closed loop on the nominal plant, so the rule is applied
to :func:`verify.run.nominal_run` of the replayed plant, which keeps the
states. With realism on (slip, noise, lag, mismatch) no such run exists in the
verifier; the label then uses the simulator's diagnostic
(``SimulationResult.branicky_violations``, the constant
``simulation.branicky_tolerance``) and says so (:attr:`Replay.rule`).

The simulator is passed in (``simulate=hybrid.sim.simulator.simulate``): the
verifier does not import the runtime's simulator (import direction).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Replay", "replay_counterexample", "reference_change_levels", "LEVEL_RTOL", "FLOOR_RULE",
           "DIAGNOSTIC_RULE"]

#: Relative tolerance on ``L`` when a simulated ``V`` at a reference change is compared with it.
LEVEL_RTOL = 1e-3
#: :attr:`Replay.rule`: Branicky judged up to each visit's certified floor, as the verifier does.
FLOOR_RULE = "certified floor"
#: :attr:`Replay.rule`: Branicky judged by the simulator's constant tolerance (realism on).
DIAGNOSTIC_RULE = "simulator diagnostic"


def reference_change_levels(result) -> list[tuple[str, str, float, float]]:
    """``(event, source, time, V_source)`` at every event-labelled switch of a simulated run.

    ``V_source`` is the source mode's value at the switch tick (the switch records it),
    when the reference changed.

    Parameters
    ----------
    result : hybrid.sim.result.SimulationResult
        Has ``trace`` (``t``, ``V``) and ``switches``.
    """
    return [(s.event, s.source, float(s.time), float(s.lyapunov_before))
            for s in result.switches if s.event is not None]


@dataclass(frozen=True)
class Replay:
    """The label of a replayed counterexample.

    Parameters
    ----------
    label : str
        ``"real"`` or ``"spurious"``.
    violations : tuple of tuple
        ``(mode, entry time, exit time, V at entry, V at exit)`` of every Branicky break (by ``rule``).
    at_counterexample : bool
        A break (of either kind) in the counterexample's mode within a second of its time.
    plant : str
        The plant simulated.
    above_level : tuple of tuple
        ``(event, source mode, time, V_source)`` of every reference change with
        ``V_source > L (1 + LEVEL_RTOL)``.
    level : float
        The settled level ``L``.
    missed_goal : bool
        The simulated run does not complete: it misses the goal or leaves a planner event untaken.
    rule : str
        How Branicky's condition was judged: :data:`FLOOR_RULE` (the verifier's rule, realism off)
        or :data:`DIAGNOSTIC_RULE` (the simulator's constant tolerance, realism on).
    """

    label: str
    violations: tuple[tuple[str, float, float, float, float], ...]
    at_counterexample: bool
    plant: str
    above_level: tuple[tuple[str, str, float, float], ...] = ()
    level: float = float("nan")
    missed_goal: bool = False
    rule: str = FLOOR_RULE

    def describe(self) -> str:
        """One line for humans."""
        branicky = ("Branicky's condition up to each visit's certified floor" if self.rule == FLOOR_RULE else
                    "Branicky's condition by the simulator's diagnostic (realism on: the verifier's floor "
                    "needs the nominal loop's error states)")
        if self.label == "spurious":
            return (f"spurious: the simulated run ({self.plant} plant) has V <= L at every reference change, "
                    f"completes on the goal and satisfies {branicky}; only the abstraction's bound "
                    "had not settled")
        where = " at the counterexample" if self.at_counterexample else ""
        parts = []
        if self.above_level:
            event, mode, t, v = self.above_level[0]
            parts.append(f"{len(self.above_level)} reference change(s) with V above L = {self.level:.4g} "
                         f"(first {event} from {mode} at {t:.2f} s, V_{mode} = {v:.4g} = {v / self.level:.3g} L)")
        if self.missed_goal:
            parts.append("the run does not complete (goal missed or a planner event untaken)")
        if self.violations:
            first = self.violations[0]
            parts.append(f"{branicky} breaks in {len(self.violations)} visit(s) (first {first[0]} "
                         f"{first[1]:.2f}-{first[2]:.2f} s, V {first[3]:.4g} -> {first[4]:.4g})")
        return f"real{where} ({self.plant} plant): " + "; ".join(parts)


def replay_counterexample(spec, trajectory, counterexample, *, simulate, plant: str = "kinematic",
                          tolerance=None) -> Replay:
    """Simulate the counterexample's run and label it.

    Parameters
    ----------
    spec : Spec or path
    trajectory : TrajectoryPlan or path
        The plan; retimed with ``counterexample.durations`` when the symbolic check solved them.
    counterexample : verify.result.Counterexample
    simulate : callable
        ``simulate(spec, plan, plant=...) -> SimulationResult`` (``hybrid.sim.simulator.simulate``).
    plant : str
        The plant to simulate (default: the nominal kinematic one).
    tolerance : verify.penalties.Tolerance, optional
        The settled box the counterexample was found with (default: the verifier's default box).
    """
    from hybrid.settings import settings_of
    from verify.check import analysis_for, load_inputs

    spec, plan = load_inputs(spec, trajectory)
    if counterexample.durations:
        plan = plan.with_durations(dict(counterexample.durations), within=False)
    elif not plan.is_timed:
        plan = plan.with_durations(lambda iv: iv.lo)
    analysis = analysis_for(spec, tolerance=tolerance)
    level = analysis.level
    result = simulate(spec, plan, plant=plant)
    if settings_of(spec).simulation.realism.ideal:
        from verify.branicky import branicky_breaks
        from verify.run import nominal_run

        rule, breaks = FLOOR_RULE, branicky_breaks(analysis, nominal_run(spec, plan, plant=plant))[0]
    else:
        rule, breaks = DIAGNOSTIC_RULE, result.branicky_violations()
    found = tuple((v["mode"], float(v["entry_time"]), float(v["exit_time"]), float(v["V_entry"]),
                   float(v["V_exit"])) for v in breaks)
    above = tuple(r for r in reference_change_levels(result) if r[3] > level * (1.0 + LEVEL_RTOL))
    missed = not result.summary()["completed"]
    near = (any(v[0] == counterexample.mode and abs(v[2] - counterexample.time) <= 1.0 for v in found)
            or any(r[1] == counterexample.mode and abs(r[2] - counterexample.time) <= 1.0 for r in above)
            or (missed and counterexample.kind in ("goal", "untaken")))
    return Replay("real" if found or above or missed else "spurious", found, near, plant, above, level, missed,
                  rule)
