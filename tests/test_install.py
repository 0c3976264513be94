"""The installed shaftcheck, as a user has it, finds the data it ships: rules/, templates/, examples/.

``python3 -m pytest`` from the checkout imports shaftcheck from the checkout (the current directory comes
first on sys.path), so these tests ask a separate interpreter, started in another directory in isolated
mode (``-I``: no current directory, no PYTHON* variables), which imports the installed package. In a
wheel install (what .ci/run makes in its fresh venv) the data must come from the wheel's
``shaftcheck/_data/``; in an editable install it comes from the checkout. Either way it must hold every
file of the checkout's folders.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from installed import editable_install

REPO = Path(__file__).resolve().parent.parent
FOLDERS = ("rules", "templates", "examples")

PROBE = """
import json, shaftcheck
from shaftcheck.resources import data_dir
from shaftcheck.report.render import TEMPLATE, environment
environment().get_template(TEMPLATE)  # the dossier template compiles from where it was found
print(json.dumps({"package": shaftcheck.__file__, **{n: str(data_dir(n)) for n in FOLDERS}}))
""".replace("FOLDERS", repr(FOLDERS))


def _files(root: Path) -> list[str]:
    return sorted(
        p.relative_to(root).as_posix()
        for p in root.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    )


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    cwd = tmp_path_factory.mktemp("elsewhere")
    r = subprocess.run(
        [sys.executable, "-I", "-c", PROBE], cwd=cwd, capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_installed_package_ships_every_data_file(installed):
    for name in FOLDERS:
        assert _files(Path(installed[name])) == _files(REPO / name), name


def test_a_wheel_install_reads_its_own_data(installed):
    package = Path(installed["package"]).parent
    if editable_install():
        assert package == REPO / "shaftcheck"
        pytest.skip("editable install: the data is the checkout's (a wheel install is checked in .ci/run)")
    assert REPO not in package.parents and package != REPO / "shaftcheck"
    for name in FOLDERS:
        assert Path(installed[name]) == package / "_data" / name


def test_installed_command_reads_the_shipped_rules_and_examples(installed, tmp_path):
    exe = Path(sys.executable).parent / "shaftcheck"
    if not exe.exists():
        pytest.skip(f"no shaftcheck command beside {sys.executable}")
    r = subprocess.run(
        [str(exe), "rules", "--json"], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    assert "fsicr-2017" in r.stdout
    spec = Path(installed["examples"]) / "polar_tug.yaml"
    r = subprocess.run(
        [str(exe), "validate", str(spec)], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stdout + r.stderr
