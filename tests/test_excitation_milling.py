"""The rule milling sequence: pulse shape, summation, ramps, impact counts, tables, order spectrum."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shaftcheck.errors import RulesError
from shaftcheck.excitation.milling import (
    DEFAULT_DPHI,
    blade_ice_torque,
    excitation_order_spectrum,
    ice_tables,
    ice_torque,
    milling_parameters,
    order_spectrum,
    ramp,
)

TWO_PI = 2 * math.pi
QMAX = 1.0e5  # N*m


def _params(case: int, blades: int, h: float = 1.5, rules: str = "fsicr-2017"):
    return milling_parameters(case, blades, h, rules)


def test_parameters_from_tables() -> None:
    # KR Ch 1 Table 1.21: case 1 Z=5 -> Cq 0.75, alpha_i 72 deg; case 3 two blocks, shift 360/(2Z)
    p = _params(1, 5)
    assert p.cq == 0.75
    assert p.alpha_i == pytest.approx(math.radians(72), rel=1e-15)
    assert p.trains == 1 and p.n_q == 3.0
    assert p.blade_shift == pytest.approx(TWO_PI / 5, rel=1e-15)
    assert p.ramp == pytest.approx(TWO_PI, rel=1e-15)
    p3 = _params(3, 6)
    assert p3.trains == 2 and p3.train_shift == pytest.approx(TWO_PI / 12, rel=1e-15)
    assert p3.alpha_i == pytest.approx(math.radians(30), rel=1e-15)
    assert p3.status == "VERIFIED"
    with pytest.raises(RulesError, match="case"):
        milling_parameters(5, 4, 1.5, "fsicr-2017")
    with pytest.raises(RulesError, match=r"Z = 3\.\.6"):
        milling_parameters(1, 7, 1.5, "fsicr-2017")
    with pytest.raises(RulesError, match="H_ice"):
        milling_parameters(1, 4, 0.0, "fsicr-2017")


# expected peaks of the summed sequence as a multiple of Q_max: docs/rules.md, Verification (DERIVED):
# 0.75 (case 1), 0.5 (cases 3 and 4), case 2: 1.0 (Z=3, 4), 1.338 (Z=5), 1.532 (Z=6)
_PEAKS = {
    (1, 3): 0.75, (1, 4): 0.75, (1, 5): 0.75, (1, 6): 0.75,
    (2, 3): 1.0, (2, 4): 1.0, (2, 5): 1.338, (2, 6): 1.532,
    (3, 3): 0.5, (3, 4): 0.5, (3, 5): 0.5, (3, 6): 0.5,
    (4, 3): 0.5, (4, 4): 0.5, (4, 5): 0.5, (4, 6): 0.5,
}  # fmt: skip


@pytest.mark.parametrize(("case", "blades"), sorted(_PEAKS))
def test_peak_of_summed_sequence(case: int, blades: int) -> None:
    t = ice_tables(case, _params(case, blades), QMAX)
    assert round(float(t.torque.max()) / QMAX, 3) == _PEAKS[(case, blades)]


def test_case2_z5_peak_closed_form() -> None:
    # two 135 deg pulses 72 deg apart overlap; the peak of sin(x) + sin(x - 72/135*pi) is at
    # x = pi/2 + 36/135*pi with value 2 cos(36/135*pi) = 1.33826 (closed form)
    t = ice_tables(2, _params(2, 5), QMAX)
    assert t.torque.max() / QMAX == pytest.approx(2 * math.cos(36 / 135 * math.pi), abs=1e-6)


@pytest.mark.parametrize(("cls", "h", "rules"), [("IA", 1.5, "fsicr-2017"), ("IC", 1.0, "fsicr-2017"),
                                                  ("PC1", 4.0, "iacs-ur-i3-rev2")])  # fmt: skip
@pytest.mark.parametrize("blades", [3, 4, 5, 6])
def test_impacts_equal_z_times_nq_for_integer_nq(cls: str, h: float, rules: str, blades: int) -> None:
    # KR Ch 1 605.6(4): number of impacts = Z * N_Q (N_Q = 2 H_ice: 3 for IA, 2 for IC, 8 for PC1); case 3 has
    # two ice blocks, so twice as many pulses
    for case in (1, 2, 4):
        p = milling_parameters(case, blades, h, rules)
        assert p.impacts == blades * round(2 * h)
        assert p.nominal_impacts == blades * 2 * h
    p3 = milling_parameters(3, blades, h, rules)
    assert p3.impacts == 2 * blades * round(2 * h)


@pytest.mark.parametrize(
    ("blades", "h", "expected"),
    [
        # hand count of pulse starts s = i*360/Z + m*360 < 2*H_ice*360 deg:
        # IA Super (1260 deg): Z=3 -> 4+4+3 = 11; Z=4 -> 4+4+3+3 = 14; Z=5 -> 4+4+4+3+3 = 18 (Z*N_Q = 17.5)
        (3, 1.75, 11),
        (4, 1.75, 14),
        (5, 1.75, 18),
        # IB (864 deg): Z=3 -> 3+3+2 = 8 (Z*N_Q = 7.2); Z=4 -> 3+3+2+2 = 10 (9.6)
        (3, 1.2, 8),
        (4, 1.2, 10),
    ],
)
def test_impacts_for_non_integer_nq(blades: int, h: float, expected: int) -> None:
    p = _params(1, blades, h)
    assert p.impacts == expected
    assert any("not an integer" in n for n in p.notes)
    starts, _, _ = p.pulse_starts()
    assert np.all(starts < p.phi_end)
    assert np.all(np.diff(starts) > 0)


def test_ramp_exactly_linear_and_zero_outside() -> None:
    p = _params(1, 4, 1.75)  # N_Q = 3.5
    phi = np.linspace(0, TWO_PI, 721)
    assert np.array_equal(ramp(phi, p), phi / TWO_PI)  # exactly linear over the first revolution
    end = p.phi_end
    last = end - phi
    np.testing.assert_allclose(ramp(last, p), phi / TWO_PI, rtol=0, atol=1e-15)  # and over the last
    mid = np.linspace(TWO_PI, end - TWO_PI, 101)
    assert np.all(ramp(mid, p) == 1.0)
    outside = np.array([-1.0, -1e-9, end + 1e-9, end + 5.0])
    assert np.all(ramp(outside, p) == 0.0)
    assert np.all(ice_torque(outside, p, QMAX) == 0.0)
    assert float(ice_torque(end, p, QMAX)) == 0.0
    assert float(ice_torque(0.0, p, QMAX)) == 0.0


def test_torque_in_ramp_revolutions_matches_closed_form() -> None:
    # case 1, Z = 4: 90 deg pulses every 90 deg (no overlap). In the first revolution
    # Q = (phi/2pi) * 0.75 Q_max sin(pi*(phi - k*pi/2)/(pi/2)), k = floor(phi/(pi/2)); mirrored at the end
    p = _params(1, 4)  # N_Q = 3
    rng = np.random.default_rng(7)
    phi = rng.uniform(0, TWO_PI, 500)
    local = phi - np.floor(phi / (math.pi / 2)) * (math.pi / 2)
    expected = phi / TWO_PI * 0.75 * QMAX * np.abs(np.sin(2 * local))
    np.testing.assert_allclose(ice_torque(phi, p, QMAX), expected, rtol=1e-12, atol=1e-9)
    phi_end = p.phi_end
    back = phi_end - phi
    np.testing.assert_allclose(ice_torque(back, p, QMAX), expected, rtol=1e-12, atol=1e-9)


def test_blades_sum_to_total_and_single_blade_shape() -> None:
    p = _params(2, 5, 1.75)
    phi = np.linspace(-0.5, p.phi_end + 0.5, 20001)
    total = sum(blade_ice_torque(phi, i, p, QMAX) for i in range(5))
    np.testing.assert_allclose(total, ice_torque(phi, p, QMAX), rtol=1e-13, atol=1e-9)
    # blade 2 in the plateau (revolution 2): one pulse starting at 2*72 + 360 deg, 135 deg long
    start = math.radians(2 * 72 + 360)
    x = np.linspace(start, start + p.alpha_i, 50)
    np.testing.assert_allclose(
        blade_ice_torque(x, 2, p, QMAX), QMAX * np.sin(math.pi * (x - start) / p.alpha_i), atol=1e-8
    )
    gap = np.linspace(start + p.alpha_i + 1e-6, start + TWO_PI - 1e-6, 50)
    assert np.all(blade_ice_torque(gap, 2, p, QMAX) == 0.0)
    with pytest.raises(ValueError, match="blade index"):
        blade_ice_torque(0.0, 5, p, QMAX)


def test_case3_second_block_train() -> None:
    # case 3, Z=4: pulses of blade 0 start at 0 and 45 deg (+360 m), 45 deg long; nothing between 90 and 360
    p = _params(3, 4)
    starts, blades, trains = p.pulse_starts()
    first_rev = np.degrees(starts[starts < TWO_PI - 1e-9])
    np.testing.assert_allclose(first_rev, np.arange(0, 360, 45), atol=1e-9)
    assert list(trains[:2]) == [0, 1] and list(blades[:2]) == [0, 0]
    x = np.radians(np.array([360 + 22.5, 360 + 67.5]))  # mid-pulses of blade 0, train 0 and 1
    np.testing.assert_allclose(blade_ice_torque(x, 0, p, QMAX), 0.5 * QMAX, rtol=1e-12)
    assert float(blade_ice_torque(math.radians(360 + 200), 0, p, QMAX)) == 0.0


def test_ice_tables_grid_and_dtype() -> None:
    p = _params(2, 6, 1.75)
    t = ice_tables(2, p, QMAX)
    assert t.dphi == pytest.approx(DEFAULT_DPHI, rel=1e-15)
    assert t.n == 126000 and t.torque.shape == (126001,)
    assert t.torque.dtype == np.float64 and t.bend_c.dtype == np.float64 and t.bend_s.dtype == np.float64
    assert t.phi_end == pytest.approx(3.5 * TWO_PI, rel=1e-14)
    np.testing.assert_allclose(t.torque, ice_torque(t.phi, p, QMAX), rtol=1e-13, atol=1e-9)
    assert t.torque[0] == 0.0 and t.torque[-1] == 0.0
    assert np.all(t.bend_c == 0.0) and np.all(t.bend_s == 0.0)  # bending disabled by default
    # every pulse start and end lies on a grid point
    starts, _, _ = p.pulse_starts()
    for s in np.concatenate([starts, starts + p.alpha_i]):
        j = s / t.dphi
        assert abs(j - round(j)) < 1e-6
    assert t.impacts == 21  # 3.5 rev, Z = 6: 4+4+4+3+3+3 pulse starts (Z*N_Q = 21)
    # case 2, Z = 4, IA: blade 3's pulse starting at 990 deg is still running at 1080 deg = phi_end;
    # the ramp makes the last table value exactly zero
    t4 = ice_tables(2, _params(2, 4), QMAX)
    assert t4.torque[-1] == 0.0 and t4.torque[-2] > 0.0


def test_ice_tables_rejects_misaligned_grid_and_wrong_case() -> None:
    p = _params(1, 5)
    with pytest.raises(ValueError, match="grid point"):
        ice_tables(1, p, QMAX, dphi=TWO_PI / 1001)  # 72 deg = 200.2 steps of 360/1001 deg
    with pytest.raises(ValueError, match="divide one revolution"):
        ice_tables(1, p, QMAX, dphi=0.0123)
    with pytest.raises(ValueError, match="does not match"):
        ice_tables(2, p, QMAX)
    with pytest.raises(RulesError, match="Q_max"):
        ice_tables(1, p, -1.0)


def test_summary_mean_over_full_amplitude_part() -> None:
    # case 1, Z=4, plateau [360, 720] deg: continuous rectified sine, mean 0.75 * 2/pi Q_max (closed form)
    t = ice_tables(1, _params(1, 4), QMAX)
    s = t.summary()
    assert s["mean_full_amplitude"] / QMAX == pytest.approx(0.75 * 2 / math.pi, rel=1e-6)
    assert s["impacts"] == 12 and s["n_q"] == 3.0
    # IC: N_Q = 2, the ramps meet, no full-amplitude part
    assert ice_tables(1, _params(1, 4, 1.0), QMAX).summary()["mean_full_amplitude"] is None


def test_order_spectrum_of_pure_cosine() -> None:
    # 3 revolutions of 2 + 5 cos(4 phi): mean 2, amplitude 5 at order 4, zero elsewhere (DFT of a cosine)
    phi = np.arange(3 * 360) * TWO_PI / 360
    s = order_spectrum(2 + 5 * np.cos(4 * phi + 0.3), 360)
    assert s.window_revolutions == 3
    assert s.at(0) == pytest.approx(2.0, rel=1e-12)
    assert s.at(4) == pytest.approx(5.0, rel=1e-12)
    assert s.at(2) == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="whole revolutions"):
        order_spectrum(np.ones(100), 360)


@pytest.mark.parametrize(("h", "window"), [(1.5, 3), (1.75, 4)])
def test_order_spectrum_of_case1_z4(h: float, window: int) -> None:
    # case 1, Z=4 is a rectified sine 0.75 Q_max |sin(2 phi)| times the trapezoidal ramp A. |sin x| has mean
    # 2/pi and order-Z amplitude 4/(3 pi); the 1-rev ramps have no integer-order content, so the spectrum at
    # order 0 and Z equals the Fourier coefficient times mean(A) = (N_Q - 1)/window (closed form)
    p = _params(1, 4, h)
    s = excitation_order_spectrum(p, QMAX, 3600)
    assert s.window_revolutions == window
    mean_a = (p.n_q - 1) / window
    assert s.at(0) == pytest.approx(0.75 * QMAX * 2 / math.pi * mean_a, rel=1e-5)
    assert s.at(4) == pytest.approx(0.75 * QMAX * 4 / (3 * math.pi) * mean_a, rel=1e-5)
