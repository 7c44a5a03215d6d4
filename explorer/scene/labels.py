"""Where the 3D labels go on screen: pure geometry, no viser.

viser 1.1 draws a label as GPU-instanced text on a white box, 12 CSS px per em at
``font_screen_scale=1`` whatever the camera distance, its top-left corner at the
label's 3D position (``anchor="top-left"``), the box padded by 0.2 line heights
(``labelLayout.ts`` in viser's client).  So a label's box on screen follows from
the camera pose the page reports and the text's length.  :func:`place` puts each
label next to its object, inside the part of the window the control panel leaves
free and clear of every label placed before it, and returns the 3D point where
its top-left corner must go.

Text widths are estimated from Arial's advance widths (Chromium's fallback for
viser's font stack is Arial, Liberation Sans or DejaVu Sans), made 12 % wider so
that the estimate covers DejaVu Sans, the widest of them: a box is never smaller
than the one drawn.  Screen sizes are CSS px; the camera's image size is taken as
CSS px (device pixel ratio 1, as on a classroom projector).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache, cached_property

import numpy as np
import numpy.typing as npt

from .framing import DEFAULT_VIEWPORT, Frame, camera_pose, panel_px

FloatArray = npt.NDArray[np.float64]

EM_PX = 12.0
"""A screen-space label's em at ``font_screen_scale=1``, CSS px (viser's SCREEN_EM_CSS_PX)."""
LINE_EM = 1.17
"""Line height (font ascent + descent) in em: DejaVu Sans 1.164, Arial 1.149."""
PAD_LINES = 0.2
"""The white box's padding, in line heights, all sides together (BACKGROUND_PADDING_FRACTION)."""
WIDTH_MARGIN = 1.12
"""Estimated widths are Arial's times this (DejaVu Sans is about 10 % wider)."""
GAP_PX = 3.0
"""Space kept between two labels, and between a label and the window or the panel."""
EDGE_PX = 4.0

# Arial's advance widths, 1/1000 em, for the printable ASCII characters (32-126).
_ARIAL = (
    "278 278 355 556 556 889 667 191 333 333 389 584 278 333 278 278 556 556 556 556 556 556 "
    "556 556 556 556 278 278 584 584 584 556 1015 667 667 722 722 667 611 778 722 278 500 667 "
    "556 833 722 778 667 778 722 667 611 722 667 944 667 667 611 278 278 278 469 556 333 556 "
    "556 500 556 556 278 556 556 222 222 500 222 833 556 556 556 556 333 500 278 556 500 722 "
    "500 500 500 334 260 334 584"
)
_ADVANCE = {chr(32 + i): int(w) / 1000.0 for i, w in enumerate(_ARIAL.split())}


def text_width_px(text: str, scale: float = 1.0) -> float:
    """Estimated advance width of one line of ``text``, CSS px (never below the drawn one)."""
    em = EM_PX * scale
    return sum(_ADVANCE.get(ch, 1.0) for ch in text) * em * WIDTH_MARGIN


def box_size(text: str, scale: float = 1.0) -> tuple[float, float]:
    """(width, height) of a label's white box on screen, CSS px."""
    lines = text.split("\n")
    line = LINE_EM * EM_PX * scale
    pad = PAD_LINES * line
    return max(text_width_px(t, scale) for t in lines) + pad, line * len(lines) + pad


@dataclass(frozen=True)
class Rect:
    """A screen rectangle, CSS px, y down."""

    x0: float
    y0: float
    x1: float
    y1: float

    def intersects(self, other: Rect) -> bool:
        return (
            self.x0 < other.x1 and other.x0 < self.x1 and self.y0 < other.y1 and other.y0 < self.y1
        )

    def inside(self, other: Rect) -> bool:
        return (
            self.x0 >= other.x0
            and self.y0 >= other.y0
            and self.x1 <= other.x1
            and self.y1 <= other.y1
        )


def free_area(width: float, height: float, presenting: bool = False) -> Rect:
    """The part of a ``width`` x ``height`` window the control panel leaves free."""
    right = width - panel_px(width, presenting)
    return Rect(EDGE_PX, EDGE_PX, right - EDGE_PX, height - EDGE_PX)


@dataclass(frozen=True)
class View:
    """A perspective camera as the page draws it: pose, vertical field of view, size."""

    position: FloatArray
    look_at: FloatArray
    up: FloatArray
    fov: float  # vertical, radians
    width: float  # CSS px
    height: float

    @cached_property
    def _basis(self) -> tuple[FloatArray, FloatArray, FloatArray, float]:
        """Forward, right, up (unit, world) and tan(fov / 2)."""
        f = self.look_at - self.position
        f = f / math.sqrt(float(f @ f))
        (a, b, c), (x, y, z) = f.tolist(), np.asarray(self.up, dtype=np.float64).tolist()
        r = np.array([b * z - c * y, c * x - a * z, a * y - b * x])
        r = r / math.sqrt(float(r @ r))
        (p, q, t) = r.tolist()
        u = np.array([q * c - t * b, t * a - p * c, p * b - q * a])
        return f, r, u, math.tan(self.fov / 2)

    def project(self, points: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Screen positions ``(N, 2)`` (CSS px, y down) and depths ``(N,)`` of world points."""
        p = np.atleast_2d(np.asarray(points, dtype=np.float64)) - self.position
        f, r, u, t = self._basis
        z = p @ f
        with np.errstate(divide="ignore", invalid="ignore"):
            x = (p @ r) / (z * t * self.width / self.height)
            y = (p @ u) / (z * t)
        return np.column_stack([(x + 1) / 2 * self.width, (1 - y) / 2 * self.height]), z

    def unproject(self, px: npt.ArrayLike, depth: float) -> FloatArray:
        """The world point at ``depth`` in front of the camera that is drawn at ``px``."""
        x, y = np.asarray(px, dtype=np.float64)
        f, r, u, t = self._basis
        nx, ny = 2 * x / self.width - 1, 1 - 2 * y / self.height
        return self.position + depth * (f + r * nx * t * self.width / self.height + u * ny * t)


def framed_view(
    frame: Frame,
    viewport: tuple[float, float, float] = DEFAULT_VIEWPORT,
    widest: tuple[float, float] = (0.0, 0.0),
) -> View:
    """The camera that frames ``frame`` in a ``(width, height, fov)`` viewport beside the
    panel, room kept for labels ``widest`` px, as the tab frames it before the student
    turns it (:func:`explorer.scene.framing.camera_pose`)."""
    width, height, fov = viewport
    position, look_at = camera_pose(frame, width, height, fov, widest)
    return View(position, look_at, np.array([0.0, 0.0, 1.0]), fov, width, height)


@dataclass(frozen=True)
class Want:
    """A label to place: its text and the points of its object it may sit beside, best first
    (a long axis offers several along its length)."""

    key: str
    text: str
    anchors: FloatArray  # (k, 3) world


@dataclass(frozen=True)
class Placed:
    key: str
    box: Rect
    corner: FloatArray
    """The world point for the label's top-left corner (at its anchor's depth)."""
    anchor: FloatArray
    """The object's point the label belongs to (world)."""
    anchor_px: FloatArray


@cache
def _offsets(w: float, h: float) -> FloatArray:
    """Top-left corners relative to the anchor, nearest first: beside (right, left), above,
    below, then further out, the label never covering its anchor."""
    g = GAP_PX + 2
    xs = np.array([g, -w - g, -w / 2] + [-w / 2 + k * w / 4 for k in (-3, -2, -1, 1, 2, 3)])
    ys = -h / 2 + np.arange(-20, 21) * h / 2
    x, y = (a.ravel() for a in np.meshgrid(xs, ys, indexing="ij"))
    keep = ~((x < 0) & (x + w > 0) & (y < 0) & (y + h > 0))  # would cover the anchor
    x, y = x[keep], y[keep]
    dx = np.maximum(np.maximum(x, 0.0), -(x + w))
    dy = np.maximum(np.maximum(y, 0.0), -(y + h))
    side = np.where(x == g, 0.0, np.where(x == -w - g, 1.0, 2.0))  # right, left, else
    order = np.argsort(np.hypot(dx, dy) + side, kind="stable")
    return np.column_stack([x[order], y[order]])


def place(wants: Sequence[Want], view: View, free: Rect, scale: float = 1.0) -> dict[str, Placed]:
    """Place every label of ``wants`` in order: each beside one of its anchors (the first
    whose neighbourhood has room), inside ``free``, clear of the labels placed before it.
    A label with no room anywhere goes where it overlaps least."""
    placed: dict[str, Placed] = {}
    boxes = np.zeros((0, 4))
    g = GAP_PX
    for want in wants:
        w, h = box_size(want.text, scale)
        offsets = _offsets(round(w, 1), round(h, 1))
        anchors = np.atleast_2d(want.anchors)
        pxs, zs = view.project(anchors)
        ok = (zs > 0) & np.isfinite(pxs).all(axis=1)
        if not ok.any():
            continue  # behind the camera: not drawn where it could be seen
        anchors, pxs, zs = anchors[ok], pxs[ok], zs[ok]
        corners = (pxs[:, None, :] + offsets[None, :, :]).reshape(-1, 2)  # (k * n, 2)
        cand = np.concatenate([corners, corners + np.array([w, h])], axis=1)
        cost = 1000.0 * (
            np.maximum(free.x0 - cand[:, 0], 0)
            + np.maximum(free.y0 - cand[:, 1], 0)
            + np.maximum(cand[:, 2] - free.x1, 0)
            + np.maximum(cand[:, 3] - free.y1, 0)
        )
        if len(boxes):
            ox = np.minimum(cand[:, None, 2] + g, boxes[None, :, 2]) - np.maximum(
                cand[:, None, 0] - g, boxes[None, :, 0]
            )
            oy = np.minimum(cand[:, None, 3] + g, boxes[None, :, 3]) - np.maximum(
                cand[:, None, 1] - g, boxes[None, :, 1]
            )
            cost += (np.maximum(ox, 0) * np.maximum(oy, 0)).sum(axis=1)
        # The first free place, in the order anchors and offsets were given; else the least bad.
        zero = np.flatnonzero(cost == 0)
        i = int(zero[0]) if len(zero) else int(np.argmin(cost))
        k = i // len(offsets)
        x0, y0, x1, y1 = (float(v) for v in cand[i])
        placed[want.key] = Placed(
            key=want.key,
            box=Rect(x0, y0, x1, y1),
            corner=view.unproject((x0, y0), float(zs[k])),
            anchor=anchors[k],
            anchor_px=pxs[k],
        )
        boxes = np.vstack([boxes, [x0, y0, x1, y1]])
    return placed
