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
