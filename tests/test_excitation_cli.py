"""`shaftcheck excitation FILE` through the real spec loader (Typer CliRunner)."""

from __future__ import annotations

import copy
import csv
import json
import math
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from shaftcheck.cli import app
from shaftcheck.excitation.loads import q_max_for_spec
from shaftcheck.spec.schema import Spec

runner = CliRunner()

SPEC = {
    "schema": 1,
    "vessel": {"name": "Test Tug", "ice_class": "IA Super", "rules": "fsicr-2017"},
    "propeller": {
        "diameter": 1.2,
        "hub_diameter": 0.36,
        "blades": 5,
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
        {
            "shaft": {
                "name": "propeller shaft",
                "length": 2.0,
                "d": 0.15,
                "material": {"uts": 600, "yield": 360},
            }
        },
        {"inertia": {"name": "propeller", "J": 40}},
    ],
    "operation": {"speed_min": 100},
}


@pytest.fixture()
def spec_file(tmp_path: Path) -> Path:
    p = tmp_path / "vessel.yaml"
    p.write_text(yaml.safe_dump(SPEC, sort_keys=False), encoding="utf-8")
    return p


def _expected_q_max() -> float:
    return q_max_for_spec(Spec.model_validate(copy.deepcopy(SPEC))).value


def test_excitation_json(spec_file: Path) -> None:
    r = runner.invoke(app, ["excitation", str(spec_file), "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    q = data["q_max"]
    # n = n_n = 750/2.5 = 300 rpm (FP, electric motor); D = 1.2 <= 1.8*1.75: small branch
    assert q["value"] == pytest.approx(_expected_q_max(), rel=1e-12)
    assert q["branch"] == "small" and q["n_rev_per_s"] == pytest.approx(5.0, rel=1e-12)
    cases = {c["case"]: c for c in data["cases"]}
    assert set(cases) == {1, 2, 3, 4}
    # peaks for Z = 5 of docs/rules.md, Verification; IA Super: N_Q = 3.5 (1260 deg). Hand count of
    # pulse starts < 1260 deg:
    # first train i*72 + m*360 -> 4+4+4+3+3 = 18 (Z*N_Q = 17.5); second block (case 3) 36 + i*72 + m*360
    # -> 4+4+3+3+3 = 17, so case 3 has 35 pulses
    assert cases[1]["peak_over_q_max"] == pytest.approx(0.75, abs=5e-4)
    assert cases[2]["peak_over_q_max"] == pytest.approx(1.338, abs=5e-4)
    assert cases[3]["peak_over_q_max"] == pytest.approx(0.5, abs=5e-4)
    assert cases[1]["n_q"] == 3.5 and cases[1]["impacts"] == 18 and cases[3]["impacts"] == 35
    assert any("not an integer" in n for n in cases[1]["notes"])


def test_excitation_human_plot_and_csv(spec_file: Path, tmp_path: Path) -> None:
    png, svg, out_csv = tmp_path / "ice.png", tmp_path / "ice.svg", tmp_path / "ice.csv"
    r = runner.invoke(app, ["excitation", str(spec_file), "--plot", str(png), "--csv", str(out_csv)])
    assert r.exit_code == 0, r.output
    flat = " ".join(r.output.split())
    assert "small diameter" in flat and "10.9" in flat and "Q_max =" in flat
    assert f"{_expected_q_max() / 1e3:.4g} kN*m" in flat
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with out_csv.open(newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["phi_deg", "case1_torque_Nm", "case2_torque_Nm", "case3_torque_Nm", "case4_torque_Nm"]
    assert len(rows) == 1 + 3.5 * 3600 + 1  # 0.1 deg grid over 3.5 revolutions, both ends
    assert float(rows[-1][0]) == pytest.approx(1260.0, abs=1e-9)
    peak2 = max(float(row[2]) for row in rows[1:])
    assert peak2 / _expected_q_max() == pytest.approx(2 * math.cos(36 / 135 * math.pi), abs=1e-4)
    r = runner.invoke(app, ["excitation", str(spec_file), "--case", "2", "--plot", str(svg), "--json"])
    assert r.exit_code == 0, r.output
    assert [c["case"] for c in json.loads(r.stdout)["cases"]] == [2]
    assert svg.read_text(encoding="utf-8").lstrip().startswith("<?xml")


def test_excitation_speed_option(spec_file: Path) -> None:
    r = runner.invoke(app, ["excitation", str(spec_file), "--speed", "200", "--json"])
    assert r.exit_code == 0, r.output
    q = json.loads(r.stdout)["q_max"]
    # Q_max ~ n^0.17 at fixed geometry (closed form)
    assert q["value"] / _expected_q_max() == pytest.approx((200 / 300) ** 0.17, rel=1e-12)
    assert "speed given" in q["speed"]["basis"]


def test_excitation_follows_the_spec_cases(tmp_path: Path) -> None:
    # analysis.cases [1, 3]: those two by default; --case 4 is shown but marked as not analysed
    d = copy.deepcopy(SPEC)
    d["analysis"] = {"cases": [3, 1]}
    p = tmp_path / "vessel.yaml"
    p.write_text(yaml.safe_dump(d, sort_keys=False), encoding="utf-8")
    data = json.loads(runner.invoke(app, ["excitation", str(p), "--json"]).stdout)
    assert [c["case"] for c in data["cases"]] == [1, 3] and data["analysis_cases"] == [1, 3]
    assert all(c["analysed"] for c in data["cases"])
    r = runner.invoke(app, ["excitation", str(p), "--case", "4", "--json"])
    (c4,) = json.loads(r.stdout)["cases"]
    assert c4["case"] == 4 and c4["analysed"] is False
    r = runner.invoke(app, ["excitation", str(p), "--case", "4"])
    assert r.exit_code == 0 and "case 4 is not among the spec's analysis.cases [1, 3]" in r.stdout


def test_excitation_speed_takes_a_unit(spec_file: Path) -> None:
    def q_max(speed: str) -> dict:
        r = runner.invoke(app, ["excitation", str(spec_file), "--speed", speed, "--json"])
        return json.loads(r.stdout)["q_max"]

    assert q_max("200") == q_max("200 rpm")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--case", "5"], "--case"),
        (["--speed", "200 kg"], "--speed '200 kg'"),
        (["--speed", "-3"], "--speed"),
        (["--plot", "out.pdf"], ".png or .svg"),
    ],
)
def test_excitation_bad_options_exit_2(spec_file: Path, args: list[str], message: str) -> None:
    r = runner.invoke(app, ["excitation", str(spec_file), *args, "--json"])
    assert r.exit_code == 2
    data = json.loads(r.stdout)
    assert data["ok"] is False and message in data["error"]


def test_excitation_bad_spec_exit_2(tmp_path: Path) -> None:
    bad = copy.deepcopy(SPEC)
    bad["propeller"]["blades"] = 9
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(bad, sort_keys=False), encoding="utf-8")
    r = runner.invoke(app, ["excitation", str(p), "--json"])
    assert r.exit_code == 2
    assert json.loads(r.stdout)["ok"] is False
    r = runner.invoke(app, ["excitation", str(p)])
    assert r.exit_code == 2 and "Traceback" not in r.output


def test_excitation_bending_moment_peak_is_the_single_blade_closed_form() -> None:
    """The main example, case 4 (Cq 0.5, alpha_i 45 deg: one blade loaded at a time with Z = 4): one
    blade with torque Q gives M_y = Q ((L/r) sin psi - k cos psi), k = r |F_b| / Q_max, whose largest
    magnitude over the azimuth psi is Q sqrt((L/r)^2 + k^2); the sequence's largest Q is Cq Q_max, so
    the peak over psi_c is 0.5 Q_max sqrt((L/r)^2 + k^2) (docs/rules.md, "Ice bending moment at the
    joint"). The CSV carries the two components, and the text names the joint."""
    from shaftcheck.resources import examples_dir

    example = examples_dir() / "polar_tug.yaml"
    r = runner.invoke(app, ["excitation", str(example), "--json"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    bend = doc["bending"]
    assert bend["enabled"] and bend["joint"] == "UJ2"
    q_max = doc["q_max"]["value"]
    lr, k = bend["L"] / bend["radius"], bend["radius"] * abs(bend["F_b"]) / q_max
    case4 = next(c for c in doc["cases"] if c["case"] == 4)
    expected = 0.5 * q_max * math.hypot(lr, k) * bend["scale"]
    assert case4["bending"]["peak_Nm"] == pytest.approx(expected, rel=1e-6)
    # psi_c = 0 reaches only the components' own peak, never more than over every psi_c
    assert case4["bending"]["peak_at_psi_c_0_Nm"] <= case4["bending"]["peak_Nm"]
    r = runner.invoke(app, ["excitation", str(example), "--case", "4"])
    assert r.exit_code == 0, r.output
    assert "Ice bending moment at UJ2" in " ".join(r.output.split())
