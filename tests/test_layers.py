"""The import direction of the README, enforced on every import (module level and inside functions).

* ``automata`` imports neither ``hybrid`` nor ``verify`` nor ``hybridctl``;
* ``hybrid`` never imports ``verify`` or ``hybridctl``;
* ``verify`` uses the runtime's computational core but never its outputs
  (``hybrid.simulator``: progress and recording, ``hybrid.result``: files,
  ``hybrid.plotting``), and never ``hybridctl``.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: package -> module prefixes it must never import
FORBIDDEN = {
    "automata": ("hybrid", "verify", "hybridctl"),
    "hybrid": ("verify", "hybridctl"),
    "verify": ("hybridctl", "hybrid.simulator", "hybrid.result", "hybrid.plotting"),
}


def _imports(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(), filename=str(path))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.extend((node.lineno, alias.name) for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.append((node.lineno, node.module))
            out.extend((node.lineno, f"{node.module}.{alias.name}") for alias in node.names)
    return out


def _hits(package: str) -> list[str]:
    bad = []
    for path in sorted((ROOT / package).rglob("*.py")):
        for line, name in _imports(path):
            if any(name == f or name.startswith(f + ".") for f in FORBIDDEN[package]):
                bad.append(f"{path.relative_to(ROOT)}:{line}: imports {name}")
    return bad


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_layer_rules_hold(package):
    assert _hits(package) == []


def test_the_rule_finds_a_planted_import(tmp_path, monkeypatch):
    """The scan is real: a forbidden import inside a function is reported."""
    pkg = tmp_path / "verify"
    pkg.mkdir()
    (pkg / "leak.py").write_text("def f():\n    from hybrid.simulator import simulate\n    return simulate\n")
    monkeypatch.setattr(__import__(__name__), "ROOT", tmp_path)
    assert _hits("verify") == ["verify/leak.py:2: imports hybrid.simulator",
                               "verify/leak.py:2: imports hybrid.simulator.simulate"]
