"""The explorer against hostile and careless clients, over real loopback websockets: no
session outlives its tab, foreign pages cannot open a websocket, echoed values are clipped,
and uploads aimed at controls that are not uploads are dropped."""

from __future__ import annotations

import base64
import logging
import os
import socket
import threading

import msgpack
import pytest
import viser
from helpers.viser_client import CAMERA, Tab, wait_for
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from explorer import viser_door
from explorer.scenario.params import METHODS
from explorer.server.app import App
from explorer.text.words import ECHO_CHARS, clip

POOL_THREADS = 32
"""viser's callback pool (ThreadPoolExecutor(max_workers=32)): it grows on demand and stays."""


@pytest.fixture
def app():
    a = App("127.0.0.1", 0)
    yield a
    a.stop()


def session_of(app: App, tab: Tab):
    assert wait_for(lambda: len(app.sessions) > 0)
    session = app.sessions[max(app.sessions)]
    assert session.wait_idle()
    return session


def uuid(session, key: str) -> str:
    return viser_door.uuid(session.controls.handles[key])


def session_threads() -> int:
    return sum(t.name == "explorer-session" for t in threading.enumerate())


# Production does not turn viser's "queued on a closed connection" warning into an error (it
# is silenced in main); here it would abort the build of a tab that left and hide the leak.
@pytest.mark.slow  # 100 tabs: about 15 s
@pytest.mark.filterwarnings("ignore:Queued a:UserWarning")
def test_no_session_outlives_its_tab(app):
    """100 tabs connect, send their first camera message and close, one right after the other:
    whatever the order in which viser runs the connect and disconnect callbacks, every session
    and its worker goes (all 100 leaked: each tab closed while its GUI was being built)."""
    sessions, total = session_threads(), threading.active_count()
    camera = msgpack.packb(CAMERA, use_bin_type=True)

    for _ in range(100):
        with connect(
            f"ws://127.0.0.1:{app.port}",
            subprotocols=[f"viser-v{viser.__version__}"],  # type: ignore[list-item]
            origin=f"http://127.0.0.1:{app.port}",  # type: ignore[arg-type]
            open_timeout=30,
            ping_interval=None,
        ) as ws:
            ws.send(camera)
    gone = wait_for(lambda: not app.sessions and session_threads() == sessions, timeout=60)
    assert gone, f"{len(app.sessions)} sessions and {session_threads() - sessions} workers left"
    assert wait_for(lambda: threading.active_count() <= total + POOL_THREADS, timeout=20)
    # The server still serves a new tab.
    tab = Tab(app.port)
    assert "Torquing angles" in session_of(app, tab).panel.readout.content
    tab.close()
    assert wait_for(lambda: not app.sessions and session_threads() == sessions)


def handshake(port: int, host: str | None, origin: str | None, extra: tuple[str, ...] = ()) -> int:
    """The HTTP status a websocket handshake with these Host and Origin headers gets
    (``extra`` header lines are added after them)."""
    lines = [
        "GET / HTTP/1.1",
        *([f"Host: {host}"] if host is not None else []),
        *extra,
        "Upgrade: websocket",
        "Connection: Upgrade",
        f"Sec-WebSocket-Key: {base64.b64encode(os.urandom(16)).decode()}",
        "Sec-WebSocket-Version: 13",
        f"Sec-WebSocket-Protocol: viser-v{viser.__version__}",
        *([f"Origin: {origin}"] if origin is not None else []),
    ]
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
        status = sock.makefile("rb").readline().decode()
    return int(status.split()[1])


def test_own_origins_are_accepted_and_foreign_ones_refused(app):
    port = app.port
    me = socket.gethostname()
    accepted = [
        (f"127.0.0.1:{port}", f"http://127.0.0.1:{port}"),
        (f"localhost:{port}", f"http://localhost:{port}"),
        (f"[::1]:{port}", f"http://[::1]:{port}"),
        (f"{me}:{port}", f"http://{me}:{port}"),  # classroom: the machine's name ...
        (f"192.0.2.7:{port}", f"http://192.0.2.7:{port}"),  # ... or any of its addresses
        (f"127.0.0.1:{port}", None),  # not a browser: no Origin to check
    ]
    refused = [
        (f"127.0.0.1:{port}", "http://evil.example"),
        (f"127.0.0.1:{port}", "null"),
        (f"127.0.0.1:{port}", f"http://127.0.0.1:{port + 1}"),  # another local server's page
        (f"127.0.0.1:{port}", f"http://localhost:{port}"),
        (f"127.0.0.1:{port}", f"file://127.0.0.1:{port}"),
        (f"evil.example:{port}", f"http://evil.example:{port}"),  # DNS rebinding
        (None, f"http://127.0.0.1:{port}"),
    ]
    for host, origin in accepted:
        assert handshake(port, host, origin) == 101, (host, origin)
    for host, origin in refused:
        assert handshake(port, host, origin) == 403, (host, origin)
    # A refused page never gets a session; an accepted one does.
    with pytest.raises(InvalidStatus) as refusal:
        Tab(port, origin="http://evil.example")
    assert refusal.value.response.status_code == 403
    tab = Tab(port)
    assert "Torquing angles" in session_of(app, tab).panel.readout.content
    assert len(app.sessions) == 1
    tab.close()


def test_duplicate_host_or_origin_headers_are_refused_with_403(app):
    port = app.port
    host, origin = f"127.0.0.1:{port}", f"http://127.0.0.1:{port}"
    assert handshake(port, host, origin) == 101  # the same request with one of each opens
    for extra in (
        (f"Origin: {origin}",),  # the same Origin twice
        ("Origin: http://evil.example",),
        (f"Host: {host}",),
        ("Host: evil.example",),
    ):
        assert handshake(port, host, origin, extra) == 403, extra
    assert not app.sessions


def test_the_server_log_is_bounded_per_message(app, caplog):
    """Hostile 10 MB values made viser log tracebacks quoting them whole (73 MB of log from
    six messages); each record is now at most LOG_LINES lines of LOG_LINE_CHARS characters."""
    from explorer.server.hardening import LOG_LINE_CHARS, LOG_LINES

    big = "Q" * 10_000_000
    tab = Tab(app.port)
    s = session_of(app, tab)
    with caplog.at_level(logging.INFO):
        # An unknown property (an AssertionError in viser's handler), then an unknown
        # message type (a KeyError quoting the type, and the connection closes).
        tab.send({"type": "GuiUpdateMessage", "uuid": uuid(s, "method"), "updates": {big: 1}})
        tab.send({"type": big})
        assert wait_for(lambda: tab.closed)
        assert wait_for(lambda: "connection handler failed" in caplog.text)
    assert "QQQQQ" in caplog.text  # the value's start is shown ...
    for record in caplog.records:
        lines = record.getMessage().splitlines()
        assert len(lines) <= LOG_LINES + 1
        for line in lines:  # ... and no line holds more than LOG_LINE_CHARS of it
            assert "Q" * (LOG_LINE_CHARS + 1) not in line, len(line)
    assert len(caplog.text) < 100_000


def test_clip():
    assert clip("Mode 9") == "`'Mode 9'`"
    assert clip(1e9) == "`1000000000.0`"
    long = clip("x" * 10_000_000)
    assert long == "`'" + "x" * ECHO_CHARS + "…'` (10000000 characters)"
    assert clip("\x1b[31m\n\u202e") == r"`'\x1b[31m\n\u202e'`"
    escaped = clip("\x00" * 100)
    assert "\x00" not in escaped and len(escaped) < ECHO_CHARS + 30
    assert clip(10**5000) == "`<int>`"
    # A value is shown as code, never rendered: a backtick inside cannot close the span.
    assert clip("![x](http://evil.example/t.png)") == "`'![x](http://evil.example/t.png)'`"
    assert clip("a`b``c") == "``` 'a`b``c' ```"


def test_echoed_values_are_clipped(app):
    tab = Tab(app.port)
    s = session_of(app, tab)
    before = len(s.panel.readout.content)
    # One at a time: a callback reads the control's latest value, not the one it was sent.
    for value, echo in (
        ("M" * 10_000_000, "refused `'" + "M" * ECHO_CHARS + "…'` (10000000 characters)"),
        ("\x1b]0;owned\x07\r\n- injected", r"refused `'\x1b]0;owned\x07\r\n- injected'`"),
        ("![x](http://evil.example/t.png)", "refused `'![x](http://evil.example/t.png)'`"),
    ):
        tab.set_value(uuid(s, "method"), value)
        assert wait_for(lambda echo=echo: echo in s.panel.readout.content), s.panel.readout.content[
            -300:
        ]
    assert s.wait_idle()
    text = s.panel.readout.content
    assert "\x1b" not in text and "\x07" not in text and "\r" not in text
    assert len(text) < before + 500
    assert s.params().method == METHODS[0]
    tab.close()


def upload(tab: Tab, target: str, transfer: str, parts: int, part_bytes: int, send: int) -> None:
    tab.send(
        {
            "type": "FileTransferStartUpload",
            "source_component_uuid": target,
            "transfer_uuid": transfer,
            "filename": "big.bin",
            "mime_type": "application/octet-stream",
            "part_count": parts,
            "size_bytes": parts * part_bytes,
        }
    )
    for i in range(send):
        tab.send(
            {
                "type": "FileTransferPart",
                "source_component_uuid": target,
                "transfer_uuid": transfer,
                "part_index": i,
                "content": bytes([i % 256]) * part_bytes,
            }
        )


def buffered(*guis) -> int:
    return sum(
        len(part)
        for gui in guis
        for state in viser_door.upload_states(gui)
        for part in state["parts"].values()
    )


def test_uploads_aimed_at_other_controls_are_dropped(app):
    # A real upload button (on the shared GUI) still receives its file.
    got: list[bytes] = []
    button = app.server.gui.add_upload_button("Upload")
    button.on_upload(lambda _event: got.append(button.value.content))
    tab = Tab(app.port)
    s = session_of(app, tab)
    # 20 of the 21 parts a slider "upload" promises: viser kept them all, waiting.
    upload(tab, uuid(s, "iga1"), "to-a-slider", parts=21, part_bytes=1 << 20, send=20)
    upload(tab, viser_door.uuid(button), "to-the-button", parts=3, part_bytes=1000, send=3)
    tab.set_value(uuid(s, "docking_index"), 1.5)
    assert wait_for(lambda: s.params().docking_index == 1.5)
    assert wait_for(lambda: len(got) == 1)
    assert got[0] == b"\x00" * 1000 + b"\x01" * 1000 + b"\x02" * 1000
    assert buffered(s.gui, app.server.gui) == 0
    assert s.params().value("iga1") == 20.0 and s.last_error is None
    tab.close()


def test_a_tab_cannot_publish_the_server(app):
    # Checked first, so that a failure never sends anything beyond loopback.
    assert not viser_door.answers_share_requests(app.server)
    tab = Tab(app.port)
    s = session_of(app, tab)
    tab.send({"type": "ShareUrlRequest"})
    tab.set_value(uuid(s, "docking_index"), 1.5)
    assert wait_for(lambda: s.params().docking_index == 1.5)
    assert not viser_door.share_relay_open(app.server)
    tab.close()
