"""A quiet, useful server log (issue 30, item 7): a request that is not a websocket upgrade
from an allowed origin gets its HTTP status and one log line, never a traceback, and
nothing a client sends writes a traceback to the server's log or its stderr."""

from __future__ import annotations

import asyncio
import base64
import gc
import logging
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from explorer.server.app import App
from explorer.server.hardening import UNRETRIEVED, bound_server_logs

EXE = str(Path(sys.executable).parent / "imu-explorer")


def upgrade(port: int, origin: str) -> bytes:
    key = base64.b64encode(os.urandom(16)).decode()
    return (
        f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
        f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
        f"Origin: {origin}\r\n\r\n"
    ).encode()


def requests(port: int) -> dict[str, tuple[bytes, int]]:
    """Hostile requests and the status each must get."""
    host = f"Host: 127.0.0.1:{port}\r\n"
    return {
        "HEAD": (f"HEAD / HTTP/1.1\r\n{host}\r\n".encode(), 405),
        "POST": (f"POST / HTTP/1.1\r\n{host}Content-Length: 5\r\n\r\nhello".encode(), 405),
        "a 10 MB header": (f"GET / HTTP/1.1\r\n{host}X-Big: {'a' * 10**7}\r\n\r\n".encode(), 431),
        "a 10 kB Origin": (upgrade(port, "http://" + "a" * 10_000), 431),
        "garbage": (b"\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03" + bytes(range(256)), 400),
        "no upgrade headers": (f"GET / HTTP/1.1\r\n{host}Upgrade: websocket\r\n\r\n".encode(), 426),
        "a foreign origin": (upgrade(port, "http://evil.example"), 403),
    }


def status_of(port: int, data: bytes) -> int:
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        try:
            sock.sendall(data)
        except OSError:  # refused before all 10 MB were read: the answer is there
            pass
        line = sock.makefile("rb").readline().decode()
    return int(line.split()[1])


@pytest.fixture
def app():
    a = App("127.0.0.1", 0)
    yield a
    a.stop()


def test_each_hostile_request_gets_its_status_and_one_log_line(app, caplog):
    for name, (data, status) in requests(app.port).items():
        caplog.clear()
        with caplog.at_level(logging.INFO):
            assert status_of(app.port, data) == status, name
            time.sleep(0.3)  # the server logs after it answers
        lines = [
            r.getMessage() for r in caplog.records if r.name.startswith(("websockets", "asyncio"))
        ]
        assert len(lines) == 1, (name, lines)
        assert f"connection rejected ({status}" in lines[0], (name, lines)
        assert "Traceback" not in caplog.text and UNRETRIEVED not in caplog.text, name
        assert all(r.exc_info is None for r in caplog.records), name
    assert (
        status_of(app.port, f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{app.port}\r\n\r\n".encode()) == 200
    )


def test_a_task_exception_never_retrieved_is_one_line_without_its_words(caplog, monkeypatch):
    # An in-process `imu-solve dispersion --scheduler` that failed earlier in the run leaves
    # asyncio's logger disabled (solver/cli_cluster.py, so that Dask's exit hook stays quiet):
    # this test is of the server's log, so it starts from an enabled one.
    monkeypatch.setattr(logging.getLogger("asyncio"), "disabled", False)
    bound_server_logs()

    async def fails() -> None:
        raise ValueError("a client's connection broke")

    loop = asyncio.new_event_loop()
    try:
        task = loop.create_task(fails())
        loop.run_until_complete(asyncio.sleep(0.01))
        with caplog.at_level(logging.ERROR, logger="asyncio"):
            del task
            gc.collect()
    finally:
        loop.close()
    [record] = [r for r in caplog.records if r.name == "asyncio"]
    text = record.getMessage()
    assert UNRETRIEVED not in text and "\n" not in text, text
    assert "ValueError: a client's connection broke" in text
    assert record.exc_info is None


@pytest.mark.slow  # a real imu-explorer process
def test_nothing_a_client_sends_reaches_the_servers_stderr_as_a_traceback(tmp_path):
    err = tmp_path / "stderr.txt"
    with err.open("w") as stderr:
        proc = subprocess.Popen(
            [EXE, "--port", "0"], stdout=subprocess.PIPE, stderr=stderr, text=True
        )
    try:
        assert proc.stdout is not None
        line = ""
        for _ in range(20):  # viser's banner first
            line = proc.stdout.readline()
            if line.startswith("imu-explorer: serving") or not line:
                break
        assert line.startswith("imu-explorer: serving at http://127.0.0.1:"), line
        port = int(line.split("127.0.0.1:")[1].split("/")[0])
        for name, (data, status) in requests(port).items():
            assert status_of(port, data) == status, name
        # A websocket that sends junk and one that leaves mid-message.
        with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
            sock.sendall(upgrade(port, f"http://127.0.0.1:{port}"))
            sock.recv(4096)
            sock.sendall(b"\x82\xfe\xff\xff" + b"\x00" * 100)  # a frame that never ends
        time.sleep(1.0)
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=30)
    text = err.read_text()
    assert "Traceback" not in text and UNRETRIEVED not in text, text[-2000:]
    assert len(text.splitlines()) <= len(requests(0)) + 2, text
