"""One implicit Newmark step for a batch of lanes: predictor, iteration matrix, Newton iterations.

The step solves r(q_{n+1}) = 0 with v and a from the average-acceleration rule (residual.py). The
iteration is a Newton method with a *held* iteration matrix (a chord method):

* the matrix K = dr/dq (which includes 4/h^2 M and 2/h C through the Newmark rule) is formed by
  finite differences of the residual, one coordinate at a time, and factored (linalg.py); it is kept
  from step to step and formed again every ``refresh_every`` steps, when the step size changes, or
  when a lane's iterations contract by less than ``rho_refresh`` per iteration;
* each iteration costs one residual evaluation and one back substitution; the contraction
  rho = |dq_k| / |dq_{k-1}| is measured, and a lane's step is accepted when the estimated error of
  its new state, |dq_k| rho / (1 - rho), is at most ``tol_q`` (or when the increment is at round-off
  level). A step may end after one iteration only where the matrix is known to be (nearly) exact
  (RHO_ONE_PASS); elsewhere every step takes at least two. The converged state solves the exact
  residual to round-off; the held matrix only changes how fast.

Every decision is made per lane (a converged lane stops moving; a refresh is stored only for the lanes
that asked for it), so a lane's numbers do not depend on the other lanes of its batch.

Staggered coupling: each iteration is one sweep of the decoupling algorithm (torsion with the
inclinations held, then the inclinations with the torsion updated; linalg.lu_solve with ``split``),
and a step also needs the inclinations' change in the sweep to be at most ``coupling_tol * |beta|``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from shaftcheck.solver.linalg import lu_factor, lu_solve
from shaftcheck.solver.records import (
    ACTIVE,
    AN,
    APREV,
    CONV,
    COUPLING_STAGGERED,
    DELTA,
    DLAST,
    DQ,
    F_BETA,
    F_FIXED,
    GOING,
    H_K,
    QN,
    QSAVE,
    R0,
    REFRESH,
    RHO,
    RHO_AGE,
    ST_COUPLING,
    ST_NEWTON,
    ST_OK,
    STALE,
    T0,
    T1,
    T2,
    T3,
    VN,
    Q,
    R,
)
from shaftcheck.solver.residual import newmark_rates, residual

# _nrt=False: no reference counting of the (many) array views; the kernels allocate nothing
_jit = njit(cache=True, error_model="numpy", nogil=True, _nrt=False)

# relative size of the finite-difference perturbation of a coordinate, h_j = FD_STEP * (1 + |q_j|)
FD_STEP = 1e-7
# round-off floor of an increment: a few ulps of the largest unwrapped angle
ULP_FLOOR = 8.0 * 2.220446049250313e-16
# A step is accepted after a single evaluation only on a lane whose iteration matrix is known to be
# exact to this contraction (a line without joint nonlinearity), measured within the last
# MEASURE_EVERY steps, and then with a safety factor on it. Elsewhere the chord iteration's error after
# one pass, rho |dq_1|, is not below round-off, and such errors, all of one sign, add up over the
# thousands of steps of a sequence (a 1e-12 rad per-step error moved peak torques by 1e-7).
RHO_ONE_PASS = 1e-6
MEASURE_EVERY = 8
RHO_SAFETY = 10.0


@_jit
def refresh_matrix(sy, ice, L, W, h, t, staggered):
    """Form and factor the iteration matrix of the lanes flagged REFRESH at their current q, and
    install it for them.

    Expects the residual at the current q in L.coord[R]; restores it and q, v, a afterwards (the
    other evaluation results in L are those of the last perturbed column for the refreshed lanes)."""
    C = L.coord
    n = C.shape[1]
    fixed = sy.coord_flags[F_FIXED]
    flag = L.flag[REFRESH]
    Kn = L.Knew
    for i in range(n):
        r0, r = C[R0, i], C[R, i]
        for p in range(W):
            r0[p] = r[p]
    for j in range(n):
        if fixed[j]:
            for i in range(n):
                col = Kn[i, j]
                one = 1.0 if i == j else 0.0
                for p in range(W):
                    col[p] = one
            continue
        qj, qs = C[Q, j], C[QSAVE, j]
        for p in range(W):
            qs[p] = qj[p]
            step = FD_STEP * (1.0 + abs(qj[p]))
            qj[p] = qj[p] + step if flag[p] else qj[p]
        newmark_rates(sy, L, h, W)
        residual(sy, ice, L, W, h, t)
        for i in range(n):
            col, r, r0 = Kn[i, j], C[R, i], C[R0, i]
            if fixed[i]:
                for p in range(W):
                    col[p] = 0.0
            else:
                for p in range(W):
                    d = qj[p] - qs[p]
                    col[p] = (r[p] - r0[p]) / d if d != 0.0 else 0.0
        for p in range(W):
            qj[p] = qs[p]
    newmark_rates(sy, L, h, W)
    for i in range(n):
        r0, r = C[R0, i], C[R, i]
        for p in range(W):
            r[p] = r0[p]
    lu_factor(Kn, n, W, sy.n_torsional if staggered else 0)
    K = L.K
    for i in range(n):
        for j in range(n):
            dst, src = K[i, j], Kn[i, j]
            for p in range(W):
                dst[p] = src[p] if flag[p] else dst[p]
    hk = L.lane[H_K]
    for p in range(W):
        hk[p] = h if flag[p] else hk[p]


@_jit
def predict(sy, L, W, h, extrapolate):
    """Starting point of the iterations: the Newmark update with a_{n+1} extrapolated linearly from
    a_{n-1}, a_n (``extrapolate``) or held at a_n; prescribed coordinates move at their speed."""
    C = L.coord
    hq = 0.25 * h * h
    fixed = sy.coord_flags[F_FIXED]
    for i in range(C.shape[1]):
        q, qn, vn, an, ap = C[Q, i], C[QN, i], C[VN, i], C[AN, i], C[APREV, i]
        if fixed[i]:
            for p in range(W):
                q[p] = qn[p] + h * vn[p]
        elif extrapolate:
            for p in range(W):
                q[p] = qn[p] + h * vn[p] + hq * (3.0 * an[p] - ap[p])
        else:
            for p in range(W):
                q[p] = qn[p] + h * vn[p] + 2.0 * hq * an[p]


@_jit
def solve_step(sy, ice, cfg, L, W, h, t_new, force_refresh, extrapolate, status):
    """Advance every active lane by one step of size ``h`` to time ``t_new`` (module docstring).

    On return the coordinate rows Q, V, A hold the accepted states, DLAST the increment applied after
    the latest evaluation (whose kinematics and loads are left in L), L.evals the residual evaluations
    per lane; ``status`` [W] is set to ST_NEWTON / ST_COUPLING for lanes that did not converge.
    Returns (iterations of the batch, i.e. the largest over the lanes; times the matrix was formed)."""
    C = L.coord
    n = C.shape[1]
    staggered = cfg.coupling == COUPLING_STAGGERED and sy.n_torsional < n
    nt = sy.n_torsional
    fixed = sy.coord_flags[F_FIXED]
    isbeta = sy.coord_flags[F_BETA]
    act, conv, refresh, stale = L.flag[ACTIVE], L.flag[CONV], L.flag[REFRESH], L.flag[STALE]
    rho_l, delta, hk, age = L.lane[RHO], L.lane[DELTA], L.lane[H_K], L.lane[RHO_AGE]
    evals = L.evals
    predict(sy, L, W, h, extrapolate)
    for p in range(W):
        conv[p] = not act[p]
        evals[p] = 0
        delta[p] = np.inf
        refresh[p] = act[p] and (refresh[p] or force_refresh or hk[p] != h)
    iters = 0
    formed = 0
    dmax, qmax, bchg, bmax = L.lane[T0], L.lane[T1], L.lane[T2], L.lane[T3]
    going = L.lane[GOING]
    for it in range(cfg.max_iter):
        iters = it + 1
        newmark_rates(sy, L, h, W)
        residual(sy, ice, L, W, h, t_new)
        # a lane whose matrix is formed in this iteration may not accept its state in it
        any_refresh = False
        for p in range(W):
            stale[p] = refresh[p] and not conv[p]
            any_refresh = any_refresh or stale[p]
        if any_refresh:
            formed += 1
            refresh_matrix(sy, ice, L, W, h, t_new, staggered)
            for p in range(W):
                refresh[p] = False
        # dq = -K^-1 r on the free coordinates of the lanes still iterating (weight 1) and 0 on the
        # others (weight 0: a product, not a condition, so that the loops vectorise)
        for p in range(W):
            going[p] = 0.0 if conv[p] else 1.0
        for i in range(n):
            dq, r = C[DQ, i], C[R, i]
            if fixed[i]:
                for p in range(W):
                    dq[p] = 0.0
            else:
                for p in range(W):
                    dq[p] = -r[p] * going[p]
        lu_solve(L.K, C[DQ], n, W, nt if staggered else 0)
        # increment size, largest angle, inclination change and largest inclination of each lane
        for p in range(W):
            dmax[p] = 0.0
            qmax[p] = 0.0
            bchg[p] = 0.0
            bmax[p] = 0.0
        for i in range(n):
            dq, q = C[DQ, i], C[Q, i]
            if isbeta[i]:
                for p in range(W):
                    d = abs(dq[p])
                    dmax[p] = max(dmax[p], d)
                    qmax[p] = max(qmax[p], abs(q[p]))
                    bchg[p] = max(bchg[p], d)
                    bmax[p] = max(bmax[p], abs(q[p]))
            else:
                for p in range(W):
                    dmax[p] = max(dmax[p], abs(dq[p]))
                    qmax[p] = max(qmax[p], abs(q[p]))
        all_done = True
        for p in range(W):
            if conv[p]:
                continue
            evals[p] += 1
            d = dmax[p]
            if not np.isfinite(d):
                status[p] = ST_NEWTON
                conv[p] = True
                continue
            if it > 0:
                rho = d / delta[p] if delta[p] > 0.0 else 0.0
                may = True
            else:
                rho = RHO_SAFETY * rho_l[p]
                may = rho_l[p] <= RHO_ONE_PASS and age[p] < MEASURE_EVERY
            delta[p] = d
            err = d * rho / (1.0 - rho) if rho < 1.0 else np.inf
            roundoff = d <= ULP_FLOOR * (1.0 + qmax[p])
            ok = (roundoff or err <= cfg.tol_q) and may and not stale[p]
            ok = ok and it + 1 >= cfg.min_iter
            if staggered:
                ok = ok and bchg[p] <= cfg.coupling_tol * bmax[p] + 1e-15
            if it > 0:
                rho_l[p] = rho
                age[p] = 0.0
                # a poor contraction above round-off: form the matrix again at this iterate
                if rho > 0.5 and not roundoff:
                    refresh[p] = True
            if ok:
                conv[p] = True
            else:
                all_done = False
        # apply the increments (zero for the lanes that had converged before this iteration)
        for i in range(n):
            q, dq, dl = C[Q, i], C[DQ, i], C[DLAST, i]
            for p in range(W):
                q[p] += dq[p]
                dl[p] = dq[p]
        if all_done:
            break
    newmark_rates(sy, L, h, W)
    for p in range(W):
        if act[p] and not conv[p] and status[p] == ST_OK:
            status[p] = ST_COUPLING if staggered else ST_NEWTON
        # a lane that needed more than two passes, or contracted poorly, gets a new matrix next step
        refresh[p] = act[p] and (evals[p] > 2 or rho_l[p] > cfg.rho_refresh)
        age[p] += 1.0
    return iters, formed
