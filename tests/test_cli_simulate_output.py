"""``hybridctl simulate --out DIR`` never loses data: DIR is compared at the moment of the swap, and a
SIGTERM while writing leaves no staging directory."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

import hybrid.sim.simulator
from hybrid.sim.result import SimulationResult
from hybridctl.cli import main
from hybridctl.commands import simulate as command

ROOT = Path(__file__).resolve().parents[1]
ARGS = ["simulate", "--trajectory", str(ROOT / "specs" / "trajectories" / "straight.yaml"), "--duration", "0.5"]


def _during_the_run(monkeypatch, action):
    real = hybrid.sim.simulator.simulate

    def simulate(*args, **kwargs):
        result = real(*args, **kwargs)
        action()
        return result

    monkeypatch.setattr(hybrid.sim.simulator, "simulate", simulate)


def _previous_output(folder: Path) -> None:
    folder.mkdir()
    (folder / "summary.json").write_text('{"old": true}', encoding="utf-8")


def test_a_file_written_into_dir_during_the_run_is_kept(tmp_path, monkeypatch, capsys):
    folder = tmp_path / "out"
    _previous_output(folder)
    _during_the_run(monkeypatch, lambda: (folder / "notes.txt").write_text("mine", encoding="utf-8"))
    assert main([*ARGS, "--out", str(folder)]) == 2
    assert capsys.readouterr().err.splitlines()[0] == (
        f"hybridctl simulate: error: --out: not replacing {str(folder)!r}: notes.txt appeared in it during "
        "the run; the run's output was not written (expected the directory as it was when the run started)")
    assert (folder / "notes.txt").read_text(encoding="utf-8") == "mine"
    assert (folder / "summary.json").read_text(encoding="utf-8") == '{"old": true}'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_previous_output_changed_during_the_run_is_kept(tmp_path, monkeypatch, capsys):
    folder = tmp_path / "out"
    _previous_output(folder)
    _during_the_run(monkeypatch, lambda: (folder / "summary.json").write_text('{"edited": 1}', encoding="utf-8"))
    assert main([*ARGS, "--out", str(folder)]) == 2
    assert "summary.json changed in it during the run" in capsys.readouterr().err
    assert (folder / "summary.json").read_text(encoding="utf-8") == '{"edited": 1}'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_dir_created_during_the_run_is_not_replaced(tmp_path, monkeypatch, capsys):
    folder = tmp_path / "out"
    _during_the_run(monkeypatch, folder.mkdir)                 # empty: a rename would silently replace it
    assert main([*ARGS, "--out", str(folder)]) == 2
    assert "found it created during the run" in capsys.readouterr().err
    assert list(folder.iterdir()) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_an_unchanged_previous_output_is_replaced(tmp_path):
    folder = tmp_path / "out"
    _previous_output(folder)
    assert main([*ARGS, "--out", str(folder)]) == 0
    assert sorted(p.name for p in folder.iterdir()) == ["summary.json", "trace.csv"]
    assert '"old"' not in (folder / "summary.json").read_text(encoding="utf-8")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_sigterm_while_writing_removes_the_staging_directory(tmp_path, monkeypatch, capsys):
    folder = tmp_path / "out"
    _previous_output(folder)
    real = SimulationResult.to_csv

    def to_csv(self, path, *args, **kwargs):
        real(self, path, *args, **kwargs)
        os.kill(os.getpid(), signal.SIGTERM)                   # arrives while the staging directory exists

    monkeypatch.setattr(SimulationResult, "to_csv", to_csv)
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(SystemExit) as info:
        main([*ARGS, "--out", str(folder)])
    assert info.value.code == 128 + signal.SIGTERM
    assert "terminated (signal 15) while writing" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]          # no hidden staging directory
    assert (folder / "summary.json").read_text(encoding="utf-8") == '{"old": true}'
    assert signal.getsignal(signal.SIGTERM) is before                    # the handler is restored


def test_sigterm_during_the_swap_waits_until_it_is_done(tmp_path, monkeypatch):
    folder = tmp_path / "out"
    _previous_output(folder)
    real = command._swap

    def swap(*args):
        os.kill(os.getpid(), signal.SIGTERM)
        real(*args)

    monkeypatch.setattr(command, "_swap", swap)
    with pytest.raises(SystemExit) as info:
        main([*ARGS, "--out", str(folder)])
    assert info.value.code == 128 + signal.SIGTERM
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]          # the new output, whole
    assert sorted(p.name for p in folder.iterdir()) == ["summary.json", "trace.csv"]
