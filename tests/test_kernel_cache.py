"""Compiled kernels: seeded from the wheel into the per-user cache, and nothing compiled after a wheel
install (docs/performance.md, "Compilation and its cache").

The wheel checks need the package as .ci/run installs it (a wheel, not editable); they ask a separate
interpreter in isolated mode (``-I``), as tests/test_install.py does, so that the installed package is
imported and not the checkout."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from installed import editable_install

from shaftcheck.solver import kernel_stamp, seed_from_bundled

REPO = Path(__file__).resolve().parent.parent


def test_seeding_copies_data_before_indexes_keeps_what_the_cache_has_and_runs_once(tmp_path, monkeypatch):
    src = tmp_path / "bundled"
    (src / "march").mkdir(parents=True)
    (src / "newton").mkdir()
    for name, text in (
        ("march/march.march-march.py311.nbi", "index"),
        ("march/march.march-march.py311.1.nbc", "data"),
        ("newton/newton.solve_step-newton.py311.nbi", "index"),
        ("newton/newton.solve_step-newton.py311.1.nbc", "data"),
        ("march/.seeded", ""),
        ("march/notes.txt", "not a kernel file"),
    ):
        (src / name).write_text(text)
    root = tmp_path / "cache"
    (root / "newton").mkdir(parents=True)
    (root / "newton" / "newton.solve_step-newton.py311.nbi").write_text("the user's own")
    order: list[str] = []
    real_replace = os.replace

    def recording_replace(a, b):
        order.append(Path(b).name)
        real_replace(a, b)

    monkeypatch.setattr(os, "replace", recording_replace)
    assert seed_from_bundled(root, src) == 3
    assert (root / "newton" / "newton.solve_step-newton.py311.nbi").read_text() == "the user's own"
    assert (root / "march" / "march.march-march.py311.nbi").read_text() == "index"
    assert not (root / "march" / "notes.txt").exists() and not (root / "march" / ".seeded").exists()
    assert [n.endswith(".nbi") for n in order] == [False, False, True]  # data first, then the index
    assert not list(root.rglob("*.tmp"))
    assert (root / ".seeded").exists()
    (root / "march" / "march.march-march.py311.nbi").unlink()
    assert seed_from_bundled(root, src) == 0  # once per cache directory
    assert seed_from_bundled(tmp_path / "other", None) == 0


def _wheel_install() -> None:
    if editable_install():
        pytest.skip("editable install: kernels compile on first use (a wheel install is checked in .ci/run)")


PROBE = """
import json, sys, time
import shaftcheck.solver  # first: it configures numba (vector width, cache) before numba is imported
from numba.core import event
compiled = []
class Count(event.Listener):
    def on_start(self, ev):
        pass
    def on_end(self, ev):
        compiled.append(str(ev.data.get("dispatcher")))
event.register("numba:compile", Count())
from shaftcheck.model import build_model
from shaftcheck.pipeline import simulate_point
from shaftcheck.resources import examples_dir
from shaftcheck.solver import bundled_kernels, kernel_stamp
from shaftcheck.spec import load_spec
t0 = time.perf_counter()
spec = load_spec(examples_dir() / "polar_tug.yaml")
line = build_model(spec)
simulate_point(spec, line, 1, 507.0, 0.0, None)
print(json.dumps({"stamp": kernel_stamp(), "bundled": str(bundled_kernels(kernel_stamp())),
                  "package": shaftcheck.__file__, "compiled": compiled,
                  "seconds": time.perf_counter() - t0}))
"""


def test_a_wheel_install_compiles_nothing_for_its_first_simulation(tmp_path):
    _wheel_install()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "NUMBA_"))}
    env["SHAFTCHECK_CACHE_DIR"] = str(tmp_path / "empty-kernel-cache")
    r = subprocess.run(
        [sys.executable, "-I", "-c", PROBE],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    package = Path(out["package"]).parent
    assert REPO not in package.parents, out
    assert out["stamp"] == kernel_stamp()  # the wheel was built from these kernel sources
    assert Path(out["bundled"]) == package / "_kernels" / out["stamp"], out
    assert out["compiled"] == [], out


def test_the_wheel_build_compiles_with_the_runtime_dependencies_as_the_project_declares_them():
    """The build hook's environment must resolve numba and numpy as the installation does: its
    dependencies are runtime dependencies, with the same specifiers."""
    import tomllib

    project = tomllib.loads((REPO / "pyproject.toml").read_text())
    hook = project["tool"]["hatch"]["build"]["targets"]["wheel"]["hooks"]["custom"]
    runtime = set(project["project"]["dependencies"])
    assert hook["path"] == "hatch_build.py" and (REPO / hook["path"]).is_file()
    assert {"numba>=0.59", "numpy>=1.26", "llvmlite"} <= set(hook["dependencies"])
    assert set(hook["dependencies"]) <= runtime, set(hook["dependencies"]) - runtime
    assert "hatch_build.py" in project["tool"]["hatch"]["build"]["targets"]["sdist"]["include"]


def test_a_run_that_will_compile_says_so_once_the_cache_holds_the_kernels_it_does_not(tmp_path, monkeypatch):
    from shaftcheck.solver import compile_notice, kernels_cached

    monkeypatch.setenv("SHAFTCHECK_CACHE_DIR", str(tmp_path))
    assert not kernels_cached()
    line = compile_notice()
    assert line is not None and "compiling the solver kernels" in line and str(tmp_path) in line
    (tmp_path / kernel_stamp() / "march").mkdir(parents=True)
    (tmp_path / kernel_stamp() / "march" / "march.march-march.py311.nbi").write_bytes(b"")
    assert kernels_cached() and compile_notice() is None
