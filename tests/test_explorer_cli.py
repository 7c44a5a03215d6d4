"""``imu-explorer`` as a user starts it: the printed URL is the real one, and it serves."""

from __future__ import annotations

import re
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from explorer import cli
from explorer.server import hosts

EXE = str(Path(sys.executable).parent / "imu-explorer")


def start(*args: str) -> tuple[subprocess.Popen[str], list[str]]:
    proc = subprocess.Popen(
        [EXE, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    lines: list[str] = []
    deadline = time.monotonic() + 60
    assert proc.stdout is not None
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        lines.append(line.rstrip())
        if line.startswith("imu-explorer: serving"):
            break
    return proc, lines


def stop(proc: subprocess.Popen[str]) -> None:
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    assert proc.stdout is not None
    proc.stdout.close()


def served_url(lines: list[str]) -> str:
    m = next(
        re.search(r"(http://\S+)", ln) for ln in lines if ln.startswith("imu-explorer: serving")
    )
    assert m is not None
    return m.group(1)


@pytest.mark.slow
def test_default_start_serves_the_printed_url():
    proc, lines = start()
    try:
        url = served_url(lines)
        assert url.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(url, timeout=10) as resp:
            assert resp.status == 200
            assert b"<html" in resp.read().lower()
    finally:
        stop(proc)


@pytest.mark.slow
def test_a_busy_port_is_reported_and_the_real_url_printed():
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        proc, lines = start("--port", str(port))
        try:
            url = served_url(lines)
            real = int(url.rsplit(":", 1)[1])
            assert real != port
            assert any(f"port {port} was busy; using {real}" in ln for ln in lines)
            with urllib.request.urlopen(url, timeout=10) as resp:
                assert resp.status == 200
        finally:
            stop(proc)


@pytest.mark.slow
def test_all_interfaces_is_announced_as_classroom_mode():
    proc, lines = start("--host", "0.0.0.0", "--port", "0")
    try:
        assert any("ALL network interfaces (classroom mode)" in ln for ln in lines), lines
        port = int(served_url(lines).rsplit(":", 1)[1])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}", timeout=10) as resp:
            assert resp.status == 200
    finally:
        stop(proc)


@pytest.mark.parametrize(
    ("args", "text"),
    [(["--port", "70000"], "--port must be 0..65535"), (["--port", "x"], "invalid int value")],
)
def test_bad_arguments(args, text):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert text in p.stderr and "Traceback" not in p.stderr


def test_help():
    p = subprocess.run(
        [sys.executable, "-m", "explorer", "--help"], capture_output=True, text=True, timeout=60
    )
    assert p.returncode == 0 and "--host" in p.stdout and "classroom" in p.stdout


def test_an_address_that_cannot_be_bound_fails_at_once():
    # 10.255.255.1 is not this machine's: binding it fails (nothing is ever sent to it).
    bad = "10.255.255.1"
    with socket.socket() as probe:
        try:
            probe.bind((bad, 0))
        except OSError:
            pass
        else:
            pytest.skip(f"{bad} is an address of this machine")
    p = subprocess.run(
        [EXE, "--host", bad, "--port", "0"], capture_output=True, text=True, timeout=60
    )
    assert p.returncode == 1
    lines = p.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"imu-explorer: error: cannot serve on {bad}:0")
    assert p.stdout == ""


# -- every spelling of --host ------------------------------------------------------------


@pytest.mark.parametrize(
    ("spelling", "bound"),
    [
        ("0", "0.0.0.0"),
        ("0x0", "0.0.0.0"),
        ("0.0.0.00", "0.0.0.0"),
        ("000.0.0.0", "0.0.0.0"),
        ("::", "::"),
        ("::0", "::"),
        ("0:0:0:0:0:0:0:0", "::"),
        ("::ffff:0.0.0.0", "0.0.0.0"),
    ],
)
def test_every_spelling_of_the_wildcard_is_all_interfaces(spelling, bound):
    bind = hosts.resolve(spelling)
    assert bind.host == bound and bind.wildcard


@pytest.mark.parametrize(
    ("spelling", "bound"),
    [
        ("127.1", "127.0.0.1"),
        ("0x7f.1", "127.0.0.1"),
        ("::ffff:127.0.0.1", "127.0.0.1"),  # asyncio's IPv6-only socket cannot bind it
        ("::1", "::1"),
        ("0:0::1", "::1"),
    ],
)
def test_address_literals_are_bound_in_their_canonical_form(spelling, bound):
    bind = hosts.resolve(spelling)
    assert bind.host == bound and not bind.wildcard
    port = hosts.free_port(bind, 0)
    assert port == 0  # the system chooses; the probe bound it


@pytest.mark.slow
def test_a_wildcard_spelling_serves_every_interface_and_says_so():
    proc, lines = start("--host", "0", "--port", "0")
    try:
        assert "imu-explorer: --host 0 is 0.0.0.0" in lines, lines
        assert any("ALL network interfaces (classroom mode)" in ln for ln in lines), lines
        port = int(served_url(lines).rsplit(":", 1)[1])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}", timeout=10) as resp:
            assert resp.status == 200
    finally:
        stop(proc)


@pytest.mark.slow
def test_an_ipv4_mapped_address_binds_its_ipv4_address():
    proc, lines = start("--host", "::ffff:127.0.0.1", "--port", "0")
    try:
        url = served_url(lines)
        assert url.startswith("http://127.0.0.1:"), lines
        with urllib.request.urlopen(url, timeout=10) as resp:
            assert resp.status == 200
    finally:
        stop(proc)


@pytest.mark.parametrize(
    ("host", "text"),
    [
        ("\x1b[31mx", r"got '\x1b[31mx'"),
        ("", "got ''"),
        ("bad\nhost", r"got 'bad\nhost'"),
        ("1.2.3.4.5", "cannot resolve '1.2.3.4.5'"),
    ],
)
def test_a_host_that_names_nothing_here_fails_with_one_escaped_line(host, text):
    p = subprocess.run([EXE, "--host", host, "--port", "0"], capture_output=True, timeout=60)
    assert p.returncode == 1 and p.stdout == b""
    err = p.stderr.decode()
    assert err.count("\n") == 1 and err.startswith("imu-explorer: error: --host"), err
    assert text in err and not any(ord(c) < 0x20 for c in err[:-1])


def test_a_busy_port_range_fails_with_one_line(capsys, monkeypatch):
    monkeypatch.setattr(hosts, "PORT_TRIES", 3)
    socks = []
    try:
        # Three consecutive ports, all listening (some other process may hold one too).
        for _ in range(50):
            with socket.socket() as probe:
                probe.bind(("127.0.0.1", 0))
                base = probe.getsockname()[1]
            if base + 2 > 65535:
                continue
            try:
                for port in range(base, base + 3):
                    s = socket.socket()
                    socks.append(s)
                    s.bind(("127.0.0.1", port))
                    s.listen()
                break
            except OSError:
                for s in socks:
                    s.close()
                socks.clear()
        assert len(socks) == 3
        status = cli.main(["--host", "127.0.0.1", "--port", str(base)])
    finally:
        for s in socks:
            s.close()
    out, err = capsys.readouterr()
    assert status == 1 and out == ""
    assert err == (
        f"imu-explorer: error: cannot serve on 127.0.0.1:{base}-{base + 2}: "
        "Address already in use\n"
    )
