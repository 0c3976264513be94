"""Locate the data that ships with shaftcheck: rule tables, report templates and examples.

In a wheel the top-level folders ``rules/``, ``templates/`` and ``examples/`` are copied to
``shaftcheck/_data/`` (see ``pyproject.toml``); in a source checkout or an editable install they are
read from the repository root. Nothing here reads ``../shared``.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Return the directory of the shipped data folder ``name`` ('rules', 'templates' or 'examples').

    Raises FileNotFoundError with both places searched when the folder is missing (a broken install).
    """
    candidates = [_PACKAGE_DIR / "_data" / name, _PACKAGE_DIR.parent / name]
    for candidate in candidates:
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(
        f"shaftcheck data folder '{name}' not found; looked in: " + ", ".join(str(c) for c in candidates)
    )


def rules_dir() -> Path:
    """Directory holding ``rules/*.yaml``."""
    return data_dir("rules")


def templates_dir() -> Path:
    """Directory holding the Jinja2 report templates."""
    return data_dir("templates")


def examples_dir() -> Path:
    """Directory holding the example vessel specifications."""
    return data_dir("examples")
