"""No-load kinematics of the line: the speed fluctuation the Cardan joints give a rigid line.

With the prime mover turning at constant speed and no load, a line whose shafts do not twist moves by
kinematics alone: an independent body turns with the body upstream of it, a gear output at 1/ratio of
its source and a Cardan output by the joint's map, theta_out = F(theta_in + psi, beta) - psi (psi the
joint's yoke phase), so that

    omega_out = R(theta_in + psi, beta) * omega_in,     R = cos(beta) / (1 - sin^2(beta) cos^2(theta))

(shaftcheck.model.joints; docs/theory.md §1-§2). Its spider turns at w_k = a_k(theta_in + psi, beta)
omega_in about the arm in the input yoke (k = 1), the arm in the output yoke (2) and the cross's normal
(3). Through one revolution of the first joint's input yoke (the scan's phase reference) this gives the
driving and driven shafts' speeds and the spider rates that the paper shows for the line at no load:
the excitation the joints put into the line before any load or elasticity acts on it.

Speeds are relative to each body's mean speed (gear ratios taken out), spider rates relative to the
joint's input speed. The elastic line's response to this excitation is the scan's steady state before
the ice (its vibratory envelope in results ``scan``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from shaftcheck.model import joints as jk
from shaftcheck.model.modes import _upstream, body_speed_factors, joint_betas
from shaftcheck.model.shaftline import ShaftLine

SPIDER_AXES = ("arm in input yoke", "arm in output yoke", "normal")


@dataclass
class NoLoadKinematics:
    """Rigid-line kinematics over one revolution of the first joint's input yoke (module docstring).

    ``input_angle_deg[s]`` is that yoke's angle from the plane of the shafts; ``body_speed[i, s]`` body
    i's speed over its mean speed [-]; ``spider_rate[j, k, s]`` spider rate k of joint j over the
    joint's input speed [-]; ``beta`` [rad] the joint inclinations used."""

    input_angle_deg: np.ndarray
    bodies: list[str]
    body_speed: np.ndarray
    joints: list[str]
    spider_rate: np.ndarray
    beta: list[float] = field(default_factory=list)
    joint_bodies: list[tuple[int, int]] = field(default_factory=list)  # (input, output) body per joint

    def fluctuation(self) -> dict[str, float]:
        """(max - min) of every body's relative speed over the revolution [-]."""
        return {
            n: float(self.body_speed[i].max() - self.body_speed[i].min()) for i, n in enumerate(self.bodies)
        }

    def to_dict(self) -> dict[str, Any]:
        return {
            "input_angle_deg": self.input_angle_deg.tolist(),
            "bodies": list(self.bodies),
            "body_speed": self.body_speed.tolist(),
            "joints": list(self.joints),
            "spider_axes": list(SPIDER_AXES),
            "spider_rate": self.spider_rate.tolist(),
            "beta": [float(b) for b in self.beta],
            "joint_bodies": [list(p) for p in self.joint_bodies],
            "fluctuation": self.fluctuation(),
        }


def no_load_kinematics(
    line: ShaftLine, beta: float | Sequence[float] | None = None, samples: int = 361
) -> NoLoadKinematics | None:
    """Speeds of every body and spider rates of every joint of the rigid line at no load, over one
    revolution of the first joint's input yoke (``samples`` points, both ends included); None for a
    line without a Cardan joint (then every speed is constant).

    Parameters
    ----------
    line : the model
    beta : joint inclination(s) [rad]; None = the joints' design values
    samples : number of input angles on [0, 360] deg (>= 2)
    """
    if not line.joints:
        return None
    if samples < 2:
        raise ValueError("samples must be >= 2")
    betas = joint_betas(line, beta)
    factors = body_speed_factors(line)
    first_in = line.joints[0].input_body
    theta_in = np.linspace(0.0, 2.0 * math.pi, samples)
    up = _upstream(line)
    nb = len(line.bodies)
    angle = np.zeros((nb, samples))
    speed = np.zeros((nb, samples))  # per unit speed of the prime mover
    spider = np.zeros((len(line.joints), 3, samples))
    for i, body in enumerate(line.bodies):
        if body.kind == "independent":
            if up[i] >= 0:
                angle[i], speed[i] = angle[up[i]], speed[up[i]]
            else:
                speed[i] = 1.0
        elif body.kind == "gear":
            angle[i], speed[i] = angle[body.source] / body.ratio, speed[body.source] / body.ratio
        else:
            j = body.joint
            jt = line.joints[j]
            x = angle[body.source] + jt.psi
            angle[i] = jk.output_angle(x, betas[j]) - jt.psi
            speed[i] = jk.speed_ratio(x, betas[j]) * speed[body.source]
            a1, _b1, a2, _b2, a3, _b3 = jk.spider_rate_coefficients(x, betas[j])
            spider[j] = np.array([a1, a2, a3])  # per unit input speed (beta held: no b terms)
        if i == first_in:
            # the phase reference: the first joint's input yoke sweeps one revolution; the bodies
            # upstream of it (the prime mover, gears) turn rigidly with it at their mean ratios
            angle[i] = theta_in
    rel = speed / factors[:, None]
    return NoLoadKinematics(
        input_angle_deg=np.degrees(theta_in),
        bodies=[b.name for b in line.bodies],
        body_speed=rel,
        joints=[j.name for j in line.joints],
        spider_rate=spider,
        beta=[float(b) for b in betas],
        joint_bodies=[(j.input_body, j.output_body) for j in line.joints],
    )
