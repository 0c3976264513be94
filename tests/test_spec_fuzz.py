"""Property test: whatever is done to a valid spec, only SpecError leaves the loader, and every issue has
a position (line >= 1, column >= 1) and a field path or '<document>'.

Mutations: delete a key, replace a value by a random scalar / string / list / mapping, insert a junk key
(structural, on the parsed data, then dumped back to YAML), and random byte edits of the file text.
"""

from __future__ import annotations

import math
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_spec_loader import BASE

from shaftcheck.errors import Issue, SpecError
from shaftcheck.spec import load_spec_text, validate_bytes
from shaftcheck.spec.loader import INTERNAL

BASE_DATA = yaml.safe_load(BASE)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path to a value inside ``node`` (mapping keys and list indices)."""
    out = []
    if isinstance(node, dict):
        for k, v in node.items():
            out.append((*prefix, k))
            out.extend(_paths(v, (*prefix, k)))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.append((*prefix, i))
            out.extend(_paths(v, (*prefix, i)))
    return out


PATHS = _paths(BASE_DATA)

scalars = st.one_of(
    st.sampled_from(
        [1e300, 1.2e77, 1e-300, 5e-324, -0.0, 10**5000 // 10**4990]
    ),  # extremes (overflow, underflow)
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=30),
    st.sampled_from(
        ["750 rpm", "5 deg", "1 kg", "-3 m", "105 %", "nan m", "1e999 m", "0 rpm", "2 MN*m/rad", "auto"]
    ),
)
values = st.one_of(
    scalars,
    st.lists(scalars, max_size=4),
    st.dictionaries(st.text(max_size=8), scalars, max_size=3),
)


def _check_issues(issues: list[Issue]) -> None:
    for issue in issues:
        assert issue.line >= 1 and issue.col >= 1, issue
        assert issue.path != "" or "<document>" in issue.format(), issue
        assert not issue.message.startswith(INTERNAL), issue.message


def _load(text: str) -> None:
    try:
        spec = load_spec_text(text, "fuzz.yaml")
    except SpecError as exc:
        assert exc.issues, "a SpecError must carry at least one error"
        _check_issues(exc.issues + exc.warnings)
    else:
        _check_issues(spec.warnings)


def _set(data: Any, path: tuple[Any, ...], op: str, value: Any, junk_key: str) -> None:
    parent = data
    for el in path[:-1]:
        parent = parent[el]
    last = path[-1]
    if op == "delete":
        del parent[last]
    elif op == "replace":
        parent[last] = value
    else:  # insert a junk key into the mapping at path (or next to it)
        target = parent[last] if isinstance(parent[last], dict) else parent
        if isinstance(target, dict):
            target[junk_key] = value
        else:
            target.append(value)


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    mutations=st.lists(
        st.tuples(
            st.sampled_from(PATHS),
            st.sampled_from(["delete", "replace", "insert"]),
            values,
            st.text(min_size=1, max_size=10),
        ),
        min_size=1,
        max_size=3,
    )
)
def test_structural_mutations_raise_only_spec_error(mutations: list[tuple[Any, str, Any, str]]) -> None:
    data = yaml.safe_load(BASE)
    for path, op, value, junk in mutations:
        try:
            _set(data, path, op, value, junk)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed or replaced the parent
    text = yaml.safe_dump(data, allow_unicode=True, sort_keys=False)
    _load(text)


def _is_numeric_leaf(path: tuple[Any, ...]) -> bool:
    node: Any = BASE_DATA
    for el in path:
        node = node[el]
    return (isinstance(node, int | float) and not isinstance(node, bool)) or (
        isinstance(node, str) and any(ch.isdigit() for ch in node)
    )


NUMERIC_PATHS = [p for p in PATHS if _is_numeric_leaf(p)]
EXTREMES = [1e300, -1e300, 1.2e77, 1e-300, 5e-324, -5e-324, 0.0, -0.0, 10**40, "1e29 mm", "1e-320 m"]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    changes=st.lists(
        st.tuples(st.sampled_from(NUMERIC_PATHS), st.sampled_from(EXTREMES)), min_size=1, max_size=3
    )
)
def test_extreme_numbers_raise_only_spec_error(changes: list[tuple[Any, Any]]) -> None:
    # overflow and underflow in derived quantities (d^4 of a shaft, stiffness ratios) must be errors
    data = yaml.safe_load(BASE)
    for path, value in changes:
        _set(data, path, "replace", value, "")
    _load(yaml.safe_dump(data, sort_keys=False))


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    edits=st.lists(
        st.tuples(
            st.integers(min_value=0, max_value=len(BASE.encode()) - 1),
            st.sampled_from(["insert", "delete", "replace"]),
            st.binary(min_size=1, max_size=4),
        ),
        min_size=1,
        max_size=4,
    )
)
def test_random_byte_edits_raise_only_spec_error(edits: list[tuple[int, str, bytes]]) -> None:
    raw = bytearray(BASE.encode())
    for pos, op, chunk in edits:
        pos = min(pos, len(raw))
        if op == "insert":
            raw[pos:pos] = chunk
        elif op == "delete":
            del raw[pos : pos + len(chunk)]
        else:
            raw[pos : pos + len(chunk)] = chunk
    spec, issues = validate_bytes(bytes(raw), "fuzz.yaml")
    _check_issues(issues)
    if spec is None:
        assert any(i.severity == "error" for i in issues)
    else:
        assert all(i.severity == "warning" for i in issues)
        assert math.isfinite(spec.propeller.diameter)
