"""The compiled tick path (setup.py, ``[tool.hybridctl.compiled]``): the installed build runs the loop
bit for bit as the sources do.

The suite itself imports the source tree. The installed package (``pip install .``) has the tick path
compiled by Cython from the same sources; a child interpreter in isolated mode (``-I``: no current
directory, no ``PYTHONPATH``) imports that installed package, and every shipped trace it simulates
must have the stored digest (``tests/data/trace_digests.json``, the interpreted loop's), and every
compiled kernel of a generated function (automata/kernels.py) must give its Python function's
results bit for bit (``tools/kernels.py`` ``compare``). Where no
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
names, tools, tool = json.loads(sys.argv[1]), sys.argv[2], sys.argv[3]
origins = {}
for name in names:
    try:
        origins[name] = importlib.util.find_spec(name).origin
    except ModuleNotFoundError:
        origins[name] = None
compiled = {n: bool(o) and o.endswith(tuple(importlib.machinery.EXTENSION_SUFFIXES)) for n, o in origins.items()}
found = {"origins": origins, "compiled": compiled}
if all(compiled.values()):          # each in a process of its own: the loops cache what they generate
    spec = importlib.util.spec_from_file_location(tool, f"{tools}/{tool}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    found[tool] = module.digests() if tool == "trace_digests" else module.compare()
print(json.dumps(found))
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


def _probe(tmp_path, tool: str) -> dict:
    """What the installed build's child reports (PROBE) with ``tool``'s check; skips where no compiled
    build is installed unless ``HYBRIDCTL_REQUIRE_COMPILED`` is set."""
    names = [source[:-3].replace("/", ".") for source in tick_path()] + ["automata._kernels"]
    done = subprocess.run([sys.executable, "-I", "-c", PROBE, json.dumps(names), str(ROOT / "tools"), tool],
                          cwd=tmp_path, env=_env(), capture_output=True, text=True, timeout=600)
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
    return found


def _env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if not k.startswith("COV_CORE")}


def test_the_installed_build_runs_the_traces_bit_for_bit(tmp_path):
    found = _probe(tmp_path, "trace_digests")
    stored = json.loads((ROOT / "tests" / "data" / "trace_digests.json").read_text())
    assert found["trace_digests"] == stored
    version = subprocess.run([sys.executable, "-I", "-m", "hybridctl", "--version"], cwd=tmp_path, env=_env(),
                             capture_output=True, text=True, timeout=60)
    assert version.stdout.endswith("(tick path compiled)\n"), version.stdout


def test_every_compiled_kernel_gives_its_python_function_s_results(tmp_path):
    # every kernel the loops use, beside its generated Python function on the shipped runs and on edge
    # values (tools/kernels.py compare): the same results bit for bit, the same exceptions
    kernels = _probe(tmp_path, "kernels")["kernels"]
    assert not {key: k["mismatches"] for key, k in kernels.items() if k["mismatches"]}
    used = {k["name"] for k in kernels.values() if k["calls"] and k["edges"]}
    assert used >= {"hold", "law", "measure", "apply", "error_values", "form", "first", "wrap_wheel_angles",
                    "plausible"}, used
    assert sum(k["calls"] for k in kernels.values()) > 100_000


def test_the_source_tree_says_it_runs_interpreted():
    done = subprocess.run([sys.executable, "-m", "hybridctl", "--version"], cwd=ROOT, capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0 and done.stdout.startswith("hybridctl ")
    assert done.stdout.endswith("(tick path interpreted)\n"), done.stdout
