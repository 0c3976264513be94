"""Kinematics of a Hooke's (Cardan) joint: angle map, speed ratio, tilt sensitivity, spider rates.

Convention: ``theta`` is the input-yoke angle measured from the position in which the input yoke lies
in the plane of the two shafts; ``beta`` is the joint (inclination) angle between the shaft axes,
0 <= beta < 90 deg. With s = sin(beta), c = cos(beta), s1 = sin(theta), c1 = cos(theta):

    D(theta, beta) = 1 - s^2 c1^2
    theta_out = F(theta, beta) = theta + atan2((1 - c) s1 c1, c c1^2 + s1^2)
                                                           (so that tan theta_out = tan theta / c)
    R = d theta_out / d theta = c / D                                            (speed ratio)
    G = d theta_out / d beta  = s s1 c1 / D                                      (tilt sensitivity)

The atan2 form is branch-free and smooth for unwrapped theta of any size (the second argument is
positive for |beta| < 90 deg). Spider (cross) body rates, components on (arm in input yoke, arm in
output yoke, normal to the cross):

    w1 = (s c c1 theta_dot + s1 beta_dot) / D
    w2 = s s1 theta_dot / sqrt(D)
    w3 = c theta_dot / sqrt(D)

Every function is written with numpy ufuncs only and calls no other function of this module, so it
works on scalars and arrays from Python (the solver's compiled kernel has its own lane-wise form of the
same relations in shaftcheck/solver/residual.py).

References: docs/theory.md §1–§2 (derivations); the transmission law tan(theta_out) = tan(theta)/cos(beta)
is the standard Hooke's-joint relation (e.g. Seherr-Thoss, Schmelz, Aucktor, *Universal Joints and
Driveshafts*, Springer 2006, ch. 1); the spider rates and derivatives are derived in docs/theory.md
and tested against finite differences of the spider rotation matrix (tests/test_joints.py).
"""

from __future__ import annotations

import numpy as np


def joint_D(theta, beta):
    """D = 1 - sin^2(beta) cos^2(theta) [-]. theta, beta in rad."""
    s = np.sin(beta)
    c1 = np.cos(theta)
    return 1.0 - s * s * c1 * c1


def output_angle(theta, beta):
    """Output-yoke angle theta_out = F(theta, beta) [rad], branch-free (see module docstring)."""
    c = np.cos(beta)
    s1 = np.sin(theta)
    c1 = np.cos(theta)
    return theta + np.arctan2((1.0 - c) * s1 * c1, c * c1 * c1 + s1 * s1)


def speed_ratio(theta, beta):
    """R = omega_out / omega_in = cos(beta) / D [-] at fixed beta."""
    s = np.sin(beta)
    c1 = np.cos(theta)
    return np.cos(beta) / (1.0 - s * s * c1 * c1)


def speed_ratio_dtheta(theta, beta):
    """dR/dtheta = -cos(beta) sin^2(beta) sin(2 theta) / D^2 [1/rad]."""
    s = np.sin(beta)
    c1 = np.cos(theta)
    D = 1.0 - s * s * c1 * c1
    return -np.cos(beta) * s * s * np.sin(2.0 * theta) / (D * D)


def tilt_sensitivity(theta, beta):
    """G = d theta_out / d beta = sin(beta) sin(theta) cos(theta) / D [-]."""
    s = np.sin(beta)
    c1 = np.cos(theta)
    return s * np.sin(theta) * c1 / (1.0 - s * s * c1 * c1)


def speed_ratio_dbeta(theta, beta):
    """dR/dbeta = dG/dtheta = sin(beta) (cos^2(theta) (1 + cos^2(beta)) - 1) / D^2 [1/rad]."""
    s = np.sin(beta)
    c = np.cos(beta)
    c1 = np.cos(theta)
    D = 1.0 - s * s * c1 * c1
    return s * (c1 * c1 * (1.0 + c * c) - 1.0) / (D * D)


def tilt_sensitivity_dbeta(theta, beta):
    """dG/dbeta = sin(theta) cos(theta) cos(beta) (D + 2 sin^2(beta) cos^2(theta)) / D^2 [1/rad]."""
    s = np.sin(beta)
    c = np.cos(beta)
    s1 = np.sin(theta)
    c1 = np.cos(theta)
    D = 1.0 - s * s * c1 * c1
    return s1 * c1 * c * (D + 2.0 * s * s * c1 * c1) / (D * D)


def spider_rate_coefficients(theta, beta):
    """Coefficients of the spider body rates: w_k = a_k * theta_dot + b_k * beta_dot.

    Returns (a1, b1, a2, b2, a3, b3) [-]; see the module docstring for the formulas.
    """
    s = np.sin(beta)
    c = np.cos(beta)
    s1 = np.sin(theta)
    c1 = np.cos(theta)
    D = 1.0 - s * s * c1 * c1
    rD = np.sqrt(D)
    a1 = s * c * c1 / D
    b1 = s1 / D
    a2 = s * s1 / rD
    b2 = 0.0 * theta
    a3 = c / rD
    b3 = 0.0 * theta
    return a1, b1, a2, b2, a3, b3


def spider_rate_coefficient_derivatives(theta, beta):
    """Partial derivatives of the spider-rate coefficients with respect to theta and beta.

    Returns (da1_dth, da1_db, db1_dth, db1_db, da2_dth, da2_db, da3_dth, da3_db) [1/rad]
    (b2 = b3 = 0 identically). Derived from the rates of docs/theory.md §2.4; tested against finite
    differences.
    """
    s = np.sin(beta)
    c = np.cos(beta)
    s1 = np.sin(theta)
    c1 = np.cos(theta)
    D = 1.0 - s * s * c1 * c1
    D_th = 2.0 * s * s * c1 * s1
    D_b = -2.0 * s * c * c1 * c1
    D2 = D * D
    rD = np.sqrt(D)
    D32 = D * rD
    da1_dth = -s * c * (s1 * D + c1 * D_th) / D2
    da1_db = c1 * ((c * c - s * s) * D - s * c * D_b) / D2
    db1_dth = (c1 * D - s1 * D_th) / D2
    db1_db = -s1 * D_b / D2
    da2_dth = s * (c1 / rD - 0.5 * s1 * D_th / D32)
    da2_db = c * s1 / rD - 0.5 * s * s1 * D_b / D32
    da3_dth = -0.5 * c * D_th / D32
    da3_db = -s / rD - 0.5 * c * D_b / D32
    return da1_dth, da1_db, db1_dth, db1_db, da2_dth, da2_db, da3_dth, da3_db


def spider_inertia_fixed_beta(theta, beta, I1, I2, I3):
    """Equivalent spider inertia on the input shaft at fixed beta, J_s(theta) [kg*m^2].

    J_s = I1 a1^2 + I2 a2^2 + I3 a3^2 with the coefficients of ``spider_rate_coefficients``.
    """
    a1, _, a2, _, a3, _ = spider_rate_coefficients(theta, beta)
    return I1 * a1 * a1 + I2 * a2 * a2 + I3 * a3 * a3


def cardan_error_max(beta):
    """Largest angle error of one joint, max |theta_out - theta| = atan((1 - cos b)/(2 sqrt(cos b))) [rad]."""
    c = np.cos(beta)
    return np.arctan((1.0 - c) / (2.0 * np.sqrt(c)))


def fluctuation_rate(beta):
    """Speed fluctuation U = (w_max - w_min)/w_in = 1/cos(beta) - cos(beta) = sin(beta) tan(beta) [-].

    Dimensionless."""
    return np.sin(beta) * np.tan(beta)


def second_order_amplitude(beta):
    """Amplitude of the 2nd-order term of R: 2 tan^2(beta/2) [-] (R = 1 + 2 sum r^n cos 2n theta)."""
    t = np.tan(0.5 * beta)
    return 2.0 * t * t


def secondary_moment_in_plane(T_in, theta, beta):
    """In-plane secondary moment on the driven shaft (about the normal to the shafts' plane) [N*m].

    Q_beta = T_out * G = 0.5 * T_in * tan(beta) * sin(2 theta) for a massless, frictionless cross.
    It is the generalized force on beta that the Lagrangian produces by itself; never add it twice.
    """
    return 0.5 * T_in * np.tan(beta) * np.sin(2.0 * theta)


def offset_output_angle(theta, beta, psi):
    """Output angle of a joint whose input yoke sits at ``psi`` from the reference [rad]:
    F(theta + psi, beta) - psi."""
    return output_angle(theta + psi, beta) - psi


def joint_terms(theta, beta):
    """All joint-map quantities the solver needs, from one evaluation of the trigonometric terms.

    Returns (F, R, dR/dtheta, G, dR/dbeta, dG/dbeta), identical to ``output_angle``,
    ``speed_ratio``, ``speed_ratio_dtheta``, ``tilt_sensitivity``, ``speed_ratio_dbeta`` and
    ``tilt_sensitivity_dbeta`` (tests/test_joints.py checks the identity).
    """
    s = np.sin(beta)
    c = np.cos(beta)
    s1 = np.sin(theta)
    c1 = np.cos(theta)
    ss = s * s
    cc1 = c1 * c1
    D = 1.0 - ss * cc1
    D2 = D * D
    F = theta + np.arctan2((1.0 - c) * s1 * c1, c * cc1 + s1 * s1)
    R = c / D
    Rt = -c * ss * 2.0 * s1 * c1 / D2
    G = s * s1 * c1 / D
    Rb = s * (cc1 * (1.0 + c * c) - 1.0) / D2
    Gb = s1 * c1 * c * (D + 2.0 * ss * cc1) / D2
    return F, R, Rt, G, Rb, Gb


def spider_terms(theta, beta):
    """Spider-rate coefficients and their derivatives from one evaluation of the trigonometric terms.

    Returns the 6 values of ``spider_rate_coefficients`` followed by the 8 of
    ``spider_rate_coefficient_derivatives`` (identical; tested)."""
    s = np.sin(beta)
    c = np.cos(beta)
    s1 = np.sin(theta)
    c1 = np.cos(theta)
    D = 1.0 - s * s * c1 * c1
    rD = np.sqrt(D)
    D2 = D * D
    D32 = D * rD
    D_th = 2.0 * s * s * c1 * s1
    D_b = -2.0 * s * c * c1 * c1
    a1 = s * c * c1 / D
    b1 = s1 / D
    a2 = s * s1 / rD
    a3 = c / rD
    da1_dth = -s * c * (s1 * D + c1 * D_th) / D2
    da1_db = c1 * ((c * c - s * s) * D - s * c * D_b) / D2
    db1_dth = (c1 * D - s1 * D_th) / D2
    db1_db = -s1 * D_b / D2
    da2_dth = s * (c1 / rD - 0.5 * s1 * D_th / D32)
    da2_db = c * s1 / rD - 0.5 * s * s1 * D_b / D32
    da3_dth = -0.5 * c * D_th / D32
    da3_db = -s / rD - 0.5 * c * D_b / D32
    zero = 0.0 * theta
    return (a1, b1, a2, zero, a3, zero, da1_dth, da1_db, db1_dth, db1_db, da2_dth, da2_db, da3_dth, da3_db)
