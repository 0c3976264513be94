"""The lockstep kernel against the first kernel's recorded envelopes (tests/data/make_kernel_fixture.py).

Same reduced plans (three examples: moving and held inclinations, spiders, PI speed loops, a geared
diesel with harmonics, stalls), same time steps, extrema at the steps (the first kernel's
definition), every phase run (no mirroring): spring extrema and the steady vibratory envelope
relative to each spring's peak, moving inclinations and speed minima relative to their values, the
reached start phases in rad.

Tolerance. The first kernel's converged run (``kernel_v1_converged.npz``: Newton iterated to
round-off, 1e-16 rad) is the reference. The comparison cannot be tighter than the runs' own
sensitivity to round-off: changing one spring stiffness by one unit in the last place (2.2e-16) moves
these envelopes by up to 2e-8 of the peak (``test_one_ulp_of_input_moves_the_envelopes_by_1e_8``:
thousands of steps with unwrapped angles of ~100 rad, through lightly damped modes, the PI torque limit
and stall detection). The lockstep kernel agrees with the first kernel to 5e-8 of the peak, i.e.
within that floor; most units agree to 1e-9 to 4e-9.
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

from make_kernel_fixture import MARCH_MODELS, POINTS  # noqa: E402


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
        # the first kernel's steady state: settle_revolutions, then two revolutions, no periodicity
        # test (the test that settles on until periodic is checked in tests/test_scan.py)
        plan.settings["steady_tol"] = None
        plan.mirror_phases = False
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
    inclinations to the inclination, speed minima of the phases that do not stall to the unit's largest
    speed minimum; the reached phase in rad (the first kernel aimed the snapshot from the state before
    its last Newton increment: 3e-11 rad). Asserts the stall flags and (within one step) the stall
    times."""
    worst = {"torque": 0.0, "beta": 0.0, "speed": 0.0, "phase": 0.0}
    for key, r in rerun.items():
        scale = np.maximum(np.abs(fixture[f"{key}/spring_max"]), np.abs(fixture[f"{key}/spring_min"])).max(
            axis=0
        )
        for f in ("spring_max", "spring_min", "vib_max", "vib_min"):
            worst["torque"] = max(
                worst["torque"], float((np.abs(getattr(r, f) - fixture[f"{key}/{f}"]) / scale).max())
            )
        for f in ("beta_max", "beta_min"):
            ref = fixture[f"{key}/{f}"]
            moving = np.isfinite(ref)  # the first kernel kept no envelope for a held inclination
            if moving.any():
                d = np.abs(getattr(r, f)[moving] - ref[moving]) / np.abs(ref[moving])
                worst["beta"] = max(worst["beta"], float(d.max()))
        running = ~fixture[f"{key}/stalled"]  # a stalled phase's minimum is its speed at standstill
        for f in ("prop_speed_min", "motor_speed_min"):
            ref = fixture[f"{key}/{f}"]
            if running.any():
                d = np.abs(getattr(r, f)[running] - ref[running]) / np.abs(ref).max()
                worst["speed"] = max(worst["speed"], float(d.max()))
        worst["phase"] = max(
            worst["phase"], float(np.abs(r.phase_actual - fixture[f"{key}/phase_actual"]).max())
        )
        assert np.array_equal(r.stalled, fixture[f"{key}/stalled"]), key
        assert np.all(np.abs(r.stall_time - fixture[f"{key}/stall_time"]) <= 1.01 * r.dt), key
    assert worst["phase"] <= 1e-10, worst
    for k in ("torque", "beta", "speed"):
        assert worst[k] <= tol, (k, worst)
    return worst


def test_lockstep_kernel_reproduces_the_first_kernels_converged_envelopes(rerun):
    _compare(rerun, _fixture("kernel_v1_converged.npz"), 5e-8)


def test_one_ulp_of_input_moves_the_envelopes_by_1e_8():
    """The floor under the tolerance above: the same kernel, one spring stiffness changed by 2.2e-16,
    moves the main example's envelope at MCR (case 3, inclination 3 deg) by more than 5e-9 of the
    peak (2e-8 measured)."""
    import copy

    conv = _fixture("kernel_v1_converged.npz")
    plan = ScanPlan.from_dict(json.loads(str(conv["plans_json"]))["polar_tug"])
    plan.settings.pop("tol_q", None)
    plan.settings.pop("tol_r", None)
    plan.settings["extrema"] = "steps"
    plan.settings["steady_tol"] = None  # the fixture's steady-state rule, as in rerun()
    plan.mirror_phases = False
    line = build_model(load_spec(examples_dir() / "polar_tug.yaml"))
    inputs = scan_inputs(line, plan)
    unit = (2, 2, 0)
    r0 = run_unit(inputs.system, inputs.coord_ratios, plan, unit, inputs.ice[(2, 0)])
    perturbed = copy.deepcopy(inputs)
    perturbed.system.spring_f[0, 0] *= 1.0 + 2.220446049250313e-16
    r1 = run_unit(perturbed.system, perturbed.coord_ratios, plan, unit, perturbed.ice[(2, 0)])
    scale = np.maximum(np.abs(r0.spring_max), np.abs(r0.spring_min)).max(axis=0)
    moved = float((np.abs(r1.spring_max - r0.spring_max) / scale).max())
    assert 5e-9 < moved < 5e-8, moved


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
    for label, kw in MARCH_MODELS.items():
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
        # 3000 steps from a given state, no long settling: agreement far inside the floor above
        assert np.abs(hist.spring_torque - ref).max() <= 1e-9 * scale, label
