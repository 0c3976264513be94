"""Numbers as shaftcheck writes them: JSON outputs carry at most 12 significant digits.

A double holds 15-17 significant digits, and arithmetic leaves its last ones as noise: a 3 deg
inclination converted to radians and back is written 3.0000000000000004, a speed 750.0000000000001.
Twelve digits keep every number far beyond what the analysis can claim (its discretisation error is
stated per peak, ~1e-4 at most) and well beyond the 1e-9 relative tolerance of ``shaftcheck diff``,
while the noise is gone. Rounding is deterministic: the same number is always written the same way.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

OUTPUT_DIGITS = 12  # significant decimal digits of every float in results.json and --json output


def significant(x: float, digits: int = OUTPUT_DIGITS) -> float:
    """``x`` rounded to ``digits`` significant decimal digits (0, infinities and NaN unchanged)."""
    if x == 0.0 or not math.isfinite(x):
        return x
    return float(f"{x:.{digits}g}")


def rounded(obj: Any, digits: int = OUTPUT_DIGITS) -> Any:
    """``obj`` with every float (also numpy scalars and arrays, as lists) rounded by :func:`significant`;
    dicts, lists and tuples are copied, everything else is returned as it is."""
    if isinstance(obj, dict):
        return {k: rounded(v, digits) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [rounded(v, digits) for v in obj]
    if isinstance(obj, np.ndarray):
        return rounded(obj.tolist(), digits)
    if isinstance(obj, bool | np.bool_):
        return obj
    if isinstance(obj, float | np.floating):
        return significant(float(obj), digits)
    return obj
