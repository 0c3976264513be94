"""The results document as a file: its schema name, reading it back, and the error when it is not one.

Kept apart from building the document (:mod:`shaftcheck.verdict.results`) so that reading a saved
document (``shaftcheck report``, ``shaftcheck diff``) imports nothing of the analysis.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from shaftcheck.errors import ShaftcheckError

SCHEMA = "shaftcheck.results/1"

# the statuses of a requirement row (``requirements[].status``; docs/verdict.md §9), here so that the
# readers of a document (JUnit, diff, the terminal) share them with the verdict that writes them
PASS = "pass"
FAIL = "fail"
NOT_APPLICABLE = "not applicable"
NOT_CHECKED = "not checked"
OUTSIDE_SCOPE = "outside scope"
STATUSES = (PASS, FAIL, NOT_APPLICABLE, NOT_CHECKED, OUTSIDE_SCOPE)


class ResultsError(ShaftcheckError):
    """A results document cannot be read or is not a shaftcheck results document."""


def load_results(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a results document; ResultsError when it cannot be read, is not JSON or is not
    ``"shaftcheck.results/1"``."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ResultsError(f"{p}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ResultsError(f"{p}: cannot read the file: {exc}") from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ResultsError(f"{p}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
        got = doc.get("schema") if isinstance(doc, dict) else type(doc).__name__
        raise ResultsError(f"{p}: not a shaftcheck results document (schema {got!r}, expected {SCHEMA!r})")
    for key in ("checks", "verdict"):
        if key not in doc:
            raise ResultsError(f"{p}: results document without {key!r}")
    return doc
