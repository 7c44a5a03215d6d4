"""The walk-through's numbers: the note's intermediate quantities of one scenario.  No viser.

:func:`numbers` gathers the eigen vector method's (SMNB, R, RV, N, M, A): the eigen axes,
angles and A1 from the solver's ``details=True`` result, the rest from its own formulas
(:mod:`solver.frames`) on the scenario's readings, so the tour shows the numbers the
solver used (the test checks A reproduces its torquing angles); :func:`transfer_numbers`
takes the conventional transfer's from the solver's own functions.  The least-squares
fit's numbers are the solver's (``docked_least_squares(details=True)``, in the view).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import solver
from solver import DEG, frames

from .params import Method
from .prediction import transfer_gimbals
from .tour import Step, tour, walk_refusal
from .view import DockedView, FloatArray


@dataclass(frozen=True)
class Numbers:
    """The note's intermediate quantities for one scenario (vehicle index 0 CSM, 1 LM)."""

    gimbals: FloatArray  # (2, k, 3) radians, (IGA, MGA, OGA)
    smnb: FloatArray  # (2, k, 3, 3) eq 1
    r: FloatArray  # (2, 2, 3, 3): R1, R2 (eqs 2a/2b CSM, 5a/5b LM); mode 2 only R1
    rv: FloatArray  # (2, 2, 3): RV1, RV2 in each platform's coordinates
    phi: FloatArray  # (2,) phi1, phi2 from the CSM readings (eq 17); mode 2 phi2 NaN
    frames: FloatArray  # (2, 3, 3): N (CSM, eqs 8-9), M (LM, eqs 10-11), rows UX, UY, UZ
    a: FloatArray  # (3, 3) eq 12, A = N^T M
    a1: FloatArray  # (3, 3) A with the REFSMMAT option (= A without it)
    theta: float  # eq 18


def _component_major(m: FloatArray) -> FloatArray:
    """``(..., 3, 3)`` matrices as the solver's frames take them, ``(3, 3, n)``."""
    return np.ascontiguousarray(np.moveaxis(m.reshape(-1, 3, 3), 0, -1))


def _batch_first(m: FloatArray, *lead: int) -> FloatArray:
    """The inverse of :func:`_component_major`, to ``(*lead, 3, 3)``."""
    return np.moveaxis(m, -1, 0).reshape(*lead, 3, 3)


def numbers(view: DockedView) -> Numbers | None:
    """The intermediate quantities of this scenario's eigen solution (None: it was refused).

    The eigen axes, phi, theta and A1 are the solver's own (``details=True``); R (eqs 2a/2b,
    5a/5b), the frames N and M (eqs 8-11) and A (eq 12), which the solver does not keep, are
    worked out by its own formulas (:mod:`solver.frames`) on the scenario's readings.
    """
    sol = view.eigen
    if sol is None or sol.rv1_csm is None or sol.rv2_csm is None or sol.a1 is None:
        return None
    assert sol.rv1_lm is not None and sol.rv2_lm is not None
    rd = view.readings
    k = 3 if view.mode == 1 else 2
    g = np.stack([rd.csm_gimbals[:k], rd.lm_gimbals[:k]])
    sm = solver.smnb(g)  # (2, k, 3, 3) eq 1
    legs = k - 1
    r = np.full((2, 2, 3, 3), np.nan)
    r[:, :legs] = _batch_first(
        frames.rotation_between(_component_major(sm[:, :-1]), _component_major(sm[:, 1:])),
        2,
        legs,
    )
    rv = np.array([[sol.rv1_csm, sol.rv2_csm], [sol.rv1_lm, sol.rv2_lm]])
    phi = np.array([float(sol.phi1), np.nan if sol.phi2 is None else float(sol.phi2)])
    nm, _ = frames.two_vector_frame(rv[:, 0].T, rv[:, 1].T)  # N (CSM) and M (LM), (3, 3, 2)
    a = _batch_first(frames.frame_to_frame(nm[..., :1], nm[..., 1:]), 1)[0]
    return Numbers(g, sm, r, rv, phi, _batch_first(nm, 2), a, sol.a1, float(sol.theta))


@dataclass(frozen=True)
class TransferNumbers:
    """The conventional transfer's quantities at attitude 1 (radians)."""

    csm: FloatArray  # (3,) the CSM's (IGA, MGA, OGA)
    lm: FloatArray  # (3,) the LM's, as read
    docking: FloatArray  # (3, 3) D, CSM NB to LM NB, nominal docking
    lm_predicted: FloatArray  # (3,) the LM gimbals it expects with the LM on the desired platform
    a1: FloatArray  # (3, 3) the method's A1 (eqs 13-16 turn it into the angles)


def transfer_numbers(view: DockedView) -> TransferNumbers | None:
    """The conventional transfer's steps, from the solver's own functions (None: refused)."""
    if view.conventional is None:
        return None
    r = view.readings
    return TransferNumbers(
        csm=r.csm_gimbals[0],
        lm=r.lm_gimbals[0],
        docking=solver.nominal_docking_matrix(view.params.docking_index * DEG),
        lm_predicted=transfer_gimbals(view),
        a1=view.conventional.a1,
    )


@dataclass(frozen=True)
class Fit:
    """Least squares' fit of one scenario: ``B = U S V^T`` and ``det U det V``."""

    u: FloatArray
    s: FloatArray
    vt: FloatArray
    det: float


def fit(view: DockedView) -> Fit | None:
    """The SVD of least squares' ``B`` (None: refused)."""
    if view.lsq is None or view.lsq.b is None:
        return None
    u, sv, vt = np.linalg.svd(view.lsq.b)
    return Fit(u, sv, vt, float(np.linalg.det(u) * np.linalg.det(vt)))


@dataclass(frozen=True)
class Walk:
    """Step ``index`` (0-based) of the walk-through of ``view``'s method, with the numbers
    the method's steps show (the others None)."""

    view: DockedView
    index: int
    steps: tuple[Step, ...]
    refusal: str | None
    """Why the method cannot be walked through here (None: it can)."""
    numbers: Numbers | None = None
    """Modes 1 and 2: the note's intermediate quantities."""
    transfer: TransferNumbers | None = None
    """The conventional transfer's quantities."""
    fit: Fit | None = None
    """Least squares' fit."""

    @property
    def step(self) -> Step:
        return self.steps[self.index]


def walk_of(view: DockedView, index: int) -> Walk:
    """Step ``index`` of the walk-through of ``view``'s method, its numbers computed once."""
    p = view.params
    steps = tour(p)
    refusal = walk_refusal(view)
    if refusal is not None:
        return Walk(view, index, steps, refusal)
    if p.method is Method.LSQ:
        return Walk(view, index, steps, None, fit=fit(view))
    if p.method is Method.CONVENTIONAL:
        return Walk(view, index, steps, None, transfer=transfer_numbers(view))
    return Walk(view, index, steps, None, numbers=numbers(view))
