"""Response spectra of the worst points (pipeline.amplitude_spectrum, post.spectra).

References: a sum of sinusoids on the frequency grid reads its amplitudes exactly through the Hann
window's amplitude correction; a spring's torque is k x twist + c x twist rate, so at every frequency
the torque spectrum is |k + i omega c| times the twist spectrum (the Fourier transform is linear; the
recorded rate is the state's, not the transform's i omega, so this holds where the spectrum is well
resolved: to 2 % over 5-150 Hz where the amplitude is above 1 % of its largest).
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from shaftcheck.model import build_model
from shaftcheck.pipeline import BANDS_HZ, amplitude_spectrum, make_plan, post_analyses, run_scan
from shaftcheck.resources import examples_dir
from shaftcheck.spec import load_spec


def test_bin_centred_sinusoids_read_their_amplitudes():
    dt, n = 1e-3, 1000
    t = np.arange(n) * dt
    x = 3.0 * np.sin(2 * np.pi * 50 * t) + 0.5 * np.cos(2 * np.pi * 200 * t + 0.3) + 7.0
    f, a = amplitude_spectrum(t, x)
    assert f[50] == pytest.approx(50.0) and f[200] == pytest.approx(200.0)
    assert a[50] == pytest.approx(3.0, rel=1e-12) and a[200] == pytest.approx(0.5, rel=1e-12)
    assert a[0] < 1e-12  # the mean is removed
    assert np.max(np.delete(a, [49, 50, 51, 199, 200, 201])) < 1e-12  # the Hann main lobe: one bin each side


def test_worst_point_spectra_of_the_main_example():
    spec = load_spec(examples_dir() / "polar_tug.yaml")
    line = build_model(spec)
    plan = make_plan(spec, line)
    p = copy.deepcopy(plan)
    s = next(i for i, sp in enumerate(plan.speeds) if sp.kind == "resonance")
    p.cases, p.speeds, p.dt, p.betas = plan.cases[:1], [plan.speeds[s]], [[plan.dt[0][s]]], plan.betas[-1:]
    p.phases_deg = [0.0, 120.0, 240.0]
    scan = run_scan(line, p, executor="serial")
    post = post_analyses(line, p, scan, dt_check=False, coupling_check=False)
    assert post["spectra"]
    for e in post["spectra"]:
        f = np.asarray(e["frequency_hz"])
        assert f[-1] <= max(600.0, p.f_max) + 1e-9 and e["resolution_hz"] == pytest.approx(
            f[1] - f[0], rel=1e-6
        )
        for name in e["components"]:
            spring = next(sp for sp in line.springs if sp.name == name)
            torque, twist = np.asarray(e["torque"][name]), np.asarray(e["twist"][name])
            use = (f >= 5.0) & (f <= 150.0) & (torque > 0.01 * torque.max())
            assert use.sum() > 5
            ratio = torque[use] / twist[use]
            expected = np.abs(spring.k + 1j * 2 * math.pi * f[use] * spring.c)
            assert np.max(np.abs(ratio / expected - 1.0)) <= 0.02, name
            bands = e["bands"][name]["torque"]
            assert len(bands) == len(BANDS_HZ)
            assert bands[0] == pytest.approx(float(torque[f < 150.0].max()), rel=1e-12)
            assert bands[0] > bands[1] > 0.0  # the ice response sits in the lowest band
    # the band amplitudes of the twist: for these linear springs the 0-150 Hz band, dominated by the
    # 34 Hz mode where |k + i omega c| = k (1 + 1e-4), is the torque band over k (filters are linear)
    for name, rows in post["band_amplitudes"].items():
        spring = next(sp for sp in line.springs if sp.name == name)
        for r in rows:
            assert r["twist_amplitudes"][0] * spring.k == pytest.approx(r["amplitudes"][0], rel=0.03), name
