"""Links to a preset: ``http://HOST:PORT/preset/<slug>`` opens a tab on it.

viser's page connects its websocket to the page's own URL with the query string removed
and the path kept, so a query never reaches the server and a path does: the link is a
path.  The server serves its page at every ``/preset/...`` path and reads the slug from
the websocket's.  No viser here.
"""

from __future__ import annotations

import contextlib
import ipaddress
import socket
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
        return Opening(DEFAULT, f"The link's {unknown(slug)}. Showing the default.")
    return Opening(found)


def path(preset: Preset) -> str:
    """The path of ``preset``'s link; empty for the default (``/`` opens on it)."""
    return "" if preset is DEFAULT else f"{PRESET_PATH}{preset.slug}"


def link(base: str, preset: Preset) -> str:
    """The link that opens ``preset`` (``base``: ``http://host:port``)."""
    return f"{base.rstrip('/')}{PRESET_PATH}{preset.slug}"


def markdown(base: str | None, preset: Preset | None) -> str:
    """The panel's "Link to this preset" line (``preset`` None: a scenario of one's own)."""
    if preset is None:
        return (
            "**Link to this preset:** none, the scenario is your own; *Export readings* "
            "saves its readings to pass on."
        )
    if base is None:
        return f"**Link to this preset:** `{PRESET_PATH}{preset.slug}` on this server"
    return f"**Link to this preset:** `{link(base, preset)}`"


def base_url(host_header: str | None) -> str | None:
    """``http://`` and the Host the browser used (the handshake has checked it), if any."""
    if not host_header or any(ch in host_header for ch in "/\\ `<>\"'"):
        return None
    return f"http://{host_header}"


def machine_addresses() -> list[str]:
    """This machine's network addresses that other machines may reach (no loopback),
    IPv4 first; found without sending anything (a UDP socket's connect sends no packet)."""
    found: list[str] = []
    with contextlib.suppress(OSError, UnicodeError):
        for info in socket.getaddrinfo(socket.gethostname(), None, type=socket.SOCK_STREAM):
            found.append(str(info[4][0]))
    for family, probe in ((socket.AF_INET, "10.254.254.254"), (socket.AF_INET6, "fd00::1")):
        with contextlib.suppress(OSError), socket.socket(family, socket.SOCK_DGRAM) as s:
            s.connect((probe, 9))
            found.append(str(s.getsockname()[0]))
    out: list[str] = []
    for text in found:
        ip = ipaddress.ip_address(text.split("%", 1)[0])
        if ip.is_loopback or ip.is_link_local or ip.is_unspecified or text in out:
            continue
        out.append(text)
    return sorted(out, key=lambda a: (":" in a, a))


def classroom_links(port: int, preset: Preset | None, addresses: list[str]) -> list[str]:
    """The addresses students open: each of ``addresses`` and this machine's name, with
    ``:port``, and the preset's path if one was given."""
    hosts = [*(f"[{a}]" if ":" in a else a for a in addresses), socket.gethostname()]
    tail = "" if preset is None else path(preset)
    return [f"http://{h}:{port}{tail}" for h in dict.fromkeys(hosts)]
