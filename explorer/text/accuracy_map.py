"""The phi-by-theta accuracy map as the panel shows it: a small RGB image of the map (the
numbers are :mod:`explorer.scenario.accuracy_map`'s) with the current geometry marked on
it, its axes and colour scale in HTML around it (:func:`html`), so that their text is the
page's font; and its caption.  Pure functions, no solver calls.
"""

from __future__ import annotations

import base64
import struct
import zlib
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..scenario.accuracy_map import ANGLES_DEG, STEP_DEG
from .presenter import scaled_px

FloatArray = npt.NDArray[np.float64]

PIXELS = 5  # per cell
LO_ARCSEC, HI_ARCSEC = 15.0, 3000.0  # the colour scale (log)

# A perceptual ramp (viridis, reversed: dark is bad), 6 stops.
_STOPS = np.array(
    [[253, 231, 37], [122, 209, 81], [34, 168, 132], [42, 120, 142], [65, 68, 135], [68, 1, 84]],
    dtype=np.float64,
)


def _colours(values: FloatArray) -> npt.NDArray[np.uint8]:
    f = np.clip(np.log(values / LO_ARCSEC) / np.log(HI_ARCSEC / LO_ARCSEC), 0.0, 1.0)
    x = f * (len(_STOPS) - 1)
    i = np.minimum(x.astype(int), len(_STOPS) - 2)
    w = (x - i)[..., None]
    return ((1 - w) * _STOPS[i] + w * _STOPS[i + 1]).astype(np.uint8)


_BASE: dict[int, tuple[FloatArray, npt.NDArray[np.uint8]]] = {}


def base_image(mode: int, grid: FloatArray) -> npt.NDArray[np.uint8]:
    """The map ``grid`` of ``mode`` as RGB, phi increasing upwards, theta to the right
    (drawn once per mode)."""
    known = _BASE.get(mode)
    if known is not None and known[0] is grid:
        return known[1]
    rgb = _colours(grid)[::-1]  # row 0 at the top is the largest phi
    image = np.repeat(np.repeat(rgb, PIXELS, axis=0), PIXELS, axis=1)
    _BASE[mode] = (grid, image)
    return image


def image(
    mode: int, grid: FloatArray, marks: Sequence[tuple[float, float]]
) -> npt.NDArray[np.uint8]:
    """The map with a cross at each (phi_deg, theta_deg) of ``marks``."""
    img = base_image(mode, grid).copy()
    size = img.shape[0]
    for phi_deg, theta_deg in marks:
        row = int(
            np.clip(
                size - 1 - (phi_deg - ANGLES_DEG[0] + STEP_DEG / 2) / STEP_DEG * PIXELS, 0, size - 1
            )
        )
        col = int(
            np.clip((theta_deg - ANGLES_DEG[0] + STEP_DEG / 2) / STEP_DEG * PIXELS, 0, size - 1)
        )
        for d in range(-6, 7):
            for w in (-1, 0, 1):
                for r_, c_ in ((row + d, col + w), (row + w, col + d)):
                    if 0 <= r_ < size and 0 <= c_ < size:
                        img[r_, c_] = (255, 40, 40) if abs(d) > 1 else (255, 255, 255)
    return img


# The map with its axes, ticks and colour scale, as HTML (text in the page's own font) ------

TICKS_DEG = (30, 60, 90, 120, 150)
BAR_TICKS_ARCSEC = (15, 30, 100, 300, 1000, 3000)
MAP_PX = 190  # the map as shown, CSS px (its 175 image px scaled, pixelated)
LEFT, TOP, BOTTOM = 58, 22, 46  # margins, CSS px: phi ticks and label, bar title, theta
BAR_X, BAR_W = LEFT + MAP_PX + 14, 12
WIDTH = BAR_X + BAR_W + 44
FONT_PX = 13
"""The map's tick and axis labels, CSS px (a projector's back row reads 12 px and more)."""


def png(rgb: npt.NDArray[np.uint8]) -> bytes:
    """A truecolour PNG of ``rgb (h, w, 3)`` (zlib and struct only: no imaging library)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + np.ascontiguousarray(rgb[y]).tobytes() for y in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw, 6))
        + chunk(b"IEND", b"")
    )


def _span(text: str, style: str) -> str:
    return f'<span style="position:absolute;white-space:nowrap;{style}">{text}</span>'


def html(
    mode: int, grid: FloatArray, marks: Sequence[tuple[float, float]], scale: float = 1.0
) -> str:
    """The map ``grid`` of ``mode`` with a cross at each (phi_deg, theta_deg) of ``marks``,
    its axes (phi up, theta right, deg) and a log colour scale (arcsec), all text in the
    page's font; every length times ``scale`` (the presenter view's)."""
    src = "data:image/png;base64," + base64.b64encode(png(image(mode, grid, marks))).decode()
    lo = ANGLES_DEG[0] - STEP_DEG / 2
    span = ANGLES_DEG[-1] + STEP_DEG / 2 - lo

    def pos(deg: float) -> float:
        return float((deg - lo) / span * MAP_PX)

    parts = [
        '<img alt="predicted error by phi and theta" src="{src}" style="position:absolute;'
        f"left:{LEFT}px;top:{TOP}px;width:{MAP_PX}px;height:{MAP_PX}px;"
        'image-rendering:pixelated;border-left:1px solid #222;border-bottom:1px solid #222">'
    ]
    for t in TICKS_DEG:
        x, y = LEFT + pos(t), TOP + MAP_PX - pos(t)
        parts.append(
            _span(str(t), f"left:{x:.0f}px;top:{TOP + MAP_PX + 3}px;transform:translateX(-50%)")
        )
        parts.append(
            _span(str(t), f"right:{WIDTH - LEFT + 5}px;top:{y:.0f}px;transform:translateY(-50%)")
        )
    parts.append(
        _span(
            "theta, deg",
            f"left:{LEFT + MAP_PX / 2:.0f}px;"
            f"top:{TOP + MAP_PX + 22}px;transform:translateX(-50%);font-weight:bold",
        )
    )
    parts.append(
        _span(
            "phi, deg",
            f"left:0;top:{TOP + MAP_PX / 2:.0f}px;"
            "transform:translate(-30%,-50%) rotate(-90deg);font-weight:bold",
        )
    )
    stops = ", ".join(f"rgb({r:.0f},{g:.0f},{b:.0f})" for r, g, b in _STOPS[::-1])
    parts.append(
        f'<div style="position:absolute;left:{BAR_X}px;top:{TOP}px;width:{BAR_W}px;'
        f'height:{MAP_PX}px;background:linear-gradient({stops})"></div>'
    )
    for v in BAR_TICKS_ARCSEC:
        f = np.log(HI_ARCSEC / v) / np.log(HI_ARCSEC / LO_ARCSEC)
        parts.append(
            _span(
                str(v),
                f"left:{BAR_X + BAR_W + 4}px;top:{TOP + f * MAP_PX:.0f}px;"
                "transform:translateY(-50%)",
            )
        )
    parts.append(_span("arcsec", f"left:{BAR_X - 8}px;top:0;font-weight:bold"))
    # The lengths are scaled before the image goes in: its base64 may hold a "1px".
    return scaled_px(
        f'<div class="imu-accuracy-map" style="position:relative;width:{WIDTH}px;'
        f'height:{TOP + MAP_PX + BOTTOM}px;font:{FONT_PX}px sans-serif;color:#222">'
        + "".join(parts)
        + "</div>",
        scale,
    ).replace("{src}", src, 1)


def map_caption(mode: int, at: float, this_case: float, label: str, two: bool) -> str:
    theta_text = "the eigen axes" if mode == 1 else "the rotation axis and the docked X axis"
    return (
        f"Predicted RMS error of mode {mode} for CDU-quantized readings, by phi (the maneuver "
        f"angle, up) and theta (the angle between {theta_text}, right). The crosses are this "
        f"case's phi1{' and phi2' if two else ''} at its theta: the map gives {at:.0f} arcsec "
        f"there{' (both rotations equal)' if two else ''}, this case {this_case:.0f} for its "
        f"{label[0].lower()}{label[1:]}."
    )
