"""The dispersion study on a real Dask LocalCluster: the same JSON as on one thread, the same
answer when a worker process is killed mid-study, and Ctrl-C of ``--scheduler local:2``.

A LocalCluster takes seconds to start on a busy machine, so one serves the module.
"""

from __future__ import annotations

import json
import logging
import os
import pty
import select
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from test_cli_signals import children, gone, reap

import solver
from solver import ARCSEC, DEG, cli
from solver.dispersion import to_json

distributed = pytest.importorskip("distributed")

EXE = str(Path(sys.executable).parent / "imu-solve")
PLAN = [
    [12.0, 8.0, 35.0],
    [261.56881710374796, -30.072238508681103, 237.36409668938506],
    [149.50142725602083, -56.018552721249236, 285.37301143218133],
]
PROBLEM = solver.DispersionProblem(np.array(PLAN) * DEG, noise=15 * ARCSEC, flex_sigma=0.01 * DEG)
CASES = 6 * 8192


@pytest.fixture
def blocks_of_8192(monkeypatch):
    monkeypatch.setattr(sys.modules["solver.dispersion"], "BLOCK", 8192)


DASK_DASHBOARD_PORT = 8787
"""Dask's default dashboard port: any Dask already running on the machine holds it."""


@pytest.fixture(scope="module", autouse=True)
def dashboard_port_taken() -> Iterator[None]:
    """Every test here runs with 8787 taken, as on a machine running another Dask: the
    clusters must bind no fixed port (no dashboard, ports chosen by the system)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        sock.bind(("", DASK_DASHBOARD_PORT))
        sock.listen()
    except OSError:  # something else holds it already: the same condition
        pass
    try:
        with socket.create_connection(("127.0.0.1", DASK_DASHBOARD_PORT), timeout=5):
            pass  # it is taken
        yield
    finally:
        sock.close()


@pytest.fixture(scope="module")
def client(dashboard_port_taken):
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            # None would still start the scheduler's HTTP server on 8787 (distributed's
            # default): port 0 on loopback lets the system choose a free one.
            dashboard_address="127.0.0.1:0",
            silence_logs=logging.CRITICAL,
        ) as cluster,
        distributed.Client(cluster) as c,
    ):
        yield c


@pytest.fixture(scope="module")
def on_one_thread():
    mp = pytest.MonkeyPatch()
    mp.setattr(sys.modules["solver.dispersion"], "BLOCK", 8192)
    try:
        with ThreadPoolExecutor(1) as ex:
            return json.dumps(to_json(solver.dispersion(PROBLEM, cases=CASES, seed=9, executor=ex)))
    finally:
        mp.undo()


@pytest.mark.slow
def test_the_cluster_binds_no_fixed_port(client):
    info = client.scheduler_info()
    ports = [int(info["address"].rsplit(":", 1)[1]), *info.get("services", {}).values()]
    ports += [int(a.rsplit(":", 1)[1]) for a in info["workers"]]
    assert info.get("services"), "the scheduler's HTTP server is not listed"
    assert DASK_DASHBOARD_PORT not in ports, ports


@pytest.mark.slow
def test_the_same_json_on_a_two_worker_cluster(client, on_one_thread, blocks_of_8192):
    out = solver.dispersion(PROBLEM, cases=CASES, seed=9, executor=client.get_executor())
    assert json.dumps(to_json(out)) == on_one_thread


@pytest.mark.slow
def test_a_killed_worker_has_its_blocks_rerun_and_the_answer_is_the_same(
    client, on_one_thread, blocks_of_8192
):
    pids = client.run(os.getpid)  # {worker address: pid}
    victim = next(iter(pids.values()))
    killed = threading.Event()

    def progress(done, total):
        if not killed.is_set():  # the first block is in: the others are running
            os.kill(victim, signal.SIGKILL)
            killed.set()

    out = solver.dispersion(
        PROBLEM,
        cases=CASES,
        seed=9,
        executor=client.get_executor(),
        in_flight=4,
        progress=progress,
    )
    assert killed.is_set()
    assert gone([victim], 10)
    assert json.dumps(to_json(out)) == on_one_thread


@pytest.mark.slow  # starts its own LocalCluster through the CLI: 10-15 s on two busy cores
@pytest.mark.skipif(os.cpu_count() == 1, reason="two worker processes")
def test_ctrl_c_ends_a_cluster_study_with_one_line_and_no_worker_left(tmp_path):
    plan = tmp_path / "plan.json"
    plan.write_text(json.dumps({"csm_gimbals_deg": PLAN}))
    lead, follow = pty.openpty()  # a terminal's stderr: the progress bar says it is running
    proc = subprocess.Popen(
        [EXE, "dispersion", str(plan), "--cases", "100000000", "--scheduler", "local:2"],
        stdout=subprocess.PIPE,
        stderr=follow,
        start_new_session=True,  # its own process group, as a terminal's job
    )
    os.close(follow)
    seen = b""
    try:
        end = time.monotonic() + 120
        while b" cases  " not in seen and time.monotonic() < end:
            if select.select([lead], [], [], 1.0)[0]:
                seen += os.read(lead, 4096)
        assert b" cases  " in seen, "the study never reported progress"
        workers = children(proc.pid)
        assert len(workers) >= 2
        started = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)  # a terminal's Ctrl-C: the whole group
        out, _ = proc.communicate(timeout=60)
        took = time.monotonic() - started
        while select.select([lead], [], [], 0.2)[0]:
            try:
                chunk = os.read(lead, 4096)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
    finally:
        reap(proc)
        os.close(lead)
    assert proc.returncode == cli.EXIT_INTERRUPTED
    assert out == b""
    lines = seen.decode().replace("\r\n", "\n").split("\n")
    assert lines[-2:] == ["imu-solve: interrupted", ""], lines[-3:]
    assert " cases  " in lines[-3] and len(lines) == 3  # the bar's line ended, then the one
    assert gone(workers, 10), "a worker outlived the study"
    print(f"Ctrl-C to exit: {took:.2f} s")
