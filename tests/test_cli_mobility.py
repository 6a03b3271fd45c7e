"""``hybridctl mobility``: seed 000's degrees of every embedded wheel set, text and JSON, bad input."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from hybridctl.cli import main

ROOT = Path(__file__).resolve().parent.parent
WHEELSETS = ROOT / "specs" / "wheelsets"
# seed 000's table (delta_M, delta_m, delta_s); the 4WS robot is the two-steer type
TABLE = {"omnidirectional": (3, 3, 0), "differential": (2, 2, 0), "omni_steer": (3, 2, 1),
         "tricycle": (2, 1, 1), "two_steer": (3, 1, 2), "four_wheel_steer": (3, 1, 2)}


def test_every_embedded_wheelset_is_in_the_table():
    assert {p.stem for p in WHEELSETS.glob("*.yaml")} == set(TABLE)


@pytest.mark.parametrize("name", sorted(TABLE))
def test_json_degrees_match_seed_000(name, capsys):
    assert main(["mobility", name, "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (report["maneuverability"], report["mobility"], report["steerability"]) == TABLE[name]
    assert report["source"] == str(WHEELSETS / f"{name}.yaml")
    assert report["wheels"] == sum(report["kinds"].values()) == len(report["angles"])


def test_text_output_of_a_file(capsys):
    path = WHEELSETS / "tricycle.yaml"
    assert main(["mobility", str(path)]) == 0
    assert capsys.readouterr().out.splitlines() == [
        f"{path}: tricycle: 3 wheels (2 fixed, 1 steered)",
        "  degree of mobility         delta_m = 1",
        "  degree of steerability     delta_s = 1",
        "  degree of maneuverability  delta_M = 2  (delta_m + delta_s)",
    ]


def test_given_angles_are_used(tmp_path, capsys):
    # two steered wheels set parallel on the x axis, one in front of the other: their sliding
    # rows [0, 1, x] are independent, so the robot can only drive along x (delta_m = 1)
    path = tmp_path / "pair.yaml"
    path.write_text("hybridctl_wheelset: 1\nwheels:\n  - {kind: steered, x: 0.5, y: 0, angle: 0}\n"
                    "  - {kind: steered, x: -0.5, y: 0, angle: 0}\n", encoding="utf-8")
    assert main(["mobility", str(path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert (report["mobility"], report["steerability"]) == (1, 2)
    assert report["wheelset"] == "" and report["angles"] == {"wheel1": 0.0, "wheel2": 0.0}


BAD = [
    ("unicycle", None, "unicycle: no such wheel-set file, nor an embedded wheel set: found neither; expected a file "
                       "or one "
     "of differential,"),
    ("missing.yaml", None, "missing.yaml: no such wheel-set file: found nothing at this path; expected an existing "
                           "file"),
    ("", None, "WHEELSET: expected a wheel-set file or the name of an embedded one, found ''"),
    ("empty.yaml", "", "empty.yaml: expected a mapping with a wheels list, found nothing (an empty file)"),
    ("list.yaml", "- 1\n", "list.yaml: expected a mapping with a wheels list, found list"),
    ("kind.yaml", "hybridctl_wheelset: 1\nwheels:\n  - {kind: fixd, x: 0, y: 0, angle: 0}\n",
     "kind.yaml:3: wheels[0].kind: unknown wheel kind 'fixd' (did you mean 'fixed'?)"),
    ("version.yaml", "hybridctl_wheelset: 3\nwheels:\n  - {kind: spherical, x: 0, y: 0}\n",
     "version.yaml:1: hybridctl_wheelset: unsupported wheel-set format: found 3, expected 1"),
]


@pytest.mark.parametrize(("name", "text", "message"), BAD, ids=[b[0] or "empty-name" for b in BAD])
def test_bad_input_is_located(tmp_path, monkeypatch, capsys, name, text, message):
    monkeypatch.chdir(tmp_path)
    if text is not None:
        Path(name).write_text(text, encoding="utf-8")
    assert main(["mobility", name]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.splitlines()[0].startswith(f"hybridctl mobility: error: {message}")


def test_subprocess():
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = [sys.executable, "-m", "hybridctl", "mobility"]
    good = subprocess.run([*run, "omni_steer"], capture_output=True, text=True, env=env, timeout=60)
    assert good.returncode == 0 and "delta_M = 3" in good.stdout
    bad = subprocess.run([*run, "no/such.yaml"], capture_output=True, text=True, env=env, timeout=60)
    assert bad.returncode == 2 and bad.stdout == "" and "Traceback" not in bad.stderr
    assert bad.stderr == ("hybridctl mobility: error: no/such.yaml: no such wheel-set file: "
                          "found nothing at this path; expected an existing file\n")
    usage = subprocess.run([*run, "--help"], capture_output=True, text=True, env=env, timeout=60)
    assert usage.returncode == 0 and "usage: hybridctl mobility" in usage.stdout
