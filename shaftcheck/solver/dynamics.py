"""Equations of motion of a body-chain system, compiled with numba.

Lagrange's equations of the second kind in the generalized coordinates q (independent body angles
and the moving joint inclinations):

    M(q) q'' + h(q, q') + f(q, q') = Q(t, q, q')

* Kinetic energy T = 1/2 sum_b J_b (g_b . q')^2 + 1/2 sum_spiders sum_k I_k (w_k . q')^2
  + 1/2 sum_joints J_beta beta'^2, so M = sum J g g^T + sum I w w^T + diag(J_beta). g_b = d theta_b/dq
  is the gradient of body b's angle (holonomic); w_k are the spider body-rate rows (quasi-velocities,
  not gradients).
* Velocity-squared term from the Christoffel symbols of M, h_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i)
  q'_j q'_k. For a holonomic body this is J g (q'^T H q') with H the Hessian of theta_b; for a spider row
  w with Jacobian W = dw/dq it is I [u (W - W^T) q' + w (q'^T W q')], u = w . q'. (The shortcut
  A^T J A' q' would be wrong for the spider rows; see docs/theory.md.)
* f collects springs (V = 1/2 k (theta_a - theta_b)^2), relative and absolute dampers, global
  damping, and each moving joint's bending spring/damper k_beta (beta - beta_rest) + c_beta beta'. The
  joint's in-plane secondary moment on beta is not added: it comes out of the spring term through
  theta_out(theta_in, beta).
* Q: prime-mover torque on its body (PI speed control, constant torque or prescribed speed; limited by
  the torque-speed curve; optional harmonics), propeller hydrodynamic torque -Q0 (w/w0)|w/w0| and ice
  torque -Q_ice(phi) on the propeller body, ice bending moment on the beta of the joint nearest the
  propeller.

The Newton tangent returned with the residual is exact in the spring, damper, load and
velocity-squared (w.r.t. q') terms and in d(M a)/dq; only dh/dq (third derivatives of the joint map,
relative size ~ beta^2 (omega dt)^2 against M/dt^2) is left out, so Newton converges at a rate of
about 1e-6 per iteration and the solution is that of the exact residual.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from shaftcheck.model import joints as _joints
from shaftcheck.solver.system import (
    B_CABS,
    B_COORD,
    B_J,
    B_JOINT,
    B_KIND,
    B_RATIO,
    B_SRC,
    CONTROL_FIXED_SPEED,
    CONTROL_SPEED,
    J_BCOORD,
    J_BETA,
    J_BREST,
    J_CB,
    J_I1,
    J_I2,
    J_I3,
    J_IN,
    J_JB,
    J_KB,
    J_PSI,
    KIND_GEAR,
    KIND_INDEPENDENT,
    L_BEND_COORD,
    L_CONTROL,
    L_KI,
    L_KP,
    L_MOTOR_BODY,
    L_PHASE_BODY,
    L_PROP_BODY,
    L_Q0,
    L_TFF,
    L_W0,
    L_WREF,
    MAX_DEPS,
)

_jit = njit(cache=True, fastmath=False, nogil=True, error_model="numpy")

N_EXTRAS = 12
X_MOTOR_T, X_Z, X_E, X_ICE, X_BEND, X_HYDRO, X_SAT, X_W_MOTOR, X_W_PROP, X_TH_PROP, X_TH_REF, X_W_REF = range(
    12
)

joint_terms_nb = _jit(_joints.joint_terms)
spider_terms_nb = _jit(_joints.spider_terms)


@_jit
def body_jets(q, body_i, body_f, joint_i, joint_f):
    """Angle, sparse gradient and sparse Hessian of every body angle with respect to q.

    Returns (th[nb], idx[nb, K], g[nb, K], H[nb, K, K], beta[nj]) where idx holds the coordinate
    indices (-1 unused) that body b's angle depends on.
    """
    nb = body_i.shape[0]
    nj = joint_i.shape[0]
    K = MAX_DEPS
    th = np.zeros(nb)
    idx = -np.ones((nb, K), dtype=np.int64)
    g = np.zeros((nb, K))
    H = np.zeros((nb, K, K))
    beta = np.zeros(nj)
    body_jets_into(q, body_i, body_f, joint_i, joint_f, th, idx, g, H, beta)
    return th, idx, g, H, beta


@_jit
def body_jets_into(q, body_i, body_f, joint_i, joint_f, th, idx, g, H, beta):
    """``body_jets`` writing into preallocated arrays (the solver's workspace)."""
    nb = body_i.shape[0]
    nj = joint_i.shape[0]
    K = MAX_DEPS
    idx[:, :] = -1
    g[:, :] = 0.0
    H[:, :, :] = 0.0
    for j in range(nj):
        bc = joint_i[j, J_BCOORD]
        beta[j] = q[bc] if bc >= 0 else joint_f[j, J_BETA]
    for b in range(nb):
        kind = body_i[b, B_KIND]
        if kind == KIND_INDEPENDENT:
            c = body_i[b, B_COORD]
            th[b] = q[c]
            idx[b, 0] = c
            g[b, 0] = 1.0
        elif kind == KIND_GEAR:
            s = body_i[b, B_SRC]
            r = body_f[b, B_RATIO]
            th[b] = th[s] / r
            for k in range(K):
                idx[b, k] = idx[s, k]
                g[b, k] = g[s, k] / r
                for m in range(K):
                    H[b, k, m] = H[s, k, m] / r
        else:  # Cardan
            s = body_i[b, B_SRC]
            j = body_i[b, B_JOINT]
            psi = joint_f[j, J_PSI]
            bet = beta[j]
            x = th[s] + psi
            Fv, R, Rt, G, Rb, Gb = joint_terms_nb(x, bet)
            th[b] = Fv - psi
            # copy the source dependency set, then add this joint's beta coordinate if it moves
            nloc = 0
            for k in range(K):
                idx[b, k] = idx[s, k]
                if idx[s, k] >= 0:
                    nloc = k + 1
            for k in range(K):
                g[b, k] = R * g[s, k]
                for m in range(K):
                    H[b, k, m] = R * H[s, k, m] + Rt * g[s, k] * g[s, m]
            bc = joint_i[j, J_BCOORD]
            if bc >= 0:
                kb = -1
                for k in range(K):
                    if idx[b, k] == bc:
                        kb = k
                if kb < 0:
                    kb = nloc
                    idx[b, kb] = bc
                g[b, kb] += G
                for k in range(K):
                    H[b, k, kb] += Rb * g[s, k]
                    H[b, kb, k] += Rb * g[s, k]
                H[b, kb, kb] += Gb


@_jit
def _local_dot(idx_row, vec_local, v):
    acc = 0.0
    for k in range(idx_row.size):
        c = idx_row[k]
        if c >= 0:
            acc += vec_local[k] * v[c]
    return acc


@_jit
def torque_limit(w, curve):
    """Maximum prime-mover torque at speed |w| [N*m], linear in the table, constant outside it.

    Returns (limit, d limit / d w)."""
    aw = abs(w)
    m = curve.shape[0]
    if aw <= curve[0, 0]:
        return curve[0, 1], 0.0
    if aw >= curve[m - 1, 0]:
        return curve[m - 1, 1], 0.0
    for i in range(m - 1):
        if aw <= curve[i + 1, 0]:
            w0 = curve[i, 0]
            w1 = curve[i + 1, 0]
            slope = (curve[i + 1, 1] - curve[i, 1]) / (w1 - w0)
            sgn = 1.0 if w >= 0 else -1.0
            return curve[i, 1] + slope * (aw - w0), slope * sgn
    return curve[m - 1, 1], 0.0


@_jit
def table_lookup(table, row, dphi, phi):
    """Linear interpolation in a uniform table; zero outside it. Returns (value, slope)."""
    n = table.shape[1]
    if phi < 0.0 or n < 2:
        return 0.0, 0.0
    u = phi / dphi
    i = int(np.floor(u))
    if i >= n - 1:
        if i == n - 1 and u - i < 1e-12:
            return table[row, n - 1], 0.0
        return 0.0, 0.0
    f = u - i
    y0 = table[row, i]
    y1 = table[row, i + 1]
    return y0 + f * (y1 - y0), (y1 - y0) / dphi


@_jit
def motor_torque(w_m, th_m, z_n, e_n, dt, load_i, load_f, curve, harm):
    """Prime-mover torque, its derivatives and the new controller state.

    PI speed control: e = w_ref - w, z_{n+1} = z_n + dt/2 (e_n + e) (trapezoidal integral),
    T = T_ff + kp e + ki z_{n+1}, limited to +-T_max(w) with conditional integration (no wind-up).
    Constant torque: T = T_ff limited. Prescribed speed: the coordinate is held by the integrator and
    T is the reaction (reported by the caller), here 0. Harmonics add sum A sin(order*theta + phase).

    Returns (T, dT/dw, dT/dtheta, z_new, e, saturated).
    """
    mode = load_i[L_CONTROL]
    tff = load_f[L_TFF]
    T = 0.0
    dTdw = 0.0
    dTdth = 0.0
    z_new = z_n
    e = load_f[L_WREF] - w_m
    sat = False
    if mode == CONTROL_SPEED:
        kp = load_f[L_KP]
        ki = load_f[L_KI]
        z_new = z_n + 0.5 * dt * (e_n + e)
        T = tff + kp * e + ki * z_new
        dTdw = -kp - ki * 0.5 * dt
    elif mode == CONTROL_FIXED_SPEED:
        return 0.0, 0.0, 0.0, z_n, e, False
    else:
        T = tff
    lim, dlim = torque_limit(w_m, curve)
    if T > lim:
        T = lim
        dTdw = dlim
        z_new = z_n
        sat = True
    elif T < -lim:
        T = -lim
        dTdw = -dlim
        z_new = z_n
        sat = True
    for i in range(harm.shape[0]):
        arg = harm[i, 0] * th_m + harm[i, 2]
        T += harm[i, 1] * np.sin(arg)
        dTdth += harm[i, 1] * harm[i, 0] * np.cos(arg)
    return T, dTdw, dTdth, z_new, e, sat


@_jit
def make_workspace(n, nb, nj, ns):
    """Scratch arrays for ``assemble_into``, allocated once per march (allocation dominates otherwise)."""
    K = MAX_DEPS
    L = K + 1
    return (
        np.zeros(nb),
        -np.ones((nb, K), dtype=np.int64),
        np.zeros((nb, K)),
        np.zeros((nb, K, K)),
        np.zeros(nj),
        np.zeros((n, n)),
        np.zeros(n),
        np.zeros((n, n)),
        np.zeros((n, n)),
        np.zeros(ns),
        np.zeros(N_EXTRAS),
        np.zeros((nb, K)),
        np.zeros(nb),
        np.empty(L, dtype=np.int64),
        np.zeros(L),
        np.zeros((L, L)),
        np.zeros(L),
        np.zeros((L, L)),
        np.zeros(L),
        np.zeros(L),
        np.zeros(L),
        np.zeros(L),
        np.zeros(L),
        np.zeros(L),
        # 24..: Newton scratch (selection, a, v, residual, tangent, solution, previous q)
        np.zeros(n, dtype=np.int64),
        np.zeros(n),
        np.zeros(n),
        np.zeros(n),
        np.zeros((n, n)),
        np.zeros(n),
        np.zeros(n),
    )


@_jit
def assemble(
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
    want_tangent,
    ice_w=0.0,
    t_now=0.0,
):
    """Allocating front of ``assemble_into``; returns (M, rest, Kq, Cv, spring_T, extras)."""
    ws = make_workspace(q.size, body_i.shape[0], joint_i.shape[0], spring_i.shape[0])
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
        want_tangent,
        ice_w,
        t_now,
        ws,
    )
    return ws[5], ws[6], ws[7], ws[8], ws[9], ws[10]


@_jit
def assemble_into(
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
    want_tangent,
    ice_w,
    t_now,
    ws,
):
    """Mass matrix, the non-inertial residual part and (optionally) the Newton tangents.

    Returns (M, rest, Kq, Cv, spring_T, extras) with
      rest = h + f - Q                         (so the residual is M a + rest)
      Kq   = d(M a + rest)/dq  (without dh/dq, see module docstring)
      Cv   = d(rest)/dq'
      spring_T[s] = transmitted torque of spring s [N*m]
      extras = [motor torque, z_new, e, ice torque, bending moment, hydrodynamic torque, saturated]
    """
    n = q.size
    nb = body_i.shape[0]
    nj = joint_i.shape[0]
    ns = spring_i.shape[0]
    K = MAX_DEPS
    th, idx, g, H, beta = ws[0], ws[1], ws[2], ws[3], ws[4]
    body_jets_into(q, body_i, body_f, joint_i, joint_f, th, idx, g, H, beta)
    M, rest, Kq, Cv, spring_T, extras = ws[5], ws[6], ws[7], ws[8], ws[9], ws[10]
    M[:, :] = 0.0
    rest[:] = 0.0
    if want_tangent:
        Kq[:, :] = 0.0
        Cv[:, :] = 0.0
    spring_T[:] = 0.0
    extras[:] = 0.0

    # --- holonomic bodies: inertia, velocity-squared term, absolute damping -----------------------
    Hvb = ws[11]  # (H_b q')_local, reused by the springs below
    omb = ws[12]
    Hvb[:, :] = 0.0
    for b in range(nb):
        J = body_f[b, B_J]
        cab = body_f[b, B_CABS]
        om = _local_dot(idx[b], g[b], v)
        omb[b] = om
        acc = _local_dot(idx[b], g[b], a)
        dependent = body_i[b, B_KIND] != KIND_INDEPENDENT
        vHv = 0.0
        if dependent:
            for k in range(K):
                hv = 0.0
                for m in range(K):
                    cm = idx[b, m]
                    if cm >= 0:
                        hv += H[b, k, m] * v[cm]
                Hvb[b, k] = hv
                ck = idx[b, k]
                if ck >= 0:
                    vHv += v[ck] * hv
        for k in range(K):
            ck = idx[b, k]
            if ck < 0:
                continue
            rest[ck] += J * g[b, k] * vHv + cab * om * g[b, k]
            for m in range(K):
                cm = idx[b, m]
                if cm < 0:
                    continue
                M[ck, cm] += J * g[b, k] * g[b, m]
                if want_tangent:
                    Cv[ck, cm] += cab * g[b, k] * g[b, m]
                    if dependent:
                        ha = 0.0
                        for l2 in range(K):
                            cl = idx[b, l2]
                            if cl >= 0:
                                ha += H[b, m, l2] * a[cl]
                        # d(M a)/dq for J g (g.a): J (H (g.a) + g (H a)^T)
                        Kq[ck, cm] += J * (H[b, k, m] * acc + g[b, k] * ha)
                        # d(J g vHv)/dv = 2 J g (H v)^T
                        Cv[ck, cm] += 2.0 * J * g[b, k] * Hvb[b, m]
                        # d(cab om g)/dq = cab (g (H v)^T + om H)
                        Kq[ck, cm] += cab * (g[b, k] * Hvb[b, m] + om * H[b, k, m])

    # --- spiders (quasi-velocities) and tilt inertia/stiffness/damping of moving joints -------------
    L = K + 1
    loc, gin, Hin, eb, W = ws[13], ws[14], ws[15], ws[16], ws[17]
    vl, al, w, Wv, WTv, WTa = ws[18], ws[19], ws[20], ws[21], ws[22], ws[23]
    for j in range(nj):
        s = joint_i[j, J_IN]
        psi = joint_f[j, J_PSI]
        bet = beta[j]
        x = th[s] + psi
        bc = joint_i[j, J_BCOORD]
        I3v = (joint_f[j, J_I1], joint_f[j, J_I2], joint_f[j, J_I3])
        sp = spider_terms_nb(x, bet)
        coef = sp[:6]
        dcoef = sp[6:]
        # local slots: the input body's dependencies plus bc
        for k in range(K):
            loc[k] = idx[s, k]
        loc[K] = -1
        kb = -1
        if bc >= 0:
            for k in range(K):
                if loc[k] == bc:
                    kb = k
            if kb < 0:
                kb = K
                loc[K] = bc
        gin[:] = 0.0
        Hin[:, :] = 0.0
        eb[:] = 0.0
        for k in range(K):
            gin[k] = g[s, k]
        for k in range(K):
            for m in range(K):
                Hin[k, m] = H[s, k, m]
        if kb >= 0:
            eb[kb] = 1.0
        for i in range(L):
            vl[i] = v[loc[i]] if loc[i] >= 0 else 0.0
            al[i] = a[loc[i]] if loc[i] >= 0 else 0.0
        for arm in range(3):
            Iarm = I3v[arm]
            if Iarm == 0.0:
                continue
            ac = coef[2 * arm]
            bcf = coef[2 * arm + 1]
            if arm == 0:
                da_x, da_b, db_x, db_b = dcoef[0], dcoef[1], dcoef[2], dcoef[3]
            elif arm == 1:
                da_x, da_b, db_x, db_b = dcoef[4], dcoef[5], 0.0, 0.0
            else:
                da_x, da_b, db_x, db_b = dcoef[6], dcoef[7], 0.0, 0.0
            u = 0.0
            wa = 0.0
            for i in range(L):
                w[i] = ac * gin[i] + bcf * eb[i]
                u += w[i] * vl[i]
                wa += w[i] * al[i]
            for jj in range(L):
                dadq_j = da_x * gin[jj] + da_b * eb[jj]
                dbdq_j = db_x * gin[jj] + db_b * eb[jj]
                for i in range(L):
                    W[i, jj] = dadq_j * gin[i] + ac * Hin[i, jj] + dbdq_j * eb[i]
            vWv = 0.0
            for i in range(L):
                wv = 0.0
                wtv = 0.0
                wta = 0.0
                for jj in range(L):
                    wv += W[i, jj] * vl[jj]
                    wtv += W[jj, i] * vl[jj]
                    wta += W[jj, i] * al[jj]
                Wv[i] = wv
                WTv[i] = wtv
                WTa[i] = wta
                vWv += vl[i] * wv
            for i in range(L):
                ci = loc[i]
                if ci < 0:
                    continue
                rest[ci] += Iarm * (u * (Wv[i] - WTv[i]) + w[i] * vWv)
                for jj in range(L):
                    cj = loc[jj]
                    if cj < 0:
                        continue
                    M[ci, cj] += Iarm * w[i] * w[jj]
                    if want_tangent:
                        Kq[ci, cj] += Iarm * (wa * W[i, jj] + w[i] * WTa[jj])
                        Cv[ci, cj] += Iarm * (
                            (Wv[i] - WTv[i]) * w[jj] + u * (W[i, jj] - W[jj, i]) + w[i] * (Wv[jj] + WTv[jj])
                        )
        if bc >= 0:
            M[bc, bc] += joint_f[j, J_JB]
            kbeta = joint_f[j, J_KB]
            cbeta = joint_f[j, J_CB]
            rest[bc] += kbeta * (q[bc] - joint_f[j, J_BREST]) + cbeta * v[bc]
            if want_tangent:
                Kq[bc, bc] += kbeta
                Cv[bc, bc] += cbeta

    # --- springs and relative dampers ----------------------------------------------------------
    # T = k (th_a - th_b) + c (w_a - w_b); generalized force T d with d = g_a - g_b (scattered per
    # side, no merging of the index sets); tangent d (k d + c (Hd q'))^T + T Hd, Hd = H_a - H_b
    for e in range(ns):
        ba = spring_i[e, 0]
        bb = spring_i[e, 1]
        k_s = spring_f[e, 0]
        c_s = spring_f[e, 1]
        T = k_s * (th[ba] - th[bb]) + c_s * (omb[ba] - omb[bb])
        spring_T[e] = T
        for k in range(K):
            ca = idx[ba, k]
            if ca >= 0:
                rest[ca] += T * g[ba, k]
            cb = idx[bb, k]
            if cb >= 0:
                rest[cb] -= T * g[bb, k]
        if want_tangent:
            for side_r in range(2):
                br = ba if side_r == 0 else bb
                sr = 1.0 if side_r == 0 else -1.0
                for k in range(K):
                    cr = idx[br, k]
                    if cr < 0:
                        continue
                    dr = sr * g[br, k]
                    for side_c in range(2):
                        bc2 = ba if side_c == 0 else bb
                        sc = 1.0 if side_c == 0 else -1.0
                        for m in range(K):
                            cc = idx[bc2, m]
                            if cc < 0:
                                continue
                            dc = sc * g[bc2, m]
                            hdv = sc * Hvb[bc2, m]
                            Kq[cr, cc] += dr * (k_s * dc + c_s * hdv)
                            Cv[cr, cc] += c_s * dr * dc
                    # T * Hd: only within one side
                    for m in range(K):
                        cm = idx[br, m]
                        if cm >= 0:
                            Kq[cr, cm] += T * sr * H[br, k, m]

    # --- global (modal / Rayleigh) damping on the coordinates --------------------------------------
    if Cg.shape[0] == n:
        for i in range(n):
            acc2 = 0.0
            for jj in range(n):
                acc2 += Cg[i, jj] * v[jj]
                if want_tangent:
                    Cv[i, jj] += Cg[i, jj]
            rest[i] += acc2

    # --- prime mover ----------------------------------------------------------------------------
    mb = load_i[L_MOTOR_BODY]
    w_m = _local_dot(idx[mb], g[mb], v)
    Tm, dTdw, dTdth, z_new, e_new, sat = motor_torque(w_m, th[mb], z_n, e_n, dt, load_i, load_f, curve, harm)
    for k in range(K):
        ck = idx[mb, k]
        if ck < 0:
            continue
        rest[ck] -= Tm * g[mb, k]
        if want_tangent:
            for m in range(K):
                cm = idx[mb, m]
                if cm < 0:
                    continue
                Cv[ck, cm] -= dTdw * g[mb, k] * g[mb, m]
                Kq[ck, cm] -= dTdth * g[mb, k] * g[mb, m] + Tm * H[mb, k, m]
    extras[0] = Tm
    extras[1] = z_new
    extras[2] = e_new
    extras[6] = 1.0 if sat else 0.0

    # --- propeller: hydrodynamic torque and ice -------------------------------------------------
    pb = load_i[L_PROP_BODY]
    w_p = _local_dot(idx[pb], g[pb], v)
    Q0 = load_f[L_Q0]
    w0 = load_f[L_W0]
    Qh = Q0 * (w_p / w0) * abs(w_p / w0)
    dQh = 2.0 * Q0 * abs(w_p) / (w0 * w0)
    Qi = 0.0
    dQi = 0.0
    My = 0.0
    dMy = 0.0
    if ice_on:
        phi = th[pb] - th_p0
        if ice_w > 0.0:
            phi = ice_w * t_now
        Qi, dQi = table_lookup(ice, 0, ice_dphi, phi)
        if ice_w > 0.0:
            dQi = 0.0
        bcoord = load_i[L_BEND_COORD]
        if bcoord >= 0:
            bcv, dbc = table_lookup(ice, 1, ice_dphi, phi)
            bsv, dbs = table_lookup(ice, 2, ice_dphi, phi)
            cps = np.cos(psi_c)
            sps = np.sin(psi_c)
            My = cps * bcv + sps * bsv
            dMy = cps * dbc + sps * dbs
            if ice_w > 0.0:
                dMy = 0.0
            rest[bcoord] -= My
            if want_tangent:
                for m in range(K):
                    cm = idx[pb, m]
                    if cm >= 0:
                        Kq[bcoord, cm] -= dMy * g[pb, m]
    load = Qh + Qi
    for k in range(K):
        ck = idx[pb, k]
        if ck < 0:
            continue
        rest[ck] += load * g[pb, k]
        if want_tangent:
            for m in range(K):
                cm = idx[pb, m]
                if cm < 0:
                    continue
                Cv[ck, cm] += dQh * g[pb, k] * g[pb, m]
                Kq[ck, cm] += dQi * g[pb, k] * g[pb, m] + load * H[pb, k, m]
    extras[3] = Qi
    extras[4] = My
    extras[5] = Qh
    extras[7] = w_m
    extras[8] = w_p
    extras[9] = th[pb]
    rb = load_i[L_PHASE_BODY]
    extras[10] = th[rb]
    extras[11] = omb[rb]


@_jit
def kinetic_energy(q, v, body_i, body_f, joint_i, joint_f):
    """T = 1/2 q'^T M(q) q' [J] (bodies, spiders and tilt inertia)."""
    n = q.size
    zero = np.zeros(n)
    M = mass_matrix(q, body_i, body_f, joint_i, joint_f)
    _ = zero
    return 0.5 * v @ (M @ v)


@_jit
def mass_matrix(q, body_i, body_f, joint_i, joint_f):
    """M(q) alone (same assembly as ``assemble``)."""
    n = q.size
    z = np.zeros(n)
    ns0 = np.zeros((0, 2), dtype=np.int64)
    sf0 = np.zeros((0, 2))
    Cg0 = np.zeros((0, 0))
    li = np.zeros(5, dtype=np.int64)
    li[L_MOTOR_BODY] = 0
    li[L_PROP_BODY] = 0
    li[L_CONTROL] = 1
    li[L_BEND_COORD] = -1
    lf = np.zeros(7)
    lf[L_W0] = 1.0
    curve = np.ones((1, 2))
    harm = np.zeros((0, 3))
    ice = np.zeros((3, 2))
    M, _, _, _, _, _ = assemble(
        q,
        z,
        z,
        body_i,
        body_f,
        joint_i,
        joint_f,
        ns0,
        sf0,
        Cg0,
        li,
        lf,
        curve,
        harm,
        ice,
        1.0,
        False,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        False,
    )
    return M


@_jit
def potential_energy(q, body_i, body_f, joint_i, joint_f, spring_i, spring_f):
    """V = 1/2 sum k (theta_a - theta_b)^2 + 1/2 sum k_beta (beta - beta_rest)^2 [J]."""
    th, _, _, _, _ = body_jets(q, body_i, body_f, joint_i, joint_f)
    V = 0.0
    for e in range(spring_i.shape[0]):
        d = th[spring_i[e, 0]] - th[spring_i[e, 1]]
        V += 0.5 * spring_f[e, 0] * d * d
    for j in range(joint_i.shape[0]):
        bc = joint_i[j, J_BCOORD]
        if bc >= 0:
            d = q[bc] - joint_f[j, J_BREST]
            V += 0.5 * joint_f[j, J_KB] * d * d
    return V


@_jit
def body_speeds(q, v, body_i, body_f, joint_i, joint_f):
    """Angular speed of every body [rad/s] and angle [rad]."""
    th, idx, g, _, _ = body_jets(q, body_i, body_f, joint_i, joint_f)
    nb = body_i.shape[0]
    w = np.zeros(nb)
    for b in range(nb):
        w[b] = _local_dot(idx[b], g[b], v)
    return w, th
