"""Shared helpers of the benchmark scripts: machine and version facts printed with every figure."""

from __future__ import annotations

import os
import platform
import resource
import sys


def machine_facts() -> dict[str, str]:
    import numba
    import numpy
    import scipy

    cpu = "unknown"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    from shaftcheck import __version__

    return {
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, {cpu}",
        "python": sys.version.split()[0],
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "shaftcheck": __version__,
        "command": " ".join([os.path.basename(sys.executable), *sys.argv]),
    }


def print_facts() -> None:
    for k, v in machine_facts().items():
        print(f"{k:>11}: {v}")


def peak_rss_mib() -> float:
    """Peak resident set size of this process and its finished children [MiB]."""
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, kids) / 1024.0


def _spin(n: int) -> float:
    import time

    t0 = time.perf_counter()
    sum(range(n))
    return time.perf_counter() - t0


def parallel_capacity(n: int = 30_000_000) -> float:
    """How many times one process's throughput two processes reach on this machine (2.0 on two real
    cores; ~1.2 where the two vCPUs are hyperthreads of one core): a fixed pure-Python loop alone, then
    twice at once in a process pool."""
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(2) as pool:
        list(pool.map(_spin, [1000, 1000]))  # start the workers
        alone = pool.submit(_spin, n).result()
        both = list(pool.map(_spin, [n, n]))
    return 2 * alone / max(both)
