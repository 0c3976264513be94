"""Safe YAML reading with positions: every mapping key and every value knows its line and column.

The text is parsed into PyYAML *events* with ``yaml.SafeLoader``'s scanner and parser, and the tree is
composed here rather than by PyYAML's composer, for four reasons:

* positions: each :class:`MapNode` keeps the mark of every key and each value node its own mark, so a
  pydantic error location (``('line', 3, 'shaft', 'd')``) can be turned back into ``LINE:COL``;
* duplicate keys are errors (PyYAML silently keeps the last one, which would let a second
  ``prime_mover:`` replace the first);
* limits: nesting depth, number of aliases and the number of nodes after alias expansion are
  bounded (an "alias bomb" is refused before anything walks the expanded tree), and the composer is
  iterative, so no input can exhaust the Python stack;
* only the YAML core scalar types are built (str, int, float, bool, null; timestamps stay strings),
  with SafeLoader's resolver and constructors; any other tag is an error.

Everything that goes wrong is reported as a :class:`YamlProblem` (1-based line and column); this
module raises nothing else for any text. Every position is the one an editor shows: it is computed
from the character offset (PyYAML's ``Mark.index``) counting only LF, CRLF and CR as line ends
(:class:`LineTable`), not from PyYAML's line and column, which also count NEL, LS and PS.
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass, field
from typing import Any

import yaml
from yaml.constructor import SafeConstructor
from yaml.events import (
    AliasEvent,
    DocumentStartEvent,
    MappingEndEvent,
    MappingStartEvent,
    ScalarEvent,
    SequenceEndEvent,
    SequenceStartEvent,
    StreamEndEvent,
    StreamStartEvent,
)
from yaml.resolver import Resolver

MAX_DEPTH = 32  # nested mappings/sequences
MAX_ALIASES = 64  # alias uses (*name) per file
MAX_NODES = 20_000  # nodes after alias expansion (a full spec has a few hundred)

_TAG = "tag:yaml.org,2002:"
_SCALAR_TAGS = {_TAG + t for t in ("str", "int", "float", "bool", "null")}
_MAP_TAGS = {None, "!", _TAG + "map"}
_SEQ_TAGS = {None, "!", _TAG + "seq"}


@dataclass(frozen=True)
class Mark:
    """A position in the file, 1-based."""

    line: int
    col: int


@dataclass(frozen=True)
class YamlProblem:
    """A problem found while reading the YAML text (before any schema validation)."""

    line: int
    col: int
    path: tuple[str | int, ...]
    message: str


@dataclass
class Node:
    mark: Mark
    size: int = 1  # number of nodes in this subtree (for the alias budget)


@dataclass
class ScalarNode(Node):
    value: Any = None
    text: str = ""  # the scalar as written (for messages)


@dataclass
class SeqNode(Node):
    items: list[Node] = field(default_factory=list)


@dataclass
class MapNode(Node):
    keys: dict[str, Mark] = field(default_factory=dict)
    values: dict[str, Node] = field(default_factory=dict)


@dataclass
class ReadResult:
    """Result of :func:`read_yaml`: plain Python data, the positioned tree, and the problems found.

    ``data``/``root`` are None when the text could not be read far enough to validate it.
    ``bad_paths`` are locations that already carry a YAML-level problem (the validator's errors
    there are redundant and are dropped by the loader).
    """

    data: Any
    root: Node | None
    problems: list[YamlProblem]
    bad_paths: set[tuple[str | int, ...]] = field(default_factory=set)

    @property
    def fatal(self) -> bool:
        return self.root is None


class _AbortError(Exception):
    """Stop composing: a problem that makes the rest of the tree meaningless."""


# Line ends as an editor counts them (LF, CRLF, lone CR), and as YAML 1.1 counts them (also NEL, LS, PS).
_EDITOR_BREAK = re.compile(r"\r\n|\r|\n")
_YAML_BREAK = re.compile(r"\r\n|[\r\n\x85\u2028\u2029]")


class LineTable:
    """Editor positions (1-based line and column) of character offsets into one text.

    An editor starts a new line after LF, CRLF or a lone CR, and nowhere else. PyYAML's marks also
    start lines at NEL (U+0085), LS (U+2028) and PS (U+2029), and ``str.splitlines`` at form feed,
    vertical tab and FS/GS/RS too, so neither is used for positions: every position of this package is
    computed from a character offset (PyYAML's ``Mark.index``) with this table.

    line = (number of LF/CRLF/CR line ends that end at or before the offset) + 1;
    col = (number of characters between the last such line end and the offset) + 1.
    """

    def __init__(self, text: str):
        self.length = len(text)
        self.starts = [0] + [m.end() for m in _EDITOR_BREAK.finditer(text)]

    def position(self, index: int) -> Mark:
        """The editor position of character ``index`` (clamped to ``0 .. len(text)``)."""
        index = max(0, min(int(index), self.length))
        n = bisect.bisect_right(self.starts, index) - 1
        return Mark(n + 1, index - self.starts[n] + 1)

    def mark(self, m: Any) -> Mark:
        """The editor position of a PyYAML mark (from its character offset); line 1, column 1 for None."""
        if m is None:
            return Mark(1, 1)
        return self.position(m.index)


def editor_position(text: str, index: int) -> Mark:
    """1-based line and column of character ``index`` of ``text`` as an editor shows it (see
    :class:`LineTable`)."""
    return LineTable(text).position(index)


def check_tabs(text: str, lines: LineTable | None = None) -> list[YamlProblem]:
    """Tabs in indentation are refused (YAML forbids them and they make the nesting ambiguous).

    Indentation is what YAML sees as such, the blanks at the start of a YAML line (YAML 1.1 line
    breaks: LF, CR, CRLF, NEL, LS, PS); the tab is reported at its editor position (:class:`LineTable`).
    """
    lines = lines if lines is not None else LineTable(text)
    problems = []
    breaks = list(_YAML_BREAK.finditer(text))
    starts = [0] + [m.end() for m in breaks]
    ends = [m.start() for m in breaks] + [len(text)]
    for start, end in zip(starts, ends, strict=True):
        line = text[start:end]
        indent = re.match(r"[ \t]*", line).group(0)  # type: ignore[union-attr]
        if "\t" in indent and line.strip() and not line.lstrip(" \t").startswith("#"):
            mark = lines.position(start + indent.index("\t"))
            problems.append(
                YamlProblem(mark.line, mark.col, (), "tab character in the indentation: indent with spaces")
            )
    return problems


class _Composer:
    """Iterative composer over PyYAML events, building positioned nodes and plain data together."""

    def __init__(self, text: str, lines: LineTable | None = None):
        self.text = text
        self.lines = lines if lines is not None else LineTable(text)
        self.problems: list[YamlProblem] = []
        self.bad_paths: set[tuple[str | int, ...]] = set()
        self.anchors: dict[str, tuple[Node, Any, bool]] = {}  # name -> (node, data, complete)
        self.aliases = 0
        self.expanded = 0
        self.alias_nodes = 0  # of ``expanded``: the nodes that alias uses repeated
        self.resolver = Resolver()
        self.constructor = SafeConstructor()

    # -- helpers ---------------------------------------------------------------------------------------
    def problem(self, mark: Mark, path: tuple[str | int, ...], message: str, bad_value: bool = True) -> None:
        """Record a problem; ``bad_value`` marks the value at ``path`` as already reported."""
        self.problems.append(YamlProblem(mark.line, mark.col, path, message))
        if bad_value:
            self.bad_paths.add(path)

    def abort(self, mark: Mark, path: tuple[str | int, ...], message: str) -> None:
        self.problem(mark, path, message)
        raise _AbortError

    def count(self, n: int, mark: Mark, path: tuple[str | int, ...], alias: bool = False) -> None:
        """Add ``n`` nodes to the document's node budget (``alias``: an alias use repeating them)."""
        self.expanded += n
        if alias:
            self.alias_nodes += n
        if self.expanded > MAX_NODES:
            # say what happened: aliases are named only when they repeated nodes, and the headline is
            # the alias expansion only when it made most of them (an "alias bomb")
            repeated = f", {self.alias_nodes} of them repeated by aliases" if self.alias_nodes else ""
            if 2 * self.alias_nodes > self.expanded:
                message = (
                    f"the document is too large after alias expansion (more than {MAX_NODES} nodes"
                    f"{repeated}; a spec has a few hundred)"
                )
            else:
                message = (
                    f"the document has too many nodes (more than {MAX_NODES} keys, values, lists and "
                    f"mappings{repeated}; a spec has a few hundred)"
                )
            self.abort(mark, path, message)

    def scalar(self, event: ScalarEvent, path: tuple[str | int, ...]) -> tuple[ScalarNode, Any]:
        mark = self.lines.mark(event.start_mark)
        tag = event.tag
        if tag is None or tag == "!":
            tag = self.resolver.resolve(yaml.ScalarNode, event.value, event.implicit)
            if tag not in _SCALAR_TAGS and tag != _TAG + "timestamp":
                tag = _TAG + "str"  # implicit 'merge' ('<<') or 'value' ('=') as a plain value: text
        node = ScalarNode(mark=mark, text=event.value)
        if tag == _TAG + "timestamp":
            value: Any = event.value  # dates stay strings; fields that want a date validate them
        elif tag in _SCALAR_TAGS:
            try:
                ctor = self.constructor.yaml_constructors[tag]
                value = ctor(self.constructor, yaml.ScalarNode(tag, event.value))
            except Exception as exc:  # e.g. '!!int abc', an integer with too many digits
                reason = str(exc).split(";")[0][:100]
                self.problem(
                    mark, path, f"cannot read {event.value[:40]!r} as {tag.rsplit(':', 1)[-1]}: {reason}"
                )
                value = event.value
        else:
            self.problem(mark, path, f"unsupported YAML tag {tag!r}: only plain values are allowed")
            value = event.value
        node.value = value
        return node, value

    # -- the composer ------------------------------------------------------------------------------------
    def compose(self, events: Any) -> tuple[Node | None, Any]:
        """Return (root node, data) of the single document in ``events``."""
        root: Node | None = None
        root_data: Any = None
        # stack frames: [node, data, path, pending_key, pending_key_mark, merges]
        stack: list[list[Any]] = []
        documents = 0

        def attach(node: Node, data: Any) -> None:
            nonlocal root, root_data
            if not stack:
                root, root_data = node, data
                return
            frame = stack[-1]
            parent = frame[0]
            if isinstance(parent, SeqNode):
                parent.items.append(node)
                frame[1].append(data)
            else:
                key, key_mark = frame[3], frame[4]
                frame[3] = None
                if key is _DUPLICATE:
                    return
                if key is _MERGE:
                    frame[5].append((node, data, key_mark))
                    return
                parent.keys[key] = key_mark
                parent.values[key] = node
                frame[1][key] = data

        def child_path(key_or_index: str | int | None = None) -> tuple[str | int, ...]:
            if not stack:
                return ()
            frame = stack[-1]
            if isinstance(frame[0], SeqNode):
                return (*frame[2], len(frame[0].items))
            key = frame[3]
            if isinstance(key, str):
                return (*frame[2], key)
            return tuple(frame[2])

        def expecting_key() -> bool:
            return bool(stack) and isinstance(stack[-1][0], MapNode) and stack[-1][3] is None

        for event in events:
            if isinstance(event, StreamStartEvent | StreamEndEvent):
                continue
            if isinstance(event, DocumentStartEvent):
                documents += 1
                if documents > 1:
                    self.abort(
                        self.lines.mark(event.start_mark),
                        (),
                        "more than one YAML document ('---'): give one spec per file",
                    )
                continue
            if isinstance(event, yaml.DocumentEndEvent):
                continue
            mark = self.lines.mark(event.start_mark)
            if isinstance(event, ScalarEvent) and expecting_key():
                frame = stack[-1]
                key = event.value
                if event.tag not in (None, "!", _TAG + "str"):
                    self.abort(mark, tuple(frame[2]), f"unsupported tag on a mapping key: {event.tag!r}")
                if key == "<<" and event.style is None and event.tag is None:
                    frame[3], frame[4] = _MERGE, mark
                elif key in frame[0].keys:
                    first = frame[0].keys[key]
                    self.problem(
                        mark,
                        (*frame[2], key),
                        f"duplicate key {key!r} (first given at line {first.line}); each key may appear once",
                        bad_value=False,
                    )
                    frame[3], frame[4] = _DUPLICATE, mark
                else:
                    frame[3], frame[4] = key, mark
                self.count(1, mark, tuple(frame[2]))
                continue
            if expecting_key() and not isinstance(event, MappingEndEvent | SequenceEndEvent):
                # a mapping, sequence or alias used as a key
                self.abort(mark, tuple(stack[-1][2]), "mapping keys must be plain names")
            path = child_path()
            if isinstance(event, ScalarEvent):
                node, data = self.scalar(event, path)
                self.count(1, mark, path)
                if event.anchor:
                    self.anchors[event.anchor] = (node, data, True)
                attach(node, data)
            elif isinstance(event, AliasEvent):
                self.aliases += 1
                if self.aliases > MAX_ALIASES:
                    self.abort(mark, path, f"too many aliases (more than {MAX_ALIASES}) in one file")
                if event.anchor not in self.anchors:
                    self.abort(mark, path, f"alias *{event.anchor} refers to no anchor defined before it")
                node, data, complete = self.anchors[event.anchor]
                if not complete:
                    self.abort(mark, path, f"alias *{event.anchor} refers to the collection that contains it")
                self.count(node.size, mark, path, alias=True)
                attach(node, data)
            elif isinstance(event, MappingStartEvent | SequenceStartEvent):
                is_map = isinstance(event, MappingStartEvent)
                allowed = _MAP_TAGS if is_map else _SEQ_TAGS
                if event.tag not in allowed:
                    self.abort(
                        mark, path, f"unsupported YAML tag {event.tag!r}: only plain mappings and lists"
                    )
                if len(stack) >= MAX_DEPTH:
                    self.abort(mark, path, f"nesting deeper than {MAX_DEPTH} levels")
                node = MapNode(mark=mark) if is_map else SeqNode(mark=mark)
                data = {} if is_map else []
                if event.anchor:
                    self.anchors[event.anchor] = (node, data, False)
                self.count(1, mark, path)
                stack.append([node, data, path, None, None, [], event.anchor])
            elif isinstance(event, MappingEndEvent | SequenceEndEvent):
                frame = stack.pop()
                node, data = frame[0], frame[1]
                if isinstance(node, MapNode):
                    self._merge(node, data, frame[5], tuple(frame[2]))
                    node.size = 1 + len(node.keys) + sum(v.size for v in node.values.values())
                else:
                    node.size = 1 + sum(v.size for v in node.items)
                if frame[6]:
                    self.anchors[frame[6]] = (node, data, True)
                attach(node, data)
        return root, root_data

    def _merge(self, node: MapNode, data: dict, merges: list[tuple[Node, Any, Mark]], path: tuple) -> None:
        """YAML merge keys ``<<: *base`` (or a list of them): keys given explicitly win."""
        sources: list[tuple[Node, Any]] = []
        for value_node, value, key_mark in merges:
            if isinstance(value_node, MapNode):
                sources.append((value_node, value))
            elif isinstance(value_node, SeqNode) and all(isinstance(i, MapNode) for i in value_node.items):
                sources.extend(zip(value_node.items, value, strict=True))
            else:
                self.problem(key_mark, path, "a merge key '<<' needs a mapping or a list of mappings")
        for src_node, src in sources:
            assert isinstance(src_node, MapNode)
            for key, sub in src_node.values.items():
                if key not in node.values:
                    node.keys[key] = src_node.keys[key]
                    node.values[key] = sub
                    data[key] = src[key]


_DUPLICATE = object()
_MERGE = object()


def read_yaml(text: str) -> ReadResult:
    """Parse ``text`` (one YAML document) into plain data plus a positioned node tree.

    Never raises for bad text: problems are returned in :attr:`ReadResult.problems`; the result is
    fatal (``root is None``) when nothing could be validated.
    """
    lines = LineTable(text)
    tabs = check_tabs(text, lines)
    if tabs:
        return ReadResult(None, None, tabs)
    composer = _Composer(text, lines)
    try:
        root, data = composer.compose(yaml.parse(text, Loader=yaml.SafeLoader))
    except _AbortError:
        return ReadResult(None, None, composer.problems)
    except yaml.MarkedYAMLError as exc:
        mark = lines.mark(exc.problem_mark if exc.problem_mark is not None else exc.context_mark)
        what = exc.problem or "invalid YAML"
        context = f" ({exc.context})" if exc.context else ""
        composer.problems.append(YamlProblem(mark.line, mark.col, (), f"YAML syntax error: {what}{context}"))
        return ReadResult(None, None, composer.problems)
    except yaml.reader.ReaderError as exc:
        mark = lines.position(exc.position)
        composer.problems.append(
            YamlProblem(mark.line, mark.col, (), f"{_character(exc.character)} is not allowed in a YAML file")
        )
        return ReadResult(None, None, composer.problems)
    except yaml.YAMLError as exc:
        composer.problems.append(YamlProblem(1, 1, (), f"invalid YAML: {exc}"))
        return ReadResult(None, None, composer.problems)
    except RecursionError:  # cannot happen with the iterative composer; kept as a guarantee
        composer.problems.append(YamlProblem(1, 1, (), f"nesting deeper than {MAX_DEPTH} levels"))
        return ReadResult(None, None, composer.problems)
    if root is None:
        composer.problems.append(
            YamlProblem(1, 1, (), "the file is empty: expected a spec starting with 'schema: 1'")
        )
        return ReadResult(None, None, composer.problems)
    if not isinstance(root, MapNode):
        kind = "a list" if isinstance(root, SeqNode) else f"a single value ({_short(root)})"
        composer.problems.append(
            YamlProblem(
                root.mark.line,
                root.mark.col,
                (),
                f"the top level must be a mapping of keys (schema:, vessel:, ...), got {kind}",
            )
        )
        return ReadResult(None, None, composer.problems)
    return ReadResult(data, root, composer.problems, composer.bad_paths)


def _character(character: Any) -> str:
    """A character named for a message: ``character '\\x0c' (U+000C)`` (PyYAML gives its code point)."""
    if isinstance(character, int) and not isinstance(character, bool) and 0 <= character <= 0x10FFFF:
        return f"character {chr(character)!r} (U+{character:04X})"
    if isinstance(character, str) and len(character) == 1:
        return f"character {character!r} (U+{ord(character):04X})"
    return f"character {character!r}"


def _short(node: Node) -> str:
    text = node.text if isinstance(node, ScalarNode) else ""
    return repr(text[:30])


def node_at(root: Node, path: tuple[str | int, ...]) -> Node | None:
    """The node at ``path`` (keys and indices), or None."""
    node: Node | None = root
    for el in path:
        if isinstance(node, MapNode) and isinstance(el, str) and el in node.values:
            node = node.values[el]
        elif isinstance(node, SeqNode) and isinstance(el, int) and 0 <= el < len(node.items):
            node = node.items[el]
        else:
            return None
    return node
