"""Readings as measured, solved: the view of a :class:`~.flown.FlownCase`.  No viser.

The readings are solved once per case, as ``imu-solve docked`` solves them (:func:`measure`,
cached by the case), whatever the page then shows of them; :func:`flown_view` turns that
into the tab's :class:`~.view.DockedView` for a scenario's view controls.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

import solver
from solver import DegenerateGeometryError, problems
from solver import simulate as sim
from solver.jsonio import in_json_words
from solver.problems import DockedProblem, LeastSquaresProblem

from .flown import FlownCase
from .params import Params
from .view import DockedView, Solved, solved, view_of

NO_INDEX = (
    "the readings give no docking index (`docking_index_deg`), which the conventional "
    "transfer needs"
)


@dataclass(frozen=True)
class Measured:
    """What the methods make of one case's readings, and what only measured readings need."""

    solved: Solved
    predicted: solver.PredictedError | None
    """The eigen answer's own predicted error, for CDU-quantized readings."""
    refusal: str | None
    """Why the readings' own method refuses them, as ``imu-solve docked`` says it (None: it
    solves them)."""
    difference: float | None
    """Radians between the platforms the eigen answer and the conventional transfer torque to
    (None: one of them refused)."""


def _as_imu_solve_says(exc: ValueError) -> str:
    if isinstance(exc, DegenerateGeometryError):
        return f"degenerate geometry: {exc}"
    return in_json_words(str(exc))


def _readings(case: FlownCase) -> sim.DockedReadings:
    """The readings as the scene draws them: the CSM platform on the readings' REFSMMAT (the
    inertial frame unless they give one), and the LM platform on the same, where a P52
    would have aligned it; each vehicle where its own IMU's readings place it."""
    refsmmat = case.refsmmat
    return sim.DockedReadings(
        csm_gimbals=case.csm_gimbals,
        lm_gimbals=case.lm_gimbals,
        csm_attitudes=sim.nav_base_attitudes(case.csm_gimbals, refsmmat),
        lm_attitudes=sim.nav_base_attitudes(case.lm_gimbals, refsmmat),
        refsmmat_csm=refsmmat,
        refsmmat_lm=refsmmat,
        refsmmat_lm_desired=case.desired,
        # Unknown: measured readings have no ground truth.  Never shown (DockedView.truth).
        true_torquing=np.full(3, np.nan),
    )


def _eigen_problem(case: FlownCase) -> DockedProblem | None:
    """The eigen vector method's problem: the case's own, or mode 1 on attitudes 1-3 beside
    least squares (None: fewer attitudes)."""
    problem = case.problem
    if not isinstance(problem, LeastSquaresProblem):
        return problem
    if len(case.csm_gimbals) < 3:
        return None
    return DockedProblem(
        case.csm_gimbals[:3],
        case.lm_gimbals[:3],
        refsmmat_csm=problem.refsmmat_csm,
        refsmmat_lm_desired=problem.refsmmat_lm_desired,
    )


@functools.lru_cache(maxsize=8)
def measure(case: FlownCase) -> Measured:
    """The case's readings solved both ways (and by least squares, for its readings), once."""
    r = _readings(case)
    problem = case.problem
    lsq = lsq_error = refusal = None
    if isinstance(problem, LeastSquaresProblem):
        try:
            lsq = problem.solve(details=True)
        except ValueError as exc:  # a DegenerateGeometryError, or a value jsonio let by
            lsq_error, refusal = str(exc), _as_imu_solve_says(exc)
    eigen_problem = _eigen_problem(case)
    eigen = predicted = None
    eigen_error: str | None = "mode 1 needs three attitudes; the readings have two"
    if eigen_problem is not None:
        try:
            eigen, eigen_error = eigen_problem.solve(details=True), None
            predicted = eigen_problem.predicted("cdu")
        except ValueError as exc:
            eigen_error = str(exc)
            if eigen_problem is problem:
                refusal = _as_imu_solve_says(exc)
    conventional = None
    conventional_error: str | None = NO_INDEX
    if case.docking_index is not None:
        try:
            conventional, conventional_error = (
                problems.conventional(problem, case.docking_index),
                None,
            )
        except ValueError as exc:
            conventional_error = str(exc)
    return Measured(
        solved(
            r,
            eigen_problem,
            (eigen, eigen_error),
            (conventional, conventional_error),
            (lsq, lsq_error),
            lsq_selected=isinstance(problem, LeastSquaresProblem),
        ),
        predicted,
        refusal,
        None
        if eigen is None or conventional is None
        else problems.Comparison.of(conventional, eigen.torquing).difference,
    )


def flown_view(case: FlownCase, p: Params) -> DockedView:
    """The readings as measured, solved both ways as ``imu-solve docked`` solves them.

    Nothing is simulated: each vehicle is drawn where its own IMU's readings place it
    (``B = SMNB REFSMMAT``).  The "residuals" are then how far each method would turn the
    LM platform from there (to the desired REFSMMAT, if the readings give one); there is no
    truth to measure them against.
    """
    m = measure(case)
    return view_of(
        p,
        case.mode,
        m.solved,
        flown=case,
        predicted_cdu=m.predicted,
        conventional_difference=m.difference,
    )
