"""Long fuzzing run of the spec loader (issue 9): the strategies and checks of
tests/test_reliability_fuzz.py, for many more documents than CI runs, including documents at the 2 MiB
file limit.

    python benchmarks/fuzz_spec.py [--examples 20000] [--seconds 600] [--batch 500] [--seed 1]

Stops when ``--examples`` documents have been checked or ``--seconds`` have passed, whichever comes
first. Hypothesis draws the documents in batches (each batch with its own seed, no example database);
a failing batch is shrunk by Hypothesis to a minimal document, recorded, and the run goes on. Prints the
machine, versions and command, the documents tried per strategy, valid/invalid counts, the slowest
document and every failure; exits 1 when any failure was found.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
import traceback
import warnings
from collections import Counter
from pathlib import Path

from _common import print_facts

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

SLOW_SECONDS = 2.0  # documents that take more CPU time are listed (the property itself allows 10 s)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--examples", type=int, default=20_000, help="documents to check (default 20000)")
    ap.add_argument("--seconds", type=float, default=600.0, help="time budget [s] (default 600)")
    ap.add_argument("--batch", type=int, default=500, help="documents per Hypothesis run (default 500)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the batch seeds (default 1)")
    ap.add_argument("--no-near-limit", action="store_true", help="leave out the ~2 MiB documents")
    args = ap.parse_args()
    warnings.filterwarnings("ignore", message="Generating overly large repr")

    import hypothesis
    import pint
    import pydantic
    import test_reliability_fuzz as fz
    import yaml
    from hypothesis import HealthCheck, given, seed, settings

    print_facts()
    print(f"{'hypothesis':>11}: {hypothesis.__version__}")
    print(f"{'pyyaml':>11}: {yaml.__version__}")
    print(f"{'pydantic':>11}: {pydantic.__version__}")
    print(f"{'pint':>11}: {pint.__version__}")
    print(f"{'budget':>11}: {args.examples} documents or {args.seconds:g} s, batches of {args.batch}")

    strategy = fz.labelled_documents(near_limit=not args.no_near_limit)
    tried: Counter[str] = Counter()
    outcome: Counter[str] = Counter()
    slowest = (0.0, "", 0, 0.0)
    failures: list[str] = []
    slow: list[str] = []
    rng = random.Random(args.seed)
    t_start = time.perf_counter()
    deadline = t_start + args.seconds
    batches = 0

    while sum(tried.values()) < args.examples and time.perf_counter() < deadline:
        batch_seed = rng.getrandbits(64)
        batches += 1

        @seed(batch_seed)
        @settings(
            max_examples=min(args.batch, args.examples - sum(tried.values())),
            deadline=None,
            database=None,
            print_blob=False,
            suppress_health_check=list(HealthCheck),
        )
        @given(item=strategy)
        def one_batch(item: tuple[str, bytes]) -> None:
            nonlocal slowest
            if time.perf_counter() > deadline:
                return  # budget spent: the remaining draws of this batch are not counted
            name, data = item
            tried[name] += 1
            t0, c0 = time.perf_counter(), time.process_time()
            outcome[fz.check_document(data)] += 1
            dt, cpu = time.perf_counter() - t0, time.process_time() - c0
            if cpu > slowest[0]:
                slowest = (cpu, name, len(data), dt)
            if cpu > SLOW_SECONDS:
                slow.append(f"{cpu:.2f} s CPU, {name}, {len(data)} bytes, starting {data[:120]!r}")

        try:
            one_batch()
        except Exception as exc:  # a property failed: Hypothesis has shrunk it; record it and go on
            for text in _describe(exc):
                failures.append(f"batch {batches} (seed {batch_seed}): {text}")
                print(f"FAILURE in batch {batches} (seed {batch_seed}):\n{text}", flush=True)
        done = sum(tried.values())
        elapsed = time.perf_counter() - t_start
        print(f"  batch {batches}: {done} documents, {elapsed:.0f} s", flush=True)

    elapsed = time.perf_counter() - t_start
    total = sum(tried.values())
    print(f"{'documents':>11}: {total} in {elapsed:.1f} s ({total / max(elapsed, 1e-9):.0f}/s)")
    for name in fz.strategies():
        print(f"{name:>24}: {tried[name]}")
    print(f"{'outcome':>11}: {outcome['valid']} valid, {outcome['invalid']} invalid (SpecError)")
    print(
        f"{'slowest':>11}: {slowest[0]:.3f} s CPU, {slowest[3]:.3f} s wall ({slowest[1]}, {slowest[2]} bytes)"
    )
    print(f"{'slow':>11}: {len(slow)} document(s) over {SLOW_SECONDS:g} s")
    for text in slow[:20]:
        print(f"  - {text}")
    print(f"{'failures':>11}: {len(failures)}")
    for f in failures:
        print(f"  - {f}")
    return 1 if failures else 0


def _describe(exc: BaseException, limit: int = 3000) -> list[str]:
    """One text per distinct failure: the exception, where it was raised, and Hypothesis' note with the
    (shrunk) falsifying document, cut to ``limit`` characters."""
    if isinstance(exc, BaseExceptionGroup):
        return [t for sub in exc.exceptions for t in _describe(sub, limit)]
    head = "".join(traceback.format_exception_only(type(exc), exc)).strip()
    tb = traceback.extract_tb(exc.__traceback__)
    where = f" at {Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else ""
    notes = "\n".join(getattr(exc, "__notes__", []))
    text = f"{head}{where}\n{notes}"
    return [text if len(text) <= limit else text[:limit] + " ..."]


if __name__ == "__main__":
    sys.exit(main())
