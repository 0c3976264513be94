"""Elementary functions written as plain arithmetic, so that the compiler vectorises them across lanes.

The solver advances many ice start phases ("lanes") in lockstep and evaluates the joint maps for all
of them in one loop (shaftcheck.solver.kinematics). A call to the C library's ``sin``, ``cos`` or
``atan2`` inside such a loop stops LLVM from vectorising it, and a vector library would round
differently in the vector body and in the scalar remainder, so that a phase's result would depend on
its position in the batch. These functions use only +, -, *, / and floor, which round the same way in
every lane and at every vector width. Of the fast-math licences the kernels allow only contraction
to fused multiply-add ("contract"), which LLVM decides per expression before vectorising, so the
vector body and the scalar remainder of a loop fuse the same operations; a lane's numbers never
depend on its neighbours or the batch width (tests/test_lanemath.py asserts bit-identical envelopes
at three widths). Results may differ in the last bits between processors with and without FMA.

* ``sincos(x)``: Cody–Waite reduction by pi/2 with a three-part constant (26 + 26 + 53 bits: the
  products j*A and j*B are exact for |j| < 2**27, i.e. |x| < 2.1e8 rad), then the Taylor series of sin
  (to x**15) and cos (to x**16) on |r| <= pi/4; their truncation errors are below 1e-16 and 3e-18.
  Within 2 ulp of ``numpy.sin``/``numpy.cos`` (tests/test_lanemath.py). Unwrapped shaft angles stay far
  below the range limit (2.1e8 rad is a month of running at 80 rad/s); the march checks it.
* ``atan_small(t)``: the alternating series of atan to t**25, for |t| <= 0.21 (truncation below
  1e-19 relative). The Cardan joint map needs atan only of (1 - cos b) sin x cos x / (cos b cos^2 x +
  sin^2 x), whose magnitude is at most (1 - cos b) / (2 cos b) = 0.21 at the largest inclination the
  solver accepts (45 deg).

References: W. J. Cody and W. Waite, *Software Manual for the Elementary Functions*, Prentice-Hall
1980, ch. 8 (additive argument reduction); the series are those of Abramowitz & Stegun 4.3.65-66 and
4.4.42.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# pi/2 = PIO2_A + PIO2_B + PIO2_C, A and B with 26 significant bits (computed with mpmath at 300 bits)
PIO2_A = 1.5707963407039642
PIO2_B = -1.3909067675399456e-08
PIO2_C = 6.123233995736766e-17
TWO_OVER_PI = 0.6366197723675814
# the largest |x| for which the reduction is exact: 2**27 * pi / 2
SINCOS_LIMIT = 2.1e8

# Taylor coefficients (-1)^k / (2k+1)! and (-1)^k / (2k)!
S1, S2, S3, S4, S5, S6, S7 = (
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362880.0,
    -1.0 / 39916800.0,
    1.0 / 6227020800.0,
    -1.0 / 1307674368000.0,
)
C1, C2, C3, C4, C5, C6, C7, C8 = (
    -0.5,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40320.0,
    -1.0 / 3628800.0,
    1.0 / 479001600.0,
    -1.0 / 87178291200.0,
    1.0 / 20922789888000.0,
)

_jit = njit(error_model="numpy", cache=True, _nrt=False, fastmath={"contract"})


@_jit
def sincos(x):
    """(sin x, cos x) for |x| < SINCOS_LIMIT [rad], by plain arithmetic (module docstring)."""
    j = np.floor(x * TWO_OVER_PI + 0.5)
    r = ((x - j * PIO2_A) - j * PIO2_B) - j * PIO2_C
    z = r * r
    s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * (S6 + z * S7))))))
    c = 1.0 + z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * (C6 + z * (C7 + z * C8)))))))
    quadrant = j - 4.0 * np.floor(j * 0.25)  # 0, 1, 2 or 3
    odd = quadrant == 1.0 or quadrant == 3.0
    base_s = c if odd else s
    base_c = s if odd else c
    sin_x = -base_s if quadrant >= 2.0 else base_s
    cos_x = -base_c if (quadrant == 1.0 or quadrant == 2.0) else base_c
    return sin_x, cos_x


@_jit
def atan_small(t):
    """atan(t) for |t| <= 0.21, by its alternating series to t**25 (module docstring)."""
    z = t * t
    p = 1.0 / 25.0
    p = 1.0 / 23.0 - z * p
    p = 1.0 / 21.0 - z * p
    p = 1.0 / 19.0 - z * p
    p = 1.0 / 17.0 - z * p
    p = 1.0 / 15.0 - z * p
    p = 1.0 / 13.0 - z * p
    p = 1.0 / 11.0 - z * p
    p = 1.0 / 9.0 - z * p
    p = 1.0 / 7.0 - z * p
    p = 1.0 / 5.0 - z * p
    p = 1.0 / 3.0 - z * p
    return t - t * z * p
