# Polar Supply -- IACS UR I3 Rev.2, Polar Class PC5, electric direct drive, ducted fixed-pitch propeller.
#
# A Polar Class offshore supply vessel: a permanent-magnet propulsion motor (3.6 MW at 150 rpm) drives a
# ducted propeller directly through a straight shaft line (motor shaft, thrust shaft, intermediate shaft,
# propeller shaft). No Cardan joint: at this torque (229 kN*m rated, several hundred kN*m of ice torque) a
# straight, rigidly coupled line is what such a plant uses, and the joint cases are covered by
# polar_tug.yaml. This example exercises the Polar-Class path instead: UR I3 Rev.2 constants, a ducted
# propeller, the large-diameter Q_max branch, global modal damping and a line without a blade-order
# resonance in the operating range. Illustrative design data, chosen as stated:
#
#   * Propeller: D 4.0 m, hub 1.2 m, P0.7 3.2 m, Z = 4, in a nozzle. UR I3 Rev.2 305.6 (docs/rules.md):
#     PC5 H_ice = 2.0 m, D_limit = 1.8 * H_ice = 3.6 m <= D, so the large-D branch applies with
#     k_ducted = 10.4 (PC1-PC5) and n = the MCR bollard speed 141 rpm = 2.35 rev/s (given below):
#       Q_max = 1.9 * 10.4 * (1 - 1.2/4.0) * 2.0^1.1 * (3.2/4.0)^0.16 * (2.35*4.0)^0.17 * 4.0^1.9 = 583.3 kN*m
#     (with n = n_n = 2.5 rev/s, the rule's default for an electric FP drive, it is 589.4 kN*m, the worked
#     number E3 of docs/rules.md, Verification). J = 5200 kg*m^2 plus 25 % entrained water.
#   * Motor: rated torque 3.6 MW / 15.71 rad/s = 229.2 kN*m, overload 1.2 x rated = 275 kN*m up to 150 rpm,
#     then 4.32 MW / omega. Rotor J = 4500 kg*m^2. Drive speed loop: PI, 1 Hz bandwidth, damping ratio 0.7
#     on the total inertia 11703 kg*m^2: kp = 2*0.7*(2*pi*1 Hz)*11703 = 1.03e5 N*m*s/rad,
#     ki = (2*pi*1 Hz)^2*11703 = 4.62e5 N*m/rad.
#   * Bollard: 141 rpm, assuming the bollard torque coefficient 20 % above free running (ducted propeller)
#     and the motor limited to rated power: (n_b/150)^3 = 1/1.2.
#   * Shafts (G 80 GPa, 7850 kg/m^3): motor shaft 420 mm x 1.5 m and propeller shaft 480 mm x 8.0 m in alloy
#     steel (uts 800 MPa, yield 600 MPa), thrust and intermediate shafts 400 mm (1.6 m, 6.5 m) in forged carbon
#     steel (uts 600 MPa, yield 350 MPa). The propeller shaft is governed by the blade failure load:
#     F_ex = 300 * 1.05 * 0.19^2 * (0.6*245 + 0.4*590) / (0.8*4.0 - 2*0.7) = 2420 kN and the UR I3 Rev.2 306
#     bending diameter 160 * (F_ex * D / sigma_0.2)^(1/3) = 404 mm < 480 mm.
#   * Damping: 2 % modal damping on every elastic mode (no elastic coupling in the line).
#
# Natural frequencies (lumped chain, undamped, shaft inertia half to each end), computed with numpy:
#     f = 0, 11.86, 80.80, 126.8, 298.3 Hz
#   inertias 4518.0 | 93.8 | 159.9 | 267.8 | 6663.6 kg*m^2; springs 162.9, 125.7, 30.93, 52.12 MN*m/rad.
# Campbell: blade order 4 crosses the first mode at 178 rpm, above the operating range 45-150 rpm and
# outside +-20 % of the bollard speed (113-169 rpm), so UR I3 Rev.2 305.6(4) would allow the non-resonant
# estimate; the time-domain scan is still run. Blade order 8 crosses the first mode at 89 rpm, inside the range.
schema: 1

vessel:
  name: Polar Supply
  ice_class: PC5
  rules: iacs-ur-i3-rev2
  notation: "PC5"
  project: shaftcheck example
  revision: A

propeller:
  diameter: 4.0 m
  hub_diameter: 1.2 m
  blades: 4
  pitch_07: 3.2 m
  expanded_area_ratio: 0.60
  kind: ducted
  pitch: fixed
  node: propeller
  entrained_water: 1300 kg*m^2
  bollard_speed: 141 rpm
  torque_at_rated: 229.2 kN*m
  blade_root:
    radius: 0.70 m
    chord: 1.05 m
    thickness: 0.19 m
    uts: 590 MPa
    yield: 245 MPa

prime_mover:
  kind: electric_motor
  rated_power: 3600 kW
  rated_speed: 150 rpm
  node: motor rotor
  max_torque: 275 kN*m
  torque_curve:
    - [0 rpm, 275 kN*m]
    - [150 rpm, 275 kN*m]
    - [157.5 rpm, 261.9 kN*m]
    - [165 rpm, 250.0 kN*m]
    - [180 rpm, 229.2 kN*m]
  control: {mode: speed, kp: 1.03e5 N*m*s/rad, ki: 4.62e5 N*m/rad}

line:
  - inertia: {name: motor rotor, J: 4500 kg*m^2}
  - shaft:
      name: motor shaft
      length: 1.5 m
      d: 420 mm
      material: {uts: 800 MPa, yield: 600 MPa, kind: alloy}
      section: other
  - inertia: {name: flange coupling, J: 60 kg*m^2}
  - shaft:
      name: thrust shaft
      length: 1.6 m
      d: 400 mm
      material: {uts: 600 MPa, yield: 350 MPa}
      section: thrust
      ck: 0.85
  - inertia: {name: thrust collar, J: 80 kg*m^2}
  - shaft:
      name: intermediate shaft
      length: 6.5 m
      d: 400 mm
      material: {uts: 600 MPa, yield: 350 MPa}
      section: intermediate
      ck: 1.0
  - inertia: {name: intermediate flange, J: 40 kg*m^2}
  - shaft:
      name: propeller shaft
      length: 8.0 m
      d: 480 mm
      material: {uts: 800 MPa, yield: 600 MPa, kind: alloy}
      section: propeller
      ck: 0.55
  - inertia: {name: propeller, J: 5200 kg*m^2}

damping:
  modal: {zeta: 0.02}

operation:
  speed_min: 45 rpm
  speed_max: 150 rpm
  bollard_speed: 141 rpm
  reference: propeller

analysis:
  cases: all
  speeds: {from: 45 rpm, to: 105 %, step: 5 rpm}
  phase_step: 1 deg
  dt: auto
