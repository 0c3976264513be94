"""A fixed-speed prime mover: one boundary condition everywhere (docs/theory.md, "Fixed-speed drive").

The solver integrates a fixed-speed line with the prime-mover coordinate prescribed, so its natural
frequencies, Campbell crossings and the scan's resonance speeds are those of the line with that shaft
held, and the drive's torque is the reaction that holds it.

References: the two-inertia closed forms (held: omega^2 = k / J2; free: omega^2 = k (1/J1 + 1/J2)); a
crossing of order m at n = 60 f / m; the statics of the held shaft (its inertia does not accelerate, so
the reaction equals the torque of the one spring on it); the energy balance E(t) - E(0) = W_in - D,
which did not close while the drive's torque was reported as 0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from solver_models import chain_line

from shaftcheck.model import build_model
from shaftcheck.model.campbell import campbell
from shaftcheck.model.modes import FREE, HELD, modal_analysis
from shaftcheck.pipeline import make_plan, simulate_point
from shaftcheck.resources import examples_dir
from shaftcheck.spec import load_spec_text

J1, J2, K = 2.0, 5.0, 1.0e5


def test_held_two_inertia_line_has_the_clamped_frequency_and_its_crossing():
    line = chain_line([J1, J2], [K], control="fixed_speed", speed=10.0)
    held = modal_analysis(line)
    assert held.boundary == HELD and held.names == ["1"]  # no rigid-body mode: the shaft is held
    assert held.natural_frequencies_hz[0] == pytest.approx(math.sqrt(K / J2) / (2 * math.pi), rel=1e-12)
    assert held.mode_shapes[0, 0] == 0.0  # the held coordinate does not move
    free = modal_analysis(line, boundary=FREE)
    assert free.names == ["rigid", "1"]
    f_free = math.sqrt(K * (1 / J1 + 1 / J2)) / (2 * math.pi)
    assert free.natural_frequencies_hz[1] == pytest.approx(f_free, rel=1e-12)
    cb = campbell(line, (1.0, 100.0), orders=[4.0])
    f_held = math.sqrt(K / J2) / (2 * math.pi)
    assert [c.rpm for c in cb.crossings] == pytest.approx([60.0 * f_held / 4.0], rel=1e-9)


def _fixed_speed_tug() -> str:
    text = (examples_dir() / "polar_tug.yaml").read_text(encoding="utf-8")
    old = "control: {mode: speed, kp: 573 N*m*s/rad, ki: 2570 N*m/rad}"
    assert old in text
    return text.replace(old, "control: {mode: fixed_speed}")


def test_fixed_speed_line_is_refined_at_the_held_lines_resonance():
    """The main example driven at fixed speed: the blade-order resonance the scan refines is the held
    line's crossing (mode 1 of the held line at 60 f / 4), not the free line's."""
    spec = load_spec_text(_fixed_speed_tug(), "fixed.yaml")
    line = build_model(spec)
    held = modal_analysis(line)
    free = modal_analysis(line, boundary=FREE)
    f_held = float(held.natural_frequencies_hz[held.names.index("1")])
    f_free = float(free.natural_frequencies_hz[free.names.index("1")])
    assert abs(f_held / f_free - 1) > 0.02  # the two differ enough for the choice to matter
    plan = make_plan(spec, line)
    resonance = sorted(
        sp.rpm for sp in plan.speeds if sp.kind == "resonance" and "Z = 4 x mode 1" in sp.label
    )
    crossing = 60.0 * f_held / 4.0
    if 300.0 <= crossing <= 787.5:
        # (the crossing is found between the Campbell diagram's speed samples: to ~3e-5)
        assert resonance and min(abs(r - crossing) for r in resonance) <= 1e-4 * crossing
    free_crossing = 60.0 * f_free / 4.0
    assert all(abs(r - free_crossing) > 0.005 * free_crossing for r in resonance)


def test_fixed_speed_drive_torque_is_the_reaction_and_the_energy_balance_closes():
    spec = load_spec_text(_fixed_speed_tug(), "fixed.yaml")
    line = build_model(spec)
    r = simulate_point(spec, line, 1, 500.0, 30.0, None)
    shaft = r.spring_torque[:, 0]  # the motor shaft, the one spring on the held body
    assert r.spring_names[0] == "motor shaft"
    assert np.max(np.abs(r.motor_torque - shaft)) <= 1e-8 * np.max(np.abs(shaft))
    assert r.motor_torque.max() > 2.0 * line.propeller.torque_at_rated  # the ice torque reaches it
    assert r.energy_balance_error <= 1e-5  # measured 9e-7 (it was O(1) with the torque reported as 0)


def test_a_speed_loop_line_is_analysed_free_and_the_held_frequencies_are_listed_where_they_differ():
    """Two inertias with a speed loop: the modes are the free line's (the loop acts through the
    torque); the held line's mode (closed form sqrt(k/J2), 36 % below sqrt(k (1/J1 + 1/J2)) here) is
    listed beside it because it differs by more than 2 %; with J1 much larger than J2 the two agree
    within 2 % and nothing is listed."""
    from shaftcheck.verdict.results import held_line_comparison

    line = chain_line([J1, J2], [K], control="speed", speed=10.0)
    free = modal_analysis(line)
    assert free.boundary == FREE and free.names == ["rigid", "1"]
    (d,) = held_line_comparison(line, free)
    held = math.sqrt(K / J2) / (2 * math.pi)
    assert d["mode"] == "1" and d["held_hz"] == pytest.approx(held, rel=1e-12)
    assert d["change"] == pytest.approx(held / free.natural_frequencies_hz[1] - 1.0, rel=1e-12)
    heavy = chain_line([100.0 * J2, J2], [K], control="speed", speed=10.0)
    assert held_line_comparison(heavy, modal_analysis(heavy)) == []  # sqrt(1 + 1/100): 0.5 %
    fixed = chain_line([J1, J2], [K], control="fixed_speed", speed=10.0)
    assert held_line_comparison(fixed, modal_analysis(fixed)) == []  # already the held line
