"""Compile the solver kernels ahead of their first use (``python -m shaftcheck.precompile [DIR]``).

The kernels (``shaftcheck.solver.KERNEL_MODULES``) are compiled by numba the first time an analysis
needs them, ~100 s on a 2-core machine, and cached per user (docs/performance.md, "Compilation and
its cache"). This module runs, once, every call the analyses make into compiled code, with the
argument types they make it with, so that the cache then holds all of it:

* ``simulate_point`` on the main example at one speed: the static start (``static_equilibrium``),
  the settling run and the snapshot revolution of the periodic steady state (``march`` with phase
  targets), the consistent acceleration, and the recorded ice history (``march`` with a record);
* one grid point of the scan with a few phases in lockstep (``march`` over a batch of lanes).

Every kernel is compiled for one set of argument types (a lane width or a model size is a runtime
value, not a type), so what is compiled here serves every model and every command.

It is run by the wheel build (``hatch_build.py``): ``pip install .`` compiles the kernels into the
wheel (``shaftcheck/_kernels/<solver hash>/``), and the first import of ``shaftcheck.solver`` copies
them into the per-user cache when that has none for this solver version; the installed package
directory is only ever read. ``DIR`` given: the kernels are compiled into ``DIR`` (which is then used
as the cache, as ``SHAFTCHECK_CACHE_DIR`` would be) instead of the per-user cache.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path


def precompile() -> dict[str, float]:
    """Run every compiled call of the analyses once (module docstring); returns the seconds spent
    per part. Uses the bundled main example; writes nothing but the kernel cache."""
    from shaftcheck.model import build_model
    from shaftcheck.pipeline import make_plan, scan_inputs, simulate_point, single_point_plan
    from shaftcheck.resources import examples_dir
    from shaftcheck.scan.unit import run_unit
    from shaftcheck.spec import load_spec

    times: dict[str, float] = {}
    t0 = time.perf_counter()
    spec = load_spec(examples_dir() / "polar_tug.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line, quick=True)
    rpm = plan.speeds[len(plan.speeds) // 2].rpm
    simulate_point(spec, line, plan.cases[0].case, rpm, 0.0, None)
    times["simulate"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    beta = float(line.joints[-1].beta0) if line.joints else 0.0
    design = [float(j.beta0) for j in line.joints] if line.joints else None
    one = single_point_plan(plan, line, plan.cases[0].case, rpm, beta, 0.0, spec, design)
    one.phases_deg = [0.0, 90.0, 180.0, 270.0]
    inputs = scan_inputs(line, one)
    run_unit(inputs.system, inputs.coord_ratios, one, (0, 0, 0), inputs.ice[(0, 0)])
    times["scan unit"] = time.perf_counter() - t0
    return times


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args:
        if "shaftcheck.solver" in sys.modules:  # the cache directory is fixed when the solver is imported
            print("precompile: shaftcheck.solver is already imported; DIR cannot apply", file=sys.stderr)
            return 2
        os.environ["SHAFTCHECK_CACHE_DIR"] = str(Path(args[0]).resolve())
    from shaftcheck.solver import cache_directory

    times = precompile()
    parts = ", ".join(f"{k} {v:.1f} s" for k, v in times.items())
    print(f"shaftcheck: solver kernels compiled into {cache_directory()} ({parts})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
