"""``hybridctl compare [--spec S ...] [--kinds K,...] [--trajectory T ...] [--plant P] [--out DIR] [--json]``.

Runs several specs and the mode-free baseline kinds (:data:`hybrid.control.kinds.BASELINES`,
each as a single mode on the first spec's robot, limits and simulation,
:func:`hybrid.control.baselines.baseline_spec`) over the same trajectories and plant, and
prints per trajectory, side by side: the largest tracking error and the largest
after acquisition (``tracking_error_bound_m``), the RMS tracking error, the time to
goal (the run's duration when it completed on the goal), the final errors, the
actuator peaks and the mode switches; then, per trajectory, the ratio of the first
spec's error after acquisition to the best baseline's. ``--out DIR`` writes
``compare.json`` and, when matplotlib is installed, ``compare.png``.

Exit status: 0 success, 2 bad input (located message on stderr).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

__all__ = ["configure", "run", "compare"]

#: (summary key or metric, column title, scale, format) of the printed table.
_COLUMNS = (("max_tracking_error_m", "max cm", 100.0, "{:8.2f}"),
            ("tracking_error_bound_m", "acq cm", 100.0, "{:8.2f}"),
            ("rms_tracking_error_m", "rms cm", 100.0, "{:8.2f}"),
            ("time_to_goal_s", "goal s", 1.0, "{:8.2f}"),
            ("final_position_error_m", "final cm", 100.0, "{:8.3f}"),
            ("max_wheel_speed_m_s", "u m/s", 1.0, "{:8.3f}"),
            ("max_steering_rate_rad_s", "rate", 1.0, "{:8.2f}"),
            ("switches", "switch", 1.0, "{:8.0f}"))


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the arguments of ``compare`` (no heavy imports)."""
    parser.add_argument("--spec", action="append", metavar="SPEC",
                        help="a supervised spec (repeatable; default: the embedded default spec)")
    parser.add_argument("--kinds", default=None, metavar="K,...",
                        help="baseline kinds, comma-separated (default: all: swerve, icr_master_slave, "
                             "pure_pursuit, l1; 'none' for none)")
    parser.add_argument("--trajectory", action="append", metavar="T",
                        help="trajectory file or embedded name (repeatable; default: every embedded one)")
    parser.add_argument("--plant", choices=("kinematic", "dynamic"), help="plant (default: the first spec's)")
    parser.add_argument("--out", metavar="DIR", help="write compare.json (and compare.png) into DIR")
    parser.add_argument("--json", action="store_true", help="print the comparison as JSON")


def _metrics(result) -> dict:
    """The compared figures of one run: its summary's, the RMS error and the time to goal."""
    import numpy as np

    s = result.summary()
    e_pos = np.asarray(result.trace["e_pos"], dtype=float)
    keys = ("max_tracking_error_m", "tracking_error_bound_m", "acquired_at_s", "final_position_error_m",
            "final_heading_error_rad", "max_wheel_speed_m_s", "max_steering_rate_rad_s", "max_torque_nm",
            "switches", "completed", "modes_visited")
    out = {k: s[k] for k in keys}
    out["rms_tracking_error_m"] = float(np.sqrt(np.mean(e_pos * e_pos)))
    out["time_to_goal_s"] = s["duration_s"] if s["completed"] else None
    return out


def compare(specs, kinds, trajectories, *, plant: str | None = None) -> dict:
    """Simulate every spec and baseline kind on every trajectory; the comparison as a JSON-ready dict.

    Parameters
    ----------
    specs : sequence of automata.model.Spec
        Supervised specs; the first also gives the baselines their robot and settings.
    kinds : sequence of str
        Baseline kinds (:data:`hybrid.control.kinds.BASELINES`).
    trajectories : sequence of hybrid.plan.trajectory.TrajectoryPlan
    plant : str, optional
        The plant of every run (default: the first spec's ``simulation.plant``).
    """
    from hybrid.control.baselines import baseline_spec
    from hybrid.settings import settings_of
    from hybrid.sim.simulator import simulate

    plant = plant or settings_of(specs[0]).simulation.plant
    entries = [(spec.name, "supervised", spec) for spec in specs]
    entries += [(kind, "baseline", baseline_spec(specs[0], kind)) for kind in kinds]
    rows = []
    for plan in trajectories:
        runs = {name: dict(_metrics(simulate(spec, plan, plant=plant)), role=role) for name, role, spec in entries}
        best = [r["tracking_error_bound_m"] for r in runs.values()
                if r["role"] == "baseline" and r["tracking_error_bound_m"] is not None]
        first = runs[entries[0][0]]["tracking_error_bound_m"]
        ratio = first / min(best) if best and first is not None and min(best) > 0 else None
        rows.append({"trajectory": plan.name, "runs": runs, "supervised_over_best_baseline": ratio})
    return {"plant": plant, "entries": [name for name, _, _ in entries], "trajectories": rows}


def _table(result: dict) -> str:
    lines = []
    head = f"{'':24s}" + "".join(f"{title:>9s}" for _, title, _, _ in _COLUMNS)
    for row in result["trajectories"]:
        lines += [f"{row['trajectory']} ({result['plant']} plant)", head]
        for name, r in row["runs"].items():
            cells = []
            for key, _, scale, fmt in _COLUMNS:
                value = r[key]
                cells.append(f"{'-':>9s}" if value is None else " " + fmt.format(value * scale))
            lines.append(f"  {name[:22]:22s}" + "".join(cells))
        ratio = row["supervised_over_best_baseline"]
        lines.append("  supervised / best baseline (error after acquisition): "
                     + ("-" if ratio is None else f"{ratio:.2f}") + "\n")
    return "\n".join(lines)


def _figure(result: dict, path) -> bool:
    """Bar chart of the error after acquisition per trajectory and entry; False without matplotlib."""
    import importlib.util

    if importlib.util.find_spec("matplotlib") is None:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names, rows = result["entries"], result["trajectories"]
    fig, ax = plt.subplots(figsize=(max(6.0, 1.2 * len(rows)), 4.0))
    width = 0.8 / max(1, len(names))
    for k, name in enumerate(names):
        values = [100.0 * (row["runs"][name]["tracking_error_bound_m"] or math.nan) for row in rows]
        ax.bar([i + k * width for i in range(len(rows))], values, width, label=name)
    ax.set_xticks([i + 0.4 - width / 2 for i in range(len(rows))], [row["trajectory"] for row in rows],
                  rotation=30, ha="right")
    ax.set_ylabel("tracking error after acquisition (cm)")
    ax.set_yscale("log")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True


OUTPUTS = ("compare.json", "compare.png")


def _check_out(out: Path) -> None:
    """Refuse an ``--out`` that is a file, lacks its parent or holds anything but compare's own outputs."""
    from hybrid.sim.folder import check_output_folder

    check_output_folder(out, own=lambda p: p.name in OUTPUTS and p.is_file(), whose="compare's", doing="writing into")

def run(args: argparse.Namespace) -> int:
    """Run ``compare``; return the exit status."""
    from pathlib import Path

    from automata.errors import HybridctlError
    from hybrid.control.kinds import BASELINES
    from hybrid.plan.format import load_trajectory
    from hybridctl.arguments import spec_argument
    from hybridctl.resources import embedded_trajectories, trajectory_argument

    specs = [spec_argument(value) for value in (args.spec or [None])]
    kinds = list(BASELINES) if args.kinds is None else [] if args.kinds.strip() == "none" else \
        [k.strip() for k in args.kinds.split(",") if k.strip()]
    for kind in kinds:
        if kind not in BASELINES:
            raise HybridctlError(f"unknown baseline kind {kind!r}; expected some of {', '.join(BASELINES)}",
                                 where="--kinds")
    paths = ([trajectory_argument(v) for v in args.trajectory] if args.trajectory
             else [embedded_trajectories()[name] for name in sorted(embedded_trajectories())])
    plans = [load_trajectory(Path(p)) for p in paths]
    out = Path(args.out) if args.out else None
    if out is not None:
        _check_out(out)
    result = compare(specs, kinds, plans, plant=args.plant)
    if out is not None:
        _check_out(out)                          # again at the moment of writing: nothing else is replaced
        out.mkdir(exist_ok=True)
        (out / "compare.json").write_text(json.dumps(result, indent=2, allow_nan=False) + "\n", encoding="utf-8")
        result["figure"] = str(out / "compare.png") if _figure(result, out / "compare.png") else None
    print(json.dumps(result, indent=2, allow_nan=False) if args.json else _table(result))
    return 0
