"""``hybridctl campaign`` and the batch ``hybridctl verify``: outputs, replay, resume, interrupt, exit status."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from hybridctl.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLANS = ROOT / "specs" / "trajectories"
CAMPAIGN = """\
hybridctl_campaign: 1
name: tiny
spec: default
trajectories: [straight]
duration: 3.0
runs: 2
seed: 5
perturbations:
  realism.steering_lag: {grid: [0.0, 0.05]}
  realism.slip: {uniform: [0.0, 0.03]}
"""


def _rows(path: Path) -> list[dict]:
    rows = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """The tiny campaign run once with --plot: its folder and output."""
    folder = tmp_path_factory.mktemp("campaign")
    (folder / "tiny.yaml").write_text(CAMPAIGN, encoding="utf-8")
    out = folder / "out"
    status = main(["campaign", str(folder / "tiny.yaml"), "--out", str(out), "--plot", "--workers", "2"])
    assert status == 0
    return folder, out


def test_outputs(finished):
    _, out = finished
    names = {p.name for p in out.iterdir()}
    assert {"campaign.json", "runs.csv", "runs.jsonl", "summary.json", "summary.txt",
            "sweep_realism_steering_lag.png", "sweep_realism_slip.png"} <= names
    rows = _rows(out / "runs.jsonl")
    assert [r["run"] for r in rows] == [0, 1, 2, 3]
    csv_lines = (out / "runs.csv").read_text(encoding="utf-8").splitlines()
    assert csv_lines[0].startswith("run,trajectory,level,seed,p.realism.steering_lag,p.realism.slip,completed")
    assert len(csv_lines) == 5
    first = dict(zip(csv_lines[0].split(","), csv_lines[1].split(",")))
    assert float(first["p.realism.slip"]) == rows[0]["p.realism.slip"]  # the same number, bit for bit
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["runs"] == 4 and len(summary["worst"]) == 4
    assert summary["worst"][0]["replay"].startswith("hybridctl campaign ")


def test_a_run_replays_alone(finished, capsys):
    folder, out = finished
    row = _rows(out / "runs.jsonl")[2]
    capsys.readouterr()
    assert main(["campaign", str(folder / "tiny.yaml"), "--run", "2", "--json"]) == 0
    replayed = json.loads(capsys.readouterr().out)
    replayed.pop("wall_s")
    assert replayed == row


def test_same_seed_same_rows_other_seed_other_rows(finished, tmp_path):
    folder, out = finished
    assert main(["campaign", str(folder / "tiny.yaml"), "--out", str(tmp_path / "again"),
                 "--executor", "serial"]) == 0
    assert _rows(tmp_path / "again" / "runs.jsonl") == _rows(out / "runs.jsonl")
    assert main(["campaign", str(folder / "tiny.yaml"), "--out", str(tmp_path / "other"), "--seed", "6",
                 "--executor", "serial"]) == 0
    assert _rows(tmp_path / "other" / "runs.jsonl") != _rows(out / "runs.jsonl")


def test_interrupt_leaves_the_rows_and_resume_completes(finished, tmp_path, monkeypatch, capsys):
    folder, out = finished
    from hybrid.campaign import executors

    real = executors.execute

    def interrupted(fn, job, chunks, **kw):
        yield from list(real(fn, job, chunks[:1], executor="serial"))
        raise KeyboardInterrupt

    target = tmp_path / "cut"
    monkeypatch.setattr(executors, "execute", interrupted)
    assert main(["campaign", str(folder / "tiny.yaml"), "--out", str(target)]) == 130
    err = capsys.readouterr().err
    assert "--resume" in err and "interrupted after" in err
    partial = _rows(target / "runs.jsonl")
    assert partial and partial == _rows(out / "runs.jsonl")[:len(partial)]
    assert not (target / "summary.json").exists()
    with open(target / "runs.jsonl", "a", encoding="utf-8") as handle:
        handle.write('{"run": 3, "traj')  # a line cut short by the interrupt
    monkeypatch.setattr(executors, "execute", real)
    assert main(["campaign", str(folder / "tiny.yaml"), "--out", str(target), "--resume",
                 "--executor", "serial"]) == 0
    assert _rows(target / "runs.jsonl") == _rows(out / "runs.jsonl")


@pytest.mark.parametrize(("args", "fragment"), [
    (["--resume"], "--out: "),
    (["--seed", "9", "--resume"], "holds another campaign: found seed 5, expected 9"),
    (["--run", "4"], "--run: expected a run between 0 and 3, found 4"),
    (["--workers", "0"], "--workers: expected a positive number of workers"),
    (["--run", "1", "--plot"], "--run: found --run with --out, --resume or --plot; expected --run alone"),
])
def test_bad_options_exit_2_and_write_nothing(finished, tmp_path, capsys, args, fragment):
    folder, out = finished
    before = sorted(p.name for p in out.iterdir())
    target = out if "--resume" in args and "--seed" in args else tmp_path / "new"
    capsys.readouterr()
    assert main(["campaign", str(folder / "tiny.yaml"), "--out", str(target), *args]
                if "--run" not in args else ["campaign", str(folder / "tiny.yaml"), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hybridctl campaign: error: ") and fragment in err, err
    assert "Traceback" not in err
    assert not (tmp_path / "new").exists()
    assert sorted(p.name for p in out.iterdir()) == before


def test_a_bad_campaign_file_is_located_and_nothing_is_written(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.yaml").write_text(CAMPAIGN.replace("grid: [0.0, 0.05]", "grid: [0.0, -0.05]"), encoding="utf-8")
    assert main(["campaign", "bad.yaml"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hybridctl campaign: error: bad.yaml:9: perturbations.realism.steering_lag.grid[1]: "
                          "found -0.05; expected a value of realism.steering_lag in [0, inf)"), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


def test_an_output_folder_of_other_files_is_refused(finished, tmp_path, capsys):
    folder, _ = finished
    (tmp_path / "notes.txt").write_text("keep me\n", encoding="utf-8")
    assert main(["campaign", str(folder / "tiny.yaml"), "--out", str(tmp_path)]) == 2
    assert "that are not a campaign's output (notes.txt); expected an empty folder" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


# -- batch verify ------------------------------------------------------------------------------
def _batch(capsys, *argv) -> tuple[int, list[dict], dict]:
    capsys.readouterr()
    status = main(["verify", *argv])
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    return status, lines[:-1], lines[-1]["summary"]


def test_batch_verify_a_directory_exit_status_is_the_worst_verdict(tmp_path, capsys):
    for name in ("straight", "sideways"):
        shutil.copy(PLANS / f"{name}.yaml", tmp_path / f"{name}.yaml")
    status, lines, summary = _batch(capsys, str(tmp_path), "--workers", "2")
    assert status == 0 and [line["verdict"] for line in lines] == ["SAFE", "SAFE"]
    assert [Path(line["plan"]).name for line in lines] == ["sideways.yaml", "straight.yaml"]
    shutil.copy(PLANS / "early_stop.yaml", tmp_path / "early_stop.yaml")
    status, lines, summary = _batch(capsys, str(tmp_path), "--executor", "serial")
    assert status == 1 and summary["verdicts"] == {"SAFE": 2, "UNSAFE": 1}
    assert lines[0]["verdict"] == "UNSAFE" and lines[0]["counterexample"]["event"] == "stop"
    assert len(summary["slowest"]) == 3
    (tmp_path / "broken.yaml").write_text("hybridctl_trajectory: 1\nwaypoints: []\n", encoding="utf-8")
    status, lines, summary = _batch(capsys, str(tmp_path / "*.yaml"), "straight", "--executor", "serial")
    assert status == 2 and summary["exit_code"] == 2
    assert lines[0]["verdict"] == "INVALID" and "broken.yaml:2: waypoints" in lines[0]["error"]
    assert summary["plans"] == 5 and summary["verdicts"]["INVALID"] == 1


def test_batch_verify_passes_the_limits_on_to_every_plan(capsys):
    status, lines, _ = _batch(capsys, "straight", "early_stop", "--executor", "serial", "--max-ticks", "10")
    assert status == 2 and [line["verdict"] for line in lines] == ["INVALID", "INVALID"]
    assert all("10" in line["error"] and "tick" in line["error"] for line in lines)
    status, lines, _ = _batch(capsys, "straight", "early_stop", "--executor", "serial", "--horizon", "0.04")
    assert status == 1 and lines[1]["verdict"] == "UNSAFE"


def test_batch_verify_refuses_single_plan_options_and_empty_patterns(tmp_path, capsys):
    assert main(["verify", str(PLANS / "straight.yaml"), "straight", "--explain"]) == 2
    assert "--explain: found --explain with a batch of plans" in capsys.readouterr().err
    assert main(["verify", str(tmp_path / "*.yaml")]) == 2
    assert "TRAJECTORY: found no file matching the pattern" in capsys.readouterr().err


def test_the_shipped_margins_campaign_loads_and_is_small():
    from hybrid.campaign import load_campaign
    from hybridctl.resources import default_spec_path, embedded_campaigns, embedded_trajectories

    campaign = load_campaign(embedded_campaigns()["margins"], default_spec=default_spec_path(),
                             embedded=embedded_trajectories())
    assert campaign.sweep == "separate" and campaign.plant == "dynamic"
    assert {d.name for d in campaign.grids} >= {"realism.mass_mismatch", "realism.steering_lag", "realism.slip",
                                                 "realism.sensor_noise.position", "limits.steering_rate"}
    assert campaign.total <= 500


def test_the_campaign_schema_admits_the_shipped_and_tested_campaigns_and_rejects_bad_ones():
    jsonschema = pytest.importorskip("jsonschema")
    from automata.yamlsafe import load_yaml
    from hybridctl.resources import embedded_campaigns

    validator = jsonschema.Draft202012Validator(
        json.loads((ROOT / "specs" / "campaign.schema.json").read_text(encoding="utf-8")))
    for text in (embedded_campaigns()["margins"].read_text(encoding="utf-8"), CAMPAIGN):
        assert list(validator.iter_errors(load_yaml(text).data)) == []
    for old, new in (("runs: 2", "runs: 0"), ("realism.slip:", "realism.slipp:"), ("seed: 5\n", ""),
                     ("{uniform: [0.0, 0.03]}", "{uniform: [0.0]}"), ("runs: 2", "runs: 2\nsweeps: product")):
        assert list(validator.iter_errors(load_yaml(CAMPAIGN.replace(old, new)).data)), (old, new)
