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


def test_quick_start_output_is_what_the_cli_prints():
    block = README.split("## Quick start", 1)[1]
    commands = re.findall(r"```sh\n(.*?)```", block, re.S)[0].strip().splitlines()
    assert commands == [
        "uv run imu-solve docked assets/examples/docked_mode1.json",
        "uv run pytest",
    ]
    shown = re.findall(r"```\n(LM IMU.*?)```", block, re.S)[0]
    args = commands[0].split()[3:]
    p = subprocess.run(
        [sys.executable, "-m", "solver", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 0
    assert p.stdout == shown
