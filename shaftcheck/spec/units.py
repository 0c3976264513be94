"""Quantities in the input file: a plain number in the field's documented unit, or a string with units.

``"2.1 MN*m/rad"``, ``"750 rpm"``, ``"8 deg"`` are parsed once by pint and converted to the SI unit
the model uses internally (rad, rad/s, W, N*m, Pa, m, kg*m^2, s). A plain number is read in the
field's *input* unit, which is not always SI: speeds are in rpm, angles in degrees, power in kW and
stresses in MPa, because that is how machinery data sheets state them (docs/input.md lists every
field). A quantity of the wrong dimension (``speed: 750 kg``) is an error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Annotated, Any

import pint
from pydantic import BeforeValidator


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The shared pint registry (rpm and percent are defined by default in pint >= 0.23)."""
    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    return ureg


@dataclass(frozen=True)
class UnitKind:
    """A physical kind of input quantity: how a bare number is read and what it is stored as.

    ``input_unit`` is the unit of a bare number; ``si_unit`` is the unit of the stored float;
    ``label`` is what error messages call the kind.
    """

    label: str
    input_unit: str
    si_unit: str


LENGTH = UnitKind("a length", "m", "m")
ANGLE = UnitKind("an angle", "deg", "rad")
SPEED = UnitKind("a rotational speed", "rpm", "rad/s")
POWER = UnitKind("a power", "kW", "W")
TORQUE = UnitKind("a torque", "N*m", "N*m")
STIFFNESS = UnitKind("a torsional stiffness", "N*m/rad", "N*m/rad")
DAMPING = UnitKind("a torsional damping coefficient", "N*m*s/rad", "N*m*s/rad")
INERTIA = UnitKind("a mass moment of inertia", "kg*m^2", "kg*m^2")
STRESS = UnitKind("a stress", "MPa", "Pa")
MODULUS = UnitKind("an elastic modulus", "GPa", "Pa")
DENSITY = UnitKind("a density", "kg/m^3", "kg/m^3")
TIME = UnitKind("a time", "s", "s")
FREQUENCY = UnitKind("a frequency", "Hz", "Hz")
GAIN_P = UnitKind("a proportional speed gain", "N*m*s/rad", "N*m*s/rad")
GAIN_I = UnitKind("an integral speed gain", "N*m/rad", "N*m/rad")
DIMENSIONLESS = UnitKind("a dimensionless number", "", "")


def to_si(value: Any, kind: UnitKind) -> float:
    """Convert ``value`` (number or unit string) to a float in ``kind.si_unit``.

    Raises ValueError with a message a user can act on; NaN and infinities are rejected.
    """
    if isinstance(value, bool):
        raise ValueError(f"expected {kind.label} ({_example(kind)}), got a boolean")
    ureg = registry()
    if isinstance(value, int | float):
        number = float(value)
        _check_finite(number, kind)
        if not kind.input_unit:
            return number
        return float(ureg.Quantity(number, kind.input_unit).to(kind.si_unit).magnitude)
    if isinstance(value, str):
        text = value.strip()
        if not text:
            raise ValueError(f"expected {kind.label} ({_example(kind)}), got an empty string")
        if kind is SPEED and text.endswith("%"):
            raise ValueError("a percentage of the rated speed is only accepted where the field says so")
        try:
            quantity = ureg.Quantity(text)
        except Exception as exc:  # pint raises several unrelated types for bad strings
            raise ValueError(f"cannot read {text!r} as {kind.label} ({_example(kind)}): {exc}") from None
        if not isinstance(quantity, pint.Quantity):
            number = float(quantity)
            _check_finite(number, kind)
            return to_si(number, kind)
        try:
            if not kind.input_unit:
                number = float(quantity.to("dimensionless").magnitude)
            else:
                number = float(quantity.to(kind.si_unit).magnitude)
        except pint.DimensionalityError:
            raise ValueError(
                f"expected {kind.label} ({_example(kind)}), got {text!r} which has dimension "
                f"{quantity.dimensionality}"
            ) from None
        _check_finite(number, kind)
        return number
    raise ValueError(f"expected {kind.label} ({_example(kind)}), got {type(value).__name__}")


def _example(kind: UnitKind) -> str:
    if not kind.input_unit:
        return "a plain number"
    return f"a number in {kind.input_unit} or a string such as '1.5 {kind.input_unit}'"


def _check_finite(number: float, kind: UnitKind) -> None:
    if not math.isfinite(number):
        raise ValueError(f"expected a finite value for {kind.label}, got {number}")


def quantity(kind: UnitKind) -> Any:
    """A pydantic field type that accepts a number or unit string and stores SI floats."""
    return Annotated[float, BeforeValidator(lambda v, _k=kind: to_si(v, _k))]


Length = quantity(LENGTH)
Angle = quantity(ANGLE)
Speed = quantity(SPEED)
Power = quantity(POWER)
Torque = quantity(TORQUE)
Stiffness = quantity(STIFFNESS)
Damping = quantity(DAMPING)
Inertia = quantity(INERTIA)
Stress = quantity(STRESS)
Modulus = quantity(MODULUS)
Density = quantity(DENSITY)
Time = quantity(TIME)
Frequency = quantity(FREQUENCY)
GainP = quantity(GAIN_P)
GainI = quantity(GAIN_I)
Number = quantity(DIMENSIONLESS)
