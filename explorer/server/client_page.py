"""viser's client page as the explorer serves it: titled with the app's name (viser 1.1
serves a page titled "Viser" and has no option for it), from a copy of viser's client
files, or as the one file a lesson export writes.  Public names of viser only.
"""

from __future__ import annotations

import atexit
import functools
import html
import re
import shutil
import tempfile
from pathlib import Path

import viser

CLIENT_BUILD = Path(viser.__file__).resolve().parent / "client" / "build"
"""viser's built client page (in its package)."""


def titled_page(title: str) -> str:
    """viser's client page (``index.html``, one self-contained file) titled ``title``
    (viser 1.1 serves a page titled "Viser" and has no option for it)."""
    text, n = re.subn(
        r"<title>.*?</title>",
        f"<title>{html.escape(title)}</title>",
        (CLIENT_BUILD / "index.html").read_text(),
        count=1,
    )
    if n != 1:
        raise RuntimeError(f"viser's client page has no <title> to set: {CLIENT_BUILD}")
    return text


@functools.cache
def client_root(title: str) -> Path:
    """A directory holding viser's client files, its ``index.html`` titled ``title``;
    removed at exit."""
    root = Path(tempfile.mkdtemp(prefix="imu-explorer-client-"))
    atexit.register(shutil.rmtree, root, ignore_errors=True)
    shutil.copytree(CLIENT_BUILD, root, dirs_exist_ok=True)
    (root / "index.html").write_text(titled_page(title))
    return root
