"""``shaftcheck modes``: tables, --json, figures, and clean errors (exit 2, never a traceback).

The reference frequencies of examples/polar_tug.yaml are the ones its header states for the beta = 0
chain (computed there independently with numpy's eig of M^-1 K): 33.8, 145.9, 290.5, 323.3 Hz, and
the Z = 4 crossing of the first mode at 60 * 33.8 / 4 = 507 rpm.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from shaftcheck.cli import app
from shaftcheck.resources import examples_dir

EXAMPLE = examples_dir() / "polar_tug.yaml"

SMALL = """\
schema: 1
vessel: {name: Small, ice_class: IC, rules: fsicr-2017}
propeller: {diameter: 1.0 m, hub_diameter: 0.3 m, blades: 4, pitch_07: 0.9 m, node: propeller}
prime_mover: {kind: electric_motor, rated_power: 200 kW, rated_speed: 900 rpm}
line:
  - inertia: {name: motor, J: 1000 kg*m^2}
  - shaft: {name: shaft, k: 10 MN*m/rad}
  - inertia: {name: propeller, J: 500 kg*m^2}
operation: {speed_min: 200 rpm}
"""

MASSLESS_JOINT = """\
schema: 1
vessel: {name: Bad, ice_class: IC, rules: fsicr-2017}
propeller: {diameter: 1.0 m, hub_diameter: 0.3 m, blades: 4, pitch_07: 0.9 m, node: propeller}
prime_mover: {kind: electric_motor, rated_power: 200 kW, rated_speed: 900 rpm}
line:
  - inertia: {name: motor, J: 1000 kg*m^2}
  - shaft: {name: s1, k: 10 MN*m/rad}
  - cardan: {name: UJ, beta: 5 deg, yokes_J: [0, 0], spider_I: [0, 0, 0]}
  - shaft: {name: s2, k: 10 MN*m/rad}
  - inertia: {name: propeller, J: 500 kg*m^2}
operation: {speed_min: 200 rpm}
"""


def run(*args: str):
    return CliRunner().invoke(app, ["modes", *args])


def write(tmp_path: Path, text: str, name: str = "v.yaml") -> str:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return str(p)


def test_small_line_table_and_json(tmp_path):
    path = write(tmp_path, SMALL)
    r = run(path)
    assert r.exit_code == 0, r.output
    assert "27.57" in r.stdout  # docs/validation.md V1: 27.566445 Hz
    assert "Campbell crossings" in r.stdout
    r = run(path, "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert d["ok"] is True
    assert d["modes"]["natural_frequencies_hz"][1] == pytest.approx(27.566445, abs=5e-7)
    # operating range 200-900 rpm: Z = 4 crosses at 60 * 27.566445 / 4 = 413.5 rpm, 2Z at 206.7 rpm
    rpms = sorted(c["rpm"] for c in d["crossings_in_operating_range"])
    assert rpms == pytest.approx([60 * 27.566445 / 8, 60 * 27.566445 / 4], rel=1e-7)
    assert d["propeller_speed_rpm"] == pytest.approx(900.0)
    assert d["operating_range_rpm"] == pytest.approx([200.0, 900.0])


def test_example_polar_tug(tmp_path):
    r = run(str(EXAMPLE), "--json", "--beta", "0")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    modes = d["modes"]
    tors = [
        f for f, k in zip(modes["natural_frequencies_hz"], modes["kind"], strict=True) if k == "torsional"
    ]
    assert tors == pytest.approx([33.8, 145.9, 290.5, 323.3], abs=0.05)  # example header, beta = 0 chain
    blade = [c for c in d["crossings_in_operating_range"] if c["order"] == 4.0 and c["source"] == "blade"]
    assert len(blade) == 1 and blade[0]["rpm"] == pytest.approx(507, abs=1)
    assert blade[0]["mode"] == 1 and blade[0]["mode_kind"] == "torsional"
    assert d["beta_deg"] == [0.0, 0.0]
    # design inclination 5 deg: the averaged inertias change the frequencies only slightly (O(beta^2))
    r5 = json.loads(run(str(EXAMPLE), "--json").stdout)
    f5 = [
        f
        for f, k in zip(r5["modes"]["natural_frequencies_hz"], r5["modes"]["kind"], strict=True)
        if k == "torsional"
    ]
    assert f5 == pytest.approx(tors, rel=2e-3)
    assert r5["beta_deg"] == pytest.approx([5.0, 5.0])


def test_figures_are_written_and_reproducible(tmp_path):
    path = write(tmp_path, SMALL)
    c, m = tmp_path / "out" / "campbell.png", tmp_path / "out" / "modes.svg"
    r = run(path, "--campbell", str(c), "--plot-modes", str(m))
    assert r.exit_code == 0, r.output
    first = c.read_bytes()
    assert first[:8] == b"\x89PNG\r\n\x1a\n"
    assert m.read_text(encoding="utf-8").lstrip().startswith("<?xml")
    svg = m.read_bytes()
    assert run(path, "--campbell", str(c), "--plot-modes", str(m)).exit_code == 0
    assert c.read_bytes() == first and m.read_bytes() == svg  # same input, same figures
    assert not list((tmp_path / "out").glob(".*part"))  # no temporary file left


def test_bad_figure_suffix_is_exit_2(tmp_path):
    path = write(tmp_path, SMALL)
    r = run(path, "--json", "--campbell", str(tmp_path / "c.txt"))
    assert r.exit_code == 2
    d = json.loads(r.stdout)
    assert d["ok"] is False and ".png" in d["error"]
    assert not (tmp_path / "c.txt").exists()


def test_speed_and_beta_take_units(tmp_path):
    path = write(tmp_path, SMALL)
    plain = json.loads(run(path, "--json", "--speed", "600").stdout)
    assert plain["ok"] is True
    assert json.loads(run(path, "--json", "--speed", "600 rpm").stdout) == plain
    # 20*pi rad/s = 600 rpm
    other = json.loads(run(path, "--json", "--speed", f"{20 * math.pi!r} rad/s").stdout)
    assert other["propeller_speed_rpm"] == pytest.approx(600.0, rel=1e-14)
    r = run(path, "--json", "--speed", "600 N")
    assert r.exit_code == 2 and json.loads(r.stdout)["error"].startswith("--speed '600 N'")


def test_bad_options_are_exit_2(tmp_path):
    path = write(tmp_path, SMALL)
    r = run(path, "--json", "--beta", "50")
    assert r.exit_code == 2 and "--beta" in json.loads(r.stdout)["error"]
    r = run(path, "--speed", "-5")
    assert r.exit_code == 2 and "--speed" in r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)


def test_model_error_is_exit_2_without_traceback(tmp_path):
    path = write(tmp_path, MASSLESS_JOINT)
    r = run(path, "--json")
    assert r.exit_code == 2
    d = json.loads(r.stdout)
    assert "massless" in d["error"] and "UJ" in d["error"]
    r = run(path)
    assert r.exit_code == 2 and "Traceback" not in r.output and "massless" in r.output


def test_missing_file_is_exit_2(tmp_path):
    r = run(str(tmp_path / "nope.yaml"), "--json")
    assert r.exit_code == 2
    assert json.loads(r.stdout)["ok"] is False


def test_speed_option_sets_propeller_damping(tmp_path):
    # propeller damping 2 Q0 w / w0^2 (docs/theory.md §4.3) grows with speed, so does the first mode's zeta
    path = write(tmp_path, SMALL)
    z = []
    for rpm in ("0", "450", "900"):
        d = json.loads(run(path, "--json", "--speed", rpm).stdout)
        assert d["propeller_speed_rpm"] == pytest.approx(float(rpm))
        z.append(d["modes"]["damping_ratios"][1])
    assert z[0] == pytest.approx(0.0, abs=1e-12)
    # two inertias, damper c_p on J2 only; mass-normalised elastic mode phi_2^2 = J1 / (J2 (J1 + J2)), so to
    # first order zeta = c_p phi_2^2 / (2 w_n) with w_n = sqrt(k (J1 + J2) / (J1 J2))
    q0, w0 = 200e3 / (900 * 2 * math.pi / 60), 900 * 2 * math.pi / 60
    cp = 2 * q0 * w0 / w0**2
    wn = math.sqrt(10e6 * 1500 / (1000 * 500))
    assert z[2] == pytest.approx(cp * 1000 / (500 * 1500) / (2 * wn), rel=1e-4)
    assert z[1] == pytest.approx(z[2] / 2, rel=1e-2)


def test_a_large_inclination_on_the_command_line_warns_as_in_the_spec():
    # the spec warns above 15 deg (docs/input.md, Warnings); so do --beta of modes and simulate, on stderr,
    # leaving --json's stdout machine-readable
    from shaftcheck.resources import examples_dir

    path = str(examples_dir() / "polar_tug.yaml")
    r = run(path, "--beta", "30", "--json")
    assert r.exit_code == 0 and json.loads(r.stdout)["ok"] is True
    assert "warning: --beta 30 deg is large for a marine Cardan shaft" in " ".join(r.stderr.split())
    r = run(path, "--beta", "5")
    assert r.exit_code == 0 and "is large for a marine Cardan shaft" not in r.stderr
