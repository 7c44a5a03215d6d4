"""The eigen vector method (1969) against the simulator's ground truth."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.scenarios import random_scenario, single_case, wrap

import solver
from solver import ARCSEC, CDU_COUNT, DEG, Warn, docked_torquing_angles
from solver import simulate as sim
from solver.rotations import random_rotations, rotation_angle, rotation_from_vector

TIGHT = 1e-6 * ARCSEC  # the bound on the residual of exact readings


def residual(sol: solver.DockedSolution, r: sim.DockedReadings) -> np.ndarray:
    """Platform error after torquing, radians: the LM platform versus the desired one."""
    new = solver.torque_platform(r.refsmmat_lm, sol.torquing)
    return rotation_angle(new @ np.swapaxes(r.refsmmat_lm_desired, -1, -2))


def solve(r: sim.DockedReadings, **kw: object) -> solver.DockedSolution:
    return docked_torquing_angles(r.csm_gimbals, r.lm_gimbals, **kw)  # type: ignore[arg-type]


def solve_option(r: sim.DockedReadings, **kw: object) -> solver.DockedSolution:
    return solve(r, refsmmat_csm=r.refsmmat_csm, refsmmat_lm_desired=r.refsmmat_lm_desired, **kw)


@pytest.mark.parametrize("mis_deg", [0.0, 10.0, 90.0, 180.0])
def test_mode1_round_trip_any_misalignment(rng, mis_deg):
    s = random_scenario(rng, 400, misalignment_deg=mis_deg)
    sol = solve(s.readings)
    assert residual(sol, s.readings).max() < TIGHT
    np.testing.assert_allclose(wrap(sol.torquing - s.readings.true_torquing), 0, atol=1e-11)


@pytest.mark.parametrize("mis_deg", [0.0, 180.0])
def test_mode1_refsmmat_option_round_trip(rng, mis_deg):
    s = random_scenario(rng, 400, misalignment_deg=mis_deg, desired=True)
    sol = solve_option(s.readings)
    assert residual(sol, s.readings).max() < TIGHT


@pytest.mark.parametrize("x_axis_attitude", [1, 2])
@pytest.mark.parametrize("desired", [False, True])
def test_mode2_round_trip(rng, x_axis_attitude, desired):
    # Mode 2 assumes the X axes antiparallel: no misalignment (any docking index, any platforms).
    s = random_scenario(
        rng,
        400,
        misalignment_deg=0.0,
        desired=desired,
        k=2,
        docking_index=rng.uniform(-np.pi, np.pi, 400),
    )
    kw = {"mode": 2, "x_axis_attitude": x_axis_attitude}
    sol = solve_option(s.readings, **kw) if desired else solve(s.readings, **kw)
    assert residual(sol, s.readings).max() < TIGHT
    assert sol.phi2 is None


def test_mode1_large_lm_platform_offsets(rng):
    # The LM platform anywhere relative to the CSM's (random_scenario draws both uniformly),
    # including offsets near 180 deg.
    s = random_scenario(rng, 300)
    offsets = rotation_angle(s.readings.refsmmat_lm @ np.swapaxes(s.readings.refsmmat_csm, -1, -2))
    assert offsets.max() > 170 * DEG
    assert residual(solve(s.readings), s.readings).max() < TIGHT


def test_independent_of_navigation_base_misalignment():
    """The same attitudes and platforms with four different misalignments: one answer."""
    answers = []
    for mis in ([0, 0, 0], [2.0, -1.0, 0.5], [40.0, 30.0, -60.0], [0, 180.0, 0]):
        s = single_case(misalignment_deg=tuple(mis), docking_index=0.4)
        sol = solve(s.readings)
        assert residual(sol, s.readings) < TIGHT
        answers.append(sol.torquing)
    np.testing.assert_allclose(np.array(answers) - answers[0], 0.0, atol=1e-12)


def test_conventional_transfer_is_off_by_exactly_the_misalignment():
    for mis in ([0.5, 0.0, 0.0], [0.0, -2.0, 0.0], [1.0, 1.0, -3.0], [30.0, 40.0, 50.0]):
        s = single_case(misalignment_deg=tuple(mis), docking_index=0.4)
        r = s.readings
        conv = solver.transfer_torquing_angles(r.csm_gimbals[0], r.lm_gimbals[0], docking_index=0.4)
        new = solver.torque_platform(r.refsmmat_lm, conv.torquing)
        err = solver.platform_error(new, r.refsmmat_lm_desired)
        assert err == pytest.approx(np.linalg.norm(mis) * DEG, abs=1e-12)
        assert residual(solve(r), r) < TIGHT


def test_phi_and_theta_equal_the_true_maneuver(rng):
    s = random_scenario(rng, 300)
    sol = solve(s.readings)
    true_theta = np.arccos(np.sum(s.axes[:, 0] * s.axes[:, 1], -1))
    np.testing.assert_allclose(sol.phi1, s.phi[:, 0], atol=1e-12)
    np.testing.assert_allclose(sol.phi2, s.phi[:, 1], atol=1e-12)
    np.testing.assert_allclose(sol.theta, true_theta, atol=1e-12)


def test_eigen_axes_are_the_inertial_axes_in_each_platform(rng):
    s = random_scenario(rng, 200)
    r = s.readings
    sol = solve(r, details=True)
    for j, (rv_c, rv_l) in enumerate(((sol.rv1_csm, sol.rv1_lm), (sol.rv2_csm, sol.rv2_lm))):
        np.testing.assert_allclose(
            rv_c, np.einsum("nij,nj->ni", r.refsmmat_csm, s.axes[:, j]), atol=1e-12
        )
        np.testing.assert_allclose(
            rv_l, np.einsum("nij,nj->ni", r.refsmmat_lm, s.axes[:, j]), atol=1e-12
        )


def test_mode2_x_axis_is_the_docking_axis(rng):
    s = random_scenario(rng, 50, k=2, misalignment_deg=0.0)
    r = s.readings
    for xa in (1, 2):
        sol = solve(r, mode=2, x_axis_attitude=xa, details=True)
        lm_x_inertial = r.lm_attitudes[:, xa - 1, 0]  # LM +X, inertial
        np.testing.assert_allclose(
            sol.rv2_lm, np.einsum("nij,nj->ni", r.refsmmat_lm, lm_x_inertial), atol=1e-12
        )
        np.testing.assert_allclose(
            sol.rv2_csm, np.einsum("nij,nj->ni", r.refsmmat_csm, lm_x_inertial), atol=1e-12
        )


def test_a1_is_desired_axes_in_present_platform(rng):
    s = random_scenario(rng, 100, desired=True)
    r = s.readings
    sol = solve_option(r, details=True)
    np.testing.assert_allclose(
        sol.a1, r.refsmmat_lm_desired @ np.swapaxes(r.refsmmat_lm, -1, -2), atol=1e-12
    )


def test_mode2_with_misalignment_errs_by_the_misalignment_off_the_axis():
    # Mode 2 takes the docked X axes as antiparallel; a misalignment that tilts LM +X
    # turns the answer by that tilt; a pure roll about X does not matter.
    roll = single_case(misalignment_deg=(5.0, 0.0, 0.0), k=2)
    assert residual(solve(roll.readings, mode=2), roll.readings) < TIGHT
    tilt = single_case(misalignment_deg=(0.0, 2.0, 0.0), k=2)
    r = tilt.readings
    sol = solve(r, mode=2)
    # Both frames share UX = RV1; they differ by the turn about RV1 between the two vehicles'
    # X axes projected on the plane normal to RV1.
    u = tilt.axes[0]
    x_csm, x_lm = -r.csm_attitudes[0, 0], r.lm_attitudes[0, 0]
    p_csm, p_lm = (v - (v @ u) * u for v in (x_csm, x_lm))
    expected = np.arctan2(np.linalg.norm(np.cross(p_csm, p_lm)), p_csm @ p_lm)
    assert expected > 1.0 * DEG
    assert residual(sol, r) == pytest.approx(expected, abs=1e-12)
    assert Warn.THETA_DISAGREE & int(sol.warning_flags)


def test_cdu_quantized_readings_are_good_to_cdu_level(rng):
    s = random_scenario(rng, 2000, quantize_readings=True, max_mga_deg=60.0)
    sol = solve(s.readings)
    err = residual(sol, s.readings)
    # Well-conditioned geometry (phi, theta in 35-145 deg): a few CDU counts at worst.
    assert np.sqrt(np.mean(err**2)) < 2.0 * CDU_COUNT
    assert err.max() < 8 * CDU_COUNT
    assert err.max() > 1e-3 * CDU_COUNT  # the quantization is really there


def test_quantized_readings_raise_no_consistency_warnings(rng):
    """The consistency tolerances bound quantization: no false alarms over many cases."""
    s = random_scenario(
        rng, 3000, phi_deg=(5.0, 175.0), theta_deg=(5.0, 175.0), quantize_readings=True
    )
    sol = solve(s.readings, on_invalid="nan")
    flags = sol.warning_flags[sol.valid]
    assert not (flags & int(Warn.PHI_DISAGREE)).any()
    assert not (flags & int(Warn.THETA_DISAGREE)).any()


def test_tunnel_flex_is_detected():
    flex = np.array([[0, 0, 0], [0.0, 0.3, 0.0], [0.2, 0.0, 0.3]]) * DEG
    s = single_case(flex=flex, quantize_readings=True)
    sol = solve(s.readings)
    assert residual(sol, s.readings) > 3 * CDU_COUNT
    assert int(sol.warning_flags) & int(Warn.PHI_DISAGREE | Warn.THETA_DISAGREE)
    assert any("disagree" in w for w in sol.warnings)


def test_readings_that_are_not_simultaneous_are_detected():
    s = single_case(quantize_readings=True)
    r = s.readings
    # The LM read its second set after the stack had turned a further 0.5 deg.
    late = sim.maneuver(r.csm_attitudes[1], s.axes[:1], np.array([0.5 * DEG]))[1]
    lm_late = sim.simulate_docked(
        late[None], refsmmat_csm=r.refsmmat_csm, refsmmat_lm=r.refsmmat_lm, quantize_readings=True
    )
    lm = r.lm_gimbals.copy()
    lm[1] = lm_late.lm_gimbals[0]
    sol = docked_torquing_angles(r.csm_gimbals, lm)
    assert int(sol.warning_flags) & int(Warn.PHI_DISAGREE)


def test_poor_geometry_warnings():
    small = solve(single_case(phi_deg=(20.0, 70.0)).readings)
    assert int(small.warning_flags) == Warn.PHI1_SMALL
    assert "phi1 = 20.0000 deg is below 30 deg" in small.warnings[0]
    small2 = solve(single_case(phi_deg=(60.0, 12.0)).readings)
    assert int(small2.warning_flags) == Warn.PHI2_SMALL
    narrow = solve(single_case(theta_deg=20.0).readings)
    assert int(narrow.warning_flags) == Warn.THETA_POOR
    wide = solve(single_case(theta_deg=165.0).readings)
    assert int(wide.warning_flags) == Warn.THETA_POOR
    fine = solve(single_case(phi_deg=(30.0, 30.0), theta_deg=30.0).readings)
    assert fine.warnings == () and int(fine.warning_flags) == 0


def test_gimbal_lock_warning():
    # Attitude 1 of the CSM at MGA = 75 deg (set through its REFSMMAT).
    rng = np.random.default_rng(3)
    r_csm = random_rotations(rng)
    b1 = sim.nav_base_attitudes(np.array([10.0, 75.0, 20.0]) * DEG, r_csm)
    axes = sim.axes_at_angle(rng, 80 * DEG, ())
    att = sim.maneuver(b1, axes, np.array([40.0, 50.0]) * DEG)
    r = sim.simulate_docked(att, refsmmat_csm=r_csm, refsmmat_lm=r_csm)
    sol = solve(r)
    assert int(sol.warning_flags) & Warn.MGA_HIGH
    assert any("|MGA| = 75.00 deg" in w for w in sol.warnings)
    assert residual(sol, r) < TIGHT  # the formula itself is still fine


def test_batch_warning_texts_count_cases(rng):
    s = random_scenario(rng, 50, phi_deg=(10.0, 50.0))
    sol = solve(s.readings)
    count = int(((sol.warning_flags & int(Warn.PHI1_SMALL)) != 0).sum())
    assert count == int((s.phi[:, 0] < 30 * DEG).sum()) > 0
    text = next(w for w in sol.warnings if w.startswith("phi1_small"))
    assert f"{count} of 50 cases" in text


def test_broadcasting_refsmmats_over_a_batch(rng):
    s = random_scenario(rng, 20)
    r = s.readings
    desired = random_rotations(rng)
    # One CSM REFSMMAT per case, one desired REFSMMAT for all.
    sol = docked_torquing_angles(
        r.csm_gimbals, r.lm_gimbals, refsmmat_csm=r.refsmmat_csm, refsmmat_lm_desired=desired
    )
    new = solver.torque_platform(r.refsmmat_lm, sol.torquing)
    assert solver.platform_error(new, desired).max() < TIGHT


def test_two_dimensional_batch_shapes(rng):
    s = random_scenario(rng, 12)
    r = s.readings
    csm = r.csm_gimbals.reshape(3, 4, 3, 3)
    lm = r.lm_gimbals.reshape(3, 4, 3, 3)
    sol = docked_torquing_angles(csm, lm, details=True)
    assert sol.torquing.shape == (3, 4, 3)
    assert sol.phi1.shape == sol.theta.shape == sol.valid.shape == (3, 4)
    assert sol.a1.shape == (3, 4, 3, 3)
    np.testing.assert_allclose(sol.torquing.reshape(12, 3), solve(r).torquing, atol=1e-14)


def test_details_are_kept_only_when_asked():
    r = single_case().readings
    lean, full = solve(r), solve(r, details=True)
    assert lean.a1 is None and lean.rv1_csm is None and lean.rv2_lm is None
    np.testing.assert_array_equal(lean.torquing, full.torquing)
    assert full.a1 is not None and full.rv1_csm is not None


def test_single_case_fields_are_scalars():
    sol = solve(single_case().readings, details=True)
    assert isinstance(sol.phi1, float) and isinstance(sol.theta, float)
    assert sol.torquing.shape == (3,) and sol.a1.shape == (3, 3)
    assert bool(sol.valid) and int(sol.reason) == 0


def test_a_large_batch_runs_chunked_and_threaded(rng):
    from solver import _batch

    s = random_scenario(rng, 2 * _batch.PARALLEL_MIN + 123)
    r = s.readings
    sol = solve(r)
    assert residual(sol, r).max() < TIGHT
    # The chunked path agrees with small batches solved one chunk at a time.
    part = solve(s.map(lambda a: a[-123:]).readings)
    np.testing.assert_allclose(sol.torquing[-123:], part.torquing, rtol=0, atol=1e-13)


def test_solution_is_frozen():
    sol = solve(single_case().readings)
    with pytest.raises(AttributeError):
        sol.phi1 = 0.0  # type: ignore[misc]


def test_misalignment_is_a_rotation_of_the_lm_nav_base():
    # The simulator's own convention, pinned: LM NB axes are the nominal ones turned by
    # the rotation vector in LM NB axes.
    s = single_case(misalignment_deg=(0.0, 0.0, 3.0))
    r = s.readings
    nominal = sim.nominal_docking(0.0) @ r.csm_attitudes[0]
    turn = r.lm_attitudes[0] @ nominal.T  # LM NB from nominal LM NB
    np.testing.assert_allclose(turn, rotation_from_vector([0, 0, 3 * DEG]).T, atol=1e-14)
