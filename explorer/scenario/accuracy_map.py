"""The phi-by-theta accuracy map, computed: predicted platform error over the maneuver
geometry.  No viser.

For each cell (phi, theta) a few random docked cases of the accuracy study's
geometry (:func:`solver.study.geometry_cases`: both rotations phi about axes
theta apart in mode 1; in mode 2, theta between the rotation axis and the
docked X axis) give the RMS of :func:`solver.accuracy.predicted_docked_error`
for CDU-quantized readings.  The error is proportional to the reading noise,
so other noise levels scale the same map.  The map is computed once per
process (in a fraction of a second); :mod:`explorer.text.accuracy_map` draws it.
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
    out = rms.reshape(len(ANGLES_DEG), len(ANGLES_DEG))
    out.flags.writeable = False
    return out


def grid(mode: int) -> FloatArray:
    """The map of ``mode`` (1 or 2), arcsec: rows phi, columns theta (:data:`ANGLES_DEG`)."""
    with _lock:  # one computation even when several tabs ask at once
        return _grid(mode)


def lookup(mode: int, phi_deg: float, theta_deg: float) -> float:
    """The map's value (arcsec, CDU) at the nearest cell."""
    g = grid(mode)
    i = int(np.clip(round((phi_deg - ANGLES_DEG[0]) / STEP_DEG), 0, len(ANGLES_DEG) - 1))
    j = int(np.clip(round((theta_deg - ANGLES_DEG[0]) / STEP_DEG), 0, len(ANGLES_DEG) - 1))
    return float(g[i, j])
