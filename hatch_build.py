"""Wheel build hook: compile the solver kernels into the wheel (docs/performance.md, "Compilation and
its cache").

``pip install .`` builds a wheel; this hook runs ``python -m shaftcheck.precompile`` on the source
tree in the build environment (which holds the runtime dependencies it imports, with the project's
own specifiers, so in the versions the installation resolves too) and puts the compiled kernels into
the wheel as ``shaftcheck/_kernels/<solver hash>/``. The first import of ``shaftcheck.solver`` copies
them into the per-user kernel cache, so the first analysis after installation does not compile.
Numba keys every cached kernel by its version and the processor: a wheel installed on another
machine, or next to another numba, compiles on first use as it would without this hook.

Skipped for editable installs (the sources change; they compile on first use) and when
``SHAFTCHECK_PRECOMPILE=0``. A failure to compile never fails the build: the wheel is then built
without kernels and says why.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from hatchling.builders.hooks.plugin.interface import BuildHookInterface


class KernelBuildHook(BuildHookInterface):
    PLUGIN_NAME = "custom"

    def initialize(self, version: str, build_data: dict[str, Any]) -> None:
        self._kernels: Path | None = None
        if self.target_name != "wheel" or version == "editable":
            return
        if os.environ.get("SHAFTCHECK_PRECOMPILE", "1").strip().lower() in ("0", "no", "false", "off"):
            self.app.display_info("shaftcheck: SHAFTCHECK_PRECOMPILE=0, kernels not compiled into the wheel")
            return
        out = Path(tempfile.mkdtemp(prefix="shaftcheck-kernels-"))
        self._kernels = out
        # the source tree first; pip's build environment reaches the interpreter through PYTHONPATH too
        path = [self.root, *(p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)]
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(path)}
        env.pop("SHAFTCHECK_CACHE_DIR", None)
        self.app.display_info("shaftcheck: compiling the solver kernels into the wheel (about 2 min)")
        proc = subprocess.run(
            [sys.executable, "-m", "shaftcheck.precompile", str(out)],
            cwd=self.root,
            env=env,
            capture_output=True,
            text=True,
            check=False,
        )
        stamps = [d for d in out.iterdir() if d.is_dir()] if out.is_dir() else []
        if proc.returncode != 0 or len(stamps) != 1:
            tail = "\n".join((proc.stderr or proc.stdout or "").strip().splitlines()[-8:])
            self.app.display_warning(
                "shaftcheck: the solver kernels could not be compiled into the wheel; they will be compiled "
                f"on first use (exit {proc.returncode}):\n{tail}"
            )
            return
        self.app.display_info(proc.stdout.strip())
        build_data["force_include"][str(stamps[0])] = f"shaftcheck/_kernels/{stamps[0].name}"

    def finalize(self, version: str, build_data: dict[str, Any], artifact_path: str) -> None:
        if getattr(self, "_kernels", None) is not None:
            shutil.rmtree(self._kernels, ignore_errors=True)
