"""The browser tab's title: viser 1.1 serves a page titled "Viser" and has no option for it.

:func:`titled` serves a copy of viser's built client page whose ``<title>`` is the
app's name, by handing viser's websocket server another HTTP root while the
:class:`viser.ViserServer` is built.  The copy lives in a temporary directory
that is removed at exit.
"""

from __future__ import annotations

import atexit
import html
import re
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path
from typing import Any

import viser
from viser import infra

CLIENT_BUILD = Path(viser.__file__).resolve().parent / "client" / "build"


@cache
def client_root(title: str) -> Path:
    """A directory holding viser's client files, its ``index.html`` titled ``title``."""
    root = Path(tempfile.mkdtemp(prefix="imu-explorer-client-"))
    atexit.register(shutil.rmtree, root, ignore_errors=True)
    shutil.copytree(CLIENT_BUILD, root, dirs_exist_ok=True)
    index = root / "index.html"
    text, n = re.subn(
        r"<title>.*?</title>", f"<title>{html.escape(title)}</title>", index.read_text(), count=1
    )
    if n != 1:
        raise RuntimeError(f"viser's client page has no <title> to set: {CLIENT_BUILD}")
    index.write_text(text)
    return root


@contextmanager
def titled(title: str) -> Iterator[None]:
    """While open, a new :class:`viser.ViserServer` serves its page titled ``title``."""
    original = infra.WebsockServer
    root = client_root(title)

    class Titled(original):  # type: ignore[misc, valid-type]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            kwargs["http_server_root"] = root
            super().__init__(*args, **kwargs)

    infra.WebsockServer = Titled  # type: ignore[misc]
    try:
        yield
    finally:
        infra.WebsockServer = original  # type: ignore[misc]
