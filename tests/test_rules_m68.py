"""IACS UR M68 permissible torsional vibration stresses and minimum diameters (KR 5-4 202.1, KR 5-3 203-205;
hand computations E4-E6 of docs/rules.md, Verification)."""

from __future__ import annotations

import math

import pytest

from shaftcheck.errors import RulesError
from shaftcheck.rules import m68

MPA = 1e6
RPM = 2 * math.pi / 60


def test_e4_minimum_diameters() -> None:
    # E4 (DERIVED): P = 5000 kW, n = 120 rpm, T = 600, F = 100, K1 = 1.0 -> d0 = 313.1 mm;
    # as a propeller shaft with K2 = 1.22 -> d_p = 382.0 mm
    d0 = m68.min_diameter_intermediate(5000e3, 120 * RPM, 600 * MPA, F=100.0, K1=1.0)
    assert d0 * 1e3 == pytest.approx(313.1, abs=0.05)
    dp = m68.min_diameter_propeller(5000e3, 120 * RPM, 600 * MPA, K2=1.22)
    assert dp * 1e3 == pytest.approx(382.0, abs=0.05)
    assert m68.diameter_factor_f("diesel_other") == 100.0
    assert m68.diameter_factor_f("electric") == 95.0
    assert m68.k1("keyway") == 1.10
    assert m68.k2("portion1_keyless_shrink_fit") == 1.22


def test_e5_tau_limits() -> None:
    # E5: d = 400 mm, C_K = 1.0, sigma_B = 600 -> C_D = 0.6306, tau_C(0.5) = 66.56,
    # tau_T(0.5) = 113.2, tau_C(0.9..1.05) = 36.74 N/mm^2
    assert m68.c_d(0.4) == pytest.approx(0.6306, abs=5e-5)
    assert m68.tau_c(0.5, 600 * MPA, 1.0, 0.4) / MPA == pytest.approx(66.56, abs=0.005)
    assert m68.tau_t(0.5, 600 * MPA, 1.0, 0.4) / MPA == pytest.approx(113.2, abs=0.05)
    for lam in (0.9, 1.0, 1.05):
        assert m68.tau_c(lam, 600 * MPA, 1.0, 0.4) / MPA == pytest.approx(36.74, abs=0.005)


def test_e6_propeller_shaft() -> None:
    # E6: d = 500 mm, C_K = 0.55, lambda = 0.6, sigma_B = 600 -> C_D = 0.6183, tau_C = 32.74,
    # tau_T = 75.05 N/mm^2
    assert m68.c_k("propeller_shaft") == 0.55
    assert m68.c_d(0.5) == pytest.approx(0.6183, abs=5e-5)
    assert m68.tau_c(0.6, 600 * MPA, 0.55, 0.5) / MPA == pytest.approx(32.74, abs=0.005)
    assert m68.tau_t(0.6, 600 * MPA, 0.55, 0.5) / MPA == pytest.approx(75.05, abs=0.005)


def test_branches_meet_at_lambda_0_9() -> None:
    # KR 5-4 202.1: 3 - 2*0.9^2 = 1.38, so tau_C is continuous at the knee
    below = m68.tau_c(0.9 - 1e-12, 550 * MPA, 0.8, 0.3)
    at = m68.tau_c(0.9, 550 * MPA, 0.8, 0.3)
    assert below == pytest.approx(at, rel=1e-10)


def test_domain_errors() -> None:
    with pytest.raises(RulesError, match="lambda"):
        m68.tau_c(1.1, 600 * MPA, 1.0, 0.4)
    with pytest.raises(RulesError, match="lambda"):
        m68.tau_t(0.85, 600 * MPA, 1.0, 0.4)
    with pytest.raises(RulesError, match="C_K"):
        m68.tau_c(0.5, 600 * MPA, 1.2, 0.4)
    with pytest.raises(RulesError, match="stainless"):
        m68.sigma_b_for_tau(600 * MPA, "intermediate", "stainless")
    with pytest.raises(RulesError, match="section"):
        m68.sigma_b_for_tau(600 * MPA, "crankshaft", "carbon")


def test_uts_caps() -> None:
    # KR 5-4 202.1: sigma_B in tau_C <= 600 (carbon), <= 800 (low-alloy intermediate/thrust),
    # <= 600 (propeller)
    assert m68.sigma_b_for_tau(900 * MPA, "intermediate", "carbon") == 600 * MPA
    assert m68.sigma_b_for_tau(900 * MPA, "thrust", "alloy") == 800 * MPA
    assert m68.sigma_b_for_tau(900 * MPA, "propeller", "alloy") == 600 * MPA
    assert m68.sigma_b_for_tau(500 * MPA, "intermediate", "carbon") == 500 * MPA
    # KR 5-3 203-205: T in the diameter formula <= 760 (carbon), 800 (alloy), 600 (propeller)
    assert m68.uts_for_diameter(900 * MPA, "intermediate", "carbon") == 760 * MPA
    assert m68.uts_for_diameter(900 * MPA, "intermediate", "alloy") == 800 * MPA
    assert m68.uts_for_diameter(900 * MPA, "stern_tube", "carbon") == 600 * MPA
    capped = m68.min_diameter_intermediate(5000e3, 120 * RPM, 900 * MPA, 100.0, 1.0)
    at_cap = m68.min_diameter_intermediate(5000e3, 120 * RPM, 760 * MPA, 100.0, 1.0)
    assert capped == at_cap


def test_hollow_factor() -> None:
    # K_h = cbrt(1/(1 - R^4)); R = 0.5 -> 1.02175; KR relief K_h = 1 for R <= 0.4
    assert m68.hollow_factor(0.1, 0.2) == pytest.approx((1 / (1 - 0.0625)) ** (1 / 3), rel=1e-12)
    assert m68.hollow_factor(0.08, 0.2) > 1.0
    assert m68.hollow_factor(0.08, 0.2, kr_relief=True) == 1.0
    assert m68.hollow_factor(0.082, 0.2, kr_relief=True) > 1.0
    solid = m68.min_diameter_intermediate(5000e3, 120 * RPM, 600 * MPA, 100.0, 1.0)
    hollow = m68.min_diameter_intermediate(5000e3, 120 * RPM, 600 * MPA, 100.0, 1.0, bore=0.16, d_o=0.32)
    assert hollow / solid == pytest.approx((1 / (1 - 0.5**4)) ** (1 / 3), rel=1e-12)


def test_checks() -> None:
    ok = m68.check_tv_continuous(30 * MPA, 0.5, 600 * MPA, 1.0, 0.4)
    assert ok.passed and ok.capacity / MPA == pytest.approx(66.56, abs=0.005)
    assert not m68.check_tv_continuous(70 * MPA, 0.5, 600 * MPA, 1.0, 0.4).passed
    tr = m68.check_tv_transient(100 * MPA, 0.5, 600 * MPA, 1.0, 0.4)
    assert tr.passed and tr.ruleset == "iacs-ur-m68"
    d = m68.check_min_diameter(0.30, 0.3131, "intermediate shaft")
    assert not d.passed and d.unit == "m"


def test_barred_speed_range() -> None:
    # 16 n_c/(18 - lambda_c) <= n <= (18 - lambda_c) n_c/16; n_c = 100, n_MCR = 120 rpm, lambda_c = 0.8333
    lo, hi = m68.barred_speed_range(100 * RPM, 120 * RPM)
    assert lo / RPM == pytest.approx(1600 / (18 - 100 / 120), rel=1e-12)
    assert hi / RPM == pytest.approx((18 - 100 / 120) * 100 / 16, rel=1e-12)
    assert lo / RPM == pytest.approx(93.20, abs=0.01)
    assert hi / RPM == pytest.approx(107.29, abs=0.01)
