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

Every decision is made per lane (a converged lane stops moving; a matrix is formed only for the lanes
that asked for it and are still iterating), so a lane's numbers do not depend on the other lanes of its
batch. One more thing makes that exact: a lane that converges while others iterate on is still
evaluated in the batch's further iterations (at its accepted state, with a zero increment), and those
evaluations would leave other bits in its rows than the evaluation it converged on; its evaluation
results are therefore kept when it converges and put back at the end of the step (_copy_evaluation).
The periodic refresh was every 8 steps; every 32 (run.SolverSettings) forms the matrix 0.053 instead
of 0.125 times per step on the main example, ~10 % less time, with envelopes within 2e-8 of the peak
of those at 8 on the three examples (the iteration tolerance's level).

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
    KEPT,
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
    A,
    Q,
    R,
    V,
)
from shaftcheck.solver.residual import newmark_rates, residual

# _nrt=False: no reference counting of the (many) array views; the kernels allocate nothing
_jit = njit(cache=True, error_model="numpy", nogil=True, _nrt=False, fastmath={"contract"})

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
    """Form and factor the iteration matrix of the lanes flagged STALE (to be refreshed and not yet
    converged in this step) at their current q, and install it for them.

    Expects the residual at the current q in L.coord[R]; restores it and q, v, a afterwards (the
    other evaluation results in L are those of the last perturbed column for the refreshed lanes)."""
    C = L.coord
    n = C.shape[1]
    fixed = sy.coord_flags[F_FIXED]
    flag = L.flag[STALE]  # flagged REFRESH and still iterating (solve_step)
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
    """Starting point of the iterations, with its v and a by the Newmark rule: the update with
    a_{n+1} extrapolated linearly from a_{n-1}, a_n (``extrapolate``) or held at a_n; prescribed
    coordinates move at their speed (v = v_n, a = 0)."""
    C = L.coord
    hq = 0.25 * h * h
    c0 = 4.0 / (h * h)
    c4 = 4.0 / h
    hh = 0.5 * h
    fixed = sy.coord_flags[F_FIXED]
    for i in range(C.shape[1]):
        q, v, a, qn, vn, an, ap = C[Q, i], C[V, i], C[A, i], C[QN, i], C[VN, i], C[AN, i], C[APREV, i]
        if fixed[i]:
            for p in range(W):
                q[p] = qn[p] + h * vn[p]
                v[p] = vn[p]
                a[p] = 0.0
        else:
            k3 = 3.0 if extrapolate else 2.0
            k1 = 1.0 if extrapolate else 0.0
            for p in range(W):
                qp = qn[p] + h * vn[p] + hq * (k3 * an[p] - k1 * ap[p])
                ai = c0 * (qp - qn[p]) - c4 * vn[p] - an[p]
                q[p] = qp
                a[p] = ai
                v[p] = vn[p] + hh * (an[p] + ai)


@_jit
def _copy_evaluation(L, W, n, restore):
    """Copy the evaluation results of the lanes with L.lane[GOING] = 1 into the kept rows, or back
    from them (``restore``): body, joint, spring and lane rows, and the coordinate rows R and DLAST."""
    mask = L.lane[GOING]
    _copy_rows(L.body, L.kept_body, mask, W, restore)
    _copy_rows(L.joint, L.kept_joint, mask, W, restore)
    for e in range(L.spring_T.shape[0]):
        _copy_lanes(L.spring_T[e], L.kept_spring[e], mask, W, restore)
    # every lane row but GOING (the mask itself)
    for r in range(L.lane.shape[0]):
        if r != GOING:
            _copy_lanes(L.lane[r], L.kept_lane[r], mask, W, restore)
    for i in range(n):
        _copy_lanes(L.coord[R, i], L.kept_coord[0, i], mask, W, restore)
        _copy_lanes(L.coord[DLAST, i], L.kept_coord[1, i], mask, W, restore)


@_jit
def _copy_rows(live, kept, mask, W, restore):
    for r in range(live.shape[0]):
        for k in range(live.shape[1]):
            _copy_lanes(live[r, k], kept[r, k], mask, W, restore)


@_jit
def _copy_lanes(live, kept, mask, W, restore):
    if restore:
        for p in range(W):
            live[p] = kept[p] if mask[p] != 0.0 else live[p]
    else:
        for p in range(W):
            kept[p] = live[p] if mask[p] != 0.0 else kept[p]


@_jit
def solve_step(sy, ice, cfg, L, W, h, t_new, force_refresh, extrapolate, status):
    """Advance every active lane by one step of size ``h`` to time ``t_new`` (module docstring).

    On return the coordinate rows Q, V, A hold the accepted states, DLAST the increment applied after
    the latest evaluation (whose kinematics and loads are left in L), L.evals the residual evaluations
    per lane; ``status`` [W] is set to ST_NEWTON / ST_COUPLING for lanes that did not converge.
    Returns (iterations of the batch, i.e. the largest over the lanes; times the matrix was formed).
    Every per-lane decision is arithmetic on lane rows, so that it vectorises too."""
    C = L.coord
    n = C.shape[1]
    staggered = cfg.coupling == COUPLING_STAGGERED and sy.n_torsional < n
    nt = sy.n_torsional
    fixed = sy.coord_flags[F_FIXED]
    isbeta = sy.coord_flags[F_BETA]
    act, conv, refresh, stale = L.flag[ACTIVE], L.flag[CONV], L.flag[REFRESH], L.flag[STALE]
    kept = L.flag[KEPT]
    rho_l, delta, hk, age = L.lane[RHO], L.lane[DELTA], L.lane[H_K], L.lane[RHO_AGE]
    dmax, qmax, bchg, bmax = L.lane[T0], L.lane[T1], L.lane[T2], L.lane[T3]
    going = L.lane[GOING]
    evals = L.evals
    c0 = 4.0 / (h * h)
    c4 = 4.0 / h
    hh = 0.5 * h
    tol = cfg.tol_q
    ctol = cfg.coupling_tol
    predict(sy, L, W, h, extrapolate)
    for p in range(W):
        conv[p] = not act[p]
        kept[p] = False
        evals[p] = 0
        delta[p] = np.inf
        refresh[p] = act[p] and (refresh[p] or force_refresh or hk[p] != h)
    iters = 0
    formed = 0
    any_kept = False
    for it in range(cfg.max_iter):
        iters = it + 1
        residual(sy, ice, L, W, h, t_new)
        # a lane whose matrix is formed in this iteration may not accept its state in it
        any_refresh = False
        for p in range(W):
            st = refresh[p] and not conv[p]
            stale[p] = st
            any_refresh = any_refresh or st
        if any_refresh:
            formed += 1
            refresh_matrix(sy, ice, L, W, h, t_new, staggered)
            for p in range(W):
                refresh[p] = False
        # dq = -K^-1 r on the free coordinates of the lanes still iterating (weight 1), 0 elsewhere
        for p in range(W):
            going[p] = 0.0 if conv[p] else 1.0
            dmax[p] = 0.0
            qmax[p] = 0.0
            bchg[p] = 0.0
            bmax[p] = 0.0
        for i in range(n):
            dq, r = C[DQ, i], C[R, i]
            if fixed[i]:
                for p in range(W):
                    dq[p] = 0.0
            else:
                for p in range(W):
                    dq[p] = -r[p] * going[p]
        lu_solve(L.K, C[DQ], n, W, nt if staggered else 0)
        # apply the increments (zero on lanes that had converged), with v and a by the Newmark rule;
        # the size of the increment, the largest angle and the inclinations' change per lane
        for i in range(n):
            q, v, a, qn, vn, an = C[Q, i], C[V, i], C[A, i], C[QN, i], C[VN, i], C[AN, i]
            dq, dl = C[DQ, i], C[DLAST, i]
            if fixed[i]:
                for p in range(W):
                    dl[p] = 0.0
                continue
            beta_row = isbeta[i]
            for p in range(W):
                d = dq[p]
                qi = q[p] + d
                ai = c0 * (qi - qn[p]) - c4 * vn[p] - an[p]
                q[p] = qi
                a[p] = ai
                v[p] = vn[p] + hh * (an[p] + ai)
                dl[p] = d
                ad = abs(d)
                dmax[p] = max(dmax[p], ad)
                qmax[p] = max(qmax[p], abs(qi))
                if beta_row:
                    bchg[p] = max(bchg[p], ad)
                    bmax[p] = max(bmax[p], abs(qi))
        # per-lane decision: accept when the estimated error of the new state is at most tol_q (or
        # the increment is at round-off level), not after a matrix refresh in this iteration, and
        # after one pass only where the matrix is known to be nearly exact (module docstring)
        one_pass = it == 0
        all_done = True
        for p in range(W):
            g = going[p] != 0.0
            d = dmax[p]
            finite = d <= 1e300
            rho_meas = d / delta[p] if delta[p] > 0.0 else 0.0
            rho = RHO_SAFETY * rho_l[p] if one_pass else rho_meas
            may = (not one_pass) or ((rho_l[p] <= RHO_ONE_PASS) and (age[p] < MEASURE_EVERY))
            err = d * rho / (1.0 - rho) if rho < 1.0 else np.inf
            roundoff = d <= ULP_FLOOR * (1.0 + qmax[p])
            ok = (roundoff or err <= tol) and may and (not stale[p]) and (it + 1 >= cfg.min_iter)
            ok = ok and ((not staggered) or bchg[p] <= ctol * bmax[p] + 1e-15)
            ok = ok or not finite
            status[p] = ST_NEWTON if (g and not finite and status[p] == ST_OK) else status[p]
            evals[p] += 1 if g else 0
            delta[p] = d if g else delta[p]
            measured = g and not one_pass
            rho_l[p] = rho_meas if measured else rho_l[p]
            age[p] = 0.0 if measured else age[p]
            refresh[p] = refresh[p] or (measured and rho_meas > 0.5 and not roundoff and finite)
            conv[p] = conv[p] or (g and ok)
            all_done = all_done and conv[p]
        if all_done:
            break
        # lanes that converged in this iteration while others go on: keep their evaluation results
        # (the next evaluations overwrite them; restored below), so that what a lane computes never
        # depends on the lanes it shares a batch with
        any_new = False
        for p in range(W):
            new = conv[p] and going[p] != 0.0
            going[p] = 1.0 if new else 0.0
            kept[p] = kept[p] or new
            any_new = any_new or new
        if any_new:
            any_kept = True
            _copy_evaluation(L, W, n, False)
    if any_kept:
        for p in range(W):
            going[p] = 1.0 if kept[p] else 0.0
        _copy_evaluation(L, W, n, True)
    for p in range(W):
        if act[p] and not conv[p] and status[p] == ST_OK:
            status[p] = ST_COUPLING if staggered else ST_NEWTON
        # a lane that needed more than two passes, or contracted poorly, gets a new matrix next step
        refresh[p] = act[p] and (evals[p] > 2 or rho_l[p] > cfg.rho_refresh)
        age[p] += 1.0
    return iters, formed
