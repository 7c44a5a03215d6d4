"""The one door to viser's (and websockets') internals: every private name the explorer
uses, here and nowhere else (``tests/test_layers.py`` holds that, tests and benchmarks
included).

viser 1.1 has no public hook for what the explorer needs here: a fast pose setter, a
widget's element id, running a script in a tab, serving a titled page, a check of each
websocket handshake and an answer to a request it cannot parse, a guard on uploads that
counts what arrives, the websocket connection behind a tab, and turning off the share
relay.  Each is one function or class below, written against viser 1.1.1; importing
this module checks the versions first and fails with a clear message on any other, so the
day viser moves, this file says what to look at.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import functools
import http
import logging
import re
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import viser
import websockets
import websockets.asyncio.server
import websockets.exceptions
from viser import _messages, infra
from websockets.asyncio.server import ServerConnection
from websockets.exceptions import InvalidMessage
from websockets.http11 import Request
from websockets.protocol import Protocol, State
from websockets.server import ServerProtocol

log = logging.getLogger(__name__)  # imu-explorer -v: the handshakes refused

FloatArray = npt.NDArray[np.float64]

VISER = ((1, 1, 1), (1, 2, 0))
"""The viser versions this door was written for: at least the first, below the second."""
WEBSOCKETS = (13, 0)
"""The least websockets with ``websockets.asyncio.server.serve`` (viser's own server)."""


def _version(text: str) -> tuple[int, ...]:
    return tuple(int(part) for part in re.findall(r"\d+", text)[:3])


def check_versions(viser_version: str, websockets_version: str) -> None:
    """ImportError, saying what to do, unless the versions are those this door knows."""
    low, high = VISER
    v = _version(viser_version)
    if not low <= v < high:
        raise ImportError(
            f"the explorer needs viser >= {'.'.join(map(str, low))} and < "
            f"{'.'.join(map(str, high))}, found {viser_version}: explorer/viser_door.py uses "
            "its private names (pin viser, or bring that file up to this viser)"
        )
    if _version(websockets_version)[:2] < WEBSOCKETS:
        raise ImportError(
            f"the explorer needs websockets >= {'.'.join(map(str, WEBSOCKETS))}, found "
            f"{websockets_version}: explorer/viser_door.py guards its handshakes"
        )
    for owner, name in (
        (_messages, "RunJavascriptMessage"),
        (_messages, "SetOrientationMessage"),
        (_messages, "SetPositionMessage"),
        (_messages, "FileTransferStartUpload"),
        (_messages, "ShareUrlRequest"),
        (infra, "WebsockServer"),
        (websockets.asyncio.server, "serve"),
    ):
        if not hasattr(owner, name):
            raise ImportError(
                f"viser {viser_version} has no {owner.__name__}.{name}, which "
                "explorer/viser_door.py uses"
            )


check_versions(viser.__version__, websockets.__version__)


# The scene: poses and element ids ---------------------------------------------------------


def _allclose(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    """``np.allclose(a, b)`` (rtol 1e-5, atol 1e-8, NaN never close) in plain floats."""
    return all(abs(x - y) <= 1e-8 + 1e-5 * abs(y) for x, y in zip(a, b, strict=True))


class Poser:
    """Sets a node's pose only when it changed, as viser's own setter decides, but without
    its per-call numpy: the scene sets a dozen poses per update, and viser's setter (a cast,
    ``np.allclose``, a copy) costs three times the message itself (viser 1.1)."""

    def __init__(self, node: Any) -> None:
        self.node = node
        self._impl = node._impl

    def _set(self, current: FloatArray, value: tuple[float, ...], message: Any) -> None:
        # What viser's _set_pose_vector does for a tuple of floats: skip a value allclose to
        # the node's, else store it and queue the message through the node's scene.
        if _allclose(value, tuple(current.tolist())):
            return
        current[:] = value
        self._impl.api._queue_scene_message(message(self._impl.name, value))

    def wxyz(self, q: tuple[float, float, float, float]) -> None:
        self._set(self._impl.wxyz, q, _messages.SetOrientationMessage)

    def position(self, p: FloatArray) -> None:
        self._set(self._impl.position, tuple(p.tolist()), _messages.SetPositionMessage)


@contextlib.contextmanager
def scene_messages(scene: viser.SceneApi) -> Iterator[list[Any]]:
    """While open, every message ``scene`` queues is also appended to the list it yields
    (the tests hold :class:`Poser` to viser's own setters with it)."""
    seen: list[Any] = []
    original = scene._queue_scene_message

    def spy(message: Any) -> None:
        seen.append(message)
        original(message)

    scene._queue_scene_message = spy  # type: ignore[method-assign]
    try:
        yield seen
    finally:
        scene._queue_scene_message = original  # type: ignore[method-assign]


def uuid(handle: Any) -> str:
    """The page element id of a GUI widget (what a browser test or the page script finds)."""
    return str(handle._impl.uuid)


def run_javascript(gui: viser.GuiApi, source: str) -> None:
    """Run ``source`` in the tab of ``gui`` (viser's own way of loading plotly.js)."""
    gui._websock_interface.queue_message(_messages.RunJavascriptMessage(source=source))


# The page -----------------------------------------------------------------------------------


def _parse(protocol: ServerProtocol, status: Callable[[Exception], int]) -> Any:
    """websockets 16's ``ServerProtocol.parse``, but a request it cannot parse (a HEAD, a
    POST, a 10 MB header, garbage) is answered with the HTTP status ``status`` gives it;
    websockets closed the connection with no answer at all."""
    if protocol.state is State.CONNECTING:
        try:
            request = yield from Request.parse(protocol.reader.read_line)
        except Exception as exc:
            code = status(exc)
            response = protocol.reject(code, f"{http.HTTPStatus(code).phrase}.\n")
            protocol.send_response(response)  # sends it, then EOF, and discards the rest
            protocol.handshake_exc = InvalidMessage("did not receive a valid HTTP request")
            protocol.handshake_exc.__cause__ = exc
            yield
        protocol.events.append(request)
    yield from Protocol.parse(protocol)


class _Answering(ServerConnection):
    """A connection whose protocol answers an unparsable request (see :func:`_parse`)."""

    def __init__(
        self, protocol: ServerProtocol, *args: Any, status: Callable[[Exception], int], **kw: Any
    ) -> None:
        super().__init__(protocol, *args, **kw)
        # Nothing has been read yet: the protocol's parser is replaced before its start.
        protocol.parser = _parse(protocol, status)
        next(protocol.parser)


_SERVE_PATCH = threading.Lock()
"""Held while viser builds its server with this module's patches in."""


@contextlib.contextmanager
def building_server(
    root: Path,
    refusal: Callable[[Request], str | None],
    page_path: Callable[[str], bool],
    unparsable: Callable[[Exception], int],
) -> Iterator[list[bool]]:
    """While open, a new :class:`viser.ViserServer` serves the client files in ``root``
    (its page, titled), at ``/`` and at every path ``page_path`` accepts; refuses each
    websocket handshake that ``refusal`` finds a reason for (an HTTP 403, as RFC 6455
    section 10.2 asks); and answers a request websockets cannot parse with the status
    ``unparsable`` gives it (it closed those with no answer).

    viser 1.1 has no hook for any of it, and builds its websockets server in its
    constructor: this is the one place to put them.  The list it yields records that the
    handshake guard was installed, so that a viser that starts its server some other way
    fails loudly instead of running unguarded.
    """
    installed: list[bool] = []
    real_serve = websockets.asyncio.server.serve
    original = infra.WebsockServer

    def serve(*args: Any, process_request: Any = None, **kwargs: Any) -> Any:
        def guarded(connection: ServerConnection, request: Request) -> Any:
            if "Upgrade" in request.headers:  # a websocket, however spelled; pages pass
                why = refusal(request)
                if why is not None:
                    log.info("refused a websocket from %s: %s", connection.remote_address, why)
                    return connection.respond(http.HTTPStatus.FORBIDDEN, f"Refused: {why}.\n")
            elif page_path(request.path):  # viser's page, as at /
                request = dataclasses.replace(request, path="/")
            return None if process_request is None else process_request(connection, request)

        installed.append(True)
        answering: Any = functools.partial(_Answering, status=unparsable)  # called as a type
        return real_serve(*args, process_request=guarded, create_connection=answering, **kwargs)

    class Titled(original):  # type: ignore[misc, valid-type]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            kwargs["http_server_root"] = root
            super().__init__(*args, **kwargs)

    with _SERVE_PATCH:
        websockets.asyncio.server.serve = serve  # type: ignore[assignment,misc]
        infra.WebsockServer = Titled  # type: ignore[misc]
        try:
            yield installed
        finally:
            websockets.asyncio.server.serve = real_serve  # type: ignore[misc]
            infra.WebsockServer = original  # type: ignore[misc]


# The websocket server behind a ViserServer -----------------------------------------------


class Refusal(enum.Enum):
    """Why an upload was dropped (the app tells the tab): its parts hold more than the
    limit or than it declared; the tab has one in flight; its parts hold less than it
    declared, or more parts than bytes, or a part is not bytes."""

    TOO_LARGE = enum.auto()
    BUSY = enum.auto()
    MALFORMED = enum.auto()


UploadRefused = Callable[[int, str, Refusal, int], None]
"""Told (client id, file name, why, bytes: declared or received) of an upload dropped."""


@dataclasses.dataclass
class _Transfer:
    name: str
    declared: int
    parts: int
    seen: set[int] = dataclasses.field(default_factory=set)
    received: int = 0


class UploadGuard:
    """Lets through ``interface``'s handlers (:meth:`install`) only uploads aimed at an
    upload button, one per tab at a time, of at most ``max_bytes`` *received*.

    viser 1.1 buffers the parts of an upload aimed at any input control (a slider took
    240 MB), and checks only the size the client declares: a start declaring 100 bytes
    and 10**9 parts, then 128 parts of 8 MiB, held 1 GB until the tab left.  Here each
    part's bytes are counted as they arrive, and the transfer is dropped (viser's buffer
    with it) the moment they pass the limit or the size declared; a transfer whose start
    was dropped has its parts dropped too.  ``refused`` is told of every drop.
    """

    def __init__(self, max_bytes: int, refused: UploadRefused | None = None) -> None:
        self.max_bytes = max_bytes
        self._refused = refused
        self._lock = threading.Lock()
        self._transfers: dict[tuple[int, str], _Transfer] = {}

    def install(self, interface: Any) -> int:
        """Guard ``interface``'s upload handlers (a server's or one connection's); returns
        how many handlers of viser's GUI were guarded."""
        guarded = 0
        for kind, wrap in (
            (_messages.FileTransferStartUpload, self._start),
            (_messages.FileTransferPart, self._part),
        ):
            handlers = interface._incoming_handlers.get(kind, [])
            for i, cb in enumerate(handlers):
                gui = getattr(cb, "__self__", None)
                if isinstance(gui, viser.GuiApi):
                    handlers[i] = functools.partial(wrap, gui, cb)
                    guarded += kind is _messages.FileTransferStartUpload
        return guarded

    def in_flight(self) -> int:
        """How many uploads are being received now (the tests watch it return to 0)."""
        with self._lock:
            return len(self._transfers)

    def forget(self, client_id: int) -> None:
        """Drop what is kept of a tab's upload (the tab left)."""
        with self._lock:
            for key in [k for k in self._transfers if k[0] == client_id]:
                del self._transfers[key]

    def _refuse(self, client_id: int, name: str, why: Refusal, size: int) -> None:
        if self._refused is not None:
            self._refused(client_id, name, why, size)

    def _start(self, gui: viser.GuiApi, start: Callable[..., Any], cid: int, message: Any) -> Any:
        handle = gui._gui_input_handle_from_uuid.get(message.source_component_uuid)
        if not isinstance(handle, viser.GuiUploadButtonHandle):
            return None  # aimed at a slider or a dropdown: dropped before a byte is buffered
        name = str(message.filename)[:200]
        size, parts = message.size_bytes, message.part_count
        if not isinstance(size, int) or not 0 <= size <= self.max_bytes:
            self._refuse(cid, name, Refusal.TOO_LARGE, size if isinstance(size, int) else -1)
            return None  # larger than any file the page takes: not buffered either
        # A part holds at least a byte: more parts than bytes is no file (10**9 parts).
        if not isinstance(parts, int) or not 0 <= parts <= max(size, 1):
            self._refuse(cid, name, Refusal.MALFORMED, size)
            return None
        with self._lock:
            busy = any(k[0] == cid for k in self._transfers)
            if not busy and parts > 0:
                self._transfers[(cid, message.transfer_uuid)] = _Transfer(name, size, parts)
        if busy:
            self._refuse(cid, name, Refusal.BUSY, size)
            return None
        return start(cid, message)

    def _part(self, gui: viser.GuiApi, part: Callable[..., Any], cid: int, message: Any) -> Any:
        if message.transfer_uuid not in gui._current_file_upload_states:
            return None  # not this GUI's (a server's and a tab's both see every part)
        key = (cid, message.transfer_uuid)
        content, index = message.content, message.part_index
        with self._lock:
            t = self._transfers.get(key)
            if t is None:
                return None  # its start was dropped, or it was dropped since
            why: Refusal | None = None
            if not isinstance(content, bytes):
                why = Refusal.MALFORMED
            elif not isinstance(index, int) or index in t.seen or not 0 <= index < t.parts:
                return None  # a repeat or out of range: viser drops it too
            else:
                t.received += len(content)
                t.seen.add(index)
                if t.received > min(t.declared, self.max_bytes):
                    why = Refusal.TOO_LARGE
                elif len(t.seen) == t.parts and t.received != t.declared:
                    why = Refusal.MALFORMED  # viser would drop it with a warning, and no word
            if why is not None or len(t.seen) == t.parts:
                del self._transfers[key]
        if why is not None:
            gui._current_file_upload_states.pop(message.transfer_uuid, None)
            self._refuse(cid, t.name, why, t.received)
            return None
        return part(cid, message)


def websocket_server(server: viser.ViserServer) -> Any:
    """The websockets server behind ``server`` (its handlers and its connections)."""
    return server._websock_server


def refuse_sharing(server: viser.ViserServer) -> None:
    """Drop viser's "share" request, which publishes the server on the internet through
    viser's relay: any tab could send it."""
    websocket_server(server).unregister_handler(_messages.ShareUrlRequest)


def answers_share_requests(server: viser.ViserServer) -> bool:
    """Whether ``server`` would still answer a tab's "share" request."""
    return _messages.ShareUrlRequest in websocket_server(server)._incoming_handlers


def share_relay_open(server: viser.ViserServer) -> bool:
    """Whether ``server`` has opened viser's share relay."""
    return server._share_tunnel is not None


def connection_request(server: viser.ViserServer, client_id: int) -> tuple[str, str | None]:
    """The websocket path and Host header of the connection ``client_id`` came by."""
    ws = websocket_server(server)._live_connections.get(client_id)
    request = getattr(ws, "request", None)
    path = getattr(request, "path", "/") or "/"
    return path, None if request is None else request.headers.get("Host")


def upload_states(gui: viser.GuiApi) -> list[Any]:
    """The uploads ``gui`` is buffering now (the hardening tests count their bytes)."""
    return list(gui._current_file_upload_states.values())
