"""Every clone runs the same versions: uv.lock is committed, current, and CI installs from it."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def git(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True)


def test_the_lock_is_tracked_and_not_ignored():
    assert git("ls-files", "--error-unmatch", "uv.lock").returncode == 0, "uv.lock is not in git"
    assert git("check-ignore", "-q", "uv.lock").returncode == 1, "uv.lock is ignored"


def test_ci_installs_exactly_the_lock():
    ci = (ROOT / ".ci" / "run").read_text()
    assert "sync --locked" in ci
    assert "export UV_LOCKED=1" in ci  # and no later `uv run` re-resolves


@pytest.mark.skipif(shutil.which("uv") is None, reason="uv is not on PATH")
def test_the_lock_matches_pyproject():
    """A dependency edited in pyproject.toml without `uv lock` fails here, not on a clone."""
    done = subprocess.run(
        ["uv", "lock", "--check", "--offline"], cwd=ROOT, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr


def test_the_upgrade_command_is_documented():
    text = (ROOT / "docs" / "contributing.md").read_text()
    assert "uv lock --upgrade" in text


def test_the_lock_names_only_public_pypi():
    """A lock made behind a mirror would send every clone to an address it cannot reach."""
    text = (ROOT / "uv.lock").read_text()
    registries = set(re.findall(r'registry = "([^"]+)"', text))
    assert registries == {"https://pypi.org/simple"}, registries
    hosts = set(re.findall(r'url = "https?://([^/"]+)', text))
    assert hosts == {"files.pythonhosted.org"}, hosts
