"""No-load kinematics of the rigid line (shaftcheck.model.noload) against closed forms.

References: the single-joint speed ratio omega_out / omega_in = cos(beta) / (1 - sin^2(beta) cos^2 theta)
(the transmission law tan(theta_out) = tan(theta) / cos(beta), differentiated); its fluctuation
(max - min) = 1/cos(beta) - cos(beta); a double joint with equal inclinations and yokes in phase is
homokinetic; the propeller speed through both joints as the numerical derivative of the composed
angle map (which uses the output angle only, not the speed-ratio code).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shaftcheck.model import build_model
from shaftcheck.model import joints as jk
from shaftcheck.model.noload import no_load_kinematics
from shaftcheck.resources import examples_dir
from shaftcheck.spec import load_spec


@pytest.fixture(scope="module")
def line():
    return build_model(load_spec(examples_dir() / "polar_tug.yaml"))


def test_first_joints_output_follows_the_single_joint_law(line):
    kin = no_load_kinematics(line, math.radians(8.0))
    j1 = line.joints[0]
    theta = np.radians(kin.input_angle_deg) + j1.psi
    b = math.radians(8.0)
    expected = math.cos(b) / (1.0 - math.sin(b) ** 2 * np.cos(theta) ** 2)
    out = kin.body_speed[j1.output_body]
    assert np.max(np.abs(out - expected)) <= 1e-14
    assert out.max() - out.min() == pytest.approx(1 / math.cos(b) - math.cos(b), rel=1e-9)
    assert kin.body_speed[j1.input_body] == pytest.approx(np.ones_like(out), abs=1e-15)


def test_propeller_speed_is_the_derivative_of_the_composed_angle_map(line):
    """Unequal inclinations (5 and 8 deg): the propeller's speed over one input revolution against
    central differences of theta_p(theta) = F(F(theta + psi1, b1) - psi1 + psi2, b2) - psi2."""
    b1, b2 = math.radians(5.0), math.radians(8.0)
    kin = no_load_kinematics(line, [b1, b2])
    j1, j2 = line.joints

    def theta_p(t):
        mid = jk.output_angle(t + j1.psi, b1) - j1.psi
        return jk.output_angle(mid + j2.psi, b2) - j2.psi

    t = np.radians(kin.input_angle_deg)
    h = 1e-6
    numeric = (theta_p(t + h) - theta_p(t - h)) / (2 * h)
    prop = kin.body_speed[line.propeller.body]
    assert np.max(np.abs(prop - numeric)) <= 1e-8
    assert prop.max() - prop.min() > 1e-3  # unequal angles: not homokinetic


def test_equal_inclinations_in_phase_are_homokinetic_and_the_tube_fluctuates(line):
    """The main example's two joints, yokes in phase (Z arrangement): at equal inclinations the
    propeller turns uniformly while the Cardan tube between the joints fluctuates by sin(b) tan(b)."""
    b = math.radians(8.0)
    kin = no_load_kinematics(line, b)
    prop = kin.body_speed[line.propeller.body]
    tube = kin.body_speed[line.joints[0].output_body]
    # (the example's spec: yoke_phase in_phase, arrangement Z; the model puts the second joint's input
    # yoke 90 deg from the first's, the tube's two yokes lying in one plane)
    assert prop.max() - prop.min() <= 1e-12
    assert tube.max() - tube.min() == pytest.approx(jk.fluctuation_rate(b), rel=1e-9)
    # spider rate about the cross's normal: cos(b) / sqrt(1 - sin^2 b cos^2 theta) of the input speed
    theta = np.radians(kin.input_angle_deg) + line.joints[0].psi
    w3 = math.cos(b) / np.sqrt(1.0 - math.sin(b) ** 2 * np.cos(theta) ** 2)
    assert np.max(np.abs(kin.spider_rate[0, 2] - w3)) <= 1e-14


def test_a_line_without_joints_has_no_no_load_kinematics():
    line = build_model(load_spec(examples_dir() / "pc5_ducted.yaml"))
    assert not line.joints and no_load_kinematics(line) is None
