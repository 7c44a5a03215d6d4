"""The explorer in a Jupyter notebook: ``explorer.show()`` serves it on a free local port and
returns what the notebook displays as the live explorer, in an IFrame.

One server per scenario is started on first use and reused by later calls (a preset is a
link on the same server, ``/preset/SLUG``); ``stop()`` ends it, and the notebook's kernel
ending ends it too (viser's threads are daemons).
"""

from __future__ import annotations

import html
import json
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .scenario import links, readings
from .scenario.flown import FlownCase
from .scenario.presets import BY_SLUG, DEFAULT, Preset

MIN_HEIGHT = 200
MAX_HEIGHT = 4000
_lock = threading.Lock()
_servers: dict[str, Any] = {}
"""The running servers, by scenario key ("" for the default scenario)."""


@dataclass(frozen=True)
class Explorer:
    """A running explorer, as :func:`show` returns it; a notebook displays it as an IFrame.

    Attributes
    ----------
    url : str
        The address of the page (with the preset's link path), on 127.0.0.1.
    height : int
        The IFrame's height in pixels.
    key : str
        The scenario's key among the running servers.
    """

    url: str
    height: int
    key: str

    def _repr_html_(self) -> str:
        src = html.escape(self.url, quote=True)
        return (
            f'<iframe src="{src}" width="100%" height="{self.height}" '
            'style="border: 0" title="imu-alignment explorer" '
            'allow="fullscreen"></iframe>'
        )

    def __repr__(self) -> str:
        state = "running" if self.running else "stopped"
        return f"<explorer at {self.url} ({state})>"

    @property
    def running(self) -> bool:
        """Whether its server is still serving."""
        with _lock:
            return self.key in _servers

    def stop(self) -> None:
        """Stop its server (every IFrame showing it goes blank); a later :func:`show` starts
        a new one.  Stopping twice does nothing."""
        with _lock:
            app = _servers.pop(self.key, None)
        if app is not None:
            app.stop()


def _scenario(scenario: object) -> tuple[str, FlownCase | None]:
    """The server key and the readings of ``scenario`` (None, a path, or a JSON document)."""
    if scenario is None:
        return "", None
    if isinstance(scenario, str | Path):
        case = readings.load_path(scenario)
        return f"file:{Path(scenario).resolve()}", case
    if isinstance(scenario, dict):
        text = json.dumps(scenario, sort_keys=True)
        return f"doc:{text}", readings.load("scenario", text.encode("utf-8"))
    raise TypeError(
        "Expected `scenario` to be None, the path of a readings file or an `imu-solve docked` "
        f"input as a dict, got {type(scenario).__name__}"
    )


def _preset(preset: object) -> Preset:
    if preset is None:
        return DEFAULT
    if isinstance(preset, Preset):
        return preset
    if isinstance(preset, str):
        found = BY_SLUG.get(preset.lower())
        if found is not None:
            return found
        raise ValueError(f"`preset`: {links.unknown(preset)}")
    raise TypeError(f"Expected `preset` to be a preset's slug, got {type(preset).__name__}")


def show(scenario: object = None, *, preset: object = None, height: int = 600) -> Explorer:
    """Serve the explorer on a free local port (or reuse the one already serving this
    scenario) and return what a notebook displays as the live explorer.

    Parameters
    ----------
    scenario : None, str, pathlib.Path or dict, optional
        What every tab shows as measured: the path of a readings file or an
        ``imu-solve docked`` input as a dict (degrees), checked as ``imu-explorer FILE.json``
        checks it; None for the default scenario.
    preset : str or Preset, optional
        The preset to open on, by its slug (``"apollo16"``; ``imu-explorer --list-presets``
        names them); None for the default.
    height : int, default 600
        The IFrame's height in pixels, 200 to 4000.

    Returns
    -------
    Explorer
        Its address, displayed by Jupyter as an IFrame; ``stop()`` ends the server.

    Raises
    ------
    ValueError
        An unknown preset, a height out of range, or readings the explorer refuses (the
        message ``imu-solve docked`` gives for them).
    TypeError
        A ``scenario`` or ``preset`` of another type.
    OSError
        No local port could be bound.

    See Also
    --------
    explorer.server.app.App : The server itself, for a script that serves it on a chosen port.

    Examples
    --------
    >>> import explorer
    >>> view = explorer.show(preset="apollo16", height=500)  # doctest: +SKIP
    >>> view  # doctest: +SKIP
    <explorer at http://127.0.0.1:40123/preset/apollo16 (running)>
    >>> view.stop()  # doctest: +SKIP
    """
    if isinstance(height, bool) or not isinstance(height, int):
        raise TypeError(f"Expected `height` to be a whole number of pixels, got {height!r}")
    if not MIN_HEIGHT <= height <= MAX_HEIGHT:
        raise ValueError(
            f"Expected `height` from {MIN_HEIGHT} to {MAX_HEIGHT} pixels, got {height}"
        )
    start = _preset(preset)
    key, opened = _scenario(scenario)
    with _lock:
        app = _servers.get(key)
        if app is None:
            # viser and the meshes: only once there is something to serve
            from .server.app import App

            app = App("127.0.0.1", 0, opened=opened)
            _servers[key] = app
    return Explorer(f"{app.url()}{links.path(start)}", height, key)


def stop_all() -> None:
    """Stop every server :func:`show` started."""
    with _lock:
        apps = list(_servers.values())
        _servers.clear()
    for app in apps:
        app.stop()
