"""A fixed-seed sample of the mutation fuzzer (tools.fuzz): no uncaught exception, no hang, no memory
blowup, every error located with found and expected.

The full run is ``python -m tools.fuzz --cases 10000 --seed 1 --cli 400``; this sample takes
500 library cases (and the special paths: /dev/zero, /dev/urandom, a FIFO, a directory, a
300-character name, for each of the four kinds of input) with the waypoint-count mutations
capped at 2,000, and 12 cases through the command line.
"""

from __future__ import annotations

from tools.fuzz import run_cli, run_library
from tools.mutate import make_case


def test_cases_are_deterministic():
    assert make_case(1, 7) == make_case(1, 7)
    assert make_case(1, 7) != make_case(2, 7)


def test_a_fixed_sample_has_no_uncaught_exception_and_no_hang():
    report = run_library(500, seed=5, jobs=2, timeout=10.0, light=True)
    counts, failures = report["counts"], report["failures"]
    assert sum(counts.values()) == 520
    assert counts["uncaught"] == 0, failures.get("uncaught")
    assert counts["unlocated error"] == 0, failures.get("unlocated error")
    assert counts["hang"] == 0, failures.get("hang")
    assert counts["memory"] == 0, failures.get("memory")
    assert counts["accepted"] > 0 and counts["located error"] > 0
    assert report["peak_mb"] < 500


def test_a_fixed_sample_through_the_command_line_has_no_traceback():
    report = run_cli(12, seed=5, jobs=2, timeout=30.0)
    assert sum(report["counts"].values()) == 12
    assert not report["failures"], report["failures"]
    assert set(report["counts"]) <= {"exit 0", "exit 1", "exit 2", "exit 3"}
