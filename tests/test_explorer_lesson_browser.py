"""The lesson in a real browser (one page load): at 1280x800, 1024x700 and 800x600 the
walk-through's Next and Back are inside the window at every step of every method, clicked
where they are (a mouse click at their box, no scrolling); the last step's angles are the
readout's row and the solver's; the page opens on the Default preset, says "(custom)"
after a change, and Reset to default and choosing a preset again bring the scenario back.

At 1024x700 and 800x600 only mode 1 is walked (the longest tour; the buttons' place does
not depend on the method), to keep the test to a few minutes.  Screenshots of every step
of every method at 1280x800 (``walkthrough-<method>-<n>.png``) with ``--all-screenshots``;
a plain run takes mode 1's steps 3, 6 and 9, the docs' pictures.
"""

from __future__ import annotations

import re

import numpy as np
from helpers.browser import close_notifications, settle, wait_until
from helpers.explorer_oracle import expected, expected_lsq

from explorer import viser_door
from explorer.scenario import animations
from explorer.scenario.params import Method, Params
from explorer.scenario.presets import DEFAULT, PRESET_NAMES, preset
from explorer.scenario.tour import steps
from explorer.tab.selector import CUSTOM
from solver import DEG

SIZES = ((1280, 800), (1024, 700), (800, 600))
SHORT = {Method.MODE1: "mode1", Method.MODE2: "mode2", Method.LSQ: "lsq"}
SHORT[Method.CONVENTIONAL] = "conventional"
N = r"([-+]?\d+\.\d+)"
ANGLES = re.compile(rf"Y = {N} deg, Z = {N} deg, X = {N} deg")
ROW = re.compile(rf"▶ ([^\n\t|]+?)\s+{N}\s+{N}\s+{N}\s")


def box(page, handle) -> dict:
    """The on-screen box of a button (``getBoundingClientRect``) and the window's size."""
    return page.evaluate(
        """id => { const r = document.getElementById(id).getBoundingClientRect();
        return {x: r.x, y: r.y, right: r.right, bottom: r.bottom,
                w: window.innerWidth, h: window.innerHeight}; }""",
        viser_door.uuid(handle),
    )


def inside(b: dict) -> bool:
    return b["x"] >= 0 and b["y"] >= 0 and b["right"] <= b["w"] and b["bottom"] <= b["h"]


def click_at(page, b: dict) -> None:
    """Click where the button is on screen, as a teacher would (no scrolling first)."""
    page.mouse.click((b["x"] + b["right"]) / 2, (b["y"] + b["bottom"]) / 2)


def oracle(p: Params) -> np.ndarray:
    if p.method is Method.LSQ:
        return expected_lsq(p).lsq.torquing / DEG
    exp = expected(p)
    sol = exp.conventional if p.method is Method.CONVENTIONAL else exp.eigen
    assert sol is not None
    return sol.torquing / DEG


def test_walk_through_and_presets_in_headless_chromium(app, browser, screenshots, monkeypatch):
    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.4)
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.4)
    page = browser.new_page(viewport={"width": SIZES[0][0], "height": SIZES[0][1]})
    page.set_default_timeout(120_000)  # software WebGL on a shared machine can stall the page
    page.goto(f"http://127.0.0.1:{app.port}")
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    session = next(iter(app.sessions.values()))
    assert session.wait_idle()
    close_notifications(page)
    body = page.locator("body")
    selector = page.locator(f"[id='{viser_door.uuid(session.panel.preset)}']")
    h = session.controls.handles
    b = session.panel.buttons

    # First sight: the Default preset, named so, and no "(custom)".
    assert selector.input_value() == DEFAULT.name
    assert f"{DEFAULT.name}:" in body.inner_text()

    for width, height in SIZES:
        page.set_viewport_size({"width": width, "height": height})
        # Every method at the first size (screenshots, numbers); the buttons' places at the
        # others with the longest tour (the layout is the same for every method).
        for method in Method if width == SIZES[0][0] else (Method.MODE1,):
            h["method"].value = method.value
            assert session.wait_idle()
            p = session.params()
            tour = steps(method, p.lsq_attitudes)
            page.get_by_role("button", name="Start the walk-through").click()
            for i in range(len(tour)):
                head = f"Step {i + 1} of {len(tour)}"
                assert wait_until(lambda head=head: head in body.inner_text()), (method, i)
                assert session.wait_idle(30)
                nxt, back = box(page, b.next), box(page, b.back)
                assert inside(nxt) and inside(back), (width, height, method, i, nxt, back)
                text_top = page.get_by_text(head).first.bounding_box()
                assert text_top is not None and 0 <= text_top["y"] < height
                assert page.locator(f"[id='{viser_door.uuid(b.back)}']").is_disabled() == (i == 0)
                front = method is Method.MODE1 and i in (2, 5, 8)  # the docs' three
                if width == SIZES[0][0] and (front or screenshots.every):
                    settle(page)
                    png = screenshots.take(page, f"walkthrough-{SHORT[method]}-{i + 1}.png")
                    if front:
                        screenshots.keep(png, f"walkthrough-{i + 1}.png")
                if i < len(tour) - 1:
                    click_at(page, nxt)
            assert page.locator(f"[id='{viser_door.uuid(b.next)}']").is_disabled()
            if method is Method.MODE1 and width == SIZES[0][0]:  # Back, then Next again
                click_at(page, box(page, b.back))
                head = f"Step {len(tour) - 1} of {len(tour)}"
                assert wait_until(lambda head=head: head in body.inner_text())
                assert session.wait_idle(30)
                click_at(page, box(page, b.next))
                head = f"Step {len(tour)} of {len(tour)}"
                assert wait_until(lambda head=head: head in body.inner_text())
                assert session.wait_idle(30)
            m = ANGLES.findall(session.panel.walk_text.content)
            assert m, session.panel.walk_text.content
            y, z, x = (float(v) for v in m[-1])
            shown = page.get_by_text(re.compile(ANGLES.pattern)).last.inner_text()
            assert ANGLES.search(shown).groups() == m[-1]  # the page shows those numbers
            end = box(page, b.end)
            assert inside(end)
            click_at(page, end)
            assert wait_until(lambda: "Torquing angles" in body.inner_text())
            row = ROW.search(body.inner_text())
            assert row, body.inner_text()
            np.testing.assert_allclose([float(row[k]) for k in (2, 3, 4)], [x, y, z], atol=1e-9)
            np.testing.assert_allclose([x, y, z], oracle(p), atol=6e-5)

    # A change leaves the preset: "(custom)"; Reset to default brings it back.
    page.set_viewport_size({"width": SIZES[0][0], "height": SIZES[0][1]})
    assert wait_until(lambda: selector.input_value() == CUSTOM)  # the method changed
    assert "You changed Method; this is no longer the Default preset." in body.inner_text()
    page.get_by_role("button", name="Reset to default").click()
    assert wait_until(lambda: selector.input_value() == DEFAULT.name)
    assert session.wait_idle() and session.params() == Params()
    # A preset chosen from the list, left, and chosen again: reloaded.
    name = PRESET_NAMES[3]
    for _ in range(2):
        selector.click()
        page.get_by_role("option", name=name, exact=True).click()
        assert wait_until(lambda: session.params() == preset(name).params())
        assert selector.input_value() == name
        h["mis_x"].value = 0.5
        assert wait_until(lambda: selector.input_value() == CUSTOM)
