"""Interrupting ``imu-solve accuracy`` while its worker processes run a large study.

A terminal's Ctrl-C signals the whole process group; ``kill`` signals one process.  In
every case the CLI says exactly one line, exits with the documented status and leaves
no worker behind, and the workers never print (README, the exit-status table).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from solver import _pipeline, cli

EXE = str(Path(sys.executable).parent / "imu-solve")


def children(pid: int) -> list[int]:
    """The child processes of ``pid``, from /proc."""
    found: list[int] = []
    for task in os.listdir(f"/proc/{pid}/task"):
        try:
            found += [int(c) for c in Path(f"/proc/{pid}/task/{task}/children").read_text().split()]
        except OSError:
            pass
    return found


def gone(pids: list[int], within: float = 10.0) -> bool:
    """Whether all ``pids`` have exited (zombies count as running) within a time."""
    end = time.monotonic() + within
    while time.monotonic() < end:
        alive = []
        for pid in pids:
            try:
                state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if state != "Z":
                alive.append(pid)
        if not alive:
            return True
        time.sleep(0.05)
    return False


@pytest.mark.skipif(_pipeline.workers() < 2, reason="worker processes need two cores")
@pytest.mark.parametrize(
    ("target", "signum", "status", "line"),
    [
        ("group", signal.SIGINT, cli.EXIT_INTERRUPTED, "imu-solve: interrupted"),
        ("parent", signal.SIGINT, cli.EXIT_INTERRUPTED, "imu-solve: interrupted"),
        ("parent", signal.SIGTERM, cli.EXIT_TERMINATED, "imu-solve: terminated"),
        ("group", signal.SIGTERM, cli.EXIT_TERMINATED, "imu-solve: terminated"),
        ("parent", signal.SIGKILL, -signal.SIGKILL, ""),
    ],
)
def test_a_signal_ends_the_study_with_one_line_and_no_worker_left(target, signum, status, line):
    proc = subprocess.Popen(
        [EXE, "accuracy", "--cases", "10000000"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's job
    )
    try:
        end = time.monotonic() + 60
        while len(workers := children(proc.pid)) < 2 and time.monotonic() < end:
            time.sleep(0.05)
        assert len(workers) == 2, "the study started no worker processes"
        time.sleep(0.5)  # the workers are running blocks
        if target == "group":
            os.killpg(proc.pid, signum)
        else:
            os.kill(proc.pid, signum)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == status
    assert out == ""
    assert err == (line + "\n" if line else ""), err[-3000:]
    assert gone(workers), "a worker outlived the study"
