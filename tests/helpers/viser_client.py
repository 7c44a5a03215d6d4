"""A minimal viser websocket client for the explorer's tests: connect as a browser tab
would, and send GUI values as a (possibly hostile) client would."""

from __future__ import annotations

import threading
import time
from typing import Any

import msgpack
import viser
from websockets.sync.client import ClientConnection, connect

CAMERA = {
    "type": "ViewerCameraMessage",
    "wxyz": [1.0, 0.0, 0.0, 0.0],
    "position": [17.0, -15.0, 9.0],
    "fov": 1.0,
    "near": 0.01,
    "far": 1000.0,
    "image_height": 720,
    "image_width": 1280,
    "look_at": [0.0, 0.0, 0.0],
    "up_direction": [0.0, 0.0, 1.0],
}


class Tab:
    """One fake browser tab: a websocket that has sent its camera and drains the server."""

    def __init__(self, port: int, origin: str | None = "") -> None:
        # A browser sends the page's own origin; None sends no Origin at all.
        self.ws: ClientConnection = connect(
            f"ws://127.0.0.1:{port}",
            subprotocols=[f"viser-v{viser.__version__}"],  # type: ignore[list-item]
            max_size=None,
            open_timeout=10,
            origin=f"http://127.0.0.1:{port}" if origin == "" else origin,  # type: ignore[arg-type]
        )
        self.received = 0
        self.closed = False
        self._reader = threading.Thread(target=self._drain, daemon=True)
        self._reader.start()
        self.send(CAMERA)

    def _drain(self) -> None:
        try:
            for _ in self.ws:
                self.received += 1
        except Exception:
            pass
        self.closed = True

    def send(self, message: dict[str, Any]) -> None:
        self.ws.send(msgpack.packb(message, use_bin_type=True))

    def set_value(self, uuid: str, value: Any) -> None:
        self.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})

    def close(self) -> None:
        self.ws.close()


def wait_for(predicate: Any, timeout: float = 20.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    return False
