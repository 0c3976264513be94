"""Small hand-built shaft lines for the solver tests (independent of the spec loader and assembly)."""

from __future__ import annotations

import math

from shaftcheck.model.shaftline import Body, Joint, PrimeMoverModel, PropellerModel, ShaftLine, Spring

RPM = 2 * math.pi / 60


def joint_line(
    beta0: float = math.radians(8.0),
    dynamic: bool = True,
    spider: tuple[float, float, float] = (2.0, 2.0, 4.0),
    c1: float = 0.0,
    c2: float = 0.0,
    control: str = "torque",
    kp: float = 0.0,
    ki: float = 0.0,
    q0: float = 0.0,
    speed: float = 200 * RPM,
    c_beta: float = 0.0,
    max_torque: float = 1e7,
) -> ShaftLine:
    """The 4-DOF joint model of the solver verification (test_solver_verification.py): motor 2000,
    yokes 50/50, propeller 3000 kg*m^2, k1 = 5, k2 = 3 MN*m/rad, spider 2/2/4 kg*m^2, J_beta 5000 kg*m^2,
    k_beta 50 MN*m/rad, beta0 8 deg."""
    bodies = (
        Body("motor", 2000.0),
        Body("yoke in", 50.0),
        Body("yoke out", 50.0, kind="cardan", source=1, joint=0),
        Body("propeller", 3000.0),
    )
    springs = (Spring("k1", "shaft", 0, 1, 5e6, c1), Spring("k2", "shaft", 2, 3, 3e6, c2))
    joints = (Joint("UJ", 1, 2, beta0, 0.0, spider, dynamic, 50e6, 5000.0, c_beta),)
    pm = PrimeMoverModel(
        "electric_motor", 0, 1e6, speed, ((0.0, max_torque), (1e3, max_torque)), control, kp, ki
    )
    pr = PropellerModel(3, 3.0, 0.9, 4, 3.0, "open", "fixed", 0.6, q0, speed, None, 1.5)
    return ShaftLine("theory-3.5", bodies, springs, joints, pm, pr)


def chain_line(
    J: list[float],
    k: list[float],
    c: list[float] | None = None,
    c_abs: list[float] | None = None,
    control: str = "torque",
    speed: float = 100 * RPM,
    q0: float = 0.0,
) -> ShaftLine:
    """A plain lumped chain: prime mover on body 0, propeller on the last body."""
    c = c or [0.0] * len(k)
    c_abs = c_abs or [0.0] * len(J)
    bodies = tuple(Body(f"J{i}", J[i], c_abs[i]) for i in range(len(J)))
    springs = tuple(Spring(f"k{i}", "shaft", i, i + 1, k[i], c[i]) for i in range(len(k)))
    pm = PrimeMoverModel("electric_motor", 0, 1e6, speed, ((0.0, 1e9), (1e4, 1e9)), control, 0.0, 0.0)
    pr = PropellerModel(len(J) - 1, 3.0, 0.9, 4, 3.0, "open", "fixed", 0.6, q0, speed, None, None)
    return ShaftLine("chain", bodies, springs, (), pm, pr)


def joint_chain_line(beta0: float, J_rotor: float, k: float, c: float, speed: float) -> ShaftLine:
    """Porter-type line: prime mover at fixed speed = input yoke, joint, output yoke, spring k, rotor."""
    bodies = (
        Body("drive", 1.0),
        Body("yoke out", 0.0, kind="cardan", source=0, joint=0),
        Body("rotor", J_rotor),
    )
    springs = (Spring("k", "shaft", 1, 2, k, c),)
    joints = (Joint("UJ", 0, 1, beta0, 0.0, (0.0, 0.0, 0.0), False),)
    pm = PrimeMoverModel("electric_motor", 0, 1.0, speed, ((0.0, 1e9), (1e4, 1e9)), "fixed_speed", 0.0, 0.0)
    pr = PropellerModel(2, 1.0, 0.3, 4, 1.0, "open", "fixed", 0.6, 0.0, speed, None, None)
    return ShaftLine("porter", bodies, springs, joints, pm, pr)


def porter_line(beta0: float, J_rotor: float, k: float, c: float, speed: float) -> ShaftLine:
    """Porter (1961) model: drive at constant speed, shaft k, a (nearly) massless input yoke, the joint,
    and the rotor on the output yoke — the rotor's inertia is seen through R^2 (parametric excitation)."""
    bodies = (
        Body("drive", 1.0),
        Body("yoke in", 1e-6 * J_rotor),
        Body("rotor", J_rotor, kind="cardan", source=1, joint=0),
    )
    springs = (Spring("k", "shaft", 0, 1, k, c),)
    joints = (Joint("UJ", 1, 2, beta0, 0.0, (0.0, 0.0, 0.0), False),)
    pm = PrimeMoverModel("electric_motor", 0, 1.0, speed, ((0.0, 1e9), (1e4, 1e9)), "fixed_speed", 0.0, 0.0)
    pr = PropellerModel(2, 1.0, 0.3, 4, 1.0, "open", "fixed", 0.6, 0.0, speed, None, None)
    return ShaftLine("porter-parametric", bodies, springs, joints, pm, pr)
