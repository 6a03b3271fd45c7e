"""A seeded generator of random valid trajectory plans (the soundness corpus).

Plan ``index`` of master seed ``seed`` is drawn from its own
``numpy.random.Generator`` on ``SeedSequence(seed).spawn(...)[index]`` (built
directly as ``SeedSequence(seed, spawn_key=(index,))``), so a plan does not
depend on how many others are drawn with it. A plan is YAML text in the
format of ``docs/trajectories.md``; it covers 2-12 waypoints, straight legs,
sharp turns and reversals at rests, crab legs (a held heading that differs
from the path's tangent), legs of 0.2 m and of 20 m and more, speeds from
0.1 to 5 m/s (beyond the robot's wheel-speed limit, read from the spec),
rests of 0-6 s at intermediate stops, tangent and given headings, and
startup and stop phases from 0.3 to 4 s.

Sharp turns are placed only at rests (where the path may turn a corner);
between rests the turns are mild, so the quintic spline has no cusp. Each
segment's timing is widened until it fits its startup and stop phases
(with chord lengths, which never exceed the arc lengths). Every draft is
loaded with :func:`hybrid.plan.format.load_trajectory`; a draft refused with a
located :class:`~hybrid.errors.TrajectoryError` is drawn again and counted
in :attr:`Plan.rejected` (the target is 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from hybrid.errors import TrajectoryError
from hybrid.plan.format import load_trajectory

__all__ = ["Plan", "generate", "make_plan", "wheel_speed_limit", "DEFAULT_SPEC", "CATEGORIES"]

DEFAULT_SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"
#: Every tag :attr:`Plan.categories` may hold.
CATEGORIES = ("straight", "sharp_turn", "reversal", "crab", "short_leg", "long_leg", "slow", "fast",
              "beyond_limits", "rest", "zero_rest", "tangent_heading", "given_heading", "time_leg",
              "default_speed", "many_waypoints", "short_phases", "long_phases")
MIN_SPEED, MAX_SPEED = 0.1, 5.0
#: Drafts of one plan before giving up (a generator bug, not a property of the plan).
MAX_DRAFTS = 50
_FIT_MARGIN = 1.03


@dataclass(frozen=True)
class Plan:
    """One generated trajectory plan.

    Parameters
    ----------
    name : str
        ``corpus-<seed>-<index>``, also the YAML's ``name``.
    seed, index : int
        Master seed and position in the corpus: :func:`make_plan` rebuilds it.
    yaml : str
        The trajectory file's text.
    categories : tuple of str
        Tags of :data:`CATEGORIES` that this plan exhibits.
    rejected : int
        Drafts refused by the loader before this one.
    """

    name: str
    seed: int
    index: int
    yaml: str
    categories: tuple[str, ...]
    rejected: int = 0


def wheel_speed_limit(spec_path: str | Path = DEFAULT_SPEC) -> float:
    """``robot.limits.wheel_speed`` (m/s) of a spec file."""
    data = yaml.safe_load(Path(spec_path).read_text(encoding="utf-8"))
    return float(data["robot"]["limits"]["wheel_speed"])


def generate(seed: int, count: int, *, spec: str | Path = DEFAULT_SPEC) -> list[Plan]:
    """``count`` plans of master seed ``seed`` (plan ``i`` is ``make_plan(seed, i)``)."""
    limit = wheel_speed_limit(spec)
    return [make_plan(seed, index, limit=limit) for index in range(count)]


def make_plan(seed: int, index: int, *, limit: float | None = None) -> Plan:
    """Plan ``index`` of master seed ``seed``.

    Parameters
    ----------
    seed, index : int
        Non-negative integers.
    limit : float, optional
        The robot's wheel-speed limit (m/s); default from :data:`DEFAULT_SPEC`.

    Raises
    ------
    RuntimeError
        If :data:`MAX_DRAFTS` drafts in a row are refused by the loader.
    """
    limit = wheel_speed_limit() if limit is None else float(limit)
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))
    name = f"corpus-{seed}-{index}"
    for rejected in range(MAX_DRAFTS):
        waypoints, phases, default_speed = _draft(rng, limit)
        text = _yaml(name, waypoints, phases, default_speed)
        try:
            load_trajectory(text)
        except TrajectoryError:
            continue
        return Plan(name, seed, index, text, _categories(waypoints, phases, default_speed, limit), rejected)
    raise RuntimeError(f"{name}: {MAX_DRAFTS} drafts refused by the loader")


def _speed(rng, limit: float) -> float:
    kind = rng.choice(4, p=(0.25, 0.45, 0.15, 0.15))
    lo, hi = ((MIN_SPEED, 0.5), (0.3, 1.5), (1.5, limit), (limit * 1.01, MAX_SPEED))[kind]
    return round(float(rng.uniform(lo, hi)), 3)


def _length(rng) -> float:
    kind = rng.choice(3, p=(0.12, 0.1, 0.78))
    lo, hi = ((0.2, 0.25), (20.0, 30.0), (0.5, 6.0))[kind]
    return float(rng.uniform(lo, hi))


def _draft(rng, limit: float) -> tuple[list[dict], dict, float | None]:
    """Waypoint dicts (with the private keys ``_len``, ``_dir``, ``_seg``), phases, default speed."""
    count = int(rng.integers(2, 13))
    phases = {"startup": round(float(rng.uniform(0.3, 4.0)), 2), "stop": round(float(rng.uniform(0.3, 4.0)), 2)}
    default_speed = _speed(rng, limit) if rng.random() < 0.4 else None
    direction = float(rng.uniform(-math.pi, math.pi))
    x, y = (float(v) for v in rng.uniform(-5.0, 5.0, 2))
    points = [{"x": x, "y": y, "_seg": 0}]
    style, offset, segment = _heading_style(rng), 0.0, 0
    for i in range(1, count):
        length = _length(rng)
        at_rest = i == 1 or "stop" in points[-1]
        if at_rest and i > 1 and rng.random() < 0.6:
            turn = math.pi if rng.random() < 0.3 else float(rng.uniform(math.pi / 4, math.pi))
            direction += turn * (1 if rng.random() < 0.5 else -1)
        elif not at_rest:
            lengths = [p["_len"] for p in points[1:] if p["_seg"] == segment] + [length]
            uneven = min(lengths) < 0.3 or max(lengths) > 4.0 * min(lengths)
            direction += float(rng.uniform(-1, 1)) * (0.03 if uneven else 0.4)
        if at_rest:
            segment += i > 1
            style = _heading_style(rng) if i > 1 else style
            offset = float(rng.uniform(0.3, 1.6)) * (1 if rng.random() < 0.5 else -1)
        x, y = x + length * math.cos(direction), y + length * math.sin(direction)
        point = {"x": x, "y": y, "_len": length, "_dir": direction, "_seg": segment}
        timing = rng.random()
        speed = _speed(rng, limit)
        if timing < 0.25:
            point["time"] = round(length / speed, 3)
        elif timing < 0.85 or default_speed is None:
            point["speed"] = speed
        if style == "given" or (style == "mixed" and rng.random() < 0.5):
            point["heading"] = round(_wrap(direction + offset), 3)
        if i < count - 1 and rng.random() < 0.4:
            point["stop"] = 0.0 if rng.random() < 0.2 else round(float(rng.uniform(0.0, 6.0)), 1)
        elif i == count - 1 and rng.random() < 0.5:
            point["stop"] = round(float(rng.uniform(0.0, 3.0)), 1)
        points.append(point)
    if style == "given" or rng.random() < 0.3:
        points[0]["heading"] = round(_wrap(points[1]["_dir"] + (offset if style == "given" else 0.0)), 3)
    _fit(points, phases, default_speed)
    return points, phases, default_speed


def _heading_style(rng) -> str:
    return str(rng.choice(("tangent", "given", "mixed"), p=(0.45, 0.3, 0.25)))


def _wrap(angle: float) -> float:
    return math.remainder(angle, 2.0 * math.pi)


def _cruise(point: dict, default_speed: float | None) -> float:
    if "time" in point:
        return point["time"]
    return point["_len"] / point.get("speed", default_speed)


def _fit(points: list[dict], phases: dict, default_speed: float | None) -> None:
    """Shrink the phases (to >= 0.3 s) and stretch the legs until every segment fits both phases."""
    segments: dict[int, list[dict]] = {}
    for point in points[1:]:
        segments.setdefault(point["_seg"], []).append(point)
    for legs in segments.values():
        a = 1.0 - 0.5 * ("time" not in legs[0])
        b = 1.0 - 0.5 * ("time" not in legs[-1])
        slowest = sum(p["_len"] / MIN_SPEED for p in legs)
        need = _FIT_MARGIN * (a * phases["startup"] + b * phases["stop"])
        if need > slowest:
            scale = slowest / need
            phases["startup"] = max(0.3, math.floor(phases["startup"] * scale * 100) / 100)
            phases["stop"] = max(0.3, math.floor(phases["stop"] * scale * 100) / 100)
            need = _FIT_MARGIN * (a * phases["startup"] + b * phases["stop"])
        have = sum(_cruise(p, default_speed) for p in legs)
        while have < need:  # the legs slowed to MIN_SPEED take less than their share: again
            factor = need / have
            for p in legs:
                if "time" in p:
                    p["time"] = round(p["time"] * factor + 5e-4, 3)
                else:
                    p["speed"] = max(MIN_SPEED, math.floor(p.get("speed", default_speed) / factor * 1000) / 1000)
            have = sum(_cruise(p, default_speed) for p in legs)


def _yaml(name: str, points: list[dict], phases: dict, default_speed: float | None) -> str:
    lines = ["hybridctl_trajectory: 1", f"name: {name}", "description: generated by tools.plans"]
    if default_speed is not None:
        lines.append(f"speed: {default_speed:g}")
    lines.append(f"phases: {{startup: {phases['startup']:g}, stop: {phases['stop']:g}}}")
    lines.append("waypoints:")
    for point in points:
        keys = [f"x: {point['x']:.3f}", f"y: {point['y']:.3f}"]
        keys += [f"{key}: {point[key]:g}" for key in ("heading", "speed", "time", "stop") if key in point]
        lines.append(f"  - {{{', '.join(keys)}}}")
    return "\n".join(lines) + "\n"


def _categories(points: list[dict], phases: dict, default_speed: float | None, limit: float) -> tuple[str, ...]:
    tags = set()
    legs = points[1:]
    speeds = [p["_len"] / p["time"] if "time" in p else p.get("speed", default_speed) for p in legs]
    for prev, point in zip(legs, legs[1:]):
        turn = abs(_wrap(point["_dir"] - prev["_dir"]))
        tags |= {"sharp_turn"} if "stop" in prev and turn >= math.pi / 4 - 1e-9 else set()
        tags |= {"reversal"} if "stop" in prev and turn >= math.radians(170) else set()
    tags |= {"straight"} if all(abs(_wrap(p["_dir"] - legs[0]["_dir"])) < 1e-9 for p in legs) else set()
    tags |= {"crab"} if any("heading" in p and abs(_wrap(p["heading"] - p["_dir"])) >= 0.3 for p in legs) else set()
    tags |= {"short_leg"} if any(p["_len"] <= 0.25 for p in legs) else set()
    tags |= {"long_leg"} if any(p["_len"] >= 20.0 for p in legs) else set()
    tags |= {"slow"} if min(speeds) <= 0.3 else set()
    tags |= {"fast"} if max(speeds) >= 1.5 else set()
    tags |= {"beyond_limits"} if max(speeds) > limit else set()
    rests = [p["stop"] for p in legs[:-1] if "stop" in p]
    tags |= {"rest"} if any(r > 0 for r in rests) else set()
    tags |= {"zero_rest"} if any(r == 0 for r in rests) else set()
    tags |= {"tangent_heading"} if any("heading" not in p for p in points) else set()
    tags |= {"given_heading"} if any("heading" in p for p in points) else set()
    tags |= {"time_leg"} if any("time" in p for p in legs) else set()
    tags |= {"default_speed"} if any("time" not in p and "speed" not in p for p in legs) else set()
    tags |= {"many_waypoints"} if len(points) >= 8 else set()
    tags |= {"short_phases"} if min(phases.values()) <= 0.8 else set()
    tags |= {"long_phases"} if max(phases.values()) >= 3.0 else set()
    return tuple(tag for tag in CATEGORIES if tag in tags)
