"""A real Chromium for the explorer's browser tests, found wherever it is installed.

The browser is looked for in this order: ``$IMU_CHROMIUM``, Debian's
``/usr/bin/chromium``, ``chromium``, ``chromium-browser`` or ``google-chrome`` on
PATH, then the Chromium that ``playwright install chromium`` puts in Playwright's
own cache.  With none found the browser tests *skip*, naming what was looked for
and how to install one; with ``IMU_REQUIRE_BROWSER=1`` (``.ci/run`` sets it) they
fail instead, so CI can never skip them silently.

Screenshots are always taken (the tests check that the page drew) and written to
``tests/artifacts/screenshots/`` (ignored by git) for a look; they replace the
tracked ones in ``docs/`` only with ``pytest --update-screenshots``, so a plain
run leaves ``git status`` clean.  A plain run takes the docs' front pictures; the
picture of every walk-through step of every method is taken with
``--all-screenshots`` (implied by ``--update-screenshots``).
"""

from __future__ import annotations

import os
import shutil
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from explorer import viser_door

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
ARTIFACTS = ROOT / "tests" / "artifacts" / "screenshots"
DEBIAN_CHROMIUM = "/usr/bin/chromium"
ON_PATH = ("chromium", "chromium-browser", "google-chrome")
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--enable-unsafe-swiftshader",
    "--no-first-run",
    "--disable-component-update",
    "--disable-sync",
]
RENDER_SECONDS = 2.5  # software WebGL draws a few frames a second
PAGE_TIMEOUT_MS = 120_000
"""Every page's default timeout.  Playwright clicks only an element whose box is the same
two animation frames running, and software WebGL on a loaded machine draws a frame every
few seconds: its default 30 s is not enough there."""
SETTLE_SECONDS = 0.25
"""Time for the server's last scene messages to reach the page before frames are counted."""
FRAMES_JS = """n => new Promise((done) => {
  const next = (k) => (k ? requestAnimationFrame(() => next(k - 1)) : done());
  next(n);
})"""
MIN_SCREENSHOT_BYTES = 20_000  # a blank or unrendered page compresses far below this

LOOKED_FOR = (
    "$IMU_CHROMIUM, /usr/bin/chromium, chromium / chromium-browser / google-chrome on PATH, "
    "and Playwright's own Chromium"
)
HOW_TO_INSTALL = (
    "install one (Debian: apt-get install -y chromium; elsewhere: uv run playwright install "
    "chromium) or point IMU_CHROMIUM at a Chromium or Chrome executable"
)


def _playwright_chromium() -> str | None:
    """The executable of Playwright's own downloaded Chromium, if it is there."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        return None
    try:
        with sync_playwright() as pw:
            path = pw.chromium.executable_path
    except Exception:
        return None
    return path if path and _executable(path) else None


def _executable(path: str) -> bool:
    return Path(path).is_file() and os.access(path, os.X_OK)


def find_chromium(env: dict[str, str] | None = None) -> str | None:
    """The first Chromium found in the documented order, or None."""
    env = dict(os.environ) if env is None else env
    given = env.get("IMU_CHROMIUM")
    if given:
        return shutil.which(given) or (given if _executable(given) else None)
    if _executable(DEBIAN_CHROMIUM):
        return DEBIAN_CHROMIUM
    for name in ON_PATH:
        found = shutil.which(name, path=env.get("PATH"))
        if found:
            return found
    return _playwright_chromium()


def require_chromium() -> str:
    """The browser's executable; skips the test (fails under ``IMU_REQUIRE_BROWSER=1``) without."""
    path = find_chromium()
    if path is not None:
        return path
    given = os.environ.get("IMU_CHROMIUM")
    if given:  # the user named one: no other is looked for
        message = (
            f"no Chromium found: IMU_CHROMIUM={given!r} is not an executable; point it at a "
            f"Chromium or Chrome executable, or unset it to look for {LOOKED_FOR.removeprefix('$IMU_CHROMIUM, ')}"
        )
    else:
        message = f"no Chromium found (looked for {LOOKED_FOR}): {HOW_TO_INSTALL}"
    if os.environ.get("IMU_REQUIRE_BROWSER") == "1":
        pytest.fail(f"IMU_REQUIRE_BROWSER=1 but {message}", pytrace=False)
    pytest.skip(message)


def launched(executable: str) -> Iterator[Any]:
    """A headless Chromium driven by playwright, closed afterwards."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=executable, args=ARGS)
        new_page = browser.new_page

        def patient_page(*args: Any, **kwargs: Any) -> Any:
            page = new_page(*args, **kwargs)
            page.set_default_timeout(PAGE_TIMEOUT_MS)
            return page

        browser.new_page = patient_page
        try:
            yield browser
        finally:
            browser.close()


def close_notifications(page: Any) -> None:
    """Close viser's notifications with a DOM click: playwright's click waits for the
    element to stop moving, which a page drawing a frame every few seconds may never do."""
    page.evaluate(
        "document.querySelectorAll('button.mantine-Notification-closeButton')"
        ".forEach((b) => b.click())"
    )


def settle(page: Any, frames: int = 2) -> None:
    """Let ``page`` draw what the server last sent: a short pause for the websocket, then
    ``frames`` animation frames.  Under software WebGL one frame takes 0.1 s on an idle
    machine and over 5 s on a loaded one, so counting frames is both faster and surer
    than sleeping a fixed time before a screenshot."""
    time.sleep(SETTLE_SECONDS)
    page.evaluate(FRAMES_JS, frames)


PLOT_FONTS_JS = """(uuid) => {
  // uPlot keeps each axis' font as [font, size in device px, size in CSS px].
  const chart = window.__viserTestpoints.uplots[uuid].chart;
  return chart.axes.flatMap((a) => [a.font[2], a.labelFont[2]]);
}"""


def plot_font_px(page: Any, session: Any) -> list[float]:
    """The |MGA| plot's tick and axis-label font sizes, CSS px, as the page's uPlot has them
    (viser registers each chart in ``window.__viserTestpoints``)."""
    return list(page.evaluate(PLOT_FONTS_JS, viser_door.uuid(session.panel.plan.plot)))


def wait_until(cond: Callable[[], object], timeout: float = 30.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if cond():
            return True
        time.sleep(0.1)
    return False


class Screenshots:
    """Takes a page's screenshot, checks it drew, and keeps it where it was asked to go."""

    def __init__(self, update_docs: bool, every: bool = False) -> None:
        self.update_docs = update_docs
        # Every step's picture too (--all-screenshots): each costs frames and a capture of
        # a software-WebGL page, seconds on a loaded machine.
        self.every = every

    def take(self, page: Any, name: str, docs: bool = True) -> bytes:
        """The PNG of ``page`` as ``name`` (e.g. ``"explorer-1280x800.png"``); ``docs=False``:
        a picture for the test's own record, never one of the pages' (one writer each)."""
        png: bytes = page.screenshot()
        assert len(png) > MIN_SCREENSHOT_BYTES, f"{name}: {len(png)} bytes, the page did not draw"
        self.keep(png, name, docs)
        return png

    def keep(self, png: bytes, name: str, docs: bool = True) -> None:
        """Keep a screenshot already taken under ``name`` too (one picture, two pages)."""
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        (ARTIFACTS / name).write_bytes(png)
        if self.update_docs and docs:
            (DOCS / name).write_bytes(png)


def resize(page: Any, session: Any, width: int, height: int) -> None:
    """Set the window to ``width`` x ``height`` and wait until the tab's session has heard
    (the page script reports the scene's CSS size, the window's) and framed for it."""
    page.set_viewport_size({"width": width, "height": height})

    def arrived() -> bool:
        return session.camera.css_size == (float(width), float(height))

    assert wait_until(arrived, 40), (session.camera.css_size, width, height)
    assert session.wait_idle(30)
