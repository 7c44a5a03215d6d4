"""Progress of the long commands: tqdm's bar on a terminal, a plain line per 10 % into a
file, nothing into a pipe or with --quiet; -v/-vv log the CLI's steps to stderr."""

from __future__ import annotations

import io
import os
import pty
import select
import subprocess
import sys
from pathlib import Path

import pytest
from helpers.cli import run

from solver import progress

ROOT = Path(__file__).resolve().parents[1]
EXE = str(Path(sys.executable).parent / "imu-solve")
EXAMPLE = str(ROOT / "assets" / "examples" / "docked_mode1.json")


def test_into_a_file_a_line_per_tenth(tmp_path):
    with open(tmp_path / "log", "w") as f:
        p = progress.Progress("study", "cells", stream=f)
        assert p.kind == "file"
        for done in range(1, 48):
            p(done, 47, f"cell {done}")
    lines = (tmp_path / "log").read_text().splitlines()
    percents = [int(line.split()[2]) for line in lines]
    assert len(lines) == 10 and percents[-1] == 100
    # each line is the first call past another tenth: 47 * k / 10 cells, rounded up
    assert [int(line.split("(")[1].split("/")[0]) for line in lines] == [
        -(-47 * k // 10) for k in range(1, 11)
    ]
    assert lines[0] == "imu-solve: study  10 % (5/47 cells)  cell 5"


def test_quiet_or_a_pipe_or_a_capture_report_nothing(tmp_path):
    with open(tmp_path / "log", "w") as f:
        assert not progress.Progress("x", "cases", stream=f, quiet=True)
    read, write = os.pipe()
    with os.fdopen(write, "w") as w:
        assert not progress.Progress("x", "cases", stream=w)
    os.close(read)
    assert not progress.Progress("x", "cases", stream=io.StringIO())


def drain(fd: int) -> str:
    """All that is waiting on the terminal's other end (a pty read may return part of it)."""
    got = b""
    while select.select([fd], [], [], 0.5)[0]:
        chunk = os.read(fd, 65536)
        if not chunk:
            break
        got += chunk
    return got.decode()


def test_on_a_terminal_a_tqdm_bar_that_an_interrupt_leaves_alone():
    lead, follow = pty.openpty()
    with os.fdopen(follow, "w") as term:
        p = progress.Progress("dispersion", "cases", stream=term)
        assert p.kind == "terminal"
        p(1000, 4000)
        assert progress.open_bars()
        progress.abandon()  # an interrupt
        assert not progress.open_bars()
        p._bar.close()  # what the garbage collector would do: draws nothing more
        term.flush()
        shown = drain(lead)
        p2 = progress.Progress("dispersion", "cases", stream=term)
        p2(4000, 4000)
        term.flush()
        done = drain(lead)
    os.close(lead)
    assert "1000/4000 cases" in shown and "25%|" in shown
    assert shown.count("\r") == 2 and "\n" not in shown  # drawn twice, its line left open
    assert "100%|" in done and "4000/4000 cases" in done and done.endswith("\n")
    assert not progress.open_bars()


@pytest.mark.slow
@pytest.mark.parametrize("quiet", [False, True])
def test_the_accuracy_study_into_a_log_file(tmp_path, quiet):
    log = tmp_path / "log"
    with open(log, "w") as err:
        done = subprocess.run(
            [EXE, "accuracy", "--cases", "470", "--json", *(["--quiet"] if quiet else [])],
            stdout=subprocess.PIPE,
            stderr=err,
            timeout=300,
        )
    assert done.returncode == 0
    lines = log.read_text().splitlines()
    if quiet:
        assert lines == []
    else:
        assert len(lines) == 10 and lines[-1].startswith("imu-solve: accuracy 100 % (47/47 cells)")


@pytest.mark.slow
def test_into_a_pipe_stderr_stays_empty():
    done = subprocess.run(
        [EXE, "accuracy", "--cases", "47"], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0 and done.stderr == ""


def test_verbose_logs_the_steps_and_quiet_by_default(capsys):
    status, _, err = run(capsys, "docked", EXAMPLE)
    assert status == 0 and err == ""
    status, _, err = run(capsys, "docked", EXAMPLE, "-v")
    assert status == 0
    lines = err.splitlines()
    assert lines[0] == "imu-solve: INFO: solver.cli: docked: solving"
    assert any(line.startswith("imu-solve: INFO: solver.cli: solved in ") for line in lines)
    assert not any("DEBUG" in line for line in lines)
    status, _, err = run(capsys, "docked", EXAMPLE, "-vv")
    assert status == 0
    assert "imu-solve: DEBUG: solver.cli: result: {" in err
    import logging

    assert not logging.getLogger("solver").handlers  # nothing left behind after the command


def test_verbose_dispersion_says_what_it_runs(capsys, tmp_path):
    plan = tmp_path / "plan.json"
    status, out, _ = run(capsys, "plan", str(ROOT / "assets" / "examples" / "plan.json"), "--json")
    plan.write_text(out)
    status, _, err = run(capsys, "dispersion", str(plan), "--cases", "100", "-v")
    assert status == 0
    assert "solver.cli_dispersion: dispersion: 3 attitudes, 100 cases, seed 1969" in err
