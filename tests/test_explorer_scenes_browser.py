"""The two-star sky and the IMU close-up in a real browser (Chromium through playwright).

A misidentified star chosen on the page fails the star angle check on the page; the sky
and the close-up render (the canvas changes, and their nodes are shown); screenshots
``two-stars.png``, ``two-stars-misidentified.png``, ``imu-closeup.png`` and
``imu-closeup-gimbal-lock.png`` (``pytest --update-screenshots`` writes them into docs/).
"""

from __future__ import annotations

import io

import numpy as np
from helpers.browser import settle, wait_until
from PIL import Image

from explorer.tab.state import Screen
from solver.stars import STAR_ANGLE_TOL
from solver.units import DEG


def canvas_pixels(png: bytes, width: int) -> np.ndarray:
    """The part of a screenshot left of the panel, as grey levels."""
    img = np.asarray(Image.open(io.BytesIO(png)).convert("L"), dtype=np.float64)
    return img[:, : width - 440]


def choose(page, label: str, option: str) -> None:
    """Pick ``option`` in the dropdown labelled ``label``, as a student would."""
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def at_rest(page, session) -> None:
    assert session.wait_idle(30)
    page.evaluate("document.querySelectorAll('*').forEach(e => { e.scrollTop = 0; })")
    settle(page)


def test_misidentified_star_sky_and_close_up_in_headless_chromium(app, browser, screenshots):
    width, height = 1280, 800
    page = browser.new_page(viewport={"width": width, "height": height})
    page.set_default_timeout(90_000)  # two shared cores, software WebGL: clicks can wait
    page.goto(f"http://127.0.0.1:{app.port}")
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    session = next(iter(app.sessions.values()))
    assert session.wait_idle()
    body = page.locator("body")
    # The test machine's "software WebGL" notice covers the scene's corner: not the page's.
    page.add_style_tag(content=".mantine-Notification-root { display: none !important; }")
    at_rest(page, session)
    docked = canvas_pixels(page.screenshot(timeout=90_000), width)

    # The sky, torqued: the sightings on their catalogue lines.
    page.get_by_role("button", name=Screen.STARS.value).click()
    assert wait_until(lambda: "Star angle check" in body.inner_text())
    tolerance = f"tolerance {STAR_ANGLE_TOL / DEG:.4f} deg: pass"
    assert tolerance in body.inner_text()
    page.get_by_role("button", name="Torque platform").click()
    assert wait_until(lambda: "torqued by the 1972 solution" in body.inner_text())
    at_rest(page, session)
    sky = canvas_pixels(screenshots.take(page, "two-stars.png"), width)
    assert np.abs(sky - docked).mean() > 2.0, "the sky must replace the stack"
    assert (sky < 120).sum() > 2000, "the sky draws stars, lines and labels"

    # A misidentified star, chosen on the page: the check fails, on the page.
    choose(page, "Misidentified star", "star 1")
    assert wait_until(lambda: "**FAIL**" in session.panel.stars.readout.content)
    assert wait_until(lambda: "FAIL" in body.inner_text())
    text = body.inner_text()
    assert f"tolerance {STAR_ANGLE_TOL / DEG:.4f} deg: FAIL" in text
    assert "If nobody checked" in text and "arcsec" in text
    view = session.state.star
    assert view is not None and view.check is not None and not view.check.passed
    assert session.sky.really.visible
    at_rest(page, session)
    screenshots.take(page, "two-stars-misidentified.png")  # the sighting runs to the red star
    page.get_by_role("button", name="Torque platform").click()
    assert wait_until(lambda: "torqued by the unchecked solution" in body.inner_text())

    # The close-up: View > IMU close-up in the docked tab.
    page.get_by_role("button", name=Screen.DOCKED.value).click()
    assert wait_until(lambda: "Torquing angles" in body.inner_text())
    page.get_by_text("View", exact=True).click()
    page.get_by_label("IMU close-up", exact=True).check()
    assert wait_until(lambda: session.closeup.root.visible and not session.stack.root.visible)
    at_rest(page, session)
    closeup = canvas_pixels(screenshots.take(page, "imu-closeup.png"), width)
    assert np.abs(closeup - docked).mean() > 2.0, "the close-up must replace the stack"
    assert (closeup < 150).sum() > 2000

    # The gimbal lock preset: the gauges pass 70 deg, the caption names the axes' angle.
    session.panel.preset.value = "Gimbal lock danger"  # as the dropdown sets it (tested in-process)
    assert wait_until(lambda: "Near gimbal lock" in session.closeup.lock_caption.text)
    session.reset_camera()
    at_rest(page, session)
    screenshots.take(page, "imu-closeup-gimbal-lock.png")
