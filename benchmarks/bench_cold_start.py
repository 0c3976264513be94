"""Cold start: the first ``shaftcheck simulate`` after ``pip install .`` in a fresh virtual environment,
with an empty compiled-kernel cache (so every kernel is compiled), then the same command again (the
kernels loaded from the cache), then once more from a second fresh environment sharing the cache.

    python benchmarks/bench_cold_start.py [--keep]

Creates the environments under a temporary directory (removed unless ``--keep``); the install itself
is not timed. The kernel cache of the runs is a fresh directory given by ``SHAFTCHECK_CACHE_DIR``, so
the user's own cache is neither used nor touched.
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


def _venv(where: Path) -> Path:
    subprocess.run([sys.executable, "-m", "venv", str(where)], check=True)
    py = where / "bin" / "python"
    subprocess.run([str(py), "-m", "pip", "install", "-q", str(ROOT)], check=True, stdout=subprocess.DEVNULL)
    return where / "bin" / "shaftcheck"


def _timed(exe: Path, env: dict[str, str], cwd: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([str(exe), *COMMAND], check=True, env=env, cwd=cwd, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="shaftcheck-cold-"))
    try:
        exe = _venv(tmp / "venv1")
        env = {**os.environ, "SHAFTCHECK_CACHE_DIR": str(tmp / "kernel-cache")}
        env.pop("PYTHONPATH", None)
        first = _timed(exe, env, tmp)
        second = _timed(exe, env, tmp)
        exe2 = _venv(tmp / "venv2")
        other = _timed(exe2, env, tmp)
        entries = sum(1 for _ in (tmp / "kernel-cache").rglob("*.nbc"))
        print_facts()
        shown = [COMMAND[0], "examples/polar_tug.yaml", *COMMAND[2:]]
        print(f"    command: shaftcheck {' '.join(shown)}")
        print(f"first run, empty kernel cache (compiles): {first:.1f} s")
        print(f"second run, same venv (kernels from the cache): {second:.1f} s")
        print(f"a second fresh venv, same cache (reused, content-addressed): {other:.1f} s")
        print(f"compiled kernels in the cache: {entries} entries under {tmp / 'kernel-cache'}")
    finally:
        if not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
