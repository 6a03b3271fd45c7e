"""A fixed-seed sample of the mutation fuzzer (tools.fuzz): no uncaught exception, no hang, no memory blowup.

The full run is ``python -m tools.fuzz --cases 10000 --seed 1 --cli 400``; this sample takes
500 library cases (and the special paths: /dev/zero, /dev/urandom, a FIFO, a directory, a
300-character name) with the waypoint-count mutations capped at 2,000.
"""

from __future__ import annotations

from tools.fuzz import run_library
from tools.mutate import make_case


def test_cases_are_deterministic():
    assert make_case(1, 7) == make_case(1, 7)
    assert make_case(1, 7) != make_case(2, 7)


def test_a_fixed_sample_has_no_uncaught_exception_and_no_hang():
    report = run_library(500, seed=5, jobs=2, timeout=10.0, light=True)
    counts, failures = report["counts"], report["failures"]
    assert sum(counts.values()) == 515
    assert counts["uncaught"] == 0, failures.get("uncaught")
    assert counts["hang"] == 0, failures.get("hang")
    assert counts["memory"] == 0, failures.get("memory")
    assert counts["accepted"] > 0 and counts["located error"] > 0
