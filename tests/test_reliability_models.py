"""Degenerate but legal models (issue 9, item 2): each is either computed correctly, checked against an
independent reference, or refused with a message that says why.

The spec SPEC below is a small electric tug (motor, elastic coupling, one Cardan joint with a dynamic
inclination, propeller shaft, propeller); each test changes one thing. Scans run on small grids (one
case, two speeds, a few phases, short settling) so that the whole file takes a few seconds.

References used:

* refusals: the spec loader's own messages, with their positions in SPEC (counted by hand with
  :func:`line_of` and the column of the anchor), through ``validate_text``, ``validate_file``,
  ``load_spec`` and ``shaftcheck validate --json`` / ``shaftcheck run --json`` (exit code 2);
* near-rigid coupling (stiffness ratio 1e9): the same line with the coupling's two inertias merged into
  one body (the rigid limit), scanned on the same plan;
* beta0 = 0 with a fixed joint: the same line with the joint replaced by one inertia (both yokes plus the
  spider's inertia about its normal, which is the shaft axis when beta = 0): a joint at zero inclination
  is a rigid connection;
* very soft coupling: the two-inertia closed form f = sqrt(k (J1 + J2) / (J1 J2)) / (2 pi) for its mode,
  and the energy balance of a transient (kinetic + potential + dissipated = work done by the loads);
* zero damping everywhere: the energy balance with the dissipated energy identically zero;
* 500 nodes: the free-free uniform chain, whose natural frequencies are omega_j = 2 sqrt(k/J) sin(j pi /
  (2 N)), j = 0 .. N-1 (a textbook closed form), and for the solver the exact discrete solution of the
  average-acceleration Newmark scheme for free vibration in one mode, q_n = A phi cos(n theta) with
  tan(theta / 2) = omega dt / 2 (the scheme is the Cayley transform of the modal equation, a rotation).
"""

from __future__ import annotations

import copy
import json
import math
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import eigh
from solver_models import chain_line
from typer.testing import CliRunner

import shaftcheck.pipeline as pipeline
from shaftcheck.cli import app
from shaftcheck.errors import Issue, SpecError
from shaftcheck.model import build_model
from shaftcheck.model.modes import linear_matrices, modal_analysis
from shaftcheck.pipeline import make_plan, run_scan
from shaftcheck.scan.plan import ScanPlan
from shaftcheck.scan.result import ScanResult
from shaftcheck.spec import load_spec, load_spec_text, validate_file, validate_text

SPEC = """\
schema: 1
vessel:
  name: Reliability Tug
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
  torque_at_rated: 7.64 kN*m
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
  cases: [1]
  speeds: {from: 300 rpm, to: 105 %, step: 15 rpm}
  inclinations: [5 deg]
"""

LINE_HEAD, LINE_TAIL = SPEC.split("line:\n")[0], "operation:" + SPEC.split("operation:")[1]
COUPLING = (
    "  - coupling: {name: coupling, k: 1.5 MN*m/rad, damping: {psi: 0.9}, T_KN: 25 kN*m, T_Kmax: 75 kN*m}\n"
)
DYNAMIC = "inclination: {mode: dynamic, k_beta: 2.8 MN*m/rad, J_beta: 1100, c_beta: 5550}"
CARDAN = (
    "  - cardan:\n      name: UJ1\n      beta: 5 deg\n      yokes_J: [0.45, 0.45]\n"
    "      spider_I: [0.012, 0.012, 0.024]\n      " + DYNAMIC + "\n"
)


def col_of(anchor: str, text: str = SPEC) -> int:
    """1-based column of the first character of ``anchor`` on its (unique) line of ``text``."""
    row = text.splitlines()[line_of(anchor, text) - 1]
    return row.index(anchor) + 1


def refusals(text: str, tmp_path: Path) -> list[Issue]:
    """The errors of ``text``, checked to be the same through every entry point of the loader and the
    CLI: validate_text, validate_file, load_spec (SpecError), ``validate --json`` and ``run --json``
    (both exit 2 before any analysis)."""
    spec, issues = validate_text(text, "vessel.yaml")
    errors = [i for i in issues if i.severity == "error"]
    assert spec is None and errors, issues
    where = [(i.line, i.col, i.path, i.message) for i in errors]
    path = tmp_path / "vessel.yaml"
    path.write_text(text, encoding="utf-8")
    spec_f, issues_f = validate_file(path)
    assert spec_f is None
    assert [(i.line, i.col, i.path, i.message) for i in issues_f if i.severity == "error"] == where
    with pytest.raises(SpecError) as info:
        load_spec(path)
    assert [(i.line, i.col, i.path, i.message) for i in info.value.issues] == where
    runner = CliRunner()
    r = runner.invoke(app, ["validate", "--json", str(path)])
    assert r.exit_code == 2, r.output
    (entry,) = json.loads(r.stdout)["files"]
    assert [(e["line"], e["col"], e["path"], e["message"]) for e in entry["errors"]] == where
    r = runner.invoke(app, ["run", "--json", "--out", str(tmp_path / "out"), str(path)])
    assert r.exit_code == 2, r.output
    assert not (tmp_path / "out" / "results.json").exists()
    return errors


def line_of(anchor: str, text: str = SPEC) -> int:
    """1-based number of the one line of ``text`` that contains ``anchor``."""
    hits = [n for n, ln in enumerate(text.splitlines(), start=1) if anchor in ln]
    assert len(hits) == 1, (anchor, hits)
    return hits[0]


def edit(*pairs: tuple[str, str], text: str = SPEC) -> str:
    """SPEC with each (old, new) replacement made exactly once (an anchor that is not unique fails)."""
    for old, new in pairs:
        assert text.count(old) == 1, f"anchor {old!r} must occur exactly once"
        text = text.replace(old, new)
    return text


def small_plan(
    plan: ScanPlan, speeds: tuple[int, ...] = (0, -1), phases: tuple[float, ...] = (0.0, 180.0)
) -> ScanPlan:
    """One case, the given speed indices, the given phases, 3 settling revolutions."""
    p = copy.deepcopy(plan)
    idx = [i % len(plan.speeds) for i in speeds]
    p.cases = plan.cases[:1]
    p.speeds = [plan.speeds[i] for i in idx]
    p.dt = [[plan.dt[0][i] for i in idx]]
    p.betas = plan.betas[:1]
    p.phases_deg = list(phases)
    p.settings["settle_revolutions"] = 3.0
    return p


def scan(text: str, **kw) -> tuple[ScanResult, ScanPlan]:
    spec = load_spec_text(text, "vessel.yaml")
    line = build_model(spec)
    plan = small_plan(make_plan(spec, line), **kw)
    return run_scan(line, plan, executor="serial"), plan


def energy_residual(text: str, rpm: float = 500.0, phase: float = 30.0) -> tuple[float, object]:
    """Largest |E(t) - E(0) - (W_in(t) - D(t))| over a simulate run, relative to the largest of |W_in|,
    |E - E(0)| and D (kinetic + potential energy E, work of the loads W_in, dissipated energy D)."""
    spec = load_spec_text(text, "vessel.yaml")
    line = build_model(spec)
    original = pipeline.make_plan

    def short(spec_, line_, quick=False):
        p = original(spec_, line_, quick)
        p.settings["settle_revolutions"] = 3.0
        return p

    pipeline.make_plan = short
    try:
        tr = pipeline.simulate_point(spec, line, 1, rpm, phase, 5.0)
    finally:
        pipeline.make_plan = original
    e = tr.kinetic + tr.potential
    de = e - e[0]
    scale = max(np.max(np.abs(tr.work_in)), np.max(np.abs(de)), np.max(tr.dissipated), 1.0)
    return float(np.max(np.abs(de - (tr.work_in - tr.dissipated))) / scale), tr


# ---------------------------------------------------------------------------------------------------
# one inertia: refused by the spec


def test_one_inertia_is_refused_by_the_spec_at_the_line_key(tmp_path: Path) -> None:
    text = LINE_HEAD + "line:\n  - inertia: {name: propeller, J: 55 kg*m^2}\n" + LINE_TAIL
    errors = refusals(text, tmp_path)
    # the error points at the 'line:' key and says, in our words, what a line needs
    assert [(i.line, i.col, i.path) for i in errors] == [(line_of("line:"), 1, "line")], errors
    msg = errors[0].message
    assert "at least two inertias" in msg and "connected by a spring" in msg and "1 item" in msg, msg
    assert "List should" not in msg  # not pydantic's wording


NO_SPRING_LINES = {
    # every item a rigid link: inertias merge, a gear ties its two sides by the ratio, a Cardan joint
    # ties its yokes kinematically; none of them is a torsional spring
    "two inertias": "  - inertia: {name: motor, J: 40}\n  - inertia: {name: propeller, J: 15}\n",
    "geared": (
        "  - inertia: {name: motor, J: 40}\n  - gear: {name: gearbox, ratio: 2.0}\n"
        "  - inertia: {name: propeller, J: 15}\n"
    ),
    "three inertias": (
        "  - inertia: {name: motor, J: 40}\n  - inertia: {name: hub, J: 2}\n"
        "  - inertia: {name: propeller, J: 15}\n"
    ),
    "with a joint": "  - inertia: {name: motor, J: 40}\n"
    + CARDAN
    + "  - inertia: {name: propeller, J: 15}\n",
}


@pytest.mark.parametrize("body", list(NO_SPRING_LINES.values()), ids=list(NO_SPRING_LINES))
def test_line_without_any_spring_is_refused_by_the_spec_at_the_line_key(body: str, tmp_path: Path) -> None:
    # before the fix this was only a warning ("one rigid body") and the scan then crashed in
    # static_start (np.max of an empty array); now the spec refuses it at the 'line:' key (column 1)
    text = LINE_HEAD + "line:\n" + body + LINE_TAIL
    errors = refusals(text, tmp_path)
    rigid = [i for i in errors if i.path == "line"]
    assert [(i.line, i.col) for i in rigid] == [(line_of("line:", text), 1)], errors
    msg = rigid[0].message
    assert "no shaft, coupling or clutch" in msg and "at least one elastic element" in msg, msg
    assert "one rigid body" in msg and "add a shaft or coupling" in msg, msg
    # a joint in such a line is, besides, reported at the joint itself (a degenerate joint model)
    others = [(i.line, i.path) for i in errors if i.path != "line"]
    if "cardan" in body:
        assert others == [(line_of("  - cardan:", text), "line.1.cardan")], errors
    else:
        assert others == [], errors


# ---------------------------------------------------------------------------------------------------
# near-rigid coupling: warned; with max_frequency it equals the merged (rigid) model


K_SHAFT = 80e9 * math.pi * 0.150**4 / 32 / 1.5  # G Ip / L of the propeller shaft [N*m/rad]


def test_near_rigid_coupling_is_warned_and_equals_the_merged_model() -> None:
    stiff = edit(
        ("k: 1.5 MN*m/rad, damping: {psi: 0.9}", f"k: {1e9 * K_SHAFT:.6e} N*m/rad"),
        ("inclinations: [5 deg]", "inclinations: [5 deg]\n  max_frequency: 500 Hz"),
    )
    spec = load_spec_text(stiff, "vessel.yaml")
    warn = [w for w in spec.warnings if w.path == "line.1.coupling"]
    assert warn and "practically rigid" in warn[0].message and "1e+09 times stiffer" in warn[0].message
    line = build_model(spec)
    plan = small_plan(make_plan(spec, line), phases=(0.0, 90.0, 180.0, 270.0))
    assert plan.f_max == pytest.approx(500.0)  # the stiff mode (about 4 MHz) is not resolved
    # the same settling for both models (the unresolved mode's jitter, which the trapezoidal rule keeps,
    # would make the periodicity test settle the stiff model longer): the comparison is of the models
    plan.settings["steady_tol"] = None
    stiff_scan = run_scan(line, plan, executor="serial")
    # reference: the coupling removed and its end inertias merged (40 + 1.2 kg*m^2), same plan
    merged = edit(
        (
            "  - inertia: {name: motor, J: 40 kg*m^2}\n"
            + COUPLING
            + "  - inertia: {name: coupling secondary, "
            "J: 1.2 kg*m^2}\n",
            "  - inertia: {name: motor, J: 41.2 kg*m^2}\n",
        )
    )
    ref_line = build_model(load_spec_text(merged, "merged.yaml"))
    ref = run_scan(ref_line, plan, executor="serial")
    assert stiff_scan.ok.all() and ref.ok.all()
    assert stiff_scan.spring_names == ["coupling", "propeller shaft"]
    shaft, ref_shaft = stiff_scan.peak_abs()[..., 1], ref.peak_abs()[..., 0]
    # measured 3.5e-9 relative: the unresolved stiff mode carries no energy into the rest of the line
    assert np.max(np.abs(shaft - ref_shaft)) <= 1e-7 * np.max(ref_shaft)
    np.testing.assert_allclose(stiff_scan.beta_max, ref.beta_max, rtol=1e-7)
    np.testing.assert_allclose(stiff_scan.prop_speed_min, ref.prop_speed_min, rtol=1e-7)


# ---------------------------------------------------------------------------------------------------
# very soft coupling


def test_very_soft_coupling_mode_and_energy_balance() -> None:
    k = 10e3  # N*m/rad: 265 times softer than the propeller shaft
    soft = edit(("k: 1.5 MN*m/rad", f"k: {k:g} N*m/rad"))
    spec = load_spec_text(soft, "vessel.yaml")
    line = build_model(spec)
    modes = modal_analysis(line, beta=math.radians(5.0))
    # two-inertia closed form: motor (J1) against everything behind the coupling (J2); the rest of the
    # line is 265 times stiffer, which moves the mode by about J/k ratio terms (< 1 %)
    j1 = line.bodies[0].J
    j2 = sum(b.J for b in line.bodies[1:])
    f_two = math.sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * math.pi)
    assert modes.natural_frequencies_hz[1] == pytest.approx(f_two, rel=1e-2)
    result, _ = scan(soft)
    assert result.ok.all() and np.isfinite(result.spring_max).all()
    # before the ice the coupling carries the mean propeller torque Q = Q_rated (n / n_rated)^2 (no
    # absolute damping; a Cardan joint transmits the mean torque without loss)
    rpm = result.rpm
    q_mean = 7640.0 * (rpm / 750.0) ** 2
    mid = 0.5 * (result.vib_max[0, :, 0, 0] + result.vib_min[0, :, 0, 0])
    np.testing.assert_allclose(mid, q_mean, rtol=2e-2)
    residual, _ = energy_residual(soft)
    assert residual < 1e-5  # measured 1.8e-6


# ---------------------------------------------------------------------------------------------------
# zero damping everywhere


def test_zero_damping_everywhere_is_warned_and_conserves_energy() -> None:
    undamped = edit((", damping: {psi: 0.9}", ""), (", c_beta: 5550", ", c_beta: 0"))
    spec = load_spec_text(undamped, "vessel.yaml")
    assert any(w.path == "damping" and "no damping is given anywhere" in w.message for w in spec.warnings)
    line = build_model(spec)
    assert all(s.c == 0.0 for s in line.springs) and all(b.c_abs == 0.0 for b in line.bodies)
    assert line.global_damping is None and all(j.c_beta == 0.0 for j in line.joints)
    result, _ = scan(undamped)
    assert result.ok.all() and np.isfinite(result.spring_max).all()
    # nothing damps the start-up transient: the steady state is used, its periodicity reported (and
    # warned of in the verdict) above the tolerance
    assert (result.periodicity > result.plan.settings["steady_tol"]).all()
    residual, tr = energy_residual(undamped)
    assert np.all(tr.dissipated == 0.0)  # nothing in the model dissipates
    assert residual < 1e-5  # measured 8.3e-7 (the propeller law is a load: its work is in W_in)


# ---------------------------------------------------------------------------------------------------
# beta0 = 0


def test_cardan_at_zero_inclination_is_refused_by_the_spec() -> None:
    spec, issues = validate_text(edit(("beta: 5 deg", "beta: 0 deg")), "vessel.yaml")
    assert spec is None
    # the error points at the value of 'beta:' (column 13 of its line)
    assert [(i.line, i.col, i.path) for i in issues] == [(line_of("beta: 5 deg"), 13, "line.3.cardan.beta")]
    assert "greater than 0" in issues[0].message


@pytest.mark.parametrize(
    ("inclinations", "bad"),
    [
        ("[0 deg]", [0]),
        ("[0 deg, 5 deg]", [0]),
        ("[3 deg, 0 deg, 5 deg]", [1]),
        ("[0, 4 deg, -0 deg]", [0, 2]),
    ],
)
def test_dynamic_joint_scanned_at_zero_inclination_is_refused_by_the_spec(
    inclinations: str, bad: list[int], tmp_path: Path
) -> None:
    # before the fix the spec accepted it and every grid point at beta0 = 0 then failed
    # (InclinationRangeError); now it is a validation error at the offending entry of the list
    text = edit(("inclinations: [5 deg]", f"inclinations: {inclinations}"))
    errors = refusals(text, tmp_path)
    row = line_of("inclinations:", text)
    entries = inclinations.strip("[]").split(", ")
    starts = [text.splitlines()[row - 1].index("[") + 2]  # column of the first entry (1-based)
    for e in entries[:-1]:
        starts.append(starts[-1] + len(e) + 2)
    assert [(i.line, i.col, i.path) for i in errors] == [
        (row, starts[n], f"analysis.inclinations.{n}") for n in bad
    ], errors
    for i in errors:
        assert "dynamic inclination (line.3.cardan 'UJ1')" in i.message, i.message
        assert "cannot start at beta0 = 0 deg" in i.message and "singular" in i.message, i.message
        assert "small positive angle" in i.message and "fixed" in i.message, i.message


@pytest.mark.parametrize(
    ("old", "new", "path", "anchor", "words"),
    [
        # analysis.inclinations outside [0, 45) deg, whatever the joint's mode
        ("inclinations: [5 deg]", "inclinations: [-1 deg]", "analysis.inclinations.0", "-1 deg", "[0, 45)"),
        (
            "inclinations: [5 deg]",
            "inclinations: [5 deg, 45 deg]",
            "analysis.inclinations.1",
            "45 deg",
            "[0, 45)",
        ),
        # without analysis.inclinations the joint's own beta is scanned: it is bounded to (0, 45) deg
        ("beta: 5 deg", "beta: -2 deg", "line.3.cardan.beta", "-2 deg", "greater than 0"),
        ("beta: 5 deg", "beta: 45 deg", "line.3.cardan.beta", "45 deg", "below 45 deg"),
    ],
)
def test_every_source_of_scanned_inclinations_is_bounded(
    old: str, new: str, path: str, anchor: str, words: str, tmp_path: Path
) -> None:
    pairs = [(old, new)]
    if path.startswith("line."):
        pairs.append(("  inclinations: [5 deg]\n", ""))
    text = edit(*pairs)
    errors = refusals(text, tmp_path)
    assert [(i.line, i.col, i.path) for i in errors] == [(line_of(anchor, text), col_of(anchor, text), path)]
    assert words in errors[0].message, errors[0].message


def test_fixed_joint_at_zero_inclination_is_valid() -> None:
    # a fixed joint at beta = 0 is a rigid connection (tested for equality below): no error, no warning
    text = edit(
        (DYNAMIC, "inclination: {mode: fixed}"), ("inclinations: [5 deg]", "inclinations: [0 deg, 5 deg]")
    )
    spec, issues = validate_text(text, "vessel.yaml")
    assert spec is not None and issues == []
    assert spec.analysis.inclinations == [0.0, pytest.approx(math.radians(5.0), rel=1e-15)]


def test_inclination_rule_for_callers_outside_the_file() -> None:
    # Spec.inclination_problem applies the rules of analysis.inclinations to an angle from elsewhere
    # (e.g. a command-line --beta): [0, 45) deg, finite, and not 0 with a dynamic joint
    dynamic = load_spec_text(SPEC, "vessel.yaml")
    fixed = load_spec_text(edit((DYNAMIC, "inclination: {mode: fixed}")), "vessel.yaml")
    assert dynamic.dynamic_joints() == ["line.3.cardan 'UJ1'"] and fixed.dynamic_joints() == []
    for spec in (dynamic, fixed):
        assert spec.inclination_problem(math.radians(5.0)) is None
        assert spec.inclination_problem(math.radians(44.9)) is None
        for bad, shown in ((-3.0, "-3 deg"), (45.0, "45 deg"), (math.nan, "nan deg")):
            msg = spec.inclination_problem(math.radians(bad))
            assert msg is not None and "[0, 45) deg" in msg and shown in msg, msg
    msg = dynamic.inclination_problem(0.0)
    assert msg is not None and "cannot start at beta0 = 0 deg" in msg and "'UJ1'" in msg, msg
    assert fixed.inclination_problem(0.0) is None  # a fixed joint at 0 is a rigid connection


def test_solver_still_refuses_a_dynamic_joint_started_at_zero_inclination() -> None:
    # the spec no longer lets beta0 = 0 through for a dynamic joint; the solver's own guard stays: a plan
    # edited to beta0 = 0 gives a typed InclinationRangeError at the start (step 0), naming the point
    spec = load_spec_text(SPEC, "vessel.yaml")
    line = build_model(spec)
    p = small_plan(make_plan(spec, line), speeds=(0,), phases=(0.0,))
    p.betas = [0.0]
    result = run_scan(line, p, executor="serial")
    assert not result.ok.any()
    (f,) = result.failures
    sp = p.speeds[0]
    assert f["kind"] == "InclinationRangeError" and f["beta0_deg"] == 0.0
    assert f["case"] == 1 and f["speed_rpm"] == sp.rpm
    assert "inclination out of range" in f["message"] and "beta0 0 deg" in f["message"]
    assert f"speed {sp.rpm:.6g} rpm" in f["message"] and "step 0" in f["message"]
    for name in ScanResult.ARRAY_FIELDS:
        assert np.isfinite(getattr(result, name)).all(), name  # failed slots hold zeros, never NaN


def test_fixed_joint_at_zero_inclination_equals_a_rigid_connection() -> None:
    # beta = 0: theta2 = theta1, and the spider turns about its normal (= the shaft axis); reference:
    # the joint replaced by one inertia of 0.45 + 0.45 + 0.024 kg*m^2
    fixed = edit((DYNAMIC, "inclination: {mode: fixed}"), ("inclinations: [5 deg]", "inclinations: [0 deg]"))
    spec = load_spec_text(fixed, "vessel.yaml")
    line = build_model(spec)
    plan = small_plan(make_plan(spec, line), phases=(0.0, 120.0, 240.0))
    joint = run_scan(line, plan, executor="serial")
    rigid = edit((CARDAN, "  - inertia: {name: UJ1 as a rigid body, J: 0.924 kg*m^2}\n"))
    ref = run_scan(build_model(load_spec_text(rigid, "rigid.yaml")), plan, executor="serial")
    assert joint.ok.all() and ref.ok.all()
    # measured 6e-9 relative (different coordinates, same physics)
    np.testing.assert_allclose(joint.peak_abs(), ref.peak_abs(), rtol=1e-7)
    np.testing.assert_allclose(joint.prop_speed_min, ref.prop_speed_min, rtol=1e-7)


# ---------------------------------------------------------------------------------------------------
# a speed range touching zero


@pytest.mark.parametrize(
    ("old", "new", "path"),
    [
        ("speed_min: 300 rpm", "speed_min: 0 rpm", "operation.speed_min"),
        ("speeds: {from: 300 rpm", "speeds: {from: 0 rpm", "analysis.speeds.from"),
    ],
)
def test_zero_speed_is_refused_by_the_spec(old: str, new: str, path: str) -> None:
    spec, issues = validate_text(edit((old, new)), "vessel.yaml")
    assert spec is None
    assert [(i.line, i.path) for i in issues] == [(line_of(old), path)], issues
    assert "must be greater than 0" in issues[0].message


# ---------------------------------------------------------------------------------------------------
# 500 nodes


def uniform_chain_spec(n: int, j: float = 10.0, k: float = 5e6) -> str:
    """A spec whose line is n equal inertias j joined by n - 1 equal massless couplings k (the
    propeller's own J is j less its entrained water, so every node is j)."""
    items = [f"  - inertia: {{name: motor, J: {j:g} kg*m^2}}"]
    for i in range(1, n):
        items.append(f"  - coupling: {{name: c{i}, k: {k:g} N*m/rad, T_KN: 25 kN*m, T_Kmax: 75 kN*m}}")
        name = "propeller" if i == n - 1 else f"n{i}"
        items.append(f"  - inertia: {{name: {name}, J: {j - 3.75 if i == n - 1 else j:g} kg*m^2}}")
    head = LINE_HEAD.replace("  distance_to_joint: 1.75 m\n", "")
    tail = LINE_TAIL.replace("  inclinations: [5 deg]\n", "  max_frequency: 300 Hz\n")
    return head + "line:\n" + "\n".join(items) + "\n" + tail


def chain_frequencies(n: int, j: float, k: float) -> np.ndarray:
    """Free-free uniform chain: omega_m = 2 sqrt(k/j) sin(m pi / (2 n)), m = 0 .. n-1 [rad/s]."""
    return 2.0 * np.sqrt(k / j) * np.sin(np.arange(n) * np.pi / (2 * n))


def test_500_node_line_builds_and_its_frequencies_match_the_closed_form() -> None:
    n, j, k = 500, 10.0, 5e6
    t0 = time.perf_counter()
    spec = load_spec_text(uniform_chain_spec(n, j, k), "chain.yaml")
    line = build_model(spec)
    assert len(line.bodies) == n and len(line.springs) == n - 1
    M, _, K = linear_matrices(line)
    np.testing.assert_allclose(np.diag(M), j, rtol=1e-12)
    w2 = eigh(K, M, eigvals_only=True)
    omega = np.sqrt(np.clip(w2, 0.0, None))
    ref = chain_frequencies(n, j, k)
    assert abs(omega[0]) < 1e-4 * ref[1]  # the rigid-body mode
    np.testing.assert_allclose(omega[1:], ref[1:], rtol=1e-9)
    assert time.perf_counter() - t0 < 20.0  # measured about 2 s (spec, model, 500 x 500 eigenproblem)


def test_modal_analysis_of_a_long_chain_matches_the_closed_form() -> None:
    # modal_analysis itself (with the damped-mode matching) at 60 nodes: at 500 nodes it takes minutes
    # (docs/reliability.md)
    n, j, k = 60, 10.0, 5e6
    line = build_model(load_spec_text(uniform_chain_spec(n, j, k), "chain.yaml"))
    res = modal_analysis(line)
    ref = chain_frequencies(n, j, k) / (2 * math.pi)
    np.testing.assert_allclose(res.natural_frequencies_hz[1:], ref[1:], rtol=1e-9)
    assert res.natural_frequencies_hz[0] == 0.0 and res.kind[0] == "rigid"


def test_newmark_on_500_nodes_equals_the_discrete_closed_form() -> None:
    from shaftcheck.model.compiled import system_arrays
    from shaftcheck.solver.run import march

    n, j, k = 500, 10.0, 5e6
    line = chain_line([j] * n, [k] * (n - 1))  # no loads: free vibration
    sysa = system_arrays(line)
    mode = 3
    x = np.arange(n)
    phi = np.cos(mode * np.pi * (x + 0.5) / n)  # free-free chain mode shape (closed form)
    omega = chain_frequencies(n, j, k)[mode]
    dt = 0.2 / omega
    steps = 25
    amp = 1e-3  # rad
    hist, counters = march(sysa, amp * phi, np.zeros(n), dt, steps, coupling="monolithic", tol_q=1e-13)
    theta = 2.0 * math.atan(0.5 * omega * dt)  # tan(theta/2) = omega dt / 2
    expect = amp * np.outer(np.cos(theta * np.arange(steps + 1)), phi)
    assert hist.q.shape == expect.shape
    assert np.max(np.abs(hist.q - expect)) <= 1e-9 * amp
    assert counters["steps"] == steps
