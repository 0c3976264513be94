"""Compare two results documents for a design review: changed demands and margins, verdict flips.

Checks are matched by their ``id`` (component/criterion), requirement rows by theirs
(requirement/component). A check that passed in the old document and fails in the new one is a
regression, and so is a requirement row that was answered (pass, not applicable, outside scope) and is
*not checked* in the new one (the design change lost coverage); ``shaftcheck diff`` exits 1 when there is
one.
"""

from __future__ import annotations

from typing import Any

from shaftcheck.verdict.document import NOT_APPLICABLE, NOT_CHECKED, OUTSIDE_SCOPE, PASS

# requirement statuses that answer a requirement; a row that leaves them for "not checked" lost coverage
ANSWERED = (PASS, NOT_APPLICABLE, OUTSIDE_SCOPE)


def _changed(a: float | None, b: float | None, rel_tol: float) -> bool:
    if a is None or b is None:
        return a is not b
    return abs(b - a) > rel_tol * max(abs(a), abs(b), 1e-300)


def diff_results(old: dict[str, Any], new: dict[str, Any], rel_tol: float = 1e-9) -> dict[str, Any]:
    """Differences between two results documents.

    Parameters
    ----------
    old, new : dict
        Results documents (``load_results``).
    rel_tol : float
        Relative change below which a demand, capacity or margin counts as unchanged.

    Returns
    -------
    dict
        ``verdict`` (old/new status), ``flips`` (checks whose pass/fail changed, with ``direction``
        'pass->fail' or 'fail->pass'), ``changed`` (checks whose demand, capacity or margin changed),
        ``added`` / ``removed`` check ids, ``requirements`` (rows whose status changed, added rows
        with old None, removed rows with new None, each with ``coverage_lost``), ``input`` hashes,
        ``regressions`` (pass->fail checks plus rows that became not checked) and ``exit_code`` (1 when
        there is a regression, else 0).
    """
    a = {c["id"]: c for c in old.get("checks", [])}
    b = {c["id"]: c for c in new.get("checks", [])}
    flips, changed = [], []
    for cid in [k for k in a if k in b]:
        co, cn = a[cid], b[cid]
        if co["passed"] != cn["passed"]:
            flips.append(
                {
                    "id": cid,
                    "component": cn["component"],
                    "criterion": cn["criterion"],
                    "old_passed": co["passed"],
                    "new_passed": cn["passed"],
                    "direction": "pass->fail" if co["passed"] else "fail->pass",
                    "class_rule": cn.get("class_rule", True),
                    "demand_old": co["demand"],
                    "demand_new": cn["demand"],
                    "capacity_old": co["capacity"],
                    "capacity_new": cn["capacity"],
                    "unit": cn["unit"],
                    "margin_old": co["margin"],
                    "margin_new": cn["margin"],
                    "clause": cn["clause"],
                }
            )
        if (
            any(_changed(co[k], cn[k], rel_tol) for k in ("demand", "capacity", "margin"))
            or co["unit"] != cn["unit"]
        ):
            changed.append(
                {
                    "id": cid,
                    "component": cn["component"],
                    "criterion": cn["criterion"],
                    "unit": cn["unit"],
                    "demand_old": co["demand"],
                    "demand_new": cn["demand"],
                    "demand_relative_change": (cn["demand"] - co["demand"]) / co["demand"]
                    if co["demand"]
                    else None,
                    "capacity_old": co["capacity"],
                    "capacity_new": cn["capacity"],
                    "margin_old": co["margin"],
                    "margin_new": cn["margin"],
                    "margin_change": cn["margin"] - co["margin"],
                    "passed_old": co["passed"],
                    "passed_new": cn["passed"],
                }
            )
    ra = {r["id"]: r for r in old.get("requirements", [])}
    rb = {r["id"]: r for r in new.get("requirements", [])}
    req_changes = []
    for rid in [*ra, *(k for k in rb if k not in ra)]:
        so = ra[rid]["status"] if rid in ra else None
        sn = rb[rid]["status"] if rid in rb else None
        if so != sn:
            req_changes.append(
                {
                    "id": rid,
                    "old": so,
                    "new": sn,
                    "reason": rb[rid].get("reason") if rid in rb else None,
                    "coverage_lost": sn == NOT_CHECKED and (so is None or so in ANSWERED),
                }
            )
    regressions = sum(1 for f in flips if f["direction"] == "pass->fail")
    regressions += sum(1 for r in req_changes if r["coverage_lost"])
    vo, vn = old.get("verdict", {}), new.get("verdict", {})
    io, inew = old.get("input", {}), new.get("input", {})
    return {
        "verdict": {
            "old": vo.get("status"),
            "new": vn.get("status"),
            "changed": vo.get("status") != vn.get("status"),
        },
        "flips": flips,
        "changed": changed,
        "added": [k for k in b if k not in a],
        "removed": [k for k in a if k not in b],
        "requirements": req_changes,
        "input": {
            "old_sha256": io.get("sha256"),
            "new_sha256": inew.get("sha256"),
            "changed": io.get("sha256") != inew.get("sha256"),
        },
        "quick": {"old": bool(vo.get("quick")), "new": bool(vn.get("quick"))},
        "regressions": regressions,
        "exit_code": 1 if regressions else 0,
    }
