"""A bad-input sweep of the whole command line, in process and as ``python -m hybridctl``.

Every command gets every kind of bad file where it reads one (missing, a directory, empty,
binary garbage, a YAML list, too large, unreadable), plus a spec with a bad guard, a
trajectory with a misspelled heading, output paths that cannot be written, and bad options.
Each must exit 2 with a first line ``hybridctl CMD: error: <where>...`` that names the file,
no traceback, nothing on stdout, and nothing left behind in the folder of the inputs.
"""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest

from automata.yamlsafe import MAX_BYTES
from hybridctl.cli import main

ROOT = Path(__file__).resolve().parent.parent
SPEC_TEXT = (ROOT / "specs" / "field_robot.yaml").read_text(encoding="utf-8")
STRAIGHT = str(ROOT / "specs" / "trajectories" / "straight.yaml")
GARBAGE = b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 8

# kind of bad file -> (file name, content or None for "do not create", fragment of the message)
FILES = {
    "missing": ("missing.yaml", None, "no such"),
    "directory": ("folder.yaml", "dir", "found a directory; expected a regular file"),
    "empty": ("empty.yaml", b"", "expected a mapping"),
    "garbage": ("garbage.yaml", GARBAGE, "not UTF-8 text"),
    "list": ("list.yaml", b"- 1\n- 2\n", "expected a mapping"),
    "huge": ("huge.yaml", b"# padding\n" * (MAX_BYTES // 10 + 1), f"the limit is {MAX_BYTES}"),
    "unreadable": ("unreadable.yaml", SPEC_TEXT.encode(), "Permission denied"),
    "bad guard": ("guard.yaml", SPEC_TEXT.replace('guard: "beta_spread <= parallel_tol"',
                                                  'guard: "beta_spread <= paralel_tol"').encode(),
                  "unknown name 'paralel_tol' (did you mean 'parallel_tol'?)"),
    "misspelled heading": ("heading.yaml", b"hybridctl_trajectory: 1\nwaypoints:\n  - {x: 0, y: 0}\n"
                           b"  - {x: 1, y: 0, heading: tangnet}\n",
                           "4: waypoints[1].heading: unknown heading 'tangnet'; did you mean 'tangent'?"),
    "a plain file": ("notes.txt", b"keep me\n", None),
}

# where a command reads a file: slot -> argv around the file
SLOTS = {
    "check": lambda f: ["check", f],
    "graph": lambda f: ["graph", f],
    "simulate": lambda f: ["simulate", f],
    "simulate --trajectory": lambda f: ["simulate", "--trajectory", f],
    "verify": lambda f: ["verify", f],
    "verify --spec": lambda f: ["verify", "straight", "--spec", f],
    "mobility": lambda f: ["mobility", f],
    "campaign": lambda f: ["campaign", f],
    "compare --spec": lambda f: ["compare", "--spec", f],
    "compare --trajectory": lambda f: ["compare", "--trajectory", f],
}
GENERIC = ("missing", "directory", "empty", "garbage", "list", "huge", "unreadable")


@dataclass(frozen=True)
class Case:
    """One bad command line: ``argv(folder)``; the first stderr line must read
    ``hybridctl <command>: error: <prefix>`` and contain ``fragment``."""

    id: str
    argv: object
    prefix: object
    fragment: str
    needs_unreadable: bool = False


def _file(kind: str):
    return lambda folder: str(folder / FILES[kind][0])


def _cases() -> list[Case]:
    cases = [Case(f"{slot} <{kind}>", lambda d, s=slot, k=kind: SLOTS[s](_file(k)(d)), _file(kind),
                  FILES[kind][2], kind == "unreadable")
             for slot in SLOTS for kind in GENERIC]
    cases += [Case(f"{slot} <bad guard>", lambda d, s=slot: SLOTS[s](_file("bad guard")(d)),
                   lambda d: _file("bad guard")(d) + ":", FILES["bad guard"][2])
              for slot in ("check", "graph", "simulate", "verify --spec")]
    cases += [Case(f"{slot} <misspelled heading>", lambda d, s=slot: SLOTS[s](_file("misspelled heading")(d)),
                   lambda d: _file("misspelled heading")(d) + ":", FILES["misspelled heading"][2])
              for slot in ("simulate --trajectory", "verify")]
    run = ["simulate", "--trajectory", STRAIGHT, "--duration", "0.5"]
    cases += [
        Case("simulate --out <missing parent>", lambda d: [*run, "--out", str(d / "nodir" / "out")],
             lambda d: "--out: ", "found no parent directory of the output"),
        Case("simulate --out <existing file>", lambda d: [*run, "--out", _file("a plain file")(d)],
             lambda d: "--out: ", "which is not a directory; expected a directory or a new name"),
        Case("simulate --out <directory of other files>", lambda d: [*run, "--plot", "--out", str(d)],
             lambda d: "--out: ", "that are not a simulation's output"),
        Case("compare --out <existing file>", lambda d: ["compare", "--trajectory", STRAIGHT, "--out",
                                                         _file("a plain file")(d)],
             lambda d: "--out: ", "which is not a directory; expected a directory or a new name"),
        Case("graph -o <missing parent>", lambda d: ["graph", "-o", str(d / "nodir" / "g.dot")],
             lambda d: str(d / "nodir" / "g.dot") + ": ", "cannot write here"),
        Case("verify --composition <missing parent>",
             lambda d: ["verify", "straight", "--composition", str(d / "nodir" / "c.json")],
             lambda d: "--composition: ", "found no parent directory of"),
        Case("simulate --plant <unknown>", lambda d: ["simulate", "--plant", "quantum"],
             lambda d: "argument --plant: ", "invalid choice: 'quantum'"),
        Case("verify --timeout <negative>", lambda d: ["verify", "straight", "--timeout", "-1"],
             lambda d: "argument --timeout: ", "expected a positive number of seconds"),
        Case("mobility <unknown name>", lambda d: ["mobility", "unicycle"],
             lambda d: "unicycle: ", "nor an embedded wheel set"),
    ]
    return cases


CASES = _cases()
NAMED = {case.id: case for case in CASES}


def _inputs(folder: Path) -> list[str]:
    """Write every bad file into ``folder``; return the sorted listing."""
    for name, content, _ in FILES.values():
        if content == "dir":
            (folder / name).mkdir()
        elif content is not None:
            (folder / name).write_bytes(content)
    (folder / FILES["unreadable"][0]).chmod(0)
    return sorted(p.name for p in folder.iterdir())


#: Makes ``os.open`` of one path fail as a mode-000 file does for an ordinary user: for a user who can
#: read such a file (root), in process and, as ``sitecustomize``, in the ``python -m hybridctl`` runs.
DENY_SOURCE = """
import errno
import os


def install(denied):
    real, denied = os.open, os.path.realpath(denied)

    def deny(path, flags, mode=0o777, *, dir_fd=None):
        if dir_fd is None and os.path.realpath(os.fspath(path)) == denied:
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fspath(path))
        return real(path, flags, mode, dir_fd=dir_fd)

    os.open = deny
"""


def _readable(folder: Path) -> bool:
    return os.access(folder / FILES["unreadable"][0], os.R_OK)


def _deny_in_process(folder: Path, monkeypatch) -> None:
    if _readable(folder):
        monkeypatch.setattr(os, "open", os.open)            # restored after the test
        namespace: dict = {}
        exec(DENY_SOURCE, namespace)
        namespace["install"](str(folder / FILES["unreadable"][0]))


def _check(case: Case, folder: Path, status: int, out: str, err: str) -> None:
    command = case.argv(folder)[0]
    assert status == 2, err
    assert "Traceback" not in err
    assert out == ""
    first = err.splitlines()[0]
    assert first.startswith(f"hybridctl {command}: error: {case.prefix(folder)}"), first
    assert case.fragment in first, first
    assert not (folder / "nodir").exists()


@pytest.mark.parametrize("case_id", sorted(NAMED))
def test_in_process(case_id, tmp_path, capsys, monkeypatch):
    case = NAMED[case_id]
    listing = _inputs(tmp_path)
    _deny_in_process(tmp_path, monkeypatch)
    status = main(case.argv(tmp_path))
    captured = capsys.readouterr()
    _check(case, tmp_path, status, captured.out, captured.err)
    assert sorted(p.name for p in tmp_path.iterdir()) == listing  # no partial output, no temporary
    assert (tmp_path / "notes.txt").read_bytes() == b"keep me\n"


@pytest.fixture(scope="module")
def subprocess_runs(tmp_path_factory):
    """Every case as ``python -m hybridctl ...``, run concurrently once; the folder's listing
    before and after."""
    folder = tmp_path_factory.mktemp("bad-input")
    before = _inputs(folder)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    if _readable(folder):
        site = tmp_path_factory.mktemp("deny-site")
        (site / "sitecustomize.py").write_text(DENY_SOURCE + "\ninstall(os.environ['HYBRIDCTL_TEST_DENY'])\n")
        env.update(PYTHONPATH=os.pathsep.join((str(site), str(ROOT))),
                   HYBRIDCTL_TEST_DENY=str(folder / FILES["unreadable"][0]))

    def run(case: Case):
        return subprocess.run([sys.executable, "-m", "hybridctl", *case.argv(folder)], cwd=ROOT,
                              capture_output=True, text=True, env=env, timeout=300)

    with ThreadPoolExecutor(max_workers=len(os.sched_getaffinity(0))) as pool:
        results = {case.id: result for case, result in zip(CASES, pool.map(run, CASES))}
    return folder, results, before, sorted(p.name for p in folder.iterdir())


@pytest.mark.parametrize("case_id", sorted(NAMED))
def test_subprocess(case_id, subprocess_runs):
    folder, results, _, _ = subprocess_runs
    case = NAMED[case_id]
    result = results[case_id]
    _check(case, folder, result.returncode, result.stdout, result.stderr)


def test_subprocess_runs_leave_nothing_behind(subprocess_runs):
    folder, _, before, after = subprocess_runs
    assert after == before
    assert (folder / "notes.txt").read_bytes() == b"keep me\n"


def test_every_command_is_swept():
    from hybridctl.cli import COMMANDS

    swept = {case.argv(Path("/x"))[0] for case in CASES}
    assert swept == set(COMMANDS)


@pytest.mark.parametrize("argv", [["graph", str(ROOT / "specs" / "field_robot.yaml")], ["mobility", "tricycle"]])
def test_a_reader_that_leaves_early_gives_no_traceback(argv):
    """``hybridctl ... | head -c 0``: the write meets a closed pipe; a located message and exit 2."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    process = subprocess.Popen([sys.executable, "-m", "hybridctl", *argv], cwd=ROOT, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    process.stdout.close()                       # before the command starts writing
    err = process.stderr.read()
    assert process.wait(timeout=120) == 2
    assert "Traceback" not in err and "Exception ignored" not in err
    assert err.splitlines() == [f"hybridctl {argv[0]}: error: stdout: found the reader gone (broken pipe); "
                                "expected one that reads the whole output"]
