""" "Open readings" bounded by what arrives, not by what the client declares (issue 30, item
4), over real loopback websockets: a lying upload is dropped at the limit and the tab told,
one upload per tab at a time, a file refused for its shape before anything is solved, and
one tab's burst of uploads does not hold up another tab's readout."""

from __future__ import annotations

import contextlib
import ctypes
import gc
import json
import time
import uuid as uuids
from pathlib import Path

import numpy as np
import pytest
from helpers.viser_client import Tab, wait_for

from explorer import viser_door
from explorer.scenario import readings
from explorer.server.app import App

GOOD = Path(__file__).resolve().parents[1] / "assets" / "examples" / "docked_lsq.json"
"""A least-squares readings file the explorer opens (five attitudes)."""


@pytest.fixture
def app():
    a = App("127.0.0.1", 0)
    yield a
    a.stop()


def session_of(app: App, known: set[int]):
    assert wait_for(lambda: set(app.sessions) - known), "the tab never got a session"
    session = app.sessions[max(set(app.sessions) - known)]
    assert session.wait_idle()
    return session


def rss_mb() -> float:
    """This process's resident memory, after the garbage is collected and glibc hands its
    free pages back (the test's own client packed the 8 MiB parts in this process too, and
    other tests' threads leave arenas that would otherwise keep freed memory resident)."""
    gc.collect()
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    raise AssertionError("no VmRSS")


def start(tab: Tab, button: str, transfer: str, name: str, size: int, parts: int) -> None:
    tab.send(
        {
            "type": "FileTransferStartUpload",
            "source_component_uuid": button,
            "transfer_uuid": transfer,
            "filename": name,
            "mime_type": "application/json",
            "part_count": parts,
            "size_bytes": size,
        }
    )


def part(tab: Tab, button: str, transfer: str, index: int, content: bytes) -> None:
    tab.send(
        {
            "type": "FileTransferPart",
            "source_component_uuid": button,
            "transfer_uuid": transfer,
            "part_index": index,
            "content": content,
        }
    )


def buffered(session) -> int:
    return sum(
        len(p) for state in viser_door.upload_states(session.gui) for p in state["parts"].values()
    )


def note(session) -> str:
    return session.panel.readings.open_text.content


@pytest.mark.slow  # sends 128 MiB
def test_a_lying_upload_is_dropped_by_the_bytes_that_arrive(app):
    tab = Tab(app.port)
    s = session_of(app, set())
    button = viser_door.uuid(s.panel.readings.open_button)
    before = rss_mb()
    # The upload: 100 bytes declared in 10**9 parts, then 8 MiB parts. No file has
    # more parts than bytes: refused at its start, and its parts dropped unbuffered.
    start(tab, button, "liar-1", "liar.json", 100, 10**9)
    for i in range(8):
        part(tab, button, "liar-1", i, bytes([i]) * (8 << 20))
    assert wait_for(lambda: "do not hold the size it declared" in note(s)), note(s)
    # 100 bytes in 100 parts declared, 8 MiB parts sent: dropped at the first, and told.
    start(tab, button, "liar-2", "liar2.json", 100, 100)
    for i in range(8):
        part(tab, button, "liar-2", i, bytes([i]) * (8 << 20))
    # A start declaring 1 KiB whose parts pass 64 KiB: dropped when the bytes do.
    start(tab, button, "liar-3", "liar3.json", 1024, 1024)
    for i in range(1000):
        part(tab, button, "liar-3", i, b"x" * 100)
    tab.set_value(viser_door.uuid(s.controls.handles["docking_index"]), 1.5)
    assert wait_for(lambda: s.params().docking_index == 1.5)  # every message was read
    assert "do not hold the size it declared" in note(s), note(s)
    assert buffered(s) == 0 and app.uploads.in_flight() == 0
    assert rss_mb() - before < 64, (before, rss_mb())  # 128 MiB sent, none of it held
    # A real file still opens afterwards, in two honest parts.
    data = GOOD.read_bytes()
    half = len(data) // 2
    start(tab, button, "honest", "mine.json", len(data), 2)
    part(tab, button, "honest", 0, data[:half])
    part(tab, button, "honest", 1, data[half:])
    assert wait_for(lambda: "Opened `mine.json`" in note(s)), note(s)
    assert s.last_error is None
    tab.close()


def test_parts_that_overshoot_the_size_declared_are_dropped_and_the_tab_told(app):
    tab = Tab(app.port)
    s = session_of(app, set())
    button = viser_door.uuid(s.panel.readings.open_button)
    # viser assembled these and dropped them with a UserWarning in the log (an error
    # here: pytest turns warnings into errors), and no word to the tab.
    start(tab, button, "short", "short.json", 10, 2)
    part(tab, button, "short", 0, b"12345")
    part(tab, button, "short", 1, b"123456")
    assert wait_for(lambda: "do not hold the size it declared" in note(s)), note(s)
    start(tab, button, "big", "big.json", 10**6, 1)
    assert wait_for(lambda: "larger than the input limit" in note(s)), note(s)
    assert buffered(s) == 0 and app.uploads.in_flight() == 0
    tab.close()


def test_one_upload_per_tab_at_a_time(app):
    tab = Tab(app.port)
    s = session_of(app, set())
    button = viser_door.uuid(s.panel.readings.open_button)
    data = GOOD.read_bytes()
    start(tab, button, "first", "first.json", len(data), 2)
    part(tab, button, "first", 0, data[:10])
    start(tab, button, "second", "second.json", len(data), 1)  # while the first arrives
    assert wait_for(lambda: "still opening the file before it" in note(s)), note(s)
    part(tab, button, "second", 0, data)  # dropped: its start was
    part(tab, button, "first", 1, data[10:])
    assert wait_for(lambda: "Opened `first.json`" in note(s)), note(s)
    assert buffered(s) == 0 and app.uploads.in_flight() == 0
    tab.close()


def readings_file(attitudes: int) -> str:
    """A least-squares readings file: ``attitudes`` CSM and LM gimbal triads."""
    rng = np.random.default_rng(30)
    rows = rng.uniform(5, 80, (attitudes, 6)).round(1)
    return json.dumps(
        {
            "mode": "lsq",
            "csm_gimbals_deg": rows[:, :3].tolist(),
            "lm_gimbals_deg": rows[:, 3:].tolist(),
        },
        separators=(",", ":"),
    )


def test_a_file_over_the_attitude_limit_is_refused_from_its_shape(monkeypatch):
    """A least-squares file of 1,800 attitudes (under 64 KiB) is refused before it is read:
    nothing of the solver runs."""
    data = readings_file(1800).encode()
    assert len(data) <= readings.MAX_BYTES

    def read_docked(doc):
        raise AssertionError("the readings were read and solved before being refused")

    monkeypatch.setattr(readings, "read_docked", read_docked)
    with pytest.raises(readings.ReadingsError, match="these readings have 1800"):
        readings.load("many.json", data)


@pytest.mark.slow  # 40 uploads and a second tab's readouts
def test_a_burst_of_uploads_does_not_hold_up_another_tabs_readout(app):
    tab1 = Tab(app.port)
    s1 = session_of(app, set())
    tab2 = Tab(app.port)
    s2 = session_of(app, {id_ for id_, s in app.sessions.items() if s is s1})
    assert s1 is not s2
    button = viser_door.uuid(s1.panel.readings.open_button)
    slider = viser_door.uuid(s2.controls.handles["iga1"])
    data = readings_file(1800).encode()
    before = rss_mb()

    def readout_seconds(value: float) -> float:
        t0 = time.monotonic()
        old = s2.panel.readout.content
        tab2.set_value(slider, value)
        assert wait_for(lambda: s2.params().value("iga1") == value)
        assert wait_for(lambda: s2.panel.readout.content != old)
        return time.monotonic() - t0

    idle = readout_seconds(21.0)
    for i in range(40):  # in well under a second, as the tab did
        transfer = str(uuids.uuid4())
        start(tab1, button, transfer, f"burst-{i}.json", len(data), 1)
        part(tab1, button, transfer, 0, data)
    busy = [readout_seconds(22.0 + k) for k in range(5)]
    print(f"second tab's readout: idle {idle:.2f} s, during the burst {max(busy):.2f} s")
    assert max(busy) < 2.0, (idle, busy)
    assert wait_for(lambda: "these readings have 1800" in note(s1) or "still opening" in note(s1))
    assert s1.last_error is None and s2.last_error is None
    tab1.close()
    tab2.close()
    assert wait_for(lambda: not app.sessions)
    assert app.uploads.in_flight() == 0
    assert wait_for(lambda: rss_mb() - before < 50, timeout=10), (before, rss_mb())
