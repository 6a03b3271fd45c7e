"""Figures of a simulation (the panels of the seed's Figs. 4–5), with matplotlib.

Two figures:

* ``path``: the robot's path in the field plane with the reference, and the
  robot's footprint with the four wheel directions drawn at intervals;
* ``signals``: stacked over time — the mode timeline, the wheel plane angles
  ``beta_i``, the tracking errors (position, heading) and the driving rates
  ``eta12``, ``eta34``.

matplotlib is imported inside :func:`plot_result` with the Agg backend, so the
library imports without a display and without matplotlib installed.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from hybrid.errors import SimulationError

__all__ = ["plot_result", "FORMATS"]

FORMATS = ("png", "svg")
_MODE_COLOURS = ("#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860", "#da8bc3")


def plot_result(result, folder, *, fmt: str = "png", footprints: int = 12, robot=None) -> list[Path]:
    """Draw the figures of a :class:`hybrid.sim.result.SimulationResult` into ``folder``.

    Parameters
    ----------
    result : SimulationResult
        The run to draw.
    folder : str or Path
        Existing directory to write into.
    fmt : {"png", "svg"}
        File format.
    footprints : int
        Number of robot footprints along the path.
    robot : hybrid.robot.model.Robot, optional
        For the footprint geometry (wheel positions); a 1 m x 0.8 m frame otherwise.

    Returns
    -------
    list of Path
        The files written (``path.<fmt>``, ``signals.<fmt>``).

    Raises
    ------
    SimulationError
        On an unknown format.
    """
    if fmt not in FORMATS:
        raise SimulationError(f"unknown figure format {fmt!r}; expected one of {list(FORMATS)}", where="--format")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    xs = (0.5, -0.5, 0.5, -0.5) if robot is None else robot.xs
    ys = (0.4, 0.4, -0.4, -0.4) if robot is None else robot.ys
    written = []
    fig = _path_figure(plt, result, xs, ys, footprints)
    written.append(_save(plt, fig, folder / f"path.{fmt}"))
    fig = _signals_figure(plt, result)
    written.append(_save(plt, fig, folder / f"signals.{fmt}"))
    return written


def _save(plt, fig, path: Path) -> Path:
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def _mode_colours(result) -> dict[str, str]:
    names = list(dict.fromkeys(list(result.kinds) + list(result.modes_visited)))
    return {name: _MODE_COLOURS[k % len(_MODE_COLOURS)] for k, name in enumerate(names)}


def _path_figure(plt, result, xs, ys, footprints: int):
    tr = result.trace
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    ax.plot(tr["x_ref"], tr["y_ref"], "--", color="0.45", lw=1.2, label="reference")
    ax.plot(tr["x"], tr["y"], color="#1f4e79", lw=1.6, label="robot")
    colours = _mode_colours(result)
    n = len(tr["t"])
    half_x = max(abs(v) for v in xs) + 0.1
    half_y = max(abs(v) for v in ys) + 0.05
    wheel = 0.12
    drawn = set()
    for k in np.unique(np.linspace(0, n - 1, max(2, footprints)).astype(int)):
        x, y, th = float(tr["x"][k]), float(tr["y"][k]), float(tr["theta"][k])
        c, s = math.cos(th), math.sin(th)
        corners = np.array([(half_x, half_y), (-half_x, half_y), (-half_x, -half_y), (half_x, -half_y),
                            (half_x, half_y)])
        frame = np.array([(x + c * u - s * v, y + s * u + c * v) for u, v in corners])
        colour = colours.get(str(tr["mode"][k]), "0.3")
        drawn.add(str(tr["mode"][k]))
        ax.plot(frame[:, 0], frame[:, 1], color=colour, lw=0.9)
        for i in range(4):
            px, py = x + c * xs[i] - s * ys[i], y + s * xs[i] + c * ys[i]
            b = th + float(tr[f"beta{i + 1}"][k])
            ax.plot([px - wheel * math.cos(b), px + wheel * math.cos(b)],
                    [py - wheel * math.sin(b), py + wheel * math.sin(b)], color=colour, lw=2.2)
    for name, colour in colours.items():
        if name in drawn:
            ax.plot([], [], color=colour, lw=2.2, label=f"footprint in {name}")
    ax.set_aspect("equal")
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    ax.set_title(f"{result.trajectory_name}: path and wheel directions ({result.plant} plant)")
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=8)
    return fig


def _signals_figure(plt, result):
    tr = result.trace
    t = tr["t"]
    fig, axes = plt.subplots(4, 1, figsize=(8.5, 9.0), sharex=True,
                             gridspec_kw={"height_ratios": [0.6, 1.2, 1.2, 1.0]})
    colours = _mode_colours(result)
    names = list(colours)
    index = np.array([names.index(str(m)) for m in tr["mode"]])
    ax = axes[0]
    for k, name in enumerate(names):
        mask = index == k
        if mask.any():
            ax.fill_between(t, k - 0.4, k + 0.4, where=mask, step="post", color=colours[name], lw=0)
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names)
    ax.set_ylabel("mode")
    ax.set_title("mode, wheel angles, tracking errors and driving rates")
    ax = axes[1]
    for i in range(1, 5):
        ax.plot(t, tr[f"beta{i}"], lw=1.1, label=f"beta{i}")
    ax.set_ylabel("wheel angle (rad)")
    ax.legend(loc="upper right", ncol=4, fontsize=8)
    ax = axes[2]
    ax.plot(t, tr["e_pos"], lw=1.2, label="position |e| (m)")
    ax.plot(t, tr["e_theta"], lw=1.2, label="heading (rad)")
    ax.set_ylabel("tracking error")
    ax.legend(loc="upper right", fontsize=8)
    ax = axes[3]
    ax.plot(t, tr["eta12"], lw=1.1, label="eta12")
    ax.plot(t, tr["eta34"], lw=1.1, label="eta34")
    # eta of a pair grows without bound near its singularity (|Sigma| -> 0): clip the view
    both = np.abs(np.concatenate([tr["eta12"], tr["eta34"]]))
    top = float(np.percentile(both, 95)) if both.size else 1.0
    ax.set_ylim(-2.0 * top - 0.1, 2.0 * top + 0.1)
    ax.set_ylabel("eta (1/s)")
    ax.set_xlabel("t (s)")
    ax.legend(loc="upper right", fontsize=8)
    for ax in axes:
        ax.grid(True, lw=0.3)
    return fig
