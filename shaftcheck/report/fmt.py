"""Number formatting for the dossier (Jinja2 filters).

Every number in the dossier goes through one of these functions, so that the same quantity is
printed the same way everywhere and no float round-off (3.0000000000000004) reaches the reader.
"""

from __future__ import annotations

import math
import re
from typing import Any


def num(value: Any, sig: int = 4) -> str:
    """``value`` with ``sig`` significant digits, but never fewer than its integer digits (no
    exponent between 1e-4 and 1e7); '–' for None.

    Examples: num(3.0000000000000004) -> '3', num(20344.2) -> '20344', num(0.000104109) -> '0.0001041'.
    """
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    try:
        x = float(value)
    except (TypeError, ValueError):
        return str(value)
    if not math.isfinite(x):
        return "–"
    if x == 0.0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    if mag >= 7 or mag < -4:
        return f"{x:.{max(sig - 1, 0)}e}".replace("e+0", "e").replace("e-0", "e-").replace("e+", "e")
    decimals = max(sig - 1 - mag, 0)
    text = f"{x:.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def fixed(value: Any, decimals: int = 1) -> str:
    """``value`` with a fixed number of decimals; '–' for None."""
    if value is None:
        return "–"
    try:
        x = float(value)
    except (TypeError, ValueError):
        return str(value)
    if not math.isfinite(x):
        return "–"
    text = f"{x:.{decimals}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def knm(value: Any, sig: int = 4) -> str:
    """A torque in N*m printed in kN*m (``sig`` significant digits)."""
    if value is None:
        return "–"
    return num(float(value) / 1e3, sig)


def deg(value_rad: Any, sig: int = 4) -> str:
    """An angle in rad printed in degrees."""
    if value_rad is None:
        return "–"
    return num(math.degrees(float(value_rad)), sig)


def rpm(value_rad_s: Any, sig: int = 4) -> str:
    """A speed in rad/s printed in rpm (1/min)."""
    if value_rad_s is None:
        return "–"
    return num(float(value_rad_s) * 60.0 / (2.0 * math.pi), sig)


def pct(value: Any, decimals: int = 1) -> str:
    """A fraction printed in percent (0.253 -> '25.3 %')."""
    if value is None:
        return "–"
    return f"{fixed(100.0 * float(value), decimals)} %"


def sci(value: Any, sig: int = 2) -> str:
    """A small relative number in scientific notation (1.04e-4)."""
    if value is None:
        return "–"
    x = float(value)
    if x == 0.0:
        return "0"
    return f"{x:.{max(sig - 1, 0)}e}".replace("e-0", "e-").replace("e+0", "e")


# ASCII spellings in the model's notes (written for the terminal) and how the dossier prints them,
# longest first so that 'kg*m^2' is replaced before 'm^2'
_TYPESET = (
    ("N*m*s/rad", "N·m·s/rad"),
    ("N*m/rad", "N·m/rad"),
    ("kg*m^2", "kg·m²"),
    ("kN*m", "kN·m"),
    ("MN*m", "MN·m"),
    ("N*m", "N·m"),
    ("m^2", "m²"),
    ("m^3", "m³"),
    ("omega_ref", "ω_ref"),
)
# words and number-unit pairs (regular expressions): 'psi' alone, '90 deg'
_TYPESET_RE = ((re.compile(r"\bpsi\b"), "ψ"), (re.compile(r"(\d) deg\b"), r"\1°"))


def typeset(text: Any) -> str:
    """A note written in ASCII for the terminal, with the units and symbols as the dossier prints them
    elsewhere: ``kg*m^2`` -> ``kg·m²``, ``N*m`` -> ``N·m``, ``omega_ref`` -> ``ω_ref``,
    ``90 deg`` -> ``90°``."""
    out = str(text)
    for ascii_form, printed in _TYPESET:
        out = out.replace(ascii_form, printed)
    for pattern, printed in _TYPESET_RE:
        out = pattern.sub(printed, out)
    return out


FILTERS = {
    "num": num,
    "fixed": fixed,
    "knm": knm,
    "deg": deg,
    "rpm": rpm,
    "pct": pct,
    "sci": sci,
    "typeset": typeset,
}
