"""Nothing a user types reaches the page as markup (issue 30, item 5): a link's slug and an
uploaded file's name, in a real browser, are shown as the text they are: no element is
made from them, no link, no image fetched."""

from __future__ import annotations

import http.server
import threading
from pathlib import Path
from typing import ClassVar
from urllib.parse import quote

import pytest
from helpers.browser import wait_until

from explorer import viser_door

ROOT = Path(__file__).resolve().parents[1]


class Bait(http.server.BaseHTTPRequestHandler):
    """Counts every request: the page must never fetch from here."""

    hits: ClassVar[list[str]] = []

    def do_GET(self) -> None:
        Bait.hits.append(self.path)
        self.send_response(404)
        self.end_headers()

    def log_message(self, *args: object) -> None:
        pass


@pytest.fixture
def bait():
    Bait.hits = []
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Bait)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield server.server_address[1]
    server.shutdown()
    server.server_close()


MARKUP_JS = """(texts) => ({
  injected: document.querySelectorAll('#injected, #injected2').length,
  images: [...document.images].filter(i => i.src.includes('127.0.0.1:' + texts.port)).length,
  links: [...document.querySelectorAll('a')].filter(a => a.href.includes(texts.port)
    || a.textContent.includes('click here')).length,
  bold: [...document.querySelectorAll('b, strong, em')]
    .filter(e => e.textContent === 'x' || e.textContent === 'em').length,
})"""


def test_slugs_and_file_names_are_shown_as_text(app, browser, bait):
    payloads = [
        f"![i](http://127.0.0.1:{bait}/img.png)",
        "<b id=injected>x</b>",
        f"<img src=http://127.0.0.1:{bait}/i.png>",
        f"[click here](http://127.0.0.1:{bait}/l)",
    ]
    for slug in payloads:
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        page.goto(f"http://127.0.0.1:{app.port}/preset/{quote(slug, safe='')}")
        page.wait_for_selector("text=Torquing angles", timeout=60_000)
        # The note quotes the slug as written (lower case, as a slug is looked up).
        shown = slug.lower()
        assert wait_until(lambda p=page, s=shown: s in p.locator("body").inner_text()), slug
        seen = page.evaluate(MARKUP_JS, {"port": str(bait)})
        assert seen == {"injected": 0, "images": 0, "links": 0, "bold": 0}, (slug, seen)
        page.close()

    # A file's name, in the "Opened ..." line and the preset's text.
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.goto(f"http://127.0.0.1:{app.port}/")
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    session = next(iter(app.sessions.values()))
    page.get_by_text("Open readings", exact=True).first.click()
    button = page.locator(f"[id='{viser_door.uuid(session.panel.readings.open_button)}']")
    name = "<b id=injected2>x<i>*em*[click here](x).json"  # no "/": a name has none
    data = (ROOT / "assets" / "examples" / "docked_mode2.json").read_bytes()
    with page.expect_file_chooser() as chooser:
        button.click()
    chooser.value.set_files(files=[{"name": name, "mimeType": "application/json", "buffer": data}])
    assert wait_until(lambda: session.state.view.flown is not None)
    assert wait_until(lambda: f"Opened {name}" in page.locator("body").inner_text())
    assert f"The readings of {name}" in page.locator("body").inner_text()
    seen = page.evaluate(MARKUP_JS, {"port": str(bait)})
    assert seen == {"injected": 0, "images": 0, "links": 0, "bold": 0}, seen
    assert Bait.hits == []
