"""``imu-explorer --export-lesson DIR``: a folder that plays a preset's walk-through in a
browser with no Python.

viser records the scene messages a server sends (``get_scene_serializer``; no GUI), and
its client page plays such a recording given ``?playbackPath=``.  The walk-through is run
on a server of its own, on the loopback and never opened; since the recording holds no
panel, each step's caption and its key numbers are a label in the scene.
"""

from __future__ import annotations

import contextlib
import html
import re
import textwrap
from collections.abc import Iterator
from pathlib import Path

import rich
import viser

from ..scenario.links import Opening
from ..scenario.presets import Preset
from ..scenario.tour import tour
from ..tab.session import Session
from ..text.legends import APP_NAME
from . import client_page
from .lesson_folder import PAGE, RECORDING, START_PAGE, Destination, ExportError, cleaned, prepare

CAPTION = "/lesson/caption"
"""The scene node of the step's caption (a label above the stack)."""
CAPTION_POSITION = (0.0, 0.0, 9.0)
STEP_SECONDS = 6.0
"""How long each step stays on screen in the recording."""
CAPTION_CHARS = 64
CAPTION_LINES = 6

_MARKUP = re.compile(r"[*`_]|\\")


def caption(walk_markdown: str) -> str:
    """A step's walk-through text as a label: markup removed, the step's title and its first
    sentences and numbers, wrapped (matrices left out: the scene shows them)."""
    text = re.sub(r"```.*?```", " ", walk_markdown, flags=re.S)
    text = " ".join(_MARKUP.sub("", text).split())
    lines = textwrap.wrap(text, CAPTION_CHARS)
    if len(lines) > CAPTION_LINES:
        lines = [*lines[: CAPTION_LINES - 1], lines[CAPTION_LINES - 1].rstrip(".,;:") + " ..."]
    return "\n".join(lines)


START_HTML = """<!doctype html>
<meta charset="utf-8">
<title>{title}</title>
<meta http-equiv="refresh" content="0; url=index.html?playbackPath={recording}">
<p><a href="index.html?playbackPath={recording}">{title}</a></p>
"""


@contextlib.contextmanager
def quiet_banner() -> Iterator[None]:
    """While open, viser's banner (its URLs, with a random port) and its "Server stopped"
    stay off the terminal: viser 1.1 prints them through rich's console whatever
    ``verbose`` says (the lesson export serves no one)."""
    console = rich.get_console()
    was = console.quiet
    console.quiet = True
    try:
        yield
    finally:
        console.quiet = was


IDLE_SECONDS = 60.0
"""Longest wait for one step of the walk-through to be computed."""


def _idle(session: Session) -> None:
    if not session.wait_idle(IDLE_SECONDS):
        raise ExportError(f"the walk-through took over {IDLE_SECONDS:g} s to compute a step")


def record(preset: Preset) -> tuple[list[str], bytes]:
    """The walk-through of ``preset`` run on a loopback server of its own: the step
    captions and the scene recording (viser's banner kept off the terminal)."""
    with quiet_banner():
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
        try:
            session = Session(
                server.gui, server.scene, atomic=server.atomic, opening=Opening(preset)
            )
            try:
                _idle(session)
                label = server.scene.add_label(
                    CAPTION,
                    f"{preset.name}: the walk-through, step by step",
                    position=CAPTION_POSITION,
                    font_screen_scale=1.3,
                )
                recorder = server.get_scene_serializer()
                recorder.insert_sleep(STEP_SECONDS / 2)
                captions: list[str] = []
                for _ in tour(session.params()):
                    session.walk(+1)
                    _idle(session)
                    text = caption(session.panel.walk_text.content)
                    label.text = text
                    captions.append(text)
                    recorder.insert_sleep(STEP_SECONDS)
                return captions, recorder.serialize()
            finally:
                session.close(wait=30.0)  # Ctrl-C mid-step: no drawing on a stopped server
        finally:
            server.stop()


def export_lesson(
    directory: str | Path | Destination, preset: Preset, *, force: bool = False
) -> list[str]:
    """Write the lesson of ``preset`` into ``directory`` (see :mod:`.lesson_folder`: a new
    name or an empty folder; with ``force`` a folder whose lesson files are replaced);
    returns the step captions.  :class:`ExportError` for a destination that cannot take
    it, checked, and viser's page written, before the walk-through is computed."""
    out = directory if isinstance(directory, Destination) else prepare(directory, force)
    with cleaned(out):
        out.write(PAGE, client_page.titled_page(APP_NAME).encode())
        title = html.escape(f"{APP_NAME}: {preset.name}")
        out.write(START_PAGE, START_HTML.format(title=title, recording=RECORDING).encode())
        captions, data = record(preset)
        out.write(RECORDING, data)
        out.install()
    return captions
