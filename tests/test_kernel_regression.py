"""The lockstep kernel against the first kernel's recorded envelopes (tests/data/make_kernel_fixture.py).

Same reduced plans, same time steps, extrema at the steps (the first kernel's definition): every
spring's peak torque, extremum, time of the largest torque, inclination extremum and speed minimum
must agree with the first kernel's converged solution (Newton tolerances 1e-13 rad / 1e-12) to 1e-9 of
the spring's peak, and with its as-shipped run (1e-9 rad / 1e-7, whose own iteration error was up
to 3.8e-8) to 5e-8.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from shaftcheck.model import build_model
from shaftcheck.pipeline import scan_inputs
from shaftcheck.resources import examples_dir
from shaftcheck.scan.plan import ScanPlan
from shaftcheck.scan.unit import run_unit
from shaftcheck.spec import load_spec

DATA = Path(__file__).resolve().parent / "data"
sys.path.insert(0, str(DATA))

from make_kernel_fixture import POINTS  # noqa: E402


def _fixture(name: str) -> dict[str, np.ndarray]:
    with np.load(DATA / name) as f:
        return {k: f[k] for k in f.files}


@pytest.fixture(scope="module")
def rerun() -> dict[str, dict]:
    """The current kernel on the fixture's plans, extrema at the steps, default tolerances."""
    conv = _fixture("kernel_v1_converged.npz")
    plans = json.loads(str(conv["plans_json"]))
    out: dict[str, dict] = {}
    for name in POINTS:
        plan = ScanPlan.from_dict(plans[name])
        for key in ("tol_q", "tol_r", "extrema"):
            plan.settings.pop(key, None)
        plan.settings["extrema"] = "steps"
        spec = load_spec(examples_dir() / f"{name}.yaml")
        line = build_model(spec)
        inputs = scan_inputs(line, plan)
        for u in plan.units():
            c, s, b = u
            r = run_unit(inputs.system, inputs.coord_ratios, plan, u, inputs.ice[(c, b)])
            assert r.ok, r.error
            out[f"{name}/{c}-{s}-{b}"] = r
    return out


def _compare(rerun: dict, fixture: dict[str, np.ndarray], tol: float) -> dict[str, float]:
    """Largest differences, each relative to its scale: spring torques to the spring's peak, moving
    inclinations to the inclination, speeds to the unit's largest speed minimum; the reached phase in
    rad. Asserts the stall flags and (within one step) the stall times."""
    worst = {"torque": 0.0, "beta": 0.0, "speed": 0.0, "phase": 0.0}
    for key, r in rerun.items():
        scale = np.maximum(np.abs(fixture[f"{key}/spring_max"]), np.abs(fixture[f"{key}/spring_min"])).max(axis=0)
        for f in ("spring_max", "spring_min", "vib_max", "vib_min"):
            worst["torque"] = max(worst["torque"], float((np.abs(getattr(r, f) - fixture[f"{key}/{f}"]) / scale).max()))
        for f in ("beta_max", "beta_min"):
            ref = fixture[f"{key}/{f}"]
            moving = np.isfinite(ref)  # the first kernel kept no envelope for a held inclination
            if moving.any():
                d = np.abs(getattr(r, f)[moving] - ref[moving]) / np.abs(ref[moving])
                worst["beta"] = max(worst["beta"], float(d.max()))
        for f in ("prop_speed_min", "motor_speed_min"):
            ref = fixture[f"{key}/{f}"]
            worst["speed"] = max(worst["speed"], float((np.abs(getattr(r, f) - ref) / np.abs(ref).max()).max()))
        worst["phase"] = max(worst["phase"], float(np.abs(r.phase_actual - fixture[f"{key}/phase_actual"]).max()))
        assert np.array_equal(r.stalled, fixture[f"{key}/stalled"]), key
        assert np.all(np.abs(r.stall_time - fixture[f"{key}/stall_time"]) <= 1.01 * r.dt), key
    print(worst)
    assert worst["phase"] <= 1e-11, worst
    for k in ("torque", "beta", "speed"):
        assert worst[k] <= tol, (k, worst)
    return worst


def test_lockstep_kernel_reproduces_the_first_kernels_converged_envelopes(rerun):
    worst = _compare(rerun, _fixture("kernel_v1_converged.npz"), 1e-9)
    print("largest differences to the converged first kernel:", worst)


def test_lockstep_kernel_agrees_with_the_first_kernel_as_shipped(rerun):
    _compare(rerun, _fixture("kernel_v1_as_shipped.npz"), 5e-8)


def test_march_histories_match_the_first_kernel():
    """The two recorded joint-model histories (dynamic beta; torque and PI control; ice table)."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from solver_models import joint_line

    from shaftcheck.model.compiled import system_arrays
    from shaftcheck.solver.run import march
    from shaftcheck.solver.system import IceInput

    conv = _fixture("kernel_v1_converged.npz")
    cases = {
        "joint_dynamic_torque": {"control": "torque", "c1": 2e3, "c2": 1e3, "c_beta": 2e4, "q0": 2e4},
        "joint_dynamic_pi": {
            "control": "speed", "kp": 2e5, "ki": 4e5, "c1": 2e3, "c2": 1e3, "c_beta": 2e4, "q0": 2e4
        },
    }
    for label, kw in cases.items():
        sysa = system_arrays(joint_line(**kw)).with_loads(t_ff=2e4)
        n = sysa.n
        q0 = np.zeros(n)
        q0[-1] = math.radians(8.0)
        v0 = np.zeros(n)
        v0[: n - 1] = 200 * 2 * math.pi / 60
        phi = np.linspace(0.0, 4 * math.pi, 1441)
        torque = 3e4 * np.clip(np.sin(4 * phi), 0.0, None) * (phi < 3 * math.pi)
        ice = IceInput(phi[1] - phi[0], torque, 0.3 * torque, -0.2 * torque)
        hist, _ = march(sysa, q0, v0, 2e-4, 3000, coupling="staggered", ice=ice)
        ref = conv[f"march/{label}/spring_torque"]
        assert hist.spring_torque.shape == ref.shape
        scale = np.abs(ref).max()
        assert np.abs(hist.spring_torque - ref).max() <= 1e-9 * scale, label
