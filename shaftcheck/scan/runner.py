"""Run every unit of a plan with the serial, process-pool or Dask executor, through the cache.

The unit of work is one (case, speed, beta0) point (shaftcheck.scan.unit.run_unit). Units are
independent and computed by the same compiled code whatever executes them, so the assembled result is
bit-identical for any executor and worker count; it is assembled in the plan's fixed unit order.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from multiprocessing import get_context
from typing import Any

import numpy as np

from shaftcheck.scan.cache import UnitCache, unit_key
from shaftcheck.scan.plan import ScanPlan
from shaftcheck.scan.unit import UnitResult, run_unit
from shaftcheck.solver.run import SOLVER_VERSION
from shaftcheck.solver.system import IceInput, SystemArrays

ProgressFn = Callable[[int, int, UnitResult | None], None]


@dataclass
class ScanInputs:
    """What every worker needs: the system, the coordinate speed ratios, the plan and the ice tables
    keyed by (case index, beta index)."""

    system: SystemArrays
    coord_ratios: np.ndarray
    plan: ScanPlan
    ice: dict[tuple[int, int], IceInput]

    def run(self, unit: tuple[int, int, int]) -> UnitResult:
        c, _, b = unit
        return run_unit(self.system, self.coord_ratios, self.plan, unit, self.ice[(c, b)])


# per-process copy of the inputs (set once by the pool initializer: the tables are not re-sent per task)
_WORKER_INPUTS: ScanInputs | None = None


def _init_worker(inputs: ScanInputs) -> None:
    global _WORKER_INPUTS
    _WORKER_INPUTS = inputs
    os.environ.setdefault("OMP_NUM_THREADS", "1")


def _work(unit: tuple[int, int, int]) -> UnitResult:
    assert _WORKER_INPUTS is not None, "worker not initialised"
    return _WORKER_INPUTS.run(unit)


def _dask_work(inputs: ScanInputs, unit: tuple[int, int, int]) -> UnitResult:
    return inputs.run(unit)


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


def run_units(
    inputs: ScanInputs,
    model_digest: str,
    executor: str = "processes",
    workers: int | None = None,
    cache_dir: str | os.PathLike[str] | None = None,
    dask_address: str | None = None,
    progress: ProgressFn | None = None,
) -> tuple[list[UnitResult], dict[str, Any]]:
    """Compute (or fetch from the cache) every unit of ``inputs.plan``; returns results in plan order
    and run statistics (computed, cached, corrupt entries, wall time, executor, workers)."""
    plan = inputs.plan
    units = plan.units()
    cache = UnitCache(cache_dir)
    plan_digest = plan.digest()
    keys = {u: unit_key(model_digest, plan_digest, SOLVER_VERSION, u) for u in units}
    results: dict[tuple[int, int, int], UnitResult] = {}
    t0 = time.perf_counter()
    todo = []
    for u in units:
        hit = cache.get(keys[u])
        if hit is not None:
            results[u] = hit
        else:
            todo.append(u)
    done = len(results)
    total = len(units)
    if progress:
        progress(done, total, None)

    def finished(u: tuple[int, int, int], r: UnitResult) -> None:
        nonlocal done
        results[u] = r
        cache.put(keys[u], r)
        done += 1
        if progress:
            progress(done, total, r)

    n_workers = workers or default_workers()
    if todo:
        if executor == "serial" or (executor == "processes" and n_workers == 1):
            for u in todo:
                finished(u, inputs.run(u))
        elif executor == "processes":
            ctx = get_context("spawn")
            with ProcessPoolExecutor(
                max_workers=n_workers, mp_context=ctx, initializer=_init_worker, initargs=(inputs,)
            ) as pool:
                pending = {pool.submit(_work, u): u for u in todo}
                while pending:
                    done_set, _ = wait(pending, return_when=FIRST_COMPLETED)
                    for fut in done_set:
                        u = pending.pop(fut)
                        finished(u, fut.result())
        elif executor == "dask":
            _run_dask(inputs, todo, finished, n_workers, dask_address)
        else:
            raise ValueError(f"unknown executor {executor!r} (serial, processes, dask)")
    stats = {
        "units": total,
        "computed": len(todo),
        "cached": total - len(todo),
        "corrupt_cache_entries": cache.corrupt,
        "wall_seconds": time.perf_counter() - t0,
        "executor": executor,
        "workers": 1 if executor == "serial" else n_workers,
    }
    return [results[u] for u in units], stats


def _run_dask(
    inputs: ScanInputs,
    todo: list[tuple[int, int, int]],
    finished: Callable,
    n_workers: int,
    address: str | None,
) -> None:
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError as exc:  # pragma: no cover - depends on the optional extra
        raise RuntimeError(
            "the dask executor needs the 'dask' extra: pip install 'shaftcheck[dask]'"
        ) from exc
    cluster = None
    if address in (None, "local"):
        cluster = LocalCluster(
            n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        shared = client.scatter(inputs, broadcast=True)
        futures = {client.submit(_dask_work, shared, u, pure=False): u for u in todo}
        for fut in as_completed(list(futures)):
            finished(futures[fut], fut.result())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
