"""Python face of the solver: settings, the periodic steady state, phase snapshots, the ice batch.

Everything here works on :class:`SystemArrays` plus plain numbers; failures become typed errors that
name the time and step (the caller adds case, speed, phase and beta0 through ``PointInfo``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from shaftcheck.errors import (
    AnalysisError,
    ConvergenceError,
    InclinationRangeError,
    PointInfo,
    StallError,
)
from shaftcheck.solver import newmark as nm
from shaftcheck.solver.dynamics import assemble, body_speeds
from shaftcheck.solver.system import (
    CONTROL_FIXED_SPEED,
    L_CONTROL,
    L_MOTOR_BODY,
    L_PHASE_BODY,
    L_PROP_BODY,
    IceInput,
    SystemArrays,
)

SOLVER_VERSION = "1"

# positions in the tuple returned by newmark.integrate (see its docstring)
R_SNAP_Q = 25  # bump when results of an unchanged input may change (cache key)


@dataclass(frozen=True)
class SolverSettings:
    """Numerical settings. ``tol_r`` is relative to ``torque_scale`` [N*m]."""

    dt: float
    coupling: str = "staggered"  # or 'monolithic'
    coupling_tol: float = 1e-9
    tol_q: float = 1e-10  # rad, Newton increment
    tol_r: float = 1e-8  # relative residual
    torque_scale: float = 1e4  # N*m
    max_newton: int = 25
    max_coupling: int = 50
    settle_revolutions: float = 20.0
    tail_revolutions: float = 1.0
    min_prop_speed: float = 0.0  # rad/s; at or below it the propeller counts as stalled

    def coupling_code(self) -> int:
        if self.coupling == "monolithic":
            return nm.COUPLING_MONOLITHIC
        if self.coupling == "staggered":
            return nm.COUPLING_STAGGERED
        raise ValueError(f"unknown coupling scheme {self.coupling!r}")

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass
class OperatingPoint:
    """Steady running condition: prime-mover speed reference and feed-forward torque, propeller law."""

    motor_speed: float  # rad/s, reference speed of the prime-mover body
    feedforward_torque: float  # N*m, mean prime-mover torque (the propeller load referred to it)
    q0: float  # N*m, propeller torque at w0
    w0: float  # rad/s
    coordinate_speeds: np.ndarray  # rad/s, mean speed of each coordinate (0 for betas)


@dataclass
class SteadyState:
    """The periodic steady state of one (speed, beta0) point and the snapshots at each ice phase."""

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    z: float
    e: float
    t: float
    snap_q: np.ndarray
    snap_v: np.ndarray
    snap_z: np.ndarray
    snap_e: np.ndarray
    snap_t: np.ndarray
    snap_phase: np.ndarray  # unwrapped phase-reference angle at each snapshot [rad]
    phases: np.ndarray  # requested phases in [0, 2 pi) [rad]
    vib_max: np.ndarray  # spring torque max over the last revolution before the ice [N*m]
    vib_min: np.ndarray
    periodicity: float  # max spring-torque change between the last two revolutions / torque scale
    steps: int
    newton_iterations: int
    coupling_iterations: int


@dataclass
class BatchResult:
    """Envelopes of the ice sequence for each phase of one point (arrays [phase, ...])."""

    phases: np.ndarray
    spring_max: np.ndarray
    spring_min: np.ndarray
    time_of_absmax: np.ndarray
    beta_max: np.ndarray
    beta_min: np.ndarray
    prop_speed_min: np.ndarray
    motor_speed_min: np.ndarray
    motor_torque_max: np.ndarray
    newton_iterations: np.ndarray
    coupling_max: np.ndarray
    steps: np.ndarray
    stalled: np.ndarray  # bool per phase: the propeller reached standstill during the sequence
    stall_time: np.ndarray  # s after the first impact (0 where not stalled)


@dataclass
class History:
    """Time histories of one run (rows = recorded steps)."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    spring_torque: np.ndarray
    motor_torque: np.ndarray
    ice_torque: np.ndarray
    bending_moment: np.ndarray
    hydro_torque: np.ndarray
    body_speed: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    stalled: bool = False


def _fixed_mask(sysa: SystemArrays) -> np.ndarray:
    fixed = np.zeros(sysa.n, dtype=bool)
    if sysa.load_i[L_CONTROL] == CONTROL_FIXED_SPEED:
        mb = int(sysa.load_i[L_MOTOR_BODY])
        coord = int(sysa.body_i[mb, 1])
        if coord < 0:
            raise AnalysisError("a fixed-speed prime mover must sit on an independent body")
        fixed[coord] = True
    return fixed


def beta_excursion(
    sysa: SystemArrays, beta_max: np.ndarray, beta_min: np.ndarray, beta_limit: float = nm.BETA_MAX
) -> str:
    """Which joint left (0, beta_limit) and the inclination it reached, as message text.

    beta_max, beta_min [rad] are the per-joint envelopes of the failed run (they include the step that
    left the range); joints without a dynamic inclination are skipped."""
    names = sysa.names.get("joints", [])
    parts = []
    for j in range(sysa.joint_i.shape[0]):
        if int(sysa.joint_i[j, 2]) < 0:
            continue
        name = names[j] if j < len(names) else f"joint {j}"
        if beta_max[j] >= beta_limit:
            parts.append(f"joint '{name}' reached {math.degrees(float(beta_max[j])):.4g} deg")
        elif beta_min[j] <= 0.0:
            parts.append(f"joint '{name}' reached {math.degrees(float(beta_min[j])):.4g} deg")
    return ": " + ", ".join(parts) if parts else ""


def _raise_status(status: int, t: float, step: int, where: PointInfo | None, extra: str = "") -> None:
    info = where or PointInfo()
    info = PointInfo(info.case, info.speed_rpm, info.phase_deg, info.beta0_deg, t, step, dict(info.extra))
    if status == nm.ST_NEWTON:
        raise ConvergenceError("Newton iterations did not converge" + extra, info)
    if status == nm.ST_COUPLING:
        raise ConvergenceError("torsion-inclination coupling iterations did not converge" + extra, info)
    if status == nm.ST_STALL:
        raise StallError(
            "the propeller speed dropped to zero: the prime mover cannot carry the ice load" + extra, info
        )
    if status == nm.ST_BETA_RANGE:
        raise InclinationRangeError("a joint inclination left (0, 45) deg" + extra, info)
    if status == nm.ST_NONFINITE:
        raise AnalysisError("the state became non-finite" + extra, info)
    if status == nm.ST_STEP_LIMIT:
        raise StallError(
            "the milling sequence did not end within the step limit (speed collapse)" + extra, info
        )
    if status != nm.ST_OK:
        raise AnalysisError(f"solver status {status}" + extra, info)


def _tols(settings: SolverSettings) -> tuple[float, float]:
    return settings.tol_q, settings.tol_r * settings.torque_scale


def static_start(
    sysa: SystemArrays, op: OperatingPoint, settings: SolverSettings, where: PointInfo | None = None
) -> np.ndarray:
    """Initial angles: rigid rotation at the operating speed, twisted to equilibrium with the mean torques.

    Newton on the quasi-static residual (inertia terms dropped) with the prime-mover coordinate held;
    returns q at t = 0 (prime-mover angle 0). ``where`` (case, speed, beta0) goes into the errors."""
    n = sysa.n
    q = np.zeros(n)
    q[sysa.beta_mask] = sysa.joint_f[sysa.joint_i[:, 2] >= 0, 1] if sysa.beta_mask.any() else 0.0
    v = op.coordinate_speeds.copy()
    mb = int(sysa.load_i[L_MOTOR_BODY])
    hold = int(sysa.body_i[mb, 1])
    free = np.ones(n, dtype=bool)
    if hold >= 0:
        free[hold] = False
    ice = IceInput.none()
    tq, tr = _tols(settings)
    for _ in range(50):
        _M, rest, Kq, _Cv, _, _ = assemble(
            q, v, np.zeros(n), *sysa.args(), ice.stacked(), ice.dphi, False, 0.0, 0.0, 0.0, 0.0, 0.0, True
        )
        r = rest[free]
        Kf = Kq[np.ix_(free, free)]
        try:
            dq = np.linalg.solve(Kf, -r)
        except np.linalg.LinAlgError as exc:
            raise AnalysisError(f"static equilibrium: singular stiffness ({exc})", where) from None
        q[free] += dq
        if np.max(np.abs(dq)) < tq and np.max(np.abs(r)) < max(tr, 1e-6):
            break
    else:
        k = int(np.argmax(np.abs(r)))
        names = [c for c, f in zip(sysa.names.get("coordinates", []), free, strict=False) if f]
        at = f" at '{names[k]}'" if k < len(names) else ""
        raise ConvergenceError(
            "static equilibrium at the operating speed did not converge in 50 Newton iterations "
            f"(largest residual torque {float(np.abs(r[k])):.4g} N*m{at}, last correction "
            f"{float(np.max(np.abs(dq))):.3g} rad, tolerance {tq:.3g} rad)",
            where,
        )
    return q


def steady_state(
    sysa: SystemArrays,
    op: OperatingPoint,
    settings: SolverSettings,
    phases: np.ndarray,
    where: PointInfo | None = None,
) -> SteadyState:
    """Run to the periodic steady state, then snapshot the state at each phase of the reference body.

    The ice start phase phi0 is the angle of the phase-reference body (the first joint's input yoke,
    or the prime mover) modulo 2 pi. After ``settle_revolutions`` propeller revolutions, one more
    revolution of the reference body is run and the state is captured where the reference angle
    equals each phase (a shortened Newmark step lands exactly on it).
    """
    sysa = sysa.with_loads(w_ref=op.motor_speed, t_ff=op.feedforward_torque, q0=op.q0, w0=op.w0)
    args = sysa.args()
    fixed = _fixed_mask(sysa)
    q0 = static_start(sysa, op, settings, where)
    v0 = op.coordinate_speeds.copy()
    ice = IceInput.none()
    ice_arr = ice.stacked()
    a0, _, _ = nm.consistent_acceleration(q0, v0, 0.0, 0.0, fixed, args, ice_arr, ice.dphi, False, 0.0, 0.0)
    dt = settings.dt
    w_prop = abs(op.w0) if op.w0 else 1.0
    # settle for whole revolutions of the reference body
    pb = int(sysa.load_i[L_PROP_BODY])
    rb = int(sysa.load_i[L_PHASE_BODY])
    w_all, _ = body_speeds(q0, v0, sysa.body_i, sysa.body_f, sysa.joint_i, sysa.joint_f)
    w_ref_body = w_all[rb]
    w_prop = w_all[pb]
    if w_ref_body <= 0 or w_prop <= 0:
        raise AnalysisError("the operating speed must be positive", where)
    settle_time = settings.settle_revolutions * 2 * math.pi / w_prop
    n_settle = max(1, math.ceil(settle_time / dt))
    tq, tr = _tols(settings)
    common = (
        fixed,
        sysa.beta_mask,
        settings.coupling_code(),
        settings.coupling_tol,
        args,
        ice_arr,
        ice.dphi,
        False,
        0.0,
        0.0,
        0.0,
        tq,
        tr,
        settings.max_newton,
        settings.max_coupling,
        -1e300,
    )
    res = nm.integrate(q0, v0, a0, 0.0, 0.0, 0.0, dt, n_settle, *common, 0, np.zeros(0))
    _check(res, where, sysa=sysa)
    q, v, a, z, e, t = res[0], res[1], res[2], res[3], res[4], res[5]
    steps = int(res[6])
    newton = int(res[17])
    coupling = int(res[18])
    # two reference revolutions to measure periodicity and the pre-ice vibratory envelope, then one
    # more with the phase snapshots (side branches; the trajectory is the same whatever the phases)
    _, th = body_speeds(q, v, sysa.body_i, sysa.body_f, sysa.joint_i, sysa.joint_f)
    start = math.floor(th[rb] / (2 * math.pi)) + 1
    n_rev = math.ceil(2 * math.pi / (w_ref_body * dt) * 1.5) + 10
    envs = []
    for rev in range(2):
        target = np.array([(start + rev + 1) * 2 * math.pi])
        res = nm.integrate(q, v, a, z, e, t, dt, 3 * n_rev, *common, 0, target, 0.0, True)
        _check(res, where, sysa=sysa)
        if res[R_SNAP_Q].shape[0] != 1:
            raise AnalysisError("the reference body did not complete a revolution (steady state)", where)
        q, v, a = res[0], res[1], res[2]
        z, e, t = float(res[3]), float(res[4]), float(res[5])
        envs.append((res[9].copy(), res[10].copy()))
        steps += int(res[6])
        newton += int(res[17])
        coupling += int(res[18])
    change = max(
        float(np.max(np.abs(envs[1][0] - envs[0][0]), initial=0.0)),
        float(np.max(np.abs(envs[1][1] - envs[0][1]), initial=0.0)),
    )
    periodicity = change / settings.torque_scale
    base = (start + 2) * 2 * math.pi
    phases = np.mod(np.asarray(phases, dtype=float), 2 * math.pi)
    order = np.argsort(phases, kind="stable")
    targets = base + phases[order]
    res = nm.integrate(q, v, a, z, e, t, dt, 3 * n_rev, *common, 0, targets, 0.0, True)
    _check(res, where, sysa=sysa)
    if res[R_SNAP_Q].shape[0] != targets.size:
        raise AnalysisError("not every ice start phase was reached in the snapshot revolution", where)
    inv = np.empty_like(order)
    inv[order] = np.arange(order.size)
    snap = [np.ascontiguousarray(res[k][inv]) for k in range(R_SNAP_Q, R_SNAP_Q + 6)]
    steps += int(res[6])
    newton += int(res[17])
    coupling += int(res[18])
    return SteadyState(
        q=res[0],
        v=res[1],
        a=res[2],
        z=float(res[3]),
        e=float(res[4]),
        t=float(res[5]),
        snap_q=snap[0],
        snap_v=snap[1],
        snap_z=snap[2],
        snap_e=snap[3],
        snap_t=snap[4],
        snap_phase=snap[5],
        phases=phases,
        vib_max=envs[1][0],
        vib_min=envs[1][1],
        periodicity=periodicity,
        steps=steps,
        newton_iterations=newton,
        coupling_iterations=coupling,
    )


def _check(
    res: tuple, where: PointInfo | None, t_offset: float = 0.0, sysa: SystemArrays | None = None
) -> None:
    status = int(res[7])
    if status not in (nm.ST_OK, nm.ST_STALLED):
        extra = ""
        if status == nm.ST_BETA_RANGE and sysa is not None:
            extra = beta_excursion(sysa, res[12], res[13])
        _raise_status(status, float(res[5]) + t_offset, int(res[8]), where, extra)


def ice_batch(
    sysa: SystemArrays,
    op: OperatingPoint,
    settings: SolverSettings,
    steady: SteadyState,
    ice: IceInput,
    where: PointInfo | None = None,
    ice_time_speed: float = 0.0,
) -> BatchResult:
    """Run the ice sequence (plus the decay tail) from every snapshot of ``steady``.

    ``ice_time_speed > 0``: the table follows time at that speed (comparisons with linear tools only)."""
    sysa = sysa.with_loads(w_ref=op.motor_speed, t_ff=op.feedforward_torque, q0=op.q0, w0=op.w0)
    fixed = _fixed_mask(sysa)
    phi_end = ice.span + settings.tail_revolutions * 2 * math.pi
    w_p = abs(op.w0) * 0 + max(1e-9, _prop_speed(sysa, steady))
    nominal_steps = phi_end / (w_p * settings.dt)
    max_steps = math.ceil(3.0 * nominal_steps) + 100
    tq, tr = _tols(settings)
    out = nm.run_phase_batch(
        steady.snap_q,
        steady.snap_v,
        steady.snap_z,
        steady.snap_e,
        steady.snap_t,
        settings.dt,
        max_steps,
        fixed,
        sysa.beta_mask,
        settings.coupling_code(),
        settings.coupling_tol,
        sysa.args(),
        ice.stacked(),
        ice.dphi,
        phi_end,
        tq,
        tr,
        settings.max_newton,
        settings.max_coupling,
        settings.min_prop_speed,
        ice_time_speed,
    )
    status = out[8]
    stalled = status == nm.ST_STALLED
    bad = np.flatnonzero((status != nm.ST_OK) & ~stalled)
    if bad.size:
        p = int(bad[0])
        info = where or PointInfo()
        info = PointInfo(
            info.case, info.speed_rpm, math.degrees(steady.phases[p]), info.beta0_deg, None, None
        )
        extra = beta_excursion(sysa, out[3][p], out[4][p]) if status[p] == nm.ST_BETA_RANGE else ""
        _raise_status(
            int(status[p]), float(out[9][p]), int(out[12][p]), info, f"{extra} ({bad.size} phase(s) failed)"
        )
    return BatchResult(
        phases=steady.phases.copy(),
        spring_max=out[0],
        spring_min=out[1],
        time_of_absmax=out[2],
        beta_max=out[3],
        beta_min=out[4],
        prop_speed_min=out[5],
        motor_speed_min=out[6],
        motor_torque_max=out[7],
        newton_iterations=out[10],
        coupling_max=out[11],
        steps=out[12],
        stalled=stalled,
        stall_time=np.where(stalled, out[9], 0.0),
    )


def _prop_speed(sysa: SystemArrays, steady: SteadyState) -> float:
    w, _ = body_speeds(steady.q, steady.v, sysa.body_i, sysa.body_f, sysa.joint_i, sysa.joint_f)
    return float(w[int(sysa.load_i[L_PROP_BODY])])


def ice_history(
    sysa: SystemArrays,
    op: OperatingPoint,
    settings: SolverSettings,
    steady: SteadyState,
    phase_index: int,
    ice: IceInput,
    record_every: int = 1,
    pre_time: float = 0.0,
    where: PointInfo | None = None,
) -> History:
    """Recompute one phase's ice run with full time histories (time measured from the ice start)."""
    sysa = sysa.with_loads(w_ref=op.motor_speed, t_ff=op.feedforward_torque, q0=op.q0, w0=op.w0)
    args = sysa.args()
    fixed = _fixed_mask(sysa)
    q0 = steady.snap_q[phase_index].copy()
    v0 = steady.snap_v[phase_index].copy()
    z0 = float(steady.snap_z[phase_index])
    e0 = float(steady.snap_e[phase_index])
    w, th = body_speeds(q0, v0, sysa.body_i, sysa.body_f, sysa.joint_i, sysa.joint_f)
    pb = int(sysa.load_i[L_PROP_BODY])
    th_p0 = float(th[pb])
    ice_arr = ice.stacked()
    a0, _, _ = nm.consistent_acceleration(q0, v0, z0, e0, fixed, args, ice_arr, ice.dphi, True, th_p0, th_p0)
    phi_end = ice.span + settings.tail_revolutions * 2 * math.pi
    max_steps = math.ceil(3.0 * phi_end / (max(w[pb], 1e-9) * settings.dt)) + 100
    tq, tr = _tols(settings)
    res = nm.integrate(
        q0,
        v0,
        a0,
        z0,
        e0,
        0.0,
        settings.dt,
        max_steps,
        fixed,
        sysa.beta_mask,
        settings.coupling_code(),
        settings.coupling_tol,
        args,
        ice_arr,
        ice.dphi,
        True,
        th_p0,
        th_p0,
        phi_end,
        tq,
        tr,
        settings.max_newton,
        settings.max_coupling,
        settings.min_prop_speed,
        record_every,
        np.zeros(0),
    )
    _check(res, where, sysa=sysa)
    stalled = int(res[7]) == nm.ST_STALLED
    hq, hv = res[21], res[22]
    speeds = np.zeros((hq.shape[0], sysa.body_i.shape[0]))
    for i in range(hq.shape[0]):
        speeds[i], _ = body_speeds(hq[i], hv[i], sysa.body_i, sysa.body_f, sysa.joint_i, sysa.joint_f)
    hx = res[24]
    return History(
        t=res[20],
        q=hq,
        v=hv,
        spring_torque=res[23],
        motor_torque=hx[:, 0],
        ice_torque=hx[:, 3],
        bending_moment=hx[:, 4],
        hydro_torque=hx[:, 5],
        body_speed=speeds,
        stalled=stalled,
    )


def natural_frequencies(sysa: SystemArrays, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Undamped natural frequencies [Hz] of the tangent system at the state (q, v), ascending,
    rigid-body mode(s) included as ~0. Used for the automatic time step."""
    n = sysa.n
    M, _, Kq, _, _, _ = assemble(
        q, v, np.zeros(n), *sysa.args(), IceInput.none().stacked(), 1.0, False, 0.0, 0.0, 0.0, 0.0, 0.0, True
    )
    Ks = 0.5 * (Kq + Kq.T)
    evals = np.linalg.eigvals(np.linalg.solve(M, Ks))
    lam = np.clip(np.sort(np.real(evals)), 0.0, None)
    return np.sqrt(lam) / (2 * math.pi)


def march(
    sysa: SystemArrays,
    q0: np.ndarray,
    v0: np.ndarray,
    dt: float,
    nsteps: int,
    coupling: str = "monolithic",
    coupling_tol: float = 1e-9,
    record_every: int = 1,
    ice: IceInput | None = None,
    ice_start_angle: float = 0.0,
    tol_q: float = 1e-12,
    tol_r: float = 1e-6,
    z0: float = 0.0,
    ice_time_speed: float = 0.0,
) -> tuple[History, dict]:
    """Integrate ``nsteps`` steps from (q0, v0) with a consistent initial acceleration.

    A thin wrapper used by tests, examples and the verification scripts; the loads are those packed in
    ``sysa``. With ``ice`` the table is applied from the start (propeller angle ``ice_start_angle``);
    with ``ice_time_speed > 0`` the table follows time at that fixed speed instead of the propeller
    angle (only for comparisons with linear time-domain tools).
    Returns the history and a dict of counters (newton, coupling iterations, steps)."""
    fixed = _fixed_mask(sysa)
    args = sysa.args()
    ice_on = ice is not None
    ice = ice or IceInput.none()
    ice_arr = ice.stacked()
    q0 = np.asarray(q0, dtype=float).copy()
    v0 = np.asarray(v0, dtype=float).copy()
    a0, _, _ = nm.consistent_acceleration(
        q0,
        v0,
        z0,
        0.0,
        fixed,
        args,
        ice_arr,
        ice.dphi,
        ice_on,
        ice_start_angle,
        ice_start_angle,
        ice_time_speed,
        0.0,
    )
    code = SolverSettings(dt=dt, coupling=coupling).coupling_code()
    res = nm.integrate(
        q0,
        v0,
        a0,
        z0,
        0.0,
        0.0,
        dt,
        nsteps,
        fixed,
        sysa.beta_mask,
        code,
        coupling_tol,
        args,
        ice_arr,
        ice.dphi,
        ice_on,
        ice_start_angle,
        ice_start_angle,
        1e300,
        tol_q,
        tol_r,
        50,
        200,
        -1e300,
        record_every,
        np.zeros(0),
        ice_time_speed,
    )
    _check(res, None, sysa=sysa)
    hx = res[24]
    hist = History(
        t=res[20],
        q=res[21],
        v=res[22],
        spring_torque=res[23],
        motor_torque=hx[:, 0],
        ice_torque=hx[:, 3],
        bending_moment=hx[:, 4],
        hydro_torque=hx[:, 5],
    )
    return hist, {
        "newton": int(res[17]),
        "coupling": int(res[18]),
        "coupling_max": int(res[19]),
        "steps": int(res[6]),
    }


def energy_terms(sysa: SystemArrays, q: np.ndarray, v: np.ndarray) -> tuple[float, float, float]:
    """(kinetic energy [J], potential energy [J], dissipated power [W]) at one state.

    Dissipation = sum c (omega_a - omega_b)^2 over springs + sum c_abs omega^2 + c_beta beta'^2
    + v^T C_global v. The propeller law and the ice are external loads (work terms), not dissipation."""
    from shaftcheck.solver.dynamics import kinetic_energy, potential_energy

    T = float(kinetic_energy(q, v, sysa.body_i, sysa.body_f, sysa.joint_i, sysa.joint_f))
    V = float(
        potential_energy(
            q, sysa.body_i, sysa.body_f, sysa.joint_i, sysa.joint_f, sysa.spring_i, sysa.spring_f
        )
    )
    w, _ = body_speeds(q, v, sysa.body_i, sysa.body_f, sysa.joint_i, sysa.joint_f)
    P = 0.0
    for (a, b), (_, c) in zip(sysa.spring_i, sysa.spring_f, strict=True):
        P += c * (w[a] - w[b]) ** 2
    P += float(np.sum(sysa.body_f[:, 1] * w**2))
    for j in range(sysa.joint_i.shape[0]):
        bc = int(sysa.joint_i[j, 2])
        if bc >= 0:
            P += sysa.joint_f[j, 7] * v[bc] ** 2
    if sysa.global_damping.shape[0] == v.size:
        P += float(v @ sysa.global_damping @ v)
    return T, V, P
