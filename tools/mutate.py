"""Seeded mutations of the shipped inputs, for :mod:`tools.fuzz`.

A case is fully determined by ``(seed, index)``: the input kind (spec,
trajectory, wheel set or campaign), the shipped file it starts from, and one to three
mutations. Tree mutations edit the parsed YAML and dump it back (deleted keys,
swapped types, extreme numbers, renamed modes, broken or enormous guard
expressions, many waypoints, absurd durations and rates); text mutations
duplicate a key line; byte mutations insert NUL bytes, control characters or
invalid UTF-8, truncate the text or flip bits.

Only the standard library and PyYAML are imported: the parent process of the
fuzzer generates cases without numpy.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)

__all__ = ["Case", "make_case", "SOURCES", "ROOT"]

ROOT = Path(__file__).resolve().parent.parent
SOURCES = {
    "spec": ("specs/field_robot.yaml",),
    "trajectory": tuple(sorted(str(p.relative_to(ROOT)) for p in (ROOT / "specs/trajectories").glob("*.yaml"))),
    "wheelset": tuple(sorted(str(p.relative_to(ROOT)) for p in (ROOT / "specs/wheelsets").glob("*.yaml"))),
    "campaign": tuple(sorted(str(p.relative_to(ROOT)) for p in (ROOT / "specs/campaigns").glob("*.yaml"))),
}
_WEIGHTS = {"spec": 5, "trajectory": 4, "wheelset": 1, "campaign": 1}

NUMBERS = (0, -1, 1e308, -1e308, 1e-308, 10 ** 30, 10 ** 400, -(10 ** 400), "nan", "NaN",
           "inf", 2 ** 63, 1e-9, 1e9, 0.5, 3)
RAW = (".nan", ".inf", "-.inf", "1e999", "0x7fffffffffffffffffff", "1e-400", "0o777", "~")
TYPES = ("text", 7, 2.5, True, None, [], {}, [1, 2], {"a": 1}, "")
GUARDS = (
    "abs(", "eta12 >=", "(" * 3000 + "1" + ")" * 3000, " and ".join(["abs(eta12) >= n"] * 4000),
    "1" + "**9" * 30 + " > 0", "9**9**9**9 > 0", "eta12 ** 1e308 > 0", "1/0 > 0", "x" * 100_000,
    "__import__('os').system('true')", "\u00fc >= 1", "not " * 20_000 + "true", "-" * 20_000 + "1 > 0",
    "eta12 >= 1e308 * 1e308", "abs(eta12) >= 1e-308 / 1e-308", "eta12 < 10**400", "eta12 >= nan",
    "sqrt(-1) > 0", "beta1 " + "+ beta1 " * 5000 + "> 0", "abs(abs(abs(abs(eta12)))) >= n" * 1,
    "eta12 >= 2 ** 10000", "exp(1e308) > 0", "\x00", "a.b > 0", "[1] > 0", "lambda: 1",
)
WAYPOINT_COUNTS = (100, 1000, 3000, 12000)    # 12,000: above the loader's limit of 10,000
LIGHT_COUNTS = (100, 300, 1000, 2000)
MODE_NAMES = ("q1x", "if", "None", "\u00fcn\u00efc\u00f6de", "a" * 300, "q 1", "1q", "", "pi", "abs")
HOT = {  # paths whose extreme values drive work: rates, durations, counts
    "spec": ("simulation.control_rate", "simulation.duration", "simulation.realism.slip",
             "robot.wheel_radius", "robot.mass", "parameters.n.value", "parameters.e_beta.value"),
    "trajectory": ("speed", "phases.startup", "phases.stop", "waypoints[1].stop", "waypoints[1].x",
                   "waypoints[1].speed", "waypoints[-1].time", "start.x"),
    "wheelset": ("wheels[0].x", "wheels[0].radius", "wheels[1].angle", "wheels[0].offset"),
    "campaign": ("runs", "seed", "duration", "confidence", "worst", "perturbations.realism.slip.grid[1]",
                 "perturbations.limits.steering_rate.grid[0]", "trajectories[0]"),
}


@dataclass(frozen=True)
class Case:
    """One fuzz case.

    Parameters
    ----------
    index : int
        Position in the seeded sequence.
    kind : {"spec", "trajectory", "wheelset", "campaign"}
        Which loader reads it.
    source : str
        The shipped file it was derived from (relative to the repository).
    ops : tuple of str
        The mutations applied, in order (for the report).
    data : bytes
        The mutated file contents.
    """

    index: int
    kind: str
    source: str
    ops: tuple[str, ...]
    data: bytes


def _paths(node: Any, prefix: tuple = (), leaves: bool = False) -> list[tuple]:
    """Every path into ``node`` (only those of scalars with ``leaves``), depth first."""
    out: list[tuple] = []
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        inner = isinstance(value, (dict, list))
        if not (leaves and inner):
            out.append(prefix + (key,))
        if inner:
            out.extend(_paths(value, prefix + (key,), leaves))
    return out


def _parent(tree: Any, path: tuple) -> tuple[Any, Any]:
    node = tree
    for key in path[:-1]:
        node = node[key]
    return node, path[-1]


def _resolve(tree: Any, dotted: str) -> tuple | None:
    """The path of ``dotted`` in ``tree`` (a missing last mapping key is added), or None."""
    path: list = []
    node = tree
    parts = re.findall(r"[^.\[\]]+|\[-?\d+\]", dotted)
    for n, part in enumerate(parts):
        key: Any = int(part[1:-1]) if part.startswith("[") else part
        if isinstance(key, int) and isinstance(node, list) and key < 0:
            key += len(node)
        path.append(key)
        if isinstance(node, dict) and isinstance(key, str) and key not in node:
            return tuple(path) if n == len(parts) - 1 else None
        if not (isinstance(node, dict) and isinstance(key, str)) and not (
                isinstance(node, list) and isinstance(key, int) and 0 <= key < len(node)):
            return None
        node = node[key]
    return tuple(path)


class _Mutator:
    def __init__(self, rng: random.Random, kind: str, tree: Any, light: bool = False) -> None:
        self.rng, self.kind, self.tree, self.raw, self.light = rng, kind, tree, {}, light

    def value(self, choices) -> Any:
        return self.rng.choice(choices)

    def raw_value(self, text: str) -> str:
        token = f"RAW{len(self.raw)}TOKEN"
        self.raw[token] = text
        return token

    def set(self, path: tuple, value: Any) -> None:
        parent, key = _parent(self.tree, path)
        if isinstance(parent, list) and isinstance(key, int) and not -len(parent) <= key < len(parent):
            return
        parent[key] = value

    def leaf(self) -> tuple | None:
        paths = _paths(self.tree, leaves=True)
        return self.rng.choice(paths) if paths else None

    def apply(self, op: str) -> str:
        rng, paths = self.rng, _paths(self.tree)
        if op == "delete" and paths:
            path = rng.choice(paths)
            parent, key = _parent(self.tree, path)
            del parent[key]
            return f"delete {_dotted(path)}"
        if op == "swap_type" and paths:
            path = rng.choice(paths)
            value = self.value(TYPES)
            self.set(path, value)
            return f"swap_type {_dotted(path)} = {value!r}"
        if op in ("number", "hot"):
            path = self.leaf() if op == "number" else _resolve(self.tree, rng.choice(HOT[self.kind]))
            if path is None:
                return "noop"
            if rng.random() < 0.25:
                text = rng.choice(RAW)
                self.set(path, self.raw_value(text))
                return f"{op} {_dotted(path)} = {text}"
            value = self.value(NUMBERS)
            self.set(path, value)
            return f"{op} {_dotted(path)} = {_short(value)}"
        if op == "guard" and isinstance(self.tree, dict):
            places = [("transitions", i, "guard") for i, t in enumerate(self.tree.get("transitions") or [])
                      if isinstance(t, dict)]
            places += [("modes", m, "invariant") for m, v in (self.tree.get("modes") or {}).items()
                       if isinstance(v, dict)]
            if places:
                path, text = rng.choice(places), rng.choice(GUARDS)
                self.set(path, self.raw_value(_quote(text)) if "\x00" not in text else text)
                return f"guard {_dotted(path)} = {_short(text)}"
        if op == "rename_mode" and isinstance(self.tree, dict) and isinstance(self.tree.get("modes"), dict) \
                and self.tree["modes"]:
            modes = self.tree["modes"]
            old, new = rng.choice(sorted(modes)), rng.choice(MODE_NAMES)
            self.tree["modes"] = {(new if k == old else k): v for k, v in modes.items()}
            return f"rename_mode {old} -> {_short(new)}"
        if op == "waypoints" and isinstance(self.tree, dict):
            count = rng.choice(LIGHT_COUNTS if self.light else WAYPOINT_COUNTS)
            step = rng.choice((0.01, 1.0, 1e-4, 1e5))
            self.tree["waypoints"] = [{"x": round(k * step, 6), "y": round(((k % 7) - 3) * step * 0.1, 6),
                                       "speed": 0.5} for k in range(count)]
            self.tree["waypoints"][0].pop("speed")
            return f"waypoints {count} step {step:g}"
        if op == "duplicate" and paths:
            path = rng.choice(paths)
            parent, key = _parent(self.tree, path)
            if isinstance(parent, list):
                parent.insert(key, parent[key])
                return f"duplicate item {_dotted(path)}"
        return "noop"

    def dump(self) -> str:
        text = yaml.dump(self.tree, Dumper=_DUMPER, sort_keys=False, allow_unicode=True, width=1 << 30)
        for token, raw in self.raw.items():
            text = text.replace(f"'{token}'", raw).replace(token, raw)
        return text


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _dotted(path: tuple) -> str:
    out = ""
    for key in path:
        out += f"[{key}]" if isinstance(key, int) else (f".{key}" if out else str(key))
    return out


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:30]}...({len(text)} chars)"


def _text_op(rng: random.Random, text: str) -> tuple[str, str]:
    lines = text.splitlines(keepends=True)
    keyed = [i for i, line in enumerate(lines) if re.match(r"^\s*[A-Za-z_][\w]*\s*:", line)]
    if not keyed:
        return text, "noop"
    i = rng.choice(keyed)
    return "".join(lines[:i + 1] + [lines[i]] + lines[i + 1:]), f"duplicate_key line {i + 1}"


def _byte_op(rng: random.Random, data: bytes) -> tuple[bytes, str]:
    op = rng.choice(("nul", "control", "utf8", "truncate", "flip", "flip"))
    at = rng.randrange(len(data) + 1) if data else 0
    if op == "nul":
        return data[:at] + b"\x00" + data[at:], f"nul at {at}"
    if op == "control":
        char = rng.choice([bytes([c]) for c in (*range(1, 9), 11, 12, *range(14, 32), 127)]
                          + ["\u0085".encode(), "\u2028".encode(), "\ufeff".encode(), b"\x1b[2J"])
        return data[:at] + char + data[at:], f"control {char!r} at {at}"
    if op == "utf8":
        bad = rng.choice((b"\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\xf8\x88\x80\x80\x80", b"\x80", b"\xe2\x82"))
        return data[:at] + bad + data[at:], f"invalid_utf8 {bad!r} at {at}"
    if op == "truncate":
        return data[:at], f"truncate at {at}"
    flipped = bytearray(data)
    count = rng.randint(1, 8)
    for _ in range(count if flipped else 0):
        flipped[rng.randrange(len(flipped))] ^= 1 << rng.randrange(8)
    return bytes(flipped), f"flip {count} bits"


def make_case(seed: int, index: int, *, light: bool = False) -> Case:
    """The case ``index`` of the sequence ``seed`` (deterministic, independent of hash seeds).

    Parameters
    ----------
    seed, index : int
        The sequence and the position in it.
    light : bool
        Waypoint-count mutations draw from :data:`LIGHT_COUNTS` instead of
        :data:`WAYPOINT_COUNTS` (the same cases otherwise; for the test suite).

    Returns
    -------
    Case
    """
    rng = random.Random(f"hybridctl-fuzz:{seed}:{index}")
    kind = rng.choices(list(_WEIGHTS), weights=list(_WEIGHTS.values()))[0]
    source = rng.choice(SOURCES[kind])
    original = (ROOT / source).read_text(encoding="utf-8")
    tree_ops = {"spec": ("delete", "swap_type", "number", "number", "hot", "hot", "guard", "guard",
                         "rename_mode", "duplicate"),
                "trajectory": ("delete", "swap_type", "number", "number", "hot", "hot", "waypoints",
                               "duplicate"),
                "wheelset": ("delete", "swap_type", "number", "hot", "duplicate"),
                "campaign": ("delete", "swap_type", "number", "hot", "hot", "duplicate")}[kind]
    ops: list[str] = []
    style = rng.random()
    text = original
    if style < 0.6:
        mutator = _Mutator(rng, kind, yaml.load(original, Loader=_LOADER), light)
        ops = [mutator.apply(rng.choice(tree_ops)) for _ in range(rng.randint(1, 3))]
        text = mutator.dump()
    if style >= 0.6 or rng.random() < 0.1:
        text, op = _text_op(rng, text)
        ops.append(op)
    data = text.encode("utf-8", errors="surrogateescape")
    if style >= 0.75 or rng.random() < 0.05:
        for _ in range(rng.randint(1, 2)):
            data, op = _byte_op(rng, data)
            ops.append(op)
    return Case(index, kind, source, tuple(op for op in ops if op != "noop") or ("identity",), data)
