"""The drawn exaggeration of an axis's error (explorer/exaggeration.py) against scipy."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from explorer.scene.exaggeration import EXAGGERATION_CAP_DEG, axis_factor, exaggerated_axis


def test_an_axis_is_turned_factor_times_as_far_in_its_plane_and_capped(rng):
    cap = np.radians(EXAGGERATION_CAP_DEG)
    for _ in range(300):
        a = rng.normal(size=3) * rng.uniform(0.5, 3)
        turn = rng.uniform(1e-5, 0.3)  # the error, rad
        axis = np.cross(a, rng.normal(size=3))
        b = Rotation.from_rotvec(axis / np.linalg.norm(axis) * turn).apply(a) * 2.0
        factor = float(rng.choice([1.0, 8.0, 40.0, 200.0]))
        drawn = min(factor * turn, max(turn, cap))  # capped, never below the true angle
        want = Rotation.from_rotvec(axis / np.linalg.norm(axis) * drawn).apply(a)
        got = exaggerated_axis(a, b, factor)
        np.testing.assert_allclose(got, want / np.linalg.norm(a), atol=1e-9)
        assert np.isclose(axis_factor(a, b, factor), drawn / turn, rtol=1e-9)
    same = np.array([0.0, 0.0, 1.0])
    np.testing.assert_array_equal(exaggerated_axis(same, 3 * same, 40.0), same)
    assert axis_factor(same, same, 40.0) == 40.0
