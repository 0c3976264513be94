"""IACS UR M68: permissible torsional vibration stresses and minimum diameters of propulsion shafts.

Public functions take and return SI (m, W, rad/s, Pa); the rule formulas are in mm, kW, rpm and
N/mm^2 and are converted inside. M68 covers normal operation: it explicitly excludes the additional
strengthening for navigation in ice (the ice checks are in :mod:`shaftcheck.rules.allowables`).

Source: IACS UR M68 (only its scope page read) as restated in KR Rules RA-05-E (2025) Pt 5 Ch 4
"Torsional vibration of shaftings" 202 and Table 5.4.1 ("KR 5-4") and Pt 5 Ch 3 "Propulsion shafting"
202.3, 203-205 ("KR 5-3"). Stresses are half-range amplitudes, nominal in the plain section
(LR Naval Ship Rules Vol 2 Pt 5 Ch 1 3.1.2-3.1.3).
"""

from __future__ import annotations

import math

from shaftcheck.errors import RulesError
from shaftcheck.rules.allowables import CheckResult, make_check
from shaftcheck.rules.ice import TWO_PI, _positive, _rules
from shaftcheck.rules.ruleset import RuleSet

M68 = "iacs-ur-m68"
MPA = 1e6


def c_d(d: float, rules: RuleSet | str | None = None) -> float:
    """Size factor C_D = 0.35 + 0.93 d^-0.2 [-], d in mm.

    Parameters
    ----------
    d : float
        Shaft diameter [m].

    References
    ----------
    UR M68 via KR 5-4 202.1(1).
    """
    rs = _rules(rules, M68)
    rec = rs.record("c_d")
    d_mm = _positive("shaft diameter d", d, "m") * 1e3
    return float(rec["a"]) + float(rec["b"]) * d_mm ** float(rec["c"])


def c_k(location: str, rules: RuleSet | str | None = None) -> float:
    """Stress-concentration factor C_K of a shaft design feature [-] (Table 5.4.1 keys, e.g.
    'intermediate_integral_flange', 'propeller_shaft').

    References
    ----------
    UR M68 via KR 5-4 Table 5.4.1.
    """
    return _rules(rules, M68).number("c_k", location=location)


def _section_key(section: str) -> str:
    if section not in ("intermediate", "thrust", "propeller", "stern_tube"):
        raise RulesError(
            f"UR M68 covers intermediate, thrust, propeller and stern_tube shafts; got section {section!r}"
        )
    return section


def _material_key(material: str) -> str:
    if material not in ("carbon", "alloy"):
        raise RulesError(
            f"UR M68 limits are given for carbon and low-alloy steel; got material {material!r} "
            "(stainless shafts need the class society's own limits)"
        )
    return material


def sigma_b_for_tau(uts: float, section: str, material: str, rules: RuleSet | str | None = None) -> float:
    """sigma_B to use in tau_C [Pa]: the specified UTS, capped at 600 MPa (carbon steel; propeller and
    stern-tube shafts) or 800 MPa (low-alloy intermediate and thrust shafts).

    References
    ----------
    UR M68 via KR 5-4 202.1(1).
    """
    rs = _rules(rules, M68)
    cap = rs.number("sigma_b_cap", section=_section_key(section), material=_material_key(material)) * MPA
    return min(_positive("UTS", uts, "Pa"), cap)


def tau_c(lam: float, sigma_b: float, ck: float, d: float, rules: RuleSet | str | None = None) -> float:
    """Permissible torsional vibration stress amplitude for continuous operation [Pa].

    ::

        tau_C = (sigma_B + 160)/18 * C_K * C_D * (3 - 2 lambda^2)   for lambda < 0.9
        tau_C = (sigma_B + 160)/18 * C_K * C_D * 1.38               for 0.9 <= lambda <= 1.05
                                                                     [N/mm^2, sigma_B in N/mm^2]

    Parameters
    ----------
    lam : float
        Speed ratio lambda = n / n_MCR, 0 <= lambda <= 1.05.
    sigma_b : float
        UTS used in the formula [Pa] (already limited, :func:`sigma_b_for_tau`).
    ck : float
        C_K (:func:`c_k`).
    d : float
        Shaft diameter [m] (for C_D).

    References
    ----------
    UR M68 via KR 5-4 202.1(1). The branches meet at lambda = 0.9 (3 - 2*0.81 = 1.38).
    """
    rs = _rules(rules, M68)
    knee = rs.number("tau_c_lambda_range", limit="knee")
    top = rs.number("tau_c_lambda_range", limit="max")
    if not (math.isfinite(lam) and 0.0 <= lam <= top):
        raise RulesError(f"UR M68 tau_C is defined for 0 <= lambda <= {top:g}; got lambda = {lam!r}")
    if not (math.isfinite(ck) and 0.0 < ck <= 1.0):
        raise RulesError(f"C_K must be in (0, 1], got {ck!r}")
    strength = rs.record("tau_c_strength")
    base = (_positive("sigma_B", sigma_b, "Pa") / MPA + float(strength["offset"])) / float(
        strength["divisor"]
    )
    if lam < knee:
        low = rs.record("tau_c_low_speed")
        speed_term = float(low["a"]) - float(low["b"]) * lam**2
    else:
        speed_term = rs.number("tau_c_high_speed")
    return base * ck * c_d(d, rs) * speed_term * MPA


def tau_t(lam: float, sigma_b: float, ck: float, d: float, rules: RuleSet | str | None = None) -> float:
    """Permissible torsional vibration stress amplitude for transient operation (rapid passage of a
    barred speed range) [Pa]: tau_T = 1.7 tau_C / sqrt(C_K), for lambda <= 0.8.

    References
    ----------
    UR M68 via KR 5-4 202.1 (transient operation).
    """
    rs = _rules(rules, M68)
    lam_max = rs.number("tau_t_lambda_max")
    if not (math.isfinite(lam) and 0.0 <= lam <= lam_max):
        raise RulesError(f"UR M68 tau_T applies for 0 <= lambda <= {lam_max:g}; got lambda = {lam!r}")
    return rs.number("tau_t_factor") * tau_c(lam, sigma_b, ck, d, rs) / math.sqrt(ck)


def check_tv_continuous(
    tau_amplitude: float, lam: float, sigma_b: float, ck: float, d: float, rules: RuleSet | str | None = None
) -> CheckResult:
    """Steady vibratory shear stress amplitude against tau_C(lambda) (Pa).

    References
    ----------
    UR M68 via KR 5-4 202.1(1).
    """
    rs = _rules(rules, M68)
    rv = rs.value("tau_c_high_speed")
    cap = tau_c(lam, sigma_b, ck, d, rs)
    return make_check(
        "torsional vibration stress, continuous operation",
        abs(tau_amplitude),
        cap,
        "Pa",
        f"tau_v <= tau_C(lambda = {lam:.3g})",
        rv.clause,
        rs.name,
        rv.status,
    )


def check_tv_transient(
    tau_amplitude: float, lam: float, sigma_b: float, ck: float, d: float, rules: RuleSet | str | None = None
) -> CheckResult:
    """Vibratory shear stress amplitude in a barred range against tau_T(lambda) (Pa).

    References
    ----------
    UR M68 via KR 5-4 202.1 (transient operation).
    """
    rs = _rules(rules, M68)
    rv = rs.value("tau_t_factor")
    cap = tau_t(lam, sigma_b, ck, d, rs)
    return make_check(
        "torsional vibration stress, transient operation",
        abs(tau_amplitude),
        cap,
        "Pa",
        f"tau_v <= tau_T(lambda = {lam:.3g}) = 1.7*tau_C/sqrt(C_K)",
        rv.clause,
        rs.name,
        rv.status,
    )


def uts_for_diameter(uts: float, section: str, material: str, rules: RuleSet | str | None = None) -> float:
    """UTS T to use in the minimum diameter formula [Pa]: capped at 760 MPa (carbon) / 800 MPa (alloy)
    for intermediate and thrust shafts, 600 MPa for propeller and stern-tube shafts.

    References
    ----------
    UR M68 via KR 5-3 203-205.
    """
    rs = _rules(rules, M68)
    cap = rs.number("uts_cap_diameter", section=_section_key(section), material=_material_key(material)) * MPA
    return min(_positive("UTS", uts, "Pa"), cap)


def hollow_factor(
    bore: float, d_o: float, kr_relief: bool = False, rules: RuleSet | str | None = None
) -> float:
    """Hollow-shaft factor K_h = cbrt(1 / (1 - R^4)), R = d_i/d_o [-].

    With ``kr_relief`` K_h = 1 for R <= 0.4 (stated by KR 5-3 205; whether M68 contains it is
    UNVERIFIED, so it is off by default).

    References
    ----------
    UR M68 via KR 5-3 205.
    """
    rs = _rules(rules, M68)
    _positive("d_o", d_o, "m")
    if not (math.isfinite(bore) and 0 <= bore < d_o):
        raise RulesError(f"bore must satisfy 0 <= d_i < d_o = {d_o:g} m, got {bore!r}")
    r = bore / d_o
    if kr_relief and r <= rs.number("hollow_shaft_relief"):
        return 1.0
    return (1.0 / (1.0 - r**4)) ** (1.0 / 3.0)


def _diameter_core(factor: float, k: float, power: float, speed: float, t: float, rs: RuleSet) -> float:
    rec = rs.record("diameter_constants")
    p_kw = _positive("power", power, "W") / 1e3
    n_rpm = _positive("speed", speed, "rad/s") * 60.0 / TWO_PI
    d_mm = factor * k * ((p_kw / n_rpm) * float(rec["A"]) / (t / MPA + float(rec["B"]))) ** (1.0 / 3.0)
    return d_mm * 1e-3


def min_diameter_intermediate(
    power: float,
    speed: float,
    uts: float,
    F: float,
    K1: float,
    section: str = "intermediate",
    material: str = "carbon",
    bore: float = 0.0,
    d_o: float | None = None,
    kr_relief: bool = False,
    rules: RuleSet | str | None = None,
) -> float:
    """Minimum diameter of an intermediate or thrust shaft [m].

    ::

        d0 = F * K1 * cbrt( (P/n) * 560 / (T + 160) ) * K_h     [mm; P in kW, n in rpm, T in N/mm^2]

    Parameters
    ----------
    power : float
        Shaft power at MCR [W].
    speed : float
        Shaft speed at MCR [rad/s].
    uts : float
        Specified minimum UTS [Pa] (capped inside, :func:`uts_for_diameter`).
    F : float
        95 (turbine, diesel with slip coupling, electric propulsion) or 100 (other diesel)
        (:func:`diameter_factor_f`).
    K1 : float
        Design-feature factor (:func:`k1`).
    section : {'intermediate', 'thrust'}
    material : {'carbon', 'alloy'}
    bore, d_o : float, optional
        Hollow shaft: bore and outer diameter [m] for K_h (:func:`hollow_factor`).

    References
    ----------
    UR M68 via KR 5-3 203-205.
    """
    rs = _rules(rules, M68)
    if section not in ("intermediate", "thrust"):
        raise RulesError(f"min_diameter_intermediate is for intermediate or thrust shafts, not {section!r}")
    t = uts_for_diameter(uts, section, material, rs)
    kh = 1.0 if bore == 0.0 else hollow_factor(bore, _need_d_o(d_o), kr_relief, rs)
    return _diameter_core(_positive("F", F, "-"), _positive("K1", K1, "-"), power, speed, t, rs) * kh


def min_diameter_propeller(
    power: float,
    speed: float,
    uts: float,
    K2: float,
    material: str = "carbon",
    section: str = "propeller",
    bore: float = 0.0,
    d_o: float | None = None,
    kr_relief: bool = False,
    rules: RuleSet | str | None = None,
) -> float:
    """Minimum diameter of a propeller or stern-tube shaft [m].

    ::

        d_p = 100 * K2 * cbrt( (P/n) * 560 / (T + 160) ) * K_h   [mm; P in kW, n in rpm, T <= 600 N/mm^2]

    Parameters
    ----------
    power, speed, uts : float
        Shaft power at MCR [W], speed at MCR [rad/s], UTS [Pa] (capped at 600 MPa inside).
    K2 : float
        Design-feature factor (:func:`k2`).
    section : {'propeller', 'stern_tube'}

    References
    ----------
    UR M68 via KR 5-3 203-205.
    """
    rs = _rules(rules, M68)
    if section not in ("propeller", "stern_tube"):
        raise RulesError(f"min_diameter_propeller is for propeller or stern_tube shafts, not {section!r}")
    t = uts_for_diameter(uts, section, material, rs)
    kh = 1.0 if bore == 0.0 else hollow_factor(bore, _need_d_o(d_o), kr_relief, rs)
    factor = rs.number("diameter_factor_propeller")
    return _diameter_core(factor, _positive("K2", K2, "-"), power, speed, t, rs) * kh


def _need_d_o(d_o: float | None) -> float:
    if d_o is None:
        raise RulesError("a hollow shaft needs its outer diameter d_o for the hollow factor")
    return d_o


def diameter_factor_f(installation: str, rules: RuleSet | str | None = None) -> float:
    """Factor F: 95 for 'turbine', 'diesel_slip_coupling', 'electric'; 100 for 'diesel_other'.

    References
    ----------
    UR M68 via KR 5-3 203-205.
    """
    return _rules(rules, M68).number("diameter_factor_f", installation=installation)


def k1(feature: str, rules: RuleSet | str | None = None) -> float:
    """Intermediate/thrust shaft factor K1 of a design feature (e.g. 'integral_flange', 'keyway').

    References
    ----------
    UR M68 via KR 5-3 203-205.
    """
    return _rules(rules, M68).number("k1", feature=feature)


def k2(portion: str, rules: RuleSet | str | None = None) -> float:
    """Propeller/stern-tube shaft factor K2 (e.g. 'portion1_keyed', 'portion2').

    References
    ----------
    UR M68 via KR 5-3 203-205.
    """
    return _rules(rules, M68).number("k2", portion=portion)


def check_min_diameter(
    d: float, d_required: float, label: str, rules: RuleSet | str | None = None
) -> CheckResult:
    """Actual diameter against an M68 minimum diameter (m).

    References
    ----------
    UR M68 via KR 5-3 203-205.
    """
    rs = _rules(rules, M68)
    rv = rs.value("diameter_constants", "A")
    return make_check(
        f"{label} minimum diameter",
        d_required,
        _positive("d", d, "m"),
        "m",
        "d >= d_min (UR M68)",
        rv.clause,
        rs.name,
        rv.status,
    )


def barred_speed_range(
    critical_speed: float, mcr_speed: float, rules: RuleSet | str | None = None
) -> tuple[float, float]:
    """Barred speed range around a critical speed [rad/s].

    ::

        16 n_c / (18 - lambda_c) <= n <= (18 - lambda_c) n_c / 16,   lambda_c = n_c / n_MCR

    Status VERIFIED (garbled): reconstructed from a mangled line.

    References
    ----------
    KR 5-4 206.
    """
    rs = _rules(rules, M68)
    rec = rs.record("barred_range")
    a, b = float(rec["a"]), float(rec["b"])
    nc = _positive("critical speed", critical_speed, "rad/s")
    lam = nc / _positive("MCR speed", mcr_speed, "rad/s")
    return (a * nc / (b - lam), (b - lam) * nc / a)
