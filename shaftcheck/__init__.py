"""shaftcheck: propeller-ice transient analysis of ship shaft lines with Cardan joints.

Public API (mirrors the pipeline stages)::

    spec = load_spec("vessel.yaml")          # shaftcheck.spec
    line = build_model(spec)                 # shaftcheck.model
    plan = make_plan(spec, line)             # shaftcheck.scan
    scan = run_scan(line, plan)              # shaftcheck.scan
    verdict = evaluate(scan, rules)          # shaftcheck.verdict
    render(verdict, "out")                   # shaftcheck.report

Names are imported lazily so that ``import shaftcheck`` stays fast.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

from shaftcheck._version import __version__

_LAZY = {
    "load_spec": "shaftcheck.spec",
    "build_model": "shaftcheck.model",
    "make_plan": "shaftcheck.scan",
    "run_scan": "shaftcheck.scan",
    "evaluate": "shaftcheck.verdict",
    "render": "shaftcheck.report",
    "load_ruleset": "shaftcheck.rules",
}

__all__ = ["__version__", *_LAZY]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'shaftcheck' has no attribute {name!r}")
