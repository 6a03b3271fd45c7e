"""The compiled tick path (setup.py, ``[tool.hybridctl.compiled]``): the installed build runs the loop
bit for bit as the sources do.

The suite itself imports the source tree. The installed package (``pip install .``) has the tick path
compiled by Cython from the same sources; a child interpreter in isolated mode (``-I``: no current
directory, no ``PYTHONPATH``) imports that installed package, and every shipped trace it simulates
must have the stored digest (``tests/data/trace_digests.json``, the interpreted loop's). Where no
compiled build is installed the check is skipped, unless ``HYBRIDCTL_REQUIRE_COMPILED`` is set
(``.ci/run`` sets it: there the build must have compiled every listed module).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

PROBE = """
import importlib.machinery, importlib.util, json, sys
names, tool = json.loads(sys.argv[1]), sys.argv[2]
origins = {}
for name in names:
    try:
        origins[name] = importlib.util.find_spec(name).origin
    except ModuleNotFoundError:
        origins[name] = None
compiled = {n: bool(o) and o.endswith(tuple(importlib.machinery.EXTENSION_SUFFIXES)) for n, o in origins.items()}
digests = None
if all(compiled.values()):
    spec = importlib.util.spec_from_file_location("trace_digests", tool)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    digests = module.digests()
print(json.dumps({"origins": origins, "compiled": compiled, "digests": digests}))
"""


def tick_path() -> list[str]:
    """The compiled modules' source files, as setup.py reads them."""
    with open(ROOT / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["tool"]["hybridctl"]["compiled"]["modules"]


def test_the_tick_path_names_modules_of_the_packages():
    sources = tick_path()
    assert len(sources) == len(set(sources))
    for source in sources:
        assert (ROOT / source).is_file(), source
        assert source.split("/")[0] in ("hybrid", "verify") and source.endswith(".py"), source
        assert not source.endswith("__init__.py"), source
    # the modules of every control tick, at least (the loop, supervisor, plants, reference, recorder)
    for core in ("hybrid/loop.py", "hybrid/supervisor.py", "hybrid/plant/models.py", "hybrid/robot/dynamics.py",
                 "hybrid/plan/reference.py", "hybrid/control/measurement.py", "hybrid/sim/result.py"):
        assert core in sources


def test_the_installed_build_runs_the_traces_bit_for_bit(tmp_path):
    names = [source[:-3].replace("/", ".") for source in tick_path()]
    env = {k: v for k, v in os.environ.items() if not k.startswith("COV_CORE")}
    tool = ROOT / "tools" / "trace_digests.py"
    done = subprocess.run([sys.executable, "-I", "-c", PROBE, json.dumps(names), str(tool)],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    required = bool(os.environ.get("HYBRIDCTL_REQUIRE_COMPILED"))
    if done.returncode != 0 and "No module named 'hybrid'" in done.stderr and not required:
        pytest.skip("hybridctl is not installed in this interpreter (pip install .)")
    assert done.returncode == 0, done.stderr
    found = json.loads(done.stdout)
    missing = sorted(n for n, c in found["compiled"].items() if not c)
    if missing and not required:
        pytest.skip(f"the installed build is not compiled ({len(missing)} modules pure Python)")
    assert not missing, f"not compiled in the installed build: {missing}"
    for name, origin in found["origins"].items():          # the installed package, not this source tree's
        assert not Path(origin).is_relative_to(ROOT / name.split(".")[0]), (name, origin)
    stored = json.loads((ROOT / "tests" / "data" / "trace_digests.json").read_text())
    assert found["digests"] == stored
    version = subprocess.run([sys.executable, "-I", "-m", "hybridctl", "--version"], cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=60)
    assert version.stdout.endswith("(tick path compiled)\n"), version.stdout


def test_the_source_tree_says_it_runs_interpreted():
    done = subprocess.run([sys.executable, "-m", "hybridctl", "--version"], cwd=ROOT, capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0 and done.stdout.startswith("hybridctl ")
    assert done.stdout.endswith("(tick path interpreted)\n"), done.stdout
