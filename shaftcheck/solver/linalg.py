"""Lane-wise LU factorisation and solution of the Newton iteration matrix (compiled, numba).

The iteration matrix of a Newmark step, K = 4/h^2 M + 2/h C + K_s (+ the small load and geometric
terms), is dominated by the mass matrix and nearly symmetric positive definite, so Gaussian elimination
without pivoting is stable for it; without pivoting every lane follows the same elimination order,
and the loops run over lanes (the last, contiguous dimension of ``K[n, n, W]``).

Staggered coupling (the decoupling algorithm) uses the same storage: with ``split`` = the number of
torsional coordinates (> 0), the torsional block [0, split) and the inclination block [split, n) are
factored separately, the lower coupling block K[split:, :split] is left as it is, and ``solve`` does
one block Gauss–Seidel sweep: the torsion with the inclinations held, then the inclinations with the
new torsion (their right-hand side corrected by the coupling block). ``split = 0`` is the monolithic
solve of the whole matrix.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# _nrt=False: no reference counting of the (many) array views; the kernels allocate nothing
_jit = njit(cache=True, error_model="numpy", nogil=True, _nrt=False, fastmath={"contract"})


@_jit
def lu_factor(K, n, W, split):
    """Factor K[:n, :n, :W] in place (Doolittle, no pivoting), per block when ``split`` > 0."""
    for k in range(n):
        end = split if (split > 0 and k < split) else n
        Kkk = K[k, k]
        for i in range(k + 1, end):
            Kik = K[i, k]
            for p in range(W):
                Kik[p] = Kik[p] / Kkk[p]
            for j in range(k + 1, end):
                Kij = K[i, j]
                Kkj = K[k, j]
                for p in range(W):
                    Kij[p] -= Kik[p] * Kkj[p]


@_jit
def lu_solve(K, b, n, W, split):
    """Solve K x = b in place (b becomes x) with the factors of ``lu_factor``; with ``split`` > 0 one
    block Gauss–Seidel sweep (module docstring)."""
    end = split if split > 0 else n
    _solve_block(K, b, np.int64(0), end, W)
    if split > 0 and split < n:
        for i in range(split, n):
            bi = b[i]
            for j in range(split):
                Kij = K[i, j]
                bj = b[j]
                for p in range(W):
                    bi[p] -= Kij[p] * bj[p]
        _solve_block(K, b, split, n, W)


@_jit
def _solve_block(K, b, lo, hi, W):
    """Forward and back substitution on the diagonal block [lo, hi)."""
    for i in range(lo, hi):
        bi = b[i]
        for j in range(lo, i):
            Kij = K[i, j]
            bj = b[j]
            for p in range(W):
                bi[p] -= Kij[p] * bj[p]
    for i in range(hi - 1, lo - 1, -1):
        bi = b[i]
        for j in range(i + 1, hi):
            Kij = K[i, j]
            bj = b[j]
            for p in range(W):
                bi[p] -= Kij[p] * bj[p]
        Kii = K[i, i]
        for p in range(W):
            bi[p] = bi[p] / Kii[p]
