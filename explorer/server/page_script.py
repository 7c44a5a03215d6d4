"""What the explorer's page runs besides viser's client: a script sent to each tab.

viser 1.1 has no option to hide its developer settings (the ``tabler-icon-adjustments``
button opens the scene tree), none for its "Software WebGL rendering detected" popup, and
no key bindings.  It can run a script in a tab (how viser itself loads plotly:
:func:`explorer.viser_door.run_javascript`); this module writes that script.  The browser
tests check that each part still holds on the pinned viser.
"""

from __future__ import annotations

import json

from .. import viser_door
from ..scene.framing import PRESENT_PANEL_PX, PRESENT_SCALE
from ..tab.panel import RENDER_NOTE_ID
from ..tab.session import Session

SOFTWARE_TITLE = "Software WebGL rendering detected"
"""The title of viser's popup on a machine that draws WebGL without a GPU."""
RENDER_NOTE = "No GPU here: the scene is drawn in software, a few frames a second, but drawn right."
"""What the panel line (:data:`~explorer.tab.panel.RENDER_NOTE_ID`) says instead."""
SETTINGS_ICON = "tabler-icon-adjustments"
PANEL_CHROME_REM = 6.5
"""Presenter view: the panel's header and its margins above and below, rem (before the
scale): what its scrolling body leaves of the window's height."""
NEXT_KEYS = ("PageDown", "ArrowRight")
BACK_KEYS = ("PageUp", "ArrowLeft")
"""What presentation clickers send: forward, back."""

_SCRIPT = """
(() => {
  const cfg = %(cfg)s;
  if (window.__imuPage) { window.__imuPage.cfg = cfg; window.__imuPage.apply(); return; }
  const page = { cfg };
  window.__imuPage = page;
  const style = document.createElement("style");
  document.head.appendChild(style);
  page.apply = () => {
    style.textContent = (page.cfg.dev ? "" :
      "button:has(svg." + page.cfg.settingsIcon + ") { display: none !important; }")
      + ".mantine-Notifications-root { display: none !important; }"
      + (page.cfg.present ? ":root { --mantine-scale: " + page.cfg.scale + " !important; } "
        + ".mantine-Paper-root:has(#" + page.cfg.noteId + ") { width: " + page.cfg.panelPx
        + "px !important; max-width: 50vw !important; left: auto !important; right: 1em !important; }"
        // viser caps the panel's scrolling body at the window's height less its header, in
        // px, which Mantine writes as rem times --mantine-scale: scaled, the cap outgrew the
        // window and the panel's lower part could not be reached.  The window less the
        // scaled header and margins instead.
        + ".mantine-Paper-root:has(#" + page.cfg.noteId + ") div[style*='max-height']"
        + ":has(.mantine-ScrollArea-root) { max-height: calc(100vh - " + page.cfg.chromeRem
        + "rem * var(--mantine-scale)) !important; }" : "");
    document.documentElement.dataset.imuPresent = page.cfg.present ? "1" : "";
  };
  page.apply();
  // viser's notifications (this app sends none of its own) are hidden by the style above;
  // the software-WebGL one, which comes once soon after the scene starts, becomes the panel
  // line.  Polled, not observed: nothing here writes to the page while viser renders it.
  let polls = 0;
  const software = setInterval(() => {
    polls += 1;
    const title = [...document.querySelectorAll(".mantine-Notification-title")]
      .find((t) => t.textContent.startsWith(page.cfg.softwareTitle));
    const note = document.getElementById(page.cfg.noteId);
    if (title && note) {
      note.textContent = page.cfg.note;
      window.__imuSoftwareWebgl = true;
    }
    if ((title && note) || polls > 120) clearInterval(software);
  }, 500);
  const click = (id) => {
    const el = id && document.getElementById(id);
    const button = el && (el.tagName === "BUTTON" ? el : el.querySelector("button"));
    if (!button || button.disabled || button.offsetParent === null) return false;
    button.click();
    return true;
  };
  // The scene's size in CSS px, which labels are measured in: viser's camera message gives
  // the render size, which is the CSS size times the device pixel ratio (2 on a HiDPI
  // screen) times viser's own scale when frames are slow (0.75 to 1).
  let reported = "";
  const report = () => {
    const m = window.__viserMutable, c = m && m.canvas;
    if (!c || !m.sendMessage || !c.clientWidth || !c.clientHeight) return;
    const size = c.clientWidth + "x" + c.clientHeight;
    if (size === reported) return;
    reported = size;
    m.sendMessage({type: "GuiUpdateMessage", uuid: page.cfg.viewportUuid, updates: {value: size}});
  };
  setInterval(report, 250);
  window.addEventListener("keydown", (event) => {
    const t = event.target;
    if (t && (t.isContentEditable || ["INPUT", "TEXTAREA", "SELECT"].includes(t.tagName)
        || t.getAttribute("role") === "slider")) return;
    const ids = page.cfg.buttons;
    let done = false;
    if (page.cfg.nextKeys.includes(event.key)) done = click(ids.next) || click(ids.start);
    else if (page.cfg.backKeys.includes(event.key)) done = click(ids.back);
    if (done) { event.preventDefault(); event.stopImmediatePropagation(); }
  }, true);
})();
"""


def script(*, dev: bool, buttons: dict[str, str], viewport: str, present: bool = False) -> str:
    """The tab's script: ``dev`` keeps viser's developer settings; ``buttons`` holds the
    element ids of the walk-through's ``next``, ``back`` and ``start`` buttons; ``viewport``
    is the uuid of the hidden text input the page reports its scene's CSS size to
    (:func:`css_size`); ``present`` scales the panel for a projector (sent again, it only
    changes that)."""
    cfg = {
        "dev": dev,
        "present": present,
        "scale": PRESENT_SCALE,
        "panelPx": PRESENT_PANEL_PX,
        "chromeRem": PANEL_CHROME_REM,
        "settingsIcon": SETTINGS_ICON,
        "softwareTitle": SOFTWARE_TITLE,
        "noteId": RENDER_NOTE_ID,
        "note": RENDER_NOTE,
        "buttons": buttons,
        "viewportUuid": viewport,
        "nextKeys": list(NEXT_KEYS),
        "backKeys": list(BACK_KEYS),
    }
    return _SCRIPT % {"cfg": json.dumps(cfg)}


def send(session: Session, present: bool, *, dev: bool = False) -> None:
    """Send ``session``'s tab its script (``dev``: viser's developer settings kept; the
    walk-through's buttons and the scene-size report bound to its widgets)."""
    b = session.panel.buttons
    ids = {
        name: viser_door.uuid(h)
        for name, h in (("next", b.next), ("back", b.back), ("start", b.walk))
    }
    source = script(
        dev=dev, buttons=ids, viewport=viser_door.uuid(session.panel.css_size), present=present
    )
    viser_door.run_javascript(session.gui, source)
