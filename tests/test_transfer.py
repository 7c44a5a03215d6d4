"""The conventional docked transfer, against Tindall's relations and the simulator."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.scenarios import wrap

import solver
from solver import DEG, transfer_lm_gimbals, transfer_torquing_angles
from solver import simulate as sim
from solver.rotations import random_rotations


def test_common_refsmmat_reproduces_tindall_relations(rng):
    n = 1000
    g = np.stack([rng.uniform(0, 360, n), rng.uniform(-89, 89, n), rng.uniform(0, 360, n)], -1)
    index = rng.uniform(-20, 20, n)
    lm = transfer_lm_gimbals(g * DEG, docking_index=index * DEG) / DEG
    expected = np.stack([g[:, 0] + 180, -g[:, 1], 300 + index - g[:, 2]], -1)
    np.testing.assert_allclose(wrap((lm - expected) * DEG), 0, atol=1e-11)
    assert (lm[:, 0] >= 0).all() and (lm[:, 0] < 360).all()


def test_predicted_gimbals_equal_the_simulated_ones_without_misalignment(rng):
    n = 300
    rc, rl = random_rotations(rng, (n,)), random_rotations(rng, (n,))
    b = random_rotations(rng, (n,))[:, None]
    r = sim.simulate_docked(b, refsmmat_csm=rc, refsmmat_lm=rl, docking_index=0.25)
    got = transfer_lm_gimbals(
        r.csm_gimbals[:, 0], docking_index=0.25, refsmmat_csm=rc, refsmmat_lm=rl
    )
    np.testing.assert_allclose(solver.smnb(got), solver.smnb(r.lm_gimbals[:, 0]), atol=1e-12)


def test_single_attitude_torquing_is_exact_when_docked_nominally(rng):
    n = 300
    rc, rl, rd = (random_rotations(rng, (n,)) for _ in range(3))
    b = random_rotations(rng, (n,))[:, None]
    r = sim.simulate_docked(
        b, refsmmat_csm=rc, refsmmat_lm=rl, refsmmat_lm_desired=rd, docking_index=-0.1
    )
    sol = transfer_torquing_angles(
        r.csm_gimbals[:, 0],
        r.lm_gimbals[:, 0],
        docking_index=-0.1,
        refsmmat_csm=rc,
        refsmmat_lm_desired=rd,
        on_invalid="nan",
    )
    ok = sol.valid
    assert ok.mean() > 0.99
    new = solver.torque_platform(rl[ok], sol.torquing[ok])
    assert solver.platform_error(new, rd[ok]).max() < 1e-10


def test_transfer_error_grows_with_misalignment_one_for_one(rng):
    for mis_deg in (0.1, 1.0, 5.0, 20.0):
        n = 100
        direction = rng.standard_normal((n, 3))
        direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
        rc, rl = random_rotations(rng, (n,)), random_rotations(rng, (n,))
        b = random_rotations(rng, (n,))[:, None]
        r = sim.simulate_docked(
            b, refsmmat_csm=rc, refsmmat_lm=rl, misalignment=direction * mis_deg * DEG
        )
        sol = transfer_torquing_angles(r.csm_gimbals[:, 0], r.lm_gimbals[:, 0], on_invalid="nan")
        ok = sol.valid
        err = solver.platform_error(solver.torque_platform(rl[ok], sol.torquing[ok]), rc[ok])
        np.testing.assert_allclose(err, mis_deg * DEG, atol=1e-11)


def test_gimbal_lock_warning_and_shapes():
    g = np.array([[10.0, 75.0, 20.0], [10.0, 5.0, 20.0]]) * DEG
    lm = transfer_lm_gimbals(g)
    sol = transfer_torquing_angles(g, lm)
    assert sol.torquing.shape == (2, 3)
    np.testing.assert_allclose(sol.torquing, 0, atol=1e-12)
    assert list(sol.warning_flags) == [int(solver.Warn.MGA_HIGH), 0]
    assert "1 of 2 cases" in sol.warnings[0]


def test_refsmmats_both_or_neither():
    with pytest.raises(ValueError, match="`refsmmat_csm` and `refsmmat_lm` both or neither"):
        transfer_lm_gimbals([0.1, 0.2, 0.3], refsmmat_csm=np.eye(3))
