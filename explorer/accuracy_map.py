"""The phi-by-theta accuracy map: predicted platform error over the maneuver geometry.

For each cell (phi, theta) a few random docked cases of the accuracy study's
geometry (:func:`solver.study.geometry_cases`: both rotations phi about axes
theta apart in mode 1; in mode 2, theta between the rotation axis and the
docked X axis) give the RMS of :func:`solver.accuracy.predicted_docked_error`
for CDU-quantized readings.  The error is proportional to the reading noise,
so other noise levels scale the same map.  The map is computed once per
process (in a fraction of a second) and drawn as a small RGB image with the
current geometry marked on it, its axes and colour scale in HTML around it
(:func:`html`), so that their text is the page's font.
"""

from __future__ import annotations

import base64
import struct
import threading
import zlib
from functools import cache

import numpy as np
import numpy.typing as npt

from solver import ARCSEC, DEG, accuracy, study

from .presenter import scaled_px

FloatArray = npt.NDArray[np.float64]

STEP_DEG = 5.0
ANGLES_DEG = np.arange(5.0, 180.0, STEP_DEG)  # cell centres, 5..175 deg
SAMPLES = 6
PIXELS = 5  # per cell
LO_ARCSEC, HI_ARCSEC = 15.0, 3000.0  # the colour scale (log)

# A perceptual ramp (viridis, reversed: dark is bad), 6 stops.
_STOPS = np.array(
    [[253, 231, 37], [122, 209, 81], [34, 168, 132], [42, 120, 142], [65, 68, 135], [68, 1, 84]],
    dtype=np.float64,
)

_lock = threading.Lock()


@cache
def _grid(mode: int) -> FloatArray:
    """Predicted RMS error (arcsec, CDU quantization), rows phi, columns theta."""
    rng = np.random.default_rng(1969 + mode)
    phi_grid, theta_grid = np.meshgrid(ANGLES_DEG * DEG, ANGLES_DEG * DEG, indexing="ij")
    phi = np.repeat(phi_grid.reshape(-1), SAMPLES)
    theta = np.repeat(theta_grid.reshape(-1), SAMPLES)
    r = study.geometry_cases(rng, phi.size, phi, theta, mode, study.Noise.parse("cdu"))
    pred = accuracy.predicted_docked_error(r.csm_gimbals, r.lm_gimbals, mode=mode)
    rms = np.sqrt(np.mean(pred.total.reshape(-1, SAMPLES) ** 2, axis=-1)) / ARCSEC
    return rms.reshape(len(ANGLES_DEG), len(ANGLES_DEG))


def grid(mode: int) -> FloatArray:
    with _lock:  # one computation even when several tabs ask at once
        return _grid(mode)


def _colours(values: FloatArray) -> npt.NDArray[np.uint8]:
    f = np.clip(np.log(values / LO_ARCSEC) / np.log(HI_ARCSEC / LO_ARCSEC), 0.0, 1.0)
    x = f * (len(_STOPS) - 1)
    i = np.minimum(x.astype(int), len(_STOPS) - 2)
    w = (x - i)[..., None]
    return ((1 - w) * _STOPS[i] + w * _STOPS[i + 1]).astype(np.uint8)


@cache
def base_image(mode: int) -> npt.NDArray[np.uint8]:
    """The map as RGB, phi increasing upwards, theta to the right."""
    rgb = _colours(grid(mode))[::-1]  # row 0 at the top is the largest phi
    return np.repeat(np.repeat(rgb, PIXELS, axis=0), PIXELS, axis=1)


def lookup(mode: int, phi_deg: float, theta_deg: float) -> float:
    """The map's value (arcsec, CDU) at the nearest cell."""
    g = grid(mode)
    i = int(np.clip(round((phi_deg - ANGLES_DEG[0]) / STEP_DEG), 0, len(ANGLES_DEG) - 1))
    j = int(np.clip(round((theta_deg - ANGLES_DEG[0]) / STEP_DEG), 0, len(ANGLES_DEG) - 1))
    return float(g[i, j])


def image(mode: int, marks: list[tuple[float, float]]) -> npt.NDArray[np.uint8]:
    """The map with a cross at each (phi_deg, theta_deg) of ``marks``."""
    img = base_image(mode).copy()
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


def html(mode: int, marks: list[tuple[float, float]], scale: float = 1.0) -> str:
    """The map with a cross at each (phi_deg, theta_deg) of ``marks``, its axes (phi up,
    theta right, deg) and a log colour scale (arcsec), all text in the page's font;
    every length times ``scale`` (the presenter view's)."""
    src = "data:image/png;base64," + base64.b64encode(png(image(mode, marks))).decode()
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
