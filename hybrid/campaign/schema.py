"""The campaign file: loading and checking it into a frozen :class:`Campaign`.

::

    hybridctl_campaign: 1
    name: margins
    spec: default                 # a spec file (relative to this file) or default: the embedded spec
    trajectories: [default, straight, ../plans/survey.yaml]   # embedded names or files
    plant: kinematic              # optional; default simulation.plant of the spec
    duration: 40.0                # optional upper bound of simulated time (s)
    runs: 4                       # runs per level and trajectory
    seed: 2026                    # master seed
    sweep: product                # product (every grid combination) or separate (one grid at a time)
    confidence: 0.95              # of the success rate's Clopper-Pearson interval
    worst: 5                      # worst runs listed in the summary
    perturbations:
      realism.mass_mismatch: {grid: [0.0, 0.2, 0.4]}      # listed mildest first
      realism.slip: {uniform: [0.0, 0.05]}
      realism.sensor_noise.position: {normal: {mean: 0.0, std: 0.01, clip: [0.0, 0.05]}}
    corners:                      # explicit extra levels
      - {realism.mass_mismatch: 0.5, limits.steering_rate: 1.0}

A *level* is one assignment of the grid options (the product of the grids, or
with ``sweep: separate`` each grid value alone, the other grid options at the
spec's values) or one corner; each level runs ``runs`` times on each
trajectory, every run with the random options drawn from its own stream.
The options and their ranges are those of :mod:`hybrid.campaign.targets`.
Every error is a located :class:`~hybrid.errors.CampaignError`.
``specs/campaign.schema.json`` describes the same format for editors.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from automata.errors import HybridctlError
from automata.loader import SIMULATION_RANGES
from automata.model import Located
from hybrid.campaign.sampling import Distribution
from hybrid.errors import CampaignError
from hybrid.plant.models import PLANTS, is_plant

__all__ = ["Distribution", "Campaign", "load_campaign", "FORMAT_VERSION"]

FORMAT_VERSION = 1
_KEYS = ("hybridctl_campaign", "name", "description", "spec", "trajectories", "plant", "duration", "runs",
         "seed", "sweep", "confidence", "worst", "perturbations", "corners")
_KINDS = ("grid", "uniform", "normal")
_SWEEPS = ("product", "separate")

#: Upper bound of runs in one campaign (levels x trajectories x runs).
MAX_RUNS = 1_000_000


@dataclass(frozen=True)
class Campaign(Located):
    """A loaded, checked campaign file (frozen).

    Parameters
    ----------
    name, source, description : str
    spec : str
        Spec file path.
    trajectories : tuple of str
        Trajectory file paths (embedded names resolved).
    labels : tuple of str
        The trajectories as written (names or paths), for rows and messages.
    plant : str or None
    duration : float or None
    runs, seed, worst : int
    sweep : str
    confidence : float
    perturbations : tuple of Distribution
        In file order.
    corners : tuple of dict
        Explicit levels (plain dicts: a campaign is pickled to the workers).
    text : str
        The file's text (shipped to workers; the fingerprint of a resume).
    lines : mapping of str to int
        YAML path to line, for :meth:`where`.
    """

    name: str
    source: str
    spec: str
    trajectories: tuple[str, ...]
    labels: tuple[str, ...]
    plant: str | None
    duration: float | None
    runs: int
    seed: int
    sweep: str
    confidence: float
    worst: int
    perturbations: tuple[Distribution, ...]
    corners: tuple[dict[str, float], ...] = ()
    description: str = ""
    text: str = field(default="", repr=False)
    lines: Mapping[str, int] = field(default_factory=dict, repr=False, compare=False)

    @property
    def grids(self) -> tuple[Distribution, ...]:
        """The grid options, in file order."""
        return tuple(d for d in self.perturbations if d.kind == "grid")

    @property
    def randoms(self) -> tuple[Distribution, ...]:
        """The sampled options (uniform, normal), in file order: the order of the draws."""
        return tuple(d for d in self.perturbations if d.kind != "grid")

    @property
    def parameters(self) -> tuple[str, ...]:
        """Every option a run may set: perturbations, then the corners' other options."""
        names = [d.name for d in self.perturbations]
        for corner in self.corners:
            names += [n for n in corner if n not in names]
        return tuple(names)

    @property
    def levels(self) -> tuple[dict[str, float], ...]:
        """The fixed assignments of the campaign (see the module notes); ``({},)`` without any."""
        grids = self.grids
        if self.sweep == "separate":
            out = [{d.name: v} for d in grids for v in d.values]
        elif grids:
            out = [dict(zip([d.name for d in grids], combo)) for combo in itertools.product(*(d.values for d in grids))]
        else:
            out = []
        out += [dict(c) for c in self.corners]
        return tuple(out or [{}])

    @property
    def level_count(self) -> int:
        """``len(levels)``, counted without building them (a product of grids can be vast)."""
        grids = [len(d.values) for d in self.grids]
        if self.sweep == "separate":
            count = sum(grids)
        else:
            count = math.prod(grids) if grids else 0
        return max(1, count + len(self.corners))

    @property
    def total(self) -> int:
        """Number of runs: trajectories x levels x runs."""
        return len(self.trajectories) * self.level_count * self.runs

    @property
    def fingerprint(self) -> str:
        """A digest of the file's text: a resumed campaign must be the same file."""
        return hashlib.sha256(self.text.encode("utf-8")).hexdigest()[:16]


def load_campaign(path: str | Path, *, text: str | None = None, default_spec: Path | None = None,
                  embedded: Mapping[str, Path] | None = None) -> Campaign:
    """Load and check a campaign file.

    Parameters
    ----------
    path : str or Path
        The file; relative ``spec`` and trajectory paths are read from its folder.
    text : str, optional
        The file's text (not read from ``path`` then).
    default_spec : Path, optional
        The spec ``spec: default`` names (the CLI passes the embedded one); without
        it a campaign must name a spec file.
    embedded : mapping of str to Path, optional
        Trajectory names a campaign may use instead of files (the CLI passes the
        embedded trajectories).

    Returns
    -------
    Campaign

    Raises
    ------
    CampaignError
        Located ``file:line: yaml.path``: malformed YAML, unknown keys or options,
        values of the wrong type or outside an option's range, missing files.
    """
    from automata.yamlsafe import load_yaml, read_file

    source = str(path)
    try:
        text = read_file(path, what="campaign") if text is None else text
        doc = load_yaml(text, source=source)
    except HybridctlError as exc:
        raise CampaignError(exc.message, where=exc.where) from None
    return _Reader(doc, Path(path).parent, text, default_spec, dict(embedded or {})).campaign()


class _Reader:
    def __init__(self, doc, folder: Path, text: str, default_spec: Path | None, embedded: dict) -> None:
        self.doc, self.folder, self.text = doc, folder, text
        self.default_spec, self.embedded = default_spec, embedded

    def fail(self, message: str, path: str) -> CampaignError:
        return CampaignError(message, where=self.doc.where(path) if path else self.doc.source)

    def number(self, value: Any, path: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(f"expected a number, found {value!r}", path)
        return float(value)

    def integer(self, value: Any, path: str, low: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise self.fail(f"expected an integer of at least {low}, found {value!r}", path)
        return value

    def campaign(self) -> Campaign:
        from hybrid.robot.settings import suggest

        top = self.doc.data
        if not isinstance(top, dict):
            raise self.fail(f"expected a mapping of campaign keys, found {type(top).__name__}", "")
        for key in top:
            if key not in _KEYS:
                raise self.fail(f"unknown key {key!r}{suggest(key, _KEYS)}; expected one of: {', '.join(_KEYS)}",
                                str(key))
        for key in ("hybridctl_campaign", "trajectories", "seed"):
            if key not in top:
                raise self.fail(f"missing key {key!r}: found the keys {', '.join(map(str, top)) or 'none'}; expected "
                                "hybridctl_campaign, trajectories and seed", "")
        if top["hybridctl_campaign"] != FORMAT_VERSION:
            raise self.fail(f"expected format version {FORMAT_VERSION}, found {top['hybridctl_campaign']!r}",
                            "hybridctl_campaign")
        spec_path, spec = self.spec(top.get("spec", "default"))
        labels, paths = self.trajectories(top["trajectories"])
        plant = top.get("plant")
        if plant is not None and not is_plant(plant):
            raise self.fail(f"unknown plant {plant!r}; expected one of {list(PLANTS)}", "plant")
        duration = None
        if "duration" in top:
            duration = self.number(top["duration"], "duration")
            low, high, _ = SIMULATION_RANGES["duration"]
            if not low <= duration <= high:
                raise self.fail(f"duration out of range: found {duration:g} s, expected a value in "
                                f"[{low:g}, {high:g}] s", "duration")
        sweep = top.get("sweep", "product")
        if sweep not in _SWEEPS:
            raise self.fail(f"unknown sweep {sweep!r}; expected one of {list(_SWEEPS)}", "sweep")
        confidence = self.number(top.get("confidence", 0.95), "confidence")
        if not 0.0 < confidence < 1.0:
            raise self.fail(f"expected a number between 0 and 1 (exclusive), found {confidence!r}", "confidence")
        perturbations = self.perturbations(top.get("perturbations") or {}, spec)
        corners = self.corners(top.get("corners") or [], spec, {d.name for d in perturbations if d.kind != "grid"})
        name = top.get("name", Path(self.doc.source).stem)
        if not isinstance(name, str) or not name:
            raise self.fail(f"expected a non-empty string, found {name!r}", "name")
        out = Campaign(name=name, source=self.doc.source, spec=spec_path, trajectories=paths, labels=labels,
                       plant=plant, duration=duration, runs=self.integer(top.get("runs", 1), "runs", 1),
                       seed=self.integer(top["seed"], "seed", 0), sweep=sweep, confidence=confidence,
                       worst=self.integer(top.get("worst", 5), "worst", 0), perturbations=perturbations,
                       corners=corners, description=str(top.get("description", "")), text=self.text,
                       lines=self.doc.lines)
        if out.total > MAX_RUNS:
            raise self.fail(f"found a campaign of {out.total} runs; the limit is {MAX_RUNS}", "runs")
        return out

    def path(self, value: str) -> Path:
        path = Path(value)
        return path if path.is_absolute() else self.folder / path

    def spec(self, value: Any):
        from automata import load_spec

        if not isinstance(value, str) or not value:
            raise self.fail(f"expected a spec file or 'default', found {value!r}", "spec")
        if value != "default":
            path = self.path(value)
        elif self.default_spec is None:
            raise self.fail("found 'default', but no default spec here; expected a spec file", "spec")
        else:
            path = self.default_spec
        if not path.is_file():
            raise self.fail(f"no such spec file {str(path)!r}: found nothing there; expected an existing file", "spec")
        try:
            spec = load_spec(path)
        except HybridctlError as exc:
            raise self.fail(f"the spec is invalid: {exc}", "spec") from None
        return str(path), spec

    def trajectories(self, value: Any) -> tuple[tuple[str, ...], tuple[str, ...]]:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not value:
            raise self.fail(f"expected a non-empty list of trajectory files or names, found {value!r}",
                            "trajectories")
        known = self.embedded
        paths = []
        for k, item in enumerate(value):
            where = f"trajectories[{k}]"
            if not isinstance(item, str) or not item:
                raise self.fail(f"expected a trajectory file or name, found {item!r}", where)
            if item in known and not item.endswith((".yaml", ".yml")):
                paths.append(str(known[item]))
                continue
            path = self.path(item)
            if not path.is_file():
                raise self.fail(f"no such trajectory file, and no embedded trajectory {item!r}: found "
                                f"neither; expected a file or one of {sorted(known)}", where)
            paths.append(str(path))
        if len(set(value)) != len(value):
            raise self.fail("found a trajectory listed twice; expected each once", "trajectories")
        return tuple(value), tuple(paths)

    def option(self, name: Any, spec, path: str):
        from hybrid.campaign.targets import TARGETS, target
        from hybrid.robot.settings import suggest

        found = target(name, spec) if isinstance(name, str) else None
        if found is None:
            raise self.fail(f"unknown option {name!r}{suggest(name, TARGETS)}; expected one of: "
                            f"{', '.join(TARGETS)}, modes.<mode>.settings.<key>, modes.<mode>.min_dwell", path)
        return found

    def admitted(self, option, value: float, path: str) -> float:
        if not option.admits(value):
            raise self.fail(f"found {value!r}; expected a value of {option.name} in {option.describe()}", path)
        return value

    def perturbations(self, raw: Any, spec) -> tuple[Distribution, ...]:
        if not isinstance(raw, dict):
            raise self.fail(f"expected a mapping of option to distribution, found {type(raw).__name__}",
                            "perturbations")
        out = []
        for name, body in raw.items():
            path = f"perturbations.{name}"
            option = self.option(name, spec, path)
            if not isinstance(body, dict) or len(body) != 1 or next(iter(body)) not in _KINDS:
                raise self.fail(f"expected one of {{grid: [...]}}, {{uniform: [low, high]}}, "
                                f"{{normal: {{mean, std, clip}}}}, found {body!r}", path)
            kind, arg = next(iter(body.items()))
            path = f"{path}.{kind}"
            if kind == "grid":
                if not isinstance(arg, list) or not arg:
                    raise self.fail(f"expected a non-empty list of values, found {arg!r}", path)
                values = tuple(self.admitted(option, self.number(v, f"{path}[{k}]"), f"{path}[{k}]")
                               for k, v in enumerate(arg))
                if len(set(values)) != len(values):
                    raise self.fail("found a grid value listed twice; expected each once", path)
                out.append(Distribution(name, kind, values=values))
            elif kind == "uniform":
                low, high = self.pair(arg, path, option)
                out.append(Distribution(name, kind, low=low, high=high))
            else:
                out.append(self.normal(name, arg, path, option))
        return tuple(out)

    def pair(self, arg: Any, path: str, option) -> tuple[float, float]:
        if not isinstance(arg, list) or len(arg) != 2:
            raise self.fail(f"expected [low, high], found {arg!r}", path)
        low, high = (self.admitted(option, self.number(v, f"{path}[{k}]"), f"{path}[{k}]") for k, v in enumerate(arg))
        if not low <= high:
            raise self.fail(f"expected low <= high, found [{low!r}, {high!r}]", path)
        return low, high

    def normal(self, name: str, arg: Any, path: str, option) -> Distribution:
        if not isinstance(arg, dict) or set(arg) - {"mean", "std", "clip"} or not {"mean", "std"} <= set(arg):
            raise self.fail(f"expected {{mean: m, std: s}} with an optional clip: [low, high], found {arg!r}", path)
        mean = self.number(arg["mean"], f"{path}.mean")
        std = self.number(arg["std"], f"{path}.std")
        if std < 0:
            raise self.fail(f"expected a non-negative number, found {std!r}", f"{path}.std")
        if "clip" in arg:
            low, high = self.pair(arg["clip"], f"{path}.clip", option)
        elif math.isfinite(option.low) or math.isfinite(option.high):
            raise self.fail(f"a normal distribution of {name}: found no clip; expected clip: [low, high] inside "
                            f"its range {option.describe()}", path)
        else:
            low, high = -math.inf, math.inf
        if not low <= mean <= high:
            raise self.fail(f"found the mean {mean!r}; expected it inside the clip [{low!r}, {high!r}]", f"{path}.mean")
        return Distribution(name, "normal", low=low, high=high, mean=mean, std=std)

    def corners(self, raw: Any, spec, sampled: set[str]) -> tuple[dict[str, float], ...]:
        if not isinstance(raw, list):
            raise self.fail(f"expected a list of {{option: value}} mappings, found {type(raw).__name__}", "corners")
        out = []
        for k, corner in enumerate(raw):
            path = f"corners[{k}]"
            if not isinstance(corner, dict) or not corner:
                raise self.fail(f"expected a non-empty mapping of option to value, found {corner!r}", path)
            values = {}
            for name, value in corner.items():
                option = self.option(name, spec, f"{path}.{name}")
                if name in sampled:
                    raise self.fail(f"found {name} fixed in a corner, but it is sampled (uniform or normal); expected "
                                    "only grid or unswept options in corners",
                                    f"{path}.{name}")
                values[name] = self.admitted(option, self.number(value, f"{path}.{name}"), f"{path}.{name}")
            out.append(values)
        return tuple(out)

