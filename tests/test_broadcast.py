"""Broadcasting as docs/library.md documents it, empty batches, and inputs at the edge of float.

A single case against a batch (of readings, of REFSMMATs, of stars, of docking indexes)
must solve every case as if it came alone, bit for bit, and each answer must be the
simulator's truth.  A batch of zero cases gives empty results of the right shapes.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from helpers.scenarios import single_case

import solver
from solver import ARCSEC, DEG, DegenerateGeometryError, Reason, Warn, accuracy
from solver import simulate as sim
from solver.rotations import random_rotations, random_unit_vectors

TIGHT = 1e-6 * ARCSEC


def assert_equals_singles(fn, args, kwargs, shape, batched):
    """``fn(*args, **kwargs)`` on the batch equals ``fn`` on each case alone, every field.

    ``batched`` names the arguments (positions or keywords) that carry the batch; the
    others are single cases that broadcast.
    """
    batch = fn(*args, **kwargs)
    for i in np.ndindex(*shape):
        one = fn(
            *(np.asarray(a)[i] if j in batched else a for j, a in enumerate(args)),
            **{k: np.asarray(v)[i] if k in batched else v for k, v in kwargs.items()},
        )
        for field in dataclasses.fields(one):
            a, b = getattr(one, field.name), getattr(batch, field.name)
            if field.name in ("warnings", "mode") or a is None:
                continue
            np.testing.assert_array_equal(np.asarray(b)[i], a, err_msg=f"{field.name} at {i}")
    return batch


def residual(refsmmat, torquing, desired):
    return solver.platform_error(solver.torque_platform(refsmmat, torquing), desired)


@pytest.fixture
def lm_batch(rng):
    """One set of attitudes and one CSM platform; four LM platforms: the CSM readings are
    one case (the simulator gives them once), the LM readings a batch of four."""
    axes = sim.axes_at_angle(rng, 80 * DEG)
    att = sim.maneuver(random_rotations(rng), axes, np.radians([60.0, 70.0]))
    r_lm = random_rotations(rng, (4,))
    return sim.simulate_docked(
        att,
        refsmmat_csm=random_rotations(rng),
        refsmmat_lm=r_lm,
        misalignment=np.radians([0.5, -1.0, 2.0]),
    )


def test_docked_single_csm_case_against_a_batch_of_lm_readings(lm_batch):
    r = lm_batch
    csm = r.csm_gimbals
    assert csm.shape == (3, 3) and r.lm_gimbals.shape == (4, 3, 3)
    sol = assert_equals_singles(solver.docked_torquing_angles, (csm, r.lm_gimbals), {}, (4,), {1})
    assert sol.torquing.shape == (4, 3)
    assert residual(r.refsmmat_lm, sol.torquing, r.refsmmat_lm_desired).max() < TIGHT
    # The very call of the report: one case against two copies of the other.
    two = solver.docked_torquing_angles(csm, np.stack([r.lm_gimbals[0]] * 2))
    np.testing.assert_array_equal(two.torquing, [sol.torquing[0]] * 2)


def test_docked_single_case_against_a_batch_of_refsmmats(rng):
    s = single_case()
    r = s.readings
    desired = random_rotations(rng, (2, 3))
    kw = {"refsmmat_csm": r.refsmmat_csm, "refsmmat_lm_desired": desired}
    sol = assert_equals_singles(
        solver.docked_torquing_angles,
        (r.csm_gimbals, r.lm_gimbals),
        kw,
        (2, 3),
        {"refsmmat_lm_desired"},
    )
    assert sol.torquing.shape == (2, 3, 3) and sol.phi1.shape == (2, 3)
    assert residual(r.refsmmat_lm, sol.torquing, desired).max() < TIGHT
    # Both REFSMMATs batched, the readings single.
    kw2 = {"refsmmat_csm": np.stack([r.refsmmat_csm] * 3), "refsmmat_lm_desired": desired[0, 0]}
    sol2 = assert_equals_singles(
        solver.docked_torquing_angles, (r.csm_gimbals, r.lm_gimbals), kw2, (3,), {"refsmmat_csm"}
    )
    assert residual(r.refsmmat_lm, sol2.torquing, desired[0, 0]).max() < TIGHT


def test_docked_batch_against_one_refsmmat_pair(rng):
    axes = sim.axes_at_angle(rng, 80 * DEG, (4,))
    att = sim.maneuver(random_rotations(rng, (4,)), axes, np.radians([60.0, 70.0]))
    r = sim.simulate_docked(
        att, refsmmat_csm=random_rotations(rng), refsmmat_lm=random_rotations(rng, (4,))
    )
    desired = random_rotations(rng)
    kw = {"refsmmat_csm": r.refsmmat_csm, "refsmmat_lm_desired": desired}
    sol = assert_equals_singles(
        solver.docked_torquing_angles, (r.csm_gimbals, r.lm_gimbals), kw, (4,), {0, 1}
    )
    assert residual(r.refsmmat_lm, sol.torquing, desired).max() < TIGHT


def test_docked_broadcast_in_nan_mode_refuses_only_the_bad_case(lm_batch, rng):
    r = lm_batch
    desired = random_rotations(rng, (4,))
    desired[2, 0, 0] = np.nan
    desired[3] *= 1e308  # finite, not a rotation: refused without an overflow warning
    kw = {"refsmmat_csm": r.refsmmat_csm, "refsmmat_lm_desired": desired, "on_invalid": "nan"}
    sol = assert_equals_singles(
        solver.docked_torquing_angles,
        (r.csm_gimbals, r.lm_gimbals),
        kw,
        (4,),
        {1, "refsmmat_lm_desired"},
    )
    assert sol.valid.tolist() == [True, True, False, False]
    assert sol.reason.tolist()[2:] == [Reason.NONFINITE_INPUT, Reason.NOT_ORTHONORMAL]
    assert np.isnan(sol.torquing[2:]).all()
    assert residual(r.refsmmat_lm[:2], sol.torquing[:2], desired[:2]).max() < TIGHT


@pytest.fixture
def star_case(rng):
    ref = random_unit_vectors(rng, (2,))
    present = random_rotations(rng, (3,))
    return ref, present, sim.simulate_stars(ref, present)


def test_stars_single_sighting_against_a_batch_of_desired_platforms(star_case, rng):
    ref, present, sp = star_case
    desired = random_rotations(rng, (5,))
    sol = assert_equals_singles(solver.star_torquing_angles, (sp[0], ref, desired), {}, (5,), {2})
    assert sol.torquing.shape == (5, 3) and sol.star_angle_present.shape == (5,)
    assert residual(present[0], sol.torquing, desired).max() < TIGHT
    # The report's call: the same stars as sighted and catalogued, two identity platforms.
    p = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    two = solver.star_torquing_angles(p, p, np.stack([np.eye(3)] * 2))
    np.testing.assert_allclose(two.torquing, 0.0, atol=1e-15)


def test_stars_batch_of_sightings_against_one_desired_platform(star_case, rng):
    ref, present, sp = star_case
    desired = random_rotations(rng)
    sol = assert_equals_singles(solver.star_torquing_angles, (sp, ref, desired), {}, (3,), {0})
    assert residual(present, sol.torquing, desired).max() < TIGHT


def test_stars_broadcast_in_nan_mode(star_case, rng):
    ref, present, sp = star_case
    desired = random_rotations(rng, (3,))
    desired[1, 2, 2] = np.inf
    sol = assert_equals_singles(
        solver.star_torquing_angles, (sp[0], ref, desired), {"on_invalid": "nan"}, (3,), {2}
    )
    assert sol.valid.tolist() == [True, False, True]
    assert residual(present[0], sol.torquing[[0, 2]], desired[[0, 2]]).max() < TIGHT


def test_transfer_broadcasts_readings_refsmmats_and_docking_index(rng):
    n = 4
    att = random_rotations(rng, (n, 1))
    rc, rl, rd = random_rotations(rng), random_rotations(rng, (n,)), random_rotations(rng, (n,))
    index = rng.uniform(-0.5, 0.5, n)
    r = sim.simulate_docked(
        att, refsmmat_csm=rc, refsmmat_lm=rl, refsmmat_lm_desired=rd, docking_index=index
    )
    csm, lm = r.csm_gimbals[:, 0], r.lm_gimbals[:, 0]
    kw = {"docking_index": index, "refsmmat_csm": rc, "refsmmat_lm_desired": rd}
    sol = assert_equals_singles(
        solver.transfer_torquing_angles,
        (csm, lm),
        kw,
        (n,),
        {0, 1, "docking_index", "refsmmat_lm_desired"},
    )
    # No misalignment: the conventional method is exact.
    ok = sol.valid
    assert residual(rl[ok], sol.torquing[ok], rd[ok]).max() < 1e-9
    # One CSM reading against a batch of docking indexes: the LM readings of each.
    lm_pred = solver.transfer_lm_gimbals(csm[0], docking_index=index)
    for i in range(n):
        one = solver.transfer_lm_gimbals(csm[0], docking_index=index[i])
        np.testing.assert_array_equal(lm_pred[i], one)
        truth = sim.simulate_docked(att[0], refsmmat_csm=rc, refsmmat_lm=rc, docking_index=index[i])
        np.testing.assert_allclose(
            solver.smnb(lm_pred[i]), solver.smnb(truth.lm_gimbals[0]), atol=1e-12
        )
    # A batch of LM platforms against one CSM reading.
    lm_many = solver.transfer_lm_gimbals(csm[0], refsmmat_csm=rc, refsmmat_lm=rl)
    for i in range(n):
        np.testing.assert_array_equal(
            lm_many[i], solver.transfer_lm_gimbals(csm[0], refsmmat_csm=rc, refsmmat_lm=rl[i])
        )


def test_transfer_single_case_against_a_batch_in_nan_mode(rng):
    g = np.array([0.3, 0.2, 0.1])
    lm = solver.transfer_lm_gimbals(g)
    desired = random_rotations(rng, (3,))
    desired[0, 1, 1] = np.nan
    kw = {"refsmmat_csm": np.eye(3), "refsmmat_lm_desired": desired, "on_invalid": "nan"}
    sol = assert_equals_singles(
        solver.transfer_torquing_angles, (g, lm), kw, (3,), {"refsmmat_lm_desired"}
    )
    assert sol.valid.tolist() == [False, True, True]
    index = np.array([0.0, np.nan])
    sol2 = solver.transfer_torquing_angles(g, lm, docking_index=index, on_invalid="nan")
    assert sol2.valid.tolist() == [True, False]
    assert sol2.reason[1] == Reason.NONFINITE_INPUT
    np.testing.assert_allclose(sol2.torquing[0], 0.0, atol=1e-12)


# Empty batches --------------------------------------------------------------------------


def test_empty_batches_give_empty_results():
    g0 = np.zeros((0, 3, 3))
    eye = np.eye(3)
    for kw in ({}, {"refsmmat_csm": np.zeros((0, 3, 3)), "refsmmat_lm_desired": eye}):
        for details in (False, True):
            sol = solver.docked_torquing_angles(g0, g0, details=details, **kw)
            assert sol.torquing.shape == (0, 3) and sol.phi1.shape == (0,)
            assert sol.valid.shape == (0,) and sol.warnings == ()
            if details:
                assert sol.a1 is not None and sol.a1.shape == (0, 3, 3)
    m2 = solver.docked_torquing_angles(np.zeros((2, 0, 2, 3)), np.zeros((2, 3)), mode=2)
    assert m2.torquing.shape == (2, 0, 3) and m2.phi2 is None
    stars = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    for args in ((np.zeros((0, 2, 3)), stars, eye), (stars, stars, np.zeros((0, 3, 3)))):
        st = solver.star_torquing_angles(*args, on_invalid="nan")
        assert st.torquing.shape == (0, 3) and st.desired_in_present.shape == (0, 3, 3)
        assert st.star_angle_present.shape == (0,)
    tr = solver.transfer_torquing_angles(np.zeros((0, 3)), np.zeros(3))
    assert tr.torquing.shape == (0, 3) and tr.a1.shape == (0, 3, 3)
    assert solver.transfer_lm_gimbals(np.zeros((0, 3))).shape == (0, 3)
    assert solver.transfer_lm_gimbals(np.zeros(3), docking_index=np.zeros(0)).shape == (0, 3)
    pd = solver.predicted_docked_error(g0, g0)
    assert pd.total.shape == (0,) and pd.jacobian.shape == (0, 3, 18)
    ps = solver.predicted_star_error(np.zeros((0, 2, 3)), stars, eye, sigma=1e-5)
    assert ps.total.shape == (0,) and ps.per_axis.shape == (0, 3)
    assert solver.smnb(np.zeros((0, 3))).shape == (0, 3, 3)
    assert solver.gimbals_from_smnb(np.zeros((0, 3, 3))).shape == (0, 3)
    assert solver.torque_platform(np.zeros((0, 3, 3)), np.zeros(3)).shape == (0, 3, 3)
    assert solver.platform_error(np.zeros((0, 3, 3)), eye).shape == (0,)


# Inputs at the edge of float ------------------------------------------------------------


def test_huge_reading_error_means_no_consistency_warning():
    flexed = single_case(flex=np.radians([[0, 0, 0], [0.3, 0, 0], [0, 0.3, 0]]))
    r = flexed.readings
    default = solver.docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    assert default.warning_flags & (Warn.PHI_DISAGREE | Warn.THETA_DISAGREE)
    for e in (np.pi / 12, 1.0, 1e308):
        sol = solver.docked_torquing_angles(r.csm_gimbals, r.lm_gimbals, reading_error=e)
        assert not sol.warning_flags & (Warn.PHI_DISAGREE | Warn.THETA_DISAGREE)
        np.testing.assert_array_equal(sol.torquing, default.torquing)


def test_star_vectors_of_any_length_are_normalised(star_case, rng):
    ref, _, sp = star_case
    desired = random_rotations(rng)
    unit = solver.star_torquing_angles(sp[0], ref, desired)
    for scale in (2.0**600, 1e200, 1e-8, 1e300):
        sol = solver.star_torquing_angles(sp[0] * scale, ref * scale, desired)
        np.testing.assert_allclose(sol.torquing, unit.torquing, atol=1e-14)
        assert not sol.warnings
    # A power of two scales exactly: the same bits.
    exact = solver.star_torquing_angles(sp[0] * 2.0**600, ref * 2.0**-20, desired)
    np.testing.assert_array_equal(exact.torquing, unit.torquing)
    pred = solver.predicted_star_error(sp[0] * 1e200, ref, desired, sigma=1e-5)
    base = solver.predicted_star_error(sp[0], ref, desired, sigma=1e-5)
    np.testing.assert_allclose(pred.total, base.total, rtol=1e-12)
    with pytest.raises(ValueError, match=r"length >= 1e-09\), got .* \(length 1e-200\)"):
        solver.star_torquing_angles(sp[0] * 1e-200, ref, desired)


@pytest.mark.parametrize("big", [1e308, 1e200, -1e300])
def test_huge_matrix_entries_are_refused_without_a_warning(big):
    s = single_case()
    r = s.readings
    bad = np.eye(3) * big
    with pytest.raises(ValueError, match=r"Expected `refsmmat_lm_desired` to be a rotation"):
        solver.docked_torquing_angles(
            r.csm_gimbals, r.lm_gimbals, refsmmat_csm=np.eye(3), refsmmat_lm_desired=bad
        )
    stars = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    with pytest.raises(ValueError, match=r"Expected `m_r_ds` to be a rotation"):
        solver.star_torquing_angles(stars, stars, bad)
    with pytest.raises(ValueError, match=r"Expected `refsmmat` to be a rotation"):
        solver.platform_error(bad, np.eye(3))
    with pytest.raises(ValueError, match=r"Expected `m` to be a rotation"):
        solver.gimbals_from_smnb(bad)
    with pytest.raises(ValueError, match=r"Expected `refsmmat_lm` to be a rotation"):
        solver.transfer_lm_gimbals(np.zeros(3), refsmmat_csm=np.eye(3), refsmmat_lm=bad)


def test_nan_torquing_of_a_refused_case_carries_through_the_building_blocks():
    t = np.array([[0.1, 0.2, 0.3], [np.nan, 0.0, 0.0], [np.inf, 0.0, 0.0]])
    new = solver.torque_platform(np.eye(3), t)
    assert np.isfinite(new[0]).all() and np.isnan(new[1:]).any(axis=(1, 2)).all()
    err = solver.platform_error(new, np.eye(3))
    assert np.isfinite(err[0]) and np.isnan(err[1:]).all()


# The accuracy functions refuse what the solvers refuse ------------------------------------


def test_predicted_error_refuses_what_the_solver_refuses():
    r = single_case().readings
    c, lm = r.csm_gimbals, r.lm_gimbals
    with pytest.raises(ValueError, match=r"Expected `mode` to be one of 1, 2, got 7"):
        solver.predicted_docked_error(c, lm, mode=7)
    with pytest.raises(ValueError, match=r"Expected `mode` to be one of 1, 2, got 7"):
        accuracy.docked_jacobian(c, lm, mode=7)
    with pytest.raises(ValueError, match=r"both or neither .*got only `refsmmat_csm`"):
        solver.predicted_docked_error(c, lm, refsmmat_csm=np.eye(3))
    with pytest.raises(ValueError, match=r"both or neither .*got only `refsmmat_lm_desired`"):
        accuracy.docked_jacobian(c, lm, refsmmat_lm_desired=np.eye(3))
    with pytest.raises(ValueError, match=r"`x_axis_attitude` only with mode 2"):
        solver.predicted_docked_error(c, lm, x_axis_attitude=2)
    with pytest.raises(ValueError, match=r"Expected `csm_gimbals` to be finite"):
        solver.predicted_docked_error(c * np.nan, lm)
    with pytest.raises(ValueError, match=r"`refsmmat_csm` to be a rotation matrix"):
        solver.predicted_docked_error(
            c, lm, refsmmat_csm=2 * np.eye(3), refsmmat_lm_desired=np.eye(3)
        )
    with pytest.raises(ValueError, match=r"Expected `noise` to be 'cdu' or a sigma >= 0"):
        solver.predicted_docked_error(c, lm, noise=1e308)
    with pytest.raises(ValueError, match=r"Expected `noise` .*got True"):
        solver.predicted_docked_error(c, lm, noise=True)
    stars = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    with pytest.raises(ValueError, match=r"Expected `sigma` to be a sigma >= 0 .*got 'cdu'"):
        solver.predicted_star_error(stars, stars, np.eye(3), sigma="cdu")
    with pytest.raises(ValueError, match=r"`stars_present` to hold nonzero star"):
        solver.predicted_star_error(stars * 0, stars, np.eye(3), sigma=1e-5)


def test_predicted_error_refuses_degenerate_geometry_as_the_solver_does():
    r = single_case(phi_deg=(0.02, 60.0)).readings
    with pytest.raises(DegenerateGeometryError) as solver_info:
        solver.docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    with pytest.raises(DegenerateGeometryError, match=r"phi1 = 0.0200 deg") as info:
        solver.predicted_docked_error(r.csm_gimbals, r.lm_gimbals)
    assert info.value.reason == solver_info.value.reason == Reason.PHI1_DEGENERATE
    assert info.value.value == pytest.approx(0.02, abs=1e-6)
    r2 = single_case(theta_deg=0.02).readings
    with pytest.raises(DegenerateGeometryError, match=r"theta = 0.0200 deg") as info2:
        solver.predicted_docked_error(
            np.stack([r.csm_gimbals * 0 + r2.csm_gimbals] * 2), r2.lm_gimbals
        )
    assert info2.value.reason == Reason.AXES_PARALLEL and info2.value.index == (0,)
    a = np.array([1.0, 0.0, 0.0])
    b = np.array([np.cos(1e-4), np.sin(1e-4), 0.0])
    with pytest.raises(DegenerateGeometryError, match="star_separation"):
        solver.predicted_star_error([a, b], [a, b], np.eye(3), sigma=1e-5)


def test_no_warning_escapes_the_cases_above():
    """The module runs with filterwarnings=error; this pins that the errstate guards are on
    by checking one overflow-prone call under an explicit 'error' filter too."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        stars = np.array([[1e308, 1e308, 0], [0, 1e308, -1e308]])
        sol = solver.star_torquing_angles(stars, stars, np.eye(3))
        np.testing.assert_allclose(sol.torquing, 0.0, atol=1e-15)
