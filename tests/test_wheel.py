"""The wheel is what a pip user gets: built from this tree, installed into a fresh venv by
plain pip, offline, it carries the licence, the project's addresses and the sample inputs,
and ``imu-solve example docked | imu-solve docked -`` works there.

Offline and without uv on the install side: the wheel is built by ``uv build --offline``
(the build backend comes from uv's cache, where ``uv sync`` put it), then installed with
``pip install --no-index --no-deps`` into a venv made by ``python -m venv`` (pip from
ensurepip).  Its runtime dependencies are those ``uv.lock`` installed in this project's
environment: a ``.pth`` line puts that ``site-packages`` after the venv's own, so numpy and
viser are the locked ones while ``solver`` and ``explorer`` can only come from the wheel
(a path named by a ``.pth`` line is searched, but its own ``.pth`` files, among them the
editable install's, are not run).  ``pip check`` then confirms that every requirement of
the wheel is met by what it sees.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(shutil.which("uv") is None, reason="uv builds the wheel"),
]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    done = subprocess.run(
        ["uv", "build", "--wheel", "--offline", "--out-dir", str(out), str(ROOT)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    (found,) = out.glob("imu_alignment-*.whl")
    return found


@pytest.fixture(scope="module")
def venv(wheel, tmp_path_factory) -> Path:
    where = tmp_path_factory.mktemp("venv") / "v"
    subprocess.run([sys.executable, "-m", "venv", str(where)], check=True, timeout=300)
    pip = [str(where / "bin" / "python"), "-m", "pip", "--disable-pip-version-check"]
    done = subprocess.run(
        [*pip, "install", "--no-index", "--no-deps", "--quiet", str(wheel)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    site = next((where / "lib").glob("python3.*/site-packages"))
    (site / "zz_locked_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return where


def test_the_wheel_carries_the_licence_and_the_samples(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    samples = {p.name for p in (ROOT / "assets" / "examples").glob("*.json")}
    assert {n.removeprefix("solver/examples/") for n in names if "solver/examples/" in n} == samples
    metadata = (
        zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith("METADATA"))).decode()
    )
    for label in ("Documentation", "Source", "Issues"):
        assert f"Project-URL: {label}, https://" in metadata
    assert "License-Expression: MIT" in metadata
    assert "MIT License" in (ROOT / "LICENSE").read_text()


def test_pip_sees_every_requirement_met(venv):
    done = subprocess.run(
        [str(venv / "bin" / "python"), "-m", "pip", "check"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_packages_come_from_the_wheel(venv):
    code = "import solver, explorer; print(solver.__file__); print(explorer.__file__)"
    out = subprocess.run(
        [str(venv / "bin" / "python"), "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=venv,
    ).stdout.split()
    assert all(Path(p).is_relative_to(venv) for p in out), out


def test_the_installed_example_pipes_into_the_installed_solver(venv, tmp_path):
    bin_ = venv / "bin"
    done = subprocess.run(
        [
            "bash",
            "-o",
            "pipefail",
            "-c",
            f"'{bin_}/imu-solve' example docked | '{bin_}/imu-solve' docked -",
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,  # nowhere near the repository's assets/
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  MODE 1")
    helped = subprocess.run([f"{bin_}/imu-solve", "--help"], capture_output=True, text=True)
    assert "documentation: https://" in helped.stdout
