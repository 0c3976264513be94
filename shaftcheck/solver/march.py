"""March a batch of lanes through time: steps, envelopes, phase snapshots, histories (compiled, numba).

One function serves every use: the settling run and the snapshot revolution of the periodic steady
state (one lane, with phase targets), the ice sequences of all phases of a grid point (many lanes in
lockstep) and the recorded histories of ``simulate`` and the worst cases (one lane, recording).

Envelopes. After each accepted step the spring torques, inclinations and the propeller and prime-mover
speeds update their extrema. With ``Settings.hermite`` the extremum *between* two steps is taken from
the cubic Hermite interpolant through the values and rates at both ends (for a torque
T = k (theta_a - theta_b) + c (omega_a - omega_b) the rate is k (omega_a - omega_b) + c (alpha_a -
alpha_b)): where the rate changes sign within the step, its root and the interpolant's value there are
computed in closed form. The interpolant is exact for cubics and errs by (omega h)^4 / 384 of a
sinusoid's amplitude, so a peak between two steps is no longer cut off (at 20 steps per period a
sampled peak under-reads by up to 1 - cos(pi/20) = 1.2 % of that component). Without it the extrema
are those at the steps (the first kernel's definition; the regression fixture uses it).

Phase snapshots (one lane): before each step, every target angle of the phase-reference body that the
coming step would pass is reached by a side step of the right length from the current state, in a
separate lane record; the march itself goes on with full steps, so its trajectory does not depend on
the targets.

Status per lane (records.ST_*): a lane that fails stops (the others go on); a lane that stalls keeps
its envelope up to standstill (the rules take the largest torque of the speed drop).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from shaftcheck.solver.lanemath import SINCOS_LIMIT
from shaftcheck.solver.linalg import lu_factor, lu_solve
from shaftcheck.solver.newton import ULP_FLOOR, solve_step
from shaftcheck.solver.records import (
    ACTIVE,
    AL,
    AN,
    APREV,
    B_COORD,
    B_MAX,
    B_MIN,
    B_PREV,
    B_PREVD,
    BETA_MAX,
    C_EVALS,
    C_STATUS,
    C_STEPS,
    C_SWEEPS,
    CONTROL_FIXED_SPEED,
    CONTROL_SPEED,
    DAL,
    DLAST,
    DOM,
    DQ,
    DTH,
    EN,
    END_T,
    F_BETA,
    F_FIXED,
    HYDRO_T,
    ICE_M,
    ICE_T,
    J_BCOORD,
    J_BETA,
    MOTOR_DT,
    MOTOR_T,
    MT_MAX,
    MW_MIN,
    OM,
    PW_MIN,
    QN,
    R0,
    S_ABS,
    S_MAX,
    S_MIN,
    S_PREV,
    S_PREVD,
    S_TABS,
    SAT,
    ST_ANGLE_RANGE,
    ST_BETA_RANGE,
    ST_NONFINITE,
    ST_OK,
    ST_STALL,
    ST_STALLED,
    ST_STEP_LIMIT,
    T0,
    T1,
    T2,
    T3,
    TH,
    TH_P0,
    VN,
    ZN,
    A,
    E,
    Q,
    R,
    V,
    Z,
)
from shaftcheck.solver.residual import correct_accepted, residual

# _nrt=False: no reference counting of the (many) array views; the kernels allocate nothing
_jit = njit(cache=True, error_model="numpy", nogil=True, _nrt=False, fastmath={"contract"})


@_jit
def hermite_extremum(y0, d0, y1, d1, h):
    """Extremum between two steps from the cubic Hermite interpolant through (0, y0, d0), (h, y1, d1).

    p(s) = y0 + s h d0 + s^2 A + s^3 B, A = 3 (y1 - y0) - h (2 d0 + d1), B = 2 (y0 - y1) + h (d0 + d1),
    s in [0, 1]. Where the rate changes sign inside the step, the extremum lies near the root of the
    rate's linear interpolation, s = d0 / (d0 - d1); the interpolant's value there is returned (its
    error against the interpolant's true extremum is of second order in the root's offset, below 1e-9
    of the amplitude at 20 steps per period). Elsewhere y1 is returned. Returns (value, s)."""
    found = d0 * d1 < 0.0
    s = d0 / (d0 - d1) if found else 1.0
    A_ = 3.0 * (y1 - y0) - h * (2.0 * d0 + d1)
    B_ = 2.0 * (y0 - y1) + h * (d0 + d1)
    value = y0 + s * (h * d0 + s * (A_ + s * B_))
    return (value if found else y1), s


@_jit
def consistent_acceleration(sy, ice, L, W, t):
    """a = -M(q)^-1 (h + f - Q)(q, v) for every lane (prescribed coordinates: a = 0).

    The residual is linear in a with the mass matrix as its coefficient, so M is formed exactly by
    unit changes of a, one coordinate at a time (in L.Knew; L.K is not touched). The controller state
    is the lane rows Z, E."""
    C = L.coord
    n = C.shape[1]
    X = L.lane
    fixed = sy.coord_flags[F_FIXED]
    Kn = L.Knew
    for p in range(W):
        X[ZN, p] = X[Z, p]
        X[EN, p] = X[E, p]
    for i in range(n):
        a = C[A, i]
        for p in range(W):
            a[p] = 0.0
    residual(sy, ice, L, W, 0.0, t)
    for i in range(n):
        r0, r = C[R0, i], C[R, i]
        for p in range(W):
            r0[p] = r[p]
    for j in range(n):
        aj = C[A, j]
        if fixed[j]:
            for i in range(n):
                col = Kn[i, j]
                one = 1.0 if i == j else 0.0
                for p in range(W):
                    col[p] = one
            continue
        for p in range(W):
            aj[p] = 1.0
        residual(sy, ice, L, W, 0.0, t)
        for i in range(n):
            col, r, r0 = Kn[i, j], C[R, i], C[R0, i]
            zero = fixed[i]
            for p in range(W):
                col[p] = 0.0 if zero else r[p] - r0[p]
        for p in range(W):
            aj[p] = 0.0
    lu_factor(Kn, n, W, np.int64(0))
    for i in range(n):
        dq, r0 = C[DQ, i], C[R0, i]
        zero = fixed[i]
        for p in range(W):
            dq[p] = 0.0 if zero else -r0[p]
    lu_solve(Kn, C[DQ], n, W, np.int64(0))
    for i in range(n):
        a, dq, dl = C[A, i], C[DQ, i], C[DLAST, i]
        for p in range(W):
            a[p] = dq[p]
            dl[p] = 0.0
    # leave the evaluation results of the state itself in L
    residual(sy, ice, L, W, 0.0, t)


@_jit
def static_equilibrium(sy, ice, L, hold, hold_beta, tol_q, tol_r, max_iter):
    """Newton on the quasi-static residual (a = 0, v as given) of lane 0 with coordinate ``hold`` (and,
    with ``hold_beta``, the moving inclinations) held (``ice`` must be switched off); the Jacobian by
    finite differences (exact to ~1e-8).
    Converged: the correction below ``tol_q`` [rad] (or at the round-off of the angles) and the largest
    residual below ``tol_r`` [N*m]; a step that makes the sum of squared residuals grow is halved (at
    most 30 times). Returns (iterations, converged, largest residual [N*m], its coordinate, last correction
    [rad])."""
    C = L.coord
    n = C.shape[1]
    fixed = sy.coord_flags[F_FIXED]
    isb = sy.coord_flags[F_BETA]
    Kn = L.Knew
    one = np.int64(1)  # (a literal argument would make numba compile another specialisation)
    zero = np.int64(0)
    for i in range(n):
        C[A, i, 0] = 0.0
    rmax = np.inf
    kmax = -1
    dmax = np.inf
    for it in range(max_iter):
        residual(sy, ice, L, one, 0.0, 0.0)
        rmax = 0.0
        kmax = -1
        for i in range(n):
            C[R0, i, 0] = C[R, i, 0]
            if i != hold and not (fixed[i] or (hold_beta and isb[i])) and abs(C[R0, i, 0]) > rmax:
                rmax = abs(C[R0, i, 0])
                kmax = i
        for j in range(n):
            if j == hold or (fixed[j] or (hold_beta and isb[j])):
                for i in range(n):
                    Kn[i, j, 0] = 1.0 if i == j else 0.0
                continue
            qj = C[Q, j, 0]
            C[Q, j, 0] = qj + 1e-7 * (1.0 + abs(qj))
            residual(sy, ice, L, one, 0.0, 0.0)
            d = C[Q, j, 0] - qj
            for i in range(n):
                held = i == hold or (fixed[i] or (hold_beta and isb[i]))
                Kn[i, j, 0] = 0.0 if held else (C[R, i, 0] - C[R0, i, 0]) / d
            C[Q, j, 0] = qj
        lu_factor(Kn, n, one, zero)
        for i in range(n):
            C[DQ, i, 0] = 0.0 if (i == hold or (fixed[i] or (hold_beta and isb[i]))) else -C[R0, i, 0]
        lu_solve(Kn, C[DQ], n, one, zero)
        dmax = 0.0
        qmax = 0.0
        for i in range(n):
            C[QN, i, 0] = C[Q, i, 0]
            C[Q, i, 0] += C[DQ, i, 0]
            dmax = max(dmax, abs(C[DQ, i, 0]))
            qmax = max(qmax, abs(C[Q, i, 0]))
        if not np.isfinite(dmax):
            return it + 1, False, rmax, kmax, dmax
        if (dmax < tol_q or dmax <= ULP_FLOOR * (1.0 + qmax)) and rmax < tol_r:
            return it + 1, True, rmax, kmax, dmax
        # backtracking: halve the step while it makes the sum of squared residual torques grow (a descent
        # direction for it, whatever the scaling; the joints'
        # secondary moments make the equilibrium strongly nonlinear when the twist is many radians)
        lam = 1.0
        r2 = 0.0
        for i in range(n):
            if i != hold and not (fixed[i] or (hold_beta and isb[i])):
                r2 += C[R0, i, 0] * C[R0, i, 0]
        for _ in range(30):
            residual(sy, ice, L, one, 0.0, 0.0)
            rnew = 0.0
            for i in range(n):
                if i != hold and not (fixed[i] or (hold_beta and isb[i])):
                    rnew += C[R, i, 0] * C[R, i, 0]
            # (not once the residual meets its tolerance: then only round-off is left in it)
            if rnew <= r2 or lam < 1e-6 or rmax < tol_r:
                break
            lam *= 0.5
            for i in range(n):
                C[Q, i, 0] = C[QN, i, 0] + lam * C[DQ, i, 0]
        dmax *= lam
    return max_iter, False, rmax, kmax, dmax


@_jit
def _accept(sy, cfg, L, En, W, h, t_new, include, first):
    """Accepted-state quantities of every lane and their envelopes (updated for every lane: the
    envelope of a lane that has ended is taken from its final copy, see ``_finish``).

    ``include``: update the envelopes (False for the first state in steps mode). ``first``: the state
    is the march's initial one (no interpolation before it). Spring torques and inclinations take the
    extrema between the steps when cfg.hermite; speeds and the prime-mover torque are taken at the
    steps."""
    hermite = cfg.hermite and not first
    B = L.body
    C = L.coord
    X = L.lane
    S = En.spring
    for e in range(sy.spring_i.shape[0]):
        ba = sy.spring_i[e, 0]
        bb = sy.spring_i[e, 1]
        k = sy.spring_f[e, 0]
        c = sy.spring_f[e, 1]
        sT = L.spring_T[e]
        dtha, dthb, doma, domb = B[DTH, ba], B[DTH, bb], B[DOM, ba], B[DOM, bb]
        oma, omb, ala, alb, dala, dalb = B[OM, ba], B[OM, bb], B[AL, ba], B[AL, bb], B[DAL, ba], B[DAL, bb]
        pT, pTd = S[S_PREV, e], S[S_PREVD, e]
        emax, emin, eabs, etab = S[S_MAX, e], S[S_MIN, e], S[S_ABS, e], S[S_TABS, e]
        for p in range(W):
            T = sT[p] + k * (dtha[p] - dthb[p]) + c * (doma[p] - domb[p])
            Td = k * (oma[p] + doma[p] - omb[p] - domb[p]) + c * (ala[p] + dala[p] - alb[p] - dalb[p])
            sT[p] = T
            y0 = pT[p]
            d0 = pTd[p]
            pT[p] = T
            pTd[p] = Td
            if include:
                ym, s = hermite_extremum(y0, d0, T, Td, h) if hermite else (T, 1.0)
                emax[p] = max(emax[p], max(T, ym))
                emin[p] = min(emin[p], min(T, ym))
                aT = abs(T)
                aym = abs(ym)
                big = max(aT, aym)
                t_here = t_new - (1.0 - s) * h if aym > aT else t_new
                old_abs = eabs[p]
                old_t = etab[p]
                better = big > old_abs
                eabs[p] = big if better else old_abs
                etab[p] = t_here if better else old_t
    Bt = En.beta
    for j in range(sy.joint_i.shape[0]):
        bc = sy.joint_i[j, J_BCOORD]
        bmax, bmin = Bt[B_MAX, j], Bt[B_MIN, j]
        if bc < 0:
            held = sy.joint_f[j, J_BETA]
            if include:
                for p in range(W):
                    bmax[p] = max(bmax[p], held)
                    bmin[p] = min(bmin[p], held)
            continue
        q, v = C[Q, bc], C[V, bc]
        pb, pbd = Bt[B_PREV, j], Bt[B_PREVD, j]
        for p in range(W):
            y1 = q[p]
            d1 = v[p]
            y0 = pb[p]
            d0 = pbd[p]
            pb[p] = y1
            pbd[p] = d1
            if include:
                ym, _s = hermite_extremum(y0, d0, y1, d1, h) if hermite else (y1, 1.0)
                bmax[p] = max(bmax[p], max(y1, ym))
                bmin[p] = min(bmin[p], min(y1, ym))
    EL = En.lane
    pbody = sy.prop_body
    mbody = sy.motor_body
    held_z = sy.control != CONTROL_SPEED
    # a fixed-speed drive applies whatever torque holds its coordinate at the prescribed speed: the
    # residual of that coordinate, which the iteration does not drive to zero (residual.py: inertia,
    # springs and dampers less the applied torques), at the latest evaluation (the increment applied
    # after it is at the iteration's tolerance, i.e. below 1e-4 N*m on any realistic stiffness)
    fixed_speed = sy.control == CONTROL_FIXED_SPEED
    reaction = C[R, max(sy.body_i[mbody, B_COORD], 0)]
    hh = 0.5 * h
    w_ref = sy.w_ref
    omp, domp = B[OM, pbody], B[DOM, pbody]
    omm, domm = B[OM, mbody], B[DOM, mbody]
    Tm_, dTm, zn, en, sat = X[MOTOR_T], X[MOTOR_DT], X[ZN], X[EN], X[SAT]
    pwmin, mwmin, mtmax = EL[PW_MIN], EL[MW_MIN], EL[MT_MAX]
    z_, e_ = X[Z], X[E]
    for p in range(W):
        wp = omp[p] + domp[p]
        wm = omm[p] + domm[p]
        Tm = reaction[p] if fixed_speed else Tm_[p] + dTm[p] * domm[p]
        Tm_[p] = Tm
        if include:
            pwmin[p] = min(pwmin[p], wp)
            mwmin[p] = min(mwmin[p], wm)
            mtmax[p] = max(mtmax[p], Tm)
        # controller state at the accepted speed (trapezoidal integral unless at the torque limit);
        # the march's initial state keeps the state it was given
        if not first:
            e = w_ref - wm
            zi = zn[p] + hh * (en[p] + e)
            znp = zn[p]
            keep = held_z | (sat[p] != 0.0)
            z_[p] = znp if keep else zi
            e_[p] = e


@_jit
def _finish(En, F, p):
    """Copy lane p's envelope into the final envelope F (the lane has ended)."""
    for r in range(En.spring.shape[0]):
        for e in range(En.spring.shape[1]):
            F.spring[r, e, p] = En.spring[r, e, p]
    for r in range(En.beta.shape[0]):
        for j in range(En.beta.shape[1]):
            F.beta[r, j, p] = En.beta[r, j, p]
    for r in range(En.lane.shape[0]):
        F.lane[r, p] = En.lane[r, p]
    for r in range(En.count.shape[0]):
        F.count[r, p] = En.count[r, p]


@_jit
def _check_lanes(sy, L, En, F, W, t_new, ice_on, phi_end, min_prop_speed):
    """State checks after a step (finite, inclination range, angle range, propeller speed) and the end
    of the sequence; ends lanes (inactive, envelope copied to F). Returns the number of active lanes."""
    C = L.coord
    B = L.body
    X = L.lane
    act = L.flag[ACTIVE]
    nan, bmin, bmax, amax = X[T0], X[T1], X[T2], X[T3]
    isbeta = sy.coord_flags[F_BETA]
    for p in range(W):
        nan[p] = 0.0
        bmin[p] = np.inf
        bmax[p] = -np.inf
        amax[p] = 0.0
    for i in range(C.shape[1]):
        q, v = C[Q, i], C[V, i]
        for p in range(W):
            nan[p] += (q[p] - q[p]) + (v[p] - v[p])  # NaN for a non-finite value, else 0
            amax[p] = max(amax[p], abs(q[p]))
        if isbeta[i]:
            for p in range(W):
                bmin[p] = min(bmin[p], q[p])
                bmax[p] = max(bmax[p], q[p])
    pbody = sy.prop_body
    finite_end = ice_on and phi_end < 1e299
    status = En.count[C_STATUS]
    left = 0
    for p in range(W):
        if not act[p]:
            continue
        if nan[p] != 0.0:
            status[p] = ST_NONFINITE
            act[p] = False
        elif bmin[p] <= 0.0 or bmax[p] >= BETA_MAX:
            status[p] = ST_BETA_RANGE
            act[p] = False
        elif amax[p] > 0.5 * SINCOS_LIMIT:
            status[p] = ST_ANGLE_RANGE
            act[p] = False
        elif B[OM, pbody, p] + B[DOM, pbody, p] <= min_prop_speed:
            status[p] = ST_STALLED if finite_end else ST_STALL
            act[p] = False
        elif finite_end and B[TH, pbody, p] + B[DTH, pbody, p] - X[TH_P0, p] >= phi_end:
            act[p] = False
        if not act[p]:
            En.lane[END_T, p] = t_new
            _finish(En, F, p)
        else:
            left += 1
    return left


@_jit
def _record(sy, L, rec, irec, t):
    """Append lane 0's accepted state to the record."""
    C = L.coord
    rec.t[irec] = t
    for i in range(C.shape[1]):
        rec.q[irec, i] = C[Q, i, 0]
        rec.v[irec, i] = C[V, i, 0]
    for e in range(sy.spring_i.shape[0]):
        rec.spring_T[irec, e] = L.spring_T[e, 0]
    rec.loads[irec, 0] = L.lane[MOTOR_T, 0]
    rec.loads[irec, 1] = L.lane[ICE_T, 0]
    rec.loads[irec, 2] = L.lane[ICE_M, 0]
    rec.loads[irec, 3] = L.lane[HYDRO_T, 0]


@_jit
def _start_side_step(src, dst):
    """Put lane 0 of ``src`` (its accepted state) into lane 0 of ``dst`` as the start of a step."""
    S, D = src.coord, dst.coord
    for i in range(S.shape[1]):
        for row in (Q, V, A):
            D[row, i, 0] = S[row, i, 0]
        D[QN, i, 0] = S[Q, i, 0]
        D[VN, i, 0] = S[V, i, 0]
        D[AN, i, 0] = S[A, i, 0]
        D[APREV, i, 0] = S[APREV, i, 0]
    for row in (Z, E, TH_P0):
        dst.lane[row, 0] = src.lane[row, 0]
    dst.lane[ZN, 0] = src.lane[Z, 0]
    dst.lane[EN, 0] = src.lane[E, 0]
    dst.flag[ACTIVE, 0] = True


@_jit
def march(sy, ice, cfg, L, S, En, F, W, t0, nsteps, phi_end, snaps, stop_after_targets, rec):
    """March the active lanes of L from time t0 for at most ``nsteps`` steps of cfg.dt (module
    docstring). L holds the initial states (q, v, a consistent, z, e) and, for an ice run, each lane's
    first-impact angle; En (working) and F (final) are reset by the caller, and every lane's envelope is
    in F when the march returns. ``phi_end``: with the ice on, a lane ends when its
    propeller has turned that far since its first impact (1e300: no end). ``snaps``: phase targets of
    lane 0 (side steps in S); ``stop_after_targets``: end once all are captured. ``rec``: histories of
    lane 0. Returns (time, steps, snapshots taken, records taken, iterations of the batch summed over
    the steps, times the iteration matrix was formed)."""
    h = cfg.dt
    C = L.coord
    B = L.body
    X = L.lane
    n = C.shape[1]
    act = L.flag[ACTIVE]
    count = En.count
    nsnap = snaps.targets.shape[0]
    rb = sy.phase_body
    mb = sy.motor_body
    ice_on = ice.on
    # the initial state: its evaluation results and the envelopes' start values
    for p in range(W):
        X[ZN, p] = X[Z, p]
        X[EN, p] = X[E, p]
    residual(sy, ice, L, W, 0.0, t0)
    for i in range(n):
        dl = C[DLAST, i]
        for p in range(W):
            dl[p] = 0.0
    correct_accepted(sy, L, W, h)
    yes = np.bool_(True)  # (literal arguments would make numba compile more specialisations)
    no = np.bool_(False)
    one = np.int64(1)
    _accept(sy, cfg, L, En, W, h, t0, cfg.hermite, yes)
    irec = 0
    if rec.every > 0:
        _record(sy, L, rec, irec, t0)
        irec += 1
    t = t0
    step = 0
    isnap = 0
    iters_total = 0
    formed_total = 0
    side_status = S.status
    while step < nsteps:
        # phase snapshots: side steps from the current state onto each target inside the coming step
        while isnap < nsnap:
            th_r = B[TH, rb, 0] + B[DTH, rb, 0]
            w_r = B[OM, rb, 0] + B[DOM, rb, 0]
            target = snaps.targets[isnap]
            if w_r <= 0.0 or th_r + w_r * h < target:
                break
            frac = min(max((target - th_r) / (w_r * h), 0.0), 1.0)
            if frac * h < 1e-12:
                for i in range(n):
                    snaps.q[isnap, i] = C[Q, i, 0]
                    snaps.v[isnap, i] = C[V, i, 0]
                snaps.z[isnap] = X[Z, 0]
                snaps.e[isnap] = X[E, 0]
                snaps.t[isnap] = t
                snaps.phase[isnap] = th_r
            else:
                hs = frac * h
                _start_side_step(L, S)
                side_status[0] = ST_OK
                solve_step(sy, ice, cfg, S, one, hs, t + hs, yes, no, side_status)
                if side_status[0] != ST_OK:
                    count[C_STATUS, 0] = side_status[0]
                    En.lane[END_T, 0] = t
                    act[0] = False
                    _finish(En, F, 0)
                    return t, step, isnap, irec, iters_total, formed_total
                correct_accepted(sy, S, one, hs)
                for i in range(n):
                    snaps.q[isnap, i] = S.coord[Q, i, 0]
                    snaps.v[isnap, i] = S.coord[V, i, 0]
                e = sy.w_ref - (S.body[OM, mb, 0] + S.body[DOM, mb, 0])
                held = sy.control != CONTROL_SPEED or S.lane[SAT, 0] != 0.0
                snaps.z[isnap] = S.lane[ZN, 0] if held else S.lane[ZN, 0] + 0.5 * hs * (S.lane[EN, 0] + e)
                snaps.e[isnap] = e
                snaps.t[isnap] = t + hs
                snaps.phase[isnap] = S.body[TH, rb, 0] + S.body[DTH, rb, 0]
            isnap += 1
        if stop_after_targets and nsnap > 0 and isnap == nsnap:
            break
        any_active = False
        for p in range(W):
            any_active = any_active or act[p]
        if not any_active:
            break
        for i in range(n):
            q, v, a, qn, vn, an, ap = C[Q, i], C[V, i], C[A, i], C[QN, i], C[VN, i], C[AN, i], C[APREV, i]
            for p in range(W):
                ap[p] = an[p] if step > 0 else a[p]
                qn[p] = q[p]
                vn[p] = v[p]
                an[p] = a[p]
        for p in range(W):
            X[ZN, p] = X[Z, p]
            X[EN, p] = X[E, p]
        force = cfg.refresh_every > 0 and step % cfg.refresh_every == 0
        iters, formed = solve_step(sy, ice, cfg, L, W, h, t + h, force, step > 0, count[C_STATUS])
        iters_total += iters
        formed_total += formed
        for p in range(W):
            if act[p]:
                count[C_EVALS, p] += L.evals[p]
                count[C_SWEEPS, p] = max(count[C_SWEEPS, p], L.evals[p])
                if count[C_STATUS, p] != ST_OK:
                    # the iterations failed: the lane ends at the start of this step
                    act[p] = False
                    En.lane[END_T, p] = t
                    _finish(En, F, p)
        correct_accepted(sy, L, W, h)
        _accept(sy, cfg, L, En, W, h, t + h, yes, no)
        t += h
        step += 1
        for p in range(W):
            if act[p]:
                count[C_STEPS, p] = step
        left = _check_lanes(sy, L, En, F, W, t, ice_on, phi_end, cfg.min_prop_speed)
        if rec.every > 0 and step % rec.every == 0 and irec < rec.t.shape[0]:
            _record(sy, L, rec, irec, t)
            irec += 1
        if left == 0:
            break
    for p in range(W):
        if act[p]:
            if ice_on and phi_end < 1e299:
                count[C_STATUS, p] = ST_STEP_LIMIT
                act[p] = False
            En.lane[END_T, p] = t
            _finish(En, F, p)
    return t, step, isnap, irec, iters_total, formed_total
