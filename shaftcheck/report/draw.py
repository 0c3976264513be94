"""Drawing the dossier's figures: figure jobs, a process pool, and a content-addressed figure cache.

The context builder (:mod:`shaftcheck.report.context`) does not draw: it describes each figure as a
:class:`FigureJob` — the name of a figure function of :mod:`shaftcheck.report.figures` and the plain
data of the results document it draws (lists, numbers, strings, mappings). :class:`FigureDrawer`
turns the jobs into SVG text (:func:`shaftcheck.report.svg.draw_svg`, ids not yet prefixed):

* from the figure cache when a cache directory is given and holds the figure;
* else drawn, in a pool of worker processes when more than one figure is missing and more than one
  worker is allowed (default ``os.cpu_count()``), else in this process.

Each figure is drawn on its own, from its job alone, with the same matplotlib settings, so the SVG of
a figure is the same byte for byte whichever process draws it, in whatever order (tests/test_report.py
compares a parallel, a serial and a cached render).

Cache key: SHA-256 of :data:`FIGURE_CODE_VERSION`, the versions of matplotlib and numpy, the source
text of the figure code (this package's ``figures.py``, ``svg.py`` and ``draw.py`` and the plot methods'
modules ``shaftcheck/model/modes.py`` and ``campbell.py``), the figure function's name and its input data
as JSON (float repr round-trips, so two inputs that differ in any number have different keys). Any
edit of the figure code therefore misses the cache; :data:`FIGURE_CODE_VERSION` is for a change that
the source text does not show (bump it then). An entry is ``<cache>/figures/<key[:2]>/<key>.svg``: the
SHA-256 of the SVG text on the first line, then the text; a damaged entry is drawn again and
rewritten. The cache is an accelerator only: a directory that cannot be read or written is drawn
around (the render never fails because of it), and ``stats`` says what happened.
"""

from __future__ import annotations

import functools
import hashlib
import json
import multiprocessing
import os
import sys
import threading
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shaftcheck.atomic import write_text

# bump when the drawn figures change without a change of the source files named in the module docstring
FIGURE_CODE_VERSION = "dossier-figures/1"
CACHE_SUBDIR = "figures"

# relative drawing cost of the figure functions (measured on the main example), to hand the longest
# figures out first so that no worker is left with a long one at the end
_COST = {"band_amplitude_figure": 4.0, "modes_figure": 2.0, "speed_sweep_figure": 1.6}


@dataclass(frozen=True)
class FigureJob:
    """One figure to draw: ``figures.<function>(*args, **kwargs)``; args are plain document data."""

    function: str
    args: tuple[Any, ...] = ()
    kwargs: Mapping[str, Any] = field(default_factory=dict)


def _json_default(obj: Any) -> Any:
    if hasattr(obj, "tolist"):  # numpy arrays and scalars
        return obj.tolist()
    raise TypeError(f"figure input of type {type(obj).__name__} has no JSON form")


@functools.cache
def code_version() -> str:
    """SHA-256 over everything, besides its input, that a drawn figure depends on (module docstring)."""
    import matplotlib
    import numpy

    import shaftcheck.model.campbell as campbell
    import shaftcheck.model.modes as modes
    import shaftcheck.report.figures as figures
    import shaftcheck.report.svg as svg

    h = hashlib.sha256()
    for part in (FIGURE_CODE_VERSION, matplotlib.__version__, numpy.__version__):
        h.update(part.encode() + b"\0")
    for module in (figures, svg, sys.modules[__name__], modes, campbell):
        h.update(Path(str(module.__file__)).read_bytes() + b"\0")
    return h.hexdigest()


def job_key(job: FigureJob) -> str | None:
    """The cache key of ``job`` (module docstring); None when its input has no JSON form (not cached)."""
    try:
        data = json.dumps(
            [job.function, list(job.args), dict(job.kwargs)],
            separators=(",", ":"),
            ensure_ascii=False,
            default=_json_default,
        )
    except (TypeError, ValueError):
        return None
    h = hashlib.sha256()
    h.update(code_version().encode() + b"\0")
    h.update(data.encode("utf-8"))
    return h.hexdigest()


def draw_job(job: FigureJob) -> str:
    """The SVG of one figure job (:func:`shaftcheck.report.svg.draw_svg`, ids not prefixed).

    matplotlib's defaults plus the dossier's settings, whatever the user's matplotlibrc says: text
    properties are fixed when an artist is created, so the figure is built inside them too.
    """
    import matplotlib
    import matplotlib.style

    from shaftcheck.report import figures
    from shaftcheck.report.svg import SVG_RC, draw_svg

    function = getattr(figures, job.function, None)
    if function is None or job.function.startswith("_"):
        raise ValueError(f"no dossier figure function {job.function!r}")
    with matplotlib.style.context("default"), matplotlib.rc_context(SVG_RC):
        return draw_svg(function(*job.args, **dict(job.kwargs)))


def _pool_context() -> Any:
    """fork where it is safe and cheap (Linux, no other Python thread: a worker starts in milliseconds
    with everything imported); else forkserver or spawn (a worker then imports matplotlib, ~2 s)."""
    methods = multiprocessing.get_all_start_methods()
    if sys.platform == "linux" and "fork" in methods and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


class FigureDrawer:
    """Draws figure jobs into SVG text, through the figure cache and a process pool (module docstring).

    Parameters
    ----------
    cache_dir : directory of the figure cache (entries in ``cache_dir/figures``); None: no cache
    workers : largest number of worker processes (default ``os.cpu_count()``); 1 draws in this process
    """

    def __init__(self, cache_dir: str | os.PathLike[str] | None = None, workers: int | None = None):
        self.directory = Path(cache_dir) / CACHE_SUBDIR if cache_dir is not None else None
        self.workers = max(1, int(workers if workers is not None else (os.cpu_count() or 1)))
        self.stats = {"figures": 0, "hits": 0, "drawn": 0, "workers": 0, "cache_errors": 0}

    # ---- cache ----------------------------------------------------------------------------------
    def _path(self, key: str) -> Path:
        assert self.directory is not None
        return self.directory / key[:2] / f"{key}.svg"

    def _get(self, key: str | None) -> str | None:
        if self.directory is None or key is None:
            return None
        try:
            blob = self._path(key).read_text(encoding="utf-8")
        except FileNotFoundError:
            return None
        except (OSError, UnicodeDecodeError):
            self.stats["cache_errors"] += 1
            return None
        digest, _, text = blob.partition("\n")
        if hashlib.sha256(text.encode("utf-8")).hexdigest() != digest or not (
            text.startswith("<svg") and text.endswith("</svg>")
        ):
            self.stats["cache_errors"] += 1  # damaged: drawn again and rewritten
            return None
        return text

    def _put(self, key: str | None, text: str) -> None:
        if self.directory is None or key is None:
            return
        digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
        try:
            write_text(self._path(key), f"{digest}\n{text}")
        except OSError:
            self.stats["cache_errors"] += 1

    # ---- drawing --------------------------------------------------------------------------------
    def draw(self, jobs: Sequence[FigureJob]) -> list[str]:
        """The SVG text of every job, in the order of ``jobs``."""
        keys = [job_key(j) for j in jobs]
        out: list[str | None] = [self._get(k) for k in keys]
        missing = [i for i, svg in enumerate(out) if svg is None]
        self.stats["figures"] += len(jobs)
        self.stats["hits"] += len(jobs) - len(missing)
        self.stats["drawn"] += len(missing)
        workers = min(self.workers, len(missing))
        if workers > 1:
            self.stats["workers"] = max(self.stats["workers"], workers)
            for i, svg in self._draw_parallel([jobs[i] for i in missing], missing, workers):
                out[i] = svg
                self._put(keys[i], svg)
        else:
            for i in missing:
                out[i] = draw_job(jobs[i])
                self._put(keys[i], out[i])
        return [str(svg) for svg in out]

    @staticmethod
    def _draw_parallel(
        jobs: Sequence[FigureJob], index: Sequence[int], workers: int
    ) -> list[tuple[int, str]]:
        from concurrent.futures import ProcessPoolExecutor
        from concurrent.futures.process import BrokenProcessPool

        # longest first; ties in document order (the order of the results never depends on this)
        order = sorted(range(len(jobs)), key=lambda k: (-_COST.get(jobs[k].function, 1.0), k))
        try:
            with ProcessPoolExecutor(max_workers=workers, mp_context=_pool_context()) as pool:
                futures = [(index[k], pool.submit(draw_job, jobs[k])) for k in order]
                try:
                    return [(i, f.result()) for i, f in futures]
                except BaseException:
                    for _, f in futures:
                        f.cancel()
                    raise
        except (BrokenProcessPool, OSError):
            # no pool here (no process may be started) or a worker died (killed, out of memory): the
            # same figures drawn in this process give the same SVG
            return [(index[k], draw_job(jobs[k])) for k in range(len(jobs))]
