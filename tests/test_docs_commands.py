"""The shell commands the README and the pages show run as written in the README's workflow:
through ``uv run`` (a bare ``imu-solve`` is on no PATH after ``git clone``), and each
``uv run imu-solve ...`` line succeeds when pasted into a shell.

The lines run in a temporary folder holding a link to ``assets/``, with ``UV_PROJECT``
naming this checkout, so that what they write (``> plan.json``) lands there and not in the
tracked tree; ``UV_OFFLINE`` keeps uv from the network.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
OURS = ("imu-solve", "imu-explorer", "python -m solver", "python -m explorer", "pytest")
NOT_HERE = ("--scheduler tcp://", "--cases 1000000000", "--cases 10000000")
"""Lines that need a cluster of one's own, or minutes: checked for ``uv run`` only."""


def commands(text: str) -> list[str]:
    """Every command line of the ``sh`` blocks and the ``$``-lines of ``console`` blocks."""
    found = []
    for m in re.finditer(r"^```(sh|console)\n(.*?)^```", text, re.S | re.M):
        for line in m.group(2).splitlines():
            if m.group(1) == "console":
                if not line.startswith("$ "):
                    continue  # its output
                line = line[2:]
            line = line.split("  #", 1)[0].strip()
            if line:
                found.append(line)
    return found


ALL = [(page, c) for page in PAGES for c in commands(page.read_text())]


def test_the_pages_show_commands():
    assert len(ALL) >= 15
    assert any("imu-solve dispersion" in c for _, c in ALL)


@pytest.mark.parametrize(("page", "command"), ALL, ids=lambda x: getattr(x, "name", x))
def test_every_command_of_ours_goes_through_uv_run(page, command):
    for part in command.split("|"):
        part = part.split(">")[0].strip()
        if any(word in part for word in OURS):
            assert part.startswith("uv run "), f"{page.name}: `{part}` needs `uv run` first"


RUNNABLE = [
    (page, c)
    for page, c in ALL
    if c.startswith("uv run imu-solve") and not any(n in c for n in NOT_HERE)
]


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("uv") is None, reason="the README's workflow is uv's")
@pytest.mark.parametrize(("page", "command"), RUNNABLE, ids=lambda x: getattr(x, "name", x))
def test_every_imu_solve_line_runs_as_written(page, command, tmp_path):
    (tmp_path / "assets").symlink_to(ROOT / "assets")  # the sample inputs
    (tmp_path / "explorer").symlink_to(ROOT / "explorer")  # the flown files, explorer/data/
    for before, c in ALL:  # a line reading plan.json runs after the one that writes it
        if before == page and c == command:
            break
        if before == page and "> plan.json" in c:
            subprocess.run(["bash", "-c", c], cwd=tmp_path, env=ENV, check=True, timeout=300)
    done = subprocess.run(
        ["bash", "-o", "pipefail", "-c", command],
        cwd=tmp_path,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, (page.name, command, done.stderr[-2000:])
    assert done.stderr == "", done.stderr[-2000:]


ENV = {**os.environ, "UV_PROJECT": str(ROOT), "UV_OFFLINE": "1"}
