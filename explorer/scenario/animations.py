"""The explorer's animations as plain generators of poses: no viser, no clock.

The session paces them (one pose a frame) and stops early when new input
arrives.  Matrices are inertial-to-frame, angles radians.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import numpy.typing as npt

import solver
from solver import simulate as sim
from solver.rotations import rotation_from_vector, rotation_vector

FloatArray = npt.NDArray[np.float64]

FRAME_SECONDS = 1.0 / 30.0
MANEUVER_SECONDS = 2.0
TORQUE_SECONDS = 1.2
TORQUE_ORDER = ((1, solver.q1, "Y"), (2, solver.q2, "Z"), (0, solver.q3, "X"))
"""Torquing order (index into (x, y, z), the gyro's rotation, its name): Y, then Z, then X."""


def frames(seconds: float) -> Iterator[float]:
    """Fractions in (0, 1] of an animation of ``seconds``, one a frame; the last is 1."""
    n = max(2, int(seconds / FRAME_SECONDS))
    for i in range(1, n + 1):
        yield i / n


def maneuver(
    r: sim.DockedReadings, legs: int, first: int = 0
) -> Iterator[tuple[FloatArray, FloatArray]]:
    """(B_CSM, B_LM) poses from attitude ``first + 1`` on, ``legs`` legs, each a rotation
    about that leg's own (eigen) axis."""
    for j in range(first, first + legs):
        rel_csm = rotation_vector(r.csm_attitudes[j].T @ r.csm_attitudes[j + 1])
        rel_lm = rotation_vector(r.lm_attitudes[j].T @ r.lm_attitudes[j + 1])
        for f in frames(MANEUVER_SECONDS):
            yield (
                r.csm_attitudes[j] @ rotation_from_vector(f * rel_csm),
                r.lm_attitudes[j] @ rotation_from_vector(f * rel_lm),
            )


def torque(refsmmat: FloatArray, torquing: FloatArray) -> Iterator[FloatArray]:
    """The platform's REFSMMAT while it is torqued about its Y, then Z, then X gyro axis
    (``REFSMMAT_new = Q3(x) Q2(z) Q1(y) REFSMMAT_old``); the last pose is the torqued one."""
    current = refsmmat
    for index, gimbal, _ in TORQUE_ORDER:
        angle = float(torquing[index])
        seconds = TORQUE_SECONDS * max(abs(angle) / (30 * solver.DEG), 0.3)
        for f in frames(seconds):
            yield gimbal(f * angle) @ current
        current = gimbal(angle) @ current
