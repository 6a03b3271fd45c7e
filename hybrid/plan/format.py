"""Reading trajectory files: YAML with lines, structure and value checks, then the plan.

Every problem is a :class:`~hybrid.errors.TrajectoryError` located as
``file:line: yaml.path``. Structure is checked first (unknown keys with a
did-you-mean, types, finiteness, intervals), then semantics (at least two
waypoints, no repeated waypoint, phases that fit their segments).
"""

from __future__ import annotations

import difflib
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from automata.errors import SpecError
from automata.yamlsafe import Document, load_yaml, read_file
from hybrid.errors import TrajectoryError
from hybrid.plan.trajectory import Interval, Leg, TrajectoryPlan, Waypoint

__all__ = ["load_trajectory", "FORMAT_VERSION", "DEFAULT_PHASE"]

FORMAT_VERSION = 1
DEFAULT_PHASE = 2.0            # s, startup and stop when `phases` omits them
MIN_LEG = 1e-6                 # m, consecutive waypoints closer than this repeat
TOP_KEYS = ("hybridctl_trajectory", "name", "description", "start", "waypoints", "phases", "speed", "path")
WAYPOINT_KEYS = ("x", "y", "heading", "speed", "time", "stop")
START_KEYS = ("x", "y", "heading")
PHASE_KEYS = ("startup", "stop")
TANGENT = "tangent"
# The documented ranges (docs/trajectories.md): a value outside is refused, located.
MAX_COORDINATE = 1e6           # m, |x| and |y| of waypoints and the start
MAX_HEADING = 1e4              # rad, |heading|
SPEED_RANGE = (1e-4, 100.0)    # m/s
DURATION_RANGE = (1e-3, 86_400.0)  # s: leg times, startup and stop phases; rests may be 0
MAX_PLAN_DURATION = 86_400.0   # s, the whole plan (upper bounds of intervals)
MAX_WAYPOINTS = 10_000


def _suggest(word: str, choices: tuple[str, ...]) -> str:
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


class _Reader:
    """Checks values of one document, raising located errors."""

    def __init__(self, doc: Document) -> None:
        self.doc = doc

    def fail(self, path: str, message: str) -> TrajectoryError:
        return TrajectoryError(message, where=self.doc.where(path))

    def mapping(self, value: Any, path: str, keys: tuple[str, ...], required: tuple[str, ...] = ()
                ) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(path or "(document)", f"expected a mapping with keys {', '.join(keys)}, "
                            f"found {_kind(value)}")
        for key in value:
            if key not in keys:
                child = f"{path}.{key}" if path else key
                raise self.fail(child, f"unknown key {key!r}{_suggest(key, keys)} "
                                f"(expected one of {', '.join(keys)})")
        for key in required:
            if key not in value:
                raise self.fail(path or "(document)", f"missing required key {key!r}: found the keys "
                                f"{', '.join(map(str, value)) or 'none'}; expected the keys {', '.join(required)}")
        return value

    def number(self, value: Any, path: str, limit: float | None = None, unit: str = "") -> float:
        """A finite number, with ``|value| <= limit`` when a limit is given."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(path, f"expected a number, found {_kind(value)}")
        try:
            number = float(value)      # the YAML loader already refuses .nan, .inf, 1e999
        except OverflowError:
            digits = str(value)
            raise self.fail(path, f"found an integer of {len(digits)} digits, which overflows a float; "
                            "expected a finite number") from None
        if limit is not None and not abs(number) <= limit:
            raise self.fail(path, f"found {number:g}{unit}, expected a value in [{-limit:g}, {limit:g}]{unit}")
        return number

    def amount(self, value: Any, path: str, what: str, *, positive: bool,
               bounds: tuple[float, float] = DURATION_RANGE, unit: str = " s") -> Interval:
        """A number or ``[lo, hi]``, non-negative (or positive), within ``bounds`` (0 allowed when not positive)."""
        if isinstance(value, list):
            if len(value) != 2:
                raise self.fail(path, f"expected an interval [min, max] of two numbers, "
                                f"found a list of {len(value)}")
            lo, hi = (self.number(v, f"{path}[{i}]") for i, v in enumerate(value))
            if lo > hi:
                raise self.fail(path, f"found the interval [{lo:g}, {hi:g}]; expected min <= max")
            interval = Interval(lo, hi)
        else:
            interval = Interval.point(self.number(value, path))
        if interval.lo < 0:
            raise self.fail(path, f"found a negative {what} {interval}; expected a value >= 0")
        if positive and interval.lo == 0:
            raise self.fail(path, f"found {what} {interval}; expected a positive value")
        low, high = bounds
        for end in (interval.lo, interval.hi):
            if not (low <= end <= high or (end == 0 and not positive)):
                raise self.fail(path, f"{what} out of range: found {end:g}{unit}, expected a value in "
                                f"[{low:g}, {high:g}]{unit}" + ("" if positive else " or 0"))
        return interval

    def heading(self, value: Any, path: str) -> float | None:
        if isinstance(value, str):
            if value == TANGENT:
                return None
            close = difflib.get_close_matches(value, (TANGENT,), n=1, cutoff=0.5)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise self.fail(path, f"unknown heading {value!r}{hint} "
                            f"(expected a number in radians or {TANGENT!r})")
        return self.number(value, path, MAX_HEADING, " rad")

    def text(self, value: Any, path: str) -> str:
        if not isinstance(value, str):
            raise self.fail(path, f"expected a string, found {_kind(value)}")
        return value


def _kind(value: Any) -> str:
    if value is None:
        return "nothing (null)"
    if isinstance(value, (dict, list)):
        return f"a {'mapping' if isinstance(value, dict) else 'list'}"
    return f"{value!r} ({type(value).__name__})"


def _document(path_or_text: str | Path) -> Document:
    try:
        if isinstance(path_or_text, Path) or ("\n" not in path_or_text
                                              and not path_or_text.lstrip().startswith("{")):
            text, source = read_file(path_or_text, what="trajectory"), str(path_or_text)
        else:
            text, source = path_or_text, "<string>"
        return load_yaml(text, source=source)
    except SpecError as exc:
        raise TrajectoryError(exc.message, where=exc.where) from None


def load_trajectory(path_or_text: str | Path) -> TrajectoryPlan:
    """Load and check a trajectory file.

    Parameters
    ----------
    path_or_text : str or Path
        A file path, or the YAML text itself (any string containing a newline
        or starting with ``{``).

    Returns
    -------
    TrajectoryPlan

    Raises
    ------
    TrajectoryError
        Located (``file:line: waypoints[2].heading``) for every problem of
        the file: malformed YAML, unknown keys, wrong types, non-finite
        numbers, fewer than two waypoints, repeated waypoints, negative or
        empty durations and speeds, phases that do not fit their segment.

    Examples
    --------
    >>> plan = load_trajectory("hybridctl_trajectory: 1\\nwaypoints: [{x: 0, y: 0}, {x: 2, y: 0, speed: 0.5}]\\n")
    >>> [p.state for p in plan.phases()]
    ['stop', 'startup', 'constant_speed', 'stop']
    """
    doc = _document(path_or_text)
    read = _Reader(doc)
    top = read.mapping(doc.data, "", TOP_KEYS, required=("hybridctl_trajectory", "waypoints"))
    version = top["hybridctl_trajectory"]
    if isinstance(version, bool) or version != FORMAT_VERSION:
        raise read.fail("hybridctl_trajectory", f"unsupported format version: found {version!r}, "
                        f"expected {FORMAT_VERSION}")
    default_name = Path(doc.source).stem if doc.source != "<string>" else "trajectory"
    name = read.text(top.get("name", default_name), "name")
    description = read.text(top.get("description", ""), "description")
    default_speed = (read.amount(top["speed"], "speed", "speed", positive=True,
                                 bounds=SPEED_RANGE, unit=" m/s")
                     if "speed" in top else None)
    phases = read.mapping(top.get("phases", {}), "phases", PHASE_KEYS)
    startup, stop = (read.amount(phases.get(key, DEFAULT_PHASE), f"phases.{key}", "duration",
                                 positive=True) for key in PHASE_KEYS)
    raw = top["waypoints"]
    if not isinstance(raw, list):
        raise read.fail("waypoints", f"expected a list of waypoints, found {_kind(raw)}")
    if len(raw) < 2:
        raise read.fail("waypoints", f"found {len(raw)} waypoint(s); expected at least two")
    if len(raw) > MAX_WAYPOINTS:
        raise read.fail("waypoints", f"too many waypoints: found {len(raw)}, the limit is {MAX_WAYPOINTS}")
    waypoints: list[Waypoint] = []
    timing: list[tuple[Interval | None, Interval | None]] = []
    for k, item in enumerate(raw):
        path = f"waypoints[{k}]"
        entry = read.mapping(item, path, WAYPOINT_KEYS, required=("x", "y"))
        x, y = (read.number(entry[key], f"{path}.{key}", MAX_COORDINATE, " m") for key in ("x", "y"))
        heading = read.heading(entry.get("heading", TANGENT), f"{path}.heading")
        rest = (read.amount(entry["stop"], f"{path}.stop", "rest time", positive=False)
                if "stop" in entry else None)
        if rest is None and k in (0, len(raw) - 1):
            rest = Interval(0.0, 0.0)
        if "speed" in entry and "time" in entry:
            raise read.fail(f"{path}.time", "give either speed or time for a leg, not both "
                            "(found both; expected one)")
        if k == 0:
            for key in ("speed", "time"):
                if key in entry:
                    raise read.fail(f"{path}.{key}", f"found {key} on the first waypoint, which starts the "
                                    f"trajectory; expected it on a waypoint a leg arrives at")
        elif "time" in entry:
            timing.append((None, read.amount(entry["time"], f"{path}.time", "duration",
                                             positive=True)))
        elif "speed" in entry:
            timing.append((read.amount(entry["speed"], f"{path}.speed", "speed", positive=True,
                                       bounds=SPEED_RANGE, unit=" m/s"), None))
        elif default_speed is not None:
            timing.append((default_speed, None))
        else:
            raise read.fail(path, "the leg into this waypoint: found neither speed: nor time:; "
                            "expected one of them (or a top-level speed:)")
        if k > 0 and math.hypot(x - waypoints[-1].x, y - waypoints[-1].y) < MIN_LEG:
            raise read.fail(path, f"found a repeat of waypoints[{k - 1}] at ({x:g}, {y:g}): a leg of zero "
                            f"length has zero duration; expected a new point (to rest there use stop: on "
                            f"waypoints[{k - 1}])")
        waypoints.append(Waypoint(x, y, heading, rest))
    plan = _build(read, name, description, waypoints, timing, startup, stop, _path_kind(read, top))
    start = top.get("start")
    if start is not None:
        entry = read.mapping(start, "start", START_KEYS, required=("x", "y"))
        heading = entry.get("heading", plan.start_pose[2])
        if isinstance(heading, str):
            raise read.fail("start.heading", f"expected the robot's heading in radians, found "
                            f"{heading!r} ({TANGENT!r} applies to waypoints only)")
        pose = (read.number(entry["x"], "start.x", MAX_COORDINATE, " m"),
                read.number(entry["y"], "start.y", MAX_COORDINATE, " m"),
                read.number(heading, "start.heading", MAX_HEADING, " rad"))
        plan = replace(plan, start_pose=pose)
    return replace(plan, source=doc.source, lines=doc.lines)


def _path_kind(read: _Reader, top: dict) -> str:
    """The ``path:`` kind (default ``quintic``); a located error for anything else."""
    from hybrid.plan.path import PATH_KINDS

    kind = top.get("path", PATH_KINDS[0])
    if kind not in PATH_KINDS:
        shown = repr(kind) if isinstance(kind, str) else _kind(kind)
        raise read.fail("path", f"unknown path kind {shown}; expected one of {', '.join(PATH_KINDS)}")
    return kind


def _build(read: _Reader, name: str, description: str, waypoints: list[Waypoint],
           timing: list[tuple[Interval | None, Interval | None]], startup: Interval,
           stop: Interval, kind: str = "quintic") -> TrajectoryPlan:
    """Fit the segments' geometry (path ``kind``), then check that the phases fit."""
    from hybrid.plan.path import fit_segment

    ends = [k for k, p in enumerate(waypoints) if p.stop is not None and k > 0]
    legs, paths, first, arrival = [], [], 0, None
    for number, last in enumerate(ends):
        members = waypoints[first:last + 1]
        try:
            with np.errstate(all="raise", under="ignore"):      # an underflow to 0 is no failure
                geometry = fit_segment(np.array([(p.x, p.y) for p in members]),
                                       [p.heading for p in members], arrival=arrival, kind=kind)
        except (np.linalg.LinAlgError, FloatingPointError, ValueError, OverflowError,
                ZeroDivisionError) as exc:
            raise read.fail(f"waypoints[{first}]", f"cannot fit the path from waypoints[{first}] to "
                            f"waypoints[{last}]: found {type(exc).__name__} ({exc}); expected waypoints "
                            "whose spacing and extent a spline can follow (move them apart, "
                            "or closer to the origin)") from None
        if geometry.min_stretch < 0.2:
            raise read.fail(f"waypoints[{first}]", f"the path from waypoints[{first}] to "
                            f"waypoints[{last}] doubles back on itself: found a cusp; "
                            "expected more waypoints or a stop where it turns")
        paths.append(geometry)
        arrival = geometry.evaluate(geometry.length)[2]
        for j, length in enumerate(geometry.leg_lengths):
            speed, time = timing[first + j]
            legs.append(Leg(first + j, length, speed, time, number, j == 0,
                            j == len(members) - 2))
        first = last
    start_heading = paths[0].evaluate(0.0)[2]
    plan = TrajectoryPlan(name=name, source="", start_pose=(waypoints[0].x, waypoints[0].y,
                                                             start_heading),
                          waypoints=tuple(waypoints), legs=tuple(legs), startup=startup,
                          stop=stop, description=description, paths=tuple(paths))
    total = plan.longest_duration
    if not total <= MAX_PLAN_DURATION:
        raise read.fail("waypoints", f"found a plan that would last {total:.6g} s (legs at their speeds, rests "
                        f"and phases), the limit is {MAX_PLAN_DURATION:g} s; expected a shorter plan "
                        "(split it, or raise the speeds)")
    for number, (first, last) in enumerate(plan.segments):
        cruise = plan.cruise_duration(number)
        if cruise.lo < -1e-9:
            raise read.fail(f"waypoints[{last}]", f"the segment waypoints[{first}]..[{last}] is "
                            f"too short for phases startup {startup} s and stop {stop} s: found its "
                            f"constant_speed phase would last {cruise.lo:.3g} s; expected legs with more time (a "
                            "lower speed: or a longer time:) or shorter phases")
    return plan
