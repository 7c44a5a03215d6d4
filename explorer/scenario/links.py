"""Links to a preset: ``http://HOST:PORT/preset/<slug>`` opens a tab on it.

viser's page connects its websocket to the page's own URL with the query string removed
and the path kept, so a query never reaches the server and a path does: the link is a
path.  The server serves its page at every ``/preset/...`` path and reads the slug from
the websocket's.  No viser here.
"""

from __future__ import annotations

from dataclasses import dataclass
from urllib.parse import unquote

from solver.jsonio import clip

from .presets import ALL, BY_SLUG, DEFAULT, Preset

PRESET_PATH = "/preset/"


@dataclass(frozen=True)
class Opening:
    """What a tab opens on: a preset, and a note when its link named none."""

    preset: Preset
    note: str | None = None
    unknown: str | None = None
    """The slug a link named that names no preset (as written: anyone's text)."""


def slug_list() -> str:
    return ", ".join(p.slug for p in ALL)


def unknown(slug: str) -> str:
    return f"no preset is named '{clip(slug, 40)}'; the presets are: {slug_list()}"


def is_link(path: str) -> bool:
    """Whether an HTTP request's ``path`` is a preset link (served viser's page)."""
    return path.partition("?")[0].startswith(PRESET_PATH)


def opening(path: str, default: Preset = DEFAULT) -> Opening:
    """The preset a tab whose websocket ``path`` is this opens on (``default`` for ``/``)."""
    path = path.partition("?")[0]
    if not path.startswith(PRESET_PATH):
        return Opening(default)
    slug = unquote(path.removeprefix(PRESET_PATH)).strip("/").lower()
    found = BY_SLUG.get(slug)
    if found is None:
        return Opening(DEFAULT, f"The link's {unknown(slug)}. Showing the default.", slug)
    return Opening(found)


def path(preset: Preset) -> str:
    """The path of ``preset``'s link; empty for the default (``/`` opens on it)."""
    return "" if preset is DEFAULT else f"{PRESET_PATH}{preset.slug}"


def link(base: str, preset: Preset) -> str:
    """The link that opens ``preset`` (``base``: ``http://host:port``)."""
    return f"{base.rstrip('/')}{PRESET_PATH}{preset.slug}"
