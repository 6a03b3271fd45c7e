"""``hybridctl check`` and ``hybridctl graph``: exit codes, output, no tracebacks."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from _verify_support import patch_line

from hybridctl.cli import main

ROOT = Path(__file__).resolve().parent.parent
TEXT = (ROOT / "specs" / "field_robot.yaml").read_text(encoding="utf-8")
OVERLAP = TEXT.replace("{source: q0, target: q2, priority: 3,", "{source: q0, target: q2, priority: 2,")
assert OVERLAP != TEXT
BAD_GUARD = TEXT.replace('guard: "beta_spread <= parallel_tol"', 'guard: "beta_spread <= paralel_tol"')
BAD_POLES = patch_line(TEXT, "modes.q0.design", "poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]", "poles: [-1.2, -1.8]")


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
    assert "field-robot-4ws4wd: 6 modes, 19 transitions; planner 3 modes: ok" in clean.stdout
    findings = _run("check", str(specs["overlap"]))
    assert findings.returncode == 1
    assert "[overlap]" in findings.stdout and "witness:" in findings.stdout
    for name in ("guard", "poles"):
        bad = _run("check", str(specs[name]))
        assert bad.returncode == 2
        assert "Traceback" not in bad.stderr
        assert bad.stderr.startswith(f"hybridctl check: error: {specs[name]}:")
    missing = _run("check", "no/such.yaml")
    assert missing.returncode == 2
    assert missing.stderr.strip() == ("hybridctl check: error: no/such.yaml: no such spec file: "
                                      "found nothing at this path; expected an existing file")


def test_in_process_exit_codes_and_messages(specs, capsys):
    assert main(["check", str(ROOT / "specs" / "field_robot.yaml")]) == 0
    assert main(["check", str(specs["overlap"])]) == 1
    capsys.readouterr()
    assert main(["check", str(specs["guard"])]) == 2
    err = capsys.readouterr().err
    assert "transitions[0].guard: column 16: unknown name 'paralel_tol' (did you mean 'parallel_tol'?)" in err
    assert main(["check", str(specs["poles"])]) == 2
    err = capsys.readouterr().err
    assert "modes.q0.design.poles: expected 6 poles (2 per axis of ['x', 'y', 'theta']), found 2" in err.splitlines()[0]


def test_check_json(specs, capsys):
    assert main(["check", "--json", str(specs["overlap"])]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["valid"] is True and report["modes"] == 6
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
    broken = tmp_path / "robot.yaml"
    broken.write_text(TEXT.replace("wheel_radius: 0.2", "wheel_radius: -0.2"), encoding="utf-8")
    assert main(["check", str(broken)]) == 2
    assert "Traceback" not in capsys.readouterr().err


def test_graph_command(tmp_path, capsys):
    assert main(["graph"]) == 0
    dot = capsys.readouterr().out
    assert dot.startswith('digraph "field-robot-4ws4wd"') and '"q1" -> "q3"' in dot
    out = tmp_path / "planner.json"
    spec = str(ROOT / "specs" / "field_robot.yaml")
    assert main(["graph", spec, "--planner", "--format", "json", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["initial"] == "stop"
    assert [p.name for p in tmp_path.iterdir()] == ["planner.json"]  # no temporary left behind
    no_planner = tmp_path / "tiny.yaml"
    no_planner.write_text("name: t\nvariables: {x: {unit: m, range: [0, 1]}}\nmodes:\n"
                          "  a: {controller: stop, design: {axes: [x], method: place, poles: [-1, -2]}}\n"
                          "initial: a\ntransitions: []\n", encoding="utf-8")
    assert main(["graph", str(no_planner), "--planner"]) == 2
    assert "found no planner automaton in the spec" in capsys.readouterr().err


def test_graph_output_failure_leaves_nothing(tmp_path, capsys):
    target = tmp_path / "missing-dir" / "g.dot"
    assert main(["graph", "-o", str(target)]) == 2
    assert "cannot write here" in capsys.readouterr().err
    assert not target.parent.exists()


def test_graph_subprocess_bad_input_no_traceback(specs):
    bad = _run("graph", str(specs["guard"]), "--format", "json")
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and bad.stdout == ""


def test_help_on_every_command():
    from hybridctl.cli import COMMANDS

    assert sorted(COMMANDS) == sorted(("check", "graph", "simulate", "verify", "campaign", "mobility", "compare"))
    for command in COMMANDS:
        result = _run(command, "--help")
        assert result.returncode == 0 and result.stdout.startswith("usage: hybridctl " + command), command
        assert result.stderr == ""


# (old text, new text, the located start of the message): each is accepted by the loader but
# rejected by the runtime that reads it, so ``check`` must reject it as ``simulate`` would.
RUNTIME_CASES = [
    ("steering_lag: 0.0", "steering_lag: -1",
     ": simulation.realism.steering_lag: expected a non-negative number, found -1.0"),
    ("    seed: 0\n", "    seed: 0\n    slip_interval: 0\n",
     ": simulation.realism.slip_interval: expected a positive number, found 0.0"),
    ("    seed: 0\n", "    seed: 0\n    slipp: 0.1\n",
     ": simulation.realism.slipp: unknown key 'slipp' (did you mean 'slip'?)"),
    ("mass_mismatch: 0.0", "mass_mismatch: -1.5",
     ": simulation.realism.mass_mismatch: expected a number greater than -1, found -1.5"),
    ("control_rate: 50.0", "control_rate: 0",
     ": simulation.control_rate: control_rate: found 0, expected a positive number (Hz)"),
    ("goal_tolerance: {position: 0.05,", "goal_tolerance: {position: 0,",
     ": simulation.goal_tolerance.position: goal_tolerance.position: found 0, expected a positive number"),
    ("branicky_tolerance: 1.0e-6", "branicky_tolerance: -1.0e-6",
     ": simulation.branicky_tolerance: branicky_tolerance: found -1e-06, expected a non-negative number "
     "(units of V)"),
    ("plant: kinematic", "plant: kinematc",
     ": simulation.plant: unknown plant 'kinematc'; expected one of ['dynamic', 'kinematic']"),
    ("duration: 40.0", "duration: -3", ": simulation.duration: duration: found -3, expected a positive number"),
    ("  plant: kinematic", "  plnt: kinematic", ": simulation.plnt: unknown key 'plnt' (did you mean 'plant'?)"),
    ("trajectory: default ", "trajectory: nosuch ",
     ": simulation.trajectory: found no embedded trajectory 'nosuch'"),
    ("settings: {pair: [3, 4]}", "settings: {pair: [1, 3]}",
     ": modes.q2.settings.pair: pair: found [1, 3], expected two wheels on one side ([1, 2] or [3, 4])"),
    ("settings: {pair: [1, 2]}", "settings: {pair: 5}",
     ": modes.q1.settings.pair: pair: found 5, expected two wheels on one side ([1, 2] or [3, 4])"),
    ("settings: {eta_ref_factor: 2.0}", "settings: {eta_ref_factor: -2.0}",
     ": modes.q0.settings.eta_ref_factor: eta_ref_factor: found -2.0, expected a positive number of at most 1000"),
    ("settings: {eta_ref_factor: 2.0}", "settings: {eta_ref_factr: 2.0}",
     ": modes.q0.settings.eta_ref_factr: unknown setting 'eta_ref_factr' of controller 'start' (did you mean "
     "'eta_ref_factor'?); expected one of: speed_floor, approach_tol, eta_ref_factor, start_ramp"),
    ("settings: {pair: [3, 4]}", "settings: {pair: [3, 4], master: 2}",
     ": modes.q2.settings.master: unknown setting 'master' of controller 'feedback_linearization'; expected one "
     "of: pair"),
    ("controller: cross_driving", "controller: cross_driving\n    settings: {speed_floor: 1e-12}",
     ": modes.q3.settings.speed_floor: speed_floor: found 1e-12, expected a number in [1e-09, 1000] m/s"),
    ("controller: cross_driving", "controller: cross_drive",
     ": modes.q3.controller: unknown controller kind 'cross_drive'"),
    ("{name: front_left, x: 0.5, y: 0.4}", "{name: front_left, x: 0.5, y: 0.4, l: 1.0}",
     ": robot.wheels[0]: found the keys l, x, y; expected the wheel position as x and y, or as l and gamma "
     "(exactly one pair)"),
]


@pytest.mark.parametrize(("old", "new", "message"), RUNTIME_CASES,
                         ids=[re.search(r"[a-z_]+\.[\w.\[\]]+", c[2]).group() for c in RUNTIME_CASES])
def test_check_validates_what_the_runtime_reads(tmp_path, capsys, old, new, message):
    assert old in TEXT
    path = tmp_path / "bad.yaml"
    path.write_text(TEXT.replace(old, new, 1), encoding="utf-8")
    assert main(["check", str(path)]) == 2
    captured = capsys.readouterr()
    first = captured.err.splitlines()[0]
    assert re.match(rf"hybridctl check: error: {re.escape(str(path))}:\d+{re.escape(message)}", first), first
    assert "Traceback" not in captured.err and captured.out == ""
    # ``simulate`` rejects the same spec with the same message, before writing anything
    assert main(["simulate", str(path)]) == 2
    assert message in capsys.readouterr().err.splitlines()[0]


def test_check_subprocess_rejects_a_negative_steering_lag(tmp_path):
    path = tmp_path / "lag.yaml"
    path.write_text(TEXT.replace("steering_lag: 0.0", "steering_lag: -1"), encoding="utf-8")
    bad = _run("check", str(path))
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and bad.stdout == ""
    line = TEXT[:TEXT.index("steering_lag: 0.0")].count("\n") + 1
    assert bad.stderr.startswith(f"hybridctl check: error: {path}:{line}: simulation.realism.steering_lag:")


def test_check_accepts_polar_wheels_and_the_full_realism_section(tmp_path, capsys):
    text = TEXT.replace("{name: front_left, x: 0.5, y: 0.4}", "{name: front_left, l: 0.64031242, gamma: 0.67474094}")
    text = text.replace("    seed: 0\n", "    seed: 3\n    slip_interval: 0.2\n")
    path = tmp_path / "polar.yaml"
    path.write_text(text, encoding="utf-8")
    assert main(["check", str(path)]) == 0
    assert capsys.readouterr().out.endswith(": ok\n")
