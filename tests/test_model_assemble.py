"""build_model(spec): lumping, condensation, gears, Cardan pairs, damping conversion, defaults, errors.

Specs are built in memory with Spec.model_validate (bare numbers in the schema's input units:
rpm, kW, deg, MPa). Expected values are hand computations stated next to each assertion.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from shaftcheck.errors import ModelError
from shaftcheck.model import build_model
from shaftcheck.model.assemble import (
    default_torque_curve,
    operating_speed_range,
    shaft_inertia,
    shaft_polar_moment,
    shaft_stiffness,
    speed_loop_gains,
)
from shaftcheck.model.damping import (
    loss_factor_from_magnifier,
    loss_factor_from_psi,
    rayleigh_coefficients,
    rayleigh_ratio,
    series_damping,
    series_stiffness,
    viscous_from_loss_factor,
)
from shaftcheck.model.modes import linear_matrices, modal_analysis, sampled_kinematics
from shaftcheck.spec.schema import Spec

RPM = 2 * math.pi / 60
DEG = math.pi / 180


def spec(line, **over) -> Spec:
    d = {
        "schema": 1,
        "vessel": {"name": "test tug", "ice_class": "IA", "rules": "fsicr-2017"},
        "propeller": {
            "diameter": 1.2,
            "hub_diameter": 0.36,
            "blades": 4,
            "pitch_07": 1.1,
            "node": "propeller",
            "distance_to_joint": 1.6,
        },
        "prime_mover": {"kind": "electric_motor", "rated_power": 600, "rated_speed": 750},
        "line": line,
        "operation": {"speed_min": 300},
    }
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(d.get(k), dict):
            d[k] = {**d[k], **v}
        else:
            d[k] = v
    return Spec.model_validate(copy.deepcopy(d))


MOTOR = {"inertia": {"name": "motor", "J": 28.0}}
PROP = {"inertia": {"name": "propeller", "J": 40.0}}
STEEL = {"uts": 600, "yield": 360, "G": 80, "density": 7850}


# ---- element formulas -------------------------------------------------------------------------------


def test_shaft_formulas():
    d, di, L = 0.11, 0.05, 1.3
    Ip = math.pi * (d**4 - di**4) / 32
    assert shaft_polar_moment(d, di) == pytest.approx(Ip, rel=1e-15)
    assert shaft_stiffness(80e9, Ip, L) == pytest.approx(80e9 * Ip / L, rel=1e-15)
    assert shaft_inertia(7850.0, Ip, L) == pytest.approx(7850.0 * Ip * L, rel=1e-15)


def test_damping_conversion_numbers():
    # eta = psi/(2 pi) = 1/M; c = eta k / omega (docs/theory.md §3.3)
    assert loss_factor_from_psi(1.0) == pytest.approx(0.15915494309189535, rel=1e-15)
    assert loss_factor_from_psi(2 * math.pi * 0.08) == pytest.approx(0.08, rel=1e-15)
    assert loss_factor_from_magnifier(8.0) == 0.125
    assert viscous_from_loss_factor(0.125, 2e5, 2 * math.pi * 10.0) == pytest.approx(
        0.125 * 2e5 / (20 * math.pi)
    )
    with pytest.raises(ValueError):
        viscous_from_loss_factor(0.1, 1e5, 0.0)
    # series: 1/k = 1/k1 + 1/k2; c = k^2 (c1/k1^2 + c2/k2^2)
    assert series_stiffness([2e5, 6e5]) == pytest.approx(1.5e5, rel=1e-15)
    assert series_damping([2e5, 6e5], [40.0, 90.0]) == pytest.approx(
        1.5e5**2 * (40 / 4e10 + 90 / 36e10), rel=1e-14
    )
    # Rayleigh coefficients reproduce both targets
    a, b = rayleigh_coefficients(10.0, 0.02, 100.0, 0.05)
    assert rayleigh_ratio(10.0, a, b) == pytest.approx(0.02, rel=1e-13)
    assert rayleigh_ratio(100.0, a, b) == pytest.approx(0.05, rel=1e-13)


def test_series_damping_matches_complex_compliance():
    # two Kelvin-Voigt elements in series at 5 Hz vs the condensed element: imaginary parts of the
    # compliance agree to first order in omega c / k (here ~1e-3, so to ~1e-6 relative)
    k1, c1, k2, c2 = 2e5, 30.0, 7e5, 50.0
    w = 2 * math.pi * 5.0
    comp = 1 / (k1 + 1j * w * c1) + 1 / (k2 + 1j * w * c2)
    k, c = series_stiffness([k1, k2]), series_damping([k1, k2], [c1, c2])
    single = 1 / (k + 1j * w * c)
    assert single.imag == pytest.approx(comp.imag, rel=2e-3)
    assert single.real == pytest.approx(comp.real, rel=1e-5)


def test_speed_loop_gains_and_torque_curves():
    kp, ki = speed_loop_gains(100.0)
    wc = 2 * math.pi * 1.0
    assert kp == pytest.approx(2 * 0.7 * wc * 100.0, rel=1e-15)
    assert ki == pytest.approx(wc * wc * 100.0, rel=1e-15)
    w0, P = 78.5, 6e5
    curve = default_torque_curve("electric_motor", P, w0)
    assert curve[0] == (0.0, P / w0) and curve[1] == (w0, P / w0)
    for w, t in curve[1:]:
        assert t * w == pytest.approx(P, rel=1e-12)  # constant power above rated speed
    assert curve[-1][0] == pytest.approx(2 * w0)
    assert default_torque_curve("diesel", P, w0, max_torque=9e3) == ((0.0, 9e3), (w0, 9e3))


# ---- lumping ----------------------------------------------------------------------------------------


def test_two_inertias_and_shaft_lumping():
    sp = spec([MOTOR, {"shaft": {"name": "s1", "length": 2.0, "d": 0.1, "material": STEEL}}, PROP])
    line = build_model(sp)
    Ip = math.pi * 0.1**4 / 32
    k = 80e9 * Ip / 2.0
    Js = 7850 * Ip * 2.0
    assert [b.name for b in line.bodies] == ["motor", "propeller"]
    assert line.bodies[0].J == pytest.approx(28.0 + Js / 2, rel=1e-14)
    assert line.bodies[1].J == pytest.approx(40.0 + Js / 2, rel=1e-14)
    assert line.bodies[0].elements == ("motor", "s1")
    (s,) = line.springs
    assert (s.a, s.b, s.kind) == (0, 1, "shaft")
    assert s.k == pytest.approx(k, rel=1e-14)
    assert s.d == 0.1 and s.uts == 600e6 and s.yield_strength == 360e6
    J1, J2 = line.bodies[0].J, line.bodies[1].J
    f = modal_analysis(line).natural_frequencies_hz[1]
    assert f == pytest.approx(math.sqrt(k * (J1 + J2) / (J1 * J2)) / (2 * math.pi), rel=1e-12)


def test_consecutive_inertias_merge_and_absolute_damping_sums():
    line = build_model(
        spec(
            [
                {"inertia": {"name": "motor", "J": 20.0, "damping": 3.0}},
                {"inertia": {"name": "flywheel", "J": 8.0, "damping": 2.0}},
                {"coupling": {"name": "cpl", "k": 3e5, "J_in": 1.5, "J_out": 2.5}},
                PROP,
            ]
        )
    )
    b0, b1 = line.bodies
    assert b0.name == "motor" and b0.elements == ("motor", "flywheel", "cpl")
    assert b0.J == pytest.approx(29.5) and b0.c_abs == pytest.approx(5.0)
    assert b1.J == pytest.approx(42.5) and b1.elements == ("propeller", "cpl")
    assert line.body_index("flywheel") == 0


def test_massless_node_is_condensed():
    # coupling (no halves) directly followed by a shaft with given k and no inertia: massless node
    line = build_model(
        spec(
            [
                MOTOR,
                {"coupling": {"name": "cpl", "k": 2e5, "damping": {"c": 40.0}, "T_Kmax": 2e4}},
                {"shaft": {"name": "s2", "k": 6e5, "damping": {"c": 90.0}}},
                PROP,
            ]
        )
    )
    assert len(line.bodies) == 2
    (s,) = line.springs
    assert s.kind == "condensed" and s.elements == ("cpl", "s2")
    assert s.k == pytest.approx(1.5e5, rel=1e-14)  # 1/(1/2e5 + 1/6e5)
    assert s.c == pytest.approx(1.5e5**2 * (40 / 2e5**2 + 90 / 6e5**2), rel=1e-14)
    assert [p.name for p in s.parts] == ["cpl", "s2"] and s.parts[0].T_Kmax == 2e4
    assert all((p.a, p.b) == (0, 1) for p in s.parts)
    assert any("condensed" in n for n in line.notes)
    f = modal_analysis(line, speed=0.0).natural_frequencies_hz[1]
    assert f == pytest.approx(math.sqrt(1.5e5 * 68 / (28 * 40)) / (2 * math.pi), rel=1e-12)


def test_massless_joint_is_an_error():
    uj = {"name": "UJ", "beta": 5, "yokes_J": [0, 0], "spider_I": [0, 0, 0]}
    with pytest.raises(ModelError, match=r"massless coordinate.*UJ"):
        build_model(
            spec(
                [
                    MOTOR,
                    {"shaft": {"name": "s1", "k": 1e6}},
                    {"cardan": uj},
                    {"shaft": {"name": "s2", "k": 1e6}},
                    PROP,
                ]
            )
        )


# ---- gears, prime mover, propeller --------------------------------------------------------------------


def geared_spec(**over):
    over.setdefault("operation", {"speed_min": 100})
    return spec(
        [
            MOTOR,
            {"shaft": {"name": "s1", "k": 3e6}},
            {"gear": {"name": "GB", "ratio": 4.0, "J_in": 2.0, "J_out": 30.0}},
            {"shaft": {"name": "s2", "k": 5e7}},
            {"inertia": {"name": "propeller", "J": 900.0}},
        ],
        **over,
    )


def test_gear_bodies_and_defaults():
    line = build_model(geared_spec())
    names = [b.name for b in line.bodies]
    assert names == ["motor", "GB input", "GB output", "propeller"]
    gb = line.bodies[2]
    assert (gb.kind, gb.source, gb.ratio, gb.J) == ("gear", 1, 4.0, 30.0)
    assert line.bodies[1].J == 2.0
    w_pm = 750 * RPM
    assert line.propeller.rated_speed == pytest.approx(w_pm / 4.0, rel=1e-15)  # MCR / gear ratio
    assert line.propeller.torque_at_rated == pytest.approx(600e3 / (w_pm / 4.0), rel=1e-14)  # P / n_prop
    assert line.speed_ratio(3) == pytest.approx(0.25)
    # default PI gains on the inertia referred to the motor: 28 + 2 + (30 + 900)/16
    J_tot = 28 + 2 + 930 / 16
    assert line.prime_mover.kp == pytest.approx(2 * 0.7 * 2 * math.pi * J_tot, rel=1e-12)
    assert line.prime_mover.ki == pytest.approx((2 * math.pi) ** 2 * J_tot, rel=1e-12)
    assert any("speed-loop gains" in n for n in line.notes)
    # default torque curve: electric motor, rated torque P / n
    assert line.prime_mover.torque_curve[0][1] == pytest.approx(600e3 / w_pm)
    lo, hi = operating_speed_range(geared_spec(), line)
    assert lo == pytest.approx(100 * RPM) and hi == pytest.approx(w_pm / 4)


def test_operation_reference_prime_mover():
    sp = geared_spec(operation={"speed_min": 400, "speed_max": 740, "reference": "prime_mover"})
    line = build_model(sp)
    lo, hi = operating_speed_range(sp, line)
    assert lo == pytest.approx(100 * RPM) and hi == pytest.approx(185 * RPM)


def test_given_gains_curve_and_torque_are_used():
    sp = geared_spec(
        prime_mover={
            "kind": "diesel",
            "rated_power": 600,
            "rated_speed": 750,
            "torque_curve": [[0, 5000], [750, 8000]],
            "control": {"mode": "speed", "kp": 100.0, "ki": 50.0},
            "harmonics": [{"order": 3, "amplitude": 500.0}],
        },
        propeller={"torque_at_rated": 25000.0, "entrained_water": 100.0},
    )
    line = build_model(sp)
    pm = line.prime_mover
    assert (pm.kp, pm.ki) == (100.0, 50.0)
    assert pm.torque_curve == ((0.0, 5000.0), (750 * RPM, 8000.0))
    assert pm.harmonics == ((3.0, 500.0, 0.0),)
    assert line.propeller.torque_at_rated == 25000.0
    assert line.bodies[3].J == pytest.approx(1000.0)  # 900 + entrained water


def test_gear_upstream_of_prime_mover_is_an_error():
    sp = spec(
        [
            {"inertia": {"name": "flywheel", "J": 5.0}},
            {"gear": {"name": "GB", "ratio": 2.0}},
            MOTOR,
            {"shaft": {"name": "s1", "k": 1e6}},
            PROP,
        ],
        prime_mover={"kind": "diesel", "rated_power": 600, "rated_speed": 750, "node": "motor"},
    )
    with pytest.raises(ModelError, match="behind a gear"):
        build_model(sp)


# ---- damping from the spec ---------------------------------------------------------------------------


def damped_spec(damping=None, rd=None):
    return spec(
        [
            MOTOR,
            {"coupling": {"name": "cpl", "k": 2e5, "damping": rd or {"psi": 1.0}}},
            {"inertia": {"name": "hub", "J": 5.0}},
            {"shaft": {"name": "s2", "k": 8e5}},
            PROP,
        ],
        **({"damping": damping} if damping else {}),
    )


def test_relative_damping_at_first_elastic_frequency():
    line = build_model(damped_spec())
    undamped = build_model(damped_spec(rd={"c": 0.0}))
    w1 = 2 * math.pi * modal_analysis(undamped).natural_frequencies_hz[1]
    assert line.springs[0].c == pytest.approx((1.0 / (2 * math.pi)) * 2e5 / w1, rel=1e-12)
    assert any("first elastic natural frequency" in n for n in line.notes)


@pytest.mark.parametrize(
    ("rd", "eta"),
    [({"loss_factor": 0.2}, 0.2), ({"dynamic_magnifier": 8.0}, 0.125), ({"psi": 0.5}, 0.5 / (2 * math.pi))],
)
def test_relative_damping_at_given_reference_frequency(rd, eta):
    line = build_model(damped_spec(damping={"reference_frequency": 12.0}, rd=rd))
    assert line.springs[0].c == pytest.approx(eta * 2e5 / (2 * math.pi * 12.0), rel=1e-13)


def test_modal_global_damping():
    line = build_model(damped_spec(damping={"modal": {"zeta": 0.02}}, rd={"c": 0.0}))
    assert line.global_damping is not None
    C = np.array(line.global_damping)
    assert C.shape == (3, 3)
    np.testing.assert_allclose(C @ np.ones(3), 0.0, atol=1e-9 * np.abs(C).max())  # rigid rotation free
    res = modal_analysis(line, speed=0.0)  # no propeller damping: zeta is the modal value exactly
    assert res.damping_ratios[1] == pytest.approx(0.02, rel=1e-9)
    assert res.damping_ratios[2] == pytest.approx(0.02, rel=1e-9)


def test_rayleigh_global_damping():
    line = build_model(
        damped_spec(damping={"rayleigh": {"zeta": [0.01, 0.03], "frequencies": [5.0, 40.0]}}, rd={"c": 0.0})
    )
    a, b = rayleigh_coefficients(2 * math.pi * 5, 0.01, 2 * math.pi * 40, 0.03)
    res = modal_analysis(line, speed=0.0)
    for m in (1, 2):
        w = 2 * math.pi * res.natural_frequencies_hz[m]
        assert res.damping_ratios[m] == pytest.approx(rayleigh_ratio(w, a, b), rel=1e-9)
    np.testing.assert_allclose(np.array(line.global_damping) @ np.ones(3), 0.0, atol=1e-9)


# ---- Cardan joints --------------------------------------------------------------------------------------

UJ = {"beta": 5, "yokes_J": [0.5, 0.6], "spider_I": [0.02, 0.03, 0.05]}


def cardan(name, **kw):
    return {"cardan": {"name": name, **UJ, **kw}}


def test_single_cardan_bodies():
    line = build_model(
        spec(
            [
                MOTOR,
                {"shaft": {"name": "s1", "k": 1e6}},
                cardan("UJ1"),
                {"shaft": {"name": "s2", "k": 2e6}},
                PROP,
            ]
        )
    )
    assert [(b.name, b.kind, b.source, b.joint) for b in line.bodies] == [
        ("motor", "independent", -1, -1),
        ("UJ1 input", "independent", -1, -1),
        ("UJ1 output", "cardan", 1, 0),
        ("propeller", "independent", -1, -1),
    ]
    (j,) = line.joints
    assert (j.input_body, j.output_body, j.psi, j.pair, j.dynamic) == (1, 2, 0.0, -1, False)
    assert j.beta0 == pytest.approx(5 * DEG) and j.spider_I == (0.02, 0.03, 0.05)
    assert line.bodies[1].J == 0.5 and line.bodies[2].J == 0.6
    assert [(s.a, s.b) for s in line.springs] == [(0, 1), (2, 3)]


def test_rigid_double_cardan_in_phase():
    sp = spec(
        [
            MOTOR,
            {"shaft": {"name": "s1", "k": 1e6}},
            cardan("UJ1"),
            {"inertia": {"name": "mid", "J": 3.0}},
            cardan("UJ2", inclination={"mode": "dynamic", "k_beta": 5e6, "J_beta": 40.0, "c_beta": 10.0}),
            {"inertia": {"name": "flange", "J": 1.0}},
            {"shaft": {"name": "s2", "k": 2e6}},
            PROP,
        ]
    )
    line = build_model(sp)
    kinds = [(b.name, b.kind, b.source, b.joint, round(b.J, 12)) for b in line.bodies]
    assert kinds == [
        ("motor", "independent", -1, -1, 28.0),
        ("UJ1 input", "independent", -1, -1, 0.5),
        ("mid", "cardan", 1, 0, 0.6 + 3.0 + 0.5),  # UJ1 output yoke + mid + UJ2 input yoke
        ("flange", "cardan", 2, 1, 0.6 + 1.0),  # UJ2 output yoke + flange
        ("propeller", "independent", -1, -1, 40.0),
    ]
    j1, j2 = line.joints
    assert (j1.input_body, j1.output_body, j1.psi, j1.pair) == (1, 2, 0.0, 1)
    assert (j2.input_body, j2.output_body, j2.pair) == (2, 3, 0)
    assert j2.psi == pytest.approx(math.pi / 2, abs=1e-15)  # in phase: psi = 90 deg - 0
    assert j2.dynamic and (j2.k_beta, j2.J_beta, j2.c_beta) == (5e6, 40.0, 10.0)
    assert [(s.a, s.b) for s in line.springs] == [(0, 1), (3, 4)]
    assert line.n_torsional == 3 and line.n_dof == 4 and line.beta_coordinate(1) == 3
    # kinematics of the assembled model: equal angles in phase -> the output turns exactly with the input
    kin = sampled_kinematics(line, np.array([5 * DEG, 5 * DEG]))
    np.testing.assert_allclose(kin.rows[:, 3, 1], 1.0, atol=1e-13)
    assert any("double Cardan" in n and "rigid intermediate" in n for n in line.notes)


@pytest.mark.parametrize(
    ("phase", "psi"), [("crossed", 0.0), (30.0, math.pi / 2 - math.pi / 6), (-90, math.pi)]
)
def test_elastic_double_cardan_phasing(phase, psi):
    sp = spec(
        [
            MOTOR,
            {"shaft": {"name": "s1", "k": 1e6}},
            cardan("UJ1", arrangement="W"),
            {"shaft": {"name": "tube", "length": 1.0, "d": 0.1, "d_i": 0.08, "material": STEEL}},
            cardan("UJ2", yoke_phase=phase),
            {"shaft": {"name": "s2", "k": 2e6}},
            PROP,
        ]
    )
    line = build_model(sp)
    names = [b.name for b in line.bodies]
    assert names == ["motor", "UJ1 input", "UJ1 output", "UJ2 input", "UJ2 output", "propeller"]
    assert [b.kind for b in line.bodies] == [
        "independent",
        "independent",
        "cardan",
        "independent",
        "cardan",
        "independent",
    ]
    j1, j2 = line.joints
    assert (j1.pair, j2.pair) == (1, 0)
    assert j2.psi == pytest.approx(psi, abs=1e-15)
    assert j1.arrangement == j2.arrangement == "W"  # given on the first joint only
    assert [(s.name, s.a, s.b) for s in line.springs] == [("s1", 0, 1), ("tube", 2, 3), ("s2", 4, 5)]
    Jt = 7850 * math.pi * (0.1**4 - 0.08**4) / 32 * 1.0
    assert line.bodies[2].J == pytest.approx(0.6 + Jt / 2) and line.bodies[3].J == pytest.approx(0.5 + Jt / 2)


def test_joints_separated_by_two_springs_are_single():
    sp = spec(
        [
            MOTOR,
            {"shaft": {"name": "s1", "k": 1e6}},
            cardan("UJ1"),
            {"shaft": {"name": "a", "k": 1e6, "J": 2.0}},
            {"shaft": {"name": "b", "k": 1e6, "J": 2.0}},
            cardan("UJ2", yoke_phase="crossed"),
            {"shaft": {"name": "s2", "k": 2e6}},
            PROP,
        ]
    )
    line = build_model(sp)
    assert [j.pair for j in line.joints] == [-1, -1] and [j.psi for j in line.joints] == [0.0, 0.0]
    assert any("yoke_phase of 'UJ2' is ignored" in n for n in line.notes)


def test_conflicting_pair_arrangement_is_an_error():
    sp = spec(
        [
            MOTOR,
            {"shaft": {"name": "s1", "k": 1e6}},
            cardan("UJ1", arrangement="Z"),
            cardan("UJ2", arrangement="W"),
            {"shaft": {"name": "s2", "k": 2e6}},
            PROP,
        ]
    )
    with pytest.raises(ModelError, match="arrangement"):
        build_model(sp)


def test_double_cardan_linear_model_and_design_beta():
    # in phase, equal angles, rigid intermediate: the averaged mass matrix weights the output by exactly 1
    # and the intermediate body by <R^2> (docs/theory.md §4.2)
    sp = spec(
        [
            MOTOR,
            {"shaft": {"name": "s1", "k": 1e6}},
            cardan("UJ1"),
            cardan("UJ2"),
            {"shaft": {"name": "s2", "k": 2e6}},
            PROP,
        ]
    )
    line = build_model(sp)
    M, _, K = linear_matrices(line)
    b = 5 * DEG
    c, s = math.cos(b), math.sin(b)
    r2 = (1 + c * c) / (2 * c)
    js_a = 0.02 * s * s / (2 * c) + 0.03 * (1 - c) + 0.05 * c
    # second spider: its input turns at R_A, and its own J_s is taken at theta_in + 90 deg; by quadrature of
    # the model's kinematics over the input angle this is the mean of J_s(F(t) + psi) R_A(t)^2
    from scipy.integrate import quad

    from shaftcheck.model import joints as jk

    def js_b(t):
        x = float(jk.output_angle(t, b)) + math.pi / 2
        return float(jk.spider_inertia_fixed_beta(x, b, 0.02, 0.03, 0.05)) * float(jk.speed_ratio(t, b)) ** 2

    js_b_mean = quad(js_b, 0, 2 * math.pi, epsabs=1e-15)[0] / (2 * math.pi)
    expected = 0.5 + (0.6 + 0.5) * r2 + 0.6 * 1.0 + js_a + js_b_mean
    assert M[1, 1] == pytest.approx(expected, rel=1e-12)
    np.testing.assert_allclose(K[1], [-1e6, 3e6, -2e6], rtol=1e-13)
