"""Write the regression fixtures of the first solver kernel (envelopes and histories).

The fixtures were written by the *first* solver kernel (SOLVER_VERSION 1, per-phase generic evaluation,
commit d5beb28) before it was replaced by the lockstep kernel:

* ``kernel_v1_converged.npz`` (``--tight``): Newton tolerances 1e-16 rad and 1e-16 relative, i.e. the
  Newton iteration runs until round-off stops it (its iteration cap), so that the numbers are the
  converged Newmark solution of the first kernel's equations, not its iteration error;
* ``kernel_v1_as_shipped.npz``: the plan's own tolerances (1e-9 rad, 1e-7 relative) as the first kernel
  ran them. The two differ by up to 3.8e-8 of a spring's peak torque: that is the first kernel's
  iteration error at its shipped tolerances (its spring torques came from the evaluation before the
  last Newton increment).

tests/test_kernel_regression.py reruns the same reduced plans with the current kernel at the same time
steps, with the extrema taken at the time steps as the first kernel did, and requires agreement to 1e-9
of each spring's peak torque with the converged fixture (and to 5e-8 with the as-shipped one).

Do not regenerate it with a later kernel: it is the record of what the first kernel computed. It holds

* a reduced plan of the main example (cases 1-4, three speeds including the stalling 300 rpm and the
  blade-order resonance, inclinations 3 and 8 deg, eight phases),
* a few points of each other example,
* two ``march`` histories of the 4-DOF joint model of tests/solver_models.py (dynamic beta; PI speed
  loop; ice table).

Each plan is stored as its JSON (``ScanPlan.to_dict``), so the test does not depend on how later
versions choose speeds or time steps.

    python tests/data/make_kernel_fixture.py --out tests/data/kernel_v1_as_shipped.npz
    python tests/data/make_kernel_fixture.py --tight --out tests/data/kernel_v1_converged.npz
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from shaftcheck.model import build_model  # noqa: E402
from shaftcheck.pipeline import make_plan, scan_inputs  # noqa: E402
from shaftcheck.resources import examples_dir  # noqa: E402
from shaftcheck.scan.unit import run_unit  # noqa: E402
from shaftcheck.spec import load_spec  # noqa: E402

# the recorded march histories: tests/solver_models.joint_line with these arguments (dynamic beta)
MARCH_MODELS = {
    "joint_dynamic_torque": {"control": "torque", "c1": 2e3, "c2": 1e3, "c_beta": 2e4, "q0": 2e4},
    "joint_dynamic_pi": {
        "control": "speed",
        "kp": 2e5,
        "ki": 4e5,
        "c1": 2e3,
        "c2": 1e3,
        "c_beta": 2e4,
        "q0": 2e4,
    },
}

# (example, case indices, speed selector, beta indices, phases [deg])
POINTS = {
    "polar_tug": (
        [0, 1, 2, 3],
        ("first", "resonance", "mcr"),
        [0, 2],
        [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0],
    ),
    "baltic_diesel_geared": ([0, 2], ("first", "bollard"), [0], [0.0, 60.0, 120.0, 180.0, 240.0, 300.0]),
    "pc5_ducted": ([0, 3], ("resonance", "bollard"), [0], [0.0, 90.0, 200.0]),
}

FIELDS = (
    "spring_max",
    "spring_min",
    "time_of_absmax",
    "beta_max",
    "beta_min",
    "prop_speed_min",
    "motor_speed_min",
    "motor_torque_max",
    "phase_actual",
    "stalled",
    "stall_time",
    "vib_max",
    "vib_min",
)


def _speed_indices(plan, selectors) -> list[int]:
    out = []
    for sel in selectors:
        if sel == "first":
            out.append(0)
        elif sel == "mcr":
            out.append(next(i for i, s in enumerate(plan.speeds) if s.kind == "mcr"))
        elif sel == "bollard":
            out.append(next(i for i, s in enumerate(plan.speeds) if s.kind == "bollard"))
        elif sel == "resonance":
            res = [i for i, s in enumerate(plan.speeds) if s.kind == "resonance"]
            out.append(res[len(res) // 2])
    return out


def reduced_plan(name: str):
    cases, speeds, betas, phases = POINTS[name]
    spec = load_spec(examples_dir() / f"{name}.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    si = _speed_indices(plan, speeds)
    p = copy.deepcopy(plan)
    p.cases = [plan.cases[c] for c in cases]
    p.speeds = [plan.speeds[s] for s in si]
    p.dt = [[plan.dt[c][s] for s in si] for c in cases]
    p.betas = [plan.betas[b] for b in betas]
    if plan.joint_betas:
        p.joint_betas = [plan.joint_betas[b] for b in betas]
    p.phases_deg = list(phases)
    return line, p


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tight", action="store_true")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    arrays: dict[str, np.ndarray] = {}
    plans = {}
    for name in POINTS:
        line, plan = reduced_plan(name)
        if args.tight:
            plan.settings["tol_q"] = 1e-16
            plan.settings["tol_r"] = 1e-16
        plans[name] = plan.to_dict()
        inputs = scan_inputs(line, plan)
        for u in plan.units():
            c, s, b = u
            r = run_unit(inputs.system, inputs.coord_ratios, plan, u, inputs.ice[(c, b)])
            assert r.ok, r.error
            key = f"{name}/{c}-{s}-{b}"
            for f in FIELDS:
                arrays[f"{key}/{f}"] = np.asarray(getattr(r, f))
            arrays[f"{key}/periodicity"] = np.asarray(r.periodicity)
            print(f"{key}: peak {np.max(np.maximum(r.spring_max, -r.spring_min)):.6g} N*m, steps {r.steps}")
    # march histories of the 4-DOF joint model (tests/solver_models.py)
    sys.path.insert(0, str(HERE.parent / "tests"))
    from solver_models import joint_line

    from shaftcheck.model.compiled import system_arrays
    from shaftcheck.solver.run import march
    from shaftcheck.solver.system import IceInput

    for label, kw in MARCH_MODELS.items():
        line = joint_line(**kw)
        sysa = system_arrays(line)
        sysa = sysa.with_loads(t_ff=2e4)
        n = sysa.n
        w = 200 * 2 * math.pi / 60
        q0 = np.zeros(n)
        q0[-1] = math.radians(8.0)
        v0 = np.zeros(n)
        v0[: line.n_torsional] = w
        phi = np.linspace(0.0, 4 * math.pi, 1441)
        torque = 3e4 * np.clip(np.sin(4 * phi), 0.0, None) * (phi < 3 * math.pi)
        ice = IceInput(phi[1] - phi[0], torque, 0.3 * torque, -0.2 * torque)
        tol = (1e-16, 1e-16) if args.tight else (1e-12, 1e-6)
        hist, _ = march(sysa, q0, v0, 2e-4, 3000, coupling="staggered", ice=ice, tol_q=tol[0], tol_r=tol[1])
        arrays[f"march/{label}/t"] = hist.t
        arrays[f"march/{label}/spring_torque"] = hist.spring_torque
        arrays[f"march/{label}/q"] = hist.q
        arrays[f"march/{label}/motor_torque"] = hist.motor_torque
        print(f"march/{label}: peak {np.abs(hist.spring_torque).max():.6g} N*m")
    arrays["plans_json"] = np.array(json.dumps(plans, sort_keys=True))
    np.savez_compressed(args.out, **arrays)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
