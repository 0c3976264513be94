"""One grid point of the main example as the scan computes it (steady state and the ice runs of every
phase): wall time and cost per phase-step. It uses only ``shaftcheck.scan.unit.run_unit``, whose
signature the first kernel had as well, so the same script times an older checkout:

    python benchmarks/bench_unit.py [--speed-index 17] [--phases 360]
    PYTHONPATH=<checkout of 27d772b> python benchmarks/bench_unit.py --phases 36
"""

from __future__ import annotations

import argparse
import copy
import time
from pathlib import Path

from _common import print_facts


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speed-index", type=int, default=17)
    ap.add_argument("--phases", type=int, default=360)
    args = ap.parse_args()

    from shaftcheck.model import build_model
    from shaftcheck.pipeline import make_plan, scan_inputs
    from shaftcheck.scan.unit import run_unit
    from shaftcheck.spec import load_spec

    spec = load_spec(Path(__file__).resolve().parent.parent / "examples" / "polar_tug.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    inputs = scan_inputs(line, plan)
    unit = (0, args.speed_index, 1)
    p = copy.deepcopy(plan)
    p.phases_deg = p.phases_deg[:: max(1, len(p.phases_deg) // args.phases)]
    ice = inputs.ice[(unit[0], unit[2])]
    run_unit(inputs.system, inputs.coord_ratios, p, unit, ice)  # compile or load the kernels
    t0 = time.perf_counter()
    r = run_unit(inputs.system, inputs.coord_ratios, p, unit, ice)
    wall = time.perf_counter() - t0
    print_facts()
    print(
        f"      point: case {plan.cases[0].case}, {plan.speeds[unit[1]].rpm:.1f} rpm, beta0 index 1, "
        f"{len(p.phases_deg)} phases"
    )
    print(f"       wall: {wall:.2f} s, {r.steps} phase-steps, {wall / r.steps * 1e9:.0f} ns per phase-step")


if __name__ == "__main__":
    main()
