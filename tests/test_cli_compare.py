"""``hybridctl compare``: table, JSON, files, exit codes."""

from __future__ import annotations

import json

from hybridctl.cli import main


def test_compare_json_and_files(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", "--trajectory", "straight", "--kinds", "swerve,l1", "--out", str(out), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    (row,) = result["trajectories"]
    assert set(row["runs"]) == {"field-robot-4ws4wd", "swerve", "l1"}
    runs = row["runs"]
    best = min(runs[k]["tracking_error_bound_m"] for k in ("swerve", "l1"))
    assert row["supervised_over_best_baseline"] == runs["field-robot-4ws4wd"]["tracking_error_bound_m"] / best
    assert runs["swerve"]["switches"] == 0 and runs["field-robot-4ws4wd"]["switches"] > 0
    assert runs["swerve"]["rms_tracking_error_m"] <= runs["swerve"]["max_tracking_error_m"]
    assert json.loads((out / "compare.json").read_text())["entries"] == result["entries"]


def test_compare_table_and_bad_kind(capsys):
    assert main(["compare", "--trajectory", "straight", "--kinds", "none"]) == 0
    assert "supervised / best baseline" in capsys.readouterr().out
    assert main(["compare", "--kinds", "warp"]) == 2
    assert "unknown baseline kind 'warp'" in capsys.readouterr().err


def test_compare_never_writes_over_what_it_did_not_create(tmp_path, capsys):
    """--out holding other files, or a missing parent: exit 2, nothing written, the files kept."""
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "thesis.tex").write_text("precious", encoding="utf-8")
    assert main(["compare", "--trajectory", "straight", "--kinds", "none", "--out", str(folder)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"hybridctl compare: error: --out: found files in {str(folder)!r} that are not "
                          "compare's output (thesis.tex); expected an empty folder or compare's own")
    assert sorted(p.name for p in folder.iterdir()) == ["thesis.tex"]
    assert main(["compare", "--trajectory", "straight", "--kinds", "none", "--out",
                 str(tmp_path / "nodir" / "out")]) == 2
    assert "--out: found no parent directory of" in capsys.readouterr().err
    assert not (tmp_path / "nodir").exists()
    out = tmp_path / "cmp"                       # its own earlier output is replaced
    for _ in range(2):
        assert main(["compare", "--trajectory", "straight", "--kinds", "none", "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} <= {"compare.json", "compare.png"}
