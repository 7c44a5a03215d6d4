"""The kernels' typed results (``solver._results``): one frozen dataclass per kernel,
component-major, written whole by the chunk runner; against the public solvers and the
simulator's truth."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import solver
from solver import DEG, eigen, least_squares, stars, transfer
from solver import simulate as sim
from solver._batch import CHUNK, run_chunked
from solver._results import (
    EigenChunk,
    EigenDetails,
    LeastSquaresChunk,
    StarsChunk,
    TransferChunk,
)
from solver.rotations import random_rotations
from solver.units import CDU_COUNT


def _readings(rng, n, k=3):
    axes = sim.axes_at_angle(rng, rng.uniform(40, 140, n) * DEG, (n,))
    turns = rng.uniform(40, 140, (n, 2)) * DEG
    att = sim.maneuver(random_rotations(rng, (n,)), axes, turns)[:, :k]
    return sim.simulate_docked(
        att,
        refsmmat_csm=random_rotations(rng, (n,)),
        refsmmat_lm=random_rotations(rng, (n,)),
        misalignment=rng.normal(0, 2 * DEG, (n, 3)),
    )


def test_the_eigen_kernel_is_component_major_and_frozen(rng):
    r = _readings(rng, 50)
    opts = {"mode": 1, "x_axis_attitude": 1, "reading_error": CDU_COUNT / 2}
    lean = eigen.kernel(r.csm_gimbals, r.lm_gimbals, None, **opts)
    full = eigen.kernel_details(r.csm_gimbals, r.lm_gimbals, None, **opts)
    assert type(lean) is EigenChunk and isinstance(full, EigenDetails)
    assert lean.torquing.shape == (3, 50) and full.a1.shape == (3, 3, 50)
    assert full.rv1_csm.shape == (3, 50) and lean.theta.shape == (50,)
    np.testing.assert_allclose(lean.torquing.T, r.true_torquing, rtol=0, atol=1e-9)
    for f in dataclasses.fields(EigenChunk):  # the lean result is the full one's answers
        np.testing.assert_array_equal(getattr(lean, f.name), getattr(full, f.name))
    with pytest.raises(dataclasses.FrozenInstanceError):
        lean.torquing = lean.phi1  # type: ignore[misc]
    mode2 = eigen.kernel(r.csm_gimbals[:, :2], r.lm_gimbals[:, :2], None, **{**opts, "mode": 2})
    assert mode2.phi2 is None


def test_mode_2_details_have_no_second_rotation(rng):
    r = _readings(rng, 5, k=2)
    full = eigen.kernel_details(
        r.csm_gimbals, r.lm_gimbals, None, mode=2, x_axis_attitude=1, reading_error=0.0
    )
    assert full.phi2 is None and full.sin_phi2 is None and full.cos_phi2_lm is None
    with pytest.raises(ValueError, match="mode 1"):
        full.phi(2)
    np.testing.assert_array_equal(full.phi(1), full.phi1)


def test_chunks_are_written_whole_in_the_kernels_own_type(rng):
    """A batch of several chunks, on every core, equals the kernel called on each chunk."""
    n = 3 * CHUNK + 5
    r = _readings(rng, n)
    opts = {"mode": 1, "x_axis_attitude": 1, "reading_error": CDU_COUNT / 2}

    def kern(c, lm, g):
        return eigen.kernel(c, lm, g, **opts)

    whole = run_chunked(kern, [r.csm_gimbals, r.lm_gimbals, None], n, transpose=False)
    assert type(whole) is EigenChunk and whole.phi2 is not None
    parts = [
        eigen.kernel(r.csm_gimbals[a : a + CHUNK], r.lm_gimbals[a : a + CHUNK], None, **opts)
        for a in range(0, n, CHUNK)
    ]
    for f in dataclasses.fields(EigenChunk):
        want = np.concatenate([getattr(p, f.name) for p in parts], axis=-1)
        np.testing.assert_array_equal(getattr(whole, f.name), want, err_msg=f.name)


def test_the_other_kernels_results(rng):
    r = _readings(rng, 20)
    conv = transfer.kernel(
        np.ascontiguousarray(r.csm_gimbals[:, 0].T)[None],  # (1, 3, n)
        np.ascontiguousarray(r.lm_gimbals[:, 0].T)[None],
        np.zeros((1, 1, 20)),
        None,
    )
    assert isinstance(conv, TransferChunk) and conv.torquing.shape == (3, 20)
    assert conv.a1.shape == (3, 3, 20)
    lsq = least_squares.kernel(
        r.csm_gimbals, r.lm_gimbals, None, x_axis_attitudes=(), reading_error=CDU_COUNT / 2
    )
    assert isinstance(lsq, LeastSquaresChunk) and lsq.torquing.shape == (3, 20)
    assert lsq.phi.shape == (2, 20) and lsq.cov.shape == (3, 3, 20) and lsq.obs_csm is None
    np.testing.assert_allclose(lsq.torquing.T, r.true_torquing, rtol=0, atol=1e-9)
    s = sim.simulate_stars(np.array([[1.0, 0, 0], [0, 0.6, 0.8]]), random_rotations(rng, (20,)))
    ref = np.broadcast_to(np.array([[1.0, 0, 0], [0, 0.6, 0.8]]), (20, 2, 3))
    st = stars.kernel(
        np.moveaxis(s, 0, -1), np.moveaxis(ref, 0, -1), np.eye(3)[..., None], star_angle_tol=1.0
    )
    assert isinstance(st, StarsChunk) and st.desired_in_present.shape == (3, 3, 20)
    np.testing.assert_allclose(st.angle_present, np.pi / 2, rtol=0, atol=1e-12)


def test_least_squares_details_come_out_batch_first(rng):
    r = _readings(rng, 4)
    sol = solver.docked_least_squares(r.csm_gimbals, r.lm_gimbals, details=True)
    assert sol.observations_csm.shape == (4, 2, 3)
    assert sol.a.shape == (4, 3, 3) and sol.weights.shape == (4, 2)
    # A rotates the LM's observations onto the CSM's (the Wahba fit).
    fitted = np.einsum("nij,noj->noi", sol.a, sol.observations_lm)
    np.testing.assert_allclose(fitted, sol.observations_csm, rtol=0, atol=1e-6)
