"""JUnit XML of the checks: one test case per check (classname = component, name = criterion).

CI systems read it to show which acceptance criterion failed. A failure carries demand, capacity and the
clause in its message; failed grid points of the analysis are errors of a test case 'analysis'. Every
requirement row that no check answers is a test case too: an *error* when it is not checked (in scope
but not evaluated: the verdict is incomplete; the message says why and names the missing fields), *skipped*
when it is not applicable or outside the scope (the message says why, or who answers it). The
suite's time is the analysis time the document records (the scan's grid points, CPU seconds); the
file is deterministic: same document, same bytes (no time stamps, fixed order).
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from typing import Any

from shaftcheck.atomic import write_bytes
from shaftcheck.verdict.document import FAIL, NOT_CHECKED, PASS
from shaftcheck.verdict.text import check_message, format_point


def _flat(values: Any) -> list[float]:
    """Every number of a nested list (scan.seconds is [case][speed][inclination])."""
    if isinstance(values, int | float) and not isinstance(values, bool):
        return [float(values)]
    if isinstance(values, list):
        return [x for v in values for x in _flat(v)]
    return []


def junit_xml(doc: dict[str, Any]) -> bytes:
    """The JUnit XML (UTF-8 bytes) of a results document."""
    checks = doc.get("checks", [])
    verdict = doc.get("verdict", {})
    failures = doc.get("scan", {}).get("failures", [])
    vessel = doc.get("vessel", {})
    rows = [r for r in doc.get("requirements", []) if r.get("status") not in (PASS, FAIL)]
    unchecked = [r for r in rows if r["status"] == NOT_CHECKED]
    n_fail = sum(1 for c in checks if not c["passed"])
    n_err = len(failures) + len(unchecked)
    n_skip = len(rows) - len(unchecked)
    tests = len(checks) + len(rows) + (1 if failures else 0)
    # the suite's time: the analysis time of the scan's grid points (CPU seconds the document records);
    # a check itself takes no measurable time
    seconds = [x for x in _flat(doc.get("scan", {}).get("seconds", [])) if math.isfinite(x) and x >= 0]
    total = f"{sum(seconds):.3f}"
    name = f"shaftcheck {vessel.get('name', '')} ({vessel.get('rule_set', vessel.get('rules', ''))})".strip()
    root = ET.Element(
        "testsuites",
        {
            "name": "shaftcheck",
            "tests": str(tests),
            "failures": str(n_fail),
            "errors": str(n_err),
            "skipped": str(n_skip),
            "time": total,
        },
    )
    suite = ET.SubElement(
        root,
        "testsuite",
        {
            "name": name,
            "tests": str(tests),
            "failures": str(n_fail),
            "errors": str(n_err),
            "skipped": str(n_skip),
            "time": total,
        },
    )
    props = ET.SubElement(suite, "properties")
    for key, value in (
        ("verdict", verdict.get("status")),
        ("exit_code", verdict.get("exit_code")),
        ("input_sha256", doc.get("input", {}).get("sha256")),
        ("software_version", doc.get("software", {}).get("version")),
        ("quick", verdict.get("quick")),
    ):
        ET.SubElement(props, "property", {"name": key, "value": "" if value is None else str(value)})
    for c in checks:
        case = ET.SubElement(
            suite, "testcase", {"classname": c["component"], "name": c["criterion"], "time": "0"}
        )
        text = check_message(c)
        if not c["passed"]:
            fail = ET.SubElement(
                case,
                "failure",
                {
                    "message": text,
                    "type": "not compliant" if c["class_rule"] else "maker's data, not a class rule",
                },
            )
            fail.text = (
                f"id: {c['id']}\nformula: {c.get('formula')}\nstatus: {c['status']}\n"
                f"worst grid point: {format_point(c.get('worst'))}\nnote: {c.get('note') or '-'}"
            )
        else:
            out = ET.SubElement(case, "system-out")
            out.text = text
    for r in rows:
        case = ET.SubElement(
            suite,
            "testcase",
            {
                "classname": r.get("component") or "line",
                "name": f"requirement {r['requirement']}: {r['title']}",
                "time": "0",
            },
        )
        where = f"{r['rule_set']} {r['clause']}"
        if r["status"] == NOT_CHECKED:
            err = ET.SubElement(
                case, "error", {"message": f"NOT CHECKED: {r.get('reason')}", "type": "not checked"}
            )
            err.text = f"id: {r['id']}\nclause: {where}\nmissing: {', '.join(r.get('missing') or []) or '-'}"
        else:
            by = f" (answered by {r['answered_by']})" if r.get("answered_by") else ""
            ET.SubElement(case, "skipped", {"message": f"{r['status'].upper()}: {r.get('reason')}{by}"})
    if failures:
        case = ET.SubElement(
            suite, "testcase", {"classname": "analysis", "name": "every grid point completes", "time": total}
        )
        for f in failures:
            err = ET.SubElement(
                case,
                "error",
                {"message": str(f.get("message", "")), "type": str(f.get("kind", "analysis failed"))},
            )
            err.text = f"case {f.get('case')}, {f.get('speed_rpm')} rpm, beta0 {f.get('beta0_deg')} deg"
    notices = [n for n in verdict.get("notices", []) if n.get("severity") in ("error", "warning")]
    if notices:
        out = ET.SubElement(suite, "system-out")
        out.text = "\n".join(f"{n['severity']}: {n['message']}" for n in notices)
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def write_junit(doc: dict[str, Any], path: str | os.PathLike[str]) -> None:
    """Write :func:`junit_xml` of ``doc`` to ``path`` atomically."""
    write_bytes(path, junit_xml(doc))
