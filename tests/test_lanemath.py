"""The kernels' own elementary functions (shaftcheck.solver.lanemath) against numpy, and the lockstep
batches: a phase's numbers do not depend on the batch width or on its neighbours."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from shaftcheck.model import build_model
from shaftcheck.pipeline import make_plan, scan_inputs
from shaftcheck.resources import examples_dir
from shaftcheck.scan.unit import settings_for, unit_steady_state
from shaftcheck.solver.lanemath import atan_small, sincos
from shaftcheck.solver.run import ice_batch
from shaftcheck.spec import load_spec


def _ulps(got: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return np.abs(got - ref) / np.spacing(np.maximum(np.abs(ref), np.finfo(float).tiny))


def test_sincos_is_within_2_ulp_of_numpy():
    rng = np.random.default_rng(7)
    # small angles, a few turns, and the unwrapped angles of a long run (1e4 rad = 30 min at 5 rad/s)
    x = np.concatenate(
        [
            rng.uniform(-1e-3, 1e-3, 2000),
            rng.uniform(-20.0, 20.0, 20000),
            rng.uniform(-1e4, 1e4, 20000),
            np.arange(-40, 41) * (math.pi / 4),  # the reduction's boundaries
        ]
    )
    s = np.empty_like(x)
    c = np.empty_like(x)
    for i, xi in enumerate(x):
        s[i], c[i] = sincos(xi)
    # away from the zeros, in ulp of the result; near them, in ulp of 1 (absolute 2.2e-16)
    big_s, big_c = np.abs(np.sin(x)) > 1e-3, np.abs(np.cos(x)) > 1e-3
    assert _ulps(s[big_s], np.sin(x[big_s])).max() <= 2.0
    assert _ulps(c[big_c], np.cos(x[big_c])).max() <= 2.0
    assert np.abs(s - np.sin(x)).max() <= 4e-16 * max(1.0, np.abs(x).max() / 1e4)
    assert np.abs(c - np.cos(x)).max() <= 4e-16 * max(1.0, np.abs(x).max() / 1e4)


def test_atan_small_is_within_1_ulp_of_numpy_on_its_range():
    # |t| <= 0.21: the range the Cardan joint map needs up to 45 deg
    t = np.concatenate([np.linspace(-0.21, 0.21, 40001), np.geomspace(1e-300, 1e-2, 300)])
    got = np.array([atan_small(ti) for ti in t])
    assert _ulps(got, np.arctan(t)).max() <= 1.0


def test_a_phase_gets_the_same_bits_at_every_batch_width():
    """40 start phases of the main example run in batches of 16 (two full, one partial), 32 and 48
    (one partial batch: vector body plus scalar remainder): the envelopes are bit-identical."""
    spec = load_spec(examples_dir() / "polar_tug.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    inputs = scan_inputs(line, plan)
    c, s, b = 0, len(plan.speeds) // 3, 1
    phases = np.radians(np.arange(0.0, 360.0, 9.0))
    sysb, op, _st, steady = unit_steady_state(inputs.system, inputs.coord_ratios, plan, c, s, b, phases)
    st = settings_for(plan, c, s)
    runs = [ice_batch(sysb, op, st, steady, inputs.ice[(c, b)], lanes=w) for w in (16, 32, 48)]
    for other in runs[1:]:
        for f in (
            "spring_max",
            "spring_min",
            "beta_max",
            "beta_min",
            "prop_speed_min",
            "time_of_absmax",
            "newton_iterations",
        ):
            assert np.array_equal(getattr(runs[0], f), getattr(other, f), equal_nan=True), f


def test_the_kernel_cache_key_covers_every_compiled_module():
    # the compiled-kernel cache is keyed by the content of KERNEL_MODULES only (shaftcheck/solver/
    # __init__.py): every solver module that numba compiles from, and every solver module such a module
    # imports (its constants are compiled in), must be in it, or a change would reuse stale kernels
    import re

    import shaftcheck.solver as solver

    root = Path(solver.__file__).parent
    kernels = set(solver.KERNEL_MODULES)
    compiled = {p.stem for p in root.glob("*.py") if "njit(" in p.read_text(encoding="utf-8")}
    assert compiled <= kernels, compiled - kernels
    for name in kernels:
        text = (root / f"{name}.py").read_text(encoding="utf-8")
        imported = set(re.findall(r"^from shaftcheck\.solver\.(\w+) import", text, flags=re.M))
        assert imported <= kernels, (name, imported - kernels)
        assert "from shaftcheck." not in text.replace("from shaftcheck.solver.", ""), name
