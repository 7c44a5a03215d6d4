"""``imu-explorer``: serve the docked-alignment explorer in the browser.

Every tab gets its own :class:`~explorer.session.Session` (its own GUI, scene
and scenario), built when it connects and dropped when it leaves.
"""

from __future__ import annotations

import argparse
import socket
import sys
import threading
from collections.abc import Sequence

import viser

from . import accuracy_map, model, page, readout
from .session import Session

DEFAULT_PORT = 8080


class App:
    """The server and its sessions, one per connected tab."""

    def __init__(self, host: str = "127.0.0.1", port: int = DEFAULT_PORT) -> None:
        self.catalog = model.load_catalog()
        with page.titled(readout.APP_NAME):  # the browser tab's title
            self.server = viser.ViserServer(
                host=host, port=port, label=readout.APP_NAME, verbose=False
            )
        self.server.gui.configure_theme(control_width="large", dark_mode=False)
        self.sessions: dict[int, Session] = {}
        self._lock = threading.Lock()
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        # The accuracy maps take a second to compute: do it now, not in the first tab.
        threading.Thread(target=self._warm, name="accuracy-maps", daemon=True).start()

    @staticmethod
    def _warm() -> None:
        for mode in (1, 2):
            accuracy_map.base_image(mode)

    def _connect(self, client: viser.ClientHandle) -> None:
        session = Session(client.gui, client.scene, client=client, catalog=self.catalog)
        session.reset_camera()
        with self._lock:
            self.sessions[client.client_id] = session

    def _disconnect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            session = self.sessions.pop(client.client_id, None)
        if session is not None:
            session.close()

    @property
    def port(self) -> int:
        return self.server.get_port()

    def url(self, host: str) -> str:
        shown = socket.gethostname() if host in ("0.0.0.0", "::") else host
        return f"http://{shown}:{self.port}"

    def stop(self) -> None:
        for session in list(self.sessions.values()):
            session.close()
        self.server.stop()


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="imu-explorer",
        description="3D browser explorer of Apollo docked IMU alignment (the 1969 eigen vector "
        "method) and the 1972 two-star fine alignment.",
    )
    parser.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to bind (default 127.0.0.1; 0.0.0.0 serves a classroom)",
    )
    parser.add_argument(
        "--port",
        type=int,
        default=DEFAULT_PORT,
        help=f"port (default {DEFAULT_PORT}; the next free one is used if busy)",
    )
    args = parser.parse_args(argv)
    if not 0 <= args.port <= 65535:
        print(f"imu-explorer: error: --port must be 0..65535, got {args.port}", file=sys.stderr)
        return 2
    try:
        app = App(args.host, args.port)
    except OSError as exc:
        print(
            f"imu-explorer: error: cannot serve on {args.host}:{args.port}: {exc}", file=sys.stderr
        )
        return 1
    if app.port != args.port and args.port != 0:
        print(f"imu-explorer: port {args.port} was busy; using {app.port}")
    if args.host in ("0.0.0.0", "::"):
        print(
            f"imu-explorer: serving on ALL network interfaces (classroom mode) at {app.url(args.host)}"
        )
    else:
        print(f"imu-explorer: serving at {app.url(args.host)}")
    sys.stdout.flush()
    try:
        app.server.sleep_forever()
    except KeyboardInterrupt:
        pass
    finally:
        app.stop()
    return 0
