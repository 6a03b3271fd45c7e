"""The human report of a :class:`verify.result.VerificationResult`."""

from __future__ import annotations

from verify.result import UNKNOWN, VerificationResult

__all__ = ["format_report"]


def _modes(result: VerificationResult) -> list[str]:
    lines = [f"{'mode':<5} {'P eigenvalues':>21}  {'residual':>9}  {'rate r':>7}  {'modal mu':>8}  "
             f"{'tick rho':>8}  {'mu_hold':>8}  {'dV':>9}  {'alpha0':>9}  {'dwell':>7}  {'T_stable':>9}"]
    for m in result.modes:
        modal = f"{m.modal_rate:8.3f}" if m.modal_rate is not None else "       -"
        lines.append(f"{m.mode:<5} [{m.p_min:8.4f}, {m.p_max:8.4f}]  {m.residual:9.1e}  {m.rate:7.4f}  "
                     f"{modal}  {m.tick_factor:8.5f}  {m.intersample:8.5f}  {m.penalty:9.4g}  {m.alpha0:9.4g}  "
                     f"{m.dwell:6.3f}s  {m.t_stable:9.4g}")
    return lines


def _penalties(result: VerificationResult) -> list[str]:
    lines = []
    for p in result.penalties:
        event = f" [{p.event}]" if p.event else ""
        lines.append(f"  {p.source} -> {p.target}{event}: c = {p.gain:.4g}, worst dV here {p.worst:.4g}"
                     f" -- {p.reason}")
    return lines


def format_report(result: VerificationResult, *, explain: bool = False) -> str:
    """Plain text: modes, penalties, verdict, counterexample or fix; with ``explain`` the trace.

    Parameters
    ----------
    result : VerificationResult
    explain : bool
        Also print the timed trace of switches with the bound after each, and notes.
    """
    lines = [f"spec: {result.spec}", f"trajectory: {result.trajectory}",
             f"check: {result.method}; settled level L = {result.level:.4g} "
             "(V_j <= L keeps the error inside the settled box)", "", "modes:"]
    lines += _modes(result)
    lines += ["", "penalties (c: gain of V across the switch on shared coordinates):"]
    lines += _penalties(result)
    lines += ["", f"verdict: {result.verdict}"]
    if result.verdict == UNKNOWN and not explain:
        lines += [f"  why: {n}" for n in result.notes]
    cex = result.counterexample
    if cex is not None:
        lines.append(f"counterexample: {cex.describe()}")
        for extra in result.violations[1:]:
            lines.append(f"  also: {extra.describe()}")
    if result.fix is not None:
        fix = result.fix
        lines.append("synthesized fix: " + ", ".join(f"{k} = {v:.3f}" for k, v in fix.durations))
        parts = []
        if fix.minimum_rest > 0.0:
            parts.append(f"minimum rest {fix.minimum_rest:.3f} s")
        if fix.minimum_drive > 0.0:
            parts.append(f"minimum constant-speed phase {fix.minimum_drive:.3f} s")
        lines.append(f"  {', '.join(parts)} ({fix.note})")
        lines.append("  minimum dwell per mode before a reference change: "
                     + ", ".join(f"{m} {d:.3f} s" for m, d in fix.dwells))
    if result.invariant is not None:
        inv = result.invariant
        lines.append(f"inductive invariant (re-checked: initiation {inv.initiation}, consecution "
                     f"{inv.consecution}, safety {inv.safety}):")
        text = inv.formula if explain or len(inv.formula) <= 400 else \
            f"{inv.formula[:400]} ... ({len(inv.formula)} characters; --explain or --json for all)"
        lines.append(f"  {text}")
    if result.replay is not None:
        lines.append(f"replay: {result.replay}")
    if explain:
        lines += ["", "timed trace (bound = V after the switch; state = abstraction state entered):"]
        for s in result.trace:
            event = s.event or "-"
            lines.append(f"  t = {s.time:8.3f}  {s.source:>3} -> {s.target:<3} {event:<6} "
                         f"bound {s.bound:10.4g}  {s.state}")
        lines += [f"note: {n}" for n in result.notes]
        lines.append("timings: " + ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in result.timings))
    return "\n".join(lines)
