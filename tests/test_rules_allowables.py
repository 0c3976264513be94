"""Shaft, coupling and clutch criteria of UR I3 Rev.2 §306 and the FSICR 2017 606.4 safety factors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shaftcheck.errors import RulesError
from shaftcheck.rules.allowables import (
    check_clutch,
    check_elastic_coupling_fatigue,
    check_elastic_coupling_peak,
    check_propeller_fitting,
    check_shaft_bending_ur_i3,
    check_shaft_fsicr_fatigue,
    check_shaft_fsicr_yield,
    check_shaft_torsion_ur_i3,
    fatigue_shear_strength_ur_i3,
    nominal_shear_stress,
    required_diameter_bending_ur_i3,
    required_diameter_torsion_notched_ur_i3,
    required_diameter_torsion_plain_ur_i3,
    required_diameter_torsion_ur_i3,
    weibull_torque,
)

MPA = 1e6


def test_nominal_shear_stress_closed_form() -> None:
    # tau = 16 T / (pi d^3) for a solid shaft: T = 1 kN*m, d = 0.1 m -> 5.0930 MPa
    assert nominal_shear_stress(1e3, 0.1) == pytest.approx(5.092958e6, rel=1e-6)
    # hollow d_i/d_o = 0.5: divided by (1 - 0.5^4) = 0.9375
    assert nominal_shear_stress(1e3, 0.1, 0.05) == pytest.approx(5.092958e6 / 0.9375, rel=1e-6)
    with pytest.raises(RulesError, match="bore"):
        nominal_shear_stress(1e3, 0.1, 0.1)


def test_required_diameter_torsion_plain_and_notched_by_hand() -> None:
    # UR I3 §306: d = 210 mm * cbrt(alpha_t Q_peak[kNm] S / sigma_0.2[MPa])
    # plain: Q = 100 kNm, sigma = 400 MPa, S = 1.5 -> 210 * cbrt(0.375) = 151.44 mm
    d = required_diameter_torsion_ur_i3(100e3, 400 * MPA)
    assert d * 1e3 == pytest.approx(210 * 0.375 ** (1 / 3), rel=1e-12)
    assert d * 1e3 == pytest.approx(151.44, abs=0.01)
    # notched alpha_t = 2 with S = 1.0 -> 210 * cbrt(0.5) = 166.68 mm
    d_n = required_diameter_torsion_ur_i3(100e3, 400 * MPA, alpha_t=2.0)
    assert d_n * 1e3 == pytest.approx(166.68, abs=0.01)
    with pytest.raises(RulesError, match="alpha_t"):
        required_diameter_torsion_ur_i3(100e3, 400 * MPA, alpha_t=0.9)


def test_required_diameter_hollow_satisfies_the_implicit_equation() -> None:
    # d^3 (1 - d_i^4/d^4) = (0.21 m)^3 * Q*S/sigma must hold for the returned diameter
    q, sy, bore = 250e3, 350 * MPA, 0.09
    d = required_diameter_torsion_ur_i3(q, sy, bore)
    c = 0.21**3 * (q / 1e3) * 1.5 / (sy / MPA)
    assert d**3 * (1 - bore**4 / d**4) == pytest.approx(c, rel=1e-12)
    assert d > required_diameter_torsion_ur_i3(q, sy)


def test_torsion_check_result() -> None:
    (r,) = check_shaft_torsion_ur_i3(100e3, 0.16, 0.0, 400 * MPA)  # plain section: one check
    assert r.passed and r.unit == "m"
    assert r.demand == pytest.approx(0.15144, abs=1e-5)
    assert r.margin == pytest.approx(1 - r.demand / 0.16, rel=1e-12)
    assert r.ruleset == "iacs-ur-i3-rev2" and "306" in r.clause and r.status == "VERIFIED"
    assert not check_shaft_torsion_ur_i3(100e3, 0.15, 0.0, 400 * MPA)[0].passed


def test_notched_section_is_checked_plain_as_well() -> None:
    # Regression: a notched section (alpha_t > 1) was checked only as notched (alpha_t*Q, S = 1.0),
    # which for alpha_t < 1.5 asks less than the plain section (S = 1.5). UR I3 Rev.2 306 asks both.
    # Q_peak = 100 kN*m, sigma_0.2 = 500 MPa, alpha_t = 1.2 (hand arithmetic):
    #   notched d = 210*cbrt(1.2*100*1.0/500) = 210*cbrt(0.24) = 130.50 mm
    #   plain   d = 210*cbrt(100*1.5/500)     = 210*cbrt(0.30) = 140.58 mm
    q, sy = 100e3, 500 * MPA
    assert required_diameter_torsion_notched_ur_i3(q, sy, 1.2) * 1e3 == pytest.approx(130.50, abs=0.01)
    assert required_diameter_torsion_plain_ur_i3(q, sy) * 1e3 == pytest.approx(140.58, abs=0.01)
    assert required_diameter_torsion_ur_i3(q, sy, alpha_t=1.2) * 1e3 == pytest.approx(140.58, abs=0.01)
    # a 135 mm shaft meets the notched requirement and fails the plain one: the section fails
    plain, notched = check_shaft_torsion_ur_i3(q, 0.135, 0.0, sy, alpha_t=1.2)
    assert not plain.passed and plain.demand * 1e3 == pytest.approx(140.58, abs=0.01)
    assert notched.passed and notched.demand * 1e3 == pytest.approx(130.50, abs=0.01)
    assert "S = 1.5" in plain.criterion and "alpha_t = 1.2" in notched.criterion
    # above alpha_t = 1.5 the notch governs: 210*cbrt(2*100/500) = 210*0.73681 = 154.73 mm
    assert required_diameter_torsion_ur_i3(q, sy, alpha_t=2.0) * 1e3 == pytest.approx(154.73, abs=0.01)


def test_bending_diameter_by_hand_and_derived_lever_arm() -> None:
    # d_p = 160 mm * cbrt(F_ex[kN] D[m] / sigma[MPa]): F_ex = 500 kN, D = 5 m, 400 MPa -> 294.72 mm
    d = required_diameter_bending_ur_i3(500e3, 5.0, 400 * MPA)
    assert d * 1e3 == pytest.approx(160 * 6.25 ** (1 / 3), rel=1e-12)
    assert d * 1e3 == pytest.approx(294.72, abs=0.01)
    # DERIVED (rule file note): the same as sigma = 32 M/(pi d^3) = sigma_0.2 with M = 0.4 F_ex D, to 0.2 %
    d_beam = (32 * 0.4 * 500e3 * 5.0 / (math.pi * 400 * MPA)) ** (1 / 3)
    assert d / d_beam == pytest.approx(1.0, abs=0.005)
    r = check_shaft_bending_ur_i3(500e3, 5.0, 0.30, 0.0, 400 * MPA)
    assert r.passed
    assert not check_shaft_bending_ur_i3(500e3, 5.0, 0.29, 0.0, 400 * MPA).passed


def test_elastic_coupling_peak_is_strict() -> None:
    # Q_peak < 0.8 T_Kmax: at exactly 0.8 T_Kmax the check fails
    assert check_elastic_coupling_peak(79e3, 100e3).passed
    at = check_elastic_coupling_peak(80e3, 100e3)
    assert at.capacity == pytest.approx(80e3, rel=1e-15)
    assert not at.passed and at.strict


def test_weibull_torque_spectrum() -> None:
    # Q(N) = Q1 (1 - log N / log(Z N_ice)); Q(1) = Q1, Q(Z N_ice) = 0
    assert weibull_torque(100.0, 1.0, 4, 1e7) == pytest.approx(100.0, rel=1e-15)
    assert weibull_torque(100.0, 4e7, 4, 1e7) == pytest.approx(0.0, abs=1e-12)
    # hand: ln(5e4) = 10.81978, ln(4e7) = 17.50439 -> 1 - 0.618118 = 0.381882
    assert weibull_torque(100.0, 5e4, 4, 1e7) == pytest.approx(38.1882, abs=1e-4)
    vals = weibull_torque(1.0, np.array([1.0, 10.0, 100.0]), 4, 1e7)
    assert np.all(np.diff(vals) < 0)
    with pytest.raises(RulesError, match="cycle count"):
        weibull_torque(1.0, 0.5, 4, 1e7)
    with pytest.raises(RulesError, match="cycle count"):
        weibull_torque(1.0, 5e7, 4, 1e7)


def test_elastic_coupling_fatigue_checks() -> None:
    # Z = 4, N_ice = 1e7: Q_r(5e4) = 0.381882 Q_peak;
    # Q_A(1e6) = (1 - 13.81551 / 17.50439) Q_Amax = 0.210740 Q_Amax
    checks = check_elastic_coupling_fatigue(
        q_peak=100e3, q_amax=40e3, blades=4, n_ice=1e7, t_kmax1=60e3, t_kv=12e3, delta_t_kmax=20e3
    )
    by = {c.name: c for c in checks}
    assert len(checks) == 3
    tk1 = by["elastic coupling torque at 5e4 cycles"]
    assert tk1.demand == pytest.approx(1.5 * 38.1882e3, rel=1e-5)
    assert tk1.passed
    tkv = by["elastic coupling vibratory torque at 1e6 cycles"]
    assert tkv.demand == pytest.approx(1.5 * 40e3 * 0.210740, rel=1e-5)
    assert not tkv.passed  # 12.64 kNm > 12 kNm
    rng = by["elastic coupling torque range at 5e4 cycles"]
    assert rng.demand == pytest.approx(1.5 * 40e3 * 0.381882, rel=1e-5)
    assert all(c.status == "VERIFIED (garbled)" for c in checks)
    assert check_elastic_coupling_fatigue(100e3, 40e3, 4, 1e7) == []


def test_clutch_and_propeller_fitting() -> None:
    # clutch: static friction >= 1.3 Q_peak; fitting: capacity >= 2.0 Q_peak
    c = check_clutch(100e3, 130e3)
    assert (
        c.demand == pytest.approx(130e3, rel=1e-15) and c.passed and c.margin == pytest.approx(0, abs=1e-15)
    )
    assert not check_clutch(100e3, 129e3).passed
    f = check_propeller_fitting(100e3, 190e3)
    assert f.demand == pytest.approx(200e3, rel=1e-15) and not f.passed


def test_fsicr_yield_check_nominal_shear_von_mises() -> None:
    # tau = 16*50e3/(pi*0.12^3) = 147.36 MPa; allowable 360/sqrt(3)/1.3 = 159.88 MPa
    r = check_shaft_fsicr_yield(50e3, 0.12, 0.0, 360 * MPA)
    assert r.demand / MPA == pytest.approx(147.36, abs=0.01)
    assert r.capacity / MPA == pytest.approx(159.88, abs=0.01)
    assert r.passed and r.status == "DERIVED" and "606.4" in r.clause
    assert "reading" in (r.note or "")
    assert not check_shaft_fsicr_yield(55e3, 0.12, 0.0, 360 * MPA).passed


def test_fsicr_fatigue_check_and_ur_fatigue_strength() -> None:
    # UR I3: sigma_F = 0.436*400 + 77 = 251.4 MPa -> tau_F = 145.15 MPa
    tau_f = fatigue_shear_strength_ur_i3(400 * MPA)
    assert tau_f / MPA == pytest.approx(251.4 / math.sqrt(3), rel=1e-12)
    r = check_shaft_fsicr_fatigue(20e3, 0.12, 0.0, tau_f)
    # tau_A = 16*20e3/(pi*0.12^3) = 58.95 MPa <= 145.15/1.5 = 96.77 MPa
    assert r.demand / MPA == pytest.approx(58.946, abs=0.01)
    assert r.capacity / MPA == pytest.approx(96.766, abs=0.01)
    assert r.passed and r.status == "DERIVED"
