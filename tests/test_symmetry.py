"""The response period in the ice start phase (shaftcheck.scan.symmetry): derived from the model, and
the mirrored phases against a direct run of every phase."""

from __future__ import annotations

import copy
import math
from dataclasses import replace

import numpy as np
import pytest

from shaftcheck.model import build_model
from shaftcheck.model.compiled import system_arrays
from shaftcheck.pipeline import make_plan, scan_inputs
from shaftcheck.resources import examples_dir
from shaftcheck.scan.symmetry import phase_classes, response_period
from shaftcheck.scan.unit import run_unit
from shaftcheck.spec import load_spec_text

ONE_DEG = math.radians(1.0)


def _text(name: str) -> str:
    return (examples_dir() / f"{name}.yaml").read_text(encoding="utf-8")


def _held(text: str) -> str:
    """The main example with both joints at a held inclination (no inclination coordinate, so the ice
    bending moment has nothing to act on)."""
    out = text.replace(
        "inclination: {mode: dynamic, k_beta: 2.8 MN*m/rad, J_beta: 1100 kg*m^2, c_beta: 5550 N*m*s/rad}",
        "inclination: {mode: fixed}",
    )
    assert "mode: dynamic" not in out
    return out


def _period_deg(text: str) -> float:
    spec = load_spec_text(text, "model.yaml")
    line = build_model(spec)
    inputs = scan_inputs(line, make_plan(spec, line))
    return math.degrees(response_period(inputs.system, inputs.coord_ratios, ONE_DEG))


@pytest.mark.parametrize(
    ("model", "period_deg", "why"),
    [
        ("polar_tug", 360.0, "the bending moment turns the moving inclination with the propeller angle"),
        (
            "polar_tug held",
            180.0,
            "two Cardan joints on one shaft speed, electric drive: F(x + pi) = F(x) + pi",
        ),
        ("baltic_diesel_geared", 90.0, "4-stroke harmonics of orders 4 and 8 on the crank, no joint"),
        ("pc5_ducted", 1.0, "no joint, no harmonic, no bending coordinate: every start phase is the same"),
    ],
)
def test_response_period_of_the_examples(model, period_deg, why):
    text = _held(_text("polar_tug")) if model == "polar_tug held" else _text(model)
    assert _period_deg(text) == pytest.approx(period_deg, abs=1e-9), why


def test_harmonic_orders_and_gears_set_the_period():
    """A harmonic of order n on the prime mover repeats after 360/n deg of the prime mover; with the
    phase reference on the prime mover, orders 3 and 6 together repeat after 120 deg."""
    from solver_models import chain_line

    line = chain_line([1.0, 1.0], [1e5])
    sa = system_arrays(line)
    ratios = np.ones(sa.n)
    assert math.degrees(response_period(sa, ratios, ONE_DEG)) == pytest.approx(1.0)
    sa3 = replace(sa, harmonics=np.array([[3.0, 10.0, 0.0], [6.0, 5.0, 0.3]]))
    assert math.degrees(response_period(sa3, ratios, ONE_DEG)) == pytest.approx(120.0)
    assert math.degrees(response_period(sa3, ratios, math.radians(7.5))) == pytest.approx(120.0)
    # a phase step that 120 deg is no multiple of: the smallest multiple of the step that divides 360
    # deg and is a period (here none but 360 deg)
    assert math.degrees(response_period(sa3, ratios, math.radians(50.0))) == pytest.approx(360.0)
    assert math.degrees(response_period(sa3, ratios, math.radians(40.0))) == pytest.approx(120.0)
    # order 4.5 (a 4-stroke half order) repeats only after 720 deg of crank: no period within a turn
    sa45 = replace(sa, harmonics=np.array([[4.5, 5.0, 0.0]]))
    assert math.degrees(response_period(sa45, ratios, ONE_DEG)) == pytest.approx(360.0)


def test_a_joint_held_straight_sets_no_period():
    """The main example with both joints held at beta = 0 (the linear chain of benchmark (b)): the
    joints are rigid connections, so every start phase responds alike."""
    from shaftcheck.model.compiled import coordinate_speed_ratios

    spec = load_spec_text(_text("polar_tug"), "model.yaml")
    line = build_model(spec)
    straight = replace(line, joints=tuple(replace(j, beta0=0.0, dynamic=False) for j in line.joints))
    tilted = replace(line, joints=tuple(replace(j, dynamic=False) for j in line.joints))
    for model, period in ((straight, 1.0), (tilted, 180.0)):
        sa = system_arrays(model)
        got = response_period(sa, coordinate_speed_ratios(model), ONE_DEG)
        assert math.degrees(got) == pytest.approx(period)


def test_phase_classes_copy_each_phase_from_its_residue():
    c = phase_classes([0.0, 30.0, 90.0, 180.0, 210.0, 300.0], math.pi)
    assert c.run == [0, 1, 2, 5] and c.mirrored == 2
    assert c.source == [0, 1, 2, 0, 1, 3]
    assert np.allclose(np.degrees(c.shift), [0, 0, 0, 180, 180, 0])


def _unit(text: str, mirror: bool, phases: list[float]):
    spec = load_spec_text(text, "model.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    p = copy.deepcopy(plan)
    s = len(plan.speeds) // 2
    p.cases, p.speeds, p.dt, p.betas = plan.cases[:1], [plan.speeds[s]], [[plan.dt[0][s]]], plan.betas[-1:]
    p.phases_deg = phases
    p.mirror_phases = mirror
    inputs = scan_inputs(line, p)
    return run_unit(inputs.system, inputs.coord_ratios, p, (0, 0, 0), inputs.ice[(0, 0)])


def test_mirrored_phases_equal_a_direct_run():
    """Main example with held inclinations (period 180 deg): 12 phases, 6 of them run, the others
    copied. The direct run of every phase agrees to 1e-7 of each spring's peak (the snapshot onto a
    start phase is a shortened step from the periodic orbit, which lands phi and phi + 180 deg by
    different step fractions: a difference of the order of the Newmark error of one short step times
    the decay, far below the time step's own error of 1e-4)."""
    text = _held(_text("polar_tug"))
    phases = [float(x) for x in range(0, 360, 30)]
    mirrored = _unit(text, True, phases)
    direct = _unit(text, False, phases)
    assert mirrored.ok and direct.ok
    assert mirrored.phases_run == 6 and mirrored.phase_period_deg == pytest.approx(180.0)
    assert direct.phases_run == 12
    scale = np.maximum(np.abs(direct.spring_max), np.abs(direct.spring_min)).max(axis=0)
    for f in ("spring_max", "spring_min", "vib_max", "vib_min"):
        d = np.abs(getattr(mirrored, f) - getattr(direct, f)) / scale
        assert d.max() <= 1e-7, (f, d.max())
    # the reached start phase (the landing of the snapshot, 1e-8 rad = 6e-7 deg)
    assert np.abs(mirrored.phase_actual - direct.phase_actual).max() <= 2e-8
    for f in ("prop_speed_min", "motor_speed_min"):
        ref = getattr(direct, f)
        assert np.abs(getattr(mirrored, f) - ref).max() <= 1e-7 * np.abs(ref).max()


def _fixed_psi_c(text: str, value: str) -> str:
    old = "  coupling_tol: 1e-9\n"
    assert text.count(old) == 1
    return text.replace(old, old + f"  ice_bending: {{first_contact_azimuth: {value}}}\n")


def test_a_fixed_first_contact_azimuth_lets_the_moving_inclination_mirror_at_180_deg():
    """With psi_c given (analysis.ice_bending.first_contact_azimuth) the ice bending moment no longer
    turns with the start phase, so the main example with its moving inclinations has the joints'
    period, 180 deg, where with psi_c = the propeller angle it has 360 deg; the mirrored phases equal
    a direct run as in the held case above."""
    text = _fixed_psi_c(_text("polar_tug"), "30 deg")
    assert _period_deg(_text("polar_tug")) == pytest.approx(360.0)
    assert _period_deg(text) == pytest.approx(360.0)  # response_period alone: the plan decides
    phases = [float(x) for x in range(0, 360, 45)]
    mirrored = _unit(text, True, phases)
    direct = _unit(text, False, phases)
    assert mirrored.ok and direct.ok
    assert mirrored.phases_run == 4 and mirrored.phase_period_deg == pytest.approx(180.0)
    scale = np.maximum(np.abs(direct.spring_max), np.abs(direct.spring_min)).max(axis=0)
    for f in ("spring_max", "spring_min"):
        d = np.abs(getattr(mirrored, f) - getattr(direct, f)) / scale
        assert d.max() <= 1e-7, (f, d.max())
    # the inclination, lightly damped, is more sensitive to the snapshot landing: 5e-7 of its value
    for f in ("beta_max", "beta_min"):
        d = np.abs(getattr(mirrored, f) - getattr(direct, f)) / np.abs(getattr(direct, f)).max()
        assert d.max() <= 1e-6, (f, d.max())


def test_the_default_psi_c_is_the_propeller_angle_and_a_given_one_is_applied():
    """A run with psi_c given as exactly the propeller angle that the default takes at the first impact
    reproduces the default run; another psi_c changes the inclination's response (the bending moment
    is the only load it enters)."""
    from shaftcheck.scan.unit import unit_steady_state
    from shaftcheck.solver.run import body_states, ice_history

    spec = load_spec_text(_text("polar_tug"), "model.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    inputs = scan_inputs(line, plan)
    s, b = len(plan.speeds) // 2, len(plan.betas) - 1
    sysb, op, st, steady = unit_steady_state(
        inputs.system, inputs.coord_ratios, plan, 0, s, b, np.radians([70.0])
    )
    ice = inputs.ice[(0, b)]
    assert ice.psi_c is None
    angles, _ = body_states(sysb, steady.snap_q[0], steady.snap_v[0])
    psi = float(np.mod(angles[0, line.propeller.body], 2 * math.pi))
    runs = {}
    for key, value in (("default", None), ("same", psi), ("other", psi + math.pi / 2)):
        h = ice_history(sysb, op, st, steady, 0, replace(ice, psi_c=value), record_every=1)
        beta = h.q[:, line.beta_coordinate(line.dynamic_joints[-1])]
        runs[key] = (h.peak_abs.copy(), float(beta.max() - beta.min()))  # the inclination's excursion
    assert np.allclose(runs["same"][0], runs["default"][0], rtol=1e-12, atol=0.0)
    assert runs["same"][1] == pytest.approx(runs["default"][1], rel=1e-12)
    assert abs(runs["other"][1] / runs["default"][1] - 1.0) > 1e-3
