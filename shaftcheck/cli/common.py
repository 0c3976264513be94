"""Helpers shared by the CLI commands: exit codes, JSON output, loading a spec with clean errors."""

from __future__ import annotations

import json
import math
import sys
from enum import IntEnum
from pathlib import Path
from typing import Any, NoReturn

import typer
from rich.console import Console

from shaftcheck.errors import AnalysisError, ModelError, RulesError, SpecError


class Exit(IntEnum):
    """Exit codes of every command (DESIGN §1)."""

    OK = 0  # compliant / success
    NOT_COMPLIANT = 1
    BAD_INPUT = 2
    ANALYSIS_FAILED = 3


console = Console(stderr=True)  # human-readable output goes to stderr when --json owns stdout
stdout_console = Console()


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, float):
        if not math.isfinite(obj):
            raise ValueError("non-finite number in JSON output")
        return obj
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if hasattr(obj, "to_dict"):
        return obj.to_dict()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot serialise {type(obj).__name__}")


def print_json(data: Any) -> None:
    """Print ``data`` as JSON on stdout (for --json)."""
    sys.stdout.write(json.dumps(data, indent=2, default=_jsonable, allow_nan=False) + "\n")
    sys.stdout.flush()


def fail(message: str, code: Exit, as_json: bool = False, extra: dict[str, Any] | None = None) -> NoReturn:
    """Report an error (as JSON on stdout when ``as_json``) and exit with ``code``."""
    if as_json:
        print_json({"ok": False, "exit_code": int(code), "error": message, **(extra or {})})
    else:
        console.print(f"[bold red]error:[/] {message}", markup=True, highlight=False)
    raise typer.Exit(int(code))


def handle_errors(exc: Exception, as_json: bool = False) -> NoReturn:
    """Map a shaftcheck exception to its exit code and message."""
    if isinstance(exc, SpecError):
        if as_json:
            print_json(
                {
                    "ok": False,
                    "exit_code": int(Exit.BAD_INPUT),
                    "errors": [i.to_dict() for i in exc.issues],
                    "warnings": [i.to_dict() for i in exc.warnings],
                }
            )
        else:
            for issue in exc.issues:
                console.print(issue.format(), markup=False, highlight=False)
            console.print(f"{len(exc.issues)} error(s)", style="bold red")
        raise typer.Exit(int(Exit.BAD_INPUT))
    if isinstance(exc, ModelError | RulesError):
        fail(str(exc), Exit.BAD_INPUT, as_json)
    if isinstance(exc, AnalysisError):
        fail(str(exc), Exit.ANALYSIS_FAILED, as_json)
    raise exc


def load_spec_or_exit(path: Path, as_json: bool = False):  # -> Spec
    """Load and validate a spec; on failure print every issue and exit 2."""
    from shaftcheck.spec import load_spec

    try:
        return load_spec(path)
    except Exception as exc:
        handle_errors(exc, as_json)
