"""The ``shaftcheck`` command line (Typer). Thin: parse, call the library, print, exit code.

Each group of commands lives in its own module and registers itself on ``app``.
"""

from __future__ import annotations

from importlib import import_module

import typer

from shaftcheck._version import __version__

app = typer.Typer(
    name="shaftcheck",
    help="Propeller-ice transient analysis of ship shaft lines (FSICR 2017 / IACS UR I3 Rev.2), "
    "with Cardan joints, rule checks and a class-submission dossier.",
    no_args_is_help=True,
    # plain help (no rich markup): flags show no "<bool>" type, "[rpm]" stays text, paragraphs wrap whole
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
    add_completion=False,
)


def _version_callback(value: bool) -> None:
    if value:
        typer.echo(f"shaftcheck {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version_callback, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """shaftcheck command line."""


# command modules, in the order they appear in --help; a module that is not there yet is skipped
_COMMAND_MODULES = (
    "shaftcheck.cli.spec_cmds",  # validate, init
    "shaftcheck.cli.rules_cmds",  # rules, excitation
    "shaftcheck.cli.model_cmds",  # modes
    "shaftcheck.cli.solver_cmds",  # simulate
    "shaftcheck.cli.run_cmds",  # run, diff
    "shaftcheck.cli.report_cmds",  # report
)

for _mod in _COMMAND_MODULES:
    try:
        import_module(_mod)
    except ModuleNotFoundError as _exc:  # only a missing command module is tolerated
        if _exc.name != _mod:
            raise


def main() -> None:
    """Console-script entry point."""
    app()
