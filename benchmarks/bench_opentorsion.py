"""Benchmark (b), docs/performance.md target 3: the 360-phase scan of one point against 360 openTorsion
``dsim`` runs on the same linear (beta = 0) model and time step, with the speed ratio and the peak-torque
agreement.

The model is the main example with both Cardan joints at beta = 0 (then exactly the linear chain, V7),
spinning at a constant speed with no prime-mover or propeller torque (openTorsion's dsim is a linear
deviation model), the propeller's hydrodynamic damping linearised as 2 Q/omega on the propeller disk in
both tools, and the case 1 ice torque applied along time at that constant speed (shaftcheck's
time-following table mode, since dsim cannot follow the propeller angle).

    python benchmarks/bench_opentorsion.py [--rpm 507] [--phases 360]

Two shaftcheck timings are printed: every phase run in lockstep (the kernel's own speed), and the
scan's way, where the response period derived from the model (shaftcheck.scan.symmetry) shows that
on this linear line every start phase responds alike, so one phase is run and copied.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
from _common import print_facts


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rpm", type=float, default=507.0)
    ap.add_argument("--phases", type=int, default=360)
    args = ap.parse_args()

    import opentorsion as ot

    from shaftcheck.excitation import ice_tables, milling_for_spec, q_max_for_spec
    from shaftcheck.model import build_model
    from shaftcheck.model.compiled import coordinate_speed_ratios, system_arrays
    from shaftcheck.model.modes import linear_matrices
    from shaftcheck.pipeline import highest_frequency
    from shaftcheck.scan.plan import automatic_dt
    from shaftcheck.solver.run import OperatingPoint, SolverSettings, ice_batch, steady_state
    from shaftcheck.solver.system import IceInput

    root = Path(__file__).resolve().parent.parent
    from shaftcheck.spec import load_spec

    spec = load_spec(root / "examples" / "polar_tug.yaml")
    line = build_model(spec)
    # beta = 0 everywhere and the joints held: the linear chain
    from dataclasses import replace

    line = replace(line, joints=tuple(replace(j, beta0=0.0, dynamic=False) for j in line.joints))
    w = args.rpm * 2 * math.pi / 60
    q_rated = line.propeller.torque_at_rated
    c_prop = 2 * q_rated * (w / line.propeller.rated_speed) ** 2 / w  # dQ/domega of Q0 (w/w0)^2
    pb = line.propeller.body
    bodies = list(line.bodies)
    bodies[pb] = replace(bodies[pb], c_abs=bodies[pb].c_abs + c_prop)
    pm = replace(line.prime_mover, control="torque", torque_curve=((0.0, 1e9), (1e4, 1e9)))
    line = replace(
        line, bodies=tuple(bodies), prime_mover=pm, propeller=replace(line.propeller, torque_at_rated=0.0)
    )

    # the propeller damper brakes the rotation by c_prop*w: a constant motor torque balances it, so the line
    # turns steadily at w and its deviations obey the same linear equations as openTorsion's model
    t_hold = c_prop * w
    sysa = system_arrays(line).with_loads(t_ff=t_hold, q0=0.0, w0=w)
    ratios = coordinate_speed_ratios(line)
    case = 1
    q_max = q_max_for_spec(spec).value
    mp = milling_for_spec(spec, case)
    tables = ice_tables(case, mp, q_max, None, dphi=2 * math.pi / 7200)
    ice = IceInput(tables.dphi, tables.torque, tables.bend_c, tables.bend_s)
    f_max = highest_frequency(spec, line, [0.0])
    dt = automatic_dt(f_max, mp.alpha_i, w, 20, 50)
    st = SolverSettings(dt=dt, settle_revolutions=1.0, tail_revolutions=1.0, torque_scale=q_max, tol_q=1e-10)
    op = OperatingPoint(w, t_hold, 0.0, w, ratios * w)
    phases = np.radians(np.arange(args.phases) * 360.0 / args.phases)

    # ---- shaftcheck: steady state + batch (warm up the compiled kernels first)
    steady = steady_state(sysa, op, st, phases[:2])
    ice_batch(sysa, op, st, steady, ice, ice_time_speed=w)
    t0 = time.perf_counter()
    steady = steady_state(sysa, op, st, phases)
    batch = ice_batch(sysa, op, st, steady, ice, ice_time_speed=w)
    t_ours = time.perf_counter() - t0
    steps = int(batch.steps.sum())
    # ---- shaftcheck as the scan runs it: the response period in the start phase, derived from the
    # model (shaftcheck.scan.symmetry): no joint terms, harmonics or bending coordinate -> every phase
    # responds alike, one phase is run and the others copy it
    from shaftcheck.scan.symmetry import phase_classes, response_period

    period = response_period(sysa, ratios, float(phases[1] - phases[0]))
    classes = phase_classes(list(np.degrees(phases)), period)
    t0 = time.perf_counter()
    steady_sym = steady_state(sysa, op, st, phases[classes.run])
    batch_sym = ice_batch(sysa, op, st, steady_sym, ice, ice_time_speed=w)
    t_sym = time.perf_counter() - t0
    sym_same = float(
        np.max(np.abs(batch_sym.spring_max[np.asarray(classes.source)] - batch.spring_max))
        / np.max(np.abs(batch.spring_max))
    )

    # ---- openTorsion: the same linear chain (coordinates = independent bodies), same dt
    M, C, K = linear_matrices(line, 0.0, 0.0)
    n = line.n_torsional
    M, C, K = M[:n, :n], C[:n, :n], K[:n, :n]
    # chain elements from the matrices: disks get the diagonal inertia, shafts the off-diagonal stiffness
    disks = [
        ot.Disk(i, I=float(M[i, i]), c=float(C[i, i] + sum(C[i, j] for j in range(n) if j != i)))
        for i in range(n)
    ]
    shafts = [
        ot.Shaft(i, i + 1, L=None, odl=None, k=float(-K[i, i + 1]), c=float(-C[i, i + 1]))
        for i in range(n - 1)
    ]
    asm = ot.Assembly(shafts, disk_elements=disks)
    t_end = float(np.median(batch.steps)) * dt
    times = np.arange(0.0, t_end + 0.5 * dt, dt)
    phi = w * times
    torque_ice = np.interp(phi, np.arange(tables.torque.size) * tables.dphi, tables.torque, right=0.0)
    prop_coord = line.body_coordinate(pb)
    t0 = time.perf_counter()
    ot_peaks = []
    for _ in range(args.phases):
        exc = ot.TransientExcitation(asm.dofs, times)
        exc.add_transient(prop_coord, -torque_ice)
        torques, _, _ = asm.dsim(exc)
        ot_peaks.append(np.max(np.abs(torques), axis=1))
    t_ot = time.perf_counter() - t0
    ot_peak = np.array(ot_peaks)[0]
    # openTorsion's torques are deviations from rest; shaftcheck's include the steady torque t_hold that
    # the line transmits: compare the dynamic part, max(max - mean, mean - min)
    mean = 0.5 * (steady.vib_max + steady.vib_min)
    ours = np.maximum(batch.spring_max[0] - mean, mean - batch.spring_min[0])
    # openTorsion's shaft list is the chain between consecutive coordinates; compare the springs
    # that connect consecutive independent bodies one to one (the line's springs in order)
    m = min(ot_peak.size, ours.size)
    agree = float(np.max(np.abs(ot_peak[:m] - ours[:m])) / np.max(ours[:m]))

    print_facts()
    print(f"      model: main example at beta = 0, {n} torsional coordinates, {args.rpm:g} rpm, case {case}")
    print(f"         dt: {dt:.4e} s, {int(np.median(batch.steps))} steps per run, {args.phases} phases")
    print(
        f" shaftcheck: {t_ours:.3f} s for {args.phases} phases ({steps / t_ours / 1e6:.2f} M phase-steps/s)"
    )
    print(f"openTorsion: {t_ot:.3f} s for {args.phases} dsim runs")
    print(
        f"      ratio: shaftcheck is {t_ot / t_ours:.2f}x "
        f"{'faster' if t_ot > t_ours else 'slower'} (all phases run)"
    )
    print(
        f"   symmetry: response period {math.degrees(period):g} deg -> {len(classes.run)} phase(s) run, "
        f"{t_sym:.3f} s, {t_ot / t_sym:.0f}x faster than openTorsion; copies equal the direct runs to "
        f"{sym_same:.1e} of the peak"
    )
    print(f"  agreement: max |peak difference| / peak = {agree:.2e} over {m} shafts")


if __name__ == "__main__":
    main()
