"""automata: a small hybrid-automaton language declared in YAML.

It knows nothing of robots: modes, guards, transitions, parameters, linear
designs, the planner automaton, compositions and graph views.

Only the error classes are imported eagerly; the model (which needs numpy)
and the loader load on first use, so that ``hybridctl --help`` starts fast.
"""

from automata.errors import GuardError, HybridctlError, SpecError

__all__ = [
    "Design", "Guard", "GuardError", "HybridAutomaton", "HybridctlError", "Mode",
    "Parameter", "Spec", "SpecError", "Transition", "Variable", "load_spec",
]

_LAZY = {"Design": "automata.linear", "load_spec": "automata.loader",
         **{name: "automata.model" for name in
            ("Guard", "HybridAutomaton", "Mode", "Parameter", "Spec", "Transition", "Variable")}}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'automata' has no attribute {name!r}")
