"""Each convention and erratum of CONVENTIONS.md, pinned: the literal reading fails and
the corrected one succeeds, against the simulator's truth."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import literal
from helpers.scenarios import single_case, wrap

import solver
from solver import DEG, docked_torquing_angles, star_torquing_angles
from solver import simulate as sim
from solver.rotations import (
    random_rotations,
    random_unit_vectors,
    rotation_angle,
    rotation_from_vector,
)

TIGHT = 1e-9  # radians; exact readings


def error_after(torquing: np.ndarray, r: sim.DockedReadings) -> float:
    new = solver.torque_platform(r.refsmmat_lm, torquing)
    return float(rotation_angle(new @ r.refsmmat_lm_desired.T))


@pytest.fixture
def case() -> sim.DockedReadings:
    return single_case(phi_deg=(50.0, 65.0), theta_deg=75.0, misalignment_deg=(3, -2, 5)).readings


def test_literal_transcription_agrees_with_the_solver(case):
    lit = literal.docked(case.csm_gimbals, case.lm_gimbals)
    sol = docked_torquing_angles(case.csm_gimbals, case.lm_gimbals)
    np.testing.assert_allclose(wrap(lit["torquing"] - sol.torquing), 0, atol=1e-12)
    assert error_after(lit["torquing"], case) < TIGHT


def test_eq_5b_lost_transpose(case):
    """R2 = SMNB5^T SMNB6 (section 4 has the transpose; eq 5b lost it)."""
    assert error_after(literal.docked(case.csm_gimbals, case.lm_gimbals)["torquing"], case) < TIGHT
    bad = literal.docked(case.csm_gimbals, case.lm_gimbals, eq_5b_transpose=False)
    assert error_after(bad["torquing"], case) > 1 * DEG


def test_eq_18_is_a_dot_product(case):
    s = single_case(phi_deg=(50.0, 65.0), theta_deg=75.0)
    true_theta = float(np.arccos(s.axes[0] @ s.axes[1]))
    good = literal.docked(s.readings.csm_gimbals, s.readings.lm_gimbals)
    assert good["theta"] == pytest.approx(true_theta, abs=1e-12)
    bad = literal.docked(s.readings.csm_gimbals, s.readings.lm_gimbals, theta_literal=True)
    assert not (abs(bad["theta"] - true_theta) < 1 * DEG)  # wrong, or NaN past |RV1-RV2| > 1
    sol = docked_torquing_angles(s.readings.csm_gimbals, s.readings.lm_gimbals)
    assert sol.theta == pytest.approx(true_theta, abs=1e-12)


def test_eq_1a_stray_row_is_debris():
    """The stray "[cos MGA sin MGA 0] (1a)" is Q2's first row; Q1 (1a) is the Y rotation."""
    mga = 0.7
    np.testing.assert_allclose(solver.q2(mga)[0], [np.cos(mga), np.sin(mga), 0.0])
    q1 = solver.q1(0.7)
    np.testing.assert_allclose(q1 @ [0, 1, 0], [0, 1, 0])
    np.testing.assert_allclose(q1 @ q1.T, np.eye(3), atol=1e-15)


def test_section_4_a1_line():
    """A1 = REFSMMAT_LM,desired REFSMMAT_CSM,actual^T A; every other reading is wrong."""
    desired = random_rotations(np.random.default_rng(11))
    s = single_case(misalignment_deg=(2, 1, -1), lm_offset_deg=60.0)
    r = s.readings
    r = sim.simulate_docked(
        r.csm_attitudes,
        refsmmat_csm=r.refsmmat_csm,
        refsmmat_lm=r.refsmmat_lm,
        refsmmat_lm_desired=desired,
        misalignment=s.misalignment,
    )
    for name in literal.A1_READINGS:
        out = literal.docked(
            r.csm_gimbals,
            r.lm_gimbals,
            a1_reading=name,
            refsmmat_csm=r.refsmmat_csm,
            refsmmat_lm_desired=desired,
        )
        err = error_after(out["torquing"], r)
        if name == "corrected":
            assert err < TIGHT
        else:
            assert err > 5 * DEG, name
    sol = docked_torquing_angles(
        r.csm_gimbals, r.lm_gimbals, refsmmat_csm=r.refsmmat_csm, refsmmat_lm_desired=desired
    )
    assert error_after(sol.torquing, r) < TIGHT


def test_a1_equals_lm_desired_times_lm_actual_transposed():
    s = single_case()
    r = s.readings
    desired = random_rotations(np.random.default_rng(5))
    sol = docked_torquing_angles(
        r.csm_gimbals,
        r.lm_gimbals,
        refsmmat_csm=r.refsmmat_csm,
        refsmmat_lm_desired=desired,
        details=True,
    )
    np.testing.assert_allclose(sol.a1, desired @ r.refsmmat_lm.T, atol=1e-12)


def test_mode2_x_axes_are_antiparallel_not_coincident():
    s = single_case(k=2, docking_index=0.7)
    r = s.readings
    good = literal.docked(r.csm_gimbals, r.lm_gimbals, mode=2)
    assert error_after(good["torquing"], r) < TIGHT
    coincident = literal.docked(r.csm_gimbals, r.lm_gimbals, mode=2, mode2_csm_sign=+1.0)
    assert error_after(coincident["torquing"], r) > 10 * DEG


def test_mode2_footnote_smnb4_is_lm_set_1():
    s = single_case(k=2, phi_deg=(47.0, 0.0))
    r = s.readings
    good = literal.docked(r.csm_gimbals, r.lm_gimbals, mode=2, footnote_lm_attitude=1)
    assert error_after(good["torquing"], r) < TIGHT
    # Read as LM attitude 2 (paired with CSM set 1) it is off by exactly phi1.
    bad = literal.docked(r.csm_gimbals, r.lm_gimbals, mode=2, footnote_lm_attitude=2)
    assert error_after(bad["torquing"], r) == pytest.approx(47.0 * DEG, abs=1e-10)


def test_torquing_order_is_y_then_z_then_x():
    """A1 = Q3(x) Q2(z) Q1(y); composing in another order misses a 40 deg case badly."""
    s = single_case(lm_offset_deg=40.0)
    r = s.readings
    sol = docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    x, y, z = sol.torquing
    assert error_after(sol.torquing, r) < TIGHT
    for wrong in (
        solver.q1(y) @ solver.q2(z) @ solver.q3(x),
        solver.q3(x) @ solver.q1(y) @ solver.q2(z),
    ):
        err = float(rotation_angle(wrong @ r.refsmmat_lm @ r.refsmmat_lm_desired.T))
        assert err > 2 * DEG
    assert abs(z) <= np.pi / 2


def test_docked_relations_of_the_nominal_docking(rng):
    """IGA_LM = IGA_CSM + 180, MGA_LM = -MGA_CSM, OGA_LM = 300 + index - OGA_CSM (degrees).

    The flown sign of the docking index (Apollo 13, 17); the 1968 memo's ring angle is -index.
    """
    g = np.stack(
        [rng.uniform(0, 360, 500), rng.uniform(-85, 85, 500), rng.uniform(0, 360, 500)], -1
    )
    index = rng.uniform(-30, 30, 500)
    r = random_rotations(rng, (500,))
    b = sim.nav_base_attitudes(g * DEG, r)[:, None]
    readings = sim.simulate_docked(b, refsmmat_csm=r, refsmmat_lm=r, docking_index=index * DEG)
    lm = readings.lm_gimbals[:, 0] / DEG
    expected = np.stack([g[:, 0] + 180, -g[:, 1], 300 + index - g[:, 2]], -1)
    np.testing.assert_allclose(wrap((lm - expected) * DEG), 0, atol=1e-11)


def test_rotation_vector_sign_agrees_between_vehicles():
    s = single_case(misalignment_deg=(20, 30, 40))
    sol = docked_torquing_angles(s.readings.csm_gimbals, s.readings.lm_gimbals, details=True)
    r = s.readings
    # Both are the same inertial axis, in each platform's coordinates, with the same sign.
    np.testing.assert_allclose(r.refsmmat_csm.T @ sol.rv1_csm, s.axes[0], atol=1e-12)
    np.testing.assert_allclose(r.refsmmat_lm.T @ sol.rv1_lm, s.axes[0], atol=1e-12)


# 1972 document ---------------------------------------------------------------------------


@pytest.fixture
def star_case():
    rng = np.random.default_rng(8)
    ref = random_unit_vectors(rng, (2,))
    while abs(ref[0] @ ref[1]) > 0.5:
        ref = random_unit_vectors(rng, (2,))
    desired = random_rotations(rng)
    present = rotation_from_vector([0.3, -0.5, 0.2]) @ desired
    return sim.simulate_stars(ref, present), ref, desired, present


def star_error(torquing, present, desired) -> float:
    return float(rotation_angle(solver.torque_platform(present, torquing) @ desired.T))


def test_1972_literal_transcription_agrees_with_the_solver(star_case):
    sp, ref, desired, present = star_case
    lit = literal.stars(sp, ref, desired)
    assert star_error(lit, present, desired) < TIGHT
    sol = star_torquing_angles(sp, ref, desired)
    np.testing.assert_allclose(wrap(lit - sol.torquing), 0, atol=1e-12)


def test_1972_eqs_6a_7a_minus_signs_are_underbars(star_case):
    sp, ref, desired, present = star_case
    assert (
        star_error(literal.stars(sp, ref, desired, eq_6a_minus=True), present, desired) > 10 * DEG
    )
    assert (
        star_error(literal.stars(sp, ref, desired, eq_7a_minus=True), present, desired) > 10 * DEG
    )
    # With both read as minus the signs cancel in U_D^T U, which is why the error hides.
    both = literal.stars(sp, ref, desired, eq_6a_minus=True, eq_7a_minus=True)
    assert star_error(both, present, desired) < TIGHT


def test_1972_eq_6c_as_printed_is_singular(star_case):
    sp, ref, desired, present = star_case
    u = literal.frame(sp[0], sp[1], eq_6c_literal=True)
    assert abs(np.linalg.det(u)) < 1e-15
    assert star_error(literal.stars(sp, ref, desired), present, desired) < TIGHT


def test_1972_figure_2c_swaps_sin_and_cos_of_theta_x(star_case):
    sp, ref, desired, present = star_case
    good = literal.stars(sp, ref, desired)
    swapped = literal.stars(sp, ref, desired, figure_2c=True)
    assert swapped[0] == pytest.approx(np.pi / 2 - good[0], abs=1e-12)
    assert star_error(swapped, present, desired) > 10 * DEG


def test_1972_x_dj_are_desired_projected_onto_present(star_case):
    sp, ref, desired, present = star_case
    sol = star_torquing_angles(sp, ref, desired)
    np.testing.assert_allclose(sol.desired_in_present, desired @ present.T, atol=1e-12)
    reversed_ = literal.stars(sp, ref, desired, reversed_projection=True)
    assert star_error(reversed_, present, desired) > 0.5 * DEG
