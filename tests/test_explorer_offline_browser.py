"""``imu-explorer --export-lesson DIR`` (issue 18): the folder plays the walk-through from a
plain static web server, with no Python behind the page.

3D labels are GPU text, not DOM: the captions' texts are checked where they are made (one
per step of the method's tour, each different), and in the browser that the recording
plays: the stack and the caption are in the scene, the player's timeline moves, and the
caption the page draws (its scene tree's label, as the player has set it) goes on from
one step's caption to the next ones.
"""

from __future__ import annotations

import functools
import threading
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from typing import ClassVar

from helpers.browser import wait_until

from explorer.scenario.presets import BY_SLUG
from explorer.scenario.tour import tour
from explorer.server import lesson as offline

CAPTION_JS = """(name) => {
  const node = (window.__viserSceneTree && window.__viserSceneTree.getState())[name];
  return node ? node.message.props.text : null;
}"""


class _Quiet(SimpleHTTPRequestHandler):
    served: ClassVar[list[str]] = []

    def log_message(self, *args: object) -> None:
        _Quiet.served.append(self.path)


def test_exported_lesson_plays_from_a_static_server(tmp_path, browser):
    preset = BY_SLUG["apollo13"]  # the conventional transfer: a short tour
    captions = offline.export_lesson(tmp_path, preset)
    assert len(captions) == len(tour(preset.params()))
    assert len(set(captions)) == len(captions)  # every step its own caption
    assert all(c.startswith(f"Step {i + 1} of {len(captions)}") for i, c in enumerate(captions))
    assert {p.name for p in tmp_path.iterdir()} == {
        "index.html",
        offline.RECORDING,
        offline.START_PAGE,
    }

    handler = functools.partial(_Quiet, directory=str(tmp_path))
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    try:
        page = browser.new_page(viewport={"width": 1280, "height": 720})
        page.goto(f"http://127.0.0.1:{httpd.server_port}/{offline.START_PAGE}")
        assert wait_until(lambda: f"/{offline.RECORDING}" in _Quiet.served, 60), _Quiet.served
        names = "() => Object.keys((window.__viserMutable || {}).nodePoseData || {})"
        want = {"/docked/csm", "/docked/lm", offline.CAPTION}
        assert wait_until(lambda: want <= set(page.evaluate(names)), 60)
        # The player's timeline (a slider) moves on through the recorded steps.
        clock = "() => [...document.querySelectorAll('[role=slider]')].map(e => +e.getAttribute('aria-valuenow'))"
        assert wait_until(lambda: max(page.evaluate(clock) or [0.0]) > 0.0), "it does not play"
        # The caption on screen changes with the steps, forward through them (a slow page
        # may draw a step too briefly to be polled).
        shown: list[str] = []

        def seen(count: int) -> bool:
            text = page.evaluate(CAPTION_JS, offline.CAPTION)
            if text and (not shown or shown[-1] != text):
                shown.append(text)
            return sum(t in captions for t in shown) >= count

        assert wait_until(lambda: seen(2), 4 * offline.STEP_SECONDS), shown
        order = [captions.index(t) for t in shown if t in captions]
        assert order == sorted(set(order)), shown
    finally:
        httpd.shutdown()
        httpd.server_close()
