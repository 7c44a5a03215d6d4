"""Labels, plots and the flown tables in a real browser, read from the page.

One page, every preset at 1280x800, 1024x700 and 800x600: each label's box is computed
in the page, from the three.js scene and camera (``window.__viserMutable``: the label's
parent node's world transform and the label's offset in it, both as the page has them,
projected by the page's own camera) and the text measured with
the page's canvas in viser's label font, 12 px per em and the box padding of viser's
``labelLayout.ts``.  No box may cross the control panel (its DOM rectangle) or the window
edge, and no two may intersect.  Then the plots' font sizes (computed styles) and the
flown presets' numbers as the page shows them.  Screenshots: ``preset-<name>.png`` for
every preset at 1280x800 and ``accuracy-map.png`` (and, for its own record only,
``explorer-plan-plot.png``).
"""

from __future__ import annotations

import re

import numpy as np
from helpers.browser import close_notifications, plot_font_px, resize, settle, wait_until
from test_explorer_flown_tables import check_apollo13, check_apollo16

from explorer.scenario.presets import APOLLO13, APOLLO16, PRESET_NAMES
from explorer.text.legends import APP_NAME

SIZES = ((1280, 800), (1024, 700), (800, 600))
LABEL_FONT = (
    '-apple-system, BlinkMacSystemFont, "Segoe UI", "Roboto", "Helvetica Neue", Arial, '
    "sans-serif"
)  # viser's LABEL_FONT_STACK (client/src/label/GlyphAtlas.ts)

BOXES_JS = """
([items, font, scale]) => {
  const m = window.__viserMutable;
  const cam = m.camera, canvas = m.canvas;
  const rect = canvas.getBoundingClientRect();
  const ctx = document.createElement("canvas").getContext("2d");
  ctx.font = `${12 * scale}px ${font}`;  // viser's 12 px label font, times its scale
  const probe = ctx.measureText("Mg");
  const line = probe.fontBoundingBoxAscent + probe.fontBoundingBoxDescent;
  const pad = 0.2 * line;
  const out = {};
  for (const [key, name, text] of items) {
    // A label is GPU-instanced text, not a three.js object: its parent node is, and the
    // label sits at its offset in the parent's frame (the page's pose data).
    const parent = name.slice(0, name.lastIndexOf("/"));
    const obj = m.nodeRefFromName[parent];
    const pose = m.nodePoseData[name];
    if (!obj || !pose) { out[key] = null; continue; }
    const local = pose.position;
    obj.updateWorldMatrix(true, false);
    let visible = obj.visible;
    obj.traverseAncestors((a) => { if (!a.visible) visible = false; });
    const p = obj.position.clone().set(...local).applyMatrix4(obj.matrixWorld);
    p.project(cam);
    const x = rect.left + (p.x + 1) / 2 * rect.width;
    const y = rect.top + (1 - p.y) / 2 * rect.height;
    const rows = text.split("\\n");
    const w = Math.max(...rows.map((r) => ctx.measureText(r).width)) + pad;
    out[key] = {visible, local, box: [x, y, x + w, y + line * rows.length + pad]};
  }
  let panel = [...document.querySelectorAll("button")].find(
    (b) => b.textContent.trim() === "Docked (1969)");
  while (panel.parentElement &&
         panel.parentElement.getBoundingClientRect().width < 0.9 * window.innerWidth) {
    panel = panel.parentElement;
  }
  const r = panel.getBoundingClientRect();
  return {out, panel: [r.left, r.top, r.right, r.bottom],
          window: [window.innerWidth, window.innerHeight]};
}
"""


def slug(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")


def page_boxes(page, session, scale: float = 1.0) -> tuple[dict, list[float], list[float]]:
    """Each shown label's box on the page (labels drawn at ``scale`` times 12 px), the
    panel's rectangle and the window's size."""
    stack = session.stack
    handles = {key: stack.labels.handle(key) for key in stack.labels.shown()}
    items = [[key, h.name, h.text] for key, h in handles.items()]

    def caught_up() -> bool:  # the page has every label where the server last put it
        got = page.evaluate(BOXES_JS, [items, LABEL_FONT, scale])["out"]
        return all(
            got[k] is not None and np.allclose(got[k]["local"], h.position, atol=1e-4)
            for k, h in handles.items()
        )

    assert wait_until(caught_up, 90)
    settle(page)  # and has drawn a frame with the poses
    got = page.evaluate(BOXES_JS, [items, LABEL_FONT, scale])
    boxes = {k: v["box"] for k, v in got["out"].items() if v is not None and v["visible"]}
    return boxes, got["panel"], got["window"]


def check_boxes(boxes: dict, panel: list[float], window: list[float], where: str) -> None:
    width, height = window
    px0, py0, px1, py1 = panel
    for key, (x0, y0, x1, y1) in boxes.items():
        assert 0 <= x0 and x1 <= width and 0 <= y0 and y1 <= height, (where, key, x0, y0, x1, y1)
        crosses = x0 < px1 and px0 < x1 and y0 < py1 and py0 < y1
        assert not crosses, (where, key, (x0, y0, x1, y1), panel)
    keys = list(boxes)
    for i, a in enumerate(keys):
        for b in keys[i + 1 :]:
            (a0, b0, a1, b1), (c0, d0, c1, d1) = boxes[a], boxes[b]
            assert not (a0 < c1 and c0 < a1 and b0 < d1 and d0 < b1), (where, a, b, boxes)


def frame(page, session, reported: list) -> None:
    """Frame the scene for the page's size; wait until the page has the camera and labels."""
    before = np.array(session.client.camera.position)
    session.reset_camera()
    want = np.asarray(session.client.camera.position)
    if not np.allclose(before, want, atol=1e-3):  # moved: wait for the page to report it

        def heard() -> bool:
            return bool(reported) and np.allclose(reported[-1], want, atol=1e-3)

        # A slow software-WebGL page can miss one camera update: send it again, as resize does.
        for _ in range(3):
            if wait_until(heard, 20):
                break
            session.reset_camera()
        assert heard(), (reported[-1:], want)
    assert session.wait_idle(30)


def open_folder(page, title: str) -> None:
    """Click a collapsed GUI folder's title (viser draws it as a Mantine Paper)."""
    page.evaluate(
        """(title) => [...document.querySelectorAll(".mantine-Paper-root")]
            .find((e) => e.textContent.trim() === title).click()""",
        title,
    )


def open_page(app, browser, width: int, height: int, scale: float = 1.0):
    page = browser.new_page(viewport={"width": width, "height": height}, device_scale_factor=scale)
    page.set_default_timeout(120_000)  # software WebGL on a shared machine: screenshots wait
    page.goto(f"http://127.0.0.1:{app.port}")
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    session = next(iter(app.sessions.values()))
    assert session.wait_idle()
    close_notifications(page)
    reported: list = []
    session.client.camera.on_update(lambda cam: reported.append(np.asarray(cam.position)))
    return page, session, reported


def test_labels_stay_on_screen_and_apart_in_every_preset_and_size(app, browser, screenshots):
    page, session, reported = open_page(app, browser, *SIZES[0])
    body = page.locator("body")
    for width, height in SIZES:
        resize(page, session, width, height)
        for name in PRESET_NAMES:
            session.panel.preset.value = name
            assert session.wait_idle(30)
            frame(page, session, reported)
            boxes, panel, window = page_boxes(page, session)
            assert window == [width, height]
            assert {"csm_platform", "lm_platform", "lm_desired", "caption"} <= set(boxes), boxes
            check_boxes(boxes, panel, window, f"{name} at {width}x{height}")
            if (width, height) == SIZES[0]:
                page.evaluate("document.querySelectorAll('*').forEach(e => { e.scrollTop = 0; })")
                if name in (APOLLO13, APOLLO16):  # the table under the preset's text
                    page.get_by_text("Noun 20", exact=False).first.scroll_into_view_if_needed()
                    text = body.inner_text()
                    (check_apollo13 if name == APOLLO13 else check_apollo16)(text)
                settle(page)
                screenshots.take(page, f"preset-{slug(name)}.png")


def test_a_hidpi_screen_is_framed_and_labelled_in_css_px(app, browser):
    # A laptop's HiDPI screen draws 2 render px per CSS px, and viser's camera message gives
    # render px; the labels are 12 CSS px, so the server must frame and lay them out in CSS
    # px (it framed for a window twice as large, and laid labels out half their size).
    page, session, reported = open_page(app, browser, 1280, 800, scale=2.0)
    assert wait_until(lambda: session.camera.css_size == (1280.0, 800.0), 40), (
        session.camera.css_size
    )
    assert session.client.camera.image_width >= 1.4 * 1280  # 2x, or 1.5x when frames are slow
    frame(page, session, reported)
    view = session.camera.label_view()
    assert (view.width, view.height) == (1280.0, 800.0)
    boxes, panel, window = page_boxes(page, session)
    assert window == [1280, 800]
    assert {"csm_platform", "lm_platform", "lm_desired", "caption"} <= set(boxes), boxes
    check_boxes(boxes, panel, window, "Default at 1280x800, 2 px per CSS px")


def test_plots_use_real_fonts_of_12_px_or_more(app, browser, screenshots):
    page, session, _ = open_page(app, browser, 1280, 800)
    # The accuracy map: every tick and axis label is text of 12 px or more.
    open_folder(page, "Accuracy map")
    assert wait_until(lambda: page.locator(".imu-accuracy-map span").count() > 10, 30)
    sizes = page.eval_on_selector_all(
        ".imu-accuracy-map span",
        "els => els.map(e => [e.textContent, parseFloat(getComputedStyle(e).fontSize)])",
    )
    words = [t for t, _ in sizes]
    assert "theta, deg" in words and "phi, deg" in words and "arcsec" in words
    assert min(px for _, px in sizes) >= 12, sizes
    page.eval_on_selector(".imu-accuracy-map", "e => e.scrollIntoView({block: 'center'})")
    settle(page)
    screenshots.take(page, "accuracy-map.png")
    # The plan's |MGA| plot: viser's uPlot, its legend in the page's font, its axes' fonts.
    session.request("plan")  # as the button does (the button is tested elsewhere)
    assert wait_until(lambda: session.state.plan is not None, 30)
    assert session.wait_idle(30)
    assert wait_until(lambda: page.locator(".uplot").count() > 0, 30)
    title = page.eval_on_selector_all(
        "span",
        """els => els.filter((e) => e.style.color && /CSM|LM|the limit/.test(e.textContent))
            .map((e) => [e.textContent, parseFloat(getComputedStyle(e).fontSize)])""",
    )
    assert [t for t, _ in title] == ["CSM solid blue", "LM dashed orange", "the limit red"], title
    assert min(px for _, px in title) >= 12, title
    # Drawn on the plot's canvas in these fonts: the normal view's, not the presenter view's.
    assert wait_until(lambda: plot_font_px(page, session))
    assert all(12 <= px < 18 for px in plot_font_px(page, session)), plot_font_px(page, session)
    height = page.eval_on_selector(".uplot canvas", "e => e.getBoundingClientRect().height")
    assert height >= 250, height
    page.eval_on_selector(".uplot", "e => e.scrollIntoView({block: 'center'})")
    settle(page)
    screenshots.take(page, "explorer-plan-plot.png", docs=False)  # docs': test_explorer_browser
    assert APP_NAME == page.title()
