"""Propeller blade ice forces: the backward force F_b and the forward force F_f.

Public functions take SI inputs (m, rad/s) and return the force in N with the rule's sign convention:
F_b < 0 (backward, pushing the blade aft), F_f > 0 (forward). The formulas are written in kN with
n in rev/s, as the rules state them.

Only what the transcriptions show legibly is computed. The UR I3 Rev.2 small-diameter open branch
and the ducted branch limits are UNVERIFIED analogies with FSICR: they raise RulesError unless the
caller passes ``allow_unverified=True``, and the result then carries status 'UNVERIFIED'.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any, Literal

from shaftcheck.errors import RulesError
from shaftcheck.rules.ice import FSICR, TWO_PI, UR_I3, SpeedChoice, _one_of, _positive, _rules, _worst_status
from shaftcheck.rules.ruleset import RuleSet

PropellerKind = Literal["open", "ducted"]


@dataclass(frozen=True)
class BladeForce:
    """A blade ice force [N] (F_b negative = backward) and how it was obtained."""

    value: float
    name: Literal["F_b", "F_f"]
    ruleset: str
    clause: str
    status: str
    branch: Literal["small", "large"]
    d_limit: float
    condition: str
    formula: str
    inputs: dict[str, float | str]
    notes: tuple[str, ...] = field(default=())

    @property
    def value_kn(self) -> float:
        return self.value / 1e3

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["notes"] = list(self.notes)
        out["unit"] = "N"
        return out


def _check(D: float, omega: float, H_ice: float, EAR: float, Z: int) -> None:
    _positive("D (propeller diameter)", D, "m")
    _positive("propeller speed", omega, "rad/s")
    _positive("H_ice", H_ice, "m")
    _positive("EAR (expanded area ratio)", EAR, "-")
    if int(Z) != Z or Z < 1:
        raise RulesError(f"number of blades Z must be a positive integer, got {Z!r}")


def blade_force_speed(rated_speed: float, pitch: str, rules: RuleSet | str | None = None) -> SpeedChoice:
    """Propeller speed n for the blade forces [rad/s]: n_n for CP, 0.85 n_n for FP propellers.

    References
    ----------
    FSICR 2017, KR Ch 1 605.4. For UR I3 Rev.2 the same choice is used by analogy (UNVERIFIED).
    """
    rs = _rules(rules, FSICR)
    _positive("rated propeller speed n_n", rated_speed, "rad/s")
    _one_of("pitch", pitch, ("fixed", "controllable"))
    rv = rs.value("f_b_speed_factor", pitch=pitch)
    f = float(rv)
    return SpeedChoice(
        f * rated_speed, f"{f:g}*n_n ({'CP' if pitch == 'controllable' else 'FP'})", f, rv.clause, rv.status
    )


def blade_force_backward_fsicr(
    D: float,
    omega: float,
    H_ice: float,
    EAR: float,
    Z: int,
    kind: PropellerKind,
    rules: RuleSet | str | None = None,
) -> BladeForce:
    """Backward blade ice force F_b per FSICR 2017 [N] (negative: backward).

    Open propeller (D_limit = 0.85 H_ice^1.4)::

        D <= D_limit:  F_b = -27 (n D)^0.7 (EAR/Z)^0.3 D^2              [kN]
        D >  D_limit:  F_b = -23 (n D)^0.7 (EAR/Z)^0.3 D H_ice^1.4      [kN]

    Ducted propeller (D_limit = 4 H_ice)::

        D <= D_limit:  F_b = -9.5 (EAR/Z)^0.3 (n D)^0.7 D^2             [kN]
        D >  D_limit:  F_b = -66 (EAR/Z)^0.3 (n D)^0.7 D^0.6 H_ice^1.4  [kN]

    Parameters
    ----------
    D : float
        Propeller diameter [m].
    omega : float
        Propeller speed [rad/s] (n = omega/(2 pi) rev/s; the rule uses n_n for CP and 0.85 n_n for FP,
        :func:`blade_force_speed`).
    H_ice : float
        Design ice thickness [m].
    EAR : float
        Expanded blade area ratio [-].
    Z : int
        Number of blades.
    kind : {'open', 'ducted'}

    References
    ----------
    FSICR 2017, KR Ch 1 605.4.
    """
    rs = _rules(rules, FSICR)
    _check(D, omega, H_ice, EAR, Z)
    _one_of("propeller kind", kind, ("open", "ducted"))
    n = omega / TWO_PI
    ex = rs.record(f"f_b_{kind}_exponents")
    if kind == "open":
        lim_rv = rs.value("f_b_open_d_limit")
        d_lim = float(lim_rv) * H_ice ** float(ex["d_limit_h_ice"])
        lim_text = f"0.85*H_ice^1.4 = {d_lim:.4g} m"
    else:
        lim_rv = rs.value("f_b_ducted_d_limit")
        d_lim = float(lim_rv) * H_ice
        lim_text = f"4*H_ice = {d_lim:.4g} m"
    small = D <= d_lim
    branch: Literal["small", "large"] = "small" if small else "large"
    coeff_rv = rs.value(f"f_b_{kind}_coefficient", branch=branch)
    c = float(coeff_rv)
    base = c * (n * D) ** float(ex["speed_diameter"]) * (EAR / Z) ** float(ex["area_per_blade"])
    if small:
        f_kn = base * D ** float(ex["diameter_small"])
        formula = f"{c:g}*(n*D)^0.7*(EAR/Z)^0.3*D^2 [kN]"
    else:
        f_kn = base * D ** float(ex["diameter_large"]) * H_ice ** float(ex["h_ice_large"])
        dl = "D" if kind == "open" else "D^0.6"
        formula = f"{c:g}*(n*D)^0.7*(EAR/Z)^0.3*{dl}*H_ice^1.4 [kN]"
    return BladeForce(
        value=f_kn * 1e3,
        name="F_b",
        ruleset=rs.name,
        clause=coeff_rv.clause,
        status=_worst_status([coeff_rv.status, lim_rv.status]),
        branch=branch,
        d_limit=d_lim,
        condition=f"D = {D:g} m {'<=' if small else '>'} D_limit = {lim_text}",
        formula=formula,
        inputs={"D": D, "n_rev_per_s": n, "H_ice": H_ice, "EAR": EAR, "Z": int(Z), "kind": kind},
    )


def blade_force_forward_fsicr(
    D: float, d: float, H_ice: float, EAR: float, Z: int, rules: RuleSet | str | None = None
) -> BladeForce:
    """Forward blade ice force F_f per FSICR 2017 [N] (open and ducted propellers).

    ::

        D <= D_limit:  F_f = 250 (EAR/Z) D^2                      [kN]
        D >  D_limit:  F_f = 500 (1/(1 - d/D)) H_ice (EAR/Z) D    [kN]
        D_limit = 2 H_ice / (1 - d/D)

    Parameters
    ----------
    D, d : float
        Propeller and hub diameter [m].
    H_ice : float
        Design ice thickness [m].
    EAR : float
        Expanded blade area ratio [-].
    Z : int
        Number of blades.

    References
    ----------
    FSICR 2017, KR Ch 1 605.4.
    """
    rs = _rules(rules, FSICR)
    _check(D, 1.0, H_ice, EAR, Z)
    if not (math.isfinite(d) and 0 <= d < D):
        raise RulesError(f"hub diameter d must satisfy 0 <= d < D = {D:g} m, got {d!r}")
    lim_rv = rs.value("f_f_d_limit_factor")
    d_lim = float(lim_rv) * H_ice / (1.0 - d / D)
    small = D <= d_lim
    branch: Literal["small", "large"] = "small" if small else "large"
    c_rv = rs.value("f_f_coefficient", branch=branch)
    c = float(c_rv)
    if small:
        f_kn = c * (EAR / Z) * D**2
        formula = f"{c:g}*(EAR/Z)*D^2 [kN]"
    else:
        f_kn = c / (1.0 - d / D) * H_ice * (EAR / Z) * D
        formula = f"{c:g}*(1/(1 - d/D))*H_ice*(EAR/Z)*D [kN]"
    return BladeForce(
        value=f_kn * 1e3,
        name="F_f",
        ruleset=rs.name,
        clause=c_rv.clause,
        status=_worst_status([c_rv.status, lim_rv.status]),
        branch=branch,
        d_limit=d_lim,
        condition=f"D = {D:g} m {'<=' if small else '>'} D_limit = 2*H_ice/(1 - d/D) = {d_lim:.4g} m",
        formula=formula,
        inputs={"D": D, "d": d, "H_ice": H_ice, "EAR": EAR, "Z": int(Z)},
    )


def blade_force_backward_ur_i3(
    D: float,
    omega: float,
    H_ice: float,
    EAR: float,
    Z: int,
    kind: PropellerKind,
    polar_class: str,
    icebreaker: bool = False,
    allow_unverified: bool = False,
    rules: RuleSet | str | None = None,
) -> BladeForce:
    """Backward blade ice force F_b per IACS UR I3 Rev.2 [N] (negative: backward).

    Open propeller, D > D_limit = 0.85 H_ice^1.4 (VERIFIED)::

        F_b = -23 S_ice (n D)^0.7 (EAR/Z)^0.3 H_ice^1.4 D     [kN]

    Ducted propeller (the legible form; its diameter limit is not legible)::

        F_b = -66 S_ice (n D)^0.7 (EAR/Z)^0.3 H_ice^1.4 D^0.6 [kN]

    Both x 1.1 for the Icebreaker notation. The open small-diameter branch
    (-27 S_ice (n D)^0.7 (EAR/Z)^0.3 D^2) and the ducted limit (4 H_ice) with its small-diameter branch
    (-9.5 S_ice ... D^2) are UNVERIFIED analogies with FSICR: without ``allow_unverified`` they raise
    RulesError; with it the result has status 'UNVERIFIED'.

    Parameters
    ----------
    D : float
        Propeller diameter [m].
    omega : float
        Propeller speed [rad/s].
    H_ice : float
        Design ice thickness [m].
    EAR : float
        Expanded blade area ratio [-].
    Z : int
        Number of blades.
    kind : {'open', 'ducted'}
    polar_class : str
        'PC1'..'PC7' (S_ice).
    icebreaker : bool
        Ship has the Icebreaker notation.
    allow_unverified : bool
        Permit the UNVERIFIED branches.

    References
    ----------
    UR I3 Rev.2, KR Ch 2 305.2 Table 2.11 (S_ice), 305.3 (F_b).
    """
    rs = _rules(rules, UR_I3)
    _check(D, omega, H_ice, EAR, Z)
    _one_of("propeller kind", kind, ("open", "ducted"))
    n = omega / TWO_PI
    s_ice_rv = rs.value("s_ice", ice_class=polar_class)
    s_ice = float(s_ice_rv)
    ex = rs.record(f"f_b_{kind}_exponents")
    statuses = [s_ice_rv.status]
    if kind == "open":
        lim_rv = rs.value("f_b_open_d_limit")
        d_lim = float(lim_rv) * H_ice ** float(ex["d_limit_h_ice"])
        lim_text = f"0.85*H_ice^1.4 = {d_lim:.4g} m"
        small = D <= d_lim
        c_rv = rs.value("f_b_open_small_coefficient" if small else "f_b_open_coefficient")
    else:
        lim_rv = rs.value("f_b_ducted_d_limit")
        d_lim = float(lim_rv) * H_ice
        lim_text = f"4*H_ice = {d_lim:.4g} m (UNVERIFIED analogy with FSICR)"
        small = D <= d_lim
        c_rv = rs.value("f_b_ducted_small_coefficient" if small else "f_b_ducted_coefficient")
    statuses += [lim_rv.status, c_rv.status]
    status = _worst_status(statuses)
    condition = f"D = {D:g} m {'<=' if small else '>'} D_limit = {lim_text}"
    if status == "UNVERIFIED" and not allow_unverified:
        raise RulesError(
            f"UR I3 Rev.2 blade force F_b for a {kind} propeller with {condition}: this branch is not "
            f"legible in the transcription (UNVERIFIED; {c_rv.clause}). Refusing to compute it; pass "
            "allow_unverified=True to use the FSICR analogy, flagged UNVERIFIED."
        )
    c = float(c_rv)
    base = c * s_ice * (n * D) ** float(ex["speed_diameter"]) * (EAR / Z) ** float(ex["area_per_blade"])
    if small:
        f_kn = base * D ** float(ex["diameter_small"])
        formula = f"{c:g}*S_ice*(n*D)^0.7*(EAR/Z)^0.3*D^2 [kN]"
    else:
        f_kn = base * H_ice ** float(ex["h_ice_large"]) * D ** float(ex["diameter_large"])
        dl = "D" if kind == "open" else "D^0.6"
        formula = f"{c:g}*S_ice*(n*D)^0.7*(EAR/Z)^0.3*H_ice^1.4*{dl} [kN]"
    notes: list[str] = []
    if icebreaker:
        fac = rs.value("f_b_icebreaker_factor")
        f_kn *= float(fac)
        formula += f" x {float(fac):g} (Icebreaker)"
    if status == "UNVERIFIED":
        notes.append("UNVERIFIED branch used on request (analogy with FSICR 2017, KR Ch 1 605.4)")
    return BladeForce(
        value=f_kn * 1e3,
        name="F_b",
        ruleset=rs.name,
        clause=c_rv.clause,
        status=status,
        branch="small" if small else "large",
        d_limit=d_lim,
        condition=condition,
        formula=formula,
        inputs={
            "D": D,
            "n_rev_per_s": n,
            "H_ice": H_ice,
            "EAR": EAR,
            "Z": int(Z),
            "kind": kind,
            "S_ice": s_ice,
            "polar_class": polar_class,
        },
        notes=tuple(notes),
    )


# --------------------------------------------------------------------------------------------------
# blade failure load


def blade_reference_stress(yield_strength: float, uts: float, rules: RuleSet | str | None = None) -> float:
    """Reference stress of the blade material, sigma_ref1 = 0.6 sigma_0.2 + 0.4 sigma_u [Pa].

    Parameters
    ----------
    yield_strength : float
        0.2 % proof stress sigma_0.2 of the blade material [Pa].
    uts : float
        Tensile strength sigma_u of the blade material [Pa].

    References
    ----------
    FSICR 2017, KR Ch 1 605.4; UR I3 Rev.2, KR Ch 2 305.3 (blade failure load).
    """
    rs = _rules(rules, FSICR)
    sy = _positive("blade yield strength sigma_0.2", yield_strength, "Pa")
    su = _positive("blade tensile strength sigma_u", uts, "Pa")
    if sy > su:
        raise RulesError(f"blade yield strength {sy:g} Pa exceeds its tensile strength {su:g} Pa")
    a = rs.number("f_ex_reference_stress_weights", term="yield")
    b = rs.number("f_ex_reference_stress_weights", term="uts")
    return a * sy + b * su


def blade_failure_load(
    D: float,
    root_radius: float,
    chord: float,
    thickness: float,
    yield_strength: float,
    uts: float,
    rules: RuleSet | str | None = None,
) -> tuple[float, dict[str, Any]]:
    """Blade failure load F_ex [N]: the load at 0.8 R that makes the blade yield at its root section.

    ::

        F_ex = 300 * c * t^2 * sigma_ref1 / (0.8 D - 2 r)      [kN; c, t, D, r in m; sigma_ref1 in MPa]
        sigma_ref1 = 0.6 sigma_0.2 + 0.4 sigma_u

    Parameters
    ----------
    D : float
        Propeller diameter [m].
    root_radius : float
        Radius r of the cylindrical root section [m] (must be below 0.4 D).
    chord, thickness : float
        Chord length c and maximum thickness t of the root section [m].
    yield_strength, uts : float
        sigma_0.2 and sigma_u of the blade material [Pa].

    Returns
    -------
    (F_ex [N], provenance) where the provenance holds the formula, clause, status and inputs.

    References
    ----------
    FSICR 2017, KR Ch 1 605.4; UR I3 Rev.2, KR Ch 2 305.3 (the UR writes the coefficient as
    0.3 * 10^3). The load is used by the shaft-line checks of FSICR 2017 606.4 (safety factor 1.0 against
    yield) and UR I3 Rev.2 306 (propeller-shaft bending, bearings).
    """
    rs = _rules(rules, FSICR)
    _positive("D (propeller diameter)", D, "m")
    r = _positive("blade root radius r", root_radius, "m")
    c = _positive("blade root chord c", chord, "m")
    t = _positive("blade root thickness t", thickness, "m")
    coeff = rs.value("f_ex_coefficient")
    lever = rs.number("f_ex_lever_factor")
    arm = lever * D - 2.0 * r
    if arm <= 0.0:
        raise RulesError(
            f"the blade root radius r = {r:g} m must be below {lever / 2:g} D = {lever / 2 * D:g} m "
            f"(F_ex has {lever:g} D - 2 r in its denominator)"
        )
    sigma_ref = blade_reference_stress(yield_strength, uts, rs)
    value_kn = float(coeff) * c * t * t * (sigma_ref / 1e6) / arm
    info = {
        "formula": "F_ex = 300*c*t^2*sigma_ref1/(0.8*D - 2*r) [kN], sigma_ref1 = 0.6*sigma_0.2 + 0.4*sigma_u",
        "clause": coeff.clause,
        "status": coeff.status,
        "rule_set": rs.name,
        "inputs": {"D": D, "r": r, "c": c, "t": t, "sigma_0.2": float(yield_strength), "sigma_u": float(uts)},
        "sigma_ref1": sigma_ref,
        "unit": "N",
    }
    return value_kn * 1e3, info
