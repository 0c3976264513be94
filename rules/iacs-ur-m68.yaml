# IACS UR M68 "Dimensions of propulsion shafts and their permissible torsional vibration stresses" —
# the numbers shaftcheck uses for the normal-operation (non-ice) torsional vibration and diameter checks.
#
# Format and status legend: rules/README.md.  Only the scope page of M68 itself was read; the values come
# from the Korean Register rules, whose Pt 5 Ch 4 202 limits and Pt 5 Ch 3 203-205 diameters are the M68
# formulas in KR notation. Clause numbers are KR's; the M68 paragraph numbers were not read.
# M68 explicitly excludes "additional strengthening for shafts in ships classed for navigation in ice":
# the ice checks are in fsicr-2017 / iacs-ur-i3-rev2; M68 covers the steady vibratory stress.

schema: 1
name: iacs-ur-m68
title: "IACS UR M68 — propulsion shaft dimensions and permissible torsional vibration stresses"
document: "IACS Unified Requirement M68 'Dimensions of propulsion shafts and their permissible torsional vibration stresses'"
edition: "revision not identified (only the scope page was read); values as transcribed by KR Rules RA-05-E 2025"
source: >-
  KR Rules for the Classification of Steel Ships RA-05-E (2025), Pt 5 Ch 4 "Torsional vibration of
  shaftings" (202 shaft limits, Table 5.4.1, guidance 202.4) and Pt 5 Ch 3 "Propulsion shafting and
  power transmission systems" (202.3, 203-205 minimum diameters). Read as the markdown copy in GitHub
  kimghw/KR_RULES_ENG at commit 403b792de68871e98f1f1d9297484113356e6cde. The stress basis (half-range
  amplitude, nominal plain-section stress) is stated in LR Naval Ship Rules Vol 2 Pt 5 Ch 1 3.1.2-3.1.3.
clause_numbering: >-
  "KR 5-4 202.1(1)" = KR RA-05-E Pt 5 Ch 4 paragraph 202.1(1); "KR 5-3 203" = Pt 5 Ch 3 paragraph 203.
  The M68 paragraph numbers were not read.
notes:
  - >-
    Scope: intermediate and propeller shafts of traditional straight forged design driven by diesel
    engines, turbines or electric motors. Excluded: ice strengthening, gearing shafts, motor/generator
    and turbine rotor shafts, crankshafts (UR M53), shafts exposed unprotected to sea water.
  - >-
    Stresses are half-range amplitudes of the alternating torsional stress (synthesis of all orders,
    superimposed on the mean torque), nominal in the plain section, stress raisers neglected.

entries:
  c_k:
    description: "Stress-concentration factor C_K per shaft design feature (M68 table)"
    clause: "KR 5-4 Table 5.4.1 (with 202.1(1))"
    status: VERIFIED
    unit: "-"
    keys: [location]
    value:
      intermediate_integral_flange: 1.0
      intermediate_shrink_fit_coupling: 1.0
      intermediate_keyway_tapered: 0.60
      intermediate_keyway_cylindrical: 0.45
      intermediate_radial_hole: 0.50
      intermediate_longitudinal_slot: 0.30
      thrust_collar: 0.85
      thrust_roller_bearing: 0.85
      propeller_shaft: 0.55
      stern_tube_shaft: 0.80
    note: >-
      Propeller shaft 0.55 between the forward edge of the aftmost bearing and the forward face of the
      propeller boss/flange, over at least 2.5 d_s. Shrink fit 1.0 is the plain section (1-2 % larger
      diameter when near the limits). Radial hole d <= 0.3 d. Slot: l/d_o < 0.8, d_i/d_o < 0.7, e/d_o > 0.15.

  c_d:
    description: "Size factor C_D = a + b*d^c (d = shaft diameter in mm)"
    clause: "KR 5-4 202.1(1)"
    status: VERIFIED
    fields: [a, b, c]
    units: ["-", "-", "-"]
    value: [0.35, 0.93, -0.2]

  tau_c_strength:
    description: "Material term of tau_C: (sigma_B + offset)/divisor  [N/mm^2]"
    clause: "KR 5-4 202.1(1)"
    status: VERIFIED
    fields: [offset, divisor]
    units: [MPa, "-"]
    value: [160.0, 18.0]

  tau_c_low_speed:
    description: "tau_C speed term for lambda < lambda_knee: (a - b*lambda^2)"
    clause: "KR 5-4 202.1(1)"
    status: VERIFIED
    fields: [a, b]
    units: ["-", "-"]
    value: [3.0, 2.0]
    formula: "tau_C = +-(sigma_B + 160)/18*C_K*C_D*(3 - 2*lambda^2)   [N/mm^2], lambda = n/n_MCR"
    note: "KR prints the range as 0 <= lambda <= 0.9; M68 as lambda < 0.9. The branches meet at 0.9."

  tau_c_high_speed:
    description: "tau_C speed term for lambda_knee <= lambda <= lambda_max"
    clause: "KR 5-4 202.1(1)"
    status: VERIFIED
    unit: "-"
    value: 1.38
    formula: "tau_C = +-1.38*(sigma_B + 160)/18*C_K*C_D   [N/mm^2]"
    note: "DERIVED: 3 - 2*0.9^2 = 1.38, so tau_C is continuous at lambda = 0.9."

  tau_c_lambda_range:
    description: "Speed-ratio limits of the tau_C formula"
    clause: "KR 5-4 202.1(1)"
    status: VERIFIED
    unit: "x n_MCR"
    keys: [limit]
    value: {knee: 0.9, max: 1.05}

  tau_t_factor:
    description: "Transient (rapid passage) limit tau_T = factor * tau_C / sqrt(C_K)"
    clause: "KR 5-4 202.1 (transient operation)"
    status: VERIFIED
    unit: "-"
    value: 1.7

  tau_t_lambda_max:
    description: "tau_T applies to barred speed ranges below this speed ratio"
    clause: "KR 5-4 202.1 (transient operation)"
    status: VERIFIED
    unit: "x n_MCR"
    value: 0.8

  sigma_b_cap:
    description: "Upper limit of sigma_B (UTS) used in the tau_C formula"
    clause: "KR 5-4 202.1(1)"
    status: VERIFIED
    unit: MPa
    keys: [section, material]
    value:
      intermediate: {carbon: 600.0, alloy: 800.0}
      thrust: {carbon: 600.0, alloy: 800.0}
      propeller: {carbon: 600.0, alloy: 600.0}
      stern_tube: {carbon: 600.0, alloy: 600.0}
    note: "800 for low-alloy intermediate and thrust shafts applies unless specially approved."

  min_uts:
    description: "Specified minimum UTS of shaft material"
    clause: "KR 5-3 202.3"
    status: VERIFIED
    unit: MPa
    keys: [duty]
    value: {near_transient_limit: 500.0, normal: 400.0}
    note: "500 where vibratory stresses may come close to the transient limit tau_T, otherwise 400."

  diameter_constants:
    description: "Constants of the minimum diameter formula d = F*k*cbrt((P/n)*A/(T + B))"
    clause: "KR 5-3 203-205"
    status: VERIFIED
    fields: [A, B]
    units: ["-", MPa]
    value: [560.0, 160.0]
    formula: >-
      intermediate/thrust: d0 = F*K1*cbrt((P/n)*560/(T + 160)); propeller/stern tube:
      d_p = 100*K2*cbrt((P/n)*560/(T + 160))   [mm; P in kW, n in rpm, T in MPa]

  diameter_factor_f:
    description: "Factor F of the intermediate/thrust shaft diameter formula"
    clause: "KR 5-3 203-205 (intermediate and thrust shafts)"
    status: VERIFIED
    unit: "-"
    keys: [installation]
    value: {turbine: 95.0, diesel_slip_coupling: 95.0, electric: 95.0, diesel_other: 100.0}

  diameter_factor_propeller:
    description: "Factor of the propeller/stern-tube shaft diameter formula (in place of F)"
    clause: "KR 5-3 203-205 (propeller and stern-tube shafts)"
    status: VERIFIED
    unit: "-"
    value: 100.0

  k1:
    description: "Design-feature factor K1 of intermediate and thrust shafts"
    clause: "KR 5-3 203-205 (intermediate and thrust shafts)"
    status: VERIFIED
    unit: "-"
    keys: [feature]
    value:
      integral_flange: 1.00
      shrink_fit_flange: 1.00
      keyway: 1.10
      radial_hole: 1.10
      longitudinal_slot: 1.20
      thrust_collar: 1.10
      thrust_roller_bearing: 1.10

  k2:
    description: "Design-feature factor K2 of propeller and stern-tube shafts"
    clause: "KR 5-3 203-205 (propeller and stern-tube shafts)"
    status: VERIFIED
    unit: "-"
    keys: [portion]
    value:
      portion1_keyed: 1.26
      portion1_keyless_shrink_fit: 1.22
      portion1_flange_mounted: 1.22
      portion2: 1.15
    note: >-
      Portion 1 runs from the forward face of the hub/flange to the forward edge of the aftmost bearing,
      or over 2.5 d_p (4.0 d_p if water-lubricated), whichever is greater; flange-mounted requires a
      fillet >= 0.125 d_p. Portion 2 runs forward to the fore end of the forward stern-tube seal. K2
      assumes approved corrosion protection.

  uts_cap_diameter:
    description: "Upper limit of the UTS T used in the minimum diameter formula"
    clause: "KR 5-3 203-205"
    status: VERIFIED
    unit: MPa
    keys: [section, material]
    value:
      intermediate: {carbon: 760.0, alloy: 800.0}
      thrust: {carbon: 760.0, alloy: 800.0}
      propeller: {carbon: 600.0, alloy: 600.0}
      stern_tube: {carbon: 600.0, alloy: 600.0}
    note: "Intermediate/thrust caps apply unless specially approved."

  hollow_shaft:
    description: "Hollow shaft factor K_h = cbrt(1/(1 - R^4)), R = d_i/d_o"
    clause: "KR 5-3 205"
    status: VERIFIED
    unit: "-"
    value: "cbrt(1/(1 - R^4))"

  hollow_shaft_relief:
    description: "K_h = 1 when R = d_i/d_o <= this limit (KR relief)"
    clause: "KR 5-3 205"
    status: VERIFIED
    unit: "-"
    value: 0.4
    note: "Stated by KR; whether M68 itself contains this relief is UNVERIFIED. shaftcheck applies it only on request."

  barred_range:
    description: "Barred speed range around a critical n_c: a*n_c/(b - lambda_c) <= n <= (b - lambda_c)*n_c/a"
    clause: "KR 5-4 206"
    status: VERIFIED (garbled)
    fields: [a, b]
    units: ["-", "-"]
    value: [16.0, 18.0]
    note: "Reconstructed from a garbled line; lambda_c = n_c/n_MCR. For CP propellers check full and zero pitch."

# ------------------------------------------------------------------------------------------------
# The requirement of UR M68 that shaftcheck checks beside the ice-class rules (format: rules/README.md,
# "Requirements"). The transient limit tau_t applies to a barred speed range, which the input format
# does not declare; it is not listed.
requirements:
  - id: m68-continuous
    title: "Propulsion shafts: steady vibratory stress tau_v <= tau_C(lambda) over the speed range"
    clause: "KR 5-4 202.1(1)"
    status: VERIFIED
    applies_to: shaft
    sections: [intermediate, thrust, propeller, stern_tube]
    checks: [m68-tau-c]
    inputs: [d, material.uts]
    inconclusive_pass: >-
      no propeller blade-rate excitation is given (propeller.harmonics), so tau_v holds the Cardan-joint
      and prime-mover orders only; a failure is conclusive, a pass is not
    settled_by: [propeller.harmonics]
