"""The geometry of the accuracy study's cells (:mod:`solver.study`): readings whose eigen axes
are ``phi`` and ``theta`` apart, drawn about random axes."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import simulate as sim
from .noise import Noise
from .rotations import random_rotations, random_unit_vectors, rotation_from_vector
from .units import DEG

FloatArray = npt.NDArray[np.float64]


def geometry_cases(
    rng: np.random.Generator,
    n: int,
    phi: npt.ArrayLike,
    theta: npt.ArrayLike,
    mode: int,
    noise: Noise,
) -> sim.DockedReadings:
    """n random cases of a geometry (radians; scalars, or one value per case): readings from
    the simulator, with random platforms, start attitudes, docking indexes and (mode 1)
    misalignments up to 10 deg."""
    start = random_rotations(rng, (n,))
    phi_col = np.asarray(phi, dtype=np.float64)[..., None]
    if mode == 1:
        axes = sim.axes_at_angle(rng, theta, (n,))
        angles = np.broadcast_to(phi_col, (n, 2))
        mis = random_unit_vectors(rng, (n,)) * rng.uniform(0, 10 * DEG, (n, 1))
    else:
        # The rotation axis is theta from the docked X axis (LM +X = CSM -X, row 1 of B).
        x_axis = -start[:, 0]
        pair = sim.axes_at_angle(rng, theta, (n,))
        # Turn each random pair so that its first axis is the X axis.
        axes = rotate_onto(pair, x_axis)[:, 1:2]
        angles = np.broadcast_to(phi_col, (n, 1))
        mis = np.zeros((n, 3))
    attitudes = sim.maneuver(start, axes, angles)
    readings = sim.simulate_docked(
        attitudes,
        refsmmat_csm=random_rotations(rng, (n,)),
        refsmmat_lm=random_rotations(rng, (n,)),
        misalignment=mis,
        docking_index=rng.uniform(-np.pi, np.pi, n),
        rng=rng,
        **noise.options(),  # type: ignore[arg-type]
    )
    return readings


def rotate_onto(pair: FloatArray, target: FloatArray) -> FloatArray:
    """Rotate each pair of axes ``(n, 2, 3)`` rigidly so that its first axis is ``target``."""
    a = pair[:, 0]
    v = np.cross(a, target)
    s = np.linalg.norm(v, axis=-1, keepdims=True)
    c = np.sum(a * target, -1, keepdims=True)
    k = v / np.where(s > 0, s, 1.0)
    ang = np.arctan2(s, c)
    rot = rotation_from_vector(k * ang)
    return np.einsum("nij,nkj->nki", rot, pair)
