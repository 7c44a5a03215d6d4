"""``imu-solve dispersion --scheduler`` against schedulers that do not serve: every malformed
address refused (exit 2) before any connection, and a listener that never answers, a server
that answers HTTP or garbage, a real Dask scheduler with no worker, one frozen with SIGSTOP,
one killed mid-study and a study whose only worker is killed: one line and exit 69 within
the deadline, never a traceback.  ``local:N`` is capped at what the machine holds.

Every server here binds 127.0.0.1 on port 0, and every wait is bounded.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from test_cli_hostile import check_line
from test_cli_signals import gone, reap

from solver import _scheduler, cli

distributed = pytest.importorskip("distributed")

EXE = str(Path(sys.executable).parent / "imu-solve")
PLAN = {
    "csm_gimbals_deg": [
        [12.0, 8.0, 35.0],
        [261.56881710374796, -30.072238508681103, 237.36409668938506],
        [149.50142725602083, -56.018552721249236, 285.37301143218133],
    ]
}
MALFORMED = [
    "tcp://[::1]:x",
    "tcp://127.0.0.1",
    "tcp://[::1",
    "tcp://127.0.0.1:abc",
    "tcp://127.0.0.1:8760?x=1",
    "tcp://127.0.0.1:" + "9" * 300,
    "tcp://127.0.0.1:0",
    "tcp://127.0.0.1:65536",
    "tcp://127.0.0.1:8786/",
    "tcp://127.0.0.1:8786#x",
    "tcp://user@127.0.0.1:8786",
    "tcp://[::g]:8786",
    "tcp://300.1.1.1:8786",
    "tcp://-bad-.example:8786",
    "tcp://:8786",
    "tcp:// 127.0.0.1:8786",
    "inproc://x",
    "tls://127.0.0.1:8786",
    "ucx://127.0.0.1:8786",
    "ws://127.0.0.1:8786",
    "127.0.0.1:8786",
    "local:0",
    "local:65",
    "local:x",
    "",
]
SCHEDULER = (
    "import asyncio, distributed\n"
    "async def main():\n"
    "    async with distributed.Scheduler(host='127.0.0.1', port=0, dashboard=False,\n"
    "                                     dashboard_address='127.0.0.1:0') as s:\n"
    "        print(s.address, flush=True)\n"
    "        await s.finished()\n"
    "asyncio.run(main())\n"
)


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("plan") / "plan.json"
    path.write_text(json.dumps(PLAN))
    return path


@pytest.mark.parametrize("address", MALFORMED)
def test_a_malformed_address_exits_2_before_any_connection(address, plan_file, capsys, monkeypatch):
    def connect(*args, **kwargs):
        raise AssertionError("a connection was attempted")

    monkeypatch.setattr(_scheduler, "identity", connect)
    monkeypatch.setattr(distributed, "Client", connect)
    monkeypatch.setattr(distributed, "LocalCluster", connect)
    status = cli.main(["dispersion", str(plan_file), "--scheduler", address])
    line = check_line(*reversed(capsys.readouterr()))
    assert status == cli.EXIT_USAGE, line
    assert "argument --scheduler" in line


@pytest.mark.parametrize(
    "address",
    ["tcp://127.0.0.1:8786", "tcp://[::1]:8786", "tcp://head-node.example:65535", "local:64"],
)
def test_well_formed_addresses_are_taken(address):
    assert _scheduler.parse_address(address) == address


@pytest.mark.parametrize("flag", ["--scheduler-timeout", "--block-timeout"])
@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "1e400", "x", "86401"])
def test_bad_timeouts_exit_2(flag, value, plan_file, capsys):
    status = cli.main(["dispersion", str(plan_file), "--scheduler", "local:1", flag, value])
    line = check_line(*reversed(capsys.readouterr()))
    assert status == cli.EXIT_USAGE and f"argument {flag}" in line


def test_local_workers_are_capped_at_the_cores_and_the_memory(monkeypatch):
    monkeypatch.setattr(_scheduler, "_cores", lambda: 2)
    monkeypatch.setattr(_scheduler, "_available_bytes", lambda: 100 * _scheduler.WORKER_BYTES)
    assert _scheduler.capped_local_workers(2) == (2, None)
    n, note = _scheduler.capped_local_workers(64)
    assert n == 2 and note is not None
    assert note.startswith("local:64 capped to local:2") and "2 cores" in note
    monkeypatch.setattr(_scheduler, "_available_bytes", lambda: 3 * _scheduler.WORKER_BYTES - 1)
    monkeypatch.setattr(_scheduler, "_cores", lambda: 16)
    n, note = _scheduler.capped_local_workers(16)
    assert n == 2 and note is not None and "GiB of memory available" in note
    monkeypatch.setattr(_scheduler, "_available_bytes", lambda: 0)
    assert _scheduler.capped_local_workers(4)[0] == 1  # always one worker to run on
    real = _scheduler.local_workers_cap()
    assert 1 <= real.workers <= (os.cpu_count() or 1)


@contextlib.contextmanager
def fake_server(reply: bytes | None) -> Iterator[str]:
    """A loopback server that accepts every connection and sends ``reply`` (None: nothing,
    ever), until the block ends."""
    srv = socket.create_server(("127.0.0.1", 0))
    srv.settimeout(0.2)
    stop = threading.Event()
    held: list[socket.socket] = []

    def serve() -> None:
        while not stop.is_set():
            try:
                conn, _ = srv.accept()
            except OSError:
                continue
            held.append(conn)
            if reply is not None:
                with contextlib.suppress(OSError):
                    conn.settimeout(1.0)
                    conn.sendall(reply)

    t = threading.Thread(target=serve, daemon=True)
    t.start()
    try:
        yield f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    finally:
        stop.set()
        t.join(5)
        for c in held:
            c.close()
        srv.close()


def run_cli(plan_file, address, *flags):
    """``imu-solve dispersion`` in this process: status, its one line, seconds taken."""
    start = time.monotonic()
    status = cli.main(["dispersion", str(plan_file), "--scheduler", address, *flags])
    return status, time.monotonic() - start


@pytest.mark.slow
def test_a_listener_that_never_answers_exits_69_within_the_timeout(plan_file, capsys):
    with fake_server(None) as address:
        status, took = run_cli(plan_file, address, "--scheduler-timeout", "1")
    line = check_line(*reversed(capsys.readouterr()))
    assert status == cli.EXIT_UNAVAILABLE
    assert f"the Dask scheduler at {address} did not answer within 1 s" in line
    assert took < 5


@pytest.mark.slow
@pytest.mark.parametrize(
    "reply",
    [
        b"HTTP/1.1 200 OK\r\nContent-Length: 5\r\n\r\nhello" * 50,
        b"\xff" * 100_000,
        b"\x01\x00\x00\x00\x00\x00\x00\x00\x08\x00\x00\x00\x00\x00\x00\x00garbage!",
    ],
    ids=["http", "0xff", "short frame"],
)
def test_a_server_that_answers_http_or_garbage_exits_69(reply, plan_file, capsys):
    with fake_server(reply) as address:
        status, took = run_cli(plan_file, address, "--scheduler-timeout", "2")
    line = check_line(*reversed(capsys.readouterr()))
    assert status == cli.EXIT_UNAVAILABLE, line  # never 70, an internal error
    assert address in line and ("Dask scheduler" in line)
    assert took < 8


def test_nothing_listening_exits_69(plan_file, capsys):
    with fake_server(None) as address:
        pass  # closed: its port now refuses
    status, took = run_cli(plan_file, address, "--scheduler-timeout", "2")
    line = check_line(*reversed(capsys.readouterr()))
    assert status == cli.EXIT_UNAVAILABLE and took < 8
    assert f"cannot reach the Dask scheduler at {address}" in line
    # Only Dask's own loggers were silenced for it: the process's other logging is as it was.
    assert logging.root.manager.disable == 0
    assert not logging.getLogger("websockets.server").disabled


@contextlib.contextmanager
def scheduler_process() -> Iterator[tuple[subprocess.Popen[bytes], str]]:
    """A real Dask scheduler in a child process on 127.0.0.1, a free port, no dashboard."""
    proc = subprocess.Popen(
        [sys.executable, "-c", SCHEDULER],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        assert proc.stdout is not None
        address = proc.stdout.readline().decode().strip()  # bounded: the process prints or dies
        assert address.startswith("tcp://127.0.0.1:"), address
        yield proc, address
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGCONT)
        reap(proc)


@contextlib.contextmanager
def worker_process(address: str) -> Iterator[subprocess.Popen[bytes]]:
    """One single-threaded Dask worker (with its nanny) of ``address``, on 127.0.0.1."""
    proc = subprocess.Popen(
        [
            str(Path(sys.executable).parent / "dask"),
            "worker",
            address,
            "--nthreads",
            "1",
            "--host",
            "127.0.0.1",
            "--no-dashboard",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        end = time.monotonic() + 60
        while _scheduler.worker_threads(_scheduler.identity(address, 5)) == 0:
            assert time.monotonic() < end, "the worker never joined"
            assert proc.poll() is None, "the worker died"
            time.sleep(0.2)
        yield proc
    finally:
        reap(proc)


@pytest.mark.slow
def test_a_scheduler_with_no_worker_and_a_frozen_one_exit_69(plan_file, capsys):
    with scheduler_process() as (proc, address):
        # A budget spent before the first question (Dask's import on a loaded machine) still
        # leaves a live scheduler its second to answer.
        late = _scheduler.identity(address, 5.0, deadline=time.monotonic() - 60)
        assert late["type"] == "Scheduler" and _scheduler.worker_threads(late) == 0
        status, took = run_cli(plan_file, address, "--scheduler-timeout", "1.5")
        line = check_line(*reversed(capsys.readouterr()))
        assert status == cli.EXIT_UNAVAILABLE
        assert f"the Dask scheduler at {address} has no worker (waited 1.5 s" in line
        assert 1.5 <= took < 6
        os.killpg(proc.pid, signal.SIGSTOP)
        status, took = run_cli(plan_file, address, "--scheduler-timeout", "1.5")
        line = check_line(*reversed(capsys.readouterr()))
        assert status == cli.EXIT_UNAVAILABLE
        assert f"the Dask scheduler at {address} did not answer within 1.5 s" in line
        assert took < 6


def study(address: str, plan_file, *flags: str) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [EXE, "dispersion", str(plan_file), "--cases", "100000000", "--scheduler", address, *flags],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )


def ended(proc: subprocess.Popen[bytes], within: float) -> tuple[bytes, bytes, float]:
    start = time.monotonic()
    out, err = proc.communicate(timeout=within)
    return out, err, time.monotonic() - start


@pytest.mark.slow
def test_a_scheduler_lost_mid_study_and_a_lost_only_worker_exit_69(plan_file):
    with scheduler_process() as (sched, address), worker_process(address) as worker:
        proc = study(address, plan_file, "--scheduler-timeout", "2")
        try:
            time.sleep(3)  # connected and running blocks
            assert proc.poll() is None
            os.killpg(worker.pid, signal.SIGKILL)  # the worker and its nanny
            out, err, took = ended(proc, 30)
        finally:
            reap(proc)
        assert proc.returncode == cli.EXIT_UNAVAILABLE, err
        assert out == b"" and err.count(b"\n") == 1 and b"Traceback" not in err
        assert b"has had no worker for 2 s mid-study" in err
        assert took < 10
    with scheduler_process() as (sched, address), worker_process(address):
        proc = study(address, plan_file, "--scheduler-timeout", "2")
        try:
            time.sleep(3)
            assert proc.poll() is None
            os.killpg(sched.pid, signal.SIGKILL)
            out, err, took = ended(proc, 30)
        finally:
            reap(proc)
        assert proc.returncode == cli.EXIT_UNAVAILABLE, err
        assert out == b"" and err.count(b"\n") == 1 and b"Traceback" not in err
        assert f"{address}".encode() in err and b"mid-study" in err
        assert took < 10


@pytest.mark.slow
def test_a_frozen_scheduler_mid_study_exits_69_within_the_timeout(plan_file):
    with scheduler_process() as (sched, address), worker_process(address):
        proc = study(address, plan_file, "--scheduler-timeout", "2")
        try:
            time.sleep(3)
            assert proc.poll() is None
            os.killpg(sched.pid, signal.SIGSTOP)
            out, err, took = ended(proc, 30)
        finally:
            reap(proc)
        assert proc.returncode == cli.EXIT_UNAVAILABLE, err
        assert out == b"" and err.count(b"\n") == 1 and b"Traceback" not in err
        assert b"did not answer within 2 s" in err
        assert took < 10


@pytest.mark.slow
def test_local_64_is_capped_and_says_so(plan_file, capfd):
    # --quiet: the progress lines a captured stderr would get are not what this test reads.
    args = ["dispersion", str(plan_file), "--cases", "2000", "--json", "--quiet"]
    status = cli.main([*args, "--scheduler", "local:64"])
    out, err = capfd.readouterr()
    assert status == 0, err
    cap = _scheduler.local_workers_cap().workers
    assert (
        err == f"{cli.PROG}: note: local:64 capped to local:{cap}" + err.split(f"local:{cap}", 1)[1]
    )
    assert err.count("\n") == 1
    assert json.loads(out)["cases"] == 2000


@pytest.mark.slow
@pytest.mark.skipif(os.cpu_count() == 1, reason="two worker processes")
def test_ctrl_c_while_a_local_cluster_starts_is_one_line(plan_file):
    """Ctrl-C to the whole process group (its workers get it too) at moments spread over the
    cluster's start, timed from its first worker process: exit 130, ``imu-solve:
    interrupted`` and nothing else, and no worker left."""
    for delay in (0.0, 0.2, 0.5, 1.0):
        proc = study("local:2", plan_file)
        try:
            end = time.monotonic() + 60
            while not _children(proc.pid):
                assert time.monotonic() < end and proc.poll() is None, "no worker started"
                time.sleep(0.02)
            time.sleep(delay)
            kids = [int(p) for p in _children(proc.pid)]
            os.killpg(proc.pid, signal.SIGINT)
            out, err, _ = ended(proc, 60)
        finally:
            reap(proc)
        assert proc.returncode == cli.EXIT_INTERRUPTED, (delay, err)
        assert (out, err) == (b"", f"{cli.PROG}: interrupted\n".encode()), delay
        assert gone(kids, 10), "a worker outlived the study"


def _children(pid: int) -> list[str]:
    found: list[str] = []
    with contextlib.suppress(OSError):
        for task in os.listdir(f"/proc/{pid}/task"):
            with contextlib.suppress(OSError):
                found += Path(f"/proc/{pid}/task/{task}/children").read_text().split()
    return found


def test_the_watch_gives_up_after_the_block_timeout(monkeypatch):
    """A block that never comes back, with the scheduler answering and a worker present."""
    monkeypatch.setattr(_scheduler, "POLL_SECONDS", 0.01)
    monkeypatch.setattr(_scheduler, "identity", lambda address, timeout: {"total_threads": 1})
    from concurrent.futures import Future

    watch = _scheduler.Watch("tcp://127.0.0.1:1", 5.0, 0.05)
    never: Future[int] = Future()
    fut = _scheduler.WatchedFuture(never, watch)
    with pytest.raises(_scheduler.SchedulerUnavailable, match=r"within 0\.05 s"):
        fut.result()
    assert fut.cancel() and never.cancelled()


@pytest.mark.slow
def test_ctrl_c_while_waiting_for_a_silent_scheduler_is_one_line(plan_file):
    with fake_server(None) as address:
        proc = study(address, plan_file, "--scheduler-timeout", "30")
        try:
            time.sleep(2.5)  # connected, waiting for the identity that never comes
            assert proc.poll() is None
            os.killpg(proc.pid, signal.SIGINT)
            out, err, took = ended(proc, 30)
        finally:
            reap(proc)
    assert proc.returncode == cli.EXIT_INTERRUPTED
    assert (out, err) == (b"", f"{cli.PROG}: interrupted\n".encode())
    assert took < 5


@pytest.mark.slow
@pytest.mark.skipif(os.cpu_count() == 1, reason="two worker processes")
def test_a_worker_killed_while_another_lives_changes_nothing(plan_file, tmp_path):
    """Through the CLI and its watched client: one of two workers (and its nanny) killed
    mid-study; Dask reruns its blocks on the other, and the JSON is the local run's."""
    cases = str(12 * 32_768)
    local = subprocess.run(
        [EXE, "dispersion", str(plan_file), "--cases", cases, "--json"],
        capture_output=True,
        timeout=300,
        check=True,
    ).stdout
    with (
        scheduler_process() as (_, address),
        worker_process(address),
        worker_process(address) as victim,
    ):
        argv = [EXE, "dispersion", str(plan_file), "--cases", cases, "--json"]
        proc = subprocess.Popen(
            [*argv, "--scheduler", address, "--scheduler-timeout", "5"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            start_new_session=True,
        )
        try:
            time.sleep(4)  # connected, blocks running on both workers
            assert proc.poll() is None, "the study ended before the worker could be killed"
            os.killpg(victim.pid, signal.SIGKILL)
            out, err, _ = ended(proc, 300)
        finally:
            reap(proc)
    assert proc.returncode == 0, err
    assert err == b""
    assert out == local
