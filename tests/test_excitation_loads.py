"""Rule ice loads of a vessel specification (q_max_for_spec, bending_for_spec, ...)."""

from __future__ import annotations

import copy
import math

import pytest

from shaftcheck.errors import ModelError, RulesError
from shaftcheck.excitation.loads import (
    bending_for_spec,
    blade_force_for_spec,
    gear_ratio_total,
    milling_for_spec,
    propeller_bollard_speed,
    propeller_mcr_speed,
    q_max_for_spec,
)
from shaftcheck.rules.blade import blade_force_backward_fsicr
from shaftcheck.spec.schema import Spec

RPM = 2 * math.pi / 60

BASE = {
    "schema": 1,
    "vessel": {"name": "Polar Tug", "ice_class": "IA", "rules": "fsicr-2017"},
    "propeller": {
        "diameter": 1.2,
        "hub_diameter": 0.36,
        "blades": 4,
        "pitch_07": 1.1,
        "kind": "open",
        "pitch": "fixed",
        "node": "propeller",
        "distance_to_joint": 1.6,
    },
    "prime_mover": {"kind": "electric_motor", "rated_power": 600, "rated_speed": 750},
    "line": [
        {"inertia": {"name": "motor", "J": 28}},
        {"shaft": {"name": "motor shaft", "length": 1.0, "d": 0.11, "material": {"uts": 600, "yield": 360}}},
        {"gear": {"name": "gearbox", "ratio": 2.5}},
        {"cardan": {"name": "UJ1", "beta": 5, "yokes_J": [0.5, 0.5], "spider_I": [0.01, 0.01, 0.02]}},
        {"inertia": {"name": "propeller", "J": 40}},
    ],
    "operation": {"speed_min": 100},
}


def make_spec(**changes: dict) -> Spec:
    """BASE with top-level sections updated (shallow per section)."""
    d = copy.deepcopy(BASE)
    for section, values in changes.items():
        if isinstance(values, dict) and isinstance(d.get(section), dict):
            d[section].update(values)
        else:
            d[section] = values
    return Spec.model_validate(d)


def test_propeller_mcr_speed_through_gear() -> None:
    # 750 rpm motor / gear ratio 2.5 = 300 rpm propeller
    spec = make_spec()
    assert gear_ratio_total(spec) == 2.5
    assert propeller_mcr_speed(spec) == pytest.approx(300 * RPM, rel=1e-14)
    assert propeller_bollard_speed(spec) is None
    spec = make_spec(operation={"speed_min": 100, "bollard_speed": 600, "reference": "prime_mover"})
    assert propeller_bollard_speed(spec) == pytest.approx(240 * RPM, rel=1e-14)


def test_q_max_for_spec_small_branch_electric_fp() -> None:
    # FP, electric motor, no bollard speed: n = n_n = 300 rpm = 5 rps; D = 1.2 <= 2.7: small branch
    # Q_max = 10.9*(1 - 0.3)*(1.1/1.2)^0.16*(6)^0.17*1.2^3 = 17.632 kN*m (hand: 0.7*0.98617*1.35606*1.728)
    q = q_max_for_spec(make_spec())
    assert q.branch == "small"
    assert q.n_rev_per_s == pytest.approx(5.0, rel=1e-14)
    assert q.value / 1e3 == pytest.approx(17.632, abs=0.002)
    assert q.speed is not None and "n_n" in q.speed.basis
    assert q.pitch is not None and q.pitch.value == 1.1


def test_q_max_for_spec_e1_diesel_fp() -> None:
    # docs/rules.md E1 through a spec: diesel FP, n_n = 2.0 rps (120 rpm, direct drive), n = 0.85 n_n
    # -> 726.1 kNm
    spec = make_spec(
        propeller={"diameter": 5.0, "hub_diameter": 1.2, "pitch_07": 4.0, "distance_to_joint": 3.0},
        prime_mover={"kind": "diesel", "rated_power": 8000, "rated_speed": 120},
        line=[
            {"inertia": {"name": "engine", "J": 5000}},
            {"shaft": {"name": "s", "k": 1e8}},
            {"inertia": {"name": "propeller", "J": 20000}},
        ],
    )
    q = q_max_for_spec(spec)
    assert q.n_rev_per_s == pytest.approx(1.70, rel=1e-12)
    assert q.value / 1e3 == pytest.approx(726.1, abs=0.05)


def test_q_max_for_spec_e2_cp_ia_super() -> None:
    # docs/rules.md E2: CP, bollard pitch unknown: P07 = 0.7*3.0 = 2.1; n = n_n = 3 rps = 180 rpm -> 282.7 kNm
    spec = make_spec(
        vessel={"ice_class": "IA Super"},
        propeller={"diameter": 3.0, "hub_diameter": 0.9, "pitch_07": 3.0, "pitch": "controllable"},
        prime_mover={"kind": "diesel", "rated_power": 3000, "rated_speed": 450},
        line=[
            {"inertia": {"name": "engine", "J": 500}},
            {"gear": {"name": "g", "ratio": 2.5}},
            {"shaft": {"name": "s", "k": 2e7}},
            {"inertia": {"name": "propeller", "J": 900}},
        ],
    )
    q = q_max_for_spec(spec)
    assert q.P07 == pytest.approx(2.1, rel=1e-14) and q.n_rev_per_s == pytest.approx(3.0, rel=1e-14)
    assert q.value / 1e3 == pytest.approx(282.7, abs=0.05)
    # with the bollard pitch given it is used as is
    spec_b = spec.model_copy(deep=True)
    spec_b.propeller.pitch_07_bollard = 2.4
    assert q_max_for_spec(spec_b).P07 == 2.4


def test_q_max_for_spec_e3_polar_class() -> None:
    # docs/rules.md E3: PC5 ducted FP electric, D = 4, d = 1.2, P07 = 3.2, n = 2.5 rps (150 rpm) -> 589.4 kNm
    spec = make_spec(
        vessel={"ice_class": "PC5", "rules": "iacs-ur-i3-rev2"},
        propeller={"diameter": 4.0, "hub_diameter": 1.2, "pitch_07": 3.2, "kind": "ducted"},
        prime_mover={"kind": "electric_motor", "rated_power": 5000, "rated_speed": 150},
        line=[
            {"inertia": {"name": "motor", "J": 800}},
            {"shaft": {"name": "s", "k": 5e7}},
            {"inertia": {"name": "propeller", "J": 3000}},
        ],
    )
    q = q_max_for_spec(spec)
    assert q.ruleset == "iacs-ur-i3-rev2" and q.branch == "large"
    assert q.value / 1e3 == pytest.approx(589.4, abs=0.05)


def test_q_max_for_spec_speed_override_and_bollard() -> None:
    spec = make_spec()
    q = q_max_for_spec(spec, speed=200 * RPM)
    assert q.n_rev_per_s == pytest.approx(200 / 60, rel=1e-14)
    assert "speed given" in q.speed.basis  # type: ignore[union-attr]
    # Q_max scales with n^0.17 at fixed geometry (closed form)
    ratio = q.value / q_max_for_spec(spec).value
    assert ratio == pytest.approx((200 / 300) ** 0.17, rel=1e-12)
    spec_b = make_spec(propeller={"bollard_speed": 280})
    assert q_max_for_spec(spec_b).n_rev_per_s == pytest.approx(280 / 60, rel=1e-14)
    with pytest.raises(RulesError, match="speed for Q_max"):
        q_max_for_spec(spec, speed=-1.0)
    with pytest.raises(RulesError, match="fsicr-2017 or iacs-ur-i3-rev2"):
        q_max_for_spec(spec, "iacs-ur-m68")


def test_blade_force_and_bending_for_spec() -> None:
    spec = make_spec()
    fb = blade_force_for_spec(spec)
    # FP: n = 0.85 n_n = 255 rpm (KR Ch 1 605.4), EAR default 0.55
    ref = blade_force_backward_fsicr(1.2, 0.85 * 300 * RPM, 1.5, 0.55, 4, "open")
    assert fb.value == pytest.approx(ref.value, rel=1e-14)
    assert fb.value < 0
    b = bending_for_spec(spec)
    assert b.enabled and b.L == 1.6 and b.D == 1.2 and b.F_b == fb.value
    assert b.beta == pytest.approx(math.radians(5), rel=1e-14)
    assert b.radius == pytest.approx(0.42, rel=1e-14)
    off = make_spec(analysis={"ice_bending": {"enabled": False}})
    assert not bending_for_spec(off).enabled
    no_joint = make_spec(
        line=[
            {"inertia": {"name": "motor", "J": 28}},
            {"shaft": {"name": "s", "k": 1e6}},
            {"inertia": {"name": "propeller", "J": 40}},
        ]
    )
    assert not bending_for_spec(no_joint).enabled
    missing = make_spec()
    missing.propeller.distance_to_joint = None
    with pytest.raises(ModelError, match="distance_to_joint"):
        bending_for_spec(missing)


def test_ur_i3_bending_refuses_unverified_branch() -> None:
    # PC5 open propeller D = 1.2 m < 0.85 * 2^1.4 = 2.24 m: the UR small-D F_b branch is UNVERIFIED
    spec = make_spec(vessel={"ice_class": "PC5", "rules": "iacs-ur-i3-rev2"})
    with pytest.raises(RulesError, match="UNVERIFIED"):
        bending_for_spec(spec)
    b = bending_for_spec(spec, allow_unverified=True)
    assert b.enabled and "UNVERIFIED" in b.note


def test_milling_for_spec() -> None:
    p = milling_for_spec(make_spec(vessel={"ice_class": "IA Super"}), 2)
    assert p.n_q == 3.5 and p.blades == 4 and p.impacts == 14
