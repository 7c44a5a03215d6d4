"""The explorer in a real browser: Debian's headless Chromium driven by playwright.

The page loads, the readout appears, a slider moved with the keyboard changes the
readout to what the solver gives, and a screenshot is saved to tests/artifacts/.
"""

from __future__ import annotations

import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from explorer_oracle import expected
from playwright.sync_api import sync_playwright

from explorer.app import App
from solver import DEG

CHROMIUM = "/usr/bin/chromium"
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
ARTIFACTS = Path(__file__).resolve().parent / "artifacts"
ROW = re.compile(r"Eigen vector, mode 1\s+([-+]\d+\.\d{4})\s+([-+]\d+\.\d{4})\s+([-+]\d+\.\d{4})")


def eigen_row(text: str) -> np.ndarray | None:
    m = ROW.search(text)
    return None if m is None else np.array([float(g) for g in m.groups()])


@pytest.fixture
def app():
    a = App("127.0.0.1", 0)
    yield a
    a.stop()


def test_explorer_in_headless_chromium(app):
    assert shutil.which(CHROMIUM) or Path(CHROMIUM).exists(), (
        "Debian's chromium is needed for this test: apt-get install -y chromium (.ci/run does it)"
    )
    ARTIFACTS.mkdir(exist_ok=True)
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            page.goto(f"http://127.0.0.1:{app.port}")
            page.wait_for_selector("text=Torquing angles", timeout=60_000)
            table = page.locator("table").first
            page.wait_for_function(
                "() => document.querySelector('table') && document.querySelector('table').innerText.includes('Eigen vector')",
                timeout=60_000,
            )
            session = next(iter(app.sessions.values()))
            assert session.wait_idle()
            shown = eigen_row(table.inner_text())
            np.testing.assert_allclose(
                shown, expected(session.params()).eigen.torquing / DEG, atol=6e-5
            )

            # Move the attitude-1 IGA slider by 25 steps of 0.1 deg with the keyboard.
            thumb = page.locator(f"[id='{session.handles['iga1']._impl.uuid}'] [role=slider]")
            thumb.focus()
            for _ in range(25):
                thumb.press("ArrowRight")
            deadline = time.monotonic() + 30
            while session.params().iga1 != 22.5 and time.monotonic() < deadline:
                time.sleep(0.05)
            assert session.params().iga1 == 22.5
            assert session.wait_idle()
            want = expected(session.params()).eigen.torquing / DEG
            assert not np.allclose(want, shown, atol=1e-4), "the slider must change the answer"
            deadline = time.monotonic() + 30
            got = eigen_row(table.inner_text())
            while (
                got is None or not np.allclose(got, want, atol=6e-5)
            ) and time.monotonic() < deadline:
                time.sleep(0.1)
                got = eigen_row(table.inner_text())
            np.testing.assert_allclose(got, want, atol=6e-5)

            # The arrow keys also orbit the camera: put it back, drop the software-GPU notice,
            # let the software renderer draw, and keep a picture.
            session.reset_camera()
            for close in page.locator("button.mantine-Notification-closeButton").all():
                close.click()
            page.evaluate(  # the slider's focus scrolled the panel: show the readout again
                "document.querySelectorAll('*').forEach(e => { if (e.scrollTop > 0) e.scrollTop = 0; })"
            )
            time.sleep(4)
            page.screenshot(path=str(ARTIFACTS / "explorer.png"))
        finally:
            browser.close()
    assert (ARTIFACTS / "explorer.png").stat().st_size > 20_000
