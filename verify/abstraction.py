"""The three-state constant-rate abstraction of a mode (seed 002, Sec. 4), made precise.

Mode ``j`` is replaced by three states over a variable ``Lambda`` that dominates
``V_j`` and an abstract clock ``T`` (reset on entry):

* **entry** ``q'_{j,0}``: ``Lambda`` rises at rate 1 in abstract time from the entry
  value ``L`` to ``L + dV``; ``T_penalty = dV``. The jump of ``V_j`` at the switch is
  instantaneous: no real time passes in this state.
* **active** ``q'_{j,1}``: ``Lambda`` falls at the constant rate ``alpha0`` per second of
  real time; ``T`` runs with real time.
* **stabilized** ``q'_{j,2}``: entered at ``T = T_stable = T_penalty + tau``, when
  ``Lambda`` is back at ``L``.

``tau`` and ``alpha0``: after entry ``V_j(t_in + s) <= (L + dV) g_j(s)`` with ``g_j`` the
certificate's envelope (:meth:`Certificate.envelope`). ``tau`` is the smallest time
for which the chord from ``(0, L + dV)`` to ``(tau, L)`` lies above ``(L + dV) g_j`` on
``[0, tau]`` (:meth:`Certificate.chord_time`); ``alpha0 = dV / tau``. So ``Lambda``
dominates ``V_j`` throughout the active state, and ``V_j <= L`` from ``T_stable`` on.
The real-time dwell the abstraction demands before the next reference change
is ``tau = T_stable - T_penalty``.

The entry value ``L`` is the common settled level of :func:`verify.penalties.settled_level`.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

from automata.model import Guard, HybridAutomaton, Mode, Transition
from verify.certificates import Certificate

__all__ = ["ModeAbstraction", "abstract_mode", "abstraction_automaton", "ERROR", "state_name"]

ERROR = "error"
STATES = ("entry", "active", "stabilized")


def state_name(mode: str, state: str) -> str:
    """``"q1.active"``."""
    return f"{mode}.{state}"


@dataclass(frozen=True)
class ModeAbstraction:
    """The constants of one mode's three-state abstraction.

    Parameters
    ----------
    mode : str
    level : float
        ``L``: the entry value the stabilized state returns to.
    penalty : float
        ``dV``: the largest rise of the bound on entry (0: entered stabilized).
    dwell : float
        ``tau``: real seconds in the active state until stabilized.
    """

    mode: str
    level: float
    penalty: float
    dwell: float

    @property
    def t_penalty(self) -> float:
        """Abstract duration of the entry state (``= dV``)."""
        return self.penalty

    @property
    def alpha0(self) -> float:
        """Constant fall rate of ``Lambda`` in the active state (per second)."""
        return self.penalty / self.dwell if self.dwell > 0.0 else 0.0

    @property
    def t_stable(self) -> float:
        """Abstract clock value at which the stabilized state is entered."""
        return self.t_penalty + self.dwell

    def bound(self, s: float) -> float:
        """``Lambda`` at ``s`` real seconds after entry."""
        if s >= self.dwell:
            return self.level
        return self.level + self.penalty - self.alpha0 * s


def abstract_mode(cert: Certificate, level: float, entry: float) -> ModeAbstraction:
    """The abstraction of ``cert``'s mode entered with ``V <= entry`` and settled at ``level``."""
    if entry <= level:
        return ModeAbstraction(cert.mode, level, 0.0, 0.0)
    return ModeAbstraction(cert.mode, level, entry - level, cert.chord_time(level / entry))


def _guard(text: str, where: str, variables: set[str], test) -> Guard:
    return Guard(text=text, where=where, variables=frozenset(variables), evaluate=test)


def abstraction_automaton(spec, abstractions: dict[str, ModeAbstraction]) -> HybridAutomaton:
    """The abstraction of ``spec.automaton`` as an automaton of the spec language.

    Each mode becomes ``<mode>.entry``, ``<mode>.active``, ``<mode>.stabilized``; the
    internal edges are guarded by the abstract clock ``T``. A spec transition with a
    planner event (a reference change) goes from ``stabilized`` to the target's entry
    and from ``entry`` and ``active`` to ``error``; a transition without event (the
    supervisor's own guard) goes to the target's entry from all three states, carrying
    ``Lambda`` (the penalty is added to the running bound).
    """
    auto = spec.automaton
    modes: dict[str, Mode] = {}
    transitions: list[Transition] = []

    def add(source, target, guard=None, event=None, where=""):
        transitions.append(Transition(len(transitions), source, target, guard, 1, event, where))

    for name, ab in abstractions.items():
        flows = {"entry": "dLambda/dT = 1 (abstract time)",
                 "active": f"dLambda/dt = -{ab.alpha0:.6g}", "stabilized": "Lambda <= L"}
        for st in STATES:
            modes[state_name(name, st)] = Mode(state_name(name, st), description=flows[st],
                                               supermode=name, where=f"modes.{name}")
        tp, ts = ab.t_penalty, ab.t_stable
        add(state_name(name, "entry"), state_name(name, "active"),
            _guard(f"T >= {tp:.6g}", f"modes.{name}", {"T"}, lambda v, tp=tp: v["T"] >= tp))
        add(state_name(name, "active"), state_name(name, "stabilized"),
            _guard(f"T >= {ts:.6g}", f"modes.{name}", {"T"}, lambda v, ts=ts: v["T"] >= ts))
    modes[ERROR] = Mode(ERROR, description="a reference change before the Lyapunov bound settled")
    for tr in auto.transitions:
        label = tr.event if tr.event is not None else f"switch{tr.index}"
        target = state_name(tr.target, "entry")
        add(state_name(tr.source, "stabilized"), target, tr.guard, label, tr.where)
        for st in ("entry", "active"):
            add(state_name(tr.source, st), ERROR if tr.event is not None else target,
                tr.guard, label, tr.where)
    supermodes = {name: tuple(state_name(name, st) for st in STATES) for name in abstractions}
    return HybridAutomaton(name=f"{auto.name}-abstraction", modes=MappingProxyType(modes),
                           transitions=tuple(transitions),
                           initial=state_name(auto.initial, "stabilized"),
                           supermodes=MappingProxyType(supermodes),
                           description="three-state constant-rate abstraction of every mode")
