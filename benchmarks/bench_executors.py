"""Benchmark (c), docs/performance.md "Executors": serial against processes against a Dask LocalCluster
on the same scan (the main example on a reduced grid), with the check that the three give bit-identical
arrays, and the scaling efficiency T_serial / (2 T_parallel) on two workers (worker start-up included).

    python benchmarks/bench_executors.py [--speeds 4] [--phases 60]
"""

from __future__ import annotations

import argparse
import copy
import time
from pathlib import Path

import numpy as np
from _common import parallel_capacity, print_facts


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speeds", type=int, default=4)
    ap.add_argument("--phases", type=int, default=60)
    args = ap.parse_args()

    from shaftcheck.model import build_model
    from shaftcheck.pipeline import make_plan, run_scan
    from shaftcheck.scan.result import ScanResult
    from shaftcheck.spec import load_spec

    spec = load_spec(Path(__file__).resolve().parent.parent / "examples" / "polar_tug.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    p = copy.deepcopy(plan)
    idx = np.linspace(0, len(plan.speeds) - 1, args.speeds).round().astype(int).tolist()
    p.speeds = [plan.speeds[i] for i in idx]
    p.dt = [[row[i] for i in idx] for row in plan.dt]
    p.phases_deg = [i * 360.0 / args.phases for i in range(args.phases)]
    results = {}
    wall = {}
    print_facts()
    capacity = parallel_capacity()
    print(f"machine: two processes reach {capacity:.2f}x the throughput of one (pure-Python loop)")
    run_scan(line, p, executor="serial")  # compile (or load) the kernels before timing anything
    for ex in ("serial", "processes", "dask"):
        t0 = time.perf_counter()
        results[ex] = run_scan(line, p, executor=ex, workers=None if ex == "serial" else 2)
        wall[ex] = time.perf_counter() - t0
        eff = (
            ""
            if ex == "serial"
            else f"; scaling efficiency on 2 workers {wall['serial'] / (2 * wall[ex]):.2f}"
        )
        print(f"{ex:>10}: {wall[ex]:7.2f} s for {p.n_units} units x {args.phases} phases{eff}")
    same = all(
        np.array_equal(getattr(results["serial"], f), getattr(results[e], f))
        for e in ("processes", "dask")
        for f in ScanResult.ARRAY_FIELDS
        if f != "seconds"
    )
    print(f"bit-identical across executors: {same}")


if __name__ == "__main__":
    main()
