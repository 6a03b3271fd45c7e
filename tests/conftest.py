"""Fixtures shared by the runtime's tests: the default spec and its robot (one per module)."""

from __future__ import annotations

from pathlib import Path

import pytest

SPEC = Path(__file__).resolve().parents[1] / "specs" / "field_robot.yaml"


@pytest.fixture(scope="module")
def spec():
    """The default spec, ``specs/field_robot.yaml``."""
    from automata import load_spec

    return load_spec(SPEC)


@pytest.fixture(scope="module")
def robot(spec):
    """The robot of the default spec (its settings' ``robot``)."""
    from hybrid.settings import settings_of

    return settings_of(spec).robot
