"""Typed, frozen results of the verifier: the verified run's schedule, and the JSON-serializable verdict."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field

__all__ = ["Switch", "Schedule", "TraceStep", "Counterexample", "Invariant", "ModeSummary", "PenaltySummary", "Fix",
           "VerificationResult", "SAFE", "UNSAFE", "UNKNOWN", "EXIT_CODES"]

SAFE, UNSAFE, UNKNOWN = "SAFE", "UNSAFE", "UNKNOWN"
EXIT_CODES = {SAFE: 0, UNSAFE: 1, UNKNOWN: 3}


@dataclass(frozen=True)
class Switch:
    """One switch of the verified run (the runtime's own).

    Parameters
    ----------
    time : float
        Tick of the switch (s).
    source, target : str
        Modes.
    transition : int
        Index of the spec transition taken.
    event : str or None
        The planner event it consumed.
    lyapunov_before, lyapunov_after : float
        ``V_source`` and ``V_target`` at the switch tick.
    """

    time: float
    source: str
    target: str
    transition: int
    event: str | None
    lyapunov_before: float
    lyapunov_after: float


@dataclass(frozen=True)
class Schedule:
    """The mode sequence of the verified run of a timed trajectory.

    Parameters
    ----------
    initial : str
        The initial mode.
    switches : tuple of Switch
        In time order.
    events : tuple of (float, str)
        The plan's planner events.
    duration : float
        Time covered by the run (s).
    dt : float
        The control period used.
    """

    initial: str
    switches: tuple[Switch, ...]
    events: tuple[tuple[float, str], ...]
    duration: float
    dt: float

    def sequence(self) -> tuple[str, ...]:
        """The modes visited, in order."""
        return (self.initial,) + tuple(s.target for s in self.switches)


@dataclass(frozen=True)
class TraceStep:
    """One switch of a timed trace: time, modes, planner event, bound after the switch."""

    time: float
    source: str
    target: str
    event: str | None
    bound: float
    state: str


@dataclass(frozen=True)
class Counterexample:
    """Why a trajectory is not SAFE: one violation found on the verified run.

    ``kind`` says which:

    * ``dwell`` -- a reference change (``start``, ``stop``) taken before the active
      mode's Lyapunov bound settled;
    * ``actuator`` -- an actuator limit the supervisor applied, after which the loop
      left its certificate (``actuator``, ``wheel``, ``demanded``, ``allowed``);
    * ``untaken`` -- a planner event the supervisor never took;
    * ``goal`` -- the run did not come to rest on the goal;
    * ``branicky`` -- a visit left its mode with ``V_j`` above its entry value by more than its
      certified floor allows (or with a floor outside the settled set).

    Parameters
    ----------
    event : str
        The planner event that changed the reference too early (``start``), or the kind's
        subject (``saturation``, ``goal``, ...).
    time : float
        When it happened (s).
    mode : str
        The active mode.
    state : str
        Its abstraction state (``entry`` or ``active``) for a ``dwell`` violation.
    needed : float
        How much more dwell the mode needed before the event (s).
    cause_event : str or None
        The event (or ``None`` for a guard switch) whose penalty started the activation.
    cause_time : float
        When that activation began.
    transition : int
        Index of the spec transition taken by ``event`` (-1: none).
    trace : tuple of TraceStep
        The timed trace up to and including the violation.
    durations : tuple of (str, float)
        The plan's durations of this run, when solved by the symbolic check.
    kind : str
        See above.
    actuator : str or None
        ``wheel_speed``, ``steering_rate``, ``wheel_angle_step`` or ``drive_torque``.
    wheel : int or None
        The wheel (0-based) of an actuator violation, if one.
    demanded, allowed : float or None
        What the controller asked for and the limit.
    detail : str
        One sentence on the violation.
    """

    event: str
    time: float
    mode: str
    state: str
    needed: float
    cause_event: str | None
    cause_time: float
    transition: int
    trace: tuple[TraceStep, ...] = ()
    durations: tuple[tuple[str, float], ...] = ()
    kind: str = "dwell"
    actuator: str | None = None
    wheel: int | None = None
    demanded: float | None = None
    allowed: float | None = None
    detail: str = ""

    def describe(self) -> str:
        """One line for humans."""
        if self.kind != "dwell":
            return self.detail
        cause = f"the {self.cause_event} at t = {self.cause_time:.3f} s" if self.cause_event else \
            f"the switch into {self.mode} at t = {self.cause_time:.3f} s"
        return (f"{self.event} at t = {self.time:.3f} s left {self.mode} in its {self.state} state "
                f"({cause} raised V_{self.mode}); it needed {self.needed:.3f} s more dwell")


@dataclass(frozen=True)
class Invariant:
    """An inductive invariant of the symbolic model, and its independent re-check."""

    formula: str
    variables: tuple[str, ...]
    initiation: bool
    consecution: bool
    safety: bool

    @property
    def checked(self) -> bool:
        """Initiation, consecution and safety all re-checked."""
        return self.initiation and self.consecution and self.safety


@dataclass(frozen=True)
class ModeSummary:
    """Certificate and abstraction constants of one mode.

    ``rate``, ``modal_rate``: the continuous-time certificate's decay rates (a comparison);
    ``tick_factor``, ``intersample``: the held loop's ``rho_p`` and ``mu`` (:mod:`verify.sampled`),
    the ones the check uses.
    """

    mode: str
    p_min: float
    p_max: float
    residual: float
    rate: float
    modal_rate: float | None
    penalty: float
    t_penalty: float
    alpha0: float
    dwell: float
    t_stable: float
    tick_factor: float = 0.0
    intersample: float = 0.0


@dataclass(frozen=True)
class PenaltySummary:
    """Static penalty data of one spec transition."""

    transition: int
    source: str
    target: str
    event: str | None
    gain: float
    common_p: bool
    reason: str
    worst: float


@dataclass(frozen=True)
class Fix:
    """Synthesized durations that make the trajectory safe.

    Parameters
    ----------
    durations : tuple of (str, float)
        The raised durations by key (``waypoints[1].stop``; a leg's ``time`` or ``speed``).
    minimum_rest, minimum_drive : float
        The largest synthesized rest and constant-speed phase among them (s; 0: none raised).
    dwells : tuple of (str, float)
        Per mode, the real-time dwell its activations need before a reference change
        (the abstraction's ``T_stable - T_penalty``) in the fixed plan.
    note : str
        What the threshold scan found (or why no duration fixes the violation), and how
        much of the synthesis budget the search used.
    runs, ticks : int
        Trial runs of the loop the search made, and the control ticks they executed
        (counted against the synthesis budget).
    """

    durations: tuple[tuple[str, float], ...]
    minimum_rest: float
    minimum_drive: float
    dwells: tuple[tuple[str, float], ...] = ()
    note: str = ""
    runs: int = 0
    ticks: int = 0


@dataclass(frozen=True)
class VerificationResult:
    """The verdict and everything that supports it.

    Parameters
    ----------
    verdict : str
        ``SAFE``, ``UNSAFE`` or ``UNKNOWN``.
    method : str
        ``"concrete"`` or ``"symbolic"``.
    spec, trajectory : str
        Sources of the inputs.
    level : float
        The settled level ``L``.
    modes, penalties : tuple
        Per mode and per transition the constants of the report.
    trace : tuple of TraceStep
        The timed trace of the walk.
    counterexample : Counterexample or None
        The first violation (UNSAFE).
    violations : tuple of Counterexample
        All violations of the walk.
    invariant : Invariant or None
        The symbolic check's re-checked inductive invariant.
    fix : Fix or None
        Synthesized durations (UNSAFE, when asked).
    replay : str or None
        The replay label's description (set by the CLI's ``--replay``).
    timings, versions : tuple of (str, ...)
        Seconds per stage; solver and library versions.
    notes : tuple of str
        Assumptions of a SAFE verdict, reasons of an UNKNOWN one, untaken events.
    """

    verdict: str
    method: str
    spec: str
    trajectory: str
    level: float
    modes: tuple[ModeSummary, ...] = ()
    penalties: tuple[PenaltySummary, ...] = ()
    trace: tuple[TraceStep, ...] = ()
    counterexample: Counterexample | None = None
    violations: tuple[Counterexample, ...] = ()
    invariant: Invariant | None = None
    fix: Fix | None = None
    replay: str | None = None
    timings: tuple[tuple[str, float], ...] = ()
    versions: tuple[tuple[str, str], ...] = ()
    notes: tuple[str, ...] = field(default=())

    @property
    def safe(self) -> bool:
        """The verdict is SAFE."""
        return self.verdict == SAFE

    @property
    def exit_code(self) -> int:
        """0 SAFE, 1 UNSAFE, 3 UNKNOWN."""
        return EXIT_CODES[self.verdict]

    def to_dict(self) -> dict:
        """Plain data (lists, dicts, numbers, strings)."""
        out = asdict(self)
        out["timings"] = dict(self.timings)
        out["versions"] = dict(self.versions)
        return out

    def to_json(self, **kwargs) -> str:
        """JSON text of :meth:`to_dict`."""
        return json.dumps(self.to_dict(), **kwargs)
