"""Fuzzing the spec loader (issue 9, item 1): whatever bytes a vessel.yaml holds, the loader answers with
issues that each carry a position, and nothing but SpecError leaves ``load_spec``.

The documents are built from the three shipped examples (so that a mutation usually lands deep inside an
otherwise valid spec, where the schema and the cross-field checks run) and from scratch:

* malformed YAML: random sequences of YAML punctuation, indicators, tags and directives;
* wrong types and odd values at any field: lists, mappings, booleans, null, YAML 1.1 spellings ('yes',
  '0o17', '0x1F'), timestamps, unit strings pint may choke on, NaN and infinity in every spelling;
* huge and tiny numbers (1e308, 10**400, 5e-324, '1e999 m', '1e300 MN*m/rad', '1e-320 mm');
* empty documents, blank and whitespace-only files, enormous lines (past the 2 MiB file limit and just
  below it), long keys and values, huge flow sequences;
* alias bombs (billion-laughs fan-out), self-referencing anchors, undefined aliases, merge keys;
* deep nesting in flow and block style (up to 20 000 levels: the composer is iterative);
* non-UTF-8 bytes: latin-1 and UTF-16 encodings, invalid and overlong sequences, lone surrogates, NUL.

Properties checked for every document (:func:`check_document`):

1. ``validate_bytes`` returns ``(spec, issues)`` and never raises; ``spec is None`` exactly when there is
   an error; a document that validates has only warnings and finite numbers.
2. ``load_spec`` on the same bytes in a file raises nothing but SpecError, carrying the same errors.
3. Every issue has a location inside the document as an editor shows it (lines end at LF, CRLF or CR
   only): 1 <= line <= lines of the file, 1 <= col <= characters of that line + 1; a field path or
   '<document>', a non-empty message, a known severity, and it is never the loader's internal-error
   fallback (which would mean an unexpected exception inside the loader).
4. Bounded effort: one document is answered in under 10 s (alias bombs and deep nesting are refused
   before anything walks them; a typical document takes a few ms).

benchmarks/fuzz_spec.py runs the same strategies and checks for a long time budget (docs/reliability.md).
"""

from __future__ import annotations

import atexit
import math
import os
import re
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shaftcheck.errors import Issue, SpecError
from shaftcheck.resources import examples_dir
from shaftcheck.spec import load_spec, validate_bytes
from shaftcheck.spec.loader import INTERNAL, MAX_FILE_BYTES
from shaftcheck.spec.yamlpos import MAX_NODES

FILENAME = "fuzz.yaml"
SECONDS_PER_DOCUMENT = 10.0  # property 4, in CPU seconds of this process (a shared CPU does not count)

SEEDS: list[str] = [p.read_text(encoding="utf-8") for p in sorted(examples_dir().glob("*.yaml"))]
SEED_DATA: list[Any] = [yaml.safe_load(t) for t in SEEDS]


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path to a value inside ``node`` (mapping keys and list indices)."""
    out: list[tuple[Any, ...]] = []
    if isinstance(node, dict):
        for k, v in node.items():
            out.append((*prefix, k))
            out.extend(_paths(v, (*prefix, k)))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.append((*prefix, i))
            out.extend(_paths(v, (*prefix, i)))
    return out


SEED_PATHS: list[list[tuple[Any, ...]]] = [_paths(d) for d in SEED_DATA]

# ---------------------------------------------------------------------------------------------------
# vocabularies

NAN_INF = [".nan", ".NaN", ".NAN", ".inf", "-.inf", "+.Inf", ".INF", "nan", "inf", "-inf", "NaN rpm"]
NAN_INF += ["inf kg*m^2", "nan MN*m/rad", "-inf deg", "1e999 m", "-1e999 rpm", "1e999", "-1e999"]
HUGE_TINY = ["1e308", "-1e308", "1.7976931348623157e308", "5e-324", "-5e-324", "1e-320", "2.2e-308"]
HUGE_TINY += [str(10**400), "-" + str(10**400), "1e300 MN*m/rad", "1e-320 mm", "1e30 kW", "1e-30 kg*m^2"]
HUGE_TINY += ["0", "-0", "-0.0", "0.0 m", "1e-9 deg", "44.999999999 deg", "45 deg", "90 deg", "1e20 rpm"]
WRONG_TYPES = ["[]", "{}", "[1, 2, 3]", "{a: 1}", "true", "false", "yes", "no", "on", "off", "~", "null"]
WRONG_TYPES += ["''", '""', "0o17", "0x1F", "0b101", "1_000", "2001-12-14", "2001-12-14t21:59:43.10-05:00"]
WRONG_TYPES += ["12:30:45", "=", "<<", "!!binary aGVsbG8=", "!!set {a, b}", "!!omap [a: 1]", "!!str 5"]
WRONG_TYPES += ["!!python/object/apply:os.system ['true']", "!custom 1", "? complex key"]
UNITS = ["5 furlongs", "kg*m^2", "1 m/s", "3 deg/s", "750 rpm rpm", "1 m + 2 m", "1/0 m", "(1 m"]
UNITS += ["1 m**1000", "1e5 m**20", "__import__('os')", "1 degC", "1 delta_degC", "1 %", "105 %%"]
UNITS += ["1 N*m/rad/rad", "2 MN*m/deg", "1e3 kN*m*s/rad", "1 dimensionless", "1 rad/s**2", "j", "1j m"]
UNITS += ["1 m;", "1,5 m", "1.2.3 m", "--1 m", "m 1", "1 Ω", "1 µm", "1 kg·m²", "1\u00a0m", "1 \u202e m"]
NASTY_VALUES = NAN_INF + HUGE_TINY + WRONG_TYPES + UNITS
YAML_TOKENS = [":", ": ", "-", "- ", "[", "]", "{", "}", ",", "&a ", "*a", "*b", "&b ", "!!str ", "!!map "]
YAML_TOKENS += ["!!python/name:os.system ", "? ", "|", "|-", ">", "'", '"', "#", "\t", "\n", "\n  ", "  "]
YAML_TOKENS += ["---", "...", "%YAML 1.1\n", "%TAG ! tag:x,2000:\n", "<<: *a", "schema: 1", "line:", "\r"]
YAML_TOKENS += ["\ufeff", "\x00", "\x1b[31m", "key", "value", "1e999", ".nan", "~", "@", "`", "%"]

FUZZ_KEYS = st.one_of(
    st.sampled_from(["schema", "line", "J", "k", "beta", "name", "<<", "", " ", "?", "0", "1e999"]),
    st.text(max_size=12),
)

# ---------------------------------------------------------------------------------------------------
# strategies: each draws the raw bytes of one document


def _set(data: Any, path: tuple[Any, ...], op: str, value: Any, key: Any) -> None:
    parent = data
    for el in path[:-1]:
        parent = parent[el]
    last = path[-1]
    if op == "delete":
        del parent[last]
    elif op == "replace":
        parent[last] = value
    elif op == "wrap":  # the value, one level deeper (a list or a mapping around it)
        parent[last] = [parent[last]] if isinstance(value, list) else {key: parent[last]}
    else:  # insert a key (or a list item) next to the value
        target = parent[last] if isinstance(parent[last], dict | list) else parent
        if isinstance(target, dict):
            target[key] = value
        else:
            target.append(value)


yaml_values = st.recursive(
    st.one_of(
        st.none(),
        st.booleans(),
        st.integers(min_value=-(10**40), max_value=10**40),
        st.floats(allow_nan=True, allow_infinity=True),
        st.text(max_size=20),
        st.sampled_from(NASTY_VALUES),
    ),
    lambda children: st.one_of(
        st.lists(children, max_size=4), st.dictionaries(FUZZ_KEYS, children, max_size=3)
    ),
    max_leaves=8,
)


@st.composite
def structural_mutation(draw: st.DrawFn) -> bytes:
    """One of the examples with 1-4 fields deleted, replaced, wrapped or joined by another key; dumped
    back to YAML (values drawn from the nasty vocabularies and from arbitrary YAML data)."""
    i = draw(st.integers(min_value=0, max_value=len(SEEDS) - 1))
    data = yaml.safe_load(SEEDS[i])
    for _ in range(draw(st.integers(min_value=1, max_value=4))):
        path = draw(st.sampled_from(SEED_PATHS[i]))
        op = draw(st.sampled_from(["delete", "replace", "replace", "wrap", "insert"]))
        value = draw(yaml_values)
        key = draw(FUZZ_KEYS)
        try:
            _set(data, path, op, value, key)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed or replaced the parent
    flow = draw(st.booleans())
    text = yaml.safe_dump(data, allow_unicode=True, sort_keys=False, default_flow_style=flow, width=10**6)
    return text.encode("utf-8")


@st.composite
def value_substitution(draw: st.DrawFn) -> bytes:
    """One of the examples with the text of 1-3 scalar values replaced by a nasty token, as written (so
    that YAML's own spellings such as '.nan', '0o17' or '!!binary' reach the loader unquoted)."""
    i = draw(st.integers(min_value=0, max_value=len(SEEDS) - 1))
    lines = SEEDS[i].splitlines()
    candidates = [n for n, ln in enumerate(lines) if ": " in ln and not ln.lstrip().startswith("#")]
    for _ in range(draw(st.integers(min_value=1, max_value=3))):
        n = draw(st.sampled_from(candidates))
        head = lines[n].split(": ", 1)[0]
        token = draw(st.sampled_from(NASTY_VALUES))
        lines[n] = f"{head}: {token}"
    return ("\n".join(lines) + "\n").encode("utf-8")


@st.composite
def byte_edits(draw: st.DrawFn) -> bytes:
    """One of the examples with 1-6 random byte-level edits (insert, delete, replace) of random bytes,
    YAML tokens or invalid UTF-8 sequences."""
    i = draw(st.integers(min_value=0, max_value=len(SEEDS) - 1))
    raw = bytearray(SEEDS[i].encode("utf-8"))
    chunks = st.one_of(
        st.binary(min_size=1, max_size=6),
        st.sampled_from(YAML_TOKENS).map(lambda t: t.encode("utf-8")),
        st.sampled_from([b"\xff", b"\xfe\xff", b"\xc0\xaf", b"\xed\xa0\x80", b"\xf4\x90\x80\x80", b"\x80"]),
    )
    for _ in range(draw(st.integers(min_value=1, max_value=6))):
        pos = draw(st.integers(min_value=0, max_value=max(len(raw) - 1, 0)))
        op = draw(st.sampled_from(["insert", "delete", "replace"]))
        chunk = draw(chunks)
        if op == "insert":
            raw[pos:pos] = chunk
        elif op == "delete":
            del raw[pos : pos + len(chunk)]
        else:
            raw[pos : pos + len(chunk)] = chunk
    return bytes(raw)


@st.composite
def malformed_yaml(draw: st.DrawFn) -> bytes:
    """Random sequences of YAML punctuation, indicators, anchors, tags, directives and words."""
    parts = draw(st.lists(st.one_of(st.sampled_from(YAML_TOKENS), st.text(max_size=5)), max_size=60))
    prefix = draw(st.sampled_from(["", "schema: 1\n", "schema: 1\nline:\n"]))
    return (prefix + "".join(parts)).encode("utf-8", errors="surrogatepass")


@st.composite
def empty_or_enormous(draw: st.DrawFn, near_limit: bool = False) -> bytes:
    """Empty and blank files, and files with enormous lines, keys, values or sequences; ``near_limit``
    adds sizes around the 2 MiB file limit, both sides (about a second each to read: the long run uses
    them, CI tests them once in the tests below)."""
    kind = draw(st.sampled_from(["empty", "blank", "long_value", "long_key", "huge_flow", "oversize"]))
    if kind == "empty":
        return draw(st.sampled_from([b"", b"\xef\xbb\xbf", b"---", b"...", b"--- ...", b"#", b"~"]))
    if kind == "blank":
        ch = draw(st.sampled_from([b"\n", b" ", b"\r\n", b"\t", b"\n \n", b"#\n"]))
        return ch * draw(st.integers(min_value=1, max_value=5000))
    seed = SEEDS[draw(st.integers(min_value=0, max_value=len(SEEDS) - 1))]
    sizes = [1_000, 10_000, 100_000]
    if near_limit:
        sizes += [MAX_FILE_BYTES - len(seed) - 64, MAX_FILE_BYTES + 1]
    n = draw(st.sampled_from(sizes))
    n = max(n, 1)
    if kind == "long_value":
        text = seed.replace("name: ", "name: " + "x" * n, 1)
    elif kind == "long_key":
        text = seed + "k" * n + ": 1\n"
    elif kind == "huge_flow":
        text = seed + "extra: [" + "1, " * (n // 3) + "1]\n"
    else:
        text = seed + "#" + "y" * n + "\n"
    return text.encode("utf-8")


@st.composite
def alias_bomb(draw: st.DrawFn) -> bytes:
    """Billion-laughs documents (fan-out f per level, d levels), self-referencing anchors, undefined
    aliases and merge keys, standalone or appended to an example."""
    kind = draw(st.sampled_from(["laughs", "self", "undefined", "merge"]))
    if kind == "laughs":
        f = draw(st.integers(min_value=2, max_value=12))
        d = draw(st.integers(min_value=1, max_value=9))
        lines = ['a0: &a0 ["lol", "lol"]']
        for k in range(1, d + 1):
            lines.append(f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * f) + "]")
        body = "\n".join(lines) + "\n"
    elif kind == "self":
        body = draw(st.sampled_from(["a: &a [*a]\n", "a: &a {b: *a}\n", "&a [*a, *a]\n", "a: &x\n  - *x\n"]))
    elif kind == "undefined":
        body = draw(st.sampled_from(["a: *nowhere\n", "schema: *s\n", "line: [*x, *y]\n"]))
    else:
        body = "base: &b {J: 1 kg*m^2}\nother:\n  <<: *b\n  <<: [*b, *b]\n"
    if draw(st.booleans()):
        seed = SEEDS[draw(st.integers(min_value=0, max_value=len(SEEDS) - 1))]
        body = seed + body
    return body.encode("utf-8")


@st.composite
def deep_nesting(draw: st.DrawFn) -> bytes:
    """Flow or block nesting 1-20 000 levels deep, balanced or not."""
    n = draw(st.sampled_from([1, 31, 32, 33, 100, 1000, 20_000]))
    kind = draw(st.sampled_from(["flow_list", "flow_map", "block_map", "block_list", "unbalanced"]))
    if kind == "flow_list":
        text = "schema: 1\nline: " + "[" * n + "1" + "]" * n + "\n"
    elif kind == "flow_map":
        text = "schema: 1\nvessel: " + "{a: " * n + "1" + "}" * n + "\n"
    elif kind == "block_map":
        text = "".join(" " * i + f"k{i}:\n" for i in range(min(n, 3000))) + " " * min(n, 3000) + "v\n"
    elif kind == "block_list":
        text = "".join(" " * i + "-\n" for i in range(min(n, 3000))) + " " * min(n, 3000) + "1\n"
    else:
        text = "schema: 1\nline: " + "[" * n + "{" * (n // 2) + "\n"
    return text.encode("utf-8")


@st.composite
def non_utf8(draw: st.DrawFn) -> bytes:
    """Examples encoded other than in UTF-8, or with invalid sequences, lone surrogates and NUL bytes."""
    seed = SEEDS[draw(st.integers(min_value=0, max_value=len(SEEDS) - 1))]
    seed = seed.replace("name: ", "name: Tüg ß ", 1)
    kind = draw(st.sampled_from(["latin-1", "utf-16", "utf-16-le", "utf-32", "cp1252", "inject", "nul"]))
    if kind == "inject":
        raw = bytearray(seed.encode("utf-8"))
        bad = draw(st.sampled_from([b"\xff", b"\xc3", b"\xc0\x80", b"\xed\xb2\x80", b"\xf8\x88\x80\x80\x80"]))
        pos = draw(st.integers(min_value=0, max_value=len(raw)))
        raw[pos:pos] = bad
        return bytes(raw)
    if kind == "nul":
        raw = bytearray(seed.encode("utf-8"))
        pos = draw(st.integers(min_value=0, max_value=len(raw)))
        raw[pos:pos] = b"\x00"
        return bytes(raw)
    return seed.encode(kind, errors="replace")


def strategies(near_limit: bool = False) -> dict[str, st.SearchStrategy[bytes]]:
    """The document strategies by name."""
    return {
        "structural_mutation": structural_mutation(),
        "value_substitution": value_substitution(),
        "byte_edits": byte_edits(),
        "malformed_yaml": malformed_yaml(),
        "empty_or_enormous": empty_or_enormous(near_limit),
        "alias_bomb": alias_bomb(),
        "deep_nesting": deep_nesting(),
        "non_utf8": non_utf8(),
    }


# the mutations of the examples weighted up: they reach deepest into the schema
WEIGHTS = {"structural_mutation": 2, "value_substitution": 2, "byte_edits": 2}


def labelled_documents(near_limit: bool = False) -> st.SearchStrategy[tuple[str, bytes]]:
    """(strategy name, document bytes) from every strategy."""
    parts = []
    for name, strategy in strategies(near_limit).items():
        parts += [strategy.map(lambda b, n=name: (n, b))] * WEIGHTS.get(name, 1)
    return st.one_of(parts)


def documents(near_limit: bool = False) -> st.SearchStrategy[bytes]:
    """Document bytes from every strategy."""
    return labelled_documents(near_limit).map(lambda item: item[1])


# ---------------------------------------------------------------------------------------------------
# the properties


def _editor_lines(data: bytes) -> list[int]:
    """Characters of each line of the document as an editor shows it: lines end at LF, CRLF or a lone
    CR and nowhere else (not at NEL, LS, PS, form feed, vertical tab or FS/GS/RS, which YAML or
    ``str.splitlines`` also count; docs/reliability.md open point 8). The text is decoded as the loader
    decodes it (UTF-8, a leading BOM dropped); bytes that are not UTF-8 become U+FFFD, which leaves the
    text before the first bad byte, where the loader reports it, unchanged."""
    text = data.decode("utf-8-sig", errors="replace")
    return [len(line) for line in re.split(r"\r\n|\r|\n", text)]


def _check_issue(issue: Issue, lines: list[int], filename: str = FILENAME) -> None:
    assert isinstance(issue, Issue), issue
    assert issue.file == filename, issue
    assert 1 <= issue.line <= len(lines), (issue, len(lines))
    assert 1 <= issue.col <= lines[issue.line - 1] + 1, (issue, lines[issue.line - 1])
    assert isinstance(issue.path, str), issue
    assert issue.message.strip(), issue
    assert issue.severity in ("error", "warning"), issue
    assert not issue.message.startswith(INTERNAL), issue.message
    text = issue.format()
    assert text.startswith(f"{filename}:{issue.line}:{issue.col}: "), text
    assert f": {issue.where()}: " in text, text  # the path, with the element's name in line[i] (name)


def _finite_numbers(node: Any) -> bool:
    if isinstance(node, float):
        return math.isfinite(node)
    if isinstance(node, dict):
        return all(_finite_numbers(v) for v in node.values())
    if isinstance(node, list | tuple):
        return all(_finite_numbers(v) for v in node)
    return True


_TMP = Path(tempfile.mkdtemp(prefix="shaftcheck-fuzz-"))
atexit.register(shutil.rmtree, _TMP, True)


def check_document(data: bytes) -> str:
    """Assert properties 1-4 for one document; returns 'valid' or 'invalid'."""
    lines = _editor_lines(data)
    t0 = time.process_time()
    spec, issues = validate_bytes(data, FILENAME)
    assert time.process_time() - t0 < SECONDS_PER_DOCUMENT, "the loader took too long"
    errors = [i for i in issues if i.severity == "error"]
    for issue in issues:
        _check_issue(issue, lines)
    if spec is None:
        assert errors, "an invalid document must come with at least one error"
    else:
        assert not errors, errors
        assert _finite_numbers(spec.model_dump()), "a valid spec holds a non-finite number"
    # the same bytes through a file: only SpecError may escape, with the same errors
    path = _TMP / FILENAME
    path.write_bytes(data)
    try:
        loaded = load_spec(path)
    except SpecError as exc:
        assert spec is None, "load_spec refused what validate_bytes accepted"
        assert exc.issues, "a SpecError must carry at least one error"
        for issue in exc.issues + exc.warnings:
            _check_issue(issue, lines, str(path))
        # the same errors at the same places (a message may differ: the file path knows the file size)
        assert {(i.line, i.col, i.path) for i in exc.issues} == {(i.line, i.col, i.path) for i in errors}
        return "invalid"
    assert spec is not None, "load_spec accepted what validate_bytes refused"
    assert loaded.model_dump() == spec.model_dump()
    return "valid"


# CI budget: 120 documents (~4 s idle; 250 took 34 s on a busy day of the shared 2-core machine). The
# long run with the same strategies and checks, 20 000 documents: benchmarks/fuzz_spec.py
@settings(
    max_examples=120,
    deadline=None,
    database=None,
    derandomize=True,  # CI runs the same documents every time; the long run explores (benchmarks/)
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.large_base_example],
)
@given(data=documents())
def test_fuzzed_documents_give_located_issues_and_only_spec_error(data: bytes) -> None:
    check_document(data)


def test_the_seeds_are_valid_specs() -> None:
    # the mutations start from valid documents: otherwise every mutant would fail for the seed's fault
    assert len(SEEDS) >= 3
    for text in SEEDS:
        assert check_document(text.encode("utf-8")) == "valid"


def test_alias_bomb_is_refused_quickly_with_its_position() -> None:
    # 10 levels of fan-out 10 would expand to 2e10 nodes; the composer stops at MAX_NODES
    lines = ['a0: &a0 ["lol", "lol"]'] + [
        f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 10) + "]" for k in range(1, 11)
    ]
    data = ("\n".join(lines) + "\n").encode()
    t0 = time.perf_counter()
    spec, issues = validate_bytes(data, FILENAME)
    assert time.perf_counter() - t0 < 2.0
    assert spec is None
    msgs = [i.message for i in issues]
    assert any("too large after alias expansion" in m or "too many aliases" in m for m in msgs), msgs
    check_document(data)


def test_deep_nesting_is_refused_with_its_position() -> None:
    data = ("schema: 1\nline: " + "[" * 20_000 + "]" * 20_000 + "\n").encode()
    spec, issues = validate_bytes(data, FILENAME)
    assert spec is None
    deep = [i for i in issues if "nesting deeper than" in i.message]
    # the root mapping is level 1, so the 32nd '[' opens level 33: line 2, column 7 + 31 = 38 ('line: '
    # takes columns 1-6), with the path of the 31 lists above it
    assert deep and (deep[0].line, deep[0].col) == (2, 38), deep
    assert deep[0].path == "line" + ".0" * 31


def test_non_utf8_byte_is_located_exactly() -> None:
    text = SEEDS[0]
    pos = text.index("name: ") + len("name: ")
    data = text[:pos].encode() + b"\xff" + text[pos:].encode()
    spec, issues = validate_bytes(data, FILENAME)
    assert spec is None and len(issues) == 1
    line = text[:pos].count("\n") + 1
    col = pos - (text.rfind("\n", 0, pos) + 1) + 1
    assert (issues[0].line, issues[0].col) == (line, col)
    assert "not valid UTF-8" in issues[0].message and "0xff" in issues[0].message


def test_oversize_file_is_refused_before_reading_it_whole(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    with open(path, "wb") as fh:
        fh.write(SEEDS[0].encode())
        fh.seek(50 * 1024 * 1024)  # a 50 MiB sparse file
        fh.write(b"\n")
    t0 = time.perf_counter()
    try:
        load_spec(path)
    except SpecError as exc:
        assert "file too large" in exc.issues[0].message
        assert (exc.issues[0].line, exc.issues[0].col) == (1, 1)
    else:  # pragma: no cover - the assertion below reports it
        raise AssertionError("a 50 MiB file was accepted")
    assert time.perf_counter() - t0 < 2.0
    assert os.path.getsize(path) > MAX_FILE_BYTES


def test_documents_at_the_size_limit() -> None:
    # just below the 2 MiB limit the file is read and the long value is refused at its own line;
    # one byte above it the file is refused unread (line 1, column 1)
    seed = SEEDS[0]
    below = seed.replace("name: ", "name: " + "x" * (MAX_FILE_BYTES - len(seed) - 64), 1).encode()
    assert len(below) <= MAX_FILE_BYTES
    spec, issues = validate_bytes(below, FILENAME)
    line = seed[: seed.index("name: ")].count("\n") + 1
    assert spec is None and [(i.line, i.path) for i in issues] == [(line, "vessel.name")], issues
    assert "at most 200 characters" in issues[0].message
    check_document(below)
    above = seed.encode() + b"#" * (MAX_FILE_BYTES + 1 - len(seed.encode()))
    spec, issues = validate_bytes(above, FILENAME)
    assert spec is None and len(issues) == 1 and (issues[0].line, issues[0].col) == (1, 1)
    assert "file too large" in issues[0].message


# ---------------------------------------------------------------------------------------------------
# positions after unusual line breaks (docs/reliability.md open point 8): every position is the one an
# editor shows, line = LF/CRLF/CR line ends before the offset + 1, column = characters after the last
# such line end + 1. The expected values are counted by hand from the documents below.


def _only_issue(data: bytes) -> Issue:
    spec, issues = validate_bytes(data, FILENAME)
    assert spec is None and len(issues) == 1, issues
    check_document(data)
    return issues[0]


def test_form_feeds_and_a_tab_are_one_editor_line() -> None:
    # b"\x0c\x0c\t:" is one line for an editor (str.splitlines made it three, the tab on line 3);
    # the real fault is the first form feed, a character YAML does not allow: line 1, column 1
    issue = _only_issue(b"\x0c\x0c\t:")
    assert (issue.line, issue.col) == (1, 1), issue
    assert "U+000C" in issue.message and "not allowed" in issue.message, issue.message


def test_next_line_characters_do_not_start_editor_lines() -> None:
    # "[" NEL NEL: PyYAML's mark put the end of the stream on line 3; an editor shows one line of three
    # characters, so the unclosed flow list ends at line 1, column 4
    issue = _only_issue(b"[\xc2\x85\xc2\x85")
    assert (issue.line, issue.col) == (1, 4), issue
    assert "YAML syntax error" in issue.message


def test_line_and_paragraph_separators_do_not_start_editor_lines() -> None:
    # a tab that YAML sees as indentation after an LS: "schema: 1" is 9 characters, LS the 10th, the
    # tab the 11th of the only editor line
    issue = _only_issue("schema: 1\u2028\tvessel: x\n".encode())
    assert (issue.line, issue.col) == (1, 11), issue
    assert "tab character in the indentation" in issue.message
    # "a: 1" PS "b: [" LS LF: the stream ends after the LF, at line 2 column 1 (PyYAML: line 4)
    issue = _only_issue("a: 1\u2029b: [\u2028\n".encode())
    assert (issue.line, issue.col) == (2, 1), issue
    assert "YAML syntax error" in issue.message


def test_crlf_and_cr_line_ends_count_once() -> None:
    # the same documents with LF, CRLF and CR line ends give the same positions (CRLF is one line end)
    tab = "schema: 1\nvessel:\n  name: x\n\tice_class: IA\n"
    for eol in ("\n", "\r\n", "\r"):
        issue = _only_issue(tab.replace("\n", eol).encode())
        assert (issue.line, issue.col) == (4, 1), (eol, issue)
        assert "tab character" in issue.message
    # a schema error deep in an example: the same line and column whatever the line ends
    seed = SEEDS[0]
    bad = seed.replace("blades: 4", "blades: 9", 1)
    assert bad != seed
    row = bad[: bad.index("blades: 9")].count("\n") + 1
    col = bad.index("blades: 9") - (bad.rfind("\n", 0, bad.index("blades: 9")) + 1) + len("blades: ") + 1
    for eol in ("\n", "\r\n", "\r"):
        data = bad.replace("\n", eol).encode()
        spec, issues = validate_bytes(data, FILENAME)
        assert spec is None
        assert [(i.line, i.col, i.path) for i in issues if i.severity == "error"] == [
            (row, col, "propeller.blades")
        ], eol
        check_document(data)


def test_non_utf8_byte_after_cr_and_multibyte_characters() -> None:
    # a lone CR ends a line; the column counts characters, not bytes: "b: Tüg " is 7 characters
    # (8 bytes) before the bad byte, so it is at line 2, column 8
    issue = _only_issue("a: 1\rb: Tüg ".encode() + b"\xff")
    assert (issue.line, issue.col) == (2, 8), issue
    assert "not valid UTF-8" in issue.message and "0xff" in issue.message


# ---------------------------------------------------------------------------------------------------
# the node budget: the message says what happened


def test_huge_flow_list_without_aliases_is_refused_as_too_many_nodes() -> None:
    # 700 000 items, no alias: refused at the node that passes the budget, and aliases are not named.
    # Nodes counted: the root mapping, 'schema', 1, 'extra', the list (5), then item j is node 6 + j,
    # so item j = MAX_NODES - 5 is the first one over; item j starts at column 9 + 2 j of line 2
    data = b"schema: 1\nextra: [" + b"1," * 700_000 + b"1]\n"
    assert len(data) < MAX_FILE_BYTES
    t0 = time.perf_counter()
    issue = _only_issue(data)
    assert time.perf_counter() - t0 < 10.0
    j = MAX_NODES - 5
    assert (issue.line, issue.col, issue.path) == (2, 9 + 2 * j, f"extra.{j}"), issue
    assert "too many nodes" in issue.message and f"more than {MAX_NODES}" in issue.message
    assert "alias" not in issue.message, issue.message


def test_node_budget_names_aliases_only_when_they_repeat_nodes() -> None:
    # 60 uses of a 4-node list (240 repeated nodes) beside a 30 000-item plain list: too many nodes,
    # of which the aliases made 240; the classic alias bomb is named as such
    data = b"a: &a [1, 2, 3]\nb: [" + b"*a, " * 60 + b"]\nextra: [" + b"1," * 30_000 + b"1]\n"
    issue = _only_issue(data)
    assert issue.message.startswith("the document has too many nodes"), issue.message
    assert "240 of them repeated by aliases" in issue.message, issue.message
    bomb = ['a0: &a0 ["lol", "lol"]'] + [
        f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 10) + "]" for k in range(1, 11)
    ]
    issue = _only_issue(("\n".join(bomb) + "\n").encode())
    assert issue.message.startswith("the document is too large after alias expansion"), issue.message
