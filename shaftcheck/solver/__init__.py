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
* **Kernels compiled at installation.** A wheel built by ``pip install .`` carries the kernels
  compiled for the building machine (``hatch_build.py``, ``shaftcheck.precompile``) in
  ``shaftcheck/_kernels/<solver hash>/``; the first import copies them into the per-user directory
  (the package directory is only read), so the first analysis does not compile. Where numba's key
  does not match (another processor, another numba version), it compiles as without them.
"""

from __future__ import annotations

import functools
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


def bundled_kernels(stamp: str) -> Path | None:
    """The kernels compiled into an installed wheel for this solver version (``hatch_build.py``):
    ``shaftcheck/_kernels/<stamp>`` of this package, else of a shaftcheck installed on ``sys.path``
    (a source checkout run next to its installed wheel: the content hash makes them the same
    kernels). None when there are none."""
    here = Path(__file__).resolve().parent.parent / "_kernels" / stamp
    candidates = [here] + [Path(p) / "shaftcheck" / "_kernels" / stamp for p in sys.path if p]
    for c in candidates:
        try:
            if c.is_dir():
                return c
        except OSError:
            continue
    return None


# written into a per-user kernel directory once it has been seeded from the bundled kernels
SEED_MARKER = ".seeded"


def seed_from_bundled(root: Path, src: Path | None) -> int:
    """Copy the bundled kernels ``src`` of this solver version into the per-user cache ``root`` once
    (the installed package is only read); returns the number of files copied. Files the cache has
    are kept; each file is written under a temporary name and renamed, data files before the
    indexes that name them, so that a process reading the cache meanwhile finds whole files or
    none (and then compiles)."""
    marker = root / SEED_MARKER
    if src is None or marker.exists():
        return 0
    import shutil

    copied = 0
    try:
        files = sorted(f for f in src.rglob("*") if f.is_file() and f.suffix in (".nbc", ".nbi"))
        files.sort(key=lambda f: f.suffix == ".nbi")  # data (.nbc) first, indexes last
        for f in files:
            dst = root / f.relative_to(src)
            if dst.exists():
                continue
            dst.parent.mkdir(parents=True, exist_ok=True)
            tmp = dst.with_name(f".{dst.name}.{os.getpid()}.tmp")
            shutil.copyfile(f, tmp)
            os.replace(tmp, dst)
            copied += 1
        marker.write_bytes(b"")
    except OSError:
        pass  # best effort: what is missing is compiled on first use
    return copied


# the modules numba compiles kernels from, and the records module whose constants they compile in
KERNEL_MODULES = ("lanemath", "linalg", "march", "newton", "records", "residual")


@functools.cache
def kernel_stamp() -> str:
    """The solver version of the compiled kernels: a hash of the content of KERNEL_MODULES (computed
    once per process: the import and the compile notice both ask)."""
    solver_dir = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for name in sorted(KERNEL_MODULES):
        source = solver_dir / f"{name}.py"
        digest.update(source.name.encode())
        digest.update(source.read_bytes())
    return digest.hexdigest()[:20]


def kernels_cached() -> bool:
    """Whether the per-user cache holds compiled kernels of this solver version (an index of
    ``march``, the largest); False means the first analysis of this process compiles them."""
    try:
        return any((cache_directory() / kernel_stamp() / "march").glob("*.nbi"))
    except OSError:
        return False


def compile_notice() -> str | None:
    """A line for the user when the coming analysis will compile the kernels, else None."""
    if kernels_cached():
        return None
    return (
        "compiling the solver kernels for this machine: once, 1.5-2 minutes "
        f"(cached in {cache_directory()}; a wheel install from pip compiles them at installation)"
    )


def _install_cache_locator() -> None:
    """Register a numba cache locator for shaftcheck's own modules (module docstring)."""
    try:
        from numba.core import caching
    except Exception:  # pragma: no cover
        return
    solver_dir = Path(__file__).resolve().parent
    try:
        stamp = kernel_stamp()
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
    if not (root / SEED_MARKER).exists():  # seeded once: no search of sys.path at every import
        seed_from_bundled(root, bundled_kernels(stamp))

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
