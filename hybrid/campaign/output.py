"""A campaign's output folder: rows as CSV and JSON lines, written as they come, and resumed.

The folder holds ``campaign.json`` (which campaign, its fingerprint and seed),
``runs.jsonl`` and ``runs.csv`` (one row per finished run, appended and
flushed as each run finishes, so an interrupted campaign leaves every
finished row readable), and at the end ``summary.json``, ``summary.txt`` and
the figures. When the campaign completes, both row files are rewritten in run
order (through a temporary file and a rename). A resumed campaign reads
``runs.jsonl`` (a last line cut short by the interrupt is dropped), checks
that the folder belongs to the same campaign file and seed, and runs only the
missing runs.

CSV cells: numbers as Python writes them (``repr``: the JSON value, bit for
bit), ``true``/``false``, and an empty cell for a missing value.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

from hybrid.errors import CampaignError
from hybrid.sim.folder import check_output_folder

__all__ = ["RowWriter", "prepare", "create", "columns", "OUTPUTS", "read_rows"]

#: The files a campaign folder may hold (besides figures); a folder holding others is never reused.
OUTPUTS = frozenset({"campaign.json", "runs.jsonl", "runs.csv", "summary.json", "summary.txt"})
FIGURE_SUFFIXES = (".png", ".svg")


def columns(campaign) -> list[str]:
    """The row columns of ``campaign`` in order."""
    from hybrid.campaign.runner import METRICS

    return ["run", "trajectory", "level", "seed"] + [f"p.{name}" for name in campaign.parameters] + list(METRICS)


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _identity(campaign) -> dict:
    return {"name": campaign.name, "source": campaign.source, "fingerprint": campaign.fingerprint,
            "seed": campaign.seed, "total": campaign.total}


def prepare(out: str | Path, campaign, *, resume: bool) -> dict[int, dict]:
    """Check the folder ``out`` before any run (writing nothing); return the rows already there.

    A new folder needs an existing parent. Without ``resume`` an existing folder
    may hold nothing but a campaign's outputs (:func:`create` removes them); with
    ``resume`` it must hold the rows of the same campaign file and seed, which
    are returned (``{}`` otherwise).

    Raises
    ------
    CampaignError
        Located at ``--out``.
    """
    check_output_folder(out, own=(lambda p: True) if resume else _output, whose="a campaign's", doing="reusing",
                        error=CampaignError)
    if resume:
        return _resumed(Path(out), campaign)
    return {}


def _output(path: Path) -> bool:
    """A file a campaign writes (its outputs, figures, a temporary file left by an interrupt)."""
    name = path.name
    return path.is_file() and (name in OUTPUTS or path.suffix in FIGURE_SUFFIXES
                               or (name.startswith(".") and name.endswith(".tmp")))


def create(out: str | Path, campaign, *, resume: bool) -> Path:
    """Make the folder checked by :func:`prepare` ready: created, or emptied of a previous campaign's
    outputs (kept when resuming); ``campaign.json`` written."""
    target = Path(out)
    if resume:
        return target
    if target.is_dir():
        for p in target.iterdir():
            p.unlink()
    else:
        try:
            target.mkdir()
        except OSError as exc:
            raise CampaignError(f"cannot create the folder: found {exc.strerror or exc}; expected a writable place",
                                where="--out") from None
    (target / "campaign.json").write_text(json.dumps(_identity(campaign)) + "\n", encoding="utf-8")
    return target


def _resumed(target: Path, campaign) -> dict[int, dict]:
    marker = target / "campaign.json"
    if not marker.is_file():
        raise CampaignError(f"found no campaign.json in {str(target)!r}; expected the folder of a campaign to resume",
                            where="--out")
    try:
        found = json.loads(marker.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise CampaignError(f"cannot read {marker}: found {exc}; expected the JSON a campaign wrote",
                            where="--out") from None
    mine = _identity(campaign)
    for key in ("fingerprint", "seed", "total"):
        if found.get(key) != mine[key]:
            raise CampaignError(f"{str(target)!r} holds another campaign: found {key} {found.get(key)!r}, expected "
                                f"{mine[key]!r}; resume it with the file and seed that started it", where="--out")
    return read_rows(target / "runs.jsonl")


def read_rows(path: Path) -> dict[int, dict]:
    """Rows of a ``runs.jsonl`` by run number; a last line cut short is dropped."""
    rows: dict[int, dict] = {}
    if not path.is_file():
        return rows
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            row = json.loads(line)
        except ValueError:
            continue
        if isinstance(row, dict) and isinstance(row.get("run"), int):
            rows[row["run"]] = row
    return rows


class RowWriter:
    """Appends rows to ``runs.jsonl`` and ``runs.csv`` as runs finish.

    Parameters
    ----------
    folder : Path
    names : list of str
        The CSV columns (:func:`columns`).
    rows : dict
        Rows already finished (a resume): the files are rewritten with them first.
    """

    def __init__(self, folder: Path, names: list[str], rows: dict[int, dict] | None = None) -> None:
        self.folder, self.names = Path(folder), names
        self.rows = dict(rows or {})
        self._rewrite()
        self._json = open(self.folder / "runs.jsonl", "a", encoding="utf-8")
        self._csv = open(self.folder / "runs.csv", "a", newline="", encoding="utf-8")
        self._writer = csv.writer(self._csv)

    def add(self, row: dict) -> None:
        """Write one finished row (flushed)."""
        self.rows[row["run"]] = row
        self._json.write(json.dumps(row, allow_nan=False) + "\n")
        self._writer.writerow([_cell(row.get(name)) for name in self.names])
        self._json.flush()
        self._csv.flush()

    def close(self, *, ordered: bool = False) -> None:
        """Close the files; ``ordered``: rewrite them in run order first."""
        self._json.close()
        self._csv.close()
        if ordered:
            self._rewrite()

    def _rewrite(self) -> None:
        ordered = [self.rows[k] for k in sorted(self.rows)]
        text = io.StringIO(newline="")
        writer = csv.writer(text)
        writer.writerow(self.names)
        for row in ordered:
            writer.writerow([_cell(row.get(name)) for name in self.names])
        _replace(self.folder / "runs.csv", text.getvalue())
        _replace(self.folder / "runs.jsonl", "".join(json.dumps(r, allow_nan=False) + "\n" for r in ordered))


def _replace(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    temporary = path.with_name(f".{path.name}.tmp")
    with open(temporary, "w", newline="", encoding="utf-8") as handle:
        handle.write(text)
    os.replace(temporary, path)
