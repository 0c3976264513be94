"""Helpers shared by the CLI commands: exit codes, JSON output, loading a spec with clean errors, checking
an output directory before any work, and holding Ctrl-C back during a step that must not be cut."""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import sys
import tempfile
import threading
from collections.abc import Iterator
from enum import IntEnum
from pathlib import Path
from typing import Any, NoReturn

import typer
from rich.console import Console

from shaftcheck.errors import AnalysisError, ModelError, RulesError, SpecError


class Exit(IntEnum):
    """Exit codes of every command (docs/verdict.md, "The verdict and the exit code")."""

    OK = 0  # compliant / success
    NOT_COMPLIANT = 1
    BAD_INPUT = 2
    ANALYSIS_FAILED = 3
    INCOMPLETE = 4  # every check made passes, but a requirement in scope is not checked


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
    """Print ``data`` as JSON on stdout (for --json), floats with 12 significant digits as in
    results.json (:mod:`shaftcheck.numbers`)."""
    from shaftcheck.numbers import rounded

    # objects become JSON data first (to_dict, numpy), so that every float of them is rounded too
    plain = json.loads(json.dumps(data, default=_jsonable, allow_nan=False))
    text = json.dumps(rounded(plain), indent=2, allow_nan=False)
    sys.stdout.write(text + "\n")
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


# what a command-line quantity may be, with the unit its option is stated in
_OPTION_UNITS = {
    "speed": ("SPEED", "rpm", 60.0 / (2.0 * math.pi)),
    "angle": ("ANGLE", "deg", 180.0 / math.pi),
}


def option_quantity(text: str, option: str, kind: str, as_json: bool = False) -> float:
    """A command-line quantity in the unit its option is stated in (rpm for ``kind`` "speed", deg for
    "angle"), read as the spec file reads one: a bare number in that unit, or a number with a unit
    ('570 rpm', '59.7 rad/s', '0.1 rad'). Anything else is exit 2 naming the option."""
    from shaftcheck.spec import units

    name, unit, from_si = _OPTION_UNITS[kind]
    try:
        return units.to_si(text.strip(), getattr(units, name)) * from_si
    except ValueError as exc:
        fail(f"{option} {text!r}: {exc} (a number of {unit}, or one with a unit)", Exit.BAD_INPUT, as_json)


def warn_if_large_inclination(beta_deg: float, option: str = "--beta") -> None:
    """On stderr, the spec's warning for a joint angle above 15 deg (docs/input.md, "Warnings"), for an
    inclination given on the command line (stdout stays machine-readable with --json)."""
    from shaftcheck.spec.checks import BETA_WARN

    if math.radians(beta_deg) > BETA_WARN:
        console.print(
            f"warning: {option} {beta_deg:.4g} deg is large for a marine Cardan shaft (above 15 deg): check "
            "the maker's permissible angle at this speed",
            markup=False,
            highlight=False,
        )


def os_reason(exc: OSError) -> str:
    """An OSError in words: the system's message, and the file it names when there is one."""
    reason = exc.strerror or str(exc)
    return f"{reason} ({exc.filename})" if exc.filename else reason


def output_directory_problem(path: Path) -> str | None:
    """Why no file can be written into the directory ``path``, or None when files can.

    The directory (and any missing parent) is created; then a temporary probe file is created in it
    and removed again, so that a directory that exists but refuses new files (permissions, a read-only
    or full file system) is found as well. Meant to run before any analysis, so that an unusable
    ``--out`` is reported at once rather than after the scan."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".shaftcheck-probe-", suffix=".part", dir=path)
    except OSError as exc:
        name = None if exc.filename is None else Path(os.fsdecode(exc.filename))
        if name is None or path in (name, name.parent):  # the directory or the probe: already named
            return exc.strerror or str(exc)
        return os_reason(exc)  # a parent directory
    try:
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        return f"the probe file could not be removed: {os_reason(exc)}"
    return None


def check_output_directory(path: Path, as_json: bool = False, what: str = "the output directory") -> None:
    """Create ``path`` and make sure files can be written into it; else exit 2 (bad input) with
    ``cannot write to <what> '...': <reason>``."""
    problem = output_directory_problem(path)
    if problem is not None:
        fail(f"cannot write to {what} {str(path)!r}: {problem}", Exit.BAD_INPUT, as_json)


@contextlib.contextmanager
def deferred_sigint() -> Iterator[None]:
    """Hold Ctrl-C (SIGINT) back while the block runs; act on it when the block has finished.

    For a short step that must not be cut in two, such as renaming a finished set of output files into
    place. A SIGINT that arrives meanwhile is remembered and delivered to the previous handler at the
    end (Python's default handler raises KeyboardInterrupt there). If the block raises, its exception
    wins. Signal handlers can only be set in the main thread, and a SIGINT that is ignored stays
    ignored: in both cases the block simply runs."""
    previous = signal.getsignal(signal.SIGINT)
    if threading.current_thread() is not threading.main_thread() or previous in (signal.SIG_IGN, None):
        yield
        return
    caught: list[int] = []
    signal.signal(signal.SIGINT, lambda signum, _frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught:
        if not callable(previous):  # SIG_DFL: the process would have stopped; stop the Python way
            raise KeyboardInterrupt
        previous(signal.SIGINT, None)  # Python's default handler raises KeyboardInterrupt
