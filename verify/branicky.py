"""Branicky's condition on an executed run, up to each visit's certified floor.

A visit of mode ``j`` may end with ``V_j`` above its value at entry by what the disturbance the held
loop met can explain: the visit's *floor* ``delta_j``
(:meth:`~verify.sampled.SampledCertificate.disturbance_floor` of its errors) bounds the ``V`` of the
part ``z_n`` of the exit error that the disturbance measured on the run (``d_k = x_{k+1} - Phi x_k``)
made; with ``x_n = Phi^n x_0 + z_n``, ``V_exit^(1/2) <= V_entry^(1/2) + delta_j^(1/2)``
(:func:`allowed_rise`; ``|Phi^n x_0|_P <= |x_0|_P`` where ``rho_p <= 1``), and the floor must itself lie
in the settled set (``delta_j <= L``; a larger floor excuses nothing). The spec's constant
``simulation.branicky_tolerance`` is the simulator's diagnostic, only reported beside it. The check of
a run (:func:`verify.concrete.check_run`) and the replay of a counterexample (:mod:`verify.replay`) both
judge by :func:`branicky_breaks`.
"""

from __future__ import annotations

import math

import numpy as np

from hybrid.settings import settings_of
from verify.result import Counterexample

__all__ = ["allowed_rise", "branicky_breaks", "branicky_findings", "visit_floors", "visit_rows", "run_rows"]


def visit_rows(errors: tuple, a: int, end: int) -> np.ndarray:
    """The errors ``x_a, ..., x_{end-1}`` of a run as one array, shape ``(end - a, dim)``.

    :func:`verify.run.nominal_run` keeps consecutive rows of one length as views of one 2-D block: when
    the first and the last of these rows lie in one block ``end - a - 1`` rows apart, the block's rows
    between them (a view, no copy); else the rows stacked.
    """
    if end <= a:
        return np.empty((0, 0))
    first, last = errors[a], errors[end - 1]
    block = first.base
    if (isinstance(block, np.ndarray) and last.base is block and block.ndim == 2 and block.flags.c_contiguous
            and block.dtype == np.float64 and first.shape == last.shape == block.shape[1:]):
        origin, step = block.__array_interface__["data"][0], block.strides[0]
        start, skew = divmod(first.__array_interface__["data"][0] - origin, step)
        stop, skew_last = divmod(last.__array_interface__["data"][0] - origin, step)
        if skew == skew_last == 0 and stop - start == end - 1 - a:
            return block[start:stop + 1]
    return np.array(errors[a:end], dtype=float)


def run_rows(run, runs: list[dict]) -> list[np.ndarray]:
    """:func:`visit_rows` of every visit ``runs`` of ``run`` (the open last visit up to the run's end)."""
    n = len(run.times)
    return [visit_rows(run.errors, v["entry"], n if v["exit"] is None else v["exit"]) for v in runs]


def visit_floors(analysis, runs: list[dict], rows: list[np.ndarray]) -> list[float]:
    """Each visit's certified floor: :meth:`~verify.sampled.SampledCertificate.disturbance_floor` of its
    errors ``rows`` (0 for the open last visit and for visits of fewer than two ticks), all visits of a
    mode at once (:meth:`~verify.sampled.SampledCertificate.disturbance_floors`)."""
    out = [0.0] * len(runs)
    by_mode: dict[str, list[int]] = {}
    for i, visit in enumerate(runs):
        if visit["exit"] is not None and visit["exit"] - visit["entry"] >= 2:
            by_mode.setdefault(visit["mode"], []).append(i)
    for mode, indices in by_mode.items():
        floors = analysis.sampled[mode].disturbance_floors([rows[i] for i in indices])
        for i, floor in zip(indices, floors.tolist(), strict=True):
            out[i] = floor
    return out


def allowed_rise(entry: float, floor: float) -> float:
    """``(sqrt(V_entry) + sqrt(delta))^2 - V_entry``: how far the disturbance with certified floor ``delta``
    may raise ``V`` over a visit entered at ``V_entry`` (``|x_n|_P <= |Phi^n x_0|_P + |z_n|_P``)."""
    from hybrid.outcome import BRANICKY_RTOL

    return floor + 2.0 * math.sqrt(entry * (1.0 + BRANICKY_RTOL) * floor)


def branicky_breaks(analysis, run, floors: list[float] | None = None,
                    runs: list[dict] | None = None) -> tuple[list[dict], list[dict]]:
    """Branicky's condition on every visit of ``run``, up to each visit's certified floor where that floor is
    at most ``L`` (:func:`allowed_rise`; a larger floor excuses no rise).

    Parameters
    ----------
    analysis : verify.concrete.Analysis
    run : verify.run.NominalRun
    floors : list of float, optional
        Each visit's floor, when already known; else computed.
    runs : list of dict, optional
        The visits of ``run`` (:func:`hybrid.outcome.visits`), when already known.

    Returns
    -------
    broken, excused : list of dict
        The visits that break the condition, and those whose rise the floor covers but the simulator's
        diagnostic (``simulation.branicky_tolerance``) reports: the dicts of
        :func:`hybrid.outcome.branicky_violations`, each with its ``floor``.
    """
    from hybrid.outcome import branicky_violations, visits

    level = analysis.level
    if runs is None:
        runs = visits(run.times, run.initial, run.switches)
    if floors is None:
        floors = visit_floors(analysis, runs, run_rows(run, runs))
    # judged visits have distinct entry times (an empty visit shares its tick with the next one, which wins)
    floor_at = {float(run.times[v["entry"]]): floor for v, floor in zip(runs, floors, strict=True)}
    diagnostic = settings_of(analysis.spec).simulation.branicky_tolerance
    strict = branicky_violations(run.times, run.lyapunov, runs, diagnostic)
    broken = branicky_violations(run.times, run.lyapunov, runs,
                                 [allowed_rise(float(run.lyapunov[v["entry"]]), floor) if floor <= level else 0.0
                                  for v, floor in zip(runs, floors, strict=True)])
    for bad in strict + broken:
        bad["floor"] = floor_at[bad["entry_time"]]
    unexcused = {bad["entry_time"] for bad in broken}
    return broken, [bad for bad in strict if bad["entry_time"] not in unexcused]


def branicky_findings(analysis, run, runs: list[dict],
                      floors: list[float]) -> tuple[list[Counterexample], tuple[str, ...]]:
    """:func:`branicky_breaks` as counterexamples, and notes on the visits the floor excuses."""
    level = analysis.level
    diagnostic = settings_of(analysis.spec).simulation.branicky_tolerance
    broken, excused = branicky_breaks(analysis, run, floors, runs)
    out = []
    for bad in broken:
        floor = bad["floor"]
        why = (f"more than its certified floor delta = {floor:.4g} allows" if floor <= level else
               f"and its certified floor delta = {floor:.4g} = {floor / level:.3g} L lies outside the settled "
               f"set (L = {level:.4g}), so it excuses nothing")
        out.append(Counterexample("branicky", bad["exit_time"], bad["mode"], "", 0.0, None, bad["entry_time"],
                                  -1, kind="branicky",
                                  detail=f"V_{bad['mode']} rose from {bad['V_entry']:.4g} at entry "
                                  f"(t = {bad['entry_time']:.3f} s) to {bad['V_exit']:.4g} at exit, {why}"))
    notes = tuple(f"Branicky: V_{bad['mode']} rose from {bad['V_entry']:.4g} (t = {bad['entry_time']:.3f} s)"
                  f" to {bad['V_exit']:.4g} (t = {bad['exit_time']:.3f} s), within the visit's certified "
                  f"floor delta = {bad['floor']:.4g} = {bad['floor'] / level:.3g} L (the disturbance the held loop "
                  f"met; the simulator's diagnostic, tolerance {diagnostic:g}, reports it)" for bad in excused)
    return out, notes
