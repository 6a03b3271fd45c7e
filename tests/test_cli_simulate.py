"""``hybridctl simulate``: defaults, outputs, and bad input (located error, exit 2, no output left)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hybridctl.cli import main

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs" / "field_robot.yaml"
TRAJECTORIES = ROOT / "specs" / "trajectories"


@pytest.fixture(scope="module")
def default_out(tmp_path_factory):
    """``hybridctl simulate --out DIR --plot --json`` with no other argument, run once."""
    folder = tmp_path_factory.mktemp("cli") / "out"
    import io
    from contextlib import redirect_stdout

    buffer = io.StringIO()
    with redirect_stdout(buffer):
        status = main(["simulate", "--out", str(folder), "--plot", "--json"])
    return status, folder, buffer.getvalue()


def test_default_run_writes_everything(default_out):
    status, folder, stdout = default_out
    assert status == 0
    assert sorted(p.name for p in folder.iterdir()) == ["path.png", "signals.png", "summary.json", "trace.csv"]
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    assert json.loads(stdout) == summary
    for key in ("modes_visited", "switches", "final_position_error_m", "final_heading_error_rad",
                "max_tracking_error_m", "branicky_ok", "events"):
        assert key in summary
    assert summary["trajectory"] == "default" and summary["plant"] == "kinematic"
    assert summary["modes_visited"][:3] == ["q4", "q0", "q3"] and summary["modes_visited"][-1] == "q4"
    assert (folder / "path.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in folder.parent.iterdir() if p.name.startswith(".")]


def test_rerun_replaces_a_previous_output_directory(tmp_path, capsys):
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / "path.png").write_bytes(b"old figure")  # a previous run with --plot --format png
    (folder / "summary.json").write_text("{}", encoding="utf-8")
    args = ["simulate", str(SPEC), "--trajectory", str(TRAJECTORIES / "straight.yaml"), "--out", str(folder),
            "--format", "svg", "--plot", "--duration", "3"]
    assert main(args) == 0
    assert sorted(p.name for p in folder.iterdir()) == ["path.svg", "signals.svg", "summary.json", "trace.csv"]
    assert "modes visited" in capsys.readouterr().out
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def test_a_directory_of_other_files_is_never_replaced(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "thesis.tex").write_text("precious", encoding="utf-8")
    (folder / "trace.csv").mkdir()  # an output name, but a directory
    args = ["simulate", "--trajectory", str(TRAJECTORIES / "straight.yaml"), "--duration", "0.5", "--out"]
    assert main([*args, str(folder)]) == 2
    assert capsys.readouterr().err.splitlines()[0] == (
        f"hybridctl simulate: error: --out: found files in {str(folder)!r} that are not a simulation's output "
        "(thesis.tex, trace.csv); expected an empty folder or a simulation's own (not replacing it)")
    assert (folder / "thesis.tex").read_text(encoding="utf-8") == "precious"
    monkeypatch.chdir(folder)
    assert main([*args, "."]) == 2  # the working directory is a directory of other files too
    assert "found files in '.' that are not a simulation's output" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes"]
    assert main([*args, "/"]) == 2
    assert "found the root directory; expected a new directory" in capsys.readouterr().err
    assert main([*args, ""]) == 2
    assert "--out: expected a directory name, found an empty one" in capsys.readouterr().err


def _bad_spec(tmp_path, old: str, new: str) -> Path:
    text = SPEC.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


Q1_POLES = "poles: [-1.2, -1.2, -1.2, -1.8, -1.8, -1.8]}\n    min_dwell: 0.2\n  q2"


@pytest.mark.parametrize("old, new, message", [
    (Q1_POLES, Q1_POLES.replace("-1.8, -1.8, -1.8", "-1.2, -1.8, -1.8"), r"modes\.q1\.design\.poles.*repeated 4 times"),
    (Q1_POLES, Q1_POLES.replace("-1.8, -1.8, -1.8", "-1.8, -1.8, 0.5"), r"modes\.q1\.design.*negative real part"),
    ("controller: cross_driving", "controller: crab", r"modes\.q3\.controller.*unknown controller kind 'crab'"),
    ("trajectory: default ", "trajectory: nowhere ", r"simulation\.trajectory.*no embedded trajectory 'nowhere'"),
])
def test_bad_spec_is_a_located_error_without_output(tmp_path, capsys, old, new, message):
    spec = _bad_spec(tmp_path, old, new)
    out = tmp_path / "out"
    assert main(["simulate", str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(spec) in err
    import re

    assert re.search(message, err), err
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


@pytest.mark.parametrize("text, message", [
    ("hybridctl_trajectory: 1\nwaypoints:\n  - {x: 0, y: 0}\n", "waypoints"),
    ("hybridctl_trajectory: 1\nwaypoints:\n  - {x: 0, y: 0}\n  - {x: 1, y: 0, heading: tangnet}\n", "heading"),
])
def test_bad_trajectory_is_a_located_error_without_output(tmp_path, capsys, text, message):
    path = tmp_path / "bad_trajectory.yaml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["simulate", "--trajectory", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and message in err
    assert not out.exists()


def test_plot_needs_an_output_directory(capsys):
    assert main(["simulate", "--plot"]) == 2
    assert "--plot: found --plot without --out" in capsys.readouterr().err


def test_plot_without_matplotlib_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "matplotlib" else real(name, *a))
    out = tmp_path / "out"
    assert main(["simulate", "--out", str(out), "--plot"]) == 2
    err = capsys.readouterr().err
    assert "--plot: --plot needs matplotlib" in err and "hybridctl[plot]" in err
    assert not out.exists()


def test_output_parent_must_exist(tmp_path, capsys):
    out = tmp_path / "missing" / "out"
    assert main(["simulate", "--trajectory", str(TRAJECTORIES / "straight.yaml"), "--duration", "0.5",
                 "--out", str(out)]) == 2
    assert "found no parent directory of the output" in capsys.readouterr().err
    assert not (tmp_path / "missing").exists()


def test_unknown_plant_is_rejected_by_the_parser(capsys):
    assert main(["simulate", "--plant", "wheelbarrow"]) == 2
    first = capsys.readouterr().err.splitlines()[0]
    assert first.startswith("hybridctl simulate: error: argument --plant: invalid choice: 'wheelbarrow'")


def test_an_embedded_trajectory_is_named_like_in_verify(capsys):
    """``--trajectory s_curve`` runs the embedded file, as ``hybridctl verify s_curve`` does."""
    root = Path(__file__).resolve().parent.parent
    assert main(["simulate", "--trajectory", "s_curve", "--json", "--duration", "3"]) == 0
    by_name = json.loads(capsys.readouterr().out)
    assert main(["simulate", "--trajectory", str(root / "specs" / "trajectories" / "s_curve.yaml"), "--json",
                 "--duration", "3"]) == 0
    by_path = json.loads(capsys.readouterr().out)
    assert by_name["trajectory"] == by_path["trajectory"] == "s-curve"
    assert by_name["final_position_error_m"] == by_path["final_position_error_m"]
    assert main(["simulate", "--trajectory", "no_such_plan"]) == 2
    assert "no_such_plan" in capsys.readouterr().err
