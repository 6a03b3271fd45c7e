"""Figures of a campaign: success rate and error percentiles against each swept option (matplotlib).

One figure per swept option, ``sweep_<option>.png``: above, the success rate
with its Clopper–Pearson interval; below, p50/p95/p99 of the final error and
of the tracking error after acquisition (``tracking_error_bound_m``), against the option's grid values (or the centres
of its bins). matplotlib loads here, with the Agg backend.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["plot_campaign"]


def plot_campaign(summary: dict, folder, *, fmt: str = "png") -> list[Path]:
    """Draw the sweep figures of a campaign summary (:func:`hybrid.campaign.summary.summarize`) into ``folder``.

    Returns
    -------
    list of Path
        The files written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    for name, groups in summary["sweeps"].items():
        groups = [g for g in groups if g["runs"]]
        if not groups:
            continue
        x = [g["value"] for g in groups]
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
        rate = [g["success_rate"] for g in groups]
        lo = [g["success_rate"] - g["interval"][0] for g in groups]
        hi = [g["interval"][1] - g["success_rate"] for g in groups]
        top.errorbar(x, rate, yerr=[lo, hi], marker="o", capsize=3)
        top.set_ylim(-0.05, 1.05)
        top.set_ylabel("success rate")
        top.set_title(f"{summary['campaign']}: {name} ({100 * summary['confidence']:g}% Clopper-Pearson)")
        for metric, style in (("final_position_error_m", "-"), ("tracking_error_bound_m", "--")):
            for q, marker in (("p50", "o"), ("p95", "s"), ("p99", "^")):
                ys = [g["metrics"][metric][q] for g in groups]
                pts = [(a, b) for a, b in zip(x, ys) if b is not None]
                if pts:
                    bottom.plot(*zip(*pts), style, marker=marker, label=f"{metric} {q}")
        bottom.set_yscale("log")
        bottom.set_xlabel(name)
        bottom.set_ylabel("error (m)")
        bottom.legend(fontsize=7)
        fig.tight_layout()
        path = Path(folder) / f"sweep_{name.replace('.', '_')}.{fmt}"
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    return written
