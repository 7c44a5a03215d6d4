"""The classroom features in a real browser (issue 18): what viser's own header offers, the
clicker's keys, links to a preset and the presenter view.

One page per test, each checking several things, to keep the browser's time short.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from helpers.browser import plot_font_px, wait_until

from explorer import viser_door
from explorer.scenario import readings
from explorer.scenario.presets import APOLLO13, OPENED_PREFIX
from explorer.scene.framing import PRESENT_SCALE
from explorer.server import page_script

ROOT = Path(__file__).resolve().parents[1]


def body_text(page) -> str:
    return page.locator("body").inner_text()


def _enabled(page, handle) -> bool:
    uuid = viser_door.uuid(handle)
    return bool(page.evaluate(f"() => !document.getElementById('{uuid}').disabled"))


def test_link_header_popup_and_clicker_keys(app, browser):
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    link = f"http://127.0.0.1:{app.port}/preset/apollo13"
    page.goto(link)
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    session = next(iter(app.sessions.values()))
    # The link opened its preset, and the page shows it for a teacher to read out.
    assert session.panel.preset.value == APOLLO13
    assert wait_until(lambda: f"Link to this preset: {link}" in page.locator("body").inner_text())
    # Headless Chromium draws WebGL in software: viser's popup comes, and goes at once.
    assert wait_until(lambda: page.evaluate("() => !!window.__imuSoftwareWebgl"), 20)
    seen = page.evaluate(
        """(title) => ({
          share: document.querySelectorAll('svg.tabler-icon-share').length,
          settings: [...document.querySelectorAll('svg.tabler-icon-adjustments')]
            .map(e => e.closest('button').offsetParent !== null),
          popups: [...document.querySelectorAll('.mantine-Notification-root')]
            .filter(e => e.offsetParent !== null && e.innerText.includes(title)).length,
        })""",
        page_script.SOFTWARE_TITLE,
    )
    assert seen == {"share": 0, "settings": [False], "popups": 0}, seen
    assert page.locator(f"#{page_script.RENDER_NOTE_ID}").inner_text() == page_script.RENDER_NOTE

    # A clicker: PageDown starts the walk-through and steps on, PageUp and Left step back.
    assert session.state.step is None
    page.keyboard.press("PageDown")
    assert wait_until(lambda: session.state.step == 0)
    back = session.panel.buttons.back
    page.keyboard.press("ArrowRight")
    assert wait_until(lambda: session.state.step == 1)
    assert wait_until(lambda: _enabled(page, back))
    page.keyboard.press("PageUp")
    assert wait_until(lambda: session.state.step == 0)
    page.keyboard.press("PageDown")
    assert wait_until(lambda: session.state.step == 1)
    assert wait_until(lambda: _enabled(page, back))
    page.keyboard.press("ArrowLeft")
    assert wait_until(lambda: session.state.step == 0)

    # Open readings: a file of one's own shown as measured; a hostile one refused.
    mode2 = ROOT / "assets" / "examples" / "docked_mode2.json"
    session.walk(None)  # the whole panel again
    page.get_by_text("Open readings", exact=True).first.click()  # the folder
    button = page.locator(f"[id='{viser_door.uuid(session.panel.readings.open_button)}']")

    def upload(name: str, data: bytes) -> None:
        with page.expect_file_chooser() as chooser:
            button.click()
        chooser.value.set_files(
            files=[{"name": name, "mimeType": "application/json", "buffer": data}]
        )

    upload(mode2.name, mode2.read_bytes())
    assert wait_until(lambda: session.panel.preset.value == f"{OPENED_PREFIX}{mode2.name}")
    assert wait_until(lambda: session.state.view.flown is not None)  # the upload's own thread
    assert session.state.view.mode == 2
    assert wait_until(lambda: f"The readings of {mode2.name}, as measured" in body_text(page))
    upload("huge.json", b"[" * (readings.MAX_BYTES + 1))
    assert wait_until(lambda: "larger than the input limit" in body_text(page))
    assert session.panel.preset.value == f"{OPENED_PREFIX}{mode2.name}"


EXTENT_JS = """
(triads) => {
  // Every vertex of the two vehicles' meshes and each shown triad's axis tips, projected by
  // the page's own camera: the box they fill on screen, CSS px.
  const m = window.__viserMutable, cam = m.camera, rect = m.canvas.getBoundingClientRect();
  const pts = [];
  for (const name of ["/docked/csm", "/docked/lm"]) {
    m.nodeRefFromName[name].traverse((o) => {
      const pos = o.geometry && o.geometry.attributes.position;
      if (!pos) return;
      o.updateWorldMatrix(true, false);
      for (let i = 0; i < pos.count; i++) {
        pts.push(o.position.clone().fromBufferAttribute(pos, i).applyMatrix4(o.matrixWorld));
      }
    });
  }
  for (const [name, length] of triads) {
    const o = m.nodeRefFromName[name];
    if (!o || !o.visible) continue;
    o.updateWorldMatrix(true, false);
    for (const tip of [[0, 0, 0], [length, 0, 0], [0, length, 0], [0, 0, length]]) {
      pts.push(o.position.clone().set(...tip).applyMatrix4(o.matrixWorld));
    }
  }
  const xs = [], ys = [];
  for (const p of pts) {
    p.project(cam);
    xs.push(rect.left + (p.x + 1) / 2 * rect.width);
    ys.push(rect.top + (1 - p.y) / 2 * rect.height);
  }
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}
"""


def test_presenter_view_sizes_framing_and_screenshots(app, browser, screenshots):
    from helpers.browser import RENDER_SECONDS, resize
    from test_explorer_labels_browser import check_boxes, frame, open_folder, page_boxes

    from explorer.scenario.tour import Obj
    from explorer.scene.stack_labels import TRIAD_LENGTH

    page = browser.new_page(viewport={"width": 1920, "height": 1080})
    page.goto(f"http://127.0.0.1:{app.port}/preset/apollo16")
    page.wait_for_selector("text=Torquing angles", timeout=60_000)
    session = next(iter(app.sessions.values()))
    reported: list = []
    session.client.camera.on_update(lambda cam: reported.append(np.asarray(cam.position)))
    session.panel.present_box.value = True  # the View folder's toggle, as a click sets it
    assert wait_until(
        lambda: page.evaluate("() => document.documentElement.dataset.imuPresent === '1'")
    )
    session.walk(+1)  # step 1 shows the matrices (in <pre>)
    assert wait_until(lambda: session.state.step == 0)
    measure = """(id) => {
          const panel = document.querySelector('.mantine-Paper-root:has(#' + id + ')');
          const px = (sel) => [...panel.querySelectorAll(sel)]
            .filter(e => e.getClientRects().length > 0 && e.textContent.trim())
            .map(e => parseFloat(getComputedStyle(e).fontSize));
          const r = panel.getBoundingClientRect();
          return {text: px('p'), code: px('pre'), width: r.width, top: r.top,
                  right: window.innerWidth - r.right, below: window.innerHeight - r.bottom};
        }"""

    def sizes_now() -> dict:
        return page.evaluate(measure, page_script.RENDER_NOTE_ID)

    assert wait_until(lambda: (got := sizes_now())["text"] and got["code"]), sizes_now()
    sizes = sizes_now()
    assert min(sizes["text"]) >= 20, sizes
    assert min(sizes["code"]) >= 18, sizes
    assert sizes["width"] >= 600 and 0 <= sizes["right"] < 40, sizes
    assert session.stack.labels.scale == PRESENT_SCALE

    # The stack, its triads and their labels, in the window and clear of the wider panel.
    triads = [
        [f"/docked/platform/{v}", TRIAD_LENGTH[o]]
        for v, o in (("csm", Obj.CSM_PLATFORM), ("lm", Obj.LM_PLATFORM))
    ]
    for width, height in ((1920, 1080), (1280, 720)):
        resize(page, session, width, height)
        # The whole panel in the window (its body scrolls), the walk-through's too.
        assert wait_until(lambda: (got := sizes_now())["top"] >= 0 and got["below"] >= 0), (
            sizes_now()
        )
        frame(page, session, reported)
        boxes, panel, window = page_boxes(page, session, PRESENT_SCALE)
        assert window == [width, height]
        assert {"csm_platform", "lm_platform"} <= set(boxes), boxes
        check_boxes(boxes, panel, window, f"presenter view at {width}x{height}")
        x0, y0, x1, y1 = page.evaluate(EXTENT_JS, triads)
        assert 0 <= x0 and x1 <= panel[0] and 0 <= y0 and y1 <= height, (
            (x0, y0, x1, y1),
            panel,
            width,
            height,
        )
        # Framed, not lost: framed for every attitude, so never filling the free area, but
        # not a speck in it either.
        assert max((x1 - x0) / panel[0], (y1 - y0) / height) > 1 / 3, (x0, y0, x1, y1)
        time.sleep(RENDER_SECONDS)
        screenshots.take(page, f"presenter-{width}x{height}.png")

    # The plot and the map (their own px, from 14 and 13) scale as the panel's text does.
    session.walk(None)  # the whole panel again
    assert wait_until(lambda: session.state.step is None) and session.wait_idle(30)
    # And the whole scene's labels (eigen axes, results, the caption) clear of the panel.
    boxes, panel, window = page_boxes(page, session, PRESENT_SCALE)
    assert {"rv1_csm", "rv2_csm", "eigen_result", "caption"} <= set(boxes), boxes
    check_boxes(boxes, panel, window, "presenter view at 1280x720, not walking")
    session.request("plan")  # as the button does
    assert wait_until(lambda: session.state.plan is not None, 30)
    assert session.wait_idle(30)
    assert wait_until(lambda: page.locator(".uplot").count() > 0, 30)
    assert wait_until(lambda: min(plot_font_px(page, session)) >= 18, 30), plot_font_px(
        page, session
    )
    folder = """() => [...document.querySelectorAll(".mantine-Paper-root")]
        .map((e) => e.textContent.trim())"""
    assert wait_until(lambda: "Accuracy map" in page.evaluate(folder)), page.evaluate(folder)
    open_folder(page, "Accuracy map")
    map_px = """() => [...document.querySelectorAll('.imu-accuracy-map span')]
        .map(e => parseFloat(getComputedStyle(e).fontSize))"""
    assert wait_until(lambda: len(page.evaluate(map_px)) > 10, 30)
    assert wait_until(lambda: min(page.evaluate(map_px)) >= 18), page.evaluate(map_px)
