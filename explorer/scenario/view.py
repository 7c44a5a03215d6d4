"""The docked tab's view: one scenario computed, every number the page shows of it.

:class:`DockedView` is frozen and holds the readings, both methods' answers (and least
squares'), their torqued platforms and residuals, and the eigen axes: the scene, the
readout and the walk-through all read it, none computes.  :mod:`.docked` makes it from a
simulation, :mod:`.measured` from readings shown as measured.

Frames: the inertial frame is viser's world frame (+Z up).  The CSM platform is aligned
with it (REFSMMAT_CSM = I), so the CSM gimbal angles of an attitude are the CSM's
attitude in inertial space.  Matrices are inertial-to-frame; angles radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

import solver
from solver import ARCSEC
from solver import simulate as sim
from solver.platform import error_between
from solver.platform import torqued as torqued_platform
from solver.problems import DockedProblem

from .flown import FlownCase
from .params import Method, Params

FloatArray = npt.NDArray[np.float64]

REFSMMAT_CSM = np.eye(3)


@dataclass(frozen=True)
class DockedView:
    """One computed scenario.  Matrices are inertial-to-frame; angles radians."""

    params: Params
    readings: sim.DockedReadings
    mode: int
    eigen: solver.DockedSolution | None
    eigen_error: str | None
    conventional: solver.TransferSolution | None
    conventional_error: str | None
    truth: FloatArray | None  # (3,) x, y, z; None for flown readings (no ground truth)
    residual_eigen: float | None  # arcsec after torquing with the eigen solution
    residual_conventional: float | None
    axes_csm: FloatArray | None  # (2, 3) eigen axes in inertial space, from the CSM readings
    axes_lm: FloatArray | None  # (2, 3) the same from the LM readings
    eigen_problem: DockedProblem | None = None
    """The eigen vector method's problem (the predicted error is its own)."""
    predicted_cdu: solver.PredictedError | None = None
    """Measured readings: the eigen answer's predicted error for CDU-quantized readings,
    computed with it (the headline quotes it)."""
    conventional_difference: float | None = None
    """Measured readings: radians between the platforms the eigen answer and the conventional
    transfer torque to (the readout says it, since no truth can)."""
    flown: FlownCase | None = None
    """The crew's readings this view shows as measured (None: a simulated scenario)."""
    lsq: solver.LeastSquaresSolution | None = None
    """Least squares over all the scenario's attitudes (the least-squares method only), its
    predicted error for the scenario's reading noise."""
    lsq_error: str | None = None
    residual_mode1: float | None = None
    """Least squares: mode 1's residual on attitudes 1-3, arcsec (beside the least squares')."""
    platforms: tuple[FloatArray | None, FloatArray | None] = (None, None)
    """The LM platform torqued by the selected eigen answer (least squares' when it is the
    method), and by the conventional transfer (None: refused)."""

    @property
    def lsq_selected(self) -> bool:
        return self.params.method is Method.LSQ

    @property
    def conventional_selected(self) -> bool:
        """Whether the Torque button applies the conventional transfer (else the eigen one)."""
        return self.params.method is Method.CONVENTIONAL

    @property
    def eigen_torquing(self) -> FloatArray | None:
        """The eigen vector method's torquing angles: least squares' when it is selected."""
        sol = self.lsq if self.lsq_selected else self.eigen
        return None if sol is None else sol.torquing

    @property
    def selected_torquing(self) -> FloatArray | None:
        if self.conventional_selected:
            return None if self.conventional is None else self.conventional.torquing
        return self.eigen_torquing

    def torqued(self, conventional: bool) -> FloatArray | None:
        """REFSMMAT of the LM platform after torquing by one method's angles (None: refused)."""
        return self.platforms[conventional]

    @property
    def misalignment_arcsec(self) -> float:
        """Size of the scenario's navigation-base misalignment, arcsec."""
        p = self.params
        return math.sqrt(p.mis_x**2 + p.mis_y**2 + p.mis_z**2) * 3600.0


def eigen_axes(
    eigen: solver.DockedSolution | None, r: sim.DockedReadings
) -> tuple[FloatArray | None, FloatArray | None]:
    """RV1 and RV2 ``(2, 3)`` in inertial axes as the CSM and as the LM measure them."""
    if eigen is None:
        return None, None
    assert eigen.rv1_csm is not None and eigen.rv2_csm is not None
    assert eigen.rv1_lm is not None and eigen.rv2_lm is not None
    return (
        np.stack([eigen.rv1_csm, eigen.rv2_csm]) @ r.refsmmat_csm,
        np.stack([eigen.rv1_lm, eigen.rv2_lm]) @ r.refsmmat_lm,
    )


@dataclass(frozen=True)
class Solved:
    """What the methods make of one scenario's readings (an error: why a method refused),
    with the LM platform each answer torques to and its residual, arcsec: the selected eigen
    answer (least squares' when it is the method), the conventional transfer, and mode 1
    beside least squares."""

    readings: sim.DockedReadings
    eigen_problem: DockedProblem | None
    eigen: solver.DockedSolution | None
    eigen_error: str | None
    conventional: solver.TransferSolution | None
    conventional_error: str | None
    lsq: solver.LeastSquaresSolution | None
    lsq_error: str | None
    platforms: tuple[FloatArray | None, FloatArray | None, FloatArray | None]
    residuals: tuple[float | None, float | None, float | None]


def solved(
    r: sim.DockedReadings,
    eigen_problem: DockedProblem | None,
    eigen: tuple[solver.DockedSolution | None, str | None],
    conventional: tuple[solver.TransferSolution | None, str | None],
    lsq: tuple[solver.LeastSquaresSolution | None, str | None] = (None, None),
    lsq_selected: bool = False,
) -> Solved:
    """The :class:`Solved` of these answers (each a solution and its error), every torqued
    platform in one batched call, unchecked (the solver's input checks cost more than its
    arithmetic on one 3x3, and these are rotations and the solvers' finite angles)."""
    e, c, ls = eigen[0], conventional[0], lsq[0]
    selected = ls if lsq_selected else e
    answers = [
        None if selected is None else selected.torquing,
        None if c is None else c.torquing,
        None if e is None or ls is None else e.torquing,
    ]
    given = [i for i, t in enumerate(answers) if t is not None]
    platforms: list[FloatArray | None] = [None] * 3
    residuals: list[float | None] = [None] * 3
    if given:
        batch = np.stack([answers[i] for i in given])  # type: ignore[misc]
        turned = torqued_platform(r.refsmmat_lm, batch)
        errors = error_between(turned, r.refsmmat_lm_desired) / ARCSEC
        for n, i in enumerate(given):
            platforms[i], residuals[i] = turned[n], float(errors[n])
    return Solved(
        r,
        eigen_problem,
        e,
        eigen[1],
        c,
        conventional[1],
        ls,
        lsq[1],
        (platforms[0], platforms[1], platforms[2]),
        (residuals[0], residuals[1], residuals[2]),
    )


def view_of(
    p: Params,
    mode: int,
    s: Solved,
    *,
    flown: FlownCase | None = None,
    predicted_cdu: solver.PredictedError | None = None,
    conventional_difference: float | None = None,
) -> DockedView:
    """The tab's view of scenario ``p`` solved as ``s``; ``flown``: the readings it shows as
    measured (no truth then), with their prediction and the two answers' difference."""
    axes_csm, axes_lm = eigen_axes(s.eigen, s.readings)
    return DockedView(
        params=p,
        readings=s.readings,
        mode=mode,
        eigen=s.eigen,
        eigen_error=s.eigen_error,
        conventional=s.conventional,
        conventional_error=s.conventional_error,
        truth=None if flown is not None else s.readings.true_torquing,
        residual_eigen=s.residuals[0],
        residual_conventional=s.residuals[1],
        axes_csm=axes_csm,
        axes_lm=axes_lm,
        eigen_problem=s.eigen_problem,
        lsq=s.lsq,
        lsq_error=s.lsq_error,
        residual_mode1=s.residuals[2],
        platforms=(s.platforms[0], s.platforms[1]),
        flown=flown,
        predicted_cdu=predicted_cdu,
        conventional_difference=conventional_difference,
    )
