"""automata: a small hybrid-automaton language declared in YAML.

It knows nothing of robots: modes, guards, transitions, parameters, linear
designs, the planner automaton, compositions and graph views.
"""

from automata.errors import GuardError, HybridctlError, SpecError
from automata.linear import Design
from automata.model import Guard, HybridAutomaton, Mode, Parameter, Spec, Transition, Variable

__all__ = [
    "Design", "Guard", "GuardError", "HybridAutomaton", "HybridctlError", "Mode",
    "Parameter", "Spec", "SpecError", "Transition", "Variable", "load_spec",
]


def __getattr__(name: str):
    if name == "load_spec":
        from automata.loader import load_spec

        return load_spec
    raise AttributeError(f"module 'automata' has no attribute {name!r}")
