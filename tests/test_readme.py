"""The README's code and commands are the ones that work."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_python_blocks_run(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    blocks = re.findall(r"```python\n(.*?)```", README, re.S)
    assert blocks
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "RMS platform error" in out


def test_quick_start_is_the_explorer_and_the_tests():
    block = README.split("## Quick start", 1)[1]
    commands = re.findall(r"```sh\n(.*?)```", block, re.S)[0].strip().splitlines()
    assert commands == ["uv run imu-explorer", "uv run pytest"]  # test_explorer_cli runs the first
    assert (ROOT / "docs" / "explorer-1280x800.png").stat().st_size > 20_000


def assert_display_is_what_the_cli_prints(section: str, command: str, display: str) -> None:
    """The first ``uv run imu-solve COMMAND ...`` block of ``section`` and the display shown
    after it, starting with ``display``: the CLI prints exactly that."""
    block = README.split(f"## {section}", 1)[1].split("\n## ", 1)[0]
    cmd = re.findall(rf"```sh\n(uv run imu-solve {command}.*?)```", block, re.S)[0].strip()
    shown = re.findall(rf"```\n({display}.*?)```", block, re.S)[0]
    p = subprocess.run(
        [sys.executable, "-m", "solver", *cmd.split()[3:]],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 0
    assert p.stdout == shown


def test_cli_example_output_is_what_the_cli_prints():
    assert_display_is_what_the_cli_prints("Quick start", "docked", "LM IMU")


def test_apollo13_display_is_what_the_cli_prints():
    assert_display_is_what_the_cli_prints("Apollo's own numbers", "transfer", "LM GIMBAL")


def test_nothing_points_at_the_shared_folder():
    """Users clone the repository alone: no file may refer to the sibling shared folder."""
    files = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    needle = ".." + "/shared"  # spelled so that this file does not match itself
    hits = [f for f in files if needle in (ROOT / f).read_text(errors="ignore")]
    assert hits == [], hits
