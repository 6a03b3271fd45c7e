"""Lints: findings about an automaton that loads but may not behave as meant.

* ``unknown-mode``: a transition (or the initial mode) names a mode that does
  not exist (automata built in code; the loader refuses these in files).
* ``unreachable``: no path of transitions leads from the initial mode to it.
* ``no-exit``: a mode without any transition out of it.
* ``never-enabled``: a guard (hysteresis applied) that cannot hold anywhere
  inside the variables' ranges: its transition never fires.
* ``overlap``: two transitions out of one mode with the same priority whose
  guards can hold together inside the variables' ranges (decided by z3; the
  witness is a valuation that satisfies both compiled guards). Two
  transitions labelled with different events never overlap.
* ``chattering``: a pair A -> B, B -> A without events whose guard closures
  touch (a valuation on the boundary of both), with no hysteresis on either
  guard and no ``min_dwell`` on either mode: the supervisor may switch back
  and forth every tick.
* ``undecided``: z3 gave up on one of the questions above, or a guard built
  in code carries no expression tree (``Guard.tree`` is None).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from automata.expressions import Truth, to_z3, z3_rational
from automata.model import HybridAutomaton, Spec, Transition, Variable

__all__ = ["Finding", "lint_spec", "lint_automaton", "Z3_TIMEOUT_MS"]

Z3_TIMEOUT_MS = 10_000
_MARGIN = 1e-6


@dataclass(frozen=True)
class Finding:
    """One lint finding.

    Parameters
    ----------
    code : str
        ``unknown-mode``, ``unreachable``, ``no-exit``, ``never-enabled``,
        ``overlap``, ``chattering`` or ``undecided``.
    where : str
        Location (``file:line: transitions[3]``).
    message : str
        What was found, one line.
    witness : mapping of str to float, optional
        For ``overlap`` and ``chattering``: a valuation showing the problem.
    """

    code: str
    where: str
    message: str
    witness: Mapping[str, float] | None = None

    def __str__(self) -> str:
        shown = ""
        if self.witness is not None:
            shown = " (witness: " + ", ".join(f"{k}={v:.6g}" for k, v in sorted(self.witness.items())) + ")"
        return f"{self.where}: [{self.code}] {self.message}{shown}"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"code": self.code, "where": self.where, "message": self.message,
                "witness": None if self.witness is None else dict(sorted(self.witness.items()))}


def lint_spec(spec: Spec) -> tuple[Finding, ...]:
    """Lint the supervisor and the planner of a spec."""
    found = lint_automaton(spec.automaton, spec.variables)
    if spec.planner is not None:
        found += lint_automaton(spec.planner, spec.variables)
    return found


def lint_automaton(automaton: HybridAutomaton, variables: Mapping[str, Variable]) -> tuple[Finding, ...]:
    """Run every lint on one automaton.

    Parameters
    ----------
    automaton : HybridAutomaton
    variables : mapping of str to Variable
        Their ranges bound the z3 searches.

    Returns
    -------
    tuple of Finding
        In a stable order: structure first, then per transition pair.
    """
    found = _structure(automaton)
    solver = _Solver(variables)
    by_source: dict[str, list[Transition]] = {}
    for t in automaton.transitions:
        by_source.setdefault(t.source, []).append(t)
    for t in automaton.transitions:
        found.extend(_never_enabled(solver, t))
    for outgoing in by_source.values():
        for i, first in enumerate(outgoing):
            for second in outgoing[i + 1:]:
                found.extend(_overlap(solver, first, second))
    for t in automaton.transitions:
        for back in automaton.transitions:
            if (t.source != t.target and back.source == t.target and back.target == t.source
                    and t.index < back.index):
                found.extend(_chattering(solver, automaton, t, back))
    return tuple(found)


def _structure(automaton: HybridAutomaton) -> list[Finding]:
    found = []
    modes = automaton.modes
    if automaton.initial not in modes:
        found.append(Finding("unknown-mode", automaton.name, f"initial mode {automaton.initial!r} is not a mode"))
    for t in automaton.transitions:
        for end in ("source", "target"):
            name = getattr(t, end)
            if name not in modes:
                found.append(Finding("unknown-mode", t.where, f"transition {t.index} has unknown {end} {name!r}"))
    reached, frontier = {automaton.initial}, [automaton.initial]
    while frontier:
        source = frontier.pop()
        for t in automaton.transitions:
            if t.source == source and t.target in modes and t.target not in reached:
                reached.add(t.target)
                frontier.append(t.target)
    for name, mode in modes.items():
        if name not in reached:
            found.append(Finding("unreachable", mode.where, f"mode {name!r} cannot be reached from "
                                                             f"the initial mode {automaton.initial!r}"))
        if not any(t.source == name for t in automaton.transitions):
            found.append(Finding("no-exit", mode.where, f"mode {name!r} has no transition out of it"))
    return found


class _Solver:
    """z3 queries over guard trees inside the variables' ranges."""

    def __init__(self, variables: Mapping[str, Variable]) -> None:
        self.variables = variables
        self.symbols: dict[str, Any] = {}

    def formula(self, t: Transition, *, closed: bool = False, margin: float = 0.0) -> Any:
        import z3

        if t.guard is None:
            return z3.BoolVal(True)
        for name in t.guard.variables:
            if name not in self.symbols:
                self.symbols[name] = z3.Real(name)
        return to_z3(t.guard.tree, self.symbols, closed=closed, margin=margin)

    def witness(self, pair: tuple[Transition, ...], *, closed: bool = False,
                margin: float = 0.0) -> tuple[str, dict[str, float] | None]:
        """Whether all guards of ``pair`` can hold together: ``("sat", valuation)``,
        ``("unsat", None)`` or ``("unknown", None)``."""
        import z3

        if any(t.guard is not None and t.guard.tree is None for t in pair):
            return "unknown", None  # a guard built in code without its expression tree
        solver = z3.Solver()
        solver.set("timeout", Z3_TIMEOUT_MS)
        solver.add(*(self.formula(t, closed=closed, margin=margin) for t in pair))
        names = sorted(set().union(*(t.guard.variables for t in pair if t.guard is not None)))
        for name in names:
            var, symbol = self.variables[name], self.symbols[name]
            solver.add(symbol >= z3_rational(var.low), symbol <= z3_rational(var.high))
        verdict = solver.check()
        if verdict != z3.sat:
            return ("unsat" if verdict == z3.unsat else "unknown"), None
        model = solver.model()
        values = {}
        for name in names:
            value = model.eval(self.symbols[name], model_completion=True)
            if z3.is_rational_value(value):
                values[name] = float(Fraction(value.numerator_as_long(), value.denominator_as_long()))
            else:
                values[name] = float(value.approx(20).as_fraction())
        return "sat", values

    def search(self, pair: tuple[Transition, Transition]) -> tuple[str, dict[str, float] | None]:
        """Look for a robust witness first (inside by a margin), then any."""
        verdict, values = self.witness(pair, margin=_MARGIN)
        if verdict == "sat":
            return verdict, values
        return self.witness(pair)


def _decide(verdict: str, where: str, question: str, found: Finding, *, on: str = "sat") -> list[Finding]:
    """The finding of one z3 query: ``undecided`` on ``unknown``, ``found`` on the verdict ``on``."""
    if verdict == "unknown":
        return [Finding("undecided", where, f"z3 could not decide whether {question}")]
    return [found] if verdict == on else []


def _never_enabled(solver: _Solver, t: Transition) -> list[Finding]:
    if t.guard is None:
        return []
    verdict, _ = solver.witness((t,))
    edge = f"transition {t.index} ({t.source} -> {t.target})"
    return _decide(verdict, t.where, f"the guard of {edge} can hold",
                   Finding("never-enabled", t.where, f"the guard of {edge} cannot hold inside the variables' "
                                                     "ranges; the transition never fires"), on="unsat")


def _overlap(solver: _Solver, first: Transition, second: Transition) -> list[Finding]:
    if first.priority != second.priority:
        return []
    if first.event is not None and second.event is not None and first.event != second.event:
        return []
    if any(t.guard is not None and t.guard.tree == Truth(False) for t in (first, second)):
        return []
    verdict, witness = solver.search((first, second))
    pair = f"transitions {first.index} ({first.source} -> {first.target}) and {second.index} " \
           f"({second.source} -> {second.target})"
    return _decide(verdict, second.where, f"{pair} overlap",
                   Finding("overlap", second.where, f"{pair} have priority {first.priority} and their guards "
                                                    "can hold together; the declaration order decides", witness))


def _chattering(solver: _Solver, automaton: HybridAutomaton, there: Transition,
                back: Transition) -> list[Finding]:
    if there.event is not None or back.event is not None:
        return []
    if any(t.guard is not None and _has_hysteresis(t.guard.hysteresis) for t in (there, back)):
        return []
    modes = automaton.modes
    if any(name in modes and modes[name].min_dwell > 0.0 for name in (there.source, back.source)):
        return []
    verdict, witness = solver.witness((there, back), closed=True)
    pair = f"{there.source} -> {there.target} (transition {there.index}) and back (transition {back.index})"
    return _decide(verdict, back.where, f"{pair} touch",
                   Finding("chattering", back.where, f"{pair}: the guard boundaries touch and neither has "
                                                     "hysteresis nor its mode a min_dwell", witness))


def _has_hysteresis(hysteresis: float | Mapping[str, float]) -> bool:
    if isinstance(hysteresis, Mapping):
        return any(v > 0.0 for v in hysteresis.values())
    return hysteresis > 0.0
