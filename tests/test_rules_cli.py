"""`shaftcheck rules` and `shaftcheck rules show NAME` (Typer CliRunner)."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from shaftcheck.cli import app
from shaftcheck.rules import RULESET_NAMES, load_ruleset

runner = CliRunner()


def test_rules_list_human() -> None:
    r = runner.invoke(app, ["rules"])
    assert r.exit_code == 0, r.output
    for name in RULESET_NAMES:
        assert name in r.output
    assert "verified" in r.output


def test_rules_list_json() -> None:
    r = runner.invoke(app, ["rules", "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["ok"] is True
    by = {s["name"]: s for s in data["rulesets"]}
    assert set(by) == set(RULESET_NAMES)
    for name, s in by.items():
        rs = load_ruleset(name)
        assert s["status_summary"] == rs.status_summary()
        assert s["sha256"] == rs.digest()
        assert sum(s["status_summary"].values()) == s["entries"] == len(rs.entries)
    assert by["fsicr-2017"]["edition"].startswith("2017")


def test_rules_show_fsicr_prints_tables_and_dnv_note() -> None:
    r = runner.invoke(app, ["rules", "show", "fsicr-2017"])
    assert r.exit_code == 0, r.output
    flat = " ".join(r.output.split())
    assert "Ice(1A*)" in flat and "IA Super" in flat
    assert "UNVERIFIED" in flat and "DNV" in flat
    assert "Table 1.16" in flat  # H_ice table with its clause
    assert "value [m]" in flat  # units in brackets are printed, not swallowed as markup
    assert "1.75" in flat and "20.7" in flat and "14.6" in flat
    assert "discrepancy" in flat and "0.36" in flat and "0.375" in flat


def test_rules_show_json_round_trips() -> None:
    r = runner.invoke(app, ["rules", "show", "iacs-ur-m68", "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)["ruleset"]
    assert data["name"] == "iacs-ur-m68"
    assert data["entries"]["c_k"]["value"]["propeller_shaft"] == 0.55
    assert data["entries"]["c_k"]["status"] == "VERIFIED"
    assert data["sha256"] == load_ruleset("iacs-ur-m68").digest()


def test_rules_show_unknown_is_exit_2() -> None:
    r = runner.invoke(app, ["rules", "show", "dnv-cg-0041", "--json"])
    assert r.exit_code == 2
    data = json.loads(r.stdout)
    assert data["ok"] is False and "unknown rule set" in data["error"]
    r = runner.invoke(app, ["rules", "show", "dnv-cg-0041"])
    assert r.exit_code == 2
    assert "Traceback" not in r.output
