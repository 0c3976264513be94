"""Verification of the Cardan-joint kinematics (shaftcheck.model.joints), cases V2-V6.

Expected values come from closed forms, from the table of docs/theory.md §2.3
(printed to 4-7 significant digits, so compared to half a unit of the last printed digit), and
from an independent vector construction of the joint written here: the spider arms are unit
vectors, arm 1 in the input yoke, arm 2 perpendicular to arm 1 and to the output shaft axis
(docs/theory.md §2.1/§2.5/§2.6). Nothing here uses the formulas under test to build the reference.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

from shaftcheck.model import joints as jk

Y = np.array([0.0, 1.0, 0.0])
DEG = math.pi / 180.0


# ---- independent vector construction --------------------------------------------------------------


def axis(alpha: float) -> np.ndarray:
    """Unit shaft axis tilted by alpha in the x-z plane (the plane of the shafts)."""
    return np.array([math.sin(alpha), 0.0, math.cos(alpha)])


def xref(alpha: float) -> np.ndarray:
    """In-plane reference direction of a shaft with axis(alpha) (x_ref, y, axis right-handed)."""
    return np.array([math.cos(alpha), 0.0, -math.sin(alpha)])


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def yoke_angle(w: np.ndarray, alpha: float) -> float:
    """Angle of a direction w (perpendicular to axis(alpha)) in that shaft's frame."""
    return math.atan2(float(w @ Y), float(w @ xref(alpha)))


def spider_frame(theta: float, beta: float) -> np.ndarray:
    """Columns: arm in the input yoke, arm in the output yoke, normal to the cross."""
    u = math.cos(theta) * xref(0.0) + math.sin(theta) * Y
    v = unit(np.cross(axis(beta), u))
    return np.column_stack([u, v, np.cross(u, v)])


def double_cardan_vectors(theta1: float, beta_a: float, beta_b: float, phi: float, arrangement: str) -> float:
    """Output angle of two joints in one plane, by vectors.

    phi: the yoke of the second joint on the intermediate shaft is turned by -phi (against the
    positive sense of rotation) from the yoke of the first joint on that shaft; Z: the second
    bend undoes the first; W: it continues it. The output angle is zeroed by the same
    construction at beta = 0 so that no convention of the code under test enters.
    """

    def raw(t1: float, ba: float, bb: float) -> float:
        a, b = 0.0, ba
        c = ba - bb if arrangement == "Z" else ba + bb
        u = math.cos(t1) * xref(a) + math.sin(t1) * Y
        v = unit(np.cross(axis(b), u))
        u_b = math.cos(phi) * v - math.sin(phi) * np.cross(axis(b), v)
        w = unit(np.cross(axis(c), u_b))
        return yoke_angle(w, c)

    d = raw(theta1, beta_a, beta_b) - raw(0.0, 0.0, 0.0) - theta1
    return theta1 + (d + math.pi) % (2 * math.pi) - math.pi


def max_abs(f, lo: float = 0.0, hi: float = math.pi) -> float:
    """max |f| on [lo, hi]: dense grid, then a bounded refinement around the best point."""
    t = np.linspace(lo, hi, 4001)
    vals = np.abs([f(x) for x in t])
    k = int(np.argmax(vals))
    a, b = t[max(k - 1, 0)], t[min(k + 1, len(t) - 1)]
    res = minimize_scalar(lambda x: -abs(f(x)), bounds=(a, b), method="bounded", options={"xatol": 1e-12})
    return max(float(vals[k]), -float(res.fun))


# ---- V2: kinematics table and the transmission identity ------------------------------------------

# docs/theory.md §2.3 table: beta, 1/cos (max R), cos (min R), U, 2r, 2r^2, cardan error max [deg]
TABLE = [
    (3.0, 1.001372, 0.998630, 2.742811e-3, 1.371405e-3, 9.404e-7, 0.039288),
    (5.0, 1.003820, 0.996195, 7.625139e-3, 3.812556e-3, 7.268e-6, 0.109222),
    (8.0, 1.009828, 0.990268, 1.955950e-2, 9.779518e-3, 4.782e-5, 0.280164),
]


def half_unit(x: float, digits: int) -> float:
    """Half a unit of the last of ``digits`` significant digits of x (the table's rounding)."""
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(x))) - digits + 1)


@pytest.mark.parametrize("row", TABLE, ids=lambda r: f"{r[0]:g}deg")
def test_v2_kinematics_table(row):
    beta_deg, rmax, rmin, U, r2, r4, err = row
    b = beta_deg * DEG
    theta = np.linspace(0.0, 2.0 * np.pi, 20001)
    R = jk.speed_ratio(theta, b)
    # extrema of R on a fine grid (it contains theta = 0 and 90 deg, where they sit), vs the table
    assert abs(R.max() - rmax) <= half_unit(rmax, 7)
    assert abs(R.min() - rmin) <= half_unit(rmin, 6)
    # closed forms 1/cos(b), cos(b) to round-off
    assert R.max() == pytest.approx(1.0 / math.cos(b), rel=1e-12)
    assert R.min() == pytest.approx(math.cos(b), rel=1e-12)
    # U = (R_max - R_min) and the table
    assert jk.fluctuation_rate(b) == pytest.approx(R.max() - R.min(), rel=1e-9)
    assert abs(jk.fluctuation_rate(b) - U) <= half_unit(U, 7)
    # Fourier amplitudes of R (orders 2, 4 in theta) by FFT vs 2r, 2r^2 (R = 1 + 2 sum r^n cos 2n theta)
    n = 256
    spec = np.fft.rfft(jk.speed_ratio(2 * np.pi * np.arange(n) / n, b)) / n
    amp2, amp4 = 2 * abs(spec[2]), 2 * abs(spec[4])
    r = math.tan(b / 2) ** 2
    assert amp2 == pytest.approx(jk.second_order_amplitude(b), rel=1e-10)
    assert amp2 == pytest.approx(2 * r, rel=1e-10)
    assert amp4 == pytest.approx(2 * r * r, rel=1e-9)
    assert abs(jk.second_order_amplitude(b) - r2) <= half_unit(r2, 7)
    assert abs(2 * r * r - r4) <= half_unit(r4, 4)
    assert abs(spec[0].real - 1.0) < 1e-14  # the mean speed ratio is exactly 1
    # cardan error: numerical maximum of |F - theta| vs the closed form and the table
    num = max_abs(lambda t: float(jk.output_angle(t, b)) - t)
    assert num == pytest.approx(jk.cardan_error_max(b), rel=1e-9)
    assert abs(math.degrees(jk.cardan_error_max(b)) - err) <= 5e-7  # printed with 6 decimals


def test_v2_transmission_identity():
    # sin(t2) cos(b) cos(t1) = cos(t2) sin(t1), i.e. tan t2 = tan t1 / cos b, for unwrapped angles
    rng = np.random.default_rng(1)
    t1 = rng.uniform(-50.0, 50.0, 2000)
    b = rng.uniform(0.0, 44.0 * DEG, 2000)
    t2 = jk.output_angle(t1, b)
    lhs = np.sin(t2) * np.cos(b) * np.cos(t1)
    rhs = np.cos(t2) * np.sin(t1)
    assert np.max(np.abs(lhs - rhs)) < 1e-12
    # branch-free: the output stays within the cardan error of the input (no jumps of pi)
    assert np.max(np.abs(t2 - t1)) <= np.max(jk.cardan_error_max(b)) + 1e-12


def test_v2_output_angle_matches_vector_construction():
    # single joint: output-yoke angle from the vector construction (arm 2 = axis2 x arm 1) minus 90 deg
    for b in (3 * DEG, 8 * DEG, 30 * DEG):
        for t in np.linspace(-3.0, 9.0, 37):
            v = unit(np.cross(axis(b), math.cos(t) * xref(0.0) + math.sin(t) * Y))
            ref = yoke_angle(v, b) - math.pi / 2
            d = (float(jk.output_angle(t, b)) - ref + math.pi) % (2 * math.pi) - math.pi
            assert abs(d) < 1e-12


# ---- V3: power balance ------------------------------------------------------------------------------


def test_v3_power_balance():
    # massless cross: the moment through it is m * e3 (e3 normal to the cross); T1 = m e3.z, T2 = m e3.n2.
    # Power balance T1 w1 = T2 w2 with w2 = R w1, and T2/T1 = D / cos(beta) in [cos b, 1/cos b].
    rng = np.random.default_rng(2)
    for _ in range(200):
        t = rng.uniform(-10, 10)
        b = rng.uniform(0.1 * DEG, 40 * DEG)
        T1, w1 = rng.uniform(1e3, 1e6), rng.uniform(1, 100)
        e3 = spider_frame(t, b)[:, 2]
        m = T1 / float(e3 @ axis(0.0))
        T2 = m * float(e3 @ axis(b))
        w2 = float(jk.speed_ratio(t, b)) * w1
        assert T1 * w1 == pytest.approx(T2 * w2, rel=1e-12)
        assert T2 / T1 == pytest.approx(float(jk.joint_D(t, b)) / math.cos(b), rel=1e-12)
        assert math.cos(b) - 1e-12 <= T2 / T1 <= 1.0 / math.cos(b) + 1e-12


# ---- V4: secondary moments ---------------------------------------------------------------------------


def test_v4_secondary_moments():
    rng = np.random.default_rng(3)
    for _ in range(200):
        t = rng.uniform(-10, 10)
        b = rng.uniform(0.1 * DEG, 40 * DEG)
        T1 = rng.uniform(1e3, 1e6)
        e3 = spider_frame(t, b)[:, 2]
        m = T1 / float(e3 @ axis(0.0))
        M = m * e3  # moment vector through the cross (on the driving side)
        z = axis(0.0)
        M_perp = M - (M @ z) * z
        # |M_sec,1| = T1 tan(b) |sin t1|, perpendicular to the input yoke
        assert np.linalg.norm(M_perp) == pytest.approx(
            T1 * math.tan(b) * abs(math.sin(t)), rel=1e-9, abs=1e-9
        )
        yoke = spider_frame(t, b)[:, 0]
        assert abs(M_perp @ yoke) <= 1e-9 * T1
        # in-plane component (about the normal to the shafts' plane) = -0.5 T1 tan b sin 2t on the driving
        # shaft; on the driven shaft it is the generalized force on beta, T2 * G
        in_plane = -float(M @ Y)
        assert in_plane == pytest.approx(
            float(jk.secondary_moment_in_plane(T1, t, b)), rel=1e-9, abs=1e-9 * T1
        )
        T2 = T1 / float(jk.speed_ratio(t, b))
        assert T2 * float(jk.tilt_sensitivity(t, b)) == pytest.approx(in_plane, rel=1e-9, abs=1e-9 * T1)


def test_v4_generalized_force_is_minus_dV_dbeta():
    # V = 0.5 k (phi - F(t, b))^2 on the driven side: -dV/dbeta = T2 G (finite difference, h = 1e-6)
    k, phi, t, b = 3e6, 0.37, 0.81, 6 * DEG
    V = lambda bb: 0.5 * k * (phi - float(jk.output_angle(t, bb))) ** 2  # noqa: E731
    h = 1e-6
    dV = (V(b + h) - V(b - h)) / (2 * h)
    T2 = k * (phi - float(jk.output_angle(t, b)))
    assert -dV == pytest.approx(T2 * float(jk.tilt_sensitivity(t, b)), rel=1e-7)


# ---- V5: double Cardan with the psi convention of shaftline.py ---------------------------------------


def model_double(t1, beta_a, beta_b, psi):
    """theta3 by the model's convention: first joint psi = 0, second F(theta + psi) - psi."""
    return jk.offset_output_angle(jk.output_angle(t1, beta_a), beta_b, psi)


@pytest.mark.parametrize("arrangement", ["Z", "W"])
def test_v5_in_phase_equal_angles_is_homokinetic(arrangement):
    b = 8 * DEG
    t = np.linspace(-7.0, 7.0, 301)
    th3 = model_double(t, b, b, math.pi / 2)  # in phase: yoke angle 0 -> psi = 90 deg
    assert np.max(np.abs(th3 - t)) < 1e-12
    vec = np.array([double_cardan_vectors(x, b, b, 0.0, arrangement) for x in t])
    assert np.max(np.abs(vec - t)) < 1e-12


@pytest.mark.parametrize("arrangement", ["Z", "W"])
def test_v5_crossed(arrangement):
    b = 8 * DEG
    t = np.linspace(-4.0, 4.0, 201)
    th3 = model_double(t, b, b, 0.0)  # crossed: yoke angle 90 deg -> psi = 0
    # tan t3 = tan t1 / cos^2 b (docs/theory.md §2.6)
    assert np.max(np.abs(np.sin(th3) * math.cos(b) ** 2 * np.cos(t) - np.cos(th3) * np.sin(t))) < 1e-12
    vec = np.array([double_cardan_vectors(x, b, b, math.pi / 2, arrangement) for x in t])
    assert np.max(np.abs(vec - th3)) < 1e-12
    err = max_abs(lambda x: float(model_double(x, b, b, 0.0)) - x)
    assert math.degrees(err) == pytest.approx(0.5603, abs=1e-4)  # docs/theory.md §2.6


@pytest.mark.parametrize("arrangement", ["Z", "W"])
def test_v5_unequal_angles_in_phase(arrangement):
    ba, bb = 8 * DEG, 5 * DEG
    err = max_abs(lambda x: float(model_double(x, ba, bb, math.pi / 2)) - x)
    assert math.degrees(err) == pytest.approx(0.1709, abs=1e-4)  # docs/theory.md §2.6
    # equals one joint with cos(b_eq) = cos(b1)/cos(b2)
    b_eq = math.acos(math.cos(ba) / math.cos(bb))
    assert err == pytest.approx(float(jk.cardan_error_max(b_eq)), rel=1e-9)
    t = np.linspace(-4.0, 4.0, 101)
    vec = np.array([double_cardan_vectors(x, ba, bb, 0.0, arrangement) for x in t])
    assert np.max(np.abs(vec - model_double(t, ba, bb, math.pi / 2))) < 1e-12


@pytest.mark.parametrize("phi_deg", [10.0, 30.0, -25.0, 60.0])
def test_v5_general_yoke_angle_sign_convention(phi_deg):
    # psi = 90 deg - yoke_angle, yoke angle measured from the second joint's intermediate yoke forward to
    # the first joint's (docs/theory.md §1.3); checked against the vector construction.
    phi = phi_deg * DEG
    ba, bb = 8 * DEG, 6 * DEG
    t = np.linspace(-4.0, 4.0, 81)
    vec = np.array([double_cardan_vectors(x, ba, bb, phi, "Z") for x in t])
    assert np.max(np.abs(vec - model_double(t, ba, bb, math.pi / 2 - phi))) < 1e-12


# ---- V6: spider rates and derivatives ------------------------------------------------------------------


def test_v6_spider_rates_vs_rotation_matrix():
    # body rates from the finite-difference derivative of the spider rotation matrix: skew(R^T dR/dt)
    rng = np.random.default_rng(4)
    h = 1e-6
    worst = 0.0
    for _ in range(100):
        t0 = rng.uniform(-10, 10)
        b0 = rng.uniform(0.5 * DEG, 40 * DEG)
        td, bd = rng.uniform(-50, 50), rng.uniform(-2, 2)
        Rp = spider_frame(t0 + td * h, b0 + bd * h)
        Rm = spider_frame(t0 - td * h, b0 - bd * h)
        R0 = spider_frame(t0, b0)
        W = R0.T @ (Rp - Rm) / (2 * h)
        w_fd = np.array([W[2, 1], W[0, 2], W[1, 0]])
        a1, b1, a2, b2, a3, b3 = jk.spider_rate_coefficients(t0, b0)
        w = np.array([a1 * td + b1 * bd, a2 * td + b2 * bd, a3 * td + b3 * bd])
        worst = max(worst, float(np.max(np.abs(w - w_fd)) / max(1.0, abs(td))))
    assert worst < 1e-8


def fd(f, x, h=1e-6):
    return (f(x + h) - f(x - h)) / (2 * h)


_RNG = np.random.default_rng(5)
_SAMPLES = [(float(_RNG.uniform(-10, 10)), float(_RNG.uniform(0.5 * DEG, 40 * DEG))) for _ in range(40)]


@pytest.mark.parametrize(("t", "b"), _SAMPLES)
def test_v6_derivatives_vs_finite_differences(t, b):
    # central differences, h = 1e-6: truncation ~1e-12, round-off ~1e-10
    tol = dict(rel=1e-7, abs=1e-8)

    def d_theta(f):
        return fd(lambda x: f(x, b), t)

    def d_beta(f):
        return fd(lambda x: f(t, x), b)

    assert float(jk.speed_ratio(t, b)) == pytest.approx(d_theta(jk.output_angle), **tol)
    assert float(jk.tilt_sensitivity(t, b)) == pytest.approx(d_beta(jk.output_angle), **tol)
    assert float(jk.speed_ratio_dtheta(t, b)) == pytest.approx(d_theta(jk.speed_ratio), **tol)
    assert float(jk.speed_ratio_dbeta(t, b)) == pytest.approx(d_beta(jk.speed_ratio), **tol)
    assert float(jk.speed_ratio_dbeta(t, b)) == pytest.approx(d_theta(jk.tilt_sensitivity), **tol)
    assert float(jk.tilt_sensitivity_dbeta(t, b)) == pytest.approx(d_beta(jk.tilt_sensitivity), **tol)
    D = jk.spider_rate_coefficient_derivatives(t, b)
    # (index of the coefficient in spider_rate_coefficients, index of d/dtheta, index of d/dbeta in D)
    for i, k_th, k_b in ((0, 0, 1), (1, 2, 3), (2, 4, 5), (4, 6, 7)):

        def coef(x, y, i=i):
            return jk.spider_rate_coefficients(x, y)[i]

        assert float(D[k_th]) == pytest.approx(d_theta(coef), **tol)
        assert float(D[k_b]) == pytest.approx(d_beta(coef), **tol)


def test_spider_mean_inertia_closed_form():
    # <J_s> over a revolution = I1 s^2/(2c) + I2 (1 - c) + I3 c (docs/theory.md §2.4, from <1/D> = 1/c and
    # its derivative with respect to s^2); checked by adaptive quadrature
    I1, I2, I3 = 0.7, 1.3, 2.0
    for b in (3 * DEG, 8 * DEG, 30 * DEG):
        num = quad(jk.spider_inertia_fixed_beta, 0, 2 * math.pi, args=(b, I1, I2, I3), epsabs=1e-14)[0]
        s, c = math.sin(b), math.cos(b)
        assert num / (2 * math.pi) == pytest.approx(I1 * s * s / (2 * c) + I2 * (1 - c) + I3 * c, rel=1e-11)
    # beta = 0: the spider turns rigidly with the shafts, J_s = I3
    assert float(jk.spider_inertia_fixed_beta(0.4, 0.0, I1, I2, I3)) == pytest.approx(I3, rel=1e-15)


def test_offset_output_angle_in_phase_equals_inverse_joint():
    # F(t + 90 deg, b) - 90 deg = F(t, 1/cos b): tan t_out = cos(b) tan t (docs/theory.md §2.6)
    b = 7 * DEG
    t = np.linspace(-3, 3, 61)
    out = jk.offset_output_angle(t, b, math.pi / 2)
    assert np.max(np.abs(np.sin(out) * np.cos(t) - math.cos(b) * np.sin(t) * np.cos(out))) < 1e-12


def test_combined_terms_equal_the_single_functions():
    # joint_terms / spider_terms (one trigonometric evaluation for the solver kernel) must return exactly
    # what the single-purpose functions return (same formulas, so agreement to round-off)
    rng = np.random.default_rng(6)
    t = rng.uniform(-20, 20, 500)
    b = rng.uniform(0.0, 44 * DEG, 500)
    singles = (
        jk.output_angle(t, b),
        jk.speed_ratio(t, b),
        jk.speed_ratio_dtheta(t, b),
        jk.tilt_sensitivity(t, b),
        jk.speed_ratio_dbeta(t, b),
        jk.tilt_sensitivity_dbeta(t, b),
    )
    for got, ref in zip(jk.joint_terms(t, b), singles, strict=True):
        np.testing.assert_allclose(got, ref, rtol=1e-14, atol=1e-14)
    spider = (*jk.spider_rate_coefficients(t, b), *jk.spider_rate_coefficient_derivatives(t, b))
    for got, ref in zip(jk.spider_terms(t, b), spider, strict=True):
        np.testing.assert_allclose(got, ref, rtol=1e-14, atol=1e-14)
