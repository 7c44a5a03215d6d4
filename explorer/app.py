"""The explorer's server (``imu-explorer``, see :mod:`explorer.cli`).

Every tab gets its own :class:`~explorer.session.Session` (its own GUI, scene
and scenario), built when it connects and dropped when it leaves.

The server is hardened against the browser it serves and the pages the user
visits (see docs/explorer.md, "Security"): a websocket handshake from a foreign
page is refused, uploads aimed at controls that are not upload buttons are
dropped, and no session outlives its connection.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import http
import ipaddress
import logging
import socket
import threading
import traceback
from collections.abc import Callable, Iterator, Sequence
from typing import Any
from urllib.parse import urlsplit

import viser
import websockets.asyncio.server
from viser import _messages
from websockets.asyncio.server import ServerConnection
from websockets.http11 import Request

from . import accuracy_map, hosts, links, model, page, readings, readout
from .presets import DEFAULT, Preset
from .session import Session

log = logging.getLogger(__name__)  # imu-explorer -v: what is refused, bound and dropped

DEFAULT_PORT = hosts.DEFAULT_PORT

_SERVE_PATCH = threading.Lock()
"""Held while viser starts its websocket server with the handshake guard patched in."""


def served_names(host: str) -> frozenset[str]:
    """The host names (lower case) a browser may use to reach an explorer bound to ``host``.

    Besides these, any IP address literal is accepted as a Host: a page cannot
    rebind an address literal to itself, only a name it controls.
    """
    names = {"localhost", host.lower().strip("[]"), socket.gethostname().lower()}
    with contextlib.suppress(OSError):
        names.add(socket.getfqdn().lower())
    return frozenset(names)


def _host_and_port(netloc: str, default_port: int) -> tuple[str, int] | None:
    try:
        parts = urlsplit("//" + netloc)
        name, port = parts.hostname, parts.port
    except ValueError:
        return None
    if not name or parts.username is not None or parts.path:
        return None
    return name, default_port if port is None else port


def handshake_refusal(request: Request, names: frozenset[str]) -> str | None:
    """Why a websocket handshake must be refused, or None to accept it.

    The Host header must name this machine (one of ``names``, or an IP address
    literal, which defeats DNS rebinding), and a browser's Origin must be that
    same host and port: a page the user opened elsewhere (``http://evil.example``,
    a sandboxed ``null``) cannot drive the explorer.  A client that sends no
    Origin is not a browser and could send any Origin it liked, so it is not
    refused for that.
    """
    # Two of either would be a proxy's or an attacker's doing, and which one counts is
    # anyone's guess (``headers.get`` raised on them: an HTTP 500, not a refusal).
    for header in ("Host", "Origin"):
        if len(request.headers.get_all(header)) > 1:
            return f"more than one {header} header"
    host = request.headers.get("Host")
    origin = request.headers.get("Origin")
    if origin is None:
        scheme = "http"
    else:
        try:
            parts = urlsplit(origin)
        except ValueError:
            return "the Origin is not a URL"
        scheme = parts.scheme.lower()
        if scheme not in ("http", "https"):
            return "the Origin is not an http page of this server"
    default = 443 if scheme == "https" else 80
    served = _host_and_port(host or "", default)
    if served is None:
        return "no valid Host header"
    name = served[0]
    try:
        ipaddress.ip_address(name)
    except ValueError:
        if name not in names:
            return "the Host is not a name of this server"
    if origin is not None and _host_and_port(parts.netloc, default) != served:
        return "the Origin is not this server"
    return None


@contextlib.contextmanager
def _guarded_handshakes(names: frozenset[str], installed: list[bool]) -> Iterator[None]:
    """While viser starts its server, wrap the ``process_request`` it gives websockets.

    viser 1.1 has no hook for the handshake, and builds its websockets server
    in its constructor; this is the one place to put a check before a
    connection opens (an HTTP 403, as RFC 6455 section 10.2 asks).  ``installed``
    records that the patch was used, so that a viser that starts its server
    some other way fails loudly instead of running unguarded.
    """
    real = websockets.asyncio.server.serve

    def serve(*args: Any, process_request: Any = None, **kwargs: Any) -> Any:
        def guarded(connection: ServerConnection, request: Request) -> Any:
            if "Upgrade" in request.headers:  # a websocket, however spelled; pages pass
                refusal = handshake_refusal(request, names)
                if refusal is not None:
                    log.info("refused a websocket from %s: %s", connection.remote_address, refusal)
                    return connection.respond(http.HTTPStatus.FORBIDDEN, f"Refused: {refusal}.\n")
            elif links.is_link(request.path):  # a link to a preset: viser's page, as at /
                request = dataclasses.replace(request, path="/")
            return None if process_request is None else process_request(connection, request)

        installed.append(True)
        return real(*args, process_request=guarded, **kwargs)

    with _SERVE_PATCH:
        websockets.asyncio.server.serve = serve  # type: ignore[assignment,misc]
        try:
            yield
        finally:
            websockets.asyncio.server.serve = real  # type: ignore[misc]


UploadRefused = Callable[[int, str, int], None]
"""Told (client id, file name, size) of an upload refused for its size."""


def _start_upload(
    gui: viser.GuiApi,
    start: Callable[..., Any],
    too_large: UploadRefused | None,
    client_id: int,
    message: Any,
) -> Any:
    handle = gui._gui_input_handle_from_uuid.get(message.source_component_uuid)
    if not isinstance(handle, viser.GuiUploadButtonHandle):
        return None  # aimed at a slider or a dropdown: dropped before a byte is buffered
    size = message.size_bytes
    if not isinstance(size, int) or not 0 <= size <= readings.MAX_BYTES:
        if too_large is not None:
            too_large(client_id, str(message.filename)[:200], size if isinstance(size, int) else -1)
        return None  # larger than any readings file: not buffered either
    return start(client_id, message)


def refuse_stray_uploads(interface: Any, too_large: UploadRefused | None = None) -> int:
    """Let only uploads aimed at an upload button through ``interface``'s handlers.

    viser buffers the parts of an upload aimed at any input control (a slider
    took 240 MB); the parts of a transfer whose start was dropped are dropped
    too.  Returns how many handlers were guarded.
    """
    handlers = interface._incoming_handlers.get(_messages.FileTransferStartUpload, [])
    guarded = 0
    for i, cb in enumerate(handlers):
        gui = getattr(cb, "__self__", None)
        if isinstance(gui, viser.GuiApi):
            handlers[i] = functools.partial(_start_upload, gui, cb, too_large)
            guarded += 1
    return guarded


LOG_LINE_CHARS = 200
"""Longest line of the server's log: a client's value (a 10 MB string quoted in a
KeyError's traceback) is cut to this."""
LOG_LINES = 60
"""Most lines of one log record (a traceback keeps its first and last lines)."""
LOGGERS = ("asyncio", "websockets", "websockets.server", "websockets.asyncio.server", "viser")
"""The loggers that viser's server writes through (a filter acts on its own logger's records)."""


def _bounded_line(line: str) -> str:
    if len(line) <= LOG_LINE_CHARS:
        return line
    return f"{line[:LOG_LINE_CHARS]}... ({len(line)} characters)"


class BoundedLog(logging.Filter):
    """Rewrites each record into its bounded text: at most :data:`LOG_LINES` lines of at
    most :data:`LOG_LINE_CHARS` characters, the traceback included (six hostile 10 MB
    messages wrote 73 MB of log quoting them)."""

    def filter(self, record: logging.LogRecord) -> bool:
        try:
            text = record.getMessage()
        except Exception:  # a malformed record: keep what can be shown of it
            text = str(record.msg)
        if record.exc_info:
            text += "\n" + "".join(traceback.format_exception(*record.exc_info)).rstrip()
        elif record.exc_text:
            text += "\n" + record.exc_text
        lines = [_bounded_line(line) for line in text.splitlines()]
        if len(lines) > LOG_LINES:
            half = LOG_LINES // 2
            lines = [*lines[:half], f"... ({len(lines) - 2 * half} lines)", *lines[-half:]]
        record.msg, record.args = "\n".join(lines), None
        record.exc_info, record.exc_text, record.stack_info = None, None, None
        return True


_BOUNDED = BoundedLog()


def bound_server_logs() -> None:
    """Put :class:`BoundedLog` on every logger the server writes through (once)."""
    for name in LOGGERS:
        logger = logging.getLogger(name)
        if _BOUNDED not in logger.filters:
            logger.addFilter(_BOUNDED)


class App:
    """The server and its sessions, one per connected tab."""

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = DEFAULT_PORT,
        *,
        dev: bool = False,
        preset: Preset = DEFAULT,
        opened: model.FlownCase | None = None,
        present: bool = False,
    ) -> None:
        self.present = present
        """Every new tab opens in the presenter view (``--present``)."""
        self.opened = opened
        """Readings every new tab shows (``imu-explorer FILE.json``)."""
        self.preset = preset
        """What a tab opened at ``/`` starts on (``--preset``); a link names its own."""
        self.dev = dev
        """Keep viser's developer settings (its scene tree) in the page (``--dev``)."""
        # Resolved and probed here: viser would try a thousand ports and then wait forever.
        bound_server_logs()
        self.bind = hosts.resolve(host)
        self.requested_port = port
        port = hosts.free_port(self.bind, port)
        host = self.bind.host
        self.catalog = model.load_catalog()
        self.sessions: dict[int, Session] = {}
        self._live: set[int] = set()
        """Ids of the open websocket connections (kept on viser's event loop)."""
        self._requests: dict[int, tuple[str, str | None]] = {}
        """Each open connection's websocket path and Host header (the link it came by)."""
        self._lock = threading.Lock()
        installed: list[bool] = []
        # The page's title is the app's name; every handshake is checked for its origin.
        with page.titled(readout.APP_NAME), _guarded_handshakes(served_names(host), installed):
            self.server = viser.ViserServer(
                host=host, port=port, label=readout.APP_NAME, verbose=False
            )
        ws = self.server._websock_server
        if not installed or not refuse_stray_uploads(ws, self._too_large):
            self.server.stop()
            raise RuntimeError("this viser cannot be guarded (handshake or uploads); pin viser 1.1")
        # Any tab could send viser's "share" request, which publishes the server on the
        # internet through viser's relay; only the person who started the server decides that.
        ws.unregister_handler(_messages.ShareUrlRequest)
        # viser's own connect and disconnect callbacks run on its thread pool in no fixed
        # order, and a tab that closes early can even be "connected" after it left.  The
        # websocket server's own callbacks run on the event loop, in order, for every
        # connection: they say which tabs are really there.
        ws.on_client_connect(self._opened)
        ws.on_client_disconnect(self._closed)
        # viser's share button offers a public relay link to this server: never shown.
        self.server.gui.configure_theme(
            control_width="large", dark_mode=False, show_share_button=False
        )
        self.server.on_client_connect(self._connect)
        # The accuracy maps take a second to compute: do it now, not in the first tab.
        threading.Thread(target=self._warm, name="accuracy-maps", daemon=True).start()

    @staticmethod
    def _warm() -> None:
        for mode in (1, 2):
            accuracy_map.base_image(mode)

    async def _opened(self, conn: Any) -> None:
        # Runs after viser built the client's GUI API and before any message is read.
        refuse_stray_uploads(conn, self._too_large)
        ws = self.server._websock_server._live_connections.get(conn.client_id)
        request = getattr(ws, "request", None)
        path = getattr(request, "path", "/") or "/"
        host = None if request is None else request.headers.get("Host")
        with self._lock:
            self._live.add(conn.client_id)
            self._requests[conn.client_id] = (path, host)
        log.debug("tab %d opened %s (Host %s)", conn.client_id, path, host)

    def _too_large(self, client_id: int, name: str, size: int) -> None:
        log.info("tab %d: refused an upload of %d bytes (%r)", client_id, size, name)
        with self._lock:
            session = self.sessions.get(client_id)
        if session is not None:
            session.refuse_upload(name, size)

    async def _closed(self, conn: Any) -> None:
        with self._lock:
            self._live.discard(conn.client_id)
            self._requests.pop(conn.client_id, None)
            session = self.sessions.pop(conn.client_id, None)
        if session is not None:
            session.close()
        log.info(
            "tab %d left: its session %s", conn.client_id, "closed" if session else "never built"
        )

    def _connect(self, client: viser.ClientHandle) -> None:
        cid = client.client_id
        with self._lock:
            if cid not in self._live:
                return  # the tab left before its turn came
            path, host = self._requests.get(cid, ("/", None))
        session: Session | None = None
        try:
            session = Session(
                client.gui,
                client.scene,
                client=client,
                catalog=self.catalog,
                dev=self.dev,
                opening=links.opening(path, self.preset),
                base_url=links.base_url(host),
                opened=self.opened,
                present=self.present,
            )
            session.reset_camera()
        except Exception:
            # A tab that leaves mid-build can make viser's queueing complain; that is
            # expected.  A failure for a tab that is still there is a real error.
            if session is not None:
                session.close()
            with self._lock:
                if cid not in self._live:
                    return
            raise
        with self._lock:
            live = cid in self._live
            if live:
                self.sessions[cid] = session
        if not live:
            session.close()  # it left while its GUI was being built

    @property
    def port(self) -> int:
        return self.server.get_port()

    def url(self) -> str:
        """The address to open (this machine's name when every interface is served)."""
        return self.bind.url(self.port)

    def stop(self) -> None:
        for session in list(self.sessions.values()):
            session.close()
        self.server.stop()


def main(argv: Sequence[str] | None = None) -> int:
    """``imu-explorer`` through this module, as a console script installed before the
    command line moved to :mod:`explorer.cli` still calls it (until ``uv sync``)."""
    from .cli import main as cli_main

    return cli_main(argv)
