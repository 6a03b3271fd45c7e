"""What a campaign's rows say: success rate with its exact interval, error percentiles, margins, worst runs.

* The success rate ``k / n`` (``completed`` runs) with the Clopper–Pearson
  interval at the campaign's ``confidence``: ``[B(α/2; k, n−k+1),
  B(1−α/2; k+1, n−k)]`` with ``B`` the beta quantile (``scipy.stats.beta``),
  the bound 0 for ``k = 0`` and 1 for ``k = n``. Exact: its coverage is at
  least the confidence for every true rate.
* Percentiles p50, p95, p99 (numpy's linear interpolation) of the error
  metrics :data:`ERROR_METRICS`, over the runs that produced them, per level
  and per value of each swept option (a grid's values; a sampled option's
  range cut into :data:`BINS` equal bins).
* Margins of each grid option, per trajectory and over all: the grid is
  listed mildest first, and ``goal_up_to`` is the last value before the
  first one at which some run failed to reach the goal (None: already the
  first failed), ``branicky_breaks_at`` the first value at which some run
  broke Branicky's condition.
* The worst runs: those that failed first, then by final position error, then
  by largest tracking error.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = ["clopper_pearson", "percentiles", "summarize", "format_summary", "ERROR_METRICS", "BINS"]

ERROR_METRICS = ("final_position_error_m", "max_tracking_error_m", "tracking_error_bound_m", "max_v_over_l")
QUANTILES = (50, 95, 99)
BINS = 8


def clopper_pearson(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """The exact (Clopper–Pearson) confidence interval of a binomial rate.

    Parameters
    ----------
    successes, trials : int
        ``0 <= successes <= trials``; with no trials the interval is ``(0, 1)``.
    confidence : float
        Two-sided level, in (0, 1).

    Examples
    --------
    >>> lo, hi = clopper_pearson(0, 10)
    >>> lo, round(hi, 4)          # 1 - 0.025 ** (1 / 10)
    (0.0, 0.3085)
    """
    if trials == 0:
        return 0.0, 1.0
    from scipy.stats import beta

    alpha = 1.0 - confidence
    lo = 0.0 if successes == 0 else float(beta.ppf(alpha / 2, successes, trials - successes + 1))
    hi = 1.0 if successes == trials else float(beta.ppf(1 - alpha / 2, successes + 1, trials - successes))
    return lo, hi


def percentiles(values) -> dict[str, float | None]:
    """``{"p50": ..., "p95": ..., "p99": ...}`` of the numbers among ``values`` (None: none)."""
    numbers = np.array([v for v in values if v is not None], dtype=float)
    if numbers.size == 0:
        return {f"p{q}": None for q in QUANTILES}
    return {f"p{q}": float(np.percentile(numbers, q)) for q in QUANTILES}


def _group(rows: list[dict], confidence: float) -> dict:
    n = len(rows)
    k = sum(1 for r in rows if r.get("completed"))
    lo, hi = clopper_pearson(k, n, confidence)
    return {"runs": n, "completed": k, "success_rate": k / n if n else None, "interval": [lo, hi],
            "branicky_broken": sum(1 for r in rows if r.get("branicky_ok") is False),
            "failed": sum(1 for r in rows if r.get("error")),
            "metrics": {m: percentiles(r.get(m) for r in rows) for m in ERROR_METRICS}}


def _sweeps(campaign, rows: list[dict]) -> dict[str, list[dict]]:
    """Per swept option: one group per grid value or per bin of a sampled option's range."""
    out = {}
    for dist in campaign.perturbations:
        key = f"p.{dist.name}"
        groups = []
        if dist.kind == "grid":
            for value in dist.values:
                members = [r for r in rows if r.get(key) == value]
                groups.append({"value": value, **_group(members, campaign.confidence)})
        else:
            values = [r[key] for r in rows if r.get(key) is not None]
            if not values:
                continue
            low, high = min(values), max(values)
            edges = np.linspace(low, high, BINS + 1) if high > low else np.array([low, high])
            for b in range(len(edges) - 1):
                last = b == len(edges) - 2
                members = [r for r in rows if r.get(key) is not None
                           and edges[b] <= r[key] and (r[key] <= edges[b + 1] if last else r[key] < edges[b + 1])]
                groups.append({"value": float(0.5 * (edges[b] + edges[b + 1])),
                               "bin": [float(edges[b]), float(edges[b + 1])], **_group(members, campaign.confidence)})
        out[dist.name] = groups
    return out


def _margin(dist, rows: list[dict]) -> dict:
    key = f"p.{dist.name}"
    goal, breaks, failed_at = None, None, None
    for value in dist.values:
        members = [r for r in rows if r.get(key) == value]
        if not members:
            continue
        if breaks is None and any(r.get("branicky_ok") is False for r in members):
            breaks = value
        if failed_at is None:
            if all(r.get("completed") for r in members):
                goal = value
            else:
                failed_at = value
    return {"goal_up_to": goal, "first_failure": failed_at, "branicky_breaks_at": breaks}


def summarize(campaign, rows: list[dict], *, replay: Callable[[int], str] | None = None,
              interrupted: bool = False) -> dict:
    """The JSON-ready summary of ``rows`` (any order) of ``campaign``.

    Parameters
    ----------
    campaign : hybrid.campaign.schema.Campaign
    rows : list of dict
        Finished rows (:mod:`hybrid.campaign.runner`).
    replay : callable, optional
        ``replay(run) -> str``: the command that replays a run, listed with the worst.
    interrupted : bool
        The rows are not all of the campaign's runs.
    """
    rows = sorted(rows, key=lambda r: r["run"])
    levels = campaign.levels
    out = {"campaign": campaign.name, "source": campaign.source, "seed": campaign.seed, "planned": campaign.total,
           "interrupted": interrupted, "confidence": campaign.confidence, **_group(rows, campaign.confidence),
           "wall_s": float(sum(r.get("wall_s") or 0.0 for r in rows))}
    out["levels"] = [{"level": k, "values": dict(level),
                      **_group([r for r in rows if r["level"] == k], campaign.confidence)}
                     for k, level in enumerate(levels)]
    out["trajectories"] = {label: _group([r for r in rows if r["trajectory"] == label], campaign.confidence)
                           for label in campaign.labels}
    out["sweeps"] = _sweeps(campaign, rows)
    out["margins"] = {d.name: {"all": _margin(d, rows),
                               **{label: _margin(d, [r for r in rows if r["trajectory"] == label])
                                  for label in campaign.labels}} for d in campaign.grids}

    def badness(r):
        final = r.get("final_position_error_m")
        peak = r.get("max_tracking_error_m")
        return (bool(r.get("completed")), -(math.inf if final is None else final),
                -(math.inf if peak is None else peak), r["run"])

    worst = sorted(rows, key=badness)[:campaign.worst]
    out["worst"] = [{"run": r["run"], "trajectory": r["trajectory"], "completed": r.get("completed"),
                     "final_position_error_m": r.get("final_position_error_m"),
                     "max_tracking_error_m": r.get("max_tracking_error_m"), "branicky_ok": r.get("branicky_ok"),
                     "error": r.get("error"),
                     "values": {k[2:]: v for k, v in r.items() if k.startswith("p.") and v is not None},
                     **({"replay": replay(r["run"])} if replay else {})} for r in worst]
    return out


def _num(value, digits: int = 4) -> str:
    return "-" if value is None else f"{value:.{digits}g}"


def format_summary(summary: dict) -> str:
    """The summary as a few lines of text."""
    lo, hi = summary["interval"]
    rate = summary["success_rate"]
    lines = [f"campaign {summary['campaign']}: {summary['runs']} of {summary['planned']} runs"
             + (" (interrupted)" if summary["interrupted"] else ""),
             f"success      {summary['completed']}/{summary['runs']} = {_num(rate)}, "
             f"{100 * summary['confidence']:g}% interval [{lo:.4f}, {hi:.4f}] (Clopper-Pearson)",
             f"branicky     broken in {summary['branicky_broken']} runs; refused by the simulator: {summary['failed']}"]
    for metric, q in summary["metrics"].items():
        lines.append(f"{metric:<24} p50 {_num(q['p50'])}  p95 {_num(q['p95'])}  p99 {_num(q['p99'])}")
    if len(summary["levels"]) > 1:
        lines.append("per level:")
        for lv in summary["levels"]:
            values = ", ".join(f"{k}={v:g}" for k, v in lv["values"].items()) or "nominal"
            q = lv["metrics"]["final_position_error_m"]
            lines.append(f"  {lv['level']:>3} {values:<40} {lv['completed']}/{lv['runs']} "
                         f"[{lv['interval'][0]:.3f}, {lv['interval'][1]:.3f}]  final error p95 {_num(q['p95'])} m"
                         f"  branicky broken {lv['branicky_broken']}")
    for name, per in summary["margins"].items():
        m = per["all"]
        lines.append(f"margin {name}: goal reached up to {_num(m['goal_up_to'])}, first failure at "
                     f"{_num(m['first_failure'])}, branicky breaks at {_num(m['branicky_breaks_at'])}")
    if summary["worst"]:
        lines.append("worst runs:")
        for w in summary["worst"]:
            state = "completed" if w["completed"] else "FAILED" + (f" ({w['error']})" if w["error"] else "")
            lines.append(f"  run {w['run']} on {w['trajectory']}: {state}, final error "
                         f"{_num(w['final_position_error_m'])} m, max {_num(w['max_tracking_error_m'])} m"
                         + (f"\n    {w['replay']}" if "replay" in w else ""))
    return "\n".join(lines)
