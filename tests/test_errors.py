"""Every error path: degenerate geometry, malformed input, and the NaN mode for batches."""

from __future__ import annotations

import re

import numpy as np
import pytest
from helpers import literal
from helpers.scenarios import random_scenario, single_case

import solver
from solver import (
    DEG,
    DegenerateGeometryError,
    Reason,
    docked_torquing_angles,
    star_torquing_angles,
)
from solver import simulate as sim
from solver.rotations import random_rotations, rotation_about


def readings(**kw):
    return single_case(**kw).readings


# Degenerate geometry --------------------------------------------------------------------


@pytest.mark.parametrize("phi1_deg", [0.03, 179.97])
def test_phi1_near_0_or_180_is_refused(phi1_deg):
    r = readings(phi_deg=(phi1_deg, 60.0))
    with pytest.raises(DegenerateGeometryError) as info:
        docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    e = info.value
    assert e.quantity == "phi1" and e.reason == Reason.PHI1_DEGENERATE and e.index == ()
    assert e.value == pytest.approx(phi1_deg, abs=1e-6)
    assert re.search(rf"phi1 = {phi1_deg:.4f} deg \(sin phi1 = .* < 0.001\)", str(e))
    assert "maneuver between 30 and 150 deg" in str(e)
    assert isinstance(e, ValueError)


def test_phi2_near_0_is_refused():
    r = readings(phi_deg=(60.0, 0.02))
    with pytest.raises(DegenerateGeometryError, match=r"phi2 = 0\.0200 deg") as info:
        docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    assert info.value.reason == Reason.PHI2_DEGENERATE


def test_phi_just_inside_the_threshold_is_solved():
    r = readings(phi_deg=(0.1, 60.0))  # sin(0.1 deg) = 1.7e-3 > 1e-3
    sol = docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    assert sol.warning_flags & solver.Warn.PHI1_SMALL


def test_phi_near_180_would_otherwise_flip_sign_silently(rng):
    """Why the threshold exists: within noise of 180 deg the axis sign is a coin toss."""
    s = random_scenario(rng, 400, phi_deg=(179.999, 180.0), noise_sigma=10 * solver.ARCSEC)
    sol = docked_torquing_angles(s.readings.csm_gimbals, s.readings.lm_gimbals, on_invalid="nan")
    assert not sol.valid.any()
    assert (sol.reason & Reason.PHI1_DEGENERATE).all()
    assert np.isnan(sol.torquing).all()
    # The formulas without the check: a large share of the answers are far off, with no NaN.
    r = s.readings
    errs = []
    for i in range(100):
        t = literal.docked(r.csm_gimbals[i], r.lm_gimbals[i])["torquing"]
        new = solver.torque_platform(r.refsmmat_lm[i], t)
        errs.append(float(solver.platform_error(new, r.refsmmat_lm_desired[i])))
    assert np.isfinite(errs).all()
    assert np.mean(np.array(errs) > 90 * DEG) > 0.3


def test_parallel_eigen_axes_are_refused():
    r = readings(theta_deg=0.02)
    with pytest.raises(
        DegenerateGeometryError, match=r"theta = 0.0200 deg .*two eigen axes are parallel"
    ) as info:
        docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    assert info.value.quantity == "theta" and info.value.reason == Reason.AXES_PARALLEL


def test_mode2_axis_along_x_is_refused():
    # Attitude 1 to 2 is a pure roll about the docked X axis.
    rng = np.random.default_rng(2)
    r_csm = random_rotations(rng)
    b1 = random_rotations(rng)
    att = sim.maneuver(b1, b1[0][None], np.array([50 * DEG]))
    r = sim.simulate_docked(att, refsmmat_csm=r_csm, refsmmat_lm=r_csm)
    with pytest.raises(
        DegenerateGeometryError, match="rotation axis and the docked X axis are parallel"
    ):
        docked_torquing_angles(r.csm_gimbals, r.lm_gimbals, mode=2)


def test_required_theta_z_near_90_is_refused():
    s = single_case()
    r = s.readings
    # Desired = the actual LM platform turned by Y, then 89.99 deg about Z.
    desired = solver.torquing_matrix(np.array([0.1, 0.2, 89.99 * DEG])) @ r.refsmmat_lm
    with pytest.raises(
        DegenerateGeometryError, match=r"theta_Z = 89.99\d\d deg .*two steps"
    ) as info:
        docked_torquing_angles(
            r.csm_gimbals, r.lm_gimbals, refsmmat_csm=r.refsmmat_csm, refsmmat_lm_desired=desired
        )
    assert info.value.quantity == "theta_z"
    ok = solver.torquing_matrix(np.array([0.1, 0.2, 89.0 * DEG])) @ r.refsmmat_lm
    sol = docked_torquing_angles(
        r.csm_gimbals, r.lm_gimbals, refsmmat_csm=r.refsmmat_csm, refsmmat_lm_desired=ok
    )
    assert sol.torquing[2] == pytest.approx(89.0 * DEG, abs=1e-9)


def test_stars_parallel_and_theta_z_refused():
    m = np.eye(3)
    a = np.array([1.0, 0.0, 0.0])
    b = rotation_about([0, 0, 1], 0.03 * DEG) @ a
    with pytest.raises(DegenerateGeometryError, match=r"stars are 0.0300 deg apart") as info:
        star_torquing_angles([a, b], [a, b], m)
    assert info.value.reason == Reason.AXES_PARALLEL
    ref = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    present = solver.torquing_matrix(np.array([0.0, 0.0, 89.99 * DEG])).T
    sp = sim.simulate_stars(ref, present)
    with pytest.raises(DegenerateGeometryError, match="theta_Z"):
        star_torquing_angles(sp, ref, m)


def test_transfer_theta_z_refused():
    g = np.array([0.3, 0.2, 0.1])
    lm = solver.transfer_lm_gimbals(g)
    desired = solver.torquing_matrix(np.array([0.0, 0.0, 89.99 * DEG]))
    with pytest.raises(DegenerateGeometryError, match="theta_Z"):
        solver.transfer_torquing_angles(g, lm, refsmmat_csm=np.eye(3), refsmmat_lm_desired=desired)


def test_batch_raises_at_the_first_offending_index(rng):
    s = random_scenario(rng, 10)
    bad = readings(phi_deg=(0.01, 60.0))
    csm = s.readings.csm_gimbals.copy()
    lm = s.readings.lm_gimbals.copy()
    for i in (6, 3):
        csm[i], lm[i] = bad.csm_gimbals, bad.lm_gimbals
    with pytest.raises(DegenerateGeometryError, match=r"at index \(3,\)$") as info:
        docked_torquing_angles(csm, lm)
    assert info.value.index == (3,)
    with pytest.raises(DegenerateGeometryError) as info2:
        docked_torquing_angles(csm.reshape(2, 5, 3, 3), lm.reshape(2, 5, 3, 3))
    assert info2.value.index == (0, 3)


def test_nan_mode_marks_only_the_bad_entries(rng):
    s = random_scenario(rng, 8)
    csm = s.readings.csm_gimbals.copy()
    lm = s.readings.lm_gimbals.copy()
    bad = readings(phi_deg=(0.01, 60.0))
    csm[2], lm[2] = bad.csm_gimbals, bad.lm_gimbals
    csm[5, 1, 1] = np.nan
    lm[6, 0, 0] = np.inf
    sol = docked_torquing_angles(csm, lm, on_invalid="nan", details=True)
    assert sol.valid.tolist() == [True, True, False, True, True, False, False, True]
    assert sol.reason[2] == Reason.PHI1_DEGENERATE
    assert sol.reason[5] == Reason.NONFINITE_INPUT and sol.reason[6] == Reason.NONFINITE_INPUT
    assert np.isnan(sol.torquing[[2, 5, 6]]).all() and np.isnan(sol.phi1[[2, 5, 6]]).all()
    assert np.isnan(sol.a1[[2, 5, 6]]).all()
    good = sol.valid
    ref = docked_torquing_angles(s.readings.csm_gimbals[good], s.readings.lm_gimbals[good])
    np.testing.assert_array_equal(sol.torquing[good], ref.torquing)
    assert solver.flags.reason_names(int(sol.reason[5])) == ["nonfinite_input"]


def test_nan_mode_bad_refsmmat_per_case(rng):
    s = random_scenario(rng, 4, desired=True)
    r = s.readings
    rc = r.refsmmat_csm.copy()
    rc[1] *= 1.01  # not orthonormal
    rd = r.refsmmat_lm_desired.copy()
    rd[3] = -rd[3]  # determinant -1
    sol = docked_torquing_angles(
        r.csm_gimbals, r.lm_gimbals, refsmmat_csm=rc, refsmmat_lm_desired=rd, on_invalid="nan"
    )
    assert sol.valid.tolist() == [True, False, True, False]
    assert (sol.reason[[1, 3]] == Reason.NOT_ORTHONORMAL).all()


def test_stars_nan_mode(rng):
    ref = np.array([[[1.0, 0, 0], [0, 1.0, 0]]] * 3)
    sp = ref.copy()
    sp[1, 0] = 0.0
    sp[2, 1, 2] = np.nan
    sol = star_torquing_angles(sp, ref, np.eye(3), on_invalid="nan")
    assert sol.valid.tolist() == [True, False, False]
    assert sol.reason.tolist() == [0, Reason.ZERO_VECTOR, Reason.NONFINITE_INPUT]
    np.testing.assert_allclose(sol.torquing[0], 0, atol=1e-15)


# Malformed input -------------------------------------------------------------------------

G3 = np.tile([0.1, 0.2, 0.3], (3, 1))


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        (
            {"csm_gimbals": np.zeros((2, 3))},
            r"Expected `csm_gimbals` to have shape \(\.\.\., 3, 3\) .*mode 1.*, got \(2, 3\)",
        ),
        (
            {"lm_gimbals": np.zeros((3, 4))},
            r"Expected `lm_gimbals` to have shape \(\.\.\., 3, 3\).*got \(3, 4\)",
        ),
        ({"csm_gimbals": np.zeros(3)}, r"`csm_gimbals` to have shape .*got \(3,\)"),
        ({"csm_gimbals": [[0, 0, 0], [0, 0], [0, 0, 0]]}, r"`csm_gimbals` .*ragged"),
        (
            {"csm_gimbals": [["a", "b", "c"]] * 3},
            r"`csm_gimbals` to be an array of real numbers.*dtype <U1",
        ),
        ({"csm_gimbals": np.ones((3, 3), bool)}, r"real numbers .*got dtype bool"),
        ({"csm_gimbals": np.ones((3, 3), complex)}, r"got dtype complex128"),
        (
            {"csm_gimbals": G3 * np.nan},
            r"Expected `csm_gimbals` to be finite, got nan at element \(0, 0\)",
        ),
        (
            {"lm_gimbals": np.where(np.eye(3) > 0, np.inf, 0.1)},
            r"`lm_gimbals` to be finite, got inf",
        ),
        ({"mode": 3}, r"Expected `mode` to be one of 1, 2, got 3"),
        ({"mode": True}, r"Expected `mode` to be one of 1, 2, got True"),
        ({"mode": "1"}, r"Expected `mode` to be one of 1, 2, got '1'"),
        ({"x_axis_attitude": 2}, r"Expected `x_axis_attitude` only with mode 2"),
        ({"mode": 2, "x_axis_attitude": 3}, r"Expected `x_axis_attitude` to be one of 1, 2, got 3"),
        (
            {"mode": 2},
            r"`csm_gimbals` to have shape \(\.\.\., 2, 3\) \(2 attitudes .*mode 2\), got \(3, 3\)",
        ),
        ({"refsmmat_csm": np.eye(3)}, r"both or neither .*got only `refsmmat_csm`"),
        ({"refsmmat_lm_desired": np.eye(3)}, r"both or neither .*got only `refsmmat_lm_desired`"),
        (
            {"refsmmat_csm": np.eye(3) * 1.001, "refsmmat_lm_desired": np.eye(3)},
            r"Expected `refsmmat_csm` to be a rotation matrix \(orthonormal to 1e-06, determinant \+1\), got max \|M M\^T - I\| = 0.002",
        ),
        (
            {"refsmmat_csm": np.eye(3), "refsmmat_lm_desired": np.diag([1.0, 1, -1])},
            r"`refsmmat_lm_desired` to be a rotation matrix .*determinant -1",
        ),
        (
            {"refsmmat_csm": np.eye(2), "refsmmat_lm_desired": np.eye(3)},
            r"`refsmmat_csm` to have shape \(\.\.\., 3, 3\)",
        ),
        (
            {"reading_error": -1.0},
            r"Expected `reading_error` to be a finite angle >= 0 in radians, got -1.0",
        ),
        ({"reading_error": "x"}, r"`reading_error` .*got 'x'"),
        ({"on_invalid": "skip"}, r"Expected `on_invalid` to be 'raise' or 'nan', got 'skip'"),
    ],
)
def test_docked_value_errors(kwargs, pattern):
    args = {"csm_gimbals": G3, "lm_gimbals": G3, **kwargs}
    with pytest.raises(ValueError, match=pattern) as info:
        docked_torquing_angles(**args)
    assert not isinstance(info.value, DegenerateGeometryError)


def test_batch_shapes_that_do_not_broadcast():
    with pytest.raises(
        ValueError,
        match=r"batch \(leading\) dimensions .*broadcast.*`csm_gimbals` \(2,\), `lm_gimbals` \(3,\)",
    ):
        docked_torquing_angles(np.zeros((2, 3, 3)), np.zeros((3, 3, 3)))


def test_bad_refsmmat_in_a_batch_names_the_index():
    rc = np.stack([np.eye(3)] * 4)
    rc[2, 0, 0] = 2.0
    with pytest.raises(
        ValueError, match=r"`refsmmat_csm` to be a rotation matrix .* at index \(2,\)"
    ):
        docked_torquing_angles(
            np.zeros((4, 3, 3)), np.zeros((4, 3, 3)), refsmmat_csm=rc, refsmmat_lm_desired=np.eye(3)
        )


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (
            ([[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]], np.eye(3)),
            r"Expected `stars_present` to hold nonzero star direction vectors \(length >= 1e-09\), got \[0.0, 0.0, 0.0\] \(length 0\) for star 1",
        ),
        (
            ([[1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 0, 0]], np.eye(3)),
            r"`stars_reference` to hold nonzero .* for star 2",
        ),
        (
            ([[1, 0, 0]], [[1, 0, 0], [0, 1, 0]], np.eye(3)),
            r"`stars_present` to have shape \(\.\.\., 2, 3\) \(two star unit vectors\), got \(1, 3\)",
        ),
        (
            ([[1, 0, 0], [0, 1, np.nan]], [[1, 0, 0], [0, 1, 0]], np.eye(3)),
            r"`stars_present` to be finite, got nan",
        ),
        (
            ([[1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]], np.eye(3) * 2),
            r"`m_r_ds` to be a rotation matrix",
        ),
        (
            ([[1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]], np.eye(4)),
            r"`m_r_ds` to have shape \(\.\.\., 3, 3\)",
        ),
    ],
)
def test_star_value_errors(args, pattern):
    with pytest.raises(ValueError, match=pattern):
        star_torquing_angles(*args)


def test_star_angle_tol_must_be_an_angle():
    with pytest.raises(ValueError, match="`star_angle_tol` to be a finite angle"):
        star_torquing_angles(
            [[1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]], np.eye(3), star_angle_tol=np.nan
        )


@pytest.mark.parametrize(
    ("call", "pattern"),
    [
        (
            lambda: solver.transfer_lm_gimbals([1.0, 2.0]),
            r"`csm_gimbals` to have shape \(\.\.\., 3\)",
        ),
        (lambda: solver.transfer_lm_gimbals([np.nan, 0, 0]), r"`csm_gimbals` to be finite"),
        (
            lambda: solver.transfer_lm_gimbals([0, 0, 0], docking_index=np.inf),
            r"`docking_index` to be finite",
        ),
        (lambda: solver.transfer_torquing_angles([0, 0, 0], [0, 0]), r"`lm_gimbals` to have shape"),
        (lambda: solver.smnb([1, 2]), r"`gimbals` to have shape \(\.\.\., 3\)"),
        (lambda: solver.gimbals_from_smnb(np.eye(2)), r"`m` to have shape \(\.\.\., 3, 3\)"),
        (
            lambda: solver.torque_platform(np.eye(3), [1, 2]),
            r"`torquing` to have shape \(\.\.\., 3\)",
        ),
    ],
)
def test_other_value_errors(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()


def test_outputs_are_finite_exactly_where_valid(rng):
    s = random_scenario(rng, 2000, phi_deg=(0.0, 180.0), theta_deg=(0.0, 180.0))
    r = s.readings
    sol = docked_torquing_angles(r.csm_gimbals, r.lm_gimbals, on_invalid="nan", details=True)
    assert 0 < (~sol.valid).sum() < 2000
    for field in (sol.torquing, sol.rv1_csm, sol.a1, sol.phi1, sol.theta):
        flat = field.reshape(2000, -1)
        assert np.isfinite(flat[sol.valid]).all() and np.isnan(flat[~sol.valid]).all()
    # The valid ones alone, in raise mode, give the same finite answers.
    ok = docked_torquing_angles(r.csm_gimbals[sol.valid], r.lm_gimbals[sol.valid])
    np.testing.assert_array_equal(ok.torquing, sol.torquing[sol.valid])


def test_flag_names_decode_the_bits():
    assert solver.flags.reason_names(int(Reason.PHI1_DEGENERATE | Reason.AXES_PARALLEL)) == [
        "phi1_degenerate",
        "axes_parallel",
    ]
    assert solver.flags.warn_names(int(solver.Warn.MGA_HIGH | solver.Warn.PHI1_SMALL)) == [
        "phi1_small",
        "mga_high",
    ]
    assert solver.flags.warn_names(0) == []


def test_rotation_from_vector_names_its_argument_on_a_bad_shape():
    """A (2,) vector raised IndexError from inside the skew matrix."""
    from solver.rotations import rotation_from_vector

    with pytest.raises(
        ValueError, match=r"Expected `rotvec` to have shape \(\.\.\., 3\).*got \(2,\)"
    ):
        rotation_from_vector([1.0, 2.0])
    with pytest.raises(ValueError, match="Expected `rotvec` to be an array of real numbers"):
        rotation_from_vector("x")
