"""Accuracy of the peaks at the automatic time step (docs/validation.md, "Accuracy of the automatic step").

* The extrema between the steps: on an undamped linear oscillator, whose exact amplitude the
  average-acceleration Newmark method keeps, the peak from the step's cubic Hermite interpolant is within
  O(dt^4) of the exact amplitude while the largest sampled value under-reads by up to (omega dt)^2 / 8.
* Richardson test: on three models built from the main example (inclinations held, inclinations moving,
  PI speed loop with moving inclinations) and on the PI-controlled ducted-propeller example, the peak
  torque of every spring at the automatic step is within 5e-4 of the converged value. The converged
  value is the Richardson extrapolation of runs at dt/4 and dt/8 (second order: P* = P(dt/8) +
  (P(dt/8) - P(dt/4)) / 3). The estimate that the dossier prints (4/3 of the change on halving dt,
  shaftcheck.pipeline.richardson_error) is checked against the true error of the same run.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from solver_models import chain_line

from shaftcheck.model import build_model
from shaftcheck.model.compiled import system_arrays
from shaftcheck.pipeline import make_plan, richardson_error, scan_inputs
from shaftcheck.resources import examples_dir
from shaftcheck.scan.unit import unit_steady_state
from shaftcheck.solver.run import ice_history, march
from shaftcheck.spec import load_spec_text

# ---------------------------------------------------------------------------------------------------
# extrema between the steps


def test_hermite_peak_of_a_free_oscillation_is_the_exact_amplitude():
    """x(t) = A cos(omega t): Newmark (average acceleration) keeps the amplitude exactly (its error is a
    period elongation only), so the peak torque k*A is known in closed form. dt = T/20, the automatic
    step's resolution, over one period, with the start phase chosen so that every step is 0.37 steps
    away from a peak (of either sign)."""
    J, k = 2.0, 8.0e5
    omega = math.sqrt(2 * k / J)  # two equal inertias on one spring: omega^2 = k (1/J + 1/J)
    T = 2 * math.pi / omega
    dt = T / 20
    A = 1e-3  # twist amplitude [rad]
    sa = system_arrays(chain_line([J, J], [k]))
    # start at twist A * cos(phi0), rate -A omega sin(phi0) (antisymmetric: the centre of mass at rest)
    phi0 = 0.37 * omega * dt
    tw, rate = A * math.cos(phi0), -A * omega * math.sin(phi0)
    q0 = np.array([0.5 * tw, -0.5 * tw])
    v0 = np.array([0.5 * rate, -0.5 * rate])
    peak = {}
    for mode in ("steps", "hermite"):
        hist, _ = march(sa, q0, v0, dt, 19, extrema=mode, tol_q=1e-15)
        peak[mode] = float(hist.peak_abs[0])
    exact = k * A
    sampled = abs(peak["steps"] - exact) / exact
    between = abs(peak["hermite"] - exact) / exact
    # the trapezoidal rule maps (omega x, v) by a rotation of 2 atan(omega dt / 2) per step, so the
    # samples are A cos(phi0 + k theta) exactly and their largest magnitude is known
    theta = 2 * math.atan(0.5 * omega * dt)
    samples = np.abs(np.cos(phi0 + theta * np.arange(20)))
    assert sampled == pytest.approx(1 - samples.max(), rel=1e-6), sampled
    assert sampled > 4e-3
    # cubic Hermite through Newmark's q, v, a: error of the order (omega dt)^4 / 192 = 5.1e-5
    assert between < 1e-4, between
    assert between < sampled / 50


# ---------------------------------------------------------------------------------------------------
# Richardson test


def _polar_tug(inclination: str, control: str) -> str:
    text = (examples_dir() / "polar_tug.yaml").read_text(encoding="utf-8")
    if inclination == "fixed":
        text = text.replace(
            "inclination: {mode: dynamic, k_beta: 2.8 MN*m/rad, J_beta: 1100 kg*m^2, c_beta: 5550 N*m*s/rad}",
            "inclination: {mode: fixed}",
        )
        assert "mode: dynamic" not in text
    if control == "torque":
        text = text.replace(
            "control: {mode: speed, kp: 573 N*m*s/rad, ki: 2570 N*m/rad}", "control: {mode: torque}"
        )
        assert "mode: speed" not in text
    return text


MODELS = {
    "inclination held, constant torque": lambda: _polar_tug("fixed", "torque"),
    "inclination moving, constant torque": lambda: _polar_tug("dynamic", "torque"),
    "inclination moving, PI speed loop": lambda: _polar_tug("dynamic", "speed"),
    "ducted propeller, PI speed loop": lambda: (examples_dir() / "pc5_ducted.yaml").read_text(
        encoding="utf-8"
    ),
}


def _peaks(text: str, factors: tuple[float, ...], case: int, speed: str, phase_deg: float) -> dict:
    spec = load_spec_text(text, "model.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    plan.settings["extrema"] = "hermite"
    inputs = scan_inputs(line, plan)
    rpms = np.array([s.rpm for s in plan.speeds])
    s = int(np.argmax(rpms)) if speed == "top" else int(np.argmin(np.abs(rpms - float(speed))))
    b = len(plan.betas) - 1  # the largest inclination
    out = {}
    for f in factors:
        p2 = copy.deepcopy(plan)
        p2.dt[case][s] = plan.dt[case][s] * f
        sysb, op, st, steady = unit_steady_state(
            inputs.system, inputs.coord_ratios, p2, case, s, b, np.radians([phase_deg])
        )
        h = ice_history(sysb, op, st, steady, 0, inputs.ice[(case, b)], record_every=100000)
        out[f] = h.peak_abs.copy()
    return out


@pytest.mark.parametrize(
    ("model", "case", "speed", "phase_deg"),
    [
        ("inclination held, constant torque", 0, "top", 0.0),
        ("inclination moving, constant torque", 0, "top", 250.0),
        ("inclination moving, PI speed loop", 0, "top", 0.0),
        ("inclination moving, PI speed loop", 2, "510", 250.0),  # near the blade-order resonance
        ("ducted propeller, PI speed loop", 0, "top", 0.0),
    ],
)
def test_peaks_at_the_automatic_step_are_within_5e_4_of_the_converged_value(model, case, speed, phase_deg):
    p = _peaks(MODELS[model](), (1.0, 0.5, 0.25, 0.125), case, speed, phase_deg)
    converged = p[0.125] + (p[0.125] - p[0.25]) / 3.0
    scale = np.maximum(converged, 1.0)
    error = np.abs(p[1.0] - converged) / scale
    assert error.max() <= 5e-4, (model, error)
    # the extrapolation is meaningful: dt/8 is itself within 1e-5 of it
    assert (np.abs(p[0.125] - converged) / scale).max() <= 1e-5
    # the dossier's estimate (dt and dt/2 only) tells the error's size: within a factor 3 where the
    # error is above the noise of the converged value
    est = np.array([richardson_error(a, b) for a, b in zip(p[1.0], p[0.5], strict=True)]) / scale
    big = error > 2e-5
    assert np.all(est[big] < 3 * error[big]) and np.all(est[big] > error[big] / 3), (est, error)
