"""How the shaftcheck under test is installed (for the tests that ask an installed interpreter)."""

from __future__ import annotations

import json
from importlib import metadata

import pytest


def editable_install() -> bool:
    """True for an editable install, False for a wheel install; skips the test when shaftcheck is not
    installed at all (a bare checkout, where there is no installed package to ask)."""
    try:
        direct = metadata.distribution("shaftcheck").read_text("direct_url.json")
    except metadata.PackageNotFoundError:
        pytest.skip("shaftcheck is not installed (run from a bare checkout)")
    return bool(direct and json.loads(direct).get("dir_info", {}).get("editable"))
