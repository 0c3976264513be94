"""The paper's algorithm comparison, reproduced: staggered (decoupling) against monolithic Newton at coupling
tolerances 1e-6 and 1e-9 — error of the staggered solution and cost per step (docs/theory.md §7).

Model: the main example at its blade-order resonance (case 1, 512 rpm, beta0 5 deg, phase 60 deg), full
time history from the first impact; error = max over time of |q_staggered - q_monolithic| (rad) and of the
spring-torque difference relative to the peak torque.

    python benchmarks/bench_coupling.py [--figure docs/figures/coupling.png]
"""

from __future__ import annotations

import argparse
import copy
import time
from pathlib import Path

import numpy as np
from _common import print_facts


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--figure", default=None)
    args = ap.parse_args()

    from shaftcheck.model import build_model
    from shaftcheck.pipeline import make_plan, scan_inputs, single_point_plan
    from shaftcheck.scan.unit import operating_point, settings_for
    from shaftcheck.solver.run import ice_history, steady_state
    from shaftcheck.spec import load_spec

    root = Path(__file__).resolve().parent.parent
    spec = load_spec(root / "examples" / "polar_tug.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    base = single_point_plan(plan, line, 1, 512.3, np.radians(5.0), 60.0, spec)
    runs = {}
    for name, scheme, tol in (
        ("monolithic", "monolithic", 1e-9),
        ("staggered 1e-9", "staggered", 1e-9),
        ("staggered 1e-6", "staggered", 1e-6),
    ):
        p = copy.deepcopy(base)
        p.settings["coupling"] = scheme
        p.settings["coupling_tol"] = tol
        p.settings["tol_q"] = 1e-11
        inp = scan_inputs(line, p)
        sysb = inp.system.with_betas(np.full(inp.system.joint_f.shape[0], p.betas[0]))
        op = operating_point(sysb, p, 0, inp.coord_ratios)
        st = settings_for(p, 0, 0)
        steady = steady_state(sysb, op, st, np.radians([60.0]))
        ice_history(sysb, op, st, steady, 0, inp.ice[(0, 0)])  # compile / warm
        t0 = time.perf_counter()
        h = ice_history(sysb, op, st, steady, 0, inp.ice[(0, 0)])
        runs[name] = (h, (time.perf_counter() - t0) / max(h.t.size - 1, 1))
    ref = runs["monolithic"][0]
    peak = float(np.max(np.abs(ref.spring_torque)))
    print_facts()
    print(
        "point: main example, case 1, 512.3 rpm, phase 60 deg, beta0 5 deg; dt = "
        f"{base.dt[0][0]:.4e} s; {ref.t.size - 1} steps"
    )
    print(f"{'scheme':>16} {'max |dq| rad':>14} {'max |dT|/T_peak':>16} {'us/step':>9}")
    rows = []
    for name, (h, cost) in runs.items():
        n = min(h.q.shape[0], ref.q.shape[0])
        dq = float(np.max(np.abs(h.q[:n] - ref.q[:n])))
        dT = float(np.max(np.abs(h.spring_torque[:n] - ref.spring_torque[:n]))) / peak
        rows.append((name, dq, dT, cost * 1e6))
        print(f"{name:>16} {dq:14.3e} {dT:16.3e} {cost * 1e6:9.2f}")
    if args.figure:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.5, 3.2), dpi=110)
        for name in ("staggered 1e-9", "staggered 1e-6"):
            h = runs[name][0]
            n = min(h.q.shape[0], ref.q.shape[0])
            err = np.max(np.abs(h.q[:n] - ref.q[:n]), axis=1)
            ax.semilogy(h.t[:n], np.maximum(err, 1e-18), lw=0.8, label=f"{name}")
        ax.set_xlabel("time from the first impact [s]")
        ax.set_ylabel("max |q_stag - q_mono| [rad]")
        ax.set_title("staggered vs monolithic Newton, main example at resonance")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        Path(args.figure).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.figure)
        print(f"figure: {args.figure}")


if __name__ == "__main__":
    main()
