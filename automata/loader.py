"""Load a spec file: YAML to a checked :class:`~automata.model.Spec`.

In the manner of sismic's YAML loader: load the text safely, check its
structure (keys, types, "did you mean"), build the model, then validate what
the structure cannot say (names that must exist, parameter cycles, guards).
Every error is a :class:`~automata.errors.SpecError` located at
``file:line: yaml.path``.

Controller gains are not computed here: :attr:`Design.gain` imports
python-control on first use (``hybridctl check`` forces them).
"""

from __future__ import annotations

import keyword
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from automata.errors import SpecError
from automata.guards import FUNCTIONS, compile_guard, did_you_mean
from automata.linear import METHODS, MODELS, Design
from automata.model import HybridAutomaton, Mode, Parameter, Spec, Transition, Variable
from automata.parameters import resolve_parameters
from automata.yamlsafe import Document, load_yaml, read_file

__all__ = ["load_spec", "FORMAT_VERSION"]

FORMAT_VERSION = 1

NUMBER = (int, float)
# key -> accepted types, per section; required keys separately.
_Schema = dict[str, type | tuple[type, ...]]
_TOP: _Schema = {"hybridctl": int, "name": str, "description": str, "variables": dict, "parameters": dict,
                 "supermodes": dict, "modes": dict, "initial": str, "transitions": list,
                 "planner": dict, "robot": dict, "simulation": dict}
_VARIABLE: _Schema = {"unit": str, "range": list, "description": str}
_PARAMETER: _Schema = {"value": (*NUMBER, str), "unit": str, "description": str}
_MODE: _Schema = {"description": str, "controller": str, "design": dict, "settings": dict,
                  "invariant": str, "min_dwell": NUMBER}
_PLANNER_MODE: _Schema = {"description": str, "invariant": str, "min_dwell": NUMBER}
_DESIGN: _Schema = {"model": str, "axes": list, "method": str, "poles": list, "q": list, "r": list}
_TRANSITION: _Schema = {"source": str, "target": str, "guard": str, "priority": int, "event": str,
                        "hysteresis": (*NUMBER, dict), "description": str}
_PLANNER: _Schema = {"name": str, "description": str, "supermodes": dict, "modes": dict,
                     "initial": str, "transitions": list}
_RESERVED = frozenset(("pi", *FUNCTIONS))
#: Largest magnitude of a parameter's value: thresholds and gains of a robot, far from overflow.
MAX_PARAMETER = 1e9
#: Documented ranges of the simulation numbers that size a run: (low, high, unit).
SIMULATION_RANGES = {"control_rate": (1.0, 10_000.0, "Hz"), "duration": (1e-3, 86_400.0, "s")}


def load_spec(path_or_text: str | Path) -> Spec:
    """Load and check a spec.

    Parameters
    ----------
    path_or_text : str or Path
        A path (a :class:`~pathlib.Path`, or a one-line string naming a file
        or ending in ``.yaml``/``.yml``) or the YAML text itself.

    Returns
    -------
    Spec

    Raises
    ------
    SpecError
        Located ``file:line: yaml.path``, one line first.

    Examples
    --------
    >>> from hybridctl.resources import default_spec_path
    >>> spec = load_spec(default_spec_path())               # doctest: +SKIP
    >>> sorted(spec.automaton.modes)                        # doctest: +SKIP
    ['q0', 'q1', 'q2', 'q3', 'q4']
    """
    text, source = _read(path_or_text)
    return _Builder(load_yaml(text, source=source)).spec()


def _names_a_file(text: str) -> bool:
    if "\n" in text:
        return False
    if text.endswith((".yaml", ".yml")):
        return True
    try:
        return Path(text).is_file()
    except (OSError, ValueError):  # too long for a file name, or a NUL byte
        return False


def _read(path_or_text: str | Path) -> tuple[str, str]:
    if isinstance(path_or_text, str) and not _names_a_file(path_or_text):
        return path_or_text, "<string>"
    return read_file(path_or_text, what="spec"), str(path_or_text)


_TYPE_NAMES = {dict: "a mapping", list: "a list", str: "a string", int: "an integer", float: "a number",
               type(None): "nothing (null)"}


def _kind(value: Any) -> str:
    if isinstance(value, bool):
        return f"a boolean ({str(value).lower()})"
    shown = "" if isinstance(value, (dict, list, type(None))) else f" ({value!r})"
    return _TYPE_NAMES.get(type(value), type(value).__name__) + shown


def _expected(types: type | tuple[type, ...]) -> str:
    kinds = types if isinstance(types, tuple) else (types,)
    said = [_TYPE_NAMES[k] for k in kinds if not (k is int and float in kinds)]
    return " or ".join(dict.fromkeys(said))


class _Builder:
    """Checks and builds one spec document."""

    def __init__(self, doc: Document) -> None:
        self.doc = doc
        self.variables: dict[str, Variable] = {}
        self.constants: dict[str, float] = {}

    def where(self, path: str) -> str:
        return self.doc.where(path)

    def fail(self, message: str, path: str) -> SpecError:
        return SpecError(message, where=self.where(path) if path else self.doc.source)

    def check_type(self, value: Any, types: type | tuple[type, ...], path: str) -> Any:
        kinds = types if isinstance(types, tuple) else (types,)
        if isinstance(value, bool) or not isinstance(value, kinds):
            raise self.fail(f"expected {_expected(types)}, found {_kind(value)}", path)
        return value

    def section(self, value: Any, path: str, keys: Mapping[str, Any],
                required: tuple[str, ...] = ()) -> dict[str, Any]:
        """Check a mapping's keys and the types of their values."""
        self.check_type(value, dict, path)
        for key, item in value.items():  # in file order: the first problem is reported
            child = f"{path}.{key}" if path else key
            if key not in keys:
                raise self.fail(f"unknown key {key!r}{did_you_mean(key, keys)}; expected one of "
                                f"{', '.join(keys)}", child)
            self.check_type(item, keys[key], child)
        for key in required:
            if key not in value:
                raise self.fail(f"missing key {key!r}: found the keys {', '.join(map(str, value)) or 'none'}; "
                                f"expected the keys {', '.join(required)}", path)
        return value

    def identifier(self, name: str, path: str, what: str) -> None:
        if not name.isidentifier() or keyword.iskeyword(name):
            raise self.fail(f"found {what} name {name!r}, not an identifier (letters, digits, _); expected "
                            "a name that starts with a letter or _ and is not a Python keyword", path)
        if name in _RESERVED:
            raise self.fail(f"found the reserved {what} name {name!r} ({', '.join(sorted(_RESERVED))}); "
                            "expected another name", path)

    def number(self, value: Any, path: str, *, low: float | None = None, strict: bool = False) -> float:
        self.check_type(value, NUMBER, path)
        if low is not None and (value <= low if strict else value < low):
            bound = f"> {low:g}" if strict else f">= {low:g}"
            raise self.fail(f"expected a number {bound}, found {value!r}", path)
        return float(value)

    # -- sections ---------------------------------------------------------------

    def spec(self) -> Spec:
        top = self.doc.data
        if top is None:
            raise SpecError("found an empty spec; expected a mapping with keys name, variables, "
                            "modes, initial, transitions", where=self.doc.source)
        top = self.section(top, "", _TOP, ("name", "variables", "modes", "initial", "transitions"))
        version = top.get("hybridctl", FORMAT_VERSION)
        if version != FORMAT_VERSION:
            raise self.fail(f"unsupported format version: found {version!r}, expected {FORMAT_VERSION}",
                            "hybridctl")
        self.build_variables(top["variables"])
        parameters = self.build_parameters(top.get("parameters", {}))
        automaton = self.automaton(top, "", top["name"], supervisor=True)
        planner = None
        if "planner" in top:
            raw = self.section(top["planner"], "planner", _PLANNER, ("modes", "initial", "transitions"))
            planner = self.automaton(raw, "planner", raw.get("name", "planner"), supervisor=False)
        self.simulation_ranges(top.get("simulation", {}))
        return Spec(name=top["name"], source=self.doc.source,
                    variables=MappingProxyType(self.variables), parameters=MappingProxyType(parameters),
                    automaton=automaton, planner=planner, robot=top.get("robot", {}),
                    simulation=top.get("simulation", {}), description=top.get("description", "").strip(),
                    lines=MappingProxyType(dict(self.doc.lines)))

    def simulation_ranges(self, raw: Any) -> None:
        """Numbers of the ``simulation`` section that size the work lie in :data:`SIMULATION_RANGES`.

        Types, signs and the remaining keys are checked where they are used (the
        simulator, the verifier: "must be a positive number"); a positive number out of
        range here would make them run away.
        """
        if not isinstance(raw, dict):
            return
        for key in ("plant", "trajectory"):       # names: looked up in tables downstream
            if key in raw:
                self.check_type(raw[key], str, f"simulation.{key}")
        for key, (low, high, unit) in SIMULATION_RANGES.items():
            value = raw.get(key)
            if isinstance(value, NUMBER) and not isinstance(value, bool) and value > 0 \
                    and not low <= value <= high:
                raise self.fail(f"{key} out of range: found {value:g} {unit}, expected a value in "
                                f"[{low:g}, {high:g}] {unit}", f"simulation.{key}")

    def build_variables(self, raw: dict[str, Any]) -> None:
        if not raw:
            raise self.fail("found no variables; expected at least one (guards need them)", "variables")
        for name, entry in raw.items():
            path = f"variables.{name}"
            self.identifier(name, path, "variable")
            entry = self.section(entry, path, _VARIABLE, ("unit", "range"))
            bounds = entry["range"]
            if len(bounds) != 2:
                raise self.fail(f"expected [low, high], found {len(bounds)} entries", f"{path}.range")
            low = self.number(bounds[0], f"{path}.range[0]")
            high = self.number(bounds[1], f"{path}.range[1]")
            if not low < high:
                raise self.fail(f"empty range: found low {low:g} and high {high:g}; expected low below high",
                                f"{path}.range")
            self.variables[name] = Variable(name, entry["unit"], low, high, entry.get("description", ""))

    def build_parameters(self, raw: dict[str, Any]) -> dict[str, Parameter]:
        values: dict[str, tuple[float | str, str]] = {}
        meta: dict[str, dict[str, Any]] = {}
        for name, entry in raw.items():
            path = f"parameters.{name}"
            self.identifier(name, path, "parameter")
            if name in self.variables:
                raise self.fail(f"found {name!r} as both a variable and a parameter; expected distinct names", path)
            if isinstance(entry, dict):
                meta[name] = self.section(entry, path, _PARAMETER, ("value",))
                values[name] = (entry["value"], f"{path}.value")
            else:
                meta[name] = {"value": self.check_type(entry, _PARAMETER["value"], path)}
                values[name] = (entry, path)
        self.constants = resolve_parameters(values, locate=self.where)
        for name, value in self.constants.items():
            if not abs(value) <= MAX_PARAMETER:
                raise self.fail(f"parameter {name!r} out of range: found {value:g}, expected a value in "
                                f"[{-MAX_PARAMETER:g}, {MAX_PARAMETER:g}]", values[name][1])
        return {name: Parameter(name, str(meta[name]["value"]), self.constants[name],
                                meta[name].get("unit", ""), meta[name].get("description", ""))
                for name in raw}

    def automaton(self, raw: dict[str, Any], prefix: str, name: str, *, supervisor: bool) -> HybridAutomaton:
        def at(key: str) -> str:
            return f"{prefix}.{key}" if prefix else key

        if not raw["modes"]:
            raise self.fail("found no modes; expected at least one", at("modes"))
        supermodes, member_of = self.build_supermodes(raw.get("supermodes", {}), raw["modes"], at)
        modes = {mode: self.mode(mode, entry, at(f"modes.{mode}"), member_of.get(mode), supervisor)
                 for mode, entry in raw["modes"].items()}
        initial = raw["initial"]
        if initial not in modes:
            raise self.fail(f"found initial mode {initial!r}, not a mode{did_you_mean(initial, modes)}; "
                            f"expected one of {', '.join(modes)}", at("initial"))
        transitions = tuple(self.transition(i, entry, at(f"transitions[{i}]"), modes)
                            for i, entry in enumerate(raw["transitions"]))
        return HybridAutomaton(name=name, modes=MappingProxyType(modes), transitions=transitions,
                               initial=initial, supermodes=MappingProxyType(supermodes),
                               description=str(raw.get("description", "")).strip())

    def build_supermodes(self, raw: dict[str, Any], modes: dict[str, Any], at: Any
                         ) -> tuple[dict[str, tuple[str, ...]], dict[str, str]]:
        member_of: dict[str, str] = {}
        out: dict[str, tuple[str, ...]] = {}
        for group, members in raw.items():
            path = at(f"supermodes.{group}")
            if group in modes:
                raise self.fail(f"found supermode {group!r} with the name of a mode; expected a name of its own", path)
            self.check_type(members, list, path)
            for i, member in enumerate(members):
                self.check_type(member, str, f"{path}[{i}]")
                if member not in modes:
                    raise self.fail(f"unknown mode {member!r} in supermode {group!r}"
                                    f"{did_you_mean(member, modes)}; expected one of {', '.join(modes)}",
                                    f"{path}[{i}]")
                if member in member_of:
                    raise self.fail(f"found mode {member!r} in two supermodes: {member_of[member]!r} "
                                    f"and {group!r}; expected one supermode per mode", f"{path}[{i}]")
                member_of[member] = group
            out[group] = tuple(members)
        return out, member_of

    def mode(self, name: str, raw: Any, path: str, supermode: str | None, supervisor: bool) -> Mode:
        if not name:
            raise self.fail("found an empty mode name; expected an identifier", path)
        keys = _MODE if supervisor else _PLANNER_MODE
        raw = self.section(raw if raw is not None else {}, path, keys,
                           ("controller",) if supervisor else ())
        invariant = None
        if "invariant" in raw:
            invariant = compile_guard(raw["invariant"], where=self.where(f"{path}.invariant"),
                                      variables=self.variables, constants=self.constants)
        return Mode(name=name, description=str(raw.get("description", "")).strip(), supermode=supermode,
                    controller=raw.get("controller"),
                    design=self.design(raw["design"], f"{path}.design") if "design" in raw else None,
                    settings=MappingProxyType(raw.get("settings", {})), invariant=invariant,
                    min_dwell=self.number(raw.get("min_dwell", 0.0), f"{path}.min_dwell", low=0.0),
                    where=self.where(path))

    def design(self, raw: dict[str, Any], path: str) -> Design:
        raw = self.section(raw, path, _DESIGN, ("axes", "method"))
        model = raw.get("model", MODELS[0])
        if model not in MODELS:
            raise self.fail(f"unknown error model {model!r}{did_you_mean(model, MODELS)}; "
                            f"expected one of {', '.join(MODELS)}", f"{path}.model")
        if raw["method"] not in METHODS:
            raise self.fail(f"unknown design method {raw['method']!r}{did_you_mean(raw['method'], METHODS)}; "
                            f"expected one of {', '.join(METHODS)}", f"{path}.method")
        axes = raw["axes"]
        for i, axis in enumerate(axes):
            self.check_type(axis, str, f"{path}.axes[{i}]")
        if not axes or len(set(axes)) != len(axes):
            raise self.fail(f"expected distinct axis names, found {axes}", f"{path}.axes")
        poles = None
        if "poles" in raw:
            poles = tuple(self.pole(p, f"{path}.poles[{i}]") for i, p in enumerate(raw["poles"]))
        weights = {key: tuple(self.number(w, f"{path}.{key}[{i}]") for i, w in enumerate(raw[key]))
                   for key in ("q", "r") if key in raw}
        return Design(axes=tuple(axes), method=raw["method"], poles=poles, model=model,
                      where=self.where(path), **weights)

    def pole(self, value: Any, path: str) -> complex:
        if isinstance(value, list):
            if len(value) != 2:
                raise self.fail(f"found a complex pole of {len(value)} entries; expected [real, imaginary]", path)
            return complex(self.number(value[0], f"{path}[0]"), self.number(value[1], f"{path}[1]"))
        return complex(self.number(value, path))

    def transition(self, index: int, raw: Any, path: str, modes: Mapping[str, Mode]) -> Transition:
        raw = self.section(raw, path, _TRANSITION, ("source", "target"))
        for end in ("source", "target"):
            if raw[end] not in modes:
                raise self.fail(f"unknown {end} mode {raw[end]!r}{did_you_mean(raw[end], modes)}; "
                                f"expected one of {', '.join(modes)}", f"{path}.{end}")
        priority = raw.get("priority", 1)
        if priority < 1:
            raise self.fail(f"found priority {priority}; expected 1 or more (1 is tried first)",
                            f"{path}.priority")
        event = raw.get("event")
        if event is not None:
            self.identifier(event, f"{path}.event", "event")
        hysteresis = self.hysteresis(raw.get("hysteresis", 0.0), f"{path}.hysteresis")
        guard = None
        if "guard" in raw:
            guard = compile_guard(raw["guard"], where=self.where(f"{path}.guard"),
                                  variables=self.variables, constants=self.constants,
                                  hysteresis=hysteresis)
        elif hysteresis:
            raise self.fail("found hysteresis without a guard; expected a guard for it to tighten",
                            f"{path}.hysteresis")
        return Transition(index=index, source=raw["source"], target=raw["target"], guard=guard,
                          priority=priority, event=event, where=self.where(path))

    def hysteresis(self, raw: Any, path: str) -> float | Mapping[str, float]:
        if not isinstance(raw, dict):
            return self.number(raw, path, low=0.0)
        units = {v.unit for v in self.variables.values()}
        out = {}
        for unit, amount in raw.items():
            if unit not in units:
                raise self.fail(f"found unit {unit!r}, which no variable has{did_you_mean(unit, units)}; "
                                f"expected one of {', '.join(sorted(units))}", f"{path}.{unit}")
            out[unit] = self.number(amount, f"{path}.{unit}", low=0.0)
        return MappingProxyType(out)
