"""Nonlinear Newmark integration (average acceleration) with full Newton iterations, compiled with numba.

Per step n -> n+1 with gamma = 1/2, beta_N = 1/4 (trapezoidal rule, unconditionally stable, no
numerical damping, period error ~ (omega dt)^2 / 12):

    a(q) = 4 (q - q_n) / dt^2 - 4 v_n / dt - a_n,       v(q) = v_n + dt/2 (a_n + a(q))
    r(q) = M(q) a(q) + h(q, v) + f(q, v) - Q(t, q, v) = 0
    K_T = 4/dt^2 M + 2/dt dr/dv + dr/dq,                K_T dq = -r

Two ways of solving r = 0 for the coupled torsion–inclination problem:

* ``COUPLING_MONOLITHIC``: Newton on all free coordinates at once (the reference).
* ``COUPLING_STAGGERED``: the decoupling algorithm — alternate a Newton solve of the torsional block
  with the inclinations held and a Newton solve of the inclination block with the torsion held, until
  the inclinations change by at most ``coupling_tol * |beta|`` (block Gauss–Seidel; converged, it
  is the monolithic solution of the same step).

Coordinates flagged in ``fixed`` are prescribed (a prime mover at fixed speed): q = q_n + dt v_n.

Status codes returned by the kernels (turned into typed errors by shaftcheck.solver.run):
0 ok, 1 Newton not converged, 2 coupling not converged, 3 propeller speed reversal/stall,
4 inclination out of range, 5 non-finite state, 6 step limit reached before the sequence ended,
7 the ice stalled the propeller (not a failure: the envelopes up to standstill are kept).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from shaftcheck.solver.dynamics import (
    N_EXTRAS,
    X_MOTOR_T,
    X_TH_PROP,
    X_TH_REF,
    X_W_MOTOR,
    X_W_PROP,
    X_W_REF,
    assemble,
    assemble_into,
    body_jets,
    make_workspace,
)
from shaftcheck.solver.system import J_BCOORD, L_PROP_BODY

_jit = njit(cache=True, nogil=True, error_model="numpy")

COUPLING_MONOLITHIC = 0
COUPLING_STAGGERED = 1

ST_OK = 0
ST_NEWTON = 1
ST_COUPLING = 2
ST_STALL = 3
ST_BETA_RANGE = 4
ST_NONFINITE = 5
ST_STEP_LIMIT = 6
ST_STALLED = 7  # not a failure: the ice sequence stalled the propeller; envelopes up to standstill

BETA_MAX = np.pi / 4.0


@_jit
def solve_small(A, b):
    """Solve A x = b by Gaussian elimination with partial pivoting (A, b overwritten; returns x)."""
    x = np.empty(b.size)
    solve_small_into(A, b, b.size, x)
    return x


@_jit
def solve_small_into(A, b, n, x):
    """Solve the leading n x n block A x = b in place (A, b overwritten, x written).

    For the few-coordinate systems of a shaft line this is several times faster than a LAPACK call
    from compiled code. A zero pivot returns non-finite values, which the caller treats as failure."""
    for k in range(n):
        p = k
        amax = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > amax:
                amax = abs(A[i, k])
                p = i
        if p != k:
            for j in range(n):
                tmp = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = tmp
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
        piv = A[k, k]
        for i in range(k + 1, n):
            f = A[i, k] / piv
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]
                b[i] -= f * b[k]
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, n):
            acc -= A[i, j] * x[j]
        x[i] = acc / A[i, i]


@_jit
def _newton(
    q,
    q_n,
    v_n,
    a_n,
    dt,
    free,
    sysargs,
    ice,
    ice_dphi,
    ice_on,
    th_p0,
    psi_c,
    z_n,
    e_n,
    tol_q,
    tol_r,
    max_iter,
    ice_w,
    t_new,
    ws,
):
    """Newton iterations on the coordinates where ``free`` is True; q is updated in place.

    Returns (iterations, converged, last residual norm). The spring torques and extras left in the
    workspace (ws[9], ws[10]) are those of the last evaluation, i.e. at q before the final increment
    (<= tol_q), which changes a spring torque by at most k * tol_q (1e-4 N*m for k = 1 MN*m/rad,
    tol_q = 1e-10 rad): saving an extra evaluation per step is worth that."""
    body_i, body_f, joint_i, joint_f, spring_i, spring_f, Cg, load_i, load_f, curve, harm = sysargs
    n = q.size
    sel, a, v, rs, Ks, dq = ws[24], ws[25], ws[26], ws[27], ws[28], ws[29]
    M, rest, Kq, Cv = ws[5], ws[6], ws[7], ws[8]
    nf = 0
    for i in range(n):
        if free[i]:
            sel[nf] = i
            nf += 1
    c0 = 4.0 / (dt * dt)
    c1 = 2.0 / dt
    rnorm = np.inf
    for it in range(max_iter):
        for i in range(n):
            a[i] = c0 * (q[i] - q_n[i]) - 4.0 / dt * v_n[i] - a_n[i]
            v[i] = v_n[i] + 0.5 * dt * (a_n[i] + a[i])
        assemble_into(
            q,
            v,
            a,
            body_i,
            body_f,
            joint_i,
            joint_f,
            spring_i,
            spring_f,
            Cg,
            load_i,
            load_f,
            curve,
            harm,
            ice,
            ice_dphi,
            ice_on,
            th_p0,
            psi_c,
            z_n,
            e_n,
            dt,
            True,
            ice_w,
            t_new,
            ws,
        )
        rnorm = 0.0
        for ii in range(nf):
            i = sel[ii]
            ri = rest[i]
            for j in range(n):
                ri += M[i, j] * a[j]
            rs[ii] = -ri
            if abs(ri) > rnorm:
                rnorm = abs(ri)
            for jj in range(nf):
                j = sel[jj]
                Ks[ii, jj] = c0 * M[i, j] + c1 * Cv[i, j] + Kq[i, j]
        if not np.isfinite(rnorm):
            return it + 1, False, rnorm
        solve_small_into(Ks, rs, nf, dq)
        dmax = 0.0
        qmax = 0.0
        for ii in range(nf):
            q[sel[ii]] += dq[ii]
            if abs(dq[ii]) > dmax:
                dmax = abs(dq[ii])
            if abs(q[sel[ii]]) > qmax:
                qmax = abs(q[sel[ii]])
        if not np.isfinite(dmax):
            return it + 1, False, rnorm
        # unwrapped angles grow with time: an increment below a few ulps of |q| is round-off
        floor = 8.0 * 2.220446049250313e-16 * (1.0 + qmax)
        if dmax <= max(tol_q, floor) and rnorm <= tol_r:
            return it + 1, True, rnorm
        if dmax <= floor:
            return it + 1, True, rnorm
    return max_iter, False, rnorm


@_jit
def newmark_step(
    q_n,
    v_n,
    a_n,
    z_n,
    e_n,
    dt,
    fixed,
    beta_mask,
    coupling,
    coupling_tol,
    sysargs,
    ice,
    ice_dphi,
    ice_on,
    th_p0,
    psi_c,
    tol_q,
    tol_r,
    max_iter,
    max_coupling,
    ice_w,
    t_new,
    ws,
    free_all,
    free_t,
    free_b,
):
    """One Newmark step. Returns (q, v, a, z, e, spring_T, extras, newton_iters, coupling_iters, status);
    spring_T and extras are views into the workspace (valid until the next step)."""
    _body_i, _body_f, _joint_i, _joint_f, _spring_i, _spring_f, _Cg, _load_i, _load_f, _curve, _harm = sysargs
    n = q_n.size
    q = q_n + dt * v_n + 0.25 * dt * dt * a_n  # predictor: constant-acceleration extrapolation (bounded)
    for i in range(n):
        if fixed[i]:
            q[i] = q_n[i] + dt * v_n[i]
    has_beta = False
    for i in range(n):
        if beta_mask[i] and not fixed[i]:
            has_beta = True
    iters = 0
    citers = 0
    status = 0
    spring_T = ws[9]
    extras = ws[10]
    b_prev = ws[30]
    if coupling == COUPLING_MONOLITHIC or not has_beta:
        it, ok, _ = _newton(
            q,
            q_n,
            v_n,
            a_n,
            dt,
            free_all,
            sysargs,
            ice,
            ice_dphi,
            ice_on,
            th_p0,
            psi_c,
            z_n,
            e_n,
            tol_q,
            tol_r,
            max_iter,
            ice_w,
            t_new,
            ws,
        )
        iters += it
        if not ok:
            status = 1
    else:
        # block Gauss-Seidel Newton: each sweep takes one Newton iteration on the torsional block with
        # the inclinations held, then one on the inclination block with the torsion held; the sweeps
        # stop when both increments are converged and the inclinations moved by at most
        # coupling_tol * |beta| in the sweep (the decoupling criterion). The converged state solves the
        # same residual as the monolithic Newton.
        converged = False
        for k in range(max_coupling):
            citers = k + 1
            b_prev[:] = q
            it, ok_t, _ = _newton(
                q,
                q_n,
                v_n,
                a_n,
                dt,
                free_t,
                sysargs,
                ice,
                ice_dphi,
                ice_on,
                th_p0,
                psi_c,
                z_n,
                e_n,
                tol_q,
                tol_r,
                1,
                ice_w,
                t_new,
                ws,
            )
            iters += it
            it, ok_b, _ = _newton(
                q,
                q_n,
                v_n,
                a_n,
                dt,
                free_b,
                sysargs,
                ice,
                ice_dphi,
                ice_on,
                th_p0,
                psi_c,
                z_n,
                e_n,
                tol_q,
                tol_r,
                1,
                ice_w,
                t_new,
                ws,
            )
            iters += it
            change = 0.0
            scale = 0.0
            finite = True
            for i in range(n):
                if not np.isfinite(q[i]):
                    finite = False
                if free_b[i]:
                    d = abs(q[i] - b_prev[i])
                    if d > change:
                        change = d
                    if abs(q[i]) > scale:
                        scale = abs(q[i])
            if not finite:
                status = 1
                break
            if ok_t and ok_b and change <= coupling_tol * scale + 1e-15:
                converged = True
                break
            if iters > 2 * max_iter * max_coupling:
                break
        if status == 0 and not converged:
            status = 2
    a = 4.0 / (dt * dt) * (q - q_n) - 4.0 / dt * v_n - a_n
    v = v_n + 0.5 * dt * (a_n + a)
    for i in range(n):
        if fixed[i]:
            a[i] = 0.0
            v[i] = v_n[i]
    z = extras[1]
    e = extras[2]
    return q, v, a, z, e, spring_T, extras, iters, citers, status


@_jit
def consistent_acceleration(
    q, v, z, e, fixed, sysargs, ice, ice_dphi, ice_on, th_p0, psi_c, ice_w=0.0, t_now=0.0
):
    """Solve M(q) a = -(h + f - Q) for the free coordinates (a = 0 on prescribed ones)."""
    body_i, body_f, joint_i, joint_f, spring_i, spring_f, Cg, load_i, load_f, curve, harm = sysargs
    n = q.size
    a0 = np.zeros(n)
    M, rest, _, _, spring_T, extras = assemble(
        q,
        v,
        a0,
        body_i,
        body_f,
        joint_i,
        joint_f,
        spring_i,
        spring_f,
        Cg,
        load_i,
        load_f,
        curve,
        harm,
        ice,
        ice_dphi,
        ice_on,
        th_p0,
        psi_c,
        z,
        e,
        0.0,
        False,
        ice_w,
        t_now,
    )
    nf = 0
    for i in range(n):
        if not fixed[i]:
            nf += 1
    sel = np.empty(nf, dtype=np.int64)
    c = 0
    for i in range(n):
        if not fixed[i]:
            sel[c] = i
            c += 1
    Ms = np.empty((nf, nf))
    rs = np.empty(nf)
    for ii in range(nf):
        rs[ii] = -rest[sel[ii]]
        for jj in range(nf):
            Ms[ii, jj] = M[sel[ii], sel[jj]]
    sol = solve_small(Ms, rs)
    a = np.zeros(n)
    for ii in range(nf):
        a[sel[ii]] = sol[ii]
    return a, spring_T, extras


@_jit
def _state_checks(q, v, beta_mask, prop_w, min_prop_speed):
    for i in range(q.size):
        if not (np.isfinite(q[i]) and np.isfinite(v[i])):
            return ST_NONFINITE
        if beta_mask[i] and (q[i] <= 0.0 or q[i] >= BETA_MAX):
            return ST_BETA_RANGE
    if prop_w <= min_prop_speed:
        return ST_STALL
    return ST_OK


@_jit
def _body_angle_speed(q, v, body, body_i, body_f, joint_i, joint_f):
    th, idx, g, _, _ = body_jets(q, body_i, body_f, joint_i, joint_f)
    w = 0.0
    for k in range(idx.shape[1]):
        c = idx[body, k]
        if c >= 0:
            w += g[body, k] * v[c]
    return th[body], w


@_jit
def integrate(
    q0,
    v0,
    a0,
    z0,
    e0,
    t0,
    dt,
    nsteps,
    fixed,
    beta_mask,
    coupling,
    coupling_tol,
    sysargs,
    ice,
    ice_dphi,
    ice_on,
    th_p0,
    psi_c,
    phi_end,
    tol_q,
    tol_r,
    max_iter,
    max_coupling,
    min_prop_speed,
    record_every,
    phase_targets,
    ice_w=0.0,
    stop_after_targets=False,
):
    """March up to ``nsteps`` steps (or, when ``ice_on``, until the propeller has turned ``phi_end``
    since th_p0), tracking envelopes; optionally record histories and capture phase snapshots.

    phase_targets: sorted unwrapped angles of the phase-reference body at which to snapshot the state
    (empty for none). A snapshot is a side branch: a shortened Newmark step from the current state that
    lands on the target; the march itself goes on with full steps. With ``stop_after_targets`` the
    march ends once every target has been captured.

    Returns a tuple:
      (q, v, a, z, e, t, steps_done, status, fail_step,
       env_max[ns], env_min[ns], t_of_absmax[ns], beta_max[nj], beta_min[nj], prop_w_min, motor_w_min,
       motor_T_max, newton_total, coupling_total, coupling_max,
       hist_t, hist_q, hist_v, hist_T, hist_x,  (every ``record_every`` steps, 0 = none)
       snap_q, snap_v, snap_z, snap_e, snap_t, snap_phase)
    """
    body_i, _body_f, joint_i, _joint_f, spring_i, _spring_f, _Cg, _load_i, _load_f, _curve, _harm = sysargs
    n = q0.size
    ns = spring_i.shape[0]
    nj = joint_i.shape[0]
    ws = make_workspace(n, body_i.shape[0], nj, ns)
    free_all = np.empty(n, dtype=np.bool_)
    free_t = np.empty(n, dtype=np.bool_)
    free_b = np.empty(n, dtype=np.bool_)
    for i in range(n):
        free_all[i] = not fixed[i]
        free_t[i] = (not fixed[i]) and (not beta_mask[i])
        free_b[i] = (not fixed[i]) and beta_mask[i]
    cur_x = np.zeros(N_EXTRAS)
    q = q0.copy()
    v = v0.copy()
    a = a0.copy()
    z = z0
    e = e0
    t = t0
    env_max = np.full(ns, -np.inf)
    env_min = np.full(ns, np.inf)
    t_absmax = np.zeros(ns)
    absmax = np.zeros(ns)
    beta_max = np.full(nj, -np.inf)
    beta_min = np.full(nj, np.inf)
    prop_w_min = np.inf
    motor_w_min = np.inf
    motor_T_max = -np.inf
    newton_total = 0
    coupling_total = 0
    coupling_max = 0
    nrec = 0
    if record_every > 0:
        nrec = nsteps // record_every + 2
    hist_t = np.zeros(nrec)
    hist_q = np.zeros((nrec, n))
    hist_v = np.zeros((nrec, n))
    hist_T = np.zeros((nrec, ns))
    hist_x = np.zeros((nrec, N_EXTRAS))
    nsnap = phase_targets.size
    snap_q = np.zeros((nsnap, n))
    snap_v = np.zeros((nsnap, n))
    snap_z = np.zeros(nsnap)
    snap_e = np.zeros(nsnap)
    snap_t = np.zeros(nsnap)
    snap_phase = np.zeros(nsnap)
    isnap = 0
    status = ST_OK
    fail_step = -1
    rec = 0
    _, spring_T0, cur_ex = consistent_acceleration(
        q, v, z, e, fixed, sysargs, ice, ice_dphi, ice_on, th_p0, psi_c, ice_w, t
    )
    cur_x[:] = cur_ex
    cur_ex = cur_x
    extras0 = cur_ex.copy()
    if record_every > 0:
        hist_t[0] = t
        hist_q[0] = q
        hist_v[0] = v
        hist_T[0] = spring_T0
        hist_x[0] = extras0
        rec = 1
    step = 0
    while step < nsteps:
        # snapshots are side branches: a shortened step from the current state lands on each phase
        # target that lies inside the coming step; the main trajectory is never altered, so it does not
        # depend on how many phases are requested (single point == batch, bit for bit)
        while isnap < nsnap:
            th_r = cur_ex[X_TH_REF]
            w_r = cur_ex[X_W_REF]
            target = phase_targets[isnap]
            if w_r <= 0.0 or th_r + w_r * dt < target:
                break
            frac = (target - th_r) / (w_r * dt)
            if frac < 0.0:
                frac = 0.0
            if frac > 1.0:
                frac = 1.0
            if frac * dt < 1e-12:
                sq, sv, sz, se = q.copy(), v.copy(), z, e
                th_s = th_r
            else:
                sq, sv, _, sz, se, _, sx, _, _, st = newmark_step(
                    q,
                    v,
                    a,
                    z,
                    e,
                    frac * dt,
                    fixed,
                    beta_mask,
                    coupling,
                    coupling_tol,
                    sysargs,
                    ice,
                    ice_dphi,
                    ice_on,
                    th_p0,
                    psi_c,
                    tol_q,
                    tol_r,
                    max_iter,
                    max_coupling,
                    ice_w,
                    t + frac * dt,
                    ws,
                    free_all,
                    free_t,
                    free_b,
                )
                if st != ST_OK:
                    status = st
                    fail_step = step
                    break
                th_s = sx[X_TH_REF]
            snap_q[isnap] = sq
            snap_v[isnap] = sv
            snap_z[isnap] = sz
            snap_e[isnap] = se
            snap_t[isnap] = t + frac * dt
            snap_phase[isnap] = th_s
            isnap += 1
        if status != ST_OK:
            break
        if stop_after_targets and nsnap > 0 and isnap == nsnap:
            break
        h = dt
        qn, vn, an, zn, en, sT, ex, it, cit, st = newmark_step(
            q,
            v,
            a,
            z,
            e,
            h,
            fixed,
            beta_mask,
            coupling,
            coupling_tol,
            sysargs,
            ice,
            ice_dphi,
            ice_on,
            th_p0,
            psi_c,
            tol_q,
            tol_r,
            max_iter,
            max_coupling,
            ice_w,
            t + h,
            ws,
            free_all,
            free_t,
            free_b,
        )
        newton_total += it
        coupling_total += cit
        if cit > coupling_max:
            coupling_max = cit
        if st != ST_OK:
            status = st
            fail_step = step
            break
        w_p = ex[X_W_PROP]
        st = _state_checks(qn, vn, beta_mask, w_p, min_prop_speed)
        stalled_now = False
        if st == ST_STALL and ice_on and phi_end < 1e299:
            # the rules: "if a speed drop occurs down to stand still ... the maximum occurring torque
            # during the speed drop process has to be taken": keep this step's envelope and end here
            stalled_now = True
        elif st != ST_OK:
            status = st
            fail_step = step
            q = qn
            v = vn
            t += h
            if st == ST_BETA_RANGE:  # the envelopes keep the excursion, so that the error can name it
                for j in range(nj):
                    bc = joint_i[j, J_BCOORD]
                    if bc >= 0:
                        beta_max[j] = max(beta_max[j], q[bc])
                        beta_min[j] = min(beta_min[j], q[bc])
            break
        q = qn
        v = vn
        a = an
        z = zn
        e = en
        t += h
        step += 1
        cur_x[:] = ex
        # envelopes
        for s in range(ns):
            T = sT[s]
            if T > env_max[s]:
                env_max[s] = T
            if T < env_min[s]:
                env_min[s] = T
            if abs(T) > absmax[s]:
                absmax[s] = abs(T)
                t_absmax[s] = t
        for j in range(nj):
            bc = joint_i[j, J_BCOORD]
            if bc >= 0:
                if q[bc] > beta_max[j]:
                    beta_max[j] = q[bc]
                if q[bc] < beta_min[j]:
                    beta_min[j] = q[bc]
        if w_p < prop_w_min:
            prop_w_min = w_p
        w_m = ex[X_W_MOTOR]
        if w_m < motor_w_min:
            motor_w_min = w_m
        if ex[X_MOTOR_T] > motor_T_max:
            motor_T_max = ex[X_MOTOR_T]
        if record_every > 0 and step % record_every == 0 and rec < nrec:
            hist_t[rec] = t
            hist_q[rec] = q
            hist_v[rec] = v
            hist_T[rec] = sT
            hist_x[rec] = ex
            rec += 1
        if stalled_now:
            status = ST_STALLED
            fail_step = step
            break
        if ice_on and ex[X_TH_PROP] - th_p0 >= phi_end:
            break
    if ice_on and status == ST_OK and phi_end < 1e299:
        if cur_ex[X_TH_PROP] - th_p0 < phi_end:
            status = ST_STEP_LIMIT
            fail_step = step
    return (
        q,
        v,
        a,
        z,
        e,
        t,
        step,
        status,
        fail_step,
        env_max,
        env_min,
        t_absmax,
        beta_max,
        beta_min,
        prop_w_min,
        motor_w_min,
        motor_T_max,
        newton_total,
        coupling_total,
        coupling_max,
        hist_t[:rec],
        hist_q[:rec],
        hist_v[:rec],
        hist_T[:rec],
        hist_x[:rec],
        snap_q[:isnap],
        snap_v[:isnap],
        snap_z[:isnap],
        snap_e[:isnap],
        snap_t[:isnap],
        snap_phase[:isnap],
    )


@_jit
def run_phase_batch(
    snap_q,
    snap_v,
    snap_z,
    snap_e,
    snap_t,
    dt,
    max_steps,
    fixed,
    beta_mask,
    coupling,
    coupling_tol,
    sysargs,
    ice,
    ice_dphi,
    phi_end,
    tol_q,
    tol_r,
    max_iter,
    max_coupling,
    min_prop_speed,
    ice_w=0.0,
):
    """Run the ice sequence from every snapshot; only envelopes leave the kernel.

    ``ice_w > 0`` makes the ice table follow time at that speed instead of the propeller angle (only
    for comparisons with linear time-domain tools; the rules want the propeller angle).

    Returns per phase: env_max[p, ns], env_min[p, ns], t_absmax[p, ns] (time since ice start),
    beta_max[p, nj], beta_min[p, nj], prop_w_min[p], motor_w_min[p], motor_T_max[p], status[p],
    fail_time[p], newton[p], coupling_max[p], steps[p].
    """
    body_i, body_f, joint_i, joint_f, spring_i, _spring_f, _Cg, load_i, _load_f, _curve, _harm = sysargs
    P = snap_q.shape[0]
    ns = spring_i.shape[0]
    nj = joint_i.shape[0]
    pb = load_i[L_PROP_BODY]
    out_max = np.zeros((P, ns))
    out_min = np.zeros((P, ns))
    out_tmax = np.zeros((P, ns))
    out_bmax = np.zeros((P, nj))
    out_bmin = np.zeros((P, nj))
    out_pw = np.zeros(P)
    out_mw = np.zeros(P)
    out_mT = np.zeros(P)
    out_status = np.zeros(P, dtype=np.int64)
    out_tfail = np.zeros(P)
    out_newton = np.zeros(P, dtype=np.int64)
    out_cmax = np.zeros(P, dtype=np.int64)
    out_steps = np.zeros(P, dtype=np.int64)
    empty = np.zeros(0)
    for p in range(P):
        q0 = snap_q[p].copy()
        v0 = snap_v[p].copy()
        th_p0, _ = _body_angle_speed(q0, v0, pb, body_i, body_f, joint_i, joint_f)
        psi_c = th_p0
        a0, _, _ = consistent_acceleration(
            q0, v0, snap_z[p], snap_e[p], fixed, sysargs, ice, ice_dphi, True, th_p0, psi_c, ice_w, 0.0
        )
        res = integrate(
            q0,
            v0,
            a0,
            snap_z[p],
            snap_e[p],
            0.0,
            dt,
            max_steps,
            fixed,
            beta_mask,
            coupling,
            coupling_tol,
            sysargs,
            ice,
            ice_dphi,
            True,
            th_p0,
            psi_c,
            phi_end,
            tol_q,
            tol_r,
            max_iter,
            max_coupling,
            min_prop_speed,
            0,
            empty,
            ice_w,
        )
        out_status[p] = res[7]
        out_tfail[p] = res[5]
        out_steps[p] = res[6]
        out_max[p] = res[9]
        out_min[p] = res[10]
        out_tmax[p] = res[11]
        out_bmax[p] = res[12]
        out_bmin[p] = res[13]
        out_pw[p] = res[14]
        out_mw[p] = res[15]
        out_mT[p] = res[16]
        out_newton[p] = res[17]
        out_cmax[p] = res[19]
    return (
        out_max,
        out_min,
        out_tmax,
        out_bmax,
        out_bmin,
        out_pw,
        out_mw,
        out_mT,
        out_status,
        out_tfail,
        out_newton,
        out_cmax,
        out_steps,
    )
