"""The scene's labels, in-process: every label is on screen beside the panel, none overlaps
another, every eigen axis and triad has one, and one caption states the exaggeration.

The boxes are computed here, not taken from the layout: each label's world position from
the scene handles the server sends (parent pose and label offset), projected with a
three.js-style look-at camera written out below, and sized with the real font Chromium
uses for viser's font stack here (Liberation Sans, metric-compatible with Arial) through
Pillow.  The browser test (test_explorer_labels_browser.py) measures the same in the page.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from helpers.explorer_oracle import quat_matrix
from PIL import ImageFont

from explorer.scenario import animations
from explorer.scenario.params import Method
from explorer.scenario.presets import PRESET_NAMES
from explorer.scenario.tour import tour
from explorer.scene import framing, labels
from explorer.scene.colours import DESIRED
from explorer.scene.meshes import LM_DARK

SIZES = ((1280, 800), (1024, 700), (800, 600))
FOV = 75 * math.pi / 180  # viser's page camera (measured in Chromium: 75.0 deg)
FONT = Path("/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf")
PANEL_CSS_PX = 400.0  # viser's panel: 385 px wide, 15 px from the right edge (measured)


def label_nodes(stack) -> dict[str, object]:
    """Each label key's parent node (the nodes a label is a child of)."""
    return {
        "csm_platform": stack.csm_platform,
        "lm_platform": stack.lm_platform,
        "lm_desired": stack.lm_desired,
        "eigen_result": stack.eigen_result,
        "conventional_result": stack.conventional_result,
        "caption": stack.caption,
        **{obj.value: node for obj, node in stack.eigen.items()},
        "frame": stack.frame,
        "csm_nb": stack.csm_nb,
        "lm_nb": stack.lm_nb,
    }


def project(point: np.ndarray, eye: np.ndarray, target: np.ndarray, w: float, h: float):
    """A three.js PerspectiveCamera (up +Z) looking from ``eye`` at ``target``: CSS px."""
    back = (eye - target) / np.linalg.norm(eye - target)  # camera +Z
    x_axis = np.cross([0.0, 0.0, 1.0], back)
    x_axis /= np.linalg.norm(x_axis)
    y_axis = np.cross(back, x_axis)
    c = np.array([x_axis, y_axis, back]) @ (point - eye)
    f = 1.0 / math.tan(FOV / 2)
    ndc = np.array([f * h / w * c[0] / -c[2], f * c[1] / -c[2]])
    return np.array([(ndc[0] + 1) / 2 * w, (1 - ndc[1]) / 2 * h])


def boxes(session, w: float, h: float) -> dict[str, tuple[float, float, float, float]]:
    """Every shown label's box on screen for the framed camera at ``w`` x ``h``."""
    stack = session.stack
    eye, target = framing.camera_pose(framing.DOCKED, w, h, FOV, stack.labels.widest())
    stack.labels.place(labels.View(eye, target, np.array([0.0, 0.0, 1.0]), FOV, w, h))
    font = ImageFont.truetype(str(FONT), 12)
    ascent, descent = font.getmetrics()
    line = ascent + descent
    out = {}
    nodes = label_nodes(stack)
    for key in stack.labels.shown():
        node, handle = nodes[key], stack.labels.handle(key)
        if not (node.visible and stack.root.visible):
            continue
        world = quat_matrix(np.asarray(node.wxyz)) @ np.asarray(handle.position) + node.position
        x, y = project(world, eye, target, w, h)
        rows = handle.text.split("\n")
        width = max(font.getlength(r) for r in rows) + 0.2 * line
        out[key] = (x, y, x + width, y + line * len(rows) + 0.2 * line)
    return out


def assert_laid_out(got: dict, w: float, h: float, where: str) -> None:
    right = w - PANEL_CSS_PX if w >= framing.NARROW_PX else w
    for key, (x0, y0, x1, y1) in got.items():
        assert 0 <= x0 and x1 <= right and 0 <= y0 and y1 <= h, (where, key, (x0, y0, x1, y1))
    keys = list(got)
    for i, a in enumerate(keys):
        for b in keys[i + 1 :]:
            (a0, b0, a1, b1), (c0, d0, c1, d1) = got[a], got[b]
            assert not (a0 < c1 and c0 < a1 and b0 < d1 and d0 < b1), (where, a, b)


@pytest.mark.slow
def test_no_label_is_cut_or_overlaps_in_any_preset(session):
    for name in PRESET_NAMES:
        session.panel.preset.value = name
        assert session.wait_idle()
        for w, h in SIZES:
            got = boxes(session, w, h)
            assert_laid_out(got, w, h, f"{name} {w}x{h}")
            # Every triad and eigen axis drawn has its label.
            eigen = (obj.value for obj in session.stack.eigen)
            for key in ("csm_platform", "lm_platform", "lm_desired", *eigen):
                assert key in got, (name, key)


@pytest.mark.slow
@pytest.mark.parametrize("method", list(Method), ids=lambda m: m.name)
def test_no_label_is_cut_or_overlaps_in_any_walk_through_step(session, monkeypatch, method):
    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.05)
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.05)
    session.panel.preset.value = (
        "Mode 2, X-axis assumption violated" if method is Method.MODE2 else "Tunnel flex"
    )
    assert session.wait_idle()
    session.controls.handles["method"].value = method.value  # each method has its own walk-through
    assert session.wait_idle()
    for i in range(len(tour(session.params()))):
        session.walk(+1)
        assert session.wait_idle()
        for w, h in SIZES:
            assert_laid_out(boxes(session, w, h), w, h, f"{method.name} step {i + 1} {w}x{h}")


def test_the_default_page_labels_rv2_and_states_the_exaggeration_once(session):
    got = boxes(session, 1280, 800)
    assert {"rv1_csm", "rv2_csm", "rv1_lm", "rv2_lm"} <= set(got)
    texts = [session.stack.labels.handle(k).text for k in got]
    assert sum("drawn x" in t for t in texts) == 1, texts
    assert session.stack.labels.handle("caption").text == "errors drawn x40"
    assert all(t in ("eigen result", "conventional result") for t in texts if "result" in t)


def test_the_caption_sits_beside_the_lm_imu_and_names_a_capped_factor(session):
    session.panel.preset.value = "Large navigation-base misalignment"  # 7.1 deg: x40 is capped
    assert session.wait_idle()
    caption = session.stack.labels.handle("caption").text
    # The conventional transfer is off by the misalignment, |(3, -4, 5)| = 7.07 deg: x40 would
    # wrap around, so the cap draws it at 60 deg, a factor 60 / 7.07 = 8.
    p = session.params()
    mis = math.sqrt(p.mis_x**2 + p.mis_y**2 + p.mis_z**2)
    assert caption.startswith("errors drawn x40\n"), caption
    assert f"conventional x{60 / mis:.0f}" in caption and "capped at 60 deg" in caption
    assert "eigen x" not in caption  # the eigen answer's error is small: not capped
    w, h = 1280, 800
    got = boxes(session, w, h)
    eye, target = framing.camera_pose(framing.DOCKED, w, h, FOV, session.stack.labels.widest())
    lm_imu = project(np.asarray(session.stack.lm_platform.position), eye, target, w, h)
    x0, y0, x1, y1 = got["caption"]
    gap = math.hypot(max(x0 - lm_imu[0], 0, lm_imu[0] - x1), max(y0 - lm_imu[1], 0, lm_imu[1] - y1))
    assert gap < 40, (gap, got["caption"], lm_imu)


def test_desired_is_told_apart_from_the_landing_gear():
    # A different colour (far apart in RGB) and a different style (dashed, not a solid mesh).
    assert np.linalg.norm(np.subtract(DESIRED, LM_DARK)) > 100
