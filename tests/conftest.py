"""Shared test fixtures (kept minimal)."""

from __future__ import annotations

from pathlib import Path

import pytest

from shaftcheck.resources import examples_dir


@pytest.fixture(scope="session")
def examples() -> Path:
    """The directory holding the example specs (examples/*.yaml)."""
    return examples_dir()
