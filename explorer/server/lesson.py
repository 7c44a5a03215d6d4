"""``imu-explorer --export-lesson DIR``: a folder that plays a preset's walk-through in a
browser with no Python.

viser records the scene messages a server sends (``get_scene_serializer``; no GUI), and
its client page plays such a recording given ``?playbackPath=``.  The walk-through is run
on a server of its own, on the loopback and never opened; since the recording holds no
panel, each step's caption and its key numbers are a label in the scene.
"""

from __future__ import annotations

import re
import shutil
import textwrap
from pathlib import Path

import viser

from .. import viser_door
from ..scenario.links import Opening
from ..scenario.presets import Preset
from ..scenario.tour import tour
from ..tab.session import Session
from ..text.legends import APP_NAME

RECORDING = "lesson.viser"
START_PAGE = "lesson.html"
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


def export_lesson(directory: str | Path, preset: Preset) -> list[str]:
    """Write the lesson of ``preset`` into ``directory``; returns the step captions."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    session = Session(server.gui, server.scene, atomic=server.atomic, opening=Opening(preset))
    captions: list[str] = []
    try:
        assert session.wait_idle(60.0)
        label = server.scene.add_label(
            CAPTION,
            f"{preset.name}: the walk-through, step by step",
            position=CAPTION_POSITION,
            font_screen_scale=1.3,
        )
        recorder = server.get_scene_serializer()
        recorder.insert_sleep(STEP_SECONDS / 2)
        for _ in tour(session.params()):
            session.walk(+1)
            assert session.wait_idle(60.0)
            text = caption(session.panel.walk_text.content)
            label.text = text
            captions.append(text)
            recorder.insert_sleep(STEP_SECONDS)
        data = recorder.serialize()
    finally:
        session.close()
        server.stop()
    (out / RECORDING).write_bytes(data)
    shutil.copyfile(viser_door.client_root(APP_NAME) / "index.html", out / "index.html")
    title = f"{APP_NAME}: {preset.name}"
    (out / START_PAGE).write_text(START_HTML.format(title=title, recording=RECORDING))
    return captions
