"""Every command's --help renders cleanly: no type placeholder on a flag, every option's help text
printed whole (brackets such as '[rpm]' kept, not eaten as markup), wrapped at word boundaries."""

from __future__ import annotations

from typing import Any

import pytest
import typer
from typer.testing import CliRunner

from shaftcheck.cli import app


def _commands() -> list[tuple[list[str], Any]]:
    root = typer.main.get_command(app)
    out: list[tuple[list[str], Any]] = [([], root)]
    stack = [([], root)]
    while stack:
        path, cmd = stack.pop()
        if hasattr(cmd, "commands"):  # a group (Typer bundles its own click)
            for name, sub in cmd.commands.items():
                out.append(([*path, name], sub))
                stack.append(([*path, name], sub))
    return out


COMMANDS = _commands()


def test_every_command_is_found() -> None:
    names = {" ".join(p) for p, _ in COMMANDS}
    assert {"run", "simulate", "modes", "excitation", "report", "diff", "validate", "rules"} <= names


@pytest.mark.parametrize(("path", "cmd"), COMMANDS, ids=[" ".join(p) or "shaftcheck" for p, _ in COMMANDS])
def test_help_renders_every_option_whole(path: list[str], cmd: Any) -> None:
    r = CliRunner().invoke(app, [*path, "--help"], env={"COLUMNS": "100"}, terminal_width=100)
    assert r.exit_code == 0, r.output
    text = r.output
    assert "<bool>" not in text  # a flag takes no value
    assert all(len(line) <= 100 for line in text.splitlines()), text
    flat = " ".join(text.split())
    for param in cmd.params:
        if param.param_type_name != "option" or not getattr(param, "help", None) or param.hidden:
            continue
        assert " ".join(param.help.split()) in flat, (param.name, param.help)
