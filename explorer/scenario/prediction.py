"""What the docked tab shows once the controls rest: the predicted errors, the transfer's LM
gimbals and the scenario's place on the accuracy map.  No viser.

:func:`predicted_error` computes it from a :class:`~.view.DockedView`, once per scenario
(the tab asks at rest, not while a slider moves).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

import solver
from solver import ARCSEC, CDU_COUNT, DEG

from . import accuracy_map
from .docked import noise_of, solver_noise
from .params import Noise, Params
from .view import DockedView, FloatArray


@dataclass(frozen=True)
class Prediction:
    """The predicted 1-sigma platform error after torquing, for both methods.

    ``noise`` is the reading noise the prediction is for: the scenario's, or CDU
    quantization when the scenario's readings are exact (they then have no error
    to propagate).  ``broken`` names the model assumptions this scenario violates
    (a prediction assumes they hold).
    """

    noise: Noise
    sigma_arcsec: float  # 1-sigma error of one gimbal reading
    eigen: solver.PredictedError
    conventional_arcsec: float
    misalignment_arcsec: float
    broken: tuple[str, ...]
    lsq: solver.LeastSquaresSolution | None = None
    """Least squares' solution with this noise (its ``predicted_error``), when selected."""
    transfer_lm: FloatArray | None = None
    """The LM gimbals (IGA, MGA, OGA) the conventional transfer computes from attitude 1."""
    marks: tuple[tuple[float, float], ...] = ()
    """The scenario on the accuracy map: (phi, theta) of each rotation, deg."""
    map_arcsec: float = 0.0
    """The accuracy map's value at the first mark, arcsec (CDU quantization)."""


def reading_sigma(noise: Noise, sigma_arcsec: float) -> float:
    """1-sigma error of one reading, arcsec: a CDU count over sqrt(12), or the Gaussian sigma."""
    if noise is Noise.GAUSSIAN:
        return sigma_arcsec
    return CDU_COUNT / math.sqrt(12.0) / ARCSEC


def x_axis_tilt_deg(p: Params) -> float:
    """How far the LM navigation base's X axis is tilted off the docking axis, deg (the
    misalignment about its Y and Z; mode 2 takes it as zero)."""
    return math.hypot(p.mis_y, p.mis_z)


def broken_assumptions(p: Params) -> tuple[str, ...]:
    """The eigen vector method's assumptions this scenario violates, as phrases."""
    out = []
    tilt = x_axis_tilt_deg(p)
    if p.mode() == 2 and tilt > 0:
        out.append(
            f"mode 2 takes the LM and CSM X axes as antiparallel, and here the LM navigation "
            f"base is tilted {tilt:.2f} deg off the docking axis"
        )
    if p.flex > 0:
        out.append(f"the method takes the tunnel as rigid, and here it flexes {p.flex:g} deg")
    return tuple(out)


@functools.lru_cache(maxsize=8)
def _transfer_gimbals(csm: bytes, index: float, option: bytes) -> FloatArray:
    m = np.frombuffer(option).reshape(2, 3, 3)
    g = solver.transfer_lm_gimbals(
        np.frombuffer(csm), docking_index=index, refsmmat_csm=m[0], refsmmat_lm=m[1]
    )
    g.flags.writeable = False
    return g


def transfer_gimbals(view: DockedView) -> FloatArray:
    """The LM gimbals (IGA, MGA, OGA, radians) the conventional transfer computes from the
    CSM's at attitude 1, the docking index and the platforms: where the LM platform would be
    coarse aligned (cached by its inputs: the walk-through and the rest both ask)."""
    r = view.readings
    option = np.stack([r.refsmmat_csm, r.refsmmat_lm_desired]).astype(np.float64)
    csm = np.ascontiguousarray(r.csm_gimbals[0], dtype=np.float64)
    index = view.params.docking_index * DEG
    return _transfer_gimbals(csm.tobytes(), float(index), option.tobytes())


def map_marks(view: DockedView) -> tuple[tuple[float, float], ...]:
    """The eigen answer's rotations as the accuracy map places them: (phi, theta), deg."""
    e = view.eigen
    if e is None:
        return ()
    theta = float(e.theta) / DEG
    marks = [(float(e.phi1) / DEG, theta)]
    if e.phi2 is not None:
        marks.append((float(e.phi2) / DEG, theta))
    return tuple(marks)


def predicted_error(view: DockedView) -> Prediction | None:
    """Both methods' predicted 1-sigma error for the scenario's reading noise, the
    transfer's LM gimbals and the place on the accuracy map (None: the eigen method refused).

    The eigen solution's by linear propagation (:mod:`solver.accuracy`); least squares'
    came with its solution; the conventional transfer's is its misalignment and its reading
    error in quadrature, ``hypot(misalignment, sqrt(6) sigma)``
    (:func:`solver.study.conventional_row`).  Exact readings have no error: the prediction
    is then for CDU quantization.
    """
    p = view.params
    if view.eigen is None or view.eigen_problem is None:
        return None
    noise = noise_of(p)
    sigma = reading_sigma(noise, p.sigma)
    if view.predicted_cdu is not None and noise is Noise.CDU:
        pred = view.predicted_cdu  # measured readings: computed with their solution
    else:
        pred = view.eigen_problem.predicted(solver_noise(p))
    mis = view.misalignment_arcsec
    marks = map_marks(view)
    return Prediction(
        noise=noise,
        sigma_arcsec=sigma,
        eigen=pred,
        conventional_arcsec=math.hypot(mis, math.sqrt(6.0) * sigma),
        misalignment_arcsec=mis,
        broken=broken_assumptions(p),
        lsq=view.lsq,
        transfer_lm=None if view.conventional is None else transfer_gimbals(view),
        marks=marks,
        map_arcsec=accuracy_map.lookup(view.mode, *marks[0]),
    )
