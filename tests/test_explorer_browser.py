"""The explorer in a real browser: Debian's headless Chromium driven by playwright.

The default page teaches its point (the conventional residual is at least 10 times the
eigen residual, read from the page), the tab is titled with the app's name, the legend
is there, the tabs switch what is drawn, and the torqued platform survives Play.
Screenshots are taken at three window sizes (``pytest --update-screenshots`` writes them
into docs/); the walk-through is test_explorer_lesson_browser.py's.
"""

from __future__ import annotations

import re

import numpy as np
from helpers.browser import close_notifications, resize, settle, wait_until
from helpers.explorer_oracle import expected, quat_matrix

from explorer import viser_door
from explorer.scenario import animations
from explorer.tab.state import Screen
from explorer.text.legends import APP_NAME
from solver import DEG

SIZES = ((1280, 800), (1024, 700), (800, 600))
NUMBER = r"([-+]?\d+\.\d+)"
ROW = re.compile(
    rf"(Eigen vector, mode \d|Conventional)\s+{NUMBER}\s+{NUMBER}\s+{NUMBER}\s+{NUMBER}"
)


def residuals(text: str) -> dict[str, float]:
    """{"eigen": arcsec, "conventional": arcsec} from the readout table as the page shows it."""
    out = {}
    for m in ROW.finditer(text):
        out["conventional" if m[1] == "Conventional" else "eigen"] = float(m[5])
    return out


def eigen_angles(text: str) -> np.ndarray | None:
    m = next((m for m in ROW.finditer(text) if m[1].startswith("Eigen")), None)
    return None if m is None else np.array([float(m[i]) for i in (2, 3, 4)])


def test_explorer_in_headless_chromium(app, browser, screenshots, monkeypatch):
    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.4)  # Play and Torque: no waiting
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.4)
    page = browser.new_page(viewport={"width": SIZES[0][0], "height": SIZES[0][1]})
    page.goto(f"http://127.0.0.1:{app.port}")
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    assert page.title() == APP_NAME
    session = next(iter(app.sessions.values()))
    assert session.wait_idle()
    body = page.locator("body")

    def text() -> str:
        return body.inner_text()

    assert wait_until(lambda: "eigen" in residuals(text()))
    # The point of the page, on first sight: the conventional transfer is 10x worse.
    res = residuals(text())
    assert res["conventional"] >= 10 * res["eigen"], res
    assert "assumes nominal docking and is off by" in text()
    shown = eigen_angles(text())
    np.testing.assert_allclose(shown, expected(session.params()).eigen.torquing / DEG, atol=6e-5)
    assert "Legend" in text()
    for name in ("desired", "eigen result", "conventional result", "RV1", "RV2"):
        assert name in text()
    close_notifications(page)

    # A slider moved with the keyboard changes the readout to the solver's answer (three
    # steps of 0.1 deg: each press is a full update and a software-WebGL frame, about 2 s).
    thumb = page.locator(
        f"[id='{viser_door.uuid(session.controls.handles['iga1'])}'] [role=slider]"
    )
    thumb.focus()
    for _ in range(3):
        thumb.press("ArrowRight")
    assert wait_until(lambda: abs(session.params().value("iga1") - 20.3) < 1e-9)
    assert session.wait_idle()
    want = expected(session.params()).eigen.torquing / DEG
    assert not np.allclose(want, shown, atol=1e-4), "the slider must change the answer"
    assert wait_until(
        lambda: (got := eigen_angles(text())) is not None and np.allclose(got, want, atol=6e-5)
    )
    thumb.blur()

    # Back to the page as it opens (the docs' pictures show the Default preset).
    page.get_by_role("button", name="Reset to default").click()
    page.mouse.move(5, 5)  # no hint left hovering over the screenshots
    assert wait_until(lambda: abs(session.params().value("iga1") - 20.3) > 1e-9)
    assert session.wait_idle()
    assert wait_until(lambda: "(custom)" not in text())

    # The three window sizes: the stack is framed beside the panel at each.
    for width, height in SIZES:
        resize(page, session, width, height)
        session.reset_camera()
        page.evaluate("document.querySelectorAll('*').forEach(e => { e.scrollTop = 0; })")
        settle(page)
        screenshots.take(page, f"explorer-{width}x{height}.png")
    page.set_viewport_size({"width": SIZES[0][0], "height": SIZES[0][1]})

    # Torque, then Play: the platform stays torqued and the readout says so.
    page.get_by_role("button", name="Torque LM platform").click()
    assert wait_until(lambda: "torqued by the eigen vector method" in text())
    torqued = np.array(session.stack.lm_platform.wxyz)
    served = session.actions.drawn
    page.get_by_role("button", name="Play maneuver").click()
    # The click reaches the server when the page sends it: wait until Play is being served
    # (the worker counts the draw, then plays), then until it is done, then for the page.
    assert wait_until(lambda: session.actions.drawn > served, 60)
    assert session.wait_idle(60)
    assert wait_until(lambda: "torqued by the eigen vector method" in text())
    np.testing.assert_allclose(session.stack.lm_platform.wxyz, torqued, atol=1e-12)
    r = expected(session.params()).readings
    drawn = quat_matrix(np.asarray(torqued)).T
    assert np.abs(drawn - r.refsmmat_lm).max() > 1e-3  # not the untorqued platform

    # Two tabs, two scenes: the switch changes what is drawn and what the panel says.
    assert session.wait_idle()
    page.evaluate("document.querySelectorAll('*').forEach(e => { e.scrollTop = 0; })")
    settle(page)
    docked = page.screenshot()
    page.get_by_role("button", name=Screen.STARS.value).click()
    assert wait_until(lambda: "Two-star fine alignment (Shuttle, 1972)" in text())
    assert session.sky.root.visible and not session.stack.root.visible
    assert "Torquing angles" not in text()
    page.get_by_role("button", name="Torque platform").click()
    assert wait_until(lambda: "torqued by the 1972 solution" in text())
    settle(page)
    stars = page.screenshot()  # two-stars.png: test_explorer_scenes_browser.py
    assert stars != docked
    page.get_by_role("button", name=Screen.DOCKED.value).click()
    assert wait_until(lambda: "Torquing angles" in text())
    assert session.stack.root.visible and not session.sky.root.visible


def test_plan_maneuvers_in_headless_chromium(app, browser, screenshots):
    """The "Plan maneuvers" button from the page: the attitudes change to the plan's and stay
    (the page does not snap them to the sliders' steps), the plan and its |MGA| plot show."""
    page = browser.new_page(viewport={"width": SIZES[0][0], "height": SIZES[0][1]})
    page.goto(f"http://127.0.0.1:{app.port}")
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    session = next(iter(app.sessions.values()))
    assert session.wait_idle()
    close_notifications(page)
    page.get_by_role("button", name="Plan maneuvers").click()
    assert wait_until(lambda: session.state.plan is not None)
    assert session.wait_idle(30)
    plan = session.state.plan
    assert plan is not None
    body = page.locator("body")
    assert wait_until(lambda: "Largest |MGA| along each maneuver" in body.inner_text())
    # The plan's table from its header, then the plot: the folder's title at the top.
    page.get_by_text("Maneuver plan", exact=True).first.evaluate(
        "e => e.scrollIntoView({block: 'start'})"
    )
    settle(page)
    screenshots.take(page, "explorer-plan.png")
    p = session.params()
    for key, value in plan.changes.items():
        assert p.value(key) == value, key
    # Then the plan's dispersion, from its button below the plot: the table shows on the page.
    page.get_by_role("button", name="Dispersion of this plan").click()
    assert wait_until(lambda: "P(> 60 arcsec)" in body.inner_text(), timeout=60)
    assert session.wait_idle(30)
    assert "least squares" in body.inner_text() and session.last_error is None
    page.get_by_text("Residual LM platform error after torquing").scroll_into_view_if_needed()
    settle(page)
    screenshots.take(page, "explorer-plan-dispersion.png")
