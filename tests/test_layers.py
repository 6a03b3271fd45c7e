"""The import direction of the README, enforced on every import (module level and inside functions).

Packages: ``automata`` <- ``hybrid`` <- ``verify`` <- ``hybridctl``; no package imports one to its
right. Inside ``hybrid`` the units are layered (:data:`LAYERS`): a unit imports only units of a
lower layer (and ``automata``), never a sibling or anything above it. ``verify`` executes the
runtime's core (:data:`CORE`, everything below the outputs) and never ``hybrid.sim`` (recording,
result files, figures) or ``hybrid.campaign``. And no two modules import each other, directly or
through others, at module level or inside functions.
"""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("automata", "hybrid", "verify", "hybridctl")

#: package -> packages it must never import
FORBIDDEN = {
    "automata": ("hybrid", "verify", "hybridctl"),
    "hybrid": ("verify", "hybridctl"),
    "verify": ("hybridctl",),
}

#: the units of ``hybrid``, lowest first; each may import only units of earlier layers
LAYERS = (
    ("hybrid.errors", "hybrid.records"),
    ("hybrid.robot",),
    ("hybrid.plan",),
    ("hybrid.control", "hybrid.plant", "hybrid.outcome"),
    ("hybrid.settings",),
    ("hybrid.actuation", "hybrid.inputs"),
    ("hybrid.supervisor",),
    ("hybrid.loop",),
    ("hybrid.sim",),
    ("hybrid.campaign",),
)
#: what ``verify`` may use of ``hybrid``: the computational core, not its outputs
CORE = tuple(unit for layer in LAYERS[:LAYERS.index(("hybrid.loop",)) + 1] for unit in layer)


def _module(path: Path, root: Path) -> str:
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _typing_only(tree: ast.AST) -> set[int]:
    """Ids of the nodes inside ``if TYPE_CHECKING:`` blocks: never executed, no import at run time."""
    out: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            out.update(id(inner) for stmt in node.body for inner in ast.walk(stmt))
    return out


def _imports(path: Path, *, typing: bool = False) -> list[tuple[int, str]]:
    """``(line, name)`` of every import executed at run time, at module level or inside functions
    (``typing``: also those only type checkers read)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    skip = set() if typing else _typing_only(tree)
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out.extend((node.lineno, alias.name) for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.append((node.lineno, node.module))
            out.extend((node.lineno, f"{node.module}.{alias.name}") for alias in node.names)
    return out


def _unit(module: str) -> str | None:
    """The layer unit of a ``hybrid`` module (None for the package itself)."""
    parts = module.split(".")
    return ".".join(parts[:2]) if parts[0] == "hybrid" and len(parts) > 1 else None


def _rank(unit: str | None) -> int | None:
    return next((k for k, layer in enumerate(LAYERS) if unit in layer), None)


def _project_imports(root: Path, *, typing: bool = False):
    """``(module, line, imported name)`` of every import of a project package."""
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            module = _module(path, root)
            for line, name in _imports(path, typing=typing):
                if name.split(".")[0] in PACKAGES:
                    yield module, path.relative_to(root), line, name


def _known_modules(root: Path) -> set[str]:
    return {_module(p, root) for package in PACKAGES for p in (root / package).rglob("*.py")}


def _target(name: str, known: set[str]) -> str | None:
    """The project module an imported name lives in (``a.b.c`` -> ``a.b`` when ``c`` is an attribute)."""
    while name and name not in known:
        name = name.rpartition(".")[0]
    return name or None


def _hits(root: Path) -> list[str]:
    bad = []
    for module, path, line, name in _project_imports(root):
        package = module.split(".")[0]
        if any(name == f or name.startswith(f + ".") for f in FORBIDDEN.get(package, ())):
            bad.append(f"{path}:{line}: {package} imports {name}")
        unit, used = _unit(module), _unit(name)
        if package == "verify" and used is not None and used not in CORE:
            bad.append(f"{path}:{line}: verify imports {name}, outside the runtime's core")
        if package == "hybrid" and unit and used and unit != used:
            mine, theirs = _rank(unit), _rank(used)
            if mine is None or theirs is None:
                bad.append(f"{path}:{line}: {unit if mine is None else used} is in no layer of LAYERS")
            elif theirs >= mine:
                bad.append(f"{path}:{line}: {unit} (layer {mine}) imports {name} (layer {theirs})")
    return sorted(set(bad))


def _cycles(root: Path, *, typing: bool = False) -> list[list[str]]:
    known = _known_modules(root)
    graph = nx.DiGraph()
    for module, _, _, name in _project_imports(root, typing=typing):
        target = _target(name, known)
        if target and target != module and not module.startswith(target + "."):
            graph.add_edge(module, target)
    return [sorted(c) for c in nx.simple_cycles(graph)]


def test_layer_rules_hold():
    assert _hits(ROOT) == []


def test_every_hybrid_unit_has_a_layer():
    units = {_unit(_module(p, ROOT)) for p in (ROOT / "hybrid").rglob("*.py")} - {None}
    assert sorted(u for u in units if _rank(u) is None) == []


def test_no_import_circles():
    assert _cycles(ROOT) == []


def test_no_circles_even_through_type_annotations():
    """A typing-only import costs nothing at run time, but a circle through it still ties two concepts."""
    assert _cycles(ROOT, typing=True) == []


def _plant(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    for package in PACKAGES:
        (root / package).mkdir(exist_ok=True)


@pytest.mark.parametrize("files, expected", [
    ({"verify/leak.py": "def f():\n    from hybrid.sim.simulator import simulate\n"},
     "verify/leak.py:2: verify imports hybrid.sim.simulator, outside the runtime's core"),
    ({"hybrid/robot/up.py": "from hybrid.control import law\n"},
     "hybrid/robot/up.py:1: hybrid.robot (layer 1) imports hybrid.control (layer 3)"),
    ({"hybrid/plan/up.py": "import hybrid.control.law\n"},
     "hybrid/plan/up.py:1: hybrid.plan (layer 2) imports hybrid.control.law (layer 3)"),
    ({"hybrid/plant/side.py": "from hybrid.control.law import ControlOutput\n"},
     "hybrid/plant/side.py:1: hybrid.plant (layer 3) imports hybrid.control.law (layer 3)"),
    ({"automata/up.py": "def f():\n    import verify\n"}, "automata/up.py:2: automata imports verify"),
])
def test_the_rules_find_a_planted_import(tmp_path, files, expected):
    """The scan is real: each kind of forbidden import is reported, inside functions too."""
    _plant(tmp_path, files)
    assert expected in _hits(tmp_path)


def test_typing_only_imports_are_not_run_time_imports(tmp_path):
    _plant(tmp_path, {"verify/a.py": "from typing import TYPE_CHECKING\n"
                                     "if TYPE_CHECKING:\n    from verify.b import g\n",
                      "verify/b.py": "from verify import a\n"})
    assert _cycles(tmp_path) == []
    assert _cycles(tmp_path, typing=True) == [["verify.a", "verify.b"]]


def test_the_circle_scan_finds_a_planted_circle(tmp_path):
    _plant(tmp_path, {"verify/a.py": "def f():\n    from verify.b import g\n",
                      "verify/b.py": "from verify import a\n"})
    assert _cycles(tmp_path) == [["verify.a", "verify.b"]]
