"""``imu-explorer -v`` logs what it binds, refuses and drops; without -v it says only
what it prints."""

from __future__ import annotations

import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from helpers.viser_client import Tab
from websockets.exceptions import InvalidStatus

EXE = str(Path(sys.executable).parent / "imu-explorer")
pytestmark = pytest.mark.slow


def serve(*args: str) -> tuple[subprocess.Popen[str], int, list[str]]:
    proc = subprocess.Popen(
        [EXE, "--port", "0", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout is not None and proc.stderr is not None
    err: list[str] = []
    reader = threading.Thread(target=lambda: err.extend(proc.stderr), daemon=True)  # type: ignore[arg-type]
    reader.start()
    proc.reader = reader  # type: ignore[attr-defined]
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if line.startswith("imu-explorer: serving"):
            port = int(re.search(r":(\d+)", line.split("http://", 1)[1]).group(1))  # type: ignore[union-attr]
            return proc, port, err
        assert line, "the explorer exited"
    raise AssertionError("never served")


def wait_for(err: list[str], text: str) -> bool:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if any(text in line for line in err):
            return True
        time.sleep(0.1)
    return False


@pytest.mark.parametrize("verbose", [True, False])
def test_the_log_says_what_was_bound_refused_and_dropped(verbose):
    proc, port, err = serve(*(["-vv"] if verbose else []))
    try:
        with pytest.raises(InvalidStatus):
            Tab(port, origin="http://evil.example")
        tab = Tab(port)
        if verbose:
            assert wait_for(err, "opened /")
        tab.close()
        if verbose:
            assert wait_for(err, "left: its session")
    finally:
        proc.terminate()
        proc.wait(timeout=30)
        proc.reader.join(timeout=10)  # type: ignore[attr-defined]
        proc.stdout.close()  # type: ignore[union-attr]
        proc.stderr.close()  # type: ignore[union-attr]
    text = "".join(err)
    if verbose:
        assert f"imu-explorer: INFO: explorer.cli: bound 127.0.0.1 port {port}" in text
        assert "INFO: explorer.viser_door: refused a websocket from" in text
        assert "the Origin is not this server" in text
        assert re.search(r"DEBUG: explorer.server.app: tab \d+ opened /", text)
    else:
        assert "INFO" not in text and "refused a websocket" not in text
