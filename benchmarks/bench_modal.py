"""modal_analysis against the number of nodes of a uniform chain (docs/reliability.md, 500 nodes).

The chain is n equal inertias joined by n - 1 equal couplings, the spec the reliability tests use
(tests/test_reliability_models.py, ``uniform_chain_spec``); the time covers ``modal_analysis`` only
(undamped generalised eigenproblem, state-space eigenproblem, MAC matching), best of ``--repeat``.

    python benchmarks/bench_modal.py [--nodes 60 100 200 300 500] [--repeat 3]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from _common import print_facts

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--nodes", type=int, nargs="+", default=[60, 100, 200, 300, 500])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    from test_reliability_models import uniform_chain_spec

    from shaftcheck.model import build_model
    from shaftcheck.model.modes import modal_analysis
    from shaftcheck.spec import load_spec_text

    print_facts()
    print(f"{'nodes':>7} {'modal_analysis [s]':>20}")
    for n in args.nodes:
        line = build_model(load_spec_text(uniform_chain_spec(n), "chain.yaml"))
        best = float("inf")
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            modal_analysis(line)
            best = min(best, time.perf_counter() - t0)
        print(f"{n:>7} {best:>20.3f}")


if __name__ == "__main__":
    main()
