"""The "Apollo 16, 095:23" preset in a real browser: the page shows the readings as measured
(both answers, no True row, the reason), and its screenshot (docs/apollo16.png with
``--update-screenshots``)."""

from __future__ import annotations

import re

import numpy as np
from helpers.browser import close_notifications, settle, wait_until
from test_explorer_browser import eigen_angles

import solver
from explorer.scenario.presets import APOLLO16, FLOWN
from solver import DEG


def test_the_apollo16_preset_in_headless_chromium(app, browser, screenshots):
    want = solver.docked_torquing_angles(
        FLOWN.csm_gimbals, FLOWN.lm_gimbals, mode=2, x_axis_attitude=1
    ).torquing
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.goto(f"http://127.0.0.1:{app.port}")
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    session = next(iter(app.sessions.values()))
    assert session.wait_idle()
    body = page.locator("body")
    session.panel.preset.value = APOLLO16  # as the dropdown sets it (tested in-process)
    assert wait_until(lambda: "no ground truth" in body.inner_text())
    assert session.wait_idle()
    text = body.inner_text()
    assert "095:23:24" in text and "No True row" in text
    assert not re.search(r"^True\s+[-+]\d", text, re.MULTILINE)  # no truth to show
    shown = eigen_angles(text)
    assert shown is not None
    np.testing.assert_allclose(shown, want / DEG, atol=6e-5)
    close_notifications(page)
    session.reset_camera()
    # The picture shows what its caption says: both answers side by side, no True row.
    page.get_by_text("Torquing angles", exact=False).first.evaluate(
        "e => e.scrollIntoView({block: 'start'})"
    )
    settle(page)
    screenshots.take(page, "apollo16.png")
