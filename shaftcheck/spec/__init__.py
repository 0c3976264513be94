"""Stage *spec*: read vessel.yaml into a validated :class:`Spec` (loader.py), with exact error positions.

Public API::

    spec = load_spec("vessel.yaml")              # Spec, or SpecError with every issue
    spec, issues = validate_file("vessel.yaml")  # never raises for bad input
    spec = load_spec_text(text, "vessel.yaml")
    file_sha256("vessel.yaml")                   # hash of the raw bytes (also spec.source_sha256)
"""

from __future__ import annotations

from shaftcheck.spec.loader import (
    MAX_FILE_BYTES,
    file_sha256,
    load_spec,
    load_spec_text,
    validate_bytes,
    validate_file,
    validate_text,
)
from shaftcheck.spec.schema import SCHEMA_VERSION, FieldError, Spec

__all__ = [
    "MAX_FILE_BYTES",
    "SCHEMA_VERSION",
    "FieldError",
    "Spec",
    "file_sha256",
    "load_spec",
    "load_spec_text",
    "validate_bytes",
    "validate_file",
    "validate_text",
]
