"""Replay a counterexample in the simulator: is it real or only the abstraction's?

The abstraction is conservative: a counterexample says the Lyapunov *bound*
had not settled when the reference changed. Replaying the run in the
simulator shows what the system does: the counterexample is **real** when the
simulated trace breaks Branicky's condition (on some exit from a mode, ``V_j``
above its value at that mode's entry: ``SimulationResult.branicky_ok`` is
False), and **spurious** when it does not (only the abstraction breaks).

The simulator is passed in (``simulate=hybrid.simulator.simulate``): the
verifier does not import the runtime's simulator (import direction).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Replay", "replay_counterexample"]


@dataclass(frozen=True)
class Replay:
    """The label of a replayed counterexample.

    Parameters
    ----------
    label : str
        ``"real"`` or ``"spurious"``.
    violations : tuple of tuple
        ``(mode, entry time, exit time, V at entry, V at exit)`` of every Branicky break.
    at_counterexample : bool
        A break in the counterexample's mode that ends within a second of its time.
    plant : str
        The plant simulated.
    """

    label: str
    violations: tuple[tuple[str, float, float, float, float], ...]
    at_counterexample: bool
    plant: str

    def describe(self) -> str:
        """One line for humans."""
        if self.label == "spurious":
            return (f"spurious: the simulated run ({self.plant} plant) satisfies Branicky's condition; "
                    "only the abstraction's bound had not settled")
        first = self.violations[0]
        where = " at the counterexample" if self.at_counterexample else ""
        return (f"real: Branicky's condition breaks in simulation{where} ({len(self.violations)} visit(s); "
                f"first {first[0]} {first[1]:.2f}-{first[2]:.2f} s, V {first[3]:.4g} -> {first[4]:.4g})")


def replay_counterexample(spec, trajectory, counterexample, *, simulate, plant: str = "kinematic") -> Replay:
    """Simulate the counterexample's run and label it.

    Parameters
    ----------
    spec : Spec or path
    trajectory : TrajectoryPlan or path
        The plan; retimed with ``counterexample.durations`` when the symbolic check solved them.
    counterexample : verify.result.Counterexample
    simulate : callable
        ``simulate(spec, plan, plant=...) -> SimulationResult`` (``hybrid.simulator.simulate``).
    plant : str
        The plant to simulate (default: the nominal kinematic one).
    """
    from verify.check import load_inputs

    spec, plan = load_inputs(spec, trajectory)
    if counterexample.durations:
        plan = plan.with_durations(dict(counterexample.durations), within=False)
    elif not plan.is_timed:
        plan = plan.with_durations(lambda iv: iv.lo)
    result = simulate(spec, plan, plant=plant)
    found = tuple((v["mode"], float(v["entry_time"]), float(v["exit_time"]), float(v["V_entry"]),
                   float(v["V_exit"])) for v in result.branicky_violations())
    near = any(v[0] == counterexample.mode and abs(v[2] - counterexample.time) <= 1.0 for v in found)
    return Replay("real" if found else "spurious", found, near, plant)
