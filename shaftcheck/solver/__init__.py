"""The solver stage: compiled kernels (numba) that see arrays and named records only.

Importing this package configures numba once, before any kernel is compiled (docs/performance.md,
"Compilation and its cache"):

* **Vector width.** On a processor with AVX-512, LLVM's default for Skylake-class cores is to keep to
  256-bit vectors; the lane loops of the kernels run 1.6x faster with 512-bit ones, so the host's
  feature string is given to numba with ``-prefer-256-bit`` (``NUMBA_CPU_FEATURES``). Vector width
  does not change a result: every lane loop is element-wise. Not done when the user has set
  ``NUMBA_CPU_FEATURES`` or numba was imported before shaftcheck.
* **Where compiled code is cached.** The kernels are compiled on first use and cached in a per-user
  directory, ``$SHAFTCHECK_CACHE_DIR`` or ``$XDG_CACHE_HOME/shaftcheck/numba`` (default
  ``~/.cache/shaftcheck/numba``), never inside the installed package (which may be read-only). The
  cache is keyed by a hash of the content of the kernel modules (``KERNEL_MODULES``: every file
  numba compiles from, and ``records.py`` whose constants are compiled in), instead of each file's
  path and modification time: a new virtual environment with the same kernels reuses it, a change to
  any kernel file (which numba's own scheme would miss when a kernel calls into another file)
  compiles everything again, and a change to the Python around them (``run.py``, ``result.py``, ...)
  does not (tests/test_lanemath.py checks that the list is closed under the kernels' imports). Numba
  itself keys each entry by its version and the processor. The
  kernels of the eight most recently used solver versions are kept; older ones are removed. When
  that directory cannot be created or written, numba's own rules apply (next to the source if
  writable, else its user-wide cache).
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path


def cache_directory() -> Path:
    """The per-user directory for compiled kernels (see the module docstring)."""
    explicit = os.environ.get("SHAFTCHECK_CACHE_DIR")
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shaftcheck" / "numba"


# compiled kernels of this many solver versions are kept side by side (each a few MB)
KEEP_SOLVER_VERSIONS = 8


def _prune_old_kernels(current: Path) -> None:
    """Mark ``current`` as used now and remove the kernel directories of all but the
    KEEP_SOLVER_VERSIONS most recently used solver versions (best effort: another process may be
    using or removing one at the same moment, which only costs it a compilation)."""
    import shutil

    try:
        os.utime(current)
        siblings = [d for d in current.parent.iterdir() if d.is_dir() and len(d.name) == len(current.name)]
        siblings.sort(key=lambda d: d.stat().st_mtime, reverse=True)
    except OSError:
        return
    for old in siblings[KEEP_SOLVER_VERSIONS:]:
        if old != current:
            shutil.rmtree(old, ignore_errors=True)


def _configure_vector_width() -> None:
    if "numba" in sys.modules or "NUMBA_CPU_FEATURES" in os.environ:
        return
    try:
        import llvmlite.binding as llvm

        features = llvm.get_host_cpu_features().flatten()
    except Exception:  # pragma: no cover - llvmlite always comes with numba
        return
    if "+avx512f" in features.split(","):
        os.environ["NUMBA_CPU_FEATURES"] = features + ",-prefer-256-bit"


# the modules numba compiles kernels from, and the records module whose constants they compile in
KERNEL_MODULES = ("lanemath", "linalg", "march", "newton", "records", "residual")


def _install_cache_locator() -> None:
    """Register a numba cache locator for shaftcheck's own modules (module docstring)."""
    try:
        from numba.core import caching
    except Exception:  # pragma: no cover
        return
    solver_dir = Path(__file__).resolve().parent
    try:
        digest = hashlib.sha256()
        for name in sorted(KERNEL_MODULES):
            source = solver_dir / f"{name}.py"
            digest.update(source.name.encode())
            digest.update(source.read_bytes())
        stamp = digest.hexdigest()[:20]
    except OSError:
        return
    root = cache_directory() / stamp
    try:
        root.mkdir(parents=True, exist_ok=True)
        probe = root / f".probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError:
        return  # not writable: numba's own locators apply
    _prune_old_kernels(root)

    class ContentCacheLocator(caching._CacheLocator):
        """Cache files of a shaftcheck kernel module in ``root/<solver hash>/<module>``."""

        def __init__(self, py_func, py_file):
            self._py_file = py_file
            self._stamp = stamp
            self._cache_path = str(root / Path(py_file).stem)

        def ensure_cache_path(self):
            os.makedirs(self._cache_path, exist_ok=True)

        def get_cache_path(self):
            return self._cache_path

        def get_source_stamp(self):
            return self._stamp

        def get_disambiguator(self):
            return Path(self._py_file).stem

        @classmethod
        def from_function(cls, py_func, py_file):
            try:
                if not Path(py_file).resolve().is_relative_to(solver_dir):
                    return None
                return cls(py_func, py_file)
            except OSError:
                return None

    impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl
    if not any(getattr(c, "__name__", "") == "ContentCacheLocator" for c in impl._locator_classes):
        impl._locator_classes.insert(0, ContentCacheLocator)


_configure_vector_width()
_install_cache_locator()
