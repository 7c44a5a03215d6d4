"""The explorer's server (``imu-explorer``, see :mod:`explorer.cli`).

Every tab gets its own :class:`~explorer.tab.session.Session` (its own GUI, scene
and scenario), built when it connects and dropped when it leaves.

The server is hardened against the browser it serves and the pages the user
visits (see docs/explorer.md, "Security"): a websocket handshake from a foreign
page is refused, uploads aimed at controls that are not upload buttons are
dropped, and no session outlives its connection (:mod:`.hardening` says what is
refused, :mod:`explorer.viser_door` puts it into viser).
"""

from __future__ import annotations

import functools
import logging
import threading
from typing import Any

import viser

from .. import viser_door
from ..scenario import accuracy_map as accuracy
from ..scenario import links, readings
from ..scenario.flown import FlownCase
from ..scenario.presets import DEFAULT, Preset
from ..scenario.stars import load_catalog
from ..tab.session import Session
from ..text import accuracy_map
from ..text.legends import APP_NAME
from . import client_page, hosts, page_script
from .hardening import bound_server_logs, handshake_refusal, served_names, unparsable_status

log = logging.getLogger(__name__)  # imu-explorer -v: what is refused, bound and dropped

DEFAULT_PORT = hosts.DEFAULT_PORT


class App:
    """The server and its sessions, one per connected tab."""

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = DEFAULT_PORT,
        *,
        dev: bool = False,
        preset: Preset = DEFAULT,
        opened: FlownCase | None = None,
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
        self.catalog = load_catalog()
        self.sessions: dict[int, Session] = {}
        self._live: set[int] = set()
        """Ids of the open websocket connections (kept on viser's event loop)."""
        self._requests: dict[int, tuple[str, str | None]] = {}
        """Each open connection's websocket path and Host header (the link it came by)."""
        self._lock = threading.Lock()
        names = served_names(host)
        # The page's title is the app's name; every handshake is checked for its origin.
        with viser_door.building_server(
            client_page.client_root(APP_NAME),
            lambda request: handshake_refusal(request, names),
            links.is_link,
            unparsable_status,
        ) as installed:
            self.server = viser.ViserServer(host=host, port=port, label=APP_NAME, verbose=False)
        ws = viser_door.websocket_server(self.server)
        # Uploads are counted by the bytes that arrive, one per tab at a time.
        self.uploads = viser_door.UploadGuard(readings.MAX_BYTES, self._refused)
        if not installed or not self.uploads.install(ws):
            self.server.stop()
            raise RuntimeError("this viser cannot be guarded (handshake or uploads); pin viser 1.1")
        # Any tab could send viser's "share" request, which publishes the server on the
        # internet through viser's relay; only the person who started the server decides that.
        viser_door.refuse_sharing(self.server)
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
            accuracy_map.base_image(mode, accuracy.grid(mode))

    async def _opened(self, conn: Any) -> None:
        # Runs after viser built the client's GUI API and before any message is read.
        self.uploads.install(conn)
        path, host = viser_door.connection_request(self.server, conn.client_id)
        with self._lock:
            self._live.add(conn.client_id)
            self._requests[conn.client_id] = (path, host)
        log.debug("tab %d opened %s (Host %s)", conn.client_id, path, host)

    def _refused(self, client_id: int, name: str, why: viser_door.Refusal, size: int) -> None:
        """An upload dropped by :attr:`uploads`: the tab is told why."""
        log.info("tab %d: refused an upload of %d bytes (%r): %s", client_id, size, name, why.name)
        with self._lock:
            session = self.sessions.get(client_id)
        if session is None:
            return
        if why is viser_door.Refusal.BUSY:
            text = readings.busy(name)
        elif why is viser_door.Refusal.TOO_LARGE and size > readings.MAX_BYTES:
            text = readings.too_large(name, size)
        else:
            text = readings.not_as_declared(name)
        session.classroom.refuse(text)

    async def _closed(self, conn: Any) -> None:
        with self._lock:
            self._live.discard(conn.client_id)
            self._requests.pop(conn.client_id, None)
            session = self.sessions.pop(conn.client_id, None)
        self.uploads.forget(conn.client_id)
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
                opening=links.opening(path, self.preset),
                base_url=hosts.base_url(host),
                opened=self.opened,
                present=self.present,
                page=functools.partial(page_script.send, dev=self.dev),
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
