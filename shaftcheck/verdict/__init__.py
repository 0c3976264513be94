"""Stage *verdict*: the checks against the rule allowables, the results document, JUnit and diff.

::

    doc = build_results(spec, line, plan, scan, post)   # results.json content (checks and verdict inside)
    save_results(doc, "out/results.json")
    write_junit(doc, "out/junit.xml")
    ev = evaluate(spec, line, plan, scan)              # checks + verdict only

See docs/verdict.md for how each check is computed and docs/results-contract.md for the document.
"""

from __future__ import annotations

from shaftcheck.verdict.checks import (
    ANALYSIS_FAILED,
    COMPLIANT,
    EXIT_CODES,
    NOT_COMPLIANT,
    Evaluation,
    evaluate,
)
from shaftcheck.verdict.diff import diff_results
from shaftcheck.verdict.junit import junit_xml, write_junit
from shaftcheck.verdict.results import SCHEMA, ResultsError, build_results, load_results, save_results

__all__ = [
    "ANALYSIS_FAILED",
    "COMPLIANT",
    "EXIT_CODES",
    "NOT_COMPLIANT",
    "SCHEMA",
    "Evaluation",
    "ResultsError",
    "build_results",
    "diff_results",
    "evaluate",
    "junit_xml",
    "load_results",
    "save_results",
    "write_junit",
]
