"""Write ``verify/known_certificates.json``: the certificates of the embedded specs' designs.

``python -m tools.certificates [--check]``

Every mode design of every embedded spec (``specs/*.yaml`` with a ``modes``
table) is designed by python-control (``K`` from ``control.place`` or
``control.lqr``, ``P`` from ``control.lyap``), checked by
:func:`verify.certificates.certify` and stored as the cache stores it
(:func:`verify.cache.cache_entry`: ``P`` as ``control.lyap`` returned it, under
a key that names the python-control version).
``--check`` writes nothing and exits 1 when the table differs from what the
installed python-control computes.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from automata import load_spec
from automata.linear import Design
from verify.cache import KNOWN, cache_entry
from verify.certificates import certify

ROOT = Path(__file__).resolve().parent.parent


def computed() -> dict[str, dict]:
    """The table as the installed python-control computes it, by key."""
    table = {}
    for path in sorted((ROOT / "specs").glob("*.yaml")):
        spec = load_spec(path)
        for name, mode in spec.automaton.modes.items():
            if mode.design is None:
                continue
            fresh = Design(axes=mode.design.axes, method=mode.design.method, poles=mode.design.poles,
                           q=mode.design.q, r=mode.design.r, model=mode.design.model)
            a, b = fresh.matrices
            certify(a - b @ fresh.gain, b, fresh.gain, fresh.lyapunov, mode=name)
            entry = cache_entry(fresh)
            table[entry["key"]] = entry
    return table


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tools.certificates", description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, write nothing")
    args = parser.parse_args(argv)
    text = json.dumps(computed(), indent=1, sort_keys=True) + "\n"
    if args.check:
        same = KNOWN.exists() and KNOWN.read_text() == text
        print("up to date" if same else f"{KNOWN} differs from the installed python-control's designs")
        return 0 if same else 1
    KNOWN.write_text(text)
    print(f"wrote {KNOWN}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
