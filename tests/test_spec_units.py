"""Units: bare numbers in the documented input unit, unit strings through pint, dimension errors.

Expected values are closed-form unit conversions (1 rpm = 2 pi / 60 rad/s, 1 deg = pi / 180 rad, ...).
"""

from __future__ import annotations

import math

import pytest

from shaftcheck.spec import units as u

RPM = 2 * math.pi / 60


@pytest.mark.parametrize(
    ("value", "kind", "expected"),
    [
        (750, u.SPEED, 750 * RPM),  # bare number: rpm
        ("750 rpm", u.SPEED, 750 * RPM),
        ("12.5 rev/s", u.SPEED, 750 * RPM),
        ("12.5 rps", u.SPEED, 750 * RPM),
        ("78.5398 rad/s", u.SPEED, 78.5398),
        (5, u.ANGLE, math.radians(5)),  # bare number: deg
        ("0.1 rad", u.ANGLE, 0.1),
        ("5 deg", u.ANGLE, math.radians(5)),
        (600, u.POWER, 600e3),  # bare number: kW
        ("0.6 MW", u.POWER, 600e3),
        ("9.2 kN*m", u.TORQUE, 9200.0),
        ("9.2 kNm", u.TORQUE, 9200.0),  # 'Nm' is defined as newton metre (pint alone reads 'number metre')
        ("9.2 kN·m", u.TORQUE, 9200.0),
        ("2.1 MN*m/rad", u.STIFFNESS, 2.1e6),
        ("2.1 MNm/rad", u.STIFFNESS, 2.1e6),
        ("36651.9 N*m/deg", u.STIFFNESS, 36651.9 * 180 / math.pi),
        ("1000 N*m*s/rad", u.DAMPING, 1000.0),
        ("1000 Nms/rad", u.DAMPING, 1000.0),  # 'Nms' defined (pint alone reads the plural of 'Nm')
        ("28 kg*m^2", u.INERTIA, 28.0),
        ("28 kg*m**2", u.INERTIA, 28.0),
        ("28 kg·m²", u.INERTIA, 28.0),
        ("0.028 t*m^2", u.INERTIA, 28.0),
        (600, u.STRESS, 600e6),  # bare number: MPa
        ("600 N/mm^2", u.STRESS, 600e6),
        (80, u.MODULUS, 80e9),  # bare number: GPa
        ("110 mm", u.LENGTH, 0.11),
        ("1.5", u.LENGTH, 1.5),  # a string holding a bare number
        ("1e-9", u.DIMENSIONLESS, 1e-9),  # YAML 1.1 reads '1e-9' as a string
        ("5 %", u.DIMENSIONLESS, 0.05),
        ("12 Hz", u.FREQUENCY, 12.0),
        ("20 ms", u.TIME, 0.02),
    ],
)
def test_conversions(value: object, kind: u.UnitKind, expected: float) -> None:
    assert u.to_si(value, kind) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("value", "kind", "words"),
    [
        ("750 kg", u.SPEED, "dimension [mass]"),
        ("12.5 Hz", u.SPEED, "ambiguous"),
        ("1.5 MN*m", u.STIFFNESS, "per angle"),
        ("9.2 kN*m/rad", u.TORQUE, "no angle unit"),
        ("5 m", u.ANGLE, "an angle"),
        ("5 deg", u.DIMENSIONLESS, "dimensionless"),
        ("3 furlongz", u.LENGTH, "unknown unit 'furlongz'"),
        ("3 m^2^99", u.LENGTH, "cannot read the unit"),
        ("3 m**2 ** 99", u.LENGTH, "cannot read the unit"),
        ("1e999 m", u.LENGTH, "finite"),
        ("nan", u.LENGTH, "finite"),
        (float("inf"), u.LENGTH, "finite"),
        (10**400, u.LENGTH, "too large"),
        (1.2e77, u.LENGTH, "implausibly large"),  # d**4 would overflow a float
        ("1e31 m", u.LENGTH, "implausibly large"),
        (True, u.LENGTH, "boolean"),
        (None, u.LENGTH, "null"),
        ([1, 2], u.LENGTH, "a list"),
        ("", u.LENGTH, "empty"),
        ("x" * 100, u.LENGTH, "too long"),
        ("105 %", u.SPEED, "percentage"),
    ],
)
def test_bad_quantities(value: object, kind: u.UnitKind, words: str) -> None:
    with pytest.raises(ValueError, match=None) as info:
        u.to_si(value, kind)
    assert words in str(info.value)


def test_dimension_error_names_the_expected_dimension() -> None:
    with pytest.raises(ValueError) as info:
        u.to_si("750 kg", u.SPEED)
    assert "expected a rotational speed (dimension [angle]/[time])" in str(info.value)


def test_percent_parsing() -> None:
    assert u.parse_percent("105 %") == 105.0
    assert u.parse_percent(" 98.5percent ") == 98.5
    assert u.is_percent("105 %") and not u.is_percent("105 rpm") and not u.is_percent(105)
    for bad in ("abc %", "%", 105, "105"):
        with pytest.raises(ValueError):
            u.parse_percent(bad)


def test_every_kind_converts_its_own_input_unit_to_its_si_unit() -> None:
    # '1 <input unit>' must equal the bare number 1 (both read in the input unit)
    for kind in u.ALL_KINDS:
        if kind.input_unit:
            assert u.to_si(f"1 {kind.input_unit}", kind) == pytest.approx(u.to_si(1, kind), rel=1e-15)
