"""Q_max, speed/pitch choice, Q_emax, shortcut, frequency-domain coefficients, N_ice, blade forces."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shaftcheck.errors import RulesError
from shaftcheck.rules import load_ruleset
from shaftcheck.rules.blade import (
    blade_force_backward_fsicr,
    blade_force_backward_ur_i3,
    blade_force_forward_fsicr,
    blade_force_speed,
)
from shaftcheck.rules.ice import (
    d_limit_torque,
    derive_q_max,
    frequency_domain_coefficients,
    frequency_domain_torque,
    h_ice,
    k2_submersion,
    milling_revolutions,
    n_ice,
    pitch_for_qmax,
    propeller_speed_for_qmax,
    q_emax,
    q_max_fsicr,
    q_max_ur_i3,
    response_torque_no_resonance,
    shortcut_applicable,
    shortcut_speed_window,
    submersion_f,
)

RPS = 2 * math.pi  # rad/s per rev/s
RPM = 2 * math.pi / 60


# --------------------------------------------------------------------------------------------------
# Q_max: hand computations E1-E3 of docs/rules.md, Verification (DERIVED, 4 significant figures)


def test_e1_fsicr_ia_open_fp_diesel_large_branch() -> None:
    # E1: D=5, d=1.2, P07=4, n = 0.85*2.0 = 1.70 rps, H_ice=1.5 -> D > D_limit = 2.7 -> 726.1 kNm
    n = propeller_speed_for_qmax(2.0 * RPS, "fixed", "diesel")
    assert n.rev_per_s == pytest.approx(1.70, rel=1e-12)
    q = derive_q_max("fsicr-2017", 5.0, 1.2, 4.0, n.value, h_ice("IA"), "open", "IA", speed=n)
    assert q.branch == "large"
    assert q.d_limit == pytest.approx(2.7, rel=1e-12)
    assert q.coefficient == 20.7
    assert q.value / 1e3 == pytest.approx(726.1, abs=0.05)


def test_e2_fsicr_ia_super_open_cp_small_branch() -> None:
    # E2: D=3, d=0.9, P07 = 0.7*3.0 = 2.1 (bollard pitch unknown), n = n_n = 3.0 rps,
    # H_ice = 1.75 -> D_limit = 3.15 -> small branch -> 282.7 kNm
    p = pitch_for_qmax(3.0, "controllable")
    assert p.value == pytest.approx(2.1, rel=1e-12)
    n = propeller_speed_for_qmax(3.0 * RPS, "controllable", "diesel")
    assert n.rev_per_s == pytest.approx(3.0, rel=1e-12)
    q = derive_q_max("fsicr-2017", 3.0, 0.9, p.value, n.value, 1.75, "open", "IA Super")
    assert q.branch == "small"
    assert q.d_limit == pytest.approx(3.15, rel=1e-12)
    assert q.value / 1e3 == pytest.approx(282.7, abs=0.05)


def test_e3_ur_i3_pc5_ducted_large_branch() -> None:
    # E3: PC5 ducted FP electric, D=4, d=1.2, P07=3.2, n=2.5 rps, H_ice=2.0, k=10.4 -> 589.4 kNm
    n = propeller_speed_for_qmax(2.5 * RPS, "fixed", "electric_motor", rules="iacs-ur-i3-rev2")
    assert n.rev_per_s == pytest.approx(2.5, rel=1e-12)
    q = derive_q_max("iacs-ur-i3-rev2", 4.0, 1.2, 3.2, n.value, h_ice("PC5"), "ducted", "PC5")
    assert q.branch == "large"
    assert q.coefficient == pytest.approx(1.9 * 10.4, rel=1e-12)
    assert q.value / 1e3 == pytest.approx(589.4, abs=0.05)
    assert q_max_ur_i3(4.0, 1.2, 3.2, 2.5 * RPS, 2.0, "ducted", "PC5") == pytest.approx(q.value, rel=1e-15)


def test_q_max_is_in_newton_metres() -> None:
    # same inputs as E1; the public API returns N*m
    assert q_max_fsicr(5.0, 1.2, 4.0, 1.7 * RPS, 1.5, "open") == pytest.approx(726.1e3, abs=50)


@pytest.mark.parametrize(("kind", "c_small", "c_large"), [("open", 10.9, 20.7), ("ducted", 7.7, 14.6)])
@pytest.mark.parametrize("h", [1.0, 1.2, 1.5, 1.75])
def test_fsicr_branches_meet_at_d_limit(kind: str, c_small: float, c_large: float, h: float) -> None:
    # docs/rules.md decision 7 (DERIVED): at D = D_limit = 1.8 H the branch ratio is
    # (c_small/c_large) * 1.8^1.1, independent of the other inputs: 1.0052 for open (often rounded to
    # "0.5 %") and 1.0068 for ducted (14.6 = 1.896 * 7.7). The brief's "<= 0.5 %" holds for UR I3 (next
    # test) but not exactly for FSICR: the test pins the closed-form gap instead and bounds it by 0.7 %.
    d_lim = d_limit_torque(h)
    assert d_lim == pytest.approx(1.8 * h, rel=1e-12)
    small = derive_q_max("fsicr-2017", d_lim, 0.3 * d_lim, 0.8 * d_lim, 4.0 * RPS, h, kind)
    large = derive_q_max("fsicr-2017", d_lim * (1 + 1e-12), 0.3 * d_lim, 0.8 * d_lim, 4.0 * RPS, h, kind)
    assert small.branch == "small" and large.branch == "large"  # FSICR: D <= D_limit is the small branch
    ratio = small.value / large.value
    assert ratio == pytest.approx(c_small / c_large * 1.8**1.1, rel=1e-9)
    assert abs(ratio - 1) <= 0.007


@pytest.mark.parametrize("kind", ["open", "ducted"])
@pytest.mark.parametrize("cls", ["PC1", "PC3", "PC5", "PC6", "PC7"])
def test_ur_i3_branches_meet_at_d_limit(kind: str, cls: str) -> None:
    # docs/rules.md decision 7: UR I3 large = 1.9*k*...*D^1.9*H^1.1 vs k*...*D^3
    # -> 1.9 vs 1.8^1.1 = 1.9091 (0.5 %)
    h = h_ice(cls)
    d_lim = d_limit_torque(h, "iacs-ur-i3-rev2")
    small = derive_q_max(
        "iacs-ur-i3-rev2", d_lim * (1 - 1e-12), 0.3 * d_lim, 0.8 * d_lim, 2.0 * RPS, h, kind, cls
    )
    large = derive_q_max("iacs-ur-i3-rev2", d_lim, 0.3 * d_lim, 0.8 * d_lim, 2.0 * RPS, h, kind, cls)
    assert small.branch == "small" and large.branch == "large"  # UR I3: D >= D_limit is the large branch
    assert small.value / large.value == pytest.approx(1.8**1.1 / 1.9, rel=1e-9)
    assert abs(small.value / large.value - 1) <= 0.005
    assert any("garbled" in n for n in small.notes)


def test_ur_i3_k_by_class_group() -> None:
    # KR Ch 2 305.6(1)-(2): k_open 14.7 (PC1-PC5) / 10.9 (PC6-PC7); ratio of Q_max for identical
    # small-D inputs
    a = q_max_ur_i3(2.0, 0.6, 1.6, 3 * RPS, 2.0, "open", "PC5")
    b = q_max_ur_i3(2.0, 0.6, 1.6, 3 * RPS, 2.0, "open", "PC6")
    assert a / b == pytest.approx(14.7 / 10.9, rel=1e-12)
    with pytest.raises(RulesError, match="polar class"):
        derive_q_max("iacs-ur-i3-rev2", 2.0, 0.6, 1.6, 3 * RPS, 2.0, "open")


def test_q_max_domain_errors() -> None:
    with pytest.raises(RulesError, match="hub diameter"):
        q_max_fsicr(3.0, 3.0, 2.0, 10.0, 1.5, "open")
    with pytest.raises(RulesError, match="propeller speed"):
        q_max_fsicr(3.0, 1.0, 2.0, -1.0, 1.5, "open")
    with pytest.raises(RulesError, match="propeller kind"):
        q_max_fsicr(3.0, 1.0, 2.0, 10.0, 1.5, "podded")  # type: ignore[arg-type]
    with pytest.raises(RulesError, match="no Q_max formula"):
        derive_q_max("iacs-ur-m68", 3.0, 1.0, 2.0, 10.0, 1.5, "open")


def test_derivation_records_inputs() -> None:
    q = derive_q_max("fsicr-2017", 5.0, 1.2, 4.0, 1.7 * RPS, 1.5, "open", "IA")
    d = q.to_dict()
    assert d["D"] == 5.0 and d["d"] == 1.2 and d["P07"] == 4.0 and d["H_ice"] == 1.5
    assert d["n_rev_per_s"] == pytest.approx(1.7, rel=1e-12)
    assert d["branch"] == "large" and "D = 5 m > D_limit" in d["condition"]
    assert d["unit"] == "N*m" and d["value_knm"] == pytest.approx(726.1, abs=0.05)
    assert "605.6(1)" in d["clause"]
    text = "\n".join(q.describe())
    assert "20.7" in text and "726.1 kN*m" in text


# --------------------------------------------------------------------------------------------------
# speed, pitch, Q_emax (KR Ch 1 Tables 1.18/1.19 and Table 1.20; KR Ch 2 Tables 2.14, 2.17)


def test_propeller_speed_choice() -> None:
    nn = 100 * RPM
    assert propeller_speed_for_qmax(nn, "fixed", "diesel").value == pytest.approx(0.85 * nn, rel=1e-15)
    assert propeller_speed_for_qmax(nn, "fixed", "turbine").value == pytest.approx(nn, rel=1e-15)
    assert propeller_speed_for_qmax(nn, "fixed", "electric_motor").value == pytest.approx(nn, rel=1e-15)
    assert propeller_speed_for_qmax(nn, "controllable", "diesel").value == pytest.approx(nn, rel=1e-15)
    given = propeller_speed_for_qmax(nn, "fixed", "diesel", bollard_speed=90 * RPM)
    assert given.value == pytest.approx(90 * RPM, rel=1e-15)
    assert "bollard speed given" in given.basis
    with pytest.raises(RulesError, match="prime mover kind"):
        propeller_speed_for_qmax(nn, "fixed", "steam")  # type: ignore[arg-type]


def test_pitch_choice() -> None:
    assert pitch_for_qmax(2.0, "fixed").value == 2.0
    assert pitch_for_qmax(2.0, "controllable").value == pytest.approx(1.4, rel=1e-15)
    assert pitch_for_qmax(2.0, "controllable", 1.6).value == 1.6
    with pytest.raises(RulesError, match="controllable-pitch"):
        pitch_for_qmax(2.0, "fixed", 1.6)


def test_q_emax_table() -> None:
    # KR Ch 1 Table 1.20: FP diesel 0.75 Q_n; FP turbine Q_n; CP other Q_n; electric Q_motor
    assert q_emax("fixed", "diesel", q_n=100e3).value == pytest.approx(75e3, rel=1e-15)
    assert q_emax("fixed", "turbine", q_n=100e3).value == pytest.approx(100e3, rel=1e-15)
    assert q_emax("controllable", "diesel", q_n=100e3).value == pytest.approx(100e3, rel=1e-15)
    assert q_emax("fixed", "electric_motor", q_motor=130e3).value == 130e3
    assert q_emax("fixed", "diesel", q_n=100e3, max_torque=92e3).value == 92e3
    with pytest.raises(RulesError, match="Q_motor"):
        q_emax("controllable", "electric_motor", q_n=100e3)
    with pytest.raises(RulesError, match="Q_n"):
        q_emax("fixed", "diesel")


# --------------------------------------------------------------------------------------------------
# shortcut (KR Ch 1 605.6(3); KR Ch 2 305.6(4))


def test_shortcut_two_inertia_example_by_hand() -> None:
    # Hand example: engine J_e = 50 kg m^2 on the engine shaft, gear ratio 2 (engine/propeller), propeller
    # J_p = 600 kg m^2. Referred to the propeller shaft: J_e' = 50 * 2^2 = 200, I_t = 800, I/I_t = 0.25 for
    # the propeller shaft (engine side = everything forward of it). Q_emax = 5 kN*m at the engine, i.e.
    # 10 kN*m on the propeller shaft; Q_max = 100 kN*m: Q_r = 10 + 100 * 0.25 = 35 kN*m.
    r = response_torque_no_resonance(10e3, 100e3, 50.0 * 2**2, 50.0 * 2**2 + 600.0)
    assert r.inertia_ratio == pytest.approx(0.25, rel=1e-15)
    assert r.value == pytest.approx(35e3, rel=1e-15)
    assert r.q_vib is None
    # directly coupled two-stroke diesel: + Q_vib (2 kN*m) -> 37 kN*m
    assert response_torque_no_resonance(10e3, 100e3, 200.0, 800.0, q_vib=2e3).value == pytest.approx(37e3)
    with pytest.raises(RulesError, match="inertia_engine_side"):
        response_torque_no_resonance(10e3, 100e3, 900.0, 800.0)


def test_shortcut_window() -> None:
    # FSICR: +-20 % of the max operating (bollard) speed; UR I3: +-20 % of n_n around it
    nb, nn = 90 * RPM, 100 * RPM
    lo, hi = shortcut_speed_window(nb, nn)
    assert (lo, hi) == pytest.approx((72 * RPM, 108 * RPM), rel=1e-12)
    lo, hi = shortcut_speed_window(nb, nn, "iacs-ur-i3-rev2")
    assert (lo, hi) == pytest.approx((70 * RPM, 110 * RPM), rel=1e-12)
    assert shortcut_applicable([150 * RPM], 40 * RPM, nb, nn)
    assert not shortcut_applicable([50 * RPM], 40 * RPM, nb, nn)  # inside the operating range
    assert not shortcut_applicable([105 * RPM], 40 * RPM, nb, nn)  # inside the +20 % window
    assert shortcut_applicable([109 * RPM], 40 * RPM, nb, nn)
    assert not shortcut_applicable([109 * RPM], 40 * RPM, nb, nn, "iacs-ur-i3-rev2")


# --------------------------------------------------------------------------------------------------
# frequency domain (KR Ch 1 Table 1.22; KR Ch 2 Table 2.16)


def test_frequency_domain_lookup_and_torque() -> None:
    c = frequency_domain_coefficients(1, 4)
    # KR Ch 1 Table 1.22, Z=4 case 1: 0.45 / 0.36 / -90 / 0.06 / -90 / 1
    assert (c.cq0, c.cq1, c.cq2, c.e0) == (0.45, 0.36, 0.06, 1)
    assert c.alpha1 == pytest.approx(-math.pi / 2, rel=1e-15)
    assert c.discrepancies == ()
    # at phi = 0 both sines are sin(-90 deg) = -1: Q_F = Q_max (0.45 - 0.36 - 0.06)
    assert float(frequency_domain_torque(0.0, c, 1e5)) == pytest.approx(0.03e5, rel=1e-12)
    phi = np.linspace(0, 2 * math.pi, 3601)[:-1]
    assert np.mean(frequency_domain_torque(phi, c, 1e5)) == pytest.approx(0.45e5, rel=1e-12)
    flagged = frequency_domain_coefficients(1, 3, "iacs-ur-i3-rev2")
    assert flagged.cq1 == 0.375
    assert len(flagged.discrepancies) == 1 and "0.36" in flagged.discrepancies[0]
    assert frequency_domain_coefficients(3, 5).e0 == 2
    with pytest.raises(RulesError, match="allowed"):
        frequency_domain_coefficients(1, 7)


# --------------------------------------------------------------------------------------------------
# N_ice (KR Ch 1 605.4(9))


def test_k2_branches_continuous_and_values() -> None:
    # k2 = 0.8 - f (f<0); 0.8 - 0.4 f (0..1); 0.6 - 0.2 f (1..2.5); 0.1 (>2.5)
    assert k2_submersion(-0.5) == pytest.approx(1.3, rel=1e-15)
    assert k2_submersion(0.5) == pytest.approx(0.6, rel=1e-15)
    assert k2_submersion(2.0) == pytest.approx(0.2, rel=1e-15)
    assert k2_submersion(3.0) == pytest.approx(0.1, rel=1e-15)
    for f in (0.0, 1.0, 2.5):  # the reconstructed intervals meet (n_ice_k2 note, rules/fsicr-2017.yaml)
        assert k2_submersion(f - 1e-12) == pytest.approx(k2_submersion(f + 1e-12), abs=1e-9)
    assert submersion_f(h0=4.0, H_ice=1.5, D=2.5) == pytest.approx(1.0, rel=1e-15)


def test_n_ice() -> None:
    # N_ice = k1 k2 k3 N_class n: IA (6e6), wing propeller k1 = 2, k2 = 0.6, k3 = 1, n = 2 rps -> 14.4e6
    assert n_ice(6e6, 2 * RPS, 2.0, 0.6, 1.0) == pytest.approx(14.4e6, rel=1e-12)


def test_milling_revolutions() -> None:
    # KR Ch 1 605.6(4), KR Ch 2 305.6(3): N_Q = 2 H_ice -> 3.5 (IA Super), 2.4 (IB), 8 (PC1)
    assert milling_revolutions(h_ice("IA Super")) == 3.5
    assert milling_revolutions(h_ice("IB")) == pytest.approx(2.4, rel=1e-15)
    assert milling_revolutions(h_ice("PC1"), "iacs-ur-i3-rev2") == 8.0


# --------------------------------------------------------------------------------------------------
# blade forces (KR Ch 1 605.4; KR Ch 2 305.3)


def test_fsicr_backward_force_open_large_by_hand() -> None:
    # Hand arithmetic: D=5, n=1.7 rps, EAR=0.55, Z=4, H=1.5: (nD)^0.7 = 8.5^0.7 = 4.4730,
    # (EAR/Z)^0.3 = 0.1375^0.3 = 0.55146, H^1.4 = 1.76406 -> F_b = -23*4.4730*0.55146*5*1.76406 = -500.4 kN
    f = blade_force_backward_fsicr(5.0, 1.7 * RPS, 1.5, 0.55, 4, "open")
    assert f.branch == "large"
    assert f.value / 1e3 == pytest.approx(-500.4, abs=0.1)
    assert f.status == "VERIFIED"


@pytest.mark.parametrize("h", [1.0, 1.5, 1.75])
def test_fsicr_backward_force_branches_nearly_continuous(h: float) -> None:
    # DERIVED: open, at D = 0.85 H^1.4 the ratio small/large = 27*0.85/23 = 0.99783;
    # ducted, at D = 4 H: 9.5*16 / (66*4^0.6) = 1.0026
    d_open = 0.85 * h**1.4
    s = blade_force_backward_fsicr(d_open, 5 * RPS, h, 0.6, 4, "open").value
    g = blade_force_backward_fsicr(d_open * (1 + 1e-12), 5 * RPS, h, 0.6, 4, "open").value
    assert s / g == pytest.approx(27 * 0.85 / 23, rel=1e-9)
    d_duct = 4 * h
    s = blade_force_backward_fsicr(d_duct, 2 * RPS, h, 0.6, 4, "ducted").value
    g = blade_force_backward_fsicr(d_duct * (1 + 1e-12), 2 * RPS, h, 0.6, 4, "ducted").value
    assert s / g == pytest.approx(9.5 * 16 / (66 * 4**0.6), rel=1e-9)


def test_fsicr_forward_force_continuous_at_limit() -> None:
    # at D = 2 H/(1 - d/D) the two F_f branches are algebraically equal: 500/(1-d/D)*H*D = 250*D^2
    h, ratio = 1.5, 0.3
    d_lim = 2 * h / (1 - ratio)
    s = blade_force_forward_fsicr(d_lim, ratio * d_lim, h, 0.55, 4)
    g = blade_force_forward_fsicr(d_lim * (1 + 1e-12), ratio * d_lim * (1 + 1e-12), h, 0.55, 4)
    assert s.branch == "small" and g.branch == "large"
    assert s.value == pytest.approx(g.value, rel=1e-9)
    assert s.value == pytest.approx(250e3 * 0.55 / 4 * d_lim**2, rel=1e-12)


def test_blade_force_speed() -> None:
    assert blade_force_speed(10.0, "fixed").value == pytest.approx(8.5, rel=1e-15)
    assert blade_force_speed(10.0, "controllable").value == 10.0


def test_ur_i3_backward_force_verified_and_refused_branches() -> None:
    # PC5: H = 2.0, D_limit(open) = 0.85 * 2^1.4 = 2.2431 m; S_ice = 1.1
    big = blade_force_backward_ur_i3(5.0, 2 * RPS, 2.0, 0.6, 4, "open", "PC5")
    expected_kn = -23 * 1.1 * (2 * 5.0) ** 0.7 * (0.6 / 4) ** 0.3 * 2.0**1.4 * 5.0
    assert big.value / 1e3 == pytest.approx(expected_kn, rel=1e-12)
    assert big.status == "VERIFIED"
    ib = blade_force_backward_ur_i3(5.0, 2 * RPS, 2.0, 0.6, 4, "open", "PC5", icebreaker=True)
    assert ib.value == pytest.approx(1.1 * big.value, rel=1e-12)
    with pytest.raises(RulesError, match="UNVERIFIED"):
        blade_force_backward_ur_i3(2.0, 4 * RPS, 2.0, 0.6, 4, "open", "PC5")
    small = blade_force_backward_ur_i3(2.0, 4 * RPS, 2.0, 0.6, 4, "open", "PC5", allow_unverified=True)
    assert small.status == "UNVERIFIED" and small.branch == "small"
    assert small.value / 1e3 == pytest.approx(-27 * 1.1 * 8.0**0.7 * 0.15**0.3 * 4.0, rel=1e-12)
    with pytest.raises(RulesError, match="UNVERIFIED"):
        blade_force_backward_ur_i3(9.0, 2 * RPS, 2.0, 0.6, 4, "ducted", "PC5")
    duct = blade_force_backward_ur_i3(9.0, 2 * RPS, 2.0, 0.6, 4, "ducted", "PC5", allow_unverified=True)
    assert duct.value / 1e3 == pytest.approx(
        -66 * 1.1 * 18.0**0.7 * 0.15**0.3 * 2.0**1.4 * 9.0**0.6, rel=1e-12
    )


def test_ruleset_constants_used_not_copies() -> None:
    # the formulas read their constants from the rule file
    rs = load_ruleset("fsicr-2017")
    assert rs.number("q_max_coefficient", kind="ducted", branch="large") == 14.6
    q = derive_q_max(rs, 5.0, 1.2, 4.0, 1.7 * RPS, 1.5, "ducted")
    assert q.coefficient == 14.6
    assert q.value == pytest.approx(726.1443e3 * 14.6 / 20.7, rel=1e-6)
