"""Benchmark (a), docs/performance.md targets 1-2: the full default scan of the main example (all cases
x full speed range x 360 phases x 3 inclinations, dynamic beta): wall time, peak RSS, number of points,
phase-steps per second and the cost per phase-step and core (target: <= 150 ns).

    python benchmarks/bench_full_scan.py [--executor processes] [--workers N] [--fraction F]

``--fraction F`` (0 < F <= 1) runs every (1/F)-th unit of the plan, in plan order, and extrapolates the
wall time to the whole plan (stated as an extrapolation); F = 1 (default) runs the complete scan.
"""

from __future__ import annotations

import argparse
import copy
import time
from pathlib import Path

from _common import peak_rss_mib, print_facts


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--executor", default="processes")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--fraction", type=float, default=1.0)
    args = ap.parse_args()

    from shaftcheck.model import build_model
    from shaftcheck.pipeline import make_plan, run_scan
    from shaftcheck.spec import load_spec

    spec = load_spec(Path(__file__).resolve().parent.parent / "examples" / "polar_tug.yaml")
    line = build_model(spec)
    t0 = time.perf_counter()
    plan = make_plan(spec, line)
    t_plan = time.perf_counter() - t0
    n_total = plan.n_units
    if args.fraction < 1.0:
        # thin the speeds (every k-th), keeping every case and inclination: a representative subset
        k = max(1, round(1.0 / args.fraction))
        p = copy.deepcopy(plan)
        keep = list(range(0, len(plan.speeds), k))
        p.speeds = [plan.speeds[i] for i in keep]
        p.dt = [[row[i] for i in keep] for row in plan.dt]
        plan = p
    t0 = time.perf_counter()
    res = run_scan(line, plan, executor=args.executor, workers=args.workers)
    wall = time.perf_counter() - t0
    # phase-steps of the ice runs plus, per unit, the steps of the steady state it starts from (shared by
    # the cases of a speed and inclination, so counted once per case: a few per cent of the total)
    steps = float(res.steps.sum())
    print_facts()
    print(
        f"       plan: {len(plan.cases)} cases x {len(plan.speeds)} speeds x {len(plan.betas)} inclinations "
        f"x {len(plan.phases_deg)} phases = {plan.n_units} units ({t_plan:.2f} s to plan)"
    )
    print(f"   executor: {res.meta['run']['executor']}, {res.meta['run']['workers']} workers")
    print(
        f"       wall: {wall:.1f} s for {plan.n_units} units, {steps / 1e6:.1f} M phase-steps "
        f"({steps / wall / 1e6:.3f} M phase-steps/s)"
    )
    if plan.n_units != n_total:
        print(
            f"extrapolated: {wall * n_total / plan.n_units:.0f} s for the whole plan of {n_total} units "
            f"(linear in the number of units)"
        )
    workers = int(res.meta["run"]["workers"]) if args.executor != "serial" else 1
    cpu = float(res.seconds.sum())
    print(
        f"  per phase-step and core: {wall * workers / steps * 1e9:.0f} ns (wall x {workers} workers / "
        f"phase-steps); {cpu / steps * 1e9:.0f} ns of unit compute time (sum of the units' seconds)"
    )
    print(f"   peak RSS: {peak_rss_mib():.0f} MiB (largest process)")
    print(f"   failures: {len(res.failures)}, stalled phases: {int(res.stalled.sum())}")


if __name__ == "__main__":
    main()
