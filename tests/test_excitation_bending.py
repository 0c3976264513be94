"""Ice bending moment at the Cardan joint: closed form vs a direct vector cross product."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shaftcheck.errors import ModelError
from shaftcheck.excitation.bending import BendingParameters, blade_moment, blade_moment_y, propeller_frame
from shaftcheck.excitation.milling import blade_ice_torque, ice_tables, milling_parameters

TWO_PI = 2 * math.pi


def _rot_y(beta: float) -> np.ndarray:
    """Rotation matrix about +y by beta (right-handed)."""
    c, s = math.cos(beta), math.sin(beta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _direct_moment(psi: float, q: float, r: float, L: float, beta: float, fa: float) -> np.ndarray:
    """Reference built independently of the module: rotate the input-shaft frame by beta about +y to get
    the propeller frame, place the load point on the blade circle, take the tangent as the derivative of the
    position with respect to psi, and form r x F with numpy."""
    R = _rot_y(beta)
    ex, ey, ez = R @ np.array([1.0, 0, 0]), R @ np.array([0, 1.0, 0]), R @ np.array([0, 0, 1.0])
    pos = L * ez + r * (math.cos(psi) * ex + math.sin(psi) * ey)
    dpos = r * (-math.sin(psi) * ex + math.cos(psi) * ey)  # d pos / d psi: direction of rotation
    tangent = dpos / np.linalg.norm(dpos)
    force = -(q / r) * tangent + fa * ez
    return np.cross(pos, force)


def test_frame_conventions() -> None:
    # brief: n2 = [sin b, 0, cos b], x' = [cos b, 0, -sin b], y' = n2 x x' = +y
    xp, yp, n2 = propeller_frame(0.3)
    np.testing.assert_allclose(n2, [math.sin(0.3), 0, math.cos(0.3)], atol=1e-15)
    np.testing.assert_allclose(xp, [math.cos(0.3), 0, -math.sin(0.3)], atol=1e-15)
    np.testing.assert_allclose(np.cross(n2, xp), yp, atol=1e-15)
    np.testing.assert_allclose(yp, [0, 1, 0], atol=1e-15)
    # a small positive rotation about +y (moment direction) increases beta: R_y(db) n2(b) = n2(b + db)
    np.testing.assert_allclose(_rot_y(1e-3) @ n2, propeller_frame(0.3 + 1e-3)[2], atol=1e-15)


def test_blade_moment_matches_cross_product_for_random_geometry() -> None:
    rng = np.random.default_rng(2024)
    for _ in range(200):
        psi = rng.uniform(-10, 10)
        q = rng.uniform(0, 5e5)
        r = rng.uniform(0.1, 2.0)
        L = rng.uniform(0.2, 6.0)
        beta = rng.uniform(-0.7, 0.7)
        fa = rng.uniform(0, 1e6)
        ref = _direct_moment(psi, q, r, L, beta, fa)
        got = blade_moment(psi, q, r, L, beta, fa)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-9 * np.abs(ref).max())
        assert float(blade_moment_y(psi, q, r, L, fa)) == pytest.approx(ref[1], rel=1e-12, abs=1e-6)
        # the tangential force resists the rotation: moment about the propeller axis is -Q
        assert got @ propeller_frame(beta)[2] == pytest.approx(-q, rel=1e-10, abs=1e-6)


def test_blade_moment_vectorised_and_y_independent_of_beta() -> None:
    psi = np.linspace(0, TWO_PI, 7)
    q = np.linspace(1, 7, 7)
    a = blade_moment(psi, q, 0.4, 1.6, 0.05, 2.0 * q)
    b = blade_moment(psi, q, 0.4, 1.6, 0.35, 2.0 * q)
    assert a.shape == (7, 3)
    np.testing.assert_allclose(a[:, 1], b[:, 1], rtol=1e-14, atol=1e-12)


@pytest.mark.parametrize(("case", "blades", "h"), [(1, 4, 1.5), (2, 5, 1.75), (3, 6, 1.2), (4, 3, 1.0)])
def test_tables_reproduce_direct_sum_over_blades(case: int, blades: int, h: float) -> None:
    # M_y(phi) = sum_i (r_i x F_i)_y with psi_i = psi_c + phi - i 2 pi/Z must equal
    # cos(psi_c) bend_c + sin(psi_c) bend_s for any psi_c
    q_max = 2.0e5
    bend = BendingParameters(L=1.6, D=2.4, F_b=-3.1e5, beta=0.12, radius_fraction=0.35, scale=1.0)
    p = milling_parameters(case, blades, h, "fsicr-2017")
    t = ice_tables(case, p, q_max, bend)
    rng = np.random.default_rng(case)
    idx = rng.integers(0, t.n + 1, 300)
    phi = t.phi[idx]
    r = bend.radius
    for psi_c in rng.uniform(0, TWO_PI, 3):
        direct = np.zeros(phi.size)
        for i in range(blades):
            qi = blade_ice_torque(phi, i, p, q_max)
            psi = psi_c + phi - i * TWO_PI / blades
            direct += blade_moment(psi, qi, r, bend.L, bend.beta, abs(bend.F_b) * qi / q_max)[:, 1]
        got = t.bending_moment(psi_c)[idx]
        np.testing.assert_allclose(got, direct, rtol=1e-10, atol=1e-8 * np.abs(direct).max())


def test_bending_disabled_scale_and_validation() -> None:
    p = milling_parameters(1, 4, 1.5, "fsicr-2017")
    off = ice_tables(1, p, 1e5, BendingParameters(enabled=False))
    assert np.all(off.bend_c == 0) and np.all(off.bend_s == 0)
    one = ice_tables(1, p, 1e5, BendingParameters(L=1.6, D=1.2, F_b=-5e4, scale=1.0))
    two = ice_tables(1, p, 1e5, BendingParameters(L=1.6, D=1.2, F_b=-5e4, scale=2.5))
    np.testing.assert_allclose(two.bend_c, 2.5 * one.bend_c, rtol=1e-14)
    np.testing.assert_allclose(two.bend_s, 2.5 * one.bend_s, rtol=1e-14)
    assert np.abs(one.bend_c).max() > 0
    # magnitude check: a single blade at psi = 90 deg with Q = Q_max gives M_y = Q_max * L / r
    assert float(blade_moment_y(math.pi / 2, 1e5, 0.42, 1.6, 5e4)) == pytest.approx(
        1e5 * 1.6 / 0.42, rel=1e-14
    )
    with pytest.raises(ModelError, match="distance to the joint"):
        BendingParameters(L=0.0, D=1.2, F_b=-5e4)
    with pytest.raises(ModelError, match="radius_fraction"):
        BendingParameters(L=1.0, D=1.2, F_b=-5e4, radius_fraction=0.6)
    with pytest.raises(ModelError, match="beta"):
        BendingParameters(L=1.0, D=1.2, F_b=-5e4, beta=1.0)
