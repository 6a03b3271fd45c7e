"""``hybridctl check`` and ``hybridctl graph``: exit codes, output, no tracebacks."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from hybridctl.cli import main

ROOT = Path(__file__).resolve().parent.parent
TEXT = (ROOT / "specs" / "field_robot.yaml").read_text(encoding="utf-8")
OVERLAP = TEXT.replace("{source: q0, target: q1, priority: 2,", "{source: q0, target: q1, priority: 1,")
BAD_GUARD = TEXT.replace('guard: "beta_spread <= parallel_tol"', 'guard: "beta_spread <= paralel_tol"')
BAD_POLES = TEXT.replace("poles: [-1.2, -1.2, -1.8, -1.8]}\n    settings", "poles: [-1.2, -1.8]}\n    settings")


def _run(*args):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "hybridctl", *args], cwd=ROOT, capture_output=True,
                          text=True, env=env, timeout=120)


@pytest.fixture()
def specs(tmp_path):
    out = {}
    for name, text in (("overlap", OVERLAP), ("guard", BAD_GUARD), ("poles", BAD_POLES)):
        out[name] = tmp_path / f"{name}.yaml"
        out[name].write_text(text, encoding="utf-8")
    return out


def test_subprocess_exit_codes(specs):
    clean = _run("check")
    assert clean.returncode == 0, clean.stderr
    assert "field-robot-4ws4wd: 5 modes, 13 transitions; planner 3 modes: ok" in clean.stdout
    findings = _run("check", str(specs["overlap"]))
    assert findings.returncode == 1
    assert "[overlap]" in findings.stdout and "witness:" in findings.stdout
    for name in ("guard", "poles"):
        bad = _run("check", str(specs[name]))
        assert bad.returncode == 2
        assert "Traceback" not in bad.stderr
        assert bad.stderr.startswith(f"hybridctl check: error: {specs[name]}:")
    missing = _run("check", "no/such.yaml")
    assert missing.returncode == 2 and missing.stderr.strip() == "hybridctl check: error: no/such.yaml: no such spec file"


def test_in_process_exit_codes_and_messages(specs, capsys):
    assert main(["check", str(ROOT / "specs" / "field_robot.yaml")]) == 0
    assert main(["check", str(specs["overlap"])]) == 1
    capsys.readouterr()
    assert main(["check", str(specs["guard"])]) == 2
    err = capsys.readouterr().err
    assert "transitions[0].guard: column 16: unknown name 'paralel_tol' (did you mean 'parallel_tol'?)" in err
    assert main(["check", str(specs["poles"])]) == 2
    err = capsys.readouterr().err
    assert "modes.q0.design.poles: expected 4 poles (2 per axis of ['x', 'y']), found 2" in err.splitlines()[0]


def test_check_json(specs, capsys):
    assert main(["check", "--json", str(specs["overlap"])]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["valid"] is True and report["modes"] == 5
    assert [f["code"] for f in report["findings"]] == ["overlap"]
    assert set(report["findings"][0]["witness"]) >= {"beta1", "eta12"}
    assert main(["check", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["findings"] == []
    assert main(["check", "--json", str(specs["guard"])]) == 2
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert report["valid"] is False and "unknown name 'paralel_tol'" in report["error"]
    assert captured.err.startswith("hybridctl check: error: ")


def test_check_validates_the_robot_section_when_the_runtime_has_it(tmp_path, capsys):
    pytest.importorskip("hybrid.robot")
    broken = tmp_path / "robot.yaml"
    broken.write_text(TEXT.replace("wheel_radius: 0.2", "wheel_radius: -0.2"), encoding="utf-8")
    assert main(["check", str(broken)]) == 2
    assert "Traceback" not in capsys.readouterr().err


def test_graph_command(tmp_path, capsys):
    assert main(["graph"]) == 0
    dot = capsys.readouterr().out
    assert dot.startswith('digraph "field-robot-4ws4wd"') and '"q1" -> "q3"' in dot
    out = tmp_path / "planner.json"
    assert main(["graph", str(ROOT / "specs" / "field_robot.yaml"), "--planner", "--format", "json", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["initial"] == "stop"
    assert [p.name for p in tmp_path.iterdir()] == ["planner.json"]  # no temporary left behind
    no_planner = tmp_path / "tiny.yaml"
    no_planner.write_text("name: t\nvariables: {x: {unit: m, range: [0, 1]}}\nmodes:\n"
                          "  a: {controller: stop, design: {axes: [x], method: place, poles: [-1, -2]}}\n"
                          "initial: a\ntransitions: []\n", encoding="utf-8")
    assert main(["graph", str(no_planner), "--planner"]) == 2
    assert "the spec has no planner automaton" in capsys.readouterr().err


def test_graph_output_failure_leaves_nothing(tmp_path, capsys):
    target = tmp_path / "missing-dir" / "g.dot"
    assert main(["graph", "-o", str(target)]) == 2
    assert "cannot write here" in capsys.readouterr().err
    assert not target.parent.exists()


def test_graph_subprocess_bad_input_no_traceback(specs):
    bad = _run("graph", str(specs["guard"]), "--format", "json")
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and bad.stdout == ""


def test_help_on_every_command():
    for command in ("check", "graph"):
        result = _run(command, "--help")
        assert result.returncode == 0 and "usage: hybridctl " + command in result.stdout
