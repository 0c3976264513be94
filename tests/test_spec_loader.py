"""The spec loader: every problem reported with its exact field path and line (issue 2, items 4-6).

The expected lines below are line numbers of BASE (a small valid spec written out in this file), so
each case can be checked by eye: "line 23" is the motor inertia, and so on.
"""

from __future__ import annotations

import hashlib
import math

import pytest

from shaftcheck.errors import Issue, SpecError
from shaftcheck.spec import (
    file_sha256,
    load_spec,
    load_spec_text,
    validate_bytes,
    validate_file,
    validate_text,
)
from shaftcheck.spec.loader import MAX_FILE_BYTES
from shaftcheck.spec.yamlpos import MAX_ALIASES, MAX_DEPTH

BASE = """\
schema: 1
vessel:
  name: Test Tug
  ice_class: IA
  rules: fsicr-2017
propeller:
  diameter: 1.2 m
  hub_diameter: 0.36 m
  blades: 4
  pitch_07: 1.1 m
  node: propeller
  entrained_water: 3.75 kg*m^2
  distance_to_joint: 1.75 m
prime_mover:
  kind: electric_motor
  rated_power: 600 kW
  rated_speed: 750 rpm
  torque_curve:
    - [0 rpm, 9.17 kN*m]
    - [750 rpm, 9.17 kN*m]
  control: {mode: speed, kp: 573, ki: 2570}
line:
  - inertia: {name: motor, J: 40 kg*m^2}
  - coupling: {name: coupling, k: 1.5 MN*m/rad, damping: {psi: 0.9}, T_KN: 25 kN*m, T_Kmax: 75 kN*m}
  - inertia: {name: coupling secondary, J: 1.2 kg*m^2}
  - cardan:
      name: UJ1
      beta: 5 deg
      yokes_J: [0.45, 0.45]
      spider_I: [0.012, 0.012, 0.024]
      inclination: {mode: dynamic, k_beta: 2.8 MN*m/rad, J_beta: 1100, c_beta: 5550}
  - shaft:
      name: propeller shaft
      length: 1.5 m
      d: 150 mm
      material: {uts: 900 MPa, yield: 650 MPa}
      section: propeller
  - inertia: {name: propeller, J: 15 kg*m^2}
operation:
  speed_min: 300 rpm
  speed_max: 750 rpm
analysis:
  speeds: {from: 300 rpm, to: 105 %, step: 15 rpm}
  inclinations: [3 deg, 5 deg, 8 deg]
"""

BASE_LINES = BASE.splitlines()


def mutate(old: str | tuple[str, ...], new: str | tuple[str, ...]) -> str:
    """BASE with the single occurrence of ``old`` replaced by ``new`` (fails loudly if not unique);
    tuples give several replacements."""
    olds = (old,) if isinstance(old, str) else old
    news = (new,) if isinstance(new, str) else new
    text = BASE
    for o, n in zip(olds, news, strict=True):
        assert text.count(o) == 1, f"mutation anchor {o!r} must occur exactly once"
        text = text.replace(o, n)
    return text


def errors_of(text: str) -> list[Issue]:
    spec, issues = validate_text(text, "vessel.yaml")
    errors = [i for i in issues if i.severity == "error"]
    assert spec is None and errors, "the mutated spec must be invalid"
    return errors


def test_base_is_valid_without_warnings() -> None:
    spec, issues = validate_text(BASE, "vessel.yaml")
    assert spec is not None
    assert issues == []
    # spot checks of the SI storage (closed-form unit conversions)
    assert spec.prime_mover.rated_speed == pytest.approx(750 * 2 * math.pi / 60, rel=1e-15)
    assert spec.prime_mover.rated_power == pytest.approx(600e3, rel=1e-15)
    assert spec.line[3].cardan is not None
    assert spec.line[3].cardan.beta == pytest.approx(math.radians(5), rel=1e-15)
    assert spec.line[4].shaft is not None and spec.line[4].shaft.d == pytest.approx(0.150, rel=1e-15)
    assert spec.line[4].shaft.material is not None
    assert spec.line[4].shaft.material.yield_strength == pytest.approx(650e6, rel=1e-15)
    # 'to: 105 %' resolves against the MCR speed (750 rpm, no gear): 787.5 rpm
    assert spec.analysis.speeds.stop == pytest.approx(787.5 * 2 * math.pi / 60, rel=1e-14)
    assert spec.analysis.speeds.stop_percent == 105.0


# (id, old text, new text, expected field path, expected line, words the message must contain)
BAD_INPUTS = [
    ("typo-key", "  diameter: 1.2 m", "  diamter: 1.2 m", "propeller.diamter", 7, "did you mean 'diameter'"),
    ("negative-inertia", "J: 40 kg*m^2", "J: -40 kg*m^2", "line.0.inertia.J", 23, "greater than 0"),
    ("zero-inertia", "J: 15 kg*m^2", "J: 0", "line.5.inertia.J", 38, "greater than 0"),
    ("dimension", "rated_speed: 750 rpm", "rated_speed: 750 kg", "prime_mover.rated_speed", 17, "[mass]"),
    ("beta-45", "beta: 5 deg", "beta: 45 deg", "line.3.cardan.beta", 28, "below 45 deg"),
    (
        "hub-ge-diameter",
        "hub_diameter: 0.36 m",
        "hub_diameter: 1.3 m",
        "propeller.hub_diameter",
        8,
        "smaller",
    ),
    ("nan", "pitch_07: 1.1 m", "pitch_07: .nan", "propeller.pitch_07", 10, "finite"),
    ("inf", "  diameter: 1.2 m", "  diameter: .inf", "propeller.diameter", 7, "finite"),
    ("nan-string", "pitch_07: 1.1 m", "pitch_07: nan m", "propeller.pitch_07", 10, "finite"),
    ("speed-range-empty", "from: 300 rpm", "from: 800 rpm", "analysis.speeds.to", 43, "empty"),
    (
        "node-no-inertia",
        "node: propeller",
        "node: propeler",
        "propeller.node",
        11,
        "not the name of an inertia",
    ),
    ("node-not-last", "node: propeller", "node: coupling secondary", "propeller.node", 11, "last inertia"),
    (
        "two-prime-movers",
        "line:\n",
        "prime_mover: {kind: diesel, rated_power: 3000 kW, rated_speed: 750 rpm}\nline:\n",
        "prime_mover",
        22,
        "duplicate key",
    ),
    (
        "fewer-than-two-inertias",
        BASE[BASE.index("  - inertia: {name: motor") : BASE.index("  - shaft:")],
        "",
        "line",
        22,
        "at least two inertia",
    ),
    (
        # motor, cardan, propeller and nothing elastic: the joint would sit in a rigid line
        "no-spring-degenerate-cardan",
        (
            "  - shaft:\n      name: propeller shaft\n      length: 1.5 m\n      d: 150 mm\n"
            "      material: {uts: 900 MPa, yield: 650 MPa}\n      section: propeller\n",
            "  - coupling: "
            "{name: coupling, k: 1.5 MN*m/rad, damping: {psi: 0.9}, T_KN: 25 kN*m, T_Kmax: 75 kN*m}\n",
        ),
        ("", ""),
        "line.2.cardan",
        25,
        "rigid line",
    ),
    ("unknown-element", "  - shaft:", "  - shafts:", "line.4.shafts", 32, "did you mean 'shaft'"),
    ("schema-missing", "schema: 1\n", "", "schema", 1, "required"),
    ("schema-2", "schema: 1", "schema: 2", "schema", 1, "unsupported schema version"),
    ("tab-indent", "  name: Test Tug", "\tname: Test Tug", "", 3, "tab"),
    ("duplicate-key", "  blades: 4\n", "  blades: 4\n  blades: 5\n", "propeller.blades", 10, "duplicate key"),
    ("blades-7", "blades: 4", "blades: 7", "propeller.blades", 9, "at most 6"),
    ("blades-text", "blades: 4", "blades: four", "propeller.blades", 9, "whole number"),
    ("class-vs-rules", "ice_class: IA", "ice_class: PC5", "vessel.ice_class", 4, "Polar Class"),
    ("unknown-rules", "rules: fsicr-2017", "rules: fsicr-2010", "vessel.rules", 5, "fsicr-2017"),
    ("yield-above-uts", "yield: 650 MPa", "yield: 950 MPa", "line.4.shaft.material.yield", 36, "uts"),
    (
        "bore-ge-d",
        "      d: 150 mm\n",
        "      d: 150 mm\n      d_i: 160 mm\n",
        "line.4.shaft.d_i",
        36,
        "smaller",
    ),
    (
        "curve-order",
        "- [750 rpm, 9.17 kN*m]",
        "- [0 rpm, 9.17 kN*m]",
        "prime_mover.torque_curve.1.0",
        20,
        "increase",
    ),
    (
        "dynamic-needs-k-beta",
        "k_beta: 2.8 MN*m/rad, ",
        "",
        "line.3.cardan.inclination.k_beta",
        31,
        "k_beta",
    ),
    (
        "needs-distance",
        "  distance_to_joint: 1.75 m\n",
        "",
        "propeller.distance_to_joint",
        6,
        "distance_to_joint",
    ),
    (
        "speed-min-max",
        "speed_min: 300 rpm",
        "speed_min: 800 rpm",
        "operation.speed_max",
        41,
        "above speed_min",
    ),
    ("percent-range", "to: 105 %", "to: 250 %", "analysis.speeds.to", 43, "percentage"),
    ("percent-text", "to: 105 %", "to: abc %", "analysis.speeds.to", 43, "percentage"),
    ("inclination-50", "8 deg]", "50 deg]", "analysis.inclinations.2", 44, "[0, 45)"),
    ("inclination-negative", "[3 deg,", "[-3 deg,", "analysis.inclinations.0", 44, "got -3 deg"),
    (
        # the joint UJ1 is dynamic: it cannot be scanned from beta0 = 0
        "dynamic-joint-at-zero",
        "[3 deg, 5 deg",
        "[3 deg, 0 deg",
        "analysis.inclinations.1",
        44,
        "cannot start at beta0 = 0 deg",
    ),
    ("beta-negative", "beta: 5 deg", "beta: -5 deg", "line.3.cardan.beta", 28, "greater than 0"),
    (
        "one-item-line",
        BASE[BASE.index("  - coupling:") : BASE.index("operation:")],
        "",
        "line",
        22,
        "at least two inertias (the prime mover side and the propeller) connected by a spring",
    ),
    (
        # motor, cardan, propeller: no spring anywhere (the joint's own error is the case above)
        "no-spring-at-all",
        (
            "  - shaft:\n      name: propeller shaft\n      length: 1.5 m\n      d: 150 mm\n"
            "      material: {uts: 900 MPa, yield: 650 MPa}\n      section: propeller\n",
            "  - coupling: "
            "{name: coupling, k: 1.5 MN*m/rad, damping: {psi: 0.9}, T_KN: 25 kN*m, T_Kmax: 75 kN*m}\n",
        ),
        ("", ""),
        "line",
        22,
        "needs at least one elastic element between inertias",
    ),
    ("duplicate-name", "name: coupling secondary", "name: motor", "line.2.inertia.name", 25, "already used"),
    (
        "two-dampings",
        "damping: {psi: 0.9}",
        "damping: {psi: 0.9, loss_factor: 0.1}",
        "line.1.coupling.damping",
        24,
        "exactly one",
    ),
    (
        "mapping-expected",
        "control: {mode: speed, kp: 573, ki: 2570}",
        "control: fast",
        "prime_mover.control",
        21,
        "mapping",
    ),
    ("unknown-case", "analysis:\n", "analysis:\n  cases: [1, 5]\n", "analysis.cases", 43, "case"),
    ("unknown-unit", "length: 1.5 m", "length: 1.5 furlongz", "line.4.shaft.length", 34, "unknown unit"),
    (
        "hz-ambiguous",
        "rated_speed: 750 rpm",
        "rated_speed: 12.5 Hz",
        "prime_mover.rated_speed",
        17,
        "ambiguous",
    ),
    ("stiffness-as-torque", "k: 1.5 MN*m/rad", "k: 1.5 MN*m", "line.1.coupling.k", 24, "per angle"),
    ("kmax-below-kn", "T_Kmax: 75 kN*m", "T_Kmax: 5 kN*m", "line.1.coupling.T_Kmax", 24, "T_KN"),
    ("yokes-short", "yokes_J: [0.45, 0.45]", "yokes_J: [0.45]", "line.3.cardan.yokes_J.1", 29, "too short"),
    (
        "bad-date",
        "  name: Test Tug\n",
        "  name: Test Tug\n  date: 2024-13-45\n",
        "vessel.date",
        4,
        "ISO 8601",
    ),
    (
        "line-starts-with-shaft",
        "  - inertia: {name: motor, J: 40 kg*m^2}\n",
        "  - shaft: {name: stub, k: 1 MN*m/rad}\n  - inertia: {name: motor, J: 40 kg*m^2}\n",
        "line.0.shaft",
        23,
        "start with an inertia",
    ),
    ("unsupported-tag", "blades: 4", "blades: !!python/object:os.system 4", "propeller.blades", 9, "tag"),
    (
        "mcr-contradiction",
        "  speed_max: 750 rpm\n",
        "  speed_max: 750 rpm\n  mcr_speed: 700 rpm\n",
        "operation.mcr_speed",
        42,
        "contradicts",
    ),
    ("bool-quantity", "length: 1.5 m", "length: true", "line.4.shaft.length", 34, "boolean"),
    ("null-section", "section: propeller", "section: ", "line.4.shaft.section", 37, "should be"),
]


@pytest.mark.parametrize(
    ("old", "new", "path", "line", "words"),
    [pytest.param(o, n, p, ln, w, id=i) for i, o, n, p, ln, w in BAD_INPUTS],
)
def test_bad_input_is_reported_at_its_field_and_line(
    old: str | tuple[str, ...], new: str | tuple[str, ...], path: str, line: int, words: str
) -> None:
    errors = errors_of(mutate(old, new))
    hits = [e for e in errors if e.path == path and e.line == line]
    assert hits, f"no error at {path} line {line}; got: " + " | ".join(e.format() for e in errors)
    assert any(words in e.message for e in hits), [e.message for e in hits]
    text = hits[0].format()
    assert text.startswith(f"vessel.yaml:{line}:")
    assert f": {hits[0].where()}: " in text
    if path.startswith("line."):  # the element is named beside its index: line[3] (propeller shaft).d
        index = path.split(".")[1]
        assert hits[0].where().startswith(f"line[{index}]"), hits[0].where()


def test_messages_name_the_line_element_beside_its_index() -> None:
    # 'line.0.inertia.J' alone sends the reader counting list items; the name says which element it is
    issue = Issue("v.yaml", 3, 5, "line.0.inertia.J", "must be > 0", element="motor")
    assert issue.where() == "line[0] (motor).inertia.J"
    assert issue.format() == "v.yaml:3:5: line[0] (motor).inertia.J: must be > 0"
    assert issue.to_dict()["path"] == "line.0.inertia.J" and issue.to_dict()["element"] == "motor"
    assert Issue("v.yaml", 1, 1, "vessel.name", "x").where() == "vessel.name"
    assert Issue("v.yaml", 1, 1, "line.2", "x").where() == "line[2]"  # no name given
    # through the loader: the names come from the file
    (e,) = [x for x in errors_of(mutate("J: 40 kg*m^2", "J: -40 kg*m^2")) if x.path == "line.0.inertia.J"]
    assert e.element == "motor" and ": line[0] (motor).inertia.J: " in e.format()


def test_table_has_at_least_thirty_cases() -> None:
    assert len(BAD_INPUTS) >= 30


def test_three_problem_file_reports_all_three_with_their_lines() -> None:
    # the file of the issue: a typo'd key, a negative inertia and a speed with a mass unit
    text = mutate("  diameter: 1.2 m", "  diamter: 1.2 m")
    text = text.replace("J: 40 kg*m^2", "J: -40 kg*m^2").replace(
        "rated_speed: 750 rpm", "rated_speed: 750 kg"
    )
    with pytest.raises(SpecError) as info:
        load_spec_text(text, "three.yaml")
    got = [(e.path, e.line, e.col) for e in info.value.issues]
    assert got == [
        ("propeller.diamter", 7, 3),  # the key itself
        ("prime_mover.rated_speed", 17, 16),  # the value
        ("line.0.inertia.J", 23, 31),
    ]
    assert (
        str(info.value).splitlines()[0].startswith("three.yaml:7:3: propeller.diamter: unknown key 'diamter'")
    )


def test_missing_key_points_at_parent_mapping() -> None:
    errors = errors_of(mutate("  blades: 4\n", ""))
    assert [(e.path, e.line, e.col) for e in errors] == [("propeller.blades", 6, 1)]
    assert "required key 'blades' is missing" in errors[0].message


def test_every_error_of_a_file_is_reported_not_only_the_first() -> None:
    text = (
        BASE.replace("blades: 4", "blades: 9")
        .replace("J: 15 kg*m^2", "J: -1")
        .replace("d: 150 mm", "d: 150 kg")
    )
    errors = errors_of(text)
    assert {(e.path, e.line) for e in errors} == {
        ("propeller.blades", 9),
        ("line.5.inertia.J", 38),
        ("line.4.shaft.d", 35),
    }


def test_cross_field_error_points_at_its_field_not_at_the_model() -> None:
    # propeller.node is checked by a Spec-level validator but must point at line 11, column 9
    errors = errors_of(mutate("node: propeller", "node: nowhere"))
    assert [(e.path, e.line, e.col) for e in errors] == [("propeller.node", 11, 9)]
    assert "'motor', 'coupling secondary', 'propeller'" in errors[0].message


def test_syntax_error_has_a_position() -> None:
    errors = errors_of(mutate("control: {mode: speed, kp: 573, ki: 2570}", "control: {mode: speed, kp: 573"))
    assert len(errors) == 1
    assert errors[0].path == "" and errors[0].line == 22 and "YAML syntax error" in errors[0].message


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("", "empty"),
        ("# only a comment\n", "empty"),
        ("- a\n- b\n", "must be a mapping"),
        ("just a string\n", "must be a mapping"),
        ("schema: 1\n---\nschema: 1\n", "more than one YAML document"),
    ],
)
def test_document_level_problems(text: str, words: str) -> None:
    errors = errors_of(text)
    assert len(errors) == 1
    assert errors[0].line >= 1 and words in errors[0].message
    assert "<document>" in errors[0].format()


def test_alias_bomb_is_refused_quickly() -> None:
    # the classic "billion laughs": 9^6 strings after expansion
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for k in range(1, 7):
        lines.append(f"a{k}: &a{k} [" + ",".join([f"*a{k - 1}"] * 9) + "]")
    errors = errors_of(BASE + "\n".join(lines) + "\n")
    assert any("alias" in e.message for e in errors)


def test_alias_count_budget() -> None:
    text = BASE + "x: &x 1\ny: [" + ", ".join(["*x"] * (MAX_ALIASES + 1)) + "]\n"
    errors = errors_of(text)
    assert any("too many aliases" in e.message for e in errors)


def test_recursive_alias_is_refused() -> None:
    errors = errors_of(BASE + "loop: &l [*l]\n")
    assert any("contains it" in e.message for e in errors)


def test_nesting_depth_limit() -> None:
    deep = "x: " + "[" * (MAX_DEPTH + 5) + "1" + "]" * (MAX_DEPTH + 5) + "\n"
    errors = errors_of(BASE + deep)
    assert any("nesting deeper" in e.message for e in errors)


def test_very_deep_nesting_is_an_error_not_a_recursion_crash() -> None:
    errors = errors_of("x: " + "[" * 50000 + "]" * 50000 + "\n")
    assert len(errors) == 1 and errors[0].line == 1


def test_anchors_and_merge_keys_within_budget_are_fine() -> None:
    text = mutate(
        "      material: {uts: 900 MPa, yield: 650 MPa}",
        "      material: &steel {uts: 900 MPa, yield: 650 MPa}",
    ).replace(
        "  - inertia: {name: propeller, J: 15 kg*m^2}", "  - inertia: {<<: {J: 15 kg*m^2}, name: propeller}"
    )
    spec, issues = validate_text(text, "v.yaml")
    assert spec is not None and issues == []


def test_non_utf8_bytes_give_line_and_column() -> None:
    data = BASE.encode("utf-8").replace(b"Test Tug", b"Test \xff Tug")
    spec, issues = validate_bytes(data, "latin.yaml")
    assert spec is None
    assert [(i.line, i.col) for i in issues] == [(3, 14)]
    assert "UTF-8" in issues[0].message


def test_nul_character_is_refused_with_position() -> None:
    errors = errors_of(BASE.replace("Test Tug", "Test\x00Tug"))
    assert [(e.line, e.col) for e in errors] == [(3, 13)]


def test_file_size_limit(tmp_path) -> None:
    big = tmp_path / "big.yaml"
    big.write_bytes(BASE.encode() + b"#" * (MAX_FILE_BYTES + 1) + b"\n")
    spec, issues = validate_file(big)
    assert spec is None and len(issues) == 1 and "too large" in issues[0].message


def test_missing_file_and_directory(tmp_path) -> None:
    spec, issues = validate_file(tmp_path / "nope.yaml")
    assert spec is None and "no such file" in issues[0].message
    spec, issues = validate_file(tmp_path)
    assert spec is None and "directory" in issues[0].message
    with pytest.raises(SpecError):
        load_spec(tmp_path / "nope.yaml")


def test_warnings_do_not_fail_validation() -> None:
    # beta 20 deg (> 15 deg), entrained water 200 % of J, speed_max 130 % of MCR, no damping anywhere
    text = (
        BASE.replace("beta: 5 deg", "beta: 20 deg")
        .replace("entrained_water: 3.75 kg*m^2", "entrained_water: 30 kg*m^2")
        .replace("speed_max: 750 rpm", "speed_max: 975 rpm")
        .replace("damping: {psi: 0.9}, ", "")
        .replace("c_beta: 5550", "c_beta: 0")
        .replace("to: 105 %", "to: 130 %")
    )
    spec, issues = validate_text(text, "w.yaml")
    assert spec is not None
    assert all(i.severity == "warning" for i in issues)
    got = {(i.path, i.line) for i in issues}
    assert got == {
        ("line.3.cardan.beta", 28),
        ("propeller.entrained_water", 12),
        ("operation.speed_max", 41),
        ("analysis.speeds.to", 43),
        ("damping", 1),
    }
    assert all(i.format().split(": ", 1)[1].startswith("warning: ") for i in issues)
    assert [w.path for w in spec.warnings] == [i.path for i in issues]
    loaded = load_spec_text(text, "w.yaml")  # warnings only: loading succeeds
    assert len(loaded.warnings) == 5


def test_stiffness_ratio_warning() -> None:
    # a 1e13 N*m/rad coupling between the 1.5e6 N*m/rad coupling and the 2.65e6 N*m/rad propeller shaft
    text = mutate(
        "  - inertia: {name: coupling secondary, J: 1.2 kg*m^2}\n",
        "  - inertia: {name: coupling secondary, J: 1.2 kg*m^2}\n"
        "  - coupling: {name: stiff, k: 1e13 N*m/rad}\n"
        "  - inertia: {name: hub, J: 1}\n",
    )
    spec, issues = validate_text(text, "w.yaml")
    assert spec is not None
    # it is reported against both neighbours (ratios 6.7e6 to the coupling, 3.8e6 to the propeller shaft)
    assert [(i.path, i.line, i.severity) for i in issues] == [("line.3.coupling", 26, "warning")] * 2
    assert "neighbour line[1] (" in issues[0].message and "neighbour line[6] (" in issues[1].message


def test_geared_line_without_any_spring_is_an_error() -> None:
    # motor - gear - propeller and nothing elastic: the whole line is one rigid body with nothing to
    # analyse (this was only a warning before, and the scan then crashed): an error at the 'line:' key
    text = mutate(
        (
            BASE[BASE.index("  - coupling:") : BASE.index("  - inertia: {name: propeller")],
            "  distance_to_joint: 1.75 m\n",
            "  inclinations: [3 deg, 5 deg, 8 deg]\n",
        ),
        ("  - gear: {name: gearbox, ratio: 1.0}\n", "", ""),
    )
    errors = errors_of(text)
    assert [(e.path, e.line, e.col) for e in errors] == [("line", 21, 1)]
    assert "no shaft, coupling or clutch" in errors[0].message
    assert "gears and Cardan joints included" in errors[0].message
    with pytest.raises(SpecError) as info:
        load_spec_text(text, "w.yaml")
    assert [(e.path, e.line, e.col) for e in info.value.issues] == [("line", 21, 1)]


def test_rigid_drive_with_springs_beyond_the_prime_mover_is_a_warning() -> None:
    # flywheel - coupling - motor (prime_mover.node) - gear - propeller: the line has a spring, but not
    # between the prime mover and the propeller, which turn as one body: legal, warned at the line key
    text = mutate(
        (
            "  kind: electric_motor\n",
            "  - inertia: {name: motor, J: 40 kg*m^2}\n",
            BASE[
                BASE.index("  - inertia: {name: coupling secondary") : BASE.index(
                    "  - inertia: {name: propeller"
                )
            ],
            "  distance_to_joint: 1.75 m\n",
            "  inclinations: [3 deg, 5 deg, 8 deg]\n",
        ),
        (
            "  kind: electric_motor\n  node: motor\n",
            "  - inertia: {name: flywheel, J: 5 kg*m^2}\n",
            "  - inertia: {name: motor, J: 40 kg*m^2}\n  - gear: {name: gearbox, ratio: 1.0}\n",
            "",
            "",
        ),
    )
    spec, issues = validate_text(text, "w.yaml")
    assert spec is not None
    assert [(i.path, i.line, i.col, i.severity) for i in issues] == [("line", 22, 1, "warning")]
    assert "turn as one rigid body" in issues[0].message and "(line.1)" in issues[0].message


def test_cardan_without_spring_on_one_side_warns() -> None:
    # remove the coupling: no spring between the motor and the joint
    text = mutate(
        "  - coupling: "
        "{name: coupling, k: 1.5 MN*m/rad, damping: {psi: 0.9}, T_KN: 25 kN*m, T_Kmax: 75 kN*m}\n",
        "",
    )
    spec, issues = validate_text(text, "w.yaml")
    assert spec is not None
    assert [(i.path, i.line, i.severity) for i in issues] == [("line.2.cardan", 25, "warning")]
    assert "prime-mover side" in issues[0].message


def test_canonical_json_and_digest_ignore_formatting_and_units() -> None:
    a = load_spec_text(BASE, "a.yaml")
    # same data: other units, comments, quoting, key order
    other = (
        BASE.replace("d: 150 mm", "d: 0.15  # metres")
        .replace("rated_power: 600 kW", "rated_power: '600000 W'")
        .replace("  name: Test Tug\n  ice_class: IA\n", "  ice_class: IA\n  name: Test Tug\n")
    )
    b = load_spec_text(other, "b.yaml")
    assert a.canonical_json() == b.canonical_json()
    assert a.digest() == b.digest()
    assert a.digest() == hashlib.sha256(a.canonical_json().encode()).hexdigest()
    assert a.source_sha256 != b.source_sha256  # the raw files differ
    c = load_spec_text(BASE.replace("d: 150 mm", "d: 151 mm"), "c.yaml")
    assert c.digest() != a.digest()
    # floats are written by repr (round-trip exact), keys sorted
    assert '"d":0.15,' in a.canonical_json()
    assert a.canonical_json().index('"analysis"') < a.canonical_json().index('"vessel"')


def test_source_sha256_is_the_hash_of_the_file_bytes(tmp_path) -> None:
    path = tmp_path / "v.yaml"
    raw = BASE.encode("utf-8")
    path.write_bytes(raw)
    spec = load_spec(path)
    assert spec.source_sha256 == hashlib.sha256(raw).hexdigest() == file_sha256(path)
    assert spec.source_file == str(path)


def test_spec_error_carries_errors_and_warnings() -> None:
    text = BASE.replace("beta: 5 deg", "beta: 20 deg").replace("blades: 4", "blades: 2")
    with pytest.raises(SpecError) as info:
        load_spec_text(text, "x.yaml")
    assert [i.path for i in info.value.issues] == ["propeller.blades"]
    # a field error stops the Spec-level checks, so no warning is computed for this file
    assert info.value.warnings == []


@pytest.mark.parametrize(
    ("old", "new", "path", "words"),
    [
        # 'd: 130' meant as mm is read as 130 m: refused, with the unit to write
        ("d: 150 mm", "d: 130", "line.4.shaft.d", "write the unit ('130 mm')"),
        ("d: 150 mm", "d: 3.5 m", "line.4.shaft.d", "not a ship shaft (more than 3 m)"),
        ("length: 1.5 m", "length: 0.5 mm", "line.4.shaft.length", "1 mm to 200 m long"),
        ("length: 1.5 m", "length: 1500", "line.4.shaft.length", "not plausible"),
        ("diameter: 1.2 m", "diameter: 4200", "propeller.diameter", "write the unit ('4200 mm')"),
    ],
)
def test_implausible_dimensions_are_errors_at_their_field(old: str, new: str, path: str, words: str) -> None:
    text = mutate(old, new)
    errors = errors_of(text)
    hits = [e for e in errors if e.path == path]
    assert hits and any(words in e.message for e in hits), [e.format() for e in errors]
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if new in ln)
    assert hits[0].line == line and hits[0].col == text.splitlines()[line - 1].index(new.split(": ")[1]) + 1


def test_scope_declaration_is_read_and_its_requirements_and_components_are_checked() -> None:
    ok = BASE + (
        "scope:\n"
        "  statement: the ice transient of the shaft line\n"
        "  elsewhere:\n"
        "    - {requirement: bearings-blade-failure, by: shipyard, reference: BC-101 rev. B}\n"
        "    - {requirement: cardan-fatigue, by: joint maker, components: [coupling secondary]}\n"
    )
    spec, issues = validate_text(ok, "vessel.yaml")
    assert spec is not None, issues
    assert spec.scope.statement == "the ice transient of the shaft line"
    assert next((e.requirement, e.by, e.reference) for e in spec.scope.elsewhere) == (
        "bearings-blade-failure",
        "shipyard",
        "BC-101 rev. B",
    )
    # a declaration without who answers it is a field error, located
    missing_by = BASE + "scope:\n  elsewhere:\n    - {requirement: shaft-yield}\n"
    n = len(BASE.splitlines())
    assert [(e.path, e.line, e.col) for e in errors_of(missing_by)] == [("scope.elsewhere.0.by", n + 3, 7)]
    # an unknown requirement (with a did-you-mean), an unknown component, the same requirement twice
    # (a declaration without components covers them all): every one located at its field
    bad = BASE + (
        "scope:\n"
        "  elsewhere:\n"
        "    - {requirement: bearings-blade-failur, by: shipyard}\n"
        "    - {requirement: cardan-fatigue, by: maker, components: [UJ9]}\n"
        "    - {requirement: cardan-fatigue, by: maker}\n"
    )
    errors = errors_of(bad)
    assert [(e.path, e.line) for e in errors] == [
        ("scope.elsewhere.0.requirement", n + 3),
        ("scope.elsewhere.1.components.0", n + 4),
        ("scope.elsewhere.2.requirement", n + 5),
    ]
    msgs = {e.path: e.message for e in errors}
    assert "did you mean 'bearings-blade-failure'" in msgs["scope.elsewhere.0.requirement"]
    assert "'UJ9' is not the name of a line element" in msgs["scope.elsewhere.1.components.0"]
    assert "already declared by scope.elsewhere[1]" in msgs["scope.elsewhere.2.requirement"]


def test_shaft_shorter_than_its_diameter_is_a_warning_at_its_diameter() -> None:
    # length 100 mm meant 100 mm, d 150 mm: possible (a collar), more often a unit slip; warned, located
    spec, issues = validate_text(mutate("length: 1.5 m", "length: 0.1 m"), "w.yaml")
    assert spec is not None
    (w,) = [i for i in issues if "exceeds its length" in i.message]
    assert (w.path, w.line, w.severity) == ("line.4.shaft.d", 35, "warning")
    assert "diameter 150 mm exceeds its length 100 mm" in w.message


def test_a_connection_sits_at_a_spring_and_has_a_name_of_its_own() -> None:
    flange = "{name: flange, at: propeller shaft, kind: fitted_bolts, capacity: 150 kN*m}"
    good = BASE + f"connections:\n  - {flange}\n"
    spec, issues = validate_text(good, "vessel.yaml")
    assert spec is not None and spec.connections[0].capacity == 150e3, issues
    n = len(BASE.splitlines())
    bad = BASE + (
        "connections:\n"
        "  - {name: motor, at: propeller shaft, kind: pins, capacity: 1 kN*m}\n"
        "  - {name: c2, at: propeller, kind: splines, capacity: 1 kN*m}\n"
        "  - {name: c3, at: propeller shaft, kind: pins, capacity: 1 kN*m, fillet_radius: 5 mm}\n"
    )
    errors = errors_of(bad)
    got = [(e.path, e.line) for e in errors]
    assert ("connections.2.fillet_radius", n + 4) in got, got
    fixed = bad.replace(", fillet_radius: 5 mm", "")
    errors = errors_of(fixed)
    assert [(e.path, e.line) for e in errors] == [("connections.0.name", n + 2), ("connections.1.at", n + 3)]
    assert "already used" in errors[0].message and "not a shaft, coupling or clutch" in errors[1].message
