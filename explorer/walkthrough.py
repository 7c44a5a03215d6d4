""" "Walk through the method": the 1969 procedure step by step, with this scenario's numbers.

:func:`steps` lists the steps of mode 1 or mode 2; each says which attitude the
stack is drawn at, which scene objects it shows, and which animation (if any)
leads into it.  :func:`numbers` recomputes the note's intermediate quantities
(SMNB, R, RV, N, M, A) from the scenario's readings with the library's eq-1
building block, so the tour shows the same numbers the solver used (the test
checks they reproduce its torquing angles).  The texts are in :mod:`readout`.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
import numpy.typing as npt

import solver
from solver import frames

from .model import DockedView

FloatArray = npt.NDArray[np.float64]


class Kind(Enum):
    READ = "read"  # read both IMUs at an attitude
    MANEUVER = "maneuver"  # maneuver to the next attitude and read
    AXIS = "axis"  # an eigen axis in each platform
    XAXIS = "xaxis"  # mode 2: the docked X axis as the second axis
    FRAMES = "frames"  # N and M
    A = "a"  # A = N^T M
    ANGLES = "angles"  # the torquing angles
    TORQUE = "torque"  # torque the platform


@dataclass(frozen=True)
class Step:
    kind: Kind
    attitude: int  # the attitude the stack is drawn at
    objects: frozenset[str]  # the scene objects shown (scene.OBJECTS)
    index: int = 0  # which attitude or axis (1-based) the step is about


_PLATFORMS = frozenset({"csm_platform", "lm_platform"})


def steps(mode: int) -> tuple[Step, ...]:
    """The tour of mode 1 (three attitudes) or mode 2 (two attitudes and the X axis)."""
    out = [
        Step(Kind.READ, 1, _PLATFORMS, 1),
        Step(Kind.MANEUVER, 2, _PLATFORMS, 2),
        Step(Kind.AXIS, 2, _PLATFORMS | {"rv1_csm", "rv1_lm"}, 1),
    ]
    if mode == 1:
        out += [
            Step(Kind.MANEUVER, 3, _PLATFORMS, 3),
            Step(Kind.AXIS, 3, _PLATFORMS | {"rv1_csm", "rv1_lm", "rv2_csm", "rv2_lm"}, 2),
        ]
    else:
        out.append(Step(Kind.XAXIS, 2, _PLATFORMS | {"rv1_csm", "rv1_lm", "rv2_csm", "rv2_lm"}, 2))
    last = 3 if mode == 1 else 2
    axes = frozenset({"rv1_csm", "rv1_lm", "rv2_csm", "rv2_lm"})
    out += [
        Step(Kind.FRAMES, last, axes | {"frame"}),
        Step(Kind.A, last, frozenset({"lm_platform", "lm_desired"})),
        Step(Kind.ANGLES, last, frozenset({"lm_platform", "lm_desired", "eigen_result"})),
        Step(
            Kind.TORQUE,
            last,
            frozenset({"lm_platform", "lm_desired", "eigen_result", "conventional_result"}),
        ),
    ]
    return tuple(out)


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


def _axis(r: FloatArray) -> FloatArray:
    """Eqs 3-4 for one ``R`` (3, 3): the solver's own formula, on a batch of one."""
    return frames.eigen_axis_of(r[..., None])[0][:, 0]


def _frame(u1: FloatArray, u2: FloatArray) -> FloatArray:
    """Eqs 8-11 for one pair of unit vectors: rows UX, UY, UZ (3, 3)."""
    return frames.two_vector_frame(u1[:, None], u2[:, None])[0][..., 0]


def numbers(view: DockedView) -> Numbers | None:
    """The intermediate quantities of this scenario's eigen solution (None: it was refused)."""
    if view.eigen is None:
        return None
    p, rd = view.params, view.readings
    k = 3 if view.mode == 1 else 2
    g = np.stack([rd.csm_gimbals[:k], rd.lm_gimbals[:k]])
    sm = solver.smnb(g)
    legs = k - 1
    r = np.full((2, 2, 3, 3), np.nan)
    rv = np.full((2, 2, 3), np.nan)
    for v in (0, 1):
        for j in range(legs):
            r[v, j] = sm[v, j].T @ sm[v, j + 1]
            rv[v, j] = _axis(r[v, j])
    if view.mode == 2:
        j = p.x_axis_attitude - 1
        rv[0, 1] = -sm[0, j, 0]  # eqs 20a/20b: -row 1 of the CSM's SMNB
        rv[1, 1] = sm[1, j, 0]  # eqs 22a/22b: +row 1 of the LM's
    phi = np.array([np.arccos(np.clip((np.trace(r[0, j]) - 1) / 2, -1, 1)) for j in range(2)])
    frames = np.stack([_frame(rv[v, 0], rv[v, 1]) for v in (0, 1)])
    a = frames[0].T @ frames[1]
    a1 = a
    if p.desired_on:
        a1 = rd.refsmmat_lm_desired @ rd.refsmmat_csm.T @ a
    theta = float(np.arccos(np.clip(rv[0, 0] @ rv[0, 1], -1, 1)))
    return Numbers(g, sm, r, rv, phi, frames, a, a1, theta)
