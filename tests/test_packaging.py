"""Packaging: every folder of embedded files under ``specs/`` ships in the wheel, and the
package finds every embedded spec, trajectory and wheel set."""

from __future__ import annotations

import tomllib
from fnmatch import fnmatch
from pathlib import Path

import pytest

from automata.errors import HybridctlError
from hybridctl import resources

ROOT = Path(__file__).resolve().parent.parent
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
SETUPTOOLS = PROJECT["tool"]["setuptools"]


def _shipped() -> set[Path]:
    """The data files under ``specs/`` that the package configuration puts in the wheel."""
    out = set()
    for package, folder in SETUPTOOLS["package-dir"].items():
        assert package in SETUPTOOLS["packages"], package
        assert (ROOT / folder / "__init__.py").is_file(), folder
        patterns = SETUPTOOLS["package-data"].get(package, [])
        out |= {p for p in (ROOT / folder).iterdir() if any(fnmatch(p.name, pat) for pat in patterns)}
    return out


def test_every_embedded_data_file_is_packaged():
    data = {p for p in (ROOT / "specs").rglob("*") if p.suffix in (".yaml", ".json")}
    assert {p.relative_to(ROOT) for p in data - _shipped()} == set()
    assert any(p.parent.name == "wheelsets" for p in data)


def test_license_is_an_spdx_expression_and_the_backend_supports_it():
    assert PROJECT["project"]["license"] == "MIT"
    assert "setuptools>=77" in PROJECT["build-system"]["requires"]


def test_embedded_names():
    assert {"tricycle", "differential", "omnidirectional"} <= set(resources.embedded_wheelsets())
    assert resources.wheelset_path("tricycle") == ROOT / "specs" / "wheelsets" / "tricycle.yaml"
    assert "default" in resources.embedded_trajectories()
    assert resources.trajectory_path("s_curve").name == "s_curve.yaml"
    assert resources.default_spec_path().is_file()


@pytest.mark.parametrize(("lookup", "message"), [
    (resources.wheelset_path, "unicycle: found no embedded wheel set 'unicycle'; expected one of ['differential',"),
    (resources.trajectory_path, "unicycle: found no embedded trajectory 'unicycle'; expected one of ['default',"),
])
def test_unknown_embedded_names(lookup, message):
    with pytest.raises(HybridctlError) as info:
        lookup("unicycle")
    assert str(info.value).startswith(message)


def test_every_module_imports_without_the_optional_dependencies():
    """Doctest collection imports every module: none may need matplotlib, dask or jsonschema to import."""
    import subprocess
    import sys

    script = """
import importlib, pkgutil, sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("matplotlib", "dask", "distributed", "jsonschema"):
            raise ImportError("blocked " + name)
sys.meta_path.insert(0, Block())
for package in ("automata", "hybrid", "verify", "hybridctl"):
    for info in pkgutil.walk_packages(importlib.import_module(package).__path__, package + "."):
        if not info.name.endswith("__main__"):
            importlib.import_module(info.name)
            print(info.name)
"""
    root = Path(__file__).resolve().parents[1]
    done = subprocess.run([sys.executable, "-c", script], cwd=root, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    files = [p.relative_to(root).with_suffix("") for package in ("automata", "hybrid", "verify", "hybridctl")
             for p in (root / package).glob("**/*.py") if p.name != "__main__.py"]
    modules = {".".join(f.parts[:-1] if f.name == "__init__" else f.parts) for f in files}
    assert set(done.stdout.split()) == modules - {"automata", "hybrid", "verify", "hybridctl"}


def test_ci_runs_the_readme_test_command_with_coverage():
    import re

    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text(encoding="utf-8")
    install, command = re.search(r"python3 -m pip install '(\.\[test\])' && python3 -m (pytest[^\n#]*?)\s*(#|\n)",
                                 readme).group(1, 2)
    ci = (root / ".ci" / "run").read_text(encoding="utf-8")
    assert f"python -m pip install --quiet '{install}'" in ci
    assert f"python -m {command} --cov --cov-report=term\n" in ci
    extra = tomllib.loads((root / "pyproject.toml").read_text(encoding="utf-8"))["project"]["optional-dependencies"]
    assert any(dep.startswith("pytest-cov") for dep in extra["test"])
