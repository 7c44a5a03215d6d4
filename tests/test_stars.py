"""The 1972 two-star fine alignment against the simulator, with catalog stars."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.scenarios import wrap

import solver
from solver import ARCSEC, DEG, Warn, star_torquing_angles
from solver import simulate as sim
from solver.rotations import (
    random_rotations,
    random_unit_vectors,
    rotation_angle,
    rotation_from_vector,
)

CATALOG = np.loadtxt(
    Path(__file__).resolve().parents[1] / "explorer" / "data" / "apollo_stars.csv",
    delimiter=",",
    skiprows=1,
    usecols=(3, 4, 5),
)


def star_pairs(rng: np.random.Generator, n: int, lo_deg: float = 35.0, hi_deg: float = 145.0):
    """n pairs of distinct catalog stars separated by lo..hi degrees."""
    out = []
    while len(out) < n:
        i, j = rng.choice(len(CATALOG), 2, replace=False)
        sep = np.arccos(np.clip(CATALOG[i] @ CATALOG[j], -1, 1)) / DEG
        if lo_deg <= sep <= hi_deg:
            out.append(CATALOG[[i, j]])
    return np.array(out)


def test_catalog_is_unit_vectors():
    np.testing.assert_allclose(np.linalg.norm(CATALOG, axis=-1), 1.0, atol=2e-10)
    assert len(CATALOG) == 37


def test_round_trip_large_and_fine_alignments(rng):
    n = 500
    ref = star_pairs(rng, n)
    desired = random_rotations(rng, (n,))
    for present in (
        random_rotations(rng, (n,)),  # anywhere
        rotation_from_vector(rng.normal(0, 0.5 * DEG, (n, 3))) @ desired,
    ):  # fine
        sol = star_torquing_angles(sim.simulate_stars(ref, present), ref, desired)
        new = solver.torque_platform(present, sol.torquing)
        assert solver.platform_error(new, desired).max() < 1e-6 * ARCSEC
        truth = sim.true_torquing_angles(present, desired)
        np.testing.assert_allclose(wrap(sol.torquing - truth), 0, atol=1e-11)


def test_star_angles_and_difference_check(rng):
    ref = star_pairs(rng, 1)[0]
    desired = random_rotations(rng)
    present = rotation_from_vector([0.1, 0.2, -0.1]) @ desired
    clean = star_torquing_angles(sim.simulate_stars(ref, present), ref, desired)
    u = ref / np.linalg.norm(ref, axis=-1, keepdims=True)  # the catalog is unit to 1e-10 only
    sep = np.arccos(u[0] @ u[1])
    assert clean.star_angle_present == pytest.approx(sep, abs=1e-12)
    assert clean.star_angle_reference == pytest.approx(sep, abs=1e-12)
    assert clean.warnings == ()
    # A bad mark: star 2 sighted 0.2 deg off.
    sighted = sim.simulate_stars(ref, present)
    off = rotation_from_vector(
        np.cross(sighted[0], sighted[1])
        / np.linalg.norm(np.cross(sighted[0], sighted[1]))
        * 0.2
        * DEG
    )
    sighted[1] = off @ sighted[1]
    bad = star_torquing_angles(sighted, ref, desired)
    assert bad.star_angle_present - bad.star_angle_reference == pytest.approx(0.2 * DEG, abs=1e-9)
    assert int(bad.warning_flags) == Warn.STAR_ANGLE_DIFFERENCE
    assert "star angle difference +0.2000 deg" in bad.warnings[0]
    loose = star_torquing_angles(sighted, ref, desired, star_angle_tol=0.5 * DEG)
    assert loose.warnings == ()


def test_sighting_noise_gives_arcsec_level_error(rng):
    n = 2000
    ref = star_pairs(rng, n, 60, 120)
    desired = random_rotations(rng, (n,))
    sigma = 10 * ARCSEC
    sp = sim.simulate_stars(ref, desired, sigma=sigma, rng=rng)
    sol = star_torquing_angles(sp, ref, desired)
    err = solver.platform_error(solver.torque_platform(desired, sol.torquing), desired)
    rms = np.sqrt(np.mean(err**2))
    assert 0.5 * sigma < rms < 4 * sigma


def test_poor_separation_warns():
    rng = np.random.default_rng(4)
    a = random_unit_vectors(rng)
    p = np.cross(a, [0.0, 0.0, 1.0])
    p /= np.linalg.norm(p)
    for sep_deg in (15.0, 170.0):
        b = np.cos(sep_deg * DEG) * a + np.sin(sep_deg * DEG) * p
        ref = np.array([a, b])
        m = random_rotations(rng)
        sol = star_torquing_angles(sim.simulate_stars(ref, m), ref, m)
        assert int(sol.warning_flags) == Warn.THETA_POOR
        assert f"{sep_deg:.4f} deg apart" in sol.warnings[0]


def test_non_unit_star_vectors_are_normalized(rng):
    ref = star_pairs(rng, 1)[0]
    m = random_rotations(rng)
    sp = sim.simulate_stars(ref, m)
    a = star_torquing_angles(sp * np.array([[3.0], [0.25]]), ref * 7.0, m)
    b = star_torquing_angles(sp, ref, m)
    np.testing.assert_allclose(a.torquing, b.torquing, atol=1e-14)


def test_batch_shapes(rng):
    ref = star_pairs(rng, 6).reshape(2, 3, 2, 3)
    m = random_rotations(rng)  # one desired platform for the whole batch
    present = random_rotations(rng, (2, 3))
    sol = star_torquing_angles(sim.simulate_stars(ref, present), ref, m)
    assert sol.torquing.shape == (2, 3, 3)
    assert sol.star_angle_present.shape == (2, 3)
    new = solver.torque_platform(present, sol.torquing)
    assert float(rotation_angle(new @ m.T).max()) < 1e-11
