"""Numerical faults (issue 9, item 4): forced Newton and coupling non-convergence, a stalled propeller and
an inclination leaving the joint's range.

A failing grid point is a typed error (ConvergenceError, InclinationRangeError) whose message names the
case, speed, beta0, the time and step (and the ice start phase when it happened in the ice sequence);
the scan goes on with the other points, lists the failed ones in ScanResult.failures, keeps no NaN in
its arrays (the failed slots hold zeros with ok = False), does not cache them (a rerun reports them
again), and the verdict of such a scan is 'analysis failed' (exit code 3). A stall is not an error: it
is flagged per phase in ScanResult.stalled with its time, and the verdict carries a stall notice.
"""

from __future__ import annotations

import copy
import json
import math
import re

import numpy as np
import pytest
from test_reliability_models import SPEC, edit, small_plan

from shaftcheck.errors import ConvergenceError, PointInfo
from shaftcheck.model import build_model
from shaftcheck.pipeline import make_plan, run_scan, scan_inputs
from shaftcheck.scan.plan import ScanPlan
from shaftcheck.scan.result import ScanResult
from shaftcheck.scan.unit import unit_steady_state, where
from shaftcheck.solver.run import SolverSettings, ice_batch
from shaftcheck.spec import load_spec_text
from shaftcheck.verdict import build_results

LOCATION = re.compile(
    r"\[case (\d), speed ([\d.]+) rpm, (?:phase ([\d.]+) deg, )?beta0 ([\d.]+) deg, t = ([\d.e+-]+) s, "
    r"step (\d+)\]$"
)


@pytest.fixture(scope="module")
def base():
    spec = load_spec_text(SPEC, "vessel.yaml")
    line = build_model(spec)
    return spec, line, small_plan(make_plan(spec, line))


def located(message: str, plan: ScanPlan, s: int) -> dict[str, float]:
    """The grid point and time named at the end of a failure message, checked against the plan."""
    m = LOCATION.search(message)
    assert m, f"no location in {message!r}"
    case, rpm, phase, beta0, t, step = m.groups()
    assert int(case) == plan.cases[0].case
    assert float(rpm) == pytest.approx(plan.speeds[s].rpm, rel=1e-5)
    assert float(beta0) == pytest.approx(math.degrees(plan.betas[0]), rel=1e-5)
    return {"phase": float(phase) if phase else math.nan, "t": float(t), "step": int(step)}


def assert_no_nan(result: ScanResult) -> None:
    for name in ScanResult.ARRAY_FIELDS:
        assert np.isfinite(getattr(result, name)).all(), name
    json.dumps(result.to_dict(), allow_nan=False)  # the saved result has no NaN either


def scan_with(line, plan: ScanPlan, cache=None, **settings) -> ScanResult:
    p = copy.deepcopy(plan)
    p.settings.update(settings)
    return run_scan(line, p, executor="serial", cache_dir=cache)


# ---------------------------------------------------------------------------------------------------
# non-convergence


def test_newton_limited_to_one_iteration_fails_every_unit_typed(base, tmp_path) -> None:
    spec, line, plan = base
    result = scan_with(line, plan, cache=tmp_path / "cache", max_newton=1)
    assert not result.ok.any()
    assert len(result.failures) == plan.n_units
    for s, f in enumerate(result.failures):
        assert f["kind"] == "ConvergenceError"
        assert f["message"].startswith("not converged: Newton iterations did not converge")
        at = located(f["message"], plan, s)
        assert at["step"] >= 0 and at["t"] >= 0.0  # the first step of the settling run fails
    assert_no_nan(result)
    assert not list((tmp_path / "cache").rglob("*.npz"))  # failures are not cached
    again = scan_with(line, plan, cache=tmp_path / "cache", max_newton=1)
    assert again.meta["run"]["computed"] == plan.n_units and len(again.failures) == plan.n_units
    doc = build_results(spec, line, plan, result)
    assert doc["verdict"]["status"] == "analysis failed" and doc["verdict"]["exit_code"] == 3
    assert doc["verdict"]["analysis_failures"] == plan.n_units
    assert "none of the" in doc["verdict"]["summary"]


def test_newton_failure_in_the_ice_sequence_names_the_phase(base) -> None:
    # the steady state with the plan's settings, then the ice batch with one Newton iteration per step
    _, line, plan = base
    inputs = scan_inputs(line, plan)
    sysb, op, st, steady = unit_steady_state(
        inputs.system, inputs.coord_ratios, plan, 0, 1, 0, np.radians(plan.phases_deg)
    )
    one = SolverSettings(**{**st.to_dict(), "max_newton": 1})
    with pytest.raises(ConvergenceError) as err:
        ice_batch(sysb, op, one, steady, inputs.ice[(0, 0)], where(plan, 0, 1, 0))
    msg = str(err.value)
    assert "Newton iterations did not converge" in msg and "2 phase(s) failed" in msg
    at = located(msg, plan, 1)
    assert at["phase"] == plan.phases_deg[0] and at["step"] == 0
    assert err.value.where.phase_deg == plan.phases_deg[0]


def test_staggered_coupling_limited_to_one_sweep_fails_typed(base) -> None:
    _, line, plan = base
    result = scan_with(line, plan, coupling="staggered", max_coupling=1)
    assert not result.ok.any() and len(result.failures) == plan.n_units
    for s, f in enumerate(result.failures):
        assert f["kind"] == "ConvergenceError"
        assert "torsion-inclination coupling iterations did not converge" in f["message"]
        located(f["message"], plan, s)
    assert_no_nan(result)
    # the same plan with the default limit converges: the failure was the limit, not the model
    assert scan_with(line, plan, coupling="staggered").ok.all()


# ---------------------------------------------------------------------------------------------------
# the inclination leaves the joint's range


@pytest.mark.parametrize(
    "change",
    [
        ("k_beta: 2.8 MN*m/rad", "k_beta: 20 kN*m/rad"),  # a 140 times softer tilt support
        # ten times the ice bending moment on a joint scanned at 3 deg
        ("inclinations: [5 deg]", "inclinations: [3 deg]\n  ice_bending: {scale: 10}"),
    ],
    ids=["tiny-k_beta", "huge-bending-scale"],
)
def test_beta_excursion_is_a_typed_error_naming_phase_and_time(change) -> None:
    spec = load_spec_text(edit(change), "vessel.yaml")
    line = build_model(spec)
    plan = small_plan(make_plan(spec, line))
    result = run_scan(line, plan, executor="serial")
    assert not result.ok.any() and len(result.failures) == plan.n_units
    for s, f in enumerate(result.failures):
        assert f["kind"] == "InclinationRangeError"
        assert f["message"].startswith("inclination out of range: a joint inclination left (0, 45) deg")
        at = located(f["message"], plan, s)
        assert at["phase"] in plan.phases_deg  # it happened during the ice sequence of that phase
        assert at["t"] > 0.0 and at["step"] > 0
        # the structured fields say the same, and the detail names the joint and the angle it reached
        assert (f["phase_deg"], f["step"]) == (at["phase"], at["step"])
        assert f["time_s"] == pytest.approx(at["t"], rel=1e-5)
        m = re.match(
            r"a joint inclination left \(0, 45\) deg: joint 'UJ1' reached (-?[\d.e+-]+) deg", f["detail"]
        )
        assert m, f["detail"]
        reached = float(m.group(1))
        assert reached >= 45.0 or reached <= 0.0  # outside the range, by the step that left it
        assert abs(reached - (45.0 if reached > 0 else 0.0)) < 10.0  # just outside, not a wild value
    assert_no_nan(result)


# ---------------------------------------------------------------------------------------------------
# a stalled propeller: flagged, not an error


def test_stalled_propeller_is_flagged_in_the_scan_result_and_the_verdict() -> None:
    # at 5 rpm the ice torque (Q_max about 20 kN*m) exceeds what the motor (9.17 kN*m) and the little
    # kinetic energy of the line can carry: the propeller stops during the first impacts
    text = edit(
        ("speed_min: 300 rpm", "speed_min: 5 rpm"), ("speeds: {from: 300 rpm", "speeds: {from: 5 rpm")
    )
    spec = load_spec_text(text, "vessel.yaml")
    line = build_model(spec)
    plan = small_plan(make_plan(spec, line), speeds=(0, -1))
    assert plan.speeds[0].rpm == pytest.approx(5.0)
    result = run_scan(line, plan, executor="serial")
    assert result.ok.all() and not result.failures  # not an error
    assert result.stalled[0, 0, 0].all()  # every phase at 5 rpm stalls ...
    assert not result.stalled[0, 1, 0].any()  # ... and none at the top speed
    assert (result.stall_time[0, 0, 0] > 0).all() and (result.stall_time[0, 1, 0] == 0).all()
    # the run ends at the step where the propeller speed crosses zero: the minimum is 0 or just below
    assert (result.prop_speed_min[0, 0, 0] <= 0).all() and (result.prop_speed_min[0, 0, 0] > -0.05).all()
    assert (result.peak_abs()[0, 0, 0] > 0).all()  # the envelope up to standstill is kept
    assert_no_nan(result)
    doc = build_results(spec, line, plan, result)
    stalls = [n for n in doc["verdict"]["notices"] if n["kind"] == "stall"]
    assert stalls and doc["verdict"]["stalled_sequences"] == len(plan.phases_deg)
    assert doc["verdict"]["analysis_failures"] == 0


# ---------------------------------------------------------------------------------------------------
# a scan where some points fail


def test_partly_failed_scan_keeps_the_good_points_and_reports_analysis_failed() -> None:
    # a dynamic joint scanned at 0 and 5 deg: the 0-deg units fail (typed), the 5-deg ones compute.
    # The spec refuses beta0 = 0 for a dynamic joint (tests/test_reliability_models.py), so the plan is
    # edited behind its back: the solver must still fail typed, at the start (t = 0, step 0), before
    # the ice
    spec = load_spec_text(SPEC, "vessel.yaml")
    line = build_model(spec)
    full = make_plan(spec, line)
    plan = small_plan(full)
    plan.betas = [0.0, *full.betas]
    result = run_scan(line, plan, executor="serial")
    assert result.ok[:, :, 1].all() and not result.ok[:, :, 0].any()
    assert [f["beta0_deg"] for f in result.failures] == [0.0, 0.0]
    for f in result.failures:  # structured location: before the ice (no phase), at step 0
        assert f["kind"] == "InclinationRangeError" and f["phase_deg"] is None and f["step"] == 0
        assert f["time_s"] == 0.0
        assert f["detail"].startswith("a joint inclination left (0, 45) deg: joint 'UJ1' reached")
        at = PointInfo(f["case"], f["speed_rpm"], None, f["beta0_deg"], f["time_s"], f["step"]).describe()
        assert f["message"] == f"inclination out of range: {f['detail']} [{at}]"
    worst = result.worst(1)
    assert worst["beta_index"] == 1  # the failed slots (zeros) are never the worst point
    assert worst["value"] == pytest.approx(float(result.peak_abs()[:, :, 1, :, 1].max()), rel=1e-15)
    assert_no_nan(result)
    back = ScanResult.from_dict(json.loads(json.dumps(result.to_dict())))
    assert back.failures == result.failures and np.array_equal(back.ok, result.ok)
    doc = build_results(spec, line, plan, result)
    v = doc["verdict"]
    assert v["status"] == "analysis failed" and v["exit_code"] == 3 and v["analysis_failures"] == 2
    assert "2 of 4 grid point(s) did not complete" in v["summary"]
    errors = [n for n in v["notices"] if n["kind"] == "analysis"]
    assert len(errors) == 2 and all("InclinationRangeError" == n["error_kind"] for n in errors)


# ---------------------------------------------------------------------------------------------------
# the static equilibrium before the run


def test_static_equilibrium_failure_names_the_grid_point_and_the_coordinate(monkeypatch) -> None:
    # forced: one Newton iteration from the untwisted line cannot reach the equilibrium, so the static
    # equilibrium before the run (shaftcheck.solver.run.static_start) gives up. The error must say where
    # (case, speed, beta0) and what (the residual and the coordinate it sits on).
    import shaftcheck.solver.run as solver_run

    spec = load_spec_text(SPEC, "vessel.yaml")
    line = build_model(spec)
    plan = small_plan(make_plan(spec, line))
    monkeypatch.setattr(solver_run, "STATIC_MAX_ITER", 1)
    result = run_scan(line, plan, executor="serial")
    assert not result.ok.any() and len(result.failures) == plan.n_units
    names = {b.name for b in line.bodies}
    for s, f in enumerate(result.failures):
        assert f["kind"] == "ConvergenceError" and f["phase_deg"] is None, f
        assert f["detail"].startswith("static equilibrium at the operating speed did not converge"), f
        m = re.search(r"largest residual torque ([\d.e+-]+) N\*m at '([^']+)'", f["detail"])
        assert m and (m.group(2) in names or m.group(2).startswith("beta ")), f
        assert f"speed {plan.speeds[s].rpm:.6g} rpm" in f["message"] and "case 1" in f["message"], f
        assert f"beta0 {math.degrees(plan.betas[0]):.6g} deg" in f["message"], f
    assert_no_nan(result)


def test_extremely_soft_coupling_computes_and_the_ice_stalls_the_almost_free_propeller() -> None:
    # 10 N*m/rad: the mean torque twists the coupling by about 800 rad, which the linear coupling law
    # allows; the propeller is then almost decoupled from the motor. At 300 rpm its kinetic energy
    # (J omega^2 / 2 with the shaft, yoke and propeller inertia) is far below what the first impacts
    # take, so it stops (a stall, flagged, not an error); at the top speed it slows but keeps turning.
    spec = load_spec_text(edit(("k: 1.5 MN*m/rad", "k: 10 N*m/rad")), "vessel.yaml")
    line = build_model(spec)
    plan = small_plan(make_plan(spec, line))
    result = run_scan(line, plan, executor="serial")
    assert result.ok.all() and not result.failures
    assert result.stalled[0, 0, 0].all() and not result.stalled[0, 1, 0].any()
    top = plan.speeds[1].prop_speed
    assert (result.prop_speed_min[0, 1, 0] > 0.2 * top).all() and (result.prop_speed_min[0, 1, 0] < top).all()
    assert_no_nan(result)
