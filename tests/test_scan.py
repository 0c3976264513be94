"""The scan: single point = batch, executors bit-identical, cache hit/resume/corruption (issue 6)."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from shaftcheck.model import build_model
from shaftcheck.pipeline import make_plan, run_scan, simulate_point
from shaftcheck.scan.result import ScanResult
from shaftcheck.spec import load_spec


@pytest.fixture(scope="module")
def small(examples):
    """The main example on a small grid: cases 1 and 4, three speeds, one inclination, six phases."""
    spec = load_spec(examples / "polar_tug.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    p = copy.deepcopy(plan)
    keep_c = [0, 3]
    keep_s = [0, len(plan.speeds) // 2, len(plan.speeds) - 1]
    p.cases = [plan.cases[i] for i in keep_c]
    p.speeds = [plan.speeds[i] for i in keep_s]
    p.dt = [[plan.dt[c][s] for s in keep_s] for c in keep_c]
    p.betas = [plan.betas[1]]
    p.phases_deg = [0.0, 60.0, 120.0, 180.0, 240.0, 300.0]
    p.settings["settle_revolutions"] = 6.0
    return spec, line, p


def _same(a: ScanResult, b: ScanResult) -> None:
    for name in ScanResult.ARRAY_FIELDS:
        if name == "seconds":
            continue
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_scan_grid_is_complete_and_finite(small):
    _, line, plan = small
    res = run_scan(line, plan, executor="serial")
    assert res.ok.all() and not res.failures
    assert res.spring_max.shape == (2, 3, 1, 6, len(line.springs))
    assert np.isfinite(res.spring_max).all() and np.isfinite(res.spring_min).all()
    # the peak torque exceeds the steady mean torque: the ice loads the line
    assert (res.spring_max.max(axis=3) > res.vib_max).all()


def test_single_point_equals_batch(small):
    """The simulate path (one phase) reproduces the batch envelope to <= 1e-9 relative (bit for bit)."""
    spec, line, plan = small
    res = run_scan(line, plan, executor="serial")
    c, s, p = 1, 1, 2
    full_plan = make_plan(spec, line)
    # simulate_point builds its own plan from the spec; use the small plan's settle length in both
    import shaftcheck.pipeline as pl

    original = pl.make_plan

    def patched(spec_, line_, quick=False):
        q = original(spec_, line_, quick)
        q.settings["settle_revolutions"] = plan.settings["settle_revolutions"]
        return q

    pl.make_plan = patched
    try:
        tr = simulate_point(
            spec,
            line,
            plan.cases[c].case,
            plan.speeds[s].rpm,
            plan.phases_deg[p],
            math.degrees(plan.betas[0]),
        )
    finally:
        pl.make_plan = original
    assert full_plan.f_max == plan.f_max
    for k in range(len(line.springs)):
        batch_peak = res.peak_abs()[c, s, 0, p, k]
        single_peak = tr.peaks()["springs"][line.springs[k].name]["peak_abs"]
        assert abs(single_peak - batch_peak) <= 1e-9 * batch_peak


def test_executors_give_bit_identical_results(small):
    _, line, plan = small
    serial = run_scan(line, plan, executor="serial")
    procs = run_scan(line, plan, executor="processes", workers=2)
    _same(serial, procs)


def test_dask_local_cluster_gives_bit_identical_results(small):
    pytest.importorskip("dask.distributed")
    _, line, plan = small
    p = copy.deepcopy(plan)
    p.speeds = p.speeds[:2]
    p.dt = [row[:2] for row in p.dt]
    serial = run_scan(line, p, executor="serial")
    dask = run_scan(line, p, executor="dask", workers=2)
    _same(serial, dask)
    assert dask.meta["run"]["executor"] == "dask"


def test_cache_rerun_resume_and_corruption(small, tmp_path):
    _, line, plan = small
    cache = tmp_path / "cache"
    reference = run_scan(line, plan, executor="serial")
    n = plan.n_units

    # interrupted scan: stop after 2 units (as Ctrl-C would); their results are already in the cache
    class StopScanError(Exception):
        pass

    def interrupt(done, total, unit):
        if unit is not None and done >= 2:
            raise StopScanError

    with pytest.raises(StopScanError):
        run_scan(line, plan, executor="serial", cache_dir=cache, progress=interrupt)
    resumed = run_scan(line, plan, executor="serial", cache_dir=cache)
    assert resumed.meta["run"]["computed"] == n - 2 and resumed.meta["run"]["cached"] == 2
    _same(reference, resumed)
    again = run_scan(line, plan, executor="serial", cache_dir=cache)
    assert again.meta["run"]["computed"] == 0
    _same(reference, again)
    # corrupt one entry: detected, recomputed, result unchanged
    entry = sorted(cache.rglob("*.npz"))[0]
    blob = bytearray(entry.read_bytes())
    blob[len(blob) // 2] ^= 0xFF
    entry.write_bytes(bytes(blob))
    healed = run_scan(line, plan, executor="serial", cache_dir=cache)
    assert healed.meta["run"]["corrupt_cache_entries"] == 1 and healed.meta["run"]["computed"] == 1
    _same(reference, healed)


def test_scan_result_json_round_trip(small, tmp_path):
    _, line, plan = small
    res = run_scan(line, plan, executor="serial")
    res.save(tmp_path / "scan.json")
    back = ScanResult.load(tmp_path / "scan.json")
    _same(res, back)
    fig = back.plot_speed_sweep(0, allowable=5e4, allowable_label="0.8 T_Kmax")
    assert fig.axes and fig.axes[0].get_xlabel() == "propeller speed [rpm]"


def _design_spec(examples, uj1_beta: str):
    """The main example without analysis.inclinations and with UJ1 (a fixed joint) at ``uj1_beta``."""
    from shaftcheck.spec import load_spec_text

    text = (examples / "polar_tug.yaml").read_text(encoding="utf-8")
    assert (
        text.count("      beta: 5 deg\n") == 2 and text.count("  inclinations: [3 deg, 5 deg, 8 deg]\n") == 1
    )
    text = text.replace("      beta: 5 deg\n", f"      beta: {uj1_beta}\n", 1)
    text = text.replace("  inclinations: [3 deg, 5 deg, 8 deg]\n", "")
    return load_spec_text(text, "design.yaml")


def _one_point(plan, phases=(0.0, 180.0)):
    p = copy.deepcopy(plan)
    p.cases, p.speeds = [plan.cases[0]], [plan.speeds[len(plan.speeds) // 2]]
    p.dt = [[plan.dt[0][len(plan.speeds) // 2]]]
    p.phases_deg = list(phases)
    p.settings["settle_revolutions"] = 4.0
    return p


def test_without_inclinations_every_joint_starts_at_its_own_design_beta(examples):
    # docs/input.md (`analysis.inclinations`): without the list each joint starts at its own beta; the
    # point is labelled by the propeller-side joint (UJ2, 5 deg). UJ1 is a fixed joint at 3 deg here.
    from shaftcheck.model.modes import modal_analysis
    from shaftcheck.verdict import build_results

    spec = _design_spec(examples, "3 deg")
    line = build_model(spec)
    plan = make_plan(spec, line)
    assert plan.betas == [pytest.approx(math.radians(5.0), rel=1e-15)]
    assert np.allclose(plan.joint_betas, [[math.radians(3.0), math.radians(5.0)]], rtol=1e-15)
    # the automatic step follows the modes of the design inclinations (modal_analysis' own default)
    assert plan.f_max == pytest.approx(float(np.max(modal_analysis(line).natural_frequencies_hz)), rel=1e-12)
    p = _one_point(plan)
    res = run_scan(line, p, executor="serial")
    assert res.ok.all()
    uj1 = res.joint_names.index("UJ1")
    # a fixed joint keeps its design inclination (its envelope is that value, exactly)
    assert np.all(res.beta_max[..., uj1] == math.radians(3.0))
    assert np.all(res.beta_min[..., uj1] == math.radians(3.0))
    # the values are used: both joints at 5 deg (what the scan did before) gives other peak torques
    both = copy.deepcopy(p)
    both.joint_betas = []
    other = run_scan(line, both, executor="serial")
    rel = np.max(np.abs(res.peak_abs() - other.peak_abs())) / np.max(other.peak_abs())
    assert rel > 1e-4, rel
    doc = build_results(spec, line, p, res)
    assert doc["scan"]["grid"]["joint_betas_deg"] == [[pytest.approx(3.0), pytest.approx(5.0)]]
    assert doc["scan"]["grid"]["betas_deg"] == [pytest.approx(5.0)]


def test_design_inclinations_equal_the_same_inclination_listed(examples):
    # both joints at 5 deg by design (no list) and analysis.inclinations: [5 deg] are the same model:
    # the scans must agree bit for bit
    design = _design_spec(examples, "5 deg")
    listed = load_spec(examples / "polar_tug.yaml")
    line_d, line_l = build_model(design), build_model(listed)
    plan_d = _one_point(make_plan(design, line_d))
    plan_l = _one_point(make_plan(listed, line_l))
    plan_l.betas, plan_l.joint_betas = [plan_l.betas[1]], []
    plan_l.dt = plan_d.dt  # the listed plan's step follows its highest mode over 3, 5 and 8 deg
    assert plan_d.speeds == plan_l.speeds and plan_d.betas == plan_l.betas
    a, b = run_scan(line_d, plan_d, executor="serial"), run_scan(line_l, plan_l, executor="serial")
    _same(a, b)


def test_a_unit_reads_the_same_alone_as_in_its_group(small):
    """The cases of one speed and inclination share a steady state; a unit computed alone (as after a
    cache miss of that unit only) must give every field, statistics included, as in the group."""
    from dataclasses import fields

    from shaftcheck.pipeline import scan_inputs
    from shaftcheck.scan.unit import run_units_group

    _, line, plan = small
    inputs = scan_inputs(line, plan)
    group = [(0, 0, 0), (1, 0, 0)]
    together = run_units_group(
        inputs.system, inputs.coord_ratios, plan, group, [inputs.ice[(c, b)] for c, _, b in group]
    )
    alone = run_units_group(inputs.system, inputs.coord_ratios, plan, group[1:], [inputs.ice[(1, 0)]])
    for f in fields(alone[0]):
        if f.name == "seconds":
            continue
        a, b = getattr(together[1], f.name), getattr(alone[0], f.name)
        assert np.array_equal(np.asarray(a), np.asarray(b)), f.name
