"""A scope declaration for test specs built from examples/polar_tug.yaml: every requirement that
shaftcheck does not evaluate for that line, or cannot settle, declared as answered elsewhere. With it
the main example's line can be COMPLIANT; without it the same run is INCOMPLETE (exit 4)."""

from __future__ import annotations

import yaml

# the requirement rows of examples/polar_tug.yaml that are "not checked" without a declaration
TUG_NOT_CHECKED = (
    "bearings-blade-failure",
    "connections-fatigue",
    "coupling-fatigue-peak",
    "coupling-fatigue-vibratory",
    "coupling-fatigue-range",
    "m68-continuous",
    "cardan-fatigue",
)

TUG_SCOPE = {
    "statement": "Test submission: the ice transient of the shaft line; the rest is declared below.",
    "elsewhere": [
        {"requirement": r, "by": "the test suite", "reference": f"test declaration {i + 1}"}
        for i, r in enumerate(TUG_NOT_CHECKED)
    ],
}


def tug_scope_yaml() -> str:
    """TUG_SCOPE as a YAML block to append to a spec text."""
    return "\n" + yaml.safe_dump({"scope": TUG_SCOPE}, sort_keys=False)
