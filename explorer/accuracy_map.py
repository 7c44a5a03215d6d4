"""The phi-by-theta accuracy map: predicted platform error over the maneuver geometry.

For each cell (phi, theta) a few random docked cases of the accuracy study's
geometry (:func:`solver.study.geometry_cases`: both rotations phi about axes
theta apart in mode 1; in mode 2, theta between the rotation axis and the
docked X axis) give the RMS of :func:`solver.accuracy.predicted_docked_error`
for CDU-quantized readings.  The error is proportional to the reading noise,
so other noise levels scale the same map.  The map is computed once per
process (in a fraction of a second) and drawn as a small RGB image with the
current geometry marked on it.
"""

from __future__ import annotations

import threading
from functools import cache

import numpy as np
import numpy.typing as npt

from solver import ARCSEC, DEG, accuracy, study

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


# Axes, ticks and a colour scale, drawn into the image (no plotting library at run time) ----

_FONT = {  # 3 x 5 pixel glyphs, rows top to bottom
    "0": ("111", "101", "101", "101", "111"),
    "1": ("010", "110", "010", "010", "111"),
    "2": ("111", "001", "111", "100", "111"),
    "3": ("111", "001", "111", "001", "111"),
    "4": ("101", "101", "111", "001", "001"),
    "5": ("111", "100", "111", "001", "111"),
    "6": ("111", "100", "111", "101", "111"),
    "7": ("111", "001", "010", "010", "010"),
    "8": ("111", "101", "111", "101", "111"),
    "9": ("111", "101", "111", "001", "111"),
    "a": ("000", "011", "101", "101", "011"),
    "c": ("000", "011", "100", "100", "011"),
    "e": ("010", "101", "111", "100", "011"),
    "h": ("100", "100", "110", "101", "101"),
    "i": ("010", "000", "010", "010", "010"),
    "p": ("110", "101", "110", "100", "100"),
    "r": ("000", "101", "110", "100", "100"),
    "s": ("011", "100", "010", "001", "110"),
    "t": ("010", "111", "010", "010", "001"),
    "d": ("001", "001", "011", "101", "011"),
    "g": ("011", "101", "011", "001", "110"),
    "(": ("010", "100", "100", "100", "010"),
    ")": ("010", "001", "001", "001", "010"),
    " ": ("000", "000", "000", "000", "000"),
}
SCALE = 2  # font pixels per glyph pixel
TICKS_DEG = (30, 60, 90, 120, 150)
BAR_TICKS_ARCSEC = (15, 30, 100, 300, 1000, 3000)
INK = np.array([30, 30, 30], np.uint8)
LEFT, BOTTOM, TOP, RIGHT = 46, 30, 8, 84  # margins, px


def draw_text(
    img: npt.NDArray[np.uint8], text: str, x: int, y: int, vertical: bool = False
) -> None:
    """Draw ``text`` with its top-left corner at (x, y); ``vertical`` reads bottom to top."""
    for k, ch in enumerate(text):
        glyph = _FONT[ch]
        for gy, row in enumerate(glyph):
            for gx, bit in enumerate(row):
                if bit != "1":
                    continue
                if vertical:  # rotate the glyph a quarter turn anticlockwise
                    px, py = x + gy * SCALE, y - (k * 4 + gx) * SCALE
                else:
                    px, py = x + (k * 4 + gx) * SCALE, y + gy * SCALE
                img[py : py + SCALE, px : px + SCALE] = INK


def text_width(text: str) -> int:
    return (len(text) * 4 - 1) * SCALE


def framed(mode: int, marks: list[tuple[float, float]]) -> npt.NDArray[np.uint8]:
    """The map with its axes (phi up, theta right, deg), ticks and a log colour scale."""
    inner = image(mode, marks)
    size = inner.shape[0]
    h, w = TOP + size + BOTTOM, LEFT + size + RIGHT
    img = np.full((h, w, 3), 255, np.uint8)
    img[TOP : TOP + size, LEFT : LEFT + size] = inner
    span = ANGLES_DEG[-1] + STEP_DEG / 2 - (ANGLES_DEG[0] - STEP_DEG / 2)

    def pos(deg: float) -> int:
        return round(float((deg - (ANGLES_DEG[0] - STEP_DEG / 2)) / span * size))

    img[TOP + size, LEFT - 1 : LEFT + size] = INK  # theta axis
    img[TOP : TOP + size + 1, LEFT - 1] = INK  # phi axis
    for t in TICKS_DEG:
        x = LEFT + pos(t)
        img[TOP + size : TOP + size + 5, x] = INK
        draw_text(img, str(t), x - text_width(str(t)) // 2, TOP + size + 7)
        y = TOP + size - pos(t)
        img[y, LEFT - 5 : LEFT] = INK
        draw_text(img, str(t), LEFT - 7 - text_width(str(t)), y - 5)
    label = "theta (deg)"
    draw_text(img, label, LEFT + (size - text_width(label)) // 2, TOP + size + 19)
    draw_text(img, "phi (deg)", 2, TOP + (size + text_width("phi (deg)")) // 2, vertical=True)
    # The colour scale: a vertical bar, log from LO to HI arcsec, bad (dark) at the top.
    bx = LEFT + size + 12
    levels = np.geomspace(HI_ARCSEC, LO_ARCSEC, size)
    img[TOP : TOP + size, bx : bx + 12] = _colours(levels)[:, None, :]
    for v in BAR_TICKS_ARCSEC:
        f = np.log(HI_ARCSEC / v) / np.log(HI_ARCSEC / LO_ARCSEC)
        y = TOP + round(float(f * (size - 1)))
        img[y, bx + 12 : bx + 16] = INK
        draw_text(img, str(v), bx + 18, y - 5)
    draw_text(img, "arcsec", bx - 4, TOP + size + 7)
    return img
