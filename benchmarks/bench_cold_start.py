"""Cold start: the first ``shaftcheck simulate`` after ``pip install .`` in a fresh virtual environment
with an empty per-user kernel cache, the same command again, and the same two without the kernels
compiled at installation (``SHAFTCHECK_PRECOMPILE=0``: every kernel compiles on first use).

    python benchmarks/bench_cold_start.py [--keep]

Creates the environments under a temporary directory (removed unless ``--keep``) and times each
installation too (pip's own downloads come from its cache). Each environment's runs use a fresh kernel
cache given by ``SHAFTCHECK_CACHE_DIR``, so the user's own cache is neither used nor touched.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import print_facts

ROOT = Path(__file__).resolve().parent.parent
COMMAND = ["simulate", str(ROOT / "examples" / "polar_tug.yaml"), "--case", "1", "--speed", "507"]


def _venv(where: Path, precompile: bool) -> tuple[Path, float]:
    """A fresh venv with shaftcheck installed from the checkout; (its command, seconds to install)."""
    subprocess.run([sys.executable, "-m", "venv", str(where)], check=True)
    py = where / "bin" / "python"
    env = {**os.environ, "SHAFTCHECK_PRECOMPILE": "1" if precompile else "0"}
    env.pop("PYTHONPATH", None)
    t0 = time.perf_counter()
    subprocess.run(
        [str(py), "-m", "pip", "install", "-q", str(ROOT)],
        check=True,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    return where / "bin" / "shaftcheck", time.perf_counter() - t0


def _timed(exe: Path, env: dict[str, str], cwd: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([str(exe), *COMMAND], check=True, env=env, cwd=cwd, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="shaftcheck-cold-"))
    rows = []
    try:
        variants = (("kernels compiled at installation", True), ("SHAFTCHECK_PRECOMPILE=0", False))
        for label, precompile in variants:
            where = tmp / ("venv-precompiled" if precompile else "venv-plain")
            exe, install = _venv(where, precompile)
            env = {**os.environ, "SHAFTCHECK_CACHE_DIR": str(where / "kernel-cache")}
            env.pop("PYTHONPATH", None)
            first = _timed(exe, env, tmp)
            second = _timed(exe, env, tmp)
            rows.append((label, install, first, second))
        print_facts()
        shown = [COMMAND[0], "examples/polar_tug.yaml", *COMMAND[2:]]
        print(f"    command: shaftcheck {' '.join(shown)}")
        for label, install, first, second in rows:
            print(
                f"{label}: pip install . {install:.1f} s; first run, empty kernel cache {first:.1f} s; "
                f"second run {second:.1f} s"
            )
    finally:
        if not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
