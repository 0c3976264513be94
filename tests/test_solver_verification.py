"""Verification of the equations of motion and the Newmark solver against independent references.

Case numbers V7–V16 refer to the verification table of docs/validation.md.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference_dynamics as ref
from scipy.integrate import solve_ivp
from solver_models import RPM, chain_line, joint_chain_line, joint_line

from shaftcheck.model.compiled import system_arrays
from shaftcheck.solver import records as rc
from shaftcheck.solver.residual import residual as kernel_residual
from shaftcheck.solver.run import _ice_record, _lanes, march
from shaftcheck.solver.system import IceInput

NO_ICE = IceInput.none()


def _state4():
    q = np.array([0.3, 0.31, 0.33, math.radians(8.0)])
    v = np.array([20.9, 21.0, 26.0, 0.4])
    return q, v


def _kernel(sa, q, v, a, z=0.0, ice=None, th_p0=0.0):
    """The kernel's residual of one state (lane 0; the controller state z, no step)."""
    L = _lanes(sa, 1)
    L.coord[rc.Q, :, 0] = q
    L.coord[rc.V, :, 0] = v
    L.coord[rc.A, :, 0] = a
    L.lane[rc.ZN, 0] = z
    L.lane[rc.TH_P0, 0] = th_p0
    L.lane[rc.COS_C, 0] = math.cos(th_p0)
    L.lane[rc.SIN_C, 0] = math.sin(th_p0)
    kernel_residual(sa.record(), _ice_record(ice), L, 1, 0.0, 0.0)
    return L.coord[rc.R, :, 0].copy()


# ---------------------------------------------------------------------------------------------------
# the kernel's residual (body-torque form, reverse projection) against the Lagrangian form with M(q)
# and the Christoffel symbols of M (tests/reference_dynamics.py)


@pytest.mark.parametrize(
    "model",
    [
        dict(),
        dict(c1=2e3, c2=1e3, c_beta=5e3, q0=2e5),
        dict(control="speed", kp=2e5, ki=4e5, q0=3e4, c1=1e3),
        dict(dynamic=False, spider=(3.0, 1.0, 5.0)),
    ],
)
def test_kernel_residual_equals_the_lagrangian_form(model):
    """Random states of the 4-DOF joint model of solver_models.py (moving/held beta, spiders, dampers, PI)."""
    sa = system_arrays(joint_line(**model)).with_loads(t_ff=1e4)
    rng = np.random.default_rng(7)
    n = sa.n
    for _ in range(4):
        nt = n - 1 if model.get("dynamic", True) else n  # torsional coordinates
        q = np.concatenate([rng.uniform(-3.0, 3.0, nt), [rng.uniform(0.05, 0.2)]])[:n]
        v = np.concatenate([rng.uniform(15.0, 25.0, nt), [rng.uniform(-0.5, 0.5)]])[:n]
        a = rng.uniform(-500.0, 500.0, n)
        z = float(rng.uniform(-1e-3, 1e-3))
        expected = ref.residual(sa, q, v, a, z=z)
        got = _kernel(sa, q, v, a, z=z)
        scale = np.abs(ref.mass_matrix(sa, q) @ a).max()
        np.testing.assert_allclose(got, expected, rtol=0, atol=2e-8 * scale)


def test_kernel_residual_of_the_main_example_with_ice_equals_the_lagrangian_form(examples):
    """Two joints (one moving), spiders, elastic coupling, PI with torque limit, ice torque and the ice
    bending moment on the moving inclination."""
    from shaftcheck.model import build_model
    from shaftcheck.spec import load_spec

    line = build_model(load_spec(examples / "polar_tug.yaml"))
    sa = system_arrays(line).with_loads(w_ref=55.0, t_ff=6e3, q0=7.64e3, w0=78.54)
    n = sa.n
    rng = np.random.default_rng(3)
    phi = np.linspace(0.0, 6 * math.pi, 2001)
    torque = 2e4 * np.clip(np.sin(4 * phi), 0.0, None)
    ice = IceInput(phi[1] - phi[0], torque, 0.4 * torque, -0.3 * torque)
    for _ in range(4):
        q = np.concatenate([rng.uniform(-2.0, 2.0, n - 1), [rng.uniform(0.06, 0.12)]])
        v = np.concatenate([rng.uniform(50.0, 60.0, n - 1), [rng.uniform(-0.3, 0.3)]])
        a = rng.uniform(-300.0, 300.0, n)
        th_p0 = float(q[line.body_coordinate(line.propeller.body)] - rng.uniform(0.1, 5.0))
        expected = ref.residual(sa, q, v, a, z=1e-4, ice=ice, th_p0=th_p0)
        got = _kernel(sa, q, v, a, z=1e-4, ice=ice, th_p0=th_p0)
        scale = max(np.abs(ref.mass_matrix(sa, q) @ a).max(), 2e4)
        np.testing.assert_allclose(got, expected, rtol=0, atol=2e-8 * scale)


def test_kernel_mass_matrix_is_the_residuals_exact_coefficient_of_acceleration():
    """r is linear in a: the kernel's r(a + e_j) - r(a) equals column j of M(q) of the reference."""
    sa = system_arrays(joint_line(c1=2e3))
    q, v = _state4()
    a = np.array([3.0, -20.0, 15.0, 1.0])
    M = ref.mass_matrix(sa, q)
    base = _kernel(sa, q, v, a)
    for j in range(q.size):
        e = np.zeros(q.size)
        e[j] = 1.0
        np.testing.assert_allclose(
            _kernel(sa, q, v, a + e) - base, M[:, j], rtol=1e-7, atol=1e-9 * np.abs(M).max()
        )


# ---------------------------------------------------------------------------------------------------
# V7: beta = 0 gives the plain linear chain


def _linear_newmark(Mm, Cm, Km, f_of_t, q0, v0, dt, nsteps):
    """Textbook linear Newmark (gamma 1/2, beta 1/4), effective-stiffness form (Chopra, Dynamics of
    Structures, Table 5.4.2): an implementation independent of the solver under test."""
    a0 = np.linalg.solve(Mm, f_of_t(0.0) - Cm @ v0 - Km @ q0)
    Keff = Km + 2.0 / dt * Cm + 4.0 / dt**2 * Mm
    q, v, a = q0.copy(), v0.copy(), a0
    out = [q.copy()]
    for i in range(nsteps):
        t1 = (i + 1) * dt
        rhs = f_of_t(t1) + Mm @ (4 / dt**2 * q + 4 / dt * v + a) + Cm @ (2 / dt * q + v)
        q1 = np.linalg.solve(Keff, rhs)
        v1 = 2 / dt * (q1 - q) - v
        a1 = 4 / dt**2 * (q1 - q) - 4 / dt * v - a
        q, v, a = q1, v1, a1
        out.append(q.copy())
    return np.array(out)


def test_V7_zero_inclination_reduces_to_linear_chain():
    line = joint_line(beta0=0.0, dynamic=False, c1=3e3, c2=2e3)
    sa = system_arrays(line)
    # at beta = 0 the output yoke follows the input yoke rigidly: 3 coordinates,
    # the yokes lumped with the spider's I3
    Mm = np.diag([2000.0, 50.0 + 50.0 + 4.0, 3000.0])
    Km = np.array([[5e6, -5e6, 0], [-5e6, 5e6 + 3e6, -3e6], [0, -3e6, 3e6]])
    Cm = np.array([[3e3, -3e3, 0], [-3e3, 5e3, -2e3], [0, -2e3, 2e3]])
    q0 = np.array([0.0, 0.001, -0.002])
    v0 = np.array([10.0, 10.0, 12.0])
    dt, nsteps = 1e-4, 2000
    ref = _linear_newmark(Mm, Cm, Km, lambda t: np.zeros(3), q0, v0, dt, nsteps)
    hist, _ = march(sa, q0, v0, dt, nsteps)
    # angles agree to the Newton tolerance accumulated over 2000 steps; twists (what loads the
    # shafts) to 1e-8 of their amplitude
    assert np.abs(hist.q - ref).max() < 1e-9
    twist, twist_ref = np.diff(hist.q, axis=1), np.diff(ref, axis=1)
    assert np.abs(twist - twist_ref).max() < 1e-8 * np.abs(twist_ref).max()


def test_V7_linear_chain_matches_opentorsion_transient():
    """openTorsion's dsim (zero-order-hold discretisation of the same linear chain) against the solver
    with the ice table following time: agreement to the ZOH input lag, O(dt) (docs/validation.md V7:
    1e-3 of peak). Torques compared include the damper part, as openTorsion reports them."""
    import opentorsion as ot

    J = [300.0, 20.0, 50.0, 1500.0]
    k = [8e6, 2e7, 1.2e7]
    c = [0.002 * x for x in k]
    dt, t_end, td = 1e-5, 0.1, 0.05
    times = np.arange(0.0, t_end + dt / 2, dt)
    pulse = np.where(times < td, 1e5 * np.sin(np.pi * times / td) ** 2, 0.0)
    shafts = [ot.Shaft(i, i + 1, L=None, odl=None, k=k[i], c=c[i]) for i in range(3)]
    disks = [ot.Disk(i, I=J[i]) for i in range(4)]
    asm = ot.Assembly(shafts, disk_elements=disks)
    exc = ot.TransientExcitation(asm.dofs, times)
    exc.add_transient(3, -pulse)
    ot_torque, _, _ = asm.dsim(exc)
    # the same pulse as an 'ice' table following time at w = 1 rad/s (phi = t); zero initial speed
    line = chain_line(J, k, c, speed=1.0)
    sa = system_arrays(line).with_loads(q0=0.0, w0=1.0)
    phi = np.linspace(0.0, td, 50001)
    table = 1e5 * np.sin(np.pi * phi / td) ** 2
    ice = IceInput(phi[1] - phi[0], table, np.zeros(phi.size), np.zeros(phi.size))
    hist, _ = march(sa, np.zeros(4), np.zeros(4), dt, times.size - 1, ice=ice, ice_time_speed=1.0)
    ours = hist.spring_torque.T  # [spring, time]
    scale = np.abs(ours).max()
    assert np.abs(ot_torque - ours).max() / scale < 1e-3


# ---------------------------------------------------------------------------------------------------
# V11, V12: Newmark period error and the half-sine shock spectrum on an SDOF


def _sdof_line(J: float, k: float):
    # ground = a fixed-speed prime mover at zero speed; the rotor is the propeller body
    line = chain_line([1.0, J], [k], control="fixed_speed", speed=0.0)
    return line


def test_V11_newmark_period_elongation():
    """T_num/T = Omega / (2 atan(Omega/2)), Omega = omega dt: 1.008171 at 20 steps, 1.001315 at 50."""
    for steps, expected in ((20, 1.008171), (50, 1.001315)):
        J, k = 10.0, 1e5
        w = math.sqrt(k / J)
        T = 2 * math.pi / w
        dt = T / steps
        sa = system_arrays(_sdof_line(J, k))
        sa = sa.with_loads(w0=1.0)
        hist, _ = march(sa, np.array([0.0, 1e-3]), np.zeros(2), dt, steps * 20)
        x = hist.q[:, 1]
        # the free response of the trapezoidal rule obeys x[n+1] + x[n-1] = 2 cos(W) x[n] exactly;
        # W is the numerical phase advance per step, so T_num / T = (omega dt) / W
        W = math.acos(np.sum((x[2:] + x[:-2]) * x[1:-1]) / (2 * np.sum(x[1:-1] ** 2)))
        assert (w * dt) / W == pytest.approx(expected, abs=1e-6)
        assert np.abs(x).max() == pytest.approx(1e-3, rel=1e-9)  # no amplitude decay


@pytest.mark.parametrize(
    "td_over_T,Rd", [(0.1, 0.39627), (0.25, 0.94281), (0.5, 1.57080), (1.0, 1.73205), (1.5, 1.50000)]
)
def test_V12_half_sine_shock_spectrum(td_over_T, Rd):
    """Undamped SDOF under F0 sin(pi t/td): max|u|/u_st (Chopra §4.8; docs/validation.md V12)."""
    J, k = 1.0, (2 * math.pi * 10.0) ** 2  # 10 Hz
    T = 0.1
    td = td_over_T * T
    # the ice table is indexed by the propeller angle; hold the rotor speed ~constant by a tiny
    # perturbation: we instead drive the pulse through the table on a rotor spinning at w_spin and
    # measure the twist against a massive 'ground' body at the same speed.
    w_spin = 500.0  # fast spin and a small load: the propeller angle maps onto time to ~1e-6
    F0 = 1.0
    line = chain_line([1e12, J], [k], control="torque", speed=w_spin)
    sa = system_arrays(line).with_loads(q0=0.0, w0=w_spin)
    phi = np.linspace(0.0, w_spin * td, 20001)
    table = F0 * np.sin(np.pi * phi / (w_spin * td))
    ice = IceInput(
        dphi=phi[1] - phi[0], torque=table, bend_c=np.zeros_like(table), bend_s=np.zeros_like(table)
    )
    dt = T / 2000
    nsteps = int((td + 2 * T) / dt)
    hist, _ = march(sa, np.zeros(2), np.array([w_spin, w_spin]), dt, nsteps, ice=ice, ice_start_angle=0.0)
    u = hist.q[:, 0] - hist.q[:, 1]  # spring twist (ice torque opposes rotation: rotor lags)
    u_st = F0 / k
    assert np.abs(u).max() / u_st == pytest.approx(Rd, abs=2e-4)


# ---------------------------------------------------------------------------------------------------
# V13: two-DOF modal superposition


def test_V13_two_dof_half_sine_modal_superposition():
    """Free-free 2-inertia line, half-sine torque on the propeller: exact modal solution.

    The torque follows time (``ice_time_speed``), as the closed form assumes (following the propeller
    angle, the pulse would stretch with the speed drop, 4e-5 here), and the line spins slowly so that
    the unwrapped angles (20 rad/s x 0.03 s) do not bury the 1e-5 rad twist in their rounding (at 2000
    rad/s the angles reach 60 rad and the twist's round-off error alone is ~1e-4 of its amplitude)."""
    J1, J2, k = 1000.0, 500.0, 1e7
    F0, td = 200.0, 0.01
    w_spin = 20.0
    line = chain_line([J1, J2], [k], control="torque", speed=w_spin)
    sa = system_arrays(line).with_loads(q0=0.0, w0=w_spin)
    phi = np.linspace(0.0, w_spin * td, 40001)
    ice = IceInput(
        phi[1] - phi[0], F0 * np.sin(np.pi * phi / phi[-1]), np.zeros(phi.size), np.zeros(phi.size)
    )
    dt = 2e-6
    nsteps = int(0.03 / dt)
    hist, _ = march(sa, np.zeros(2), np.array([w_spin, w_spin]), dt, nsteps, ice=ice, ice_time_speed=w_spin)
    # elastic mode: twist x = q1 - q2 obeys mu x'' + k x = F(t) * J1/(J1+J2), mu = J1 J2/(J1+J2)
    mu = J1 * J2 / (J1 + J2)
    wn = math.sqrt(k / mu)
    t = hist.t
    Fm = F0 * J1 / (J1 + J2)
    W = math.pi / td
    # undamped response to Fm sin(W t) from rest, then free vibration
    x_forced = Fm / (mu * (wn**2 - W**2)) * (np.sin(W * t) - W / wn * np.sin(wn * t))
    x_td = Fm / (mu * (wn**2 - W**2)) * (math.sin(W * td) - W / wn * math.sin(wn * td))
    v_td = Fm / (mu * (wn**2 - W**2)) * (W * math.cos(W * td) - W * math.cos(wn * td))
    x_free = x_td * np.cos(wn * (t - td)) + v_td / wn * np.sin(wn * (t - td))
    x_exact = np.where(t <= td, x_forced, x_free)
    x_num = hist.q[:, 0] - hist.q[:, 1]
    # measured 1.7e-6 (period error (wn dt)^2 / 12 = 1e-8 over ~1 period, plus round-off)
    assert np.abs(x_num - x_exact).max() < 1e-5 * np.abs(x_exact).max()


# ---------------------------------------------------------------------------------------------------
# V14 energy, V15 order of accuracy against Radau, V16 staggered vs monolithic


def _energy(sa, q, v):
    return ref.kinetic_energy(sa, q, v) + ref.potential_energy(sa, q)


def test_V14_energy_conserved_undamped_joint_model():
    sa = system_arrays(joint_line())
    q0, v0 = _state4()
    hist, counters = march(sa, q0, v0, 1e-4, 3000, record_every=10)
    E = np.array([_energy(sa, hist.q[i], hist.v[i]) for i in range(hist.t.size)])
    assert (E.max() - E.min()) / E[0] < 1e-7
    assert counters["newton"] / 3000 <= 3.0  # the chord iteration converges in 2–3 evaluations


def test_V14_energy_balance_damped_joint_model():
    """E(t) - E(0) = -W_dissipated (trapezoidal quadrature of the damper power)."""
    sa = system_arrays(joint_line(c1=5e3, c2=3e3, c_beta=2e4))
    q0, v0 = _state4()
    dt = 5e-5
    hist, _ = march(sa, q0, v0, dt, 4000, record_every=1)
    E = np.array([_energy(sa, hist.q[i], hist.v[i]) for i in range(hist.t.size)])
    # dissipated power: sum c (relative rate)^2 from the damping part of 'rest'
    P = np.array([ref.damping_forces(sa, hist.q[i], hist.v[i]) @ hist.v[i] for i in range(hist.t.size)])
    W = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * dt)])
    assert np.abs(E - E[0] + W).max() / E[0] < 1e-6


def _radau_reference(sa, q0, v0, t_end):
    """Radau IIA (order 5, adaptive) on the same equations of motion. The accelerations come from the
    kernel's residual, which is linear in the accelerations: M = columns of r(q, v, e_j) - r(q, v, 0).
    That residual is verified against the Lagrangian form above, so this test is about the time
    integration only (Radau through the reference formulation's nested central differences would take
    hours of CPU for the same answer)."""
    n = q0.size
    eye = np.eye(n)

    def rhs(_t, y):
        q, v = y[:n], y[n:]
        r0 = _kernel(sa, q, v, np.zeros(n))
        M = np.column_stack([_kernel(sa, q, v, eye[j]) - r0 for j in range(n)])
        return np.concatenate([v, np.linalg.solve(M, -r0)])

    sol = solve_ivp(
        rhs, (0.0, t_end), np.concatenate([q0, v0]), method="Radau", rtol=1e-10, atol=1e-12, dense_output=True
    )
    assert sol.success
    return sol


def test_V15_second_order_convergence_against_radau():
    """Moving beta, spider inertia, velocity-squared terms: error ratio ~4 per halving of dt."""
    sa = system_arrays(joint_line(c1=2e3, c2=2e3))
    q0, v0 = _state4()
    t_end = 0.06
    sol = _radau_reference(sa, q0, v0, t_end)
    errors = []
    for dt in (2e-4, 1e-4, 5e-5):
        nsteps = round(t_end / dt)
        hist, _ = march(sa, q0, v0, dt, nsteps)
        ref = sol.sol(hist.t)[: q0.size].T
        # driven-shaft torque error, normalised by its peak
        errors.append(np.abs(hist.q - ref).max())
    r1, r2 = errors[0] / errors[1], errors[1] / errors[2]
    assert 3.7 < r1 < 4.3 and 3.7 < r2 < 4.3, errors


def test_V16_staggered_equals_monolithic():
    sa = system_arrays(joint_line(c1=2e3, c2=2e3, c_beta=1e4))
    q0, v0 = _state4()
    mono, _ = march(sa, q0, v0, 1e-4, 3000, coupling="monolithic")
    stag, cnt = march(sa, q0, v0, 1e-4, 3000, coupling="staggered", coupling_tol=1e-9)
    assert np.abs(mono.q - stag.q).max() <= 1e-8
    assert cnt["coupling"] / 3000 < 4.0


# ---------------------------------------------------------------------------------------------------
# V8 symmetry, V9 forced second-order response


def test_V8_response_invariant_under_beta_sign():
    """F depends on cos(beta) only: a fixed joint at +beta and -beta gives identical torques."""
    q0 = np.array([0.0, 0.001, 0.002])
    v0 = np.array([20.0, 20.0, 21.0])
    out = []
    for b in (math.radians(6.0), -math.radians(6.0)):
        sa = system_arrays(joint_line(beta0=b, dynamic=False, c1=2e3, c2=2e3))
        hist, _ = march(sa, q0, v0, 1e-4, 1500)
        out.append(hist.spring_torque)
    assert np.abs(out[0] - out[1]).max() <= 1e-8 * np.abs(out[0]).max()


def test_V9_forced_second_order_joint_response():
    """Rotor behind a joint driven at constant speed: twist amplitude 4 r Omega^2 / sqrt((w0^2 - 4 Omega^2)^2
    + (4 zeta w0 Omega)^2), r = tan^2(beta/2) (docs/validation.md V9; exact for the first harmonic here)."""
    beta = math.radians(8.0)
    J, w0, zeta = 10.0, 2 * math.pi * 20.0, 0.05
    k = J * w0**2
    c = 2 * zeta * w0 * J
    Omega = 0.3 * w0
    line = joint_chain_line(beta, J, k, c, Omega)
    sa = system_arrays(line)
    dt = (2 * math.pi / w0) / 400
    n_settle = int(40 / (zeta * w0) / dt)  # ~40 decay time constants
    hist, _ = march(sa, np.zeros(2), np.array([Omega, Omega]), dt, n_settle, record_every=1)
    last = hist.t > hist.t[-1] - 4 * math.pi / Omega
    twist = hist.spring_torque[last, 0] / k
    amp = 0.5 * (twist.max() - twist.min())
    r = math.tan(beta / 2) ** 2
    expected = 4 * r * Omega**2 / math.sqrt((w0**2 - 4 * Omega**2) ** 2 + (4 * zeta * w0 * Omega) ** 2)
    assert amp == pytest.approx(expected, rel=0.01)


# ---------------------------------------------------------------------------------------------------
# failure is typed, never NaN


def _stall_setup():
    from shaftcheck.solver.run import OperatingPoint, SolverSettings, steady_state

    speed = 200 * RPM
    line = joint_line(
        dynamic=False, control="speed", kp=2e4, ki=1e5, q0=2e4, speed=speed, c1=5e3, c2=5e3, max_torque=2.5e4
    )
    sa = system_arrays(line)
    op = OperatingPoint(speed, 2e4, 2e4, speed, np.array([speed, speed, speed]))
    st = SolverSettings(dt=2e-4, settle_revolutions=3, tail_revolutions=0.5, torque_scale=1e5)
    steady = steady_state(sa, op, st, np.array([0.0, math.pi / 2]))
    # an ice torque far above the motor's 25 kN*m limit for 10 revolutions
    phi = np.linspace(0.0, 20 * math.pi, 20001)
    ice = IceInput(phi[1] - phi[0], np.full(phi.size, 3e5), np.zeros(phi.size), np.zeros(phi.size))
    return sa, op, st, steady, ice


def test_stalled_propeller_is_flagged_with_the_envelope_up_to_standstill():
    """FSICR 2017 605.6(4): a speed drop to standstill means the plant may be underpowered and 'the
    maximum occurring torque during the speed drop process has to be taken': the run ends at standstill,
    the phase is flagged and its envelope kept (not an error, not NaN)."""
    from shaftcheck.solver.run import ice_batch

    sa, op, st, steady, ice = _stall_setup()
    batch = ice_batch(sa, op, st, steady, ice)
    assert batch.stalled.all()
    assert (batch.stall_time > 0).all()
    assert np.all(batch.prop_speed_min <= 0.0) and np.all(batch.prop_speed_min > -0.5)
    assert np.all(np.isfinite(batch.spring_max)) and batch.spring_max.max() > 2e4


def test_newton_failure_is_a_typed_error_naming_phase_and_time():
    from dataclasses import replace

    from shaftcheck.errors import ConvergenceError
    from shaftcheck.solver.run import ice_batch

    sa, op, st, steady, ice = _stall_setup()
    with pytest.raises(ConvergenceError) as err:
        ice_batch(sa, op, replace(st, max_newton=1), steady, ice)
    text = str(err.value)
    assert "phase 0 deg" in text and "t =" in text and "step" in text


# ---------------------------------------------------------------------------------------------------
# V10 parametric instability, V17 resonance location in a speed sweep


def _porter_growth(zeta: float, ratio: float, periods: int = 600) -> float:
    """Largest twist over the run against the twist amplitude of its first 5 % (an unstable solution grows
    until the nonlinearity detunes it, so the largest value, not the last, measures the growth)."""
    from solver_models import porter_line

    beta = math.radians(8.0)
    J, w0 = 10.0, 2 * math.pi * 20.0
    k = J * w0**2
    line = porter_line(beta, J, k, 2 * zeta * w0 * J, ratio * w0)
    sa = system_arrays(line)
    dt = (2 * math.pi / w0) / 100
    n = int(periods * (2 * math.pi / w0) / dt)
    Om = ratio * w0
    # start slightly twisted so that an unstable solution has something to grow from
    hist, _ = march(sa, np.array([0.0, -1e-4]), np.array([Om, Om]), dt, n, record_every=1)
    twist = hist.spring_torque[:, 0] / k
    m = twist.size // 20
    first = 0.5 * (twist[:m].max() - twist[:m].min())
    return float(np.max(np.abs(twist - np.mean(twist))) / first)


def test_V10_parametric_instability_and_damping_threshold():
    """Porter model at 8 deg: unstable for shaft speed = omega0 when undamped or below the damping threshold
    zeta_crit ~ r = tan^2(beta/2) = 0.00489 (docs/validation.md V10; Floquet multiplier > 1 at
    zeta = 0.0045, < 1 at 0.0052); outside the zone (Omega/omega0 = 0.97) the response stays bounded."""
    # inside the undamped zone [0.9953, 1.0050] the twist grows by an order of magnitude (44-61x measured)
    assert _porter_growth(0.0, 0.998) > 20.0
    assert _porter_growth(0.0, 1.0) > 20.0
    # just outside it the response stays at its initial level
    assert _porter_growth(0.0, 0.99) < 1.2
    assert _porter_growth(0.0, 1.006) < 1.2
    # damping threshold: growth below zeta_crit, none above it
    assert _porter_growth(0.0045, 1.0) > 1.5
    assert _porter_growth(0.0065, 1.0) < 1.1


def test_V17_second_order_resonance_at_half_the_natural_frequency():
    """Joint order 2 of a single joint crosses the torsional mode at n = 60 f / 2: the steady vibratory
    amplitude in a speed sweep peaks there (within the 1 % sweep step)."""
    beta = math.radians(8.0)
    J, w0, zeta = 10.0, 2 * math.pi * 20.0, 0.03
    k = J * w0**2
    amps = []
    ratios = np.arange(0.44, 0.561, 0.01)
    for ratio in ratios:
        Om = ratio * w0
        line = joint_chain_line(beta, J, k, 2 * zeta * w0 * J, Om)
        sa = system_arrays(line)
        dt = (2 * math.pi / w0) / 200
        n = int(12 / (zeta * w0) / dt)
        hist, _ = march(sa, np.zeros(2), np.array([Om, Om]), dt, n, record_every=1)
        last = hist.t > hist.t[-1] - 4 * math.pi / Om
        tw = hist.spring_torque[last, 0]
        amps.append(0.5 * (tw.max() - tw.min()))
    peak_ratio = ratios[int(np.argmax(amps))]
    assert abs(peak_ratio - 0.5) <= 0.0101
