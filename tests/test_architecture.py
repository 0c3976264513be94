"""Layering (README, "Layout"): lower stages never import higher ones; the solver sees arrays only.

Checked statically on the source (imports anywhere in a module, including inside functions)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "shaftcheck"

# stage -> shaftcheck modules it must not import (prefix match)
FORBIDDEN = {
    "solver": [
        "shaftcheck.spec",
        "shaftcheck.rules",
        "shaftcheck.excitation",
        "shaftcheck.scan",
        "shaftcheck.verdict",
        "shaftcheck.report",
        "shaftcheck.cli",
        "shaftcheck.pipeline",
        "shaftcheck.model.assemble",
        "shaftcheck.model.modes",
        "shaftcheck.model.campbell",
        "shaftcheck.model.shaftline",
        "shaftcheck.model.compiled",
    ],
    "scan": [
        "shaftcheck.spec",
        "shaftcheck.rules",
        "shaftcheck.excitation",
        "shaftcheck.model",
        "shaftcheck.verdict",
        "shaftcheck.report",
        "shaftcheck.cli",
        "shaftcheck.pipeline",
    ],
    "model": [
        "shaftcheck.spec.loader",
        "shaftcheck.scan",
        "shaftcheck.verdict",
        "shaftcheck.report",
        "shaftcheck.cli",
        "shaftcheck.pipeline",
        "yaml",
    ],
    "rules": [
        "shaftcheck.model",
        "shaftcheck.scan",
        "shaftcheck.solver",
        "shaftcheck.verdict",
        "shaftcheck.report",
        "shaftcheck.cli",
        "shaftcheck.pipeline",
    ],
    "excitation": [
        "shaftcheck.scan",
        "shaftcheck.solver",
        "shaftcheck.verdict",
        "shaftcheck.report",
        "shaftcheck.cli",
        "shaftcheck.pipeline",
    ],
    "spec": [
        "shaftcheck.model",
        "shaftcheck.scan",
        "shaftcheck.solver",
        "shaftcheck.verdict",
        "shaftcheck.report",
        "shaftcheck.cli",
        "shaftcheck.pipeline",
        "shaftcheck.excitation",
    ],
    "report": [
        "shaftcheck.solver",
        "shaftcheck.scan.runner",
        "shaftcheck.scan.unit",
        "shaftcheck.pipeline",
        "shaftcheck.cli",
    ],
    "verdict": ["shaftcheck.report", "shaftcheck.cli"],
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
    return out


@pytest.mark.parametrize("stage", sorted(FORBIDDEN))
def test_stage_does_not_import_higher_stages(stage):
    bad = []
    for path in sorted((PKG / stage).rglob("*.py")):
        for mod in _imports(path):
            for forbidden in FORBIDDEN[stage]:
                if mod == forbidden or mod.startswith(forbidden + "."):
                    bad.append(f"{path.relative_to(PKG.parent)} imports {mod}")
    assert not bad, "\n".join(bad)


def test_solver_kernel_imports_only_numpy_numba_and_its_own_modules():
    """The compiled kernels see arrays and named records only (no spec, model, rules or files)."""
    kernel = ("lanemath.py", "linalg.py", "march.py", "newton.py", "records.py", "residual.py", "system.py")
    allowed = {f"shaftcheck.solver.{name[:-3]}" for name in kernel} | {"shaftcheck.solver"}
    for name in kernel:
        mods = {m for m in _imports(PKG / "solver" / name) if m.startswith("shaftcheck")}
        assert mods <= allowed, (name, mods)
        third = {m.split(".")[0] for m in _imports(PKG / "solver" / name)} - {"shaftcheck", "__future__"}
        assert third <= {"numpy", "numba", "math", "typing", "dataclasses"}, (name, third)
