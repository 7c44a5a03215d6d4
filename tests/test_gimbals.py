"""Gimbal geometry (1969 eq 1), its inverse and ARCTRIG, against scipy and atan2."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from solver import arctrig, gimbals_from_smnb, q1, q2, q3, smnb
from solver.gimbals import ARCTRIG_SWITCH
from solver.units import DEG


def test_smnb_matches_scipy_intrinsic_yzx_transposed(rng):
    g = rng.uniform(-2 * np.pi, 2 * np.pi, (500, 3))
    expected = Rotation.from_euler("YZX", g).as_matrix().transpose(0, 2, 1)
    np.testing.assert_allclose(smnb(g), expected, rtol=0, atol=1e-15)


def test_smnb_is_the_literal_product_of_eq_1(rng):
    g = rng.uniform(-7, 7, (200, 3))
    literal = q3(g[:, 2]) @ q2(g[:, 1]) @ q1(g[:, 0])
    np.testing.assert_allclose(smnb(g), literal, rtol=0, atol=1e-15)


def test_q_matrices_are_rotations_about_y_z_x():
    a = 0.3
    # A passive rotation about an axis leaves that axis fixed and turns the others by -a.
    for q, axis in ((q1, [0, 1, 0]), (q2, [0, 0, 1]), (q3, [1, 0, 0])):
        m = q(a)
        np.testing.assert_allclose(m @ axis, axis, atol=1e-15)
        expected = Rotation.from_rotvec(np.array(axis) * a).as_matrix().T
        np.testing.assert_allclose(m, expected, atol=1e-15)


def test_smnb_batch_shapes(rng):
    g = rng.uniform(-3, 3, (2, 4, 5, 3))
    assert smnb(g).shape == (2, 4, 5, 3, 3)
    assert smnb(g[0, 0, 0]).shape == (3, 3)
    np.testing.assert_array_equal(smnb(g)[1, 2, 3], smnb(g[1, 2, 3]))


def test_inverse_round_trip_and_ranges(rng):
    g = np.stack(
        [
            rng.uniform(0, 2 * np.pi, 2000),
            rng.uniform(-1.55, 1.55, 2000),
            rng.uniform(0, 2 * np.pi, 2000),
        ],
        -1,
    )
    back = gimbals_from_smnb(smnb(g))
    np.testing.assert_allclose(back, g, atol=1e-12)
    assert (back[:, 0] >= 0).all() and (back[:, 0] < 2 * np.pi).all()
    assert (back[:, 2] >= 0).all() and (back[:, 2] < 2 * np.pi).all()
    assert (np.abs(back[:, 1]) <= np.pi / 2).all()


def test_inverse_of_scipy_matrices(rng):
    m = Rotation.random(300, random_state=1).as_matrix()
    np.testing.assert_allclose(smnb(gimbals_from_smnb(m)), m, atol=1e-14)


def test_inverse_maps_mga_beyond_90_to_the_equivalent_triple():
    g = np.array([10.0, 120.0, 30.0]) * DEG
    back = gimbals_from_smnb(smnb(g))
    np.testing.assert_allclose(back, np.array([190.0, 60.0, 210.0]) * DEG, atol=1e-12)


def test_inverse_at_gimbal_lock_keeps_the_matrix():
    for mga in (90.0, -90.0):
        g = np.array([25.0, mga, 40.0]) * DEG
        back = gimbals_from_smnb(smnb(g))
        assert np.isfinite(back).all()
        np.testing.assert_allclose(smnb(back), smnb(g), atol=1e-12)


@pytest.mark.parametrize("n", [10001])
def test_arctrig_equals_atan2_on_the_unit_circle(n):
    a = np.linspace(-np.pi, np.pi, n)
    s, c = np.sin(a), np.cos(a)
    got = arctrig(s, c)
    want = np.arctan2(s, c)
    # atan2(-0, -1) = -pi where ARCTRIG gives +pi: the same angle.
    diff = np.mod(got - want + np.pi, 2 * np.pi) - np.pi
    np.testing.assert_allclose(diff, 0.0, atol=2e-16 * 8)
    assert (got >= -np.pi).all() and (got <= np.pi).all()


def test_arctrig_branches_each_way_of_the_switch():
    for s in (ARCTRIG_SWITCH - 1e-9, ARCTRIG_SWITCH, ARCTRIG_SWITCH + 1e-9):
        for sign_s in (1.0, -1.0):
            for sign_c in (1.0, -1.0):
                ss = sign_s * s
                cc = sign_c * np.sqrt(1 - s * s)
                assert arctrig(ss, cc) == pytest.approx(np.arctan2(ss, cc), abs=1e-15)


def test_arctrig_minus_zero_is_plus_pi_like_fortran_sign():
    assert arctrig(-0.0, -1.0) == pytest.approx(np.pi)
    assert np.arctan2(-0.0, -1.0) == pytest.approx(-np.pi)


def test_arctrig_differs_from_atan2_off_the_unit_circle():
    # ARCTRIG uses one of S, C only: for a pair that is not unit length it is not atan2.
    s, c = 0.9, 0.9
    assert arctrig(s, c) == pytest.approx(np.arccos(0.9))
    assert abs(arctrig(s, c) - np.arctan2(s, c)) > 0.1


def test_arctrig_broadcasts(rng):
    a = rng.uniform(-np.pi, np.pi, (4, 5))
    assert arctrig(np.sin(a), np.cos(a)).shape == (4, 5)
    assert isinstance(arctrig(0.5, np.sqrt(0.75)), float)


def fortran_arctrig(s: float, c: float) -> float:
    """The note's FUNCTION ARCTRIG line by line, with ARCOS and ARSIN themselves."""
    import math

    sp = abs(s)
    x = math.copysign(1.0, s) if s != 0 else 1.0  # SIGN(1, S); +1 for S = 0
    if sp - 0.7072 >= 0:  # IF (SP - 0.7072) 1, 2, 2
        return x * math.acos(c)  # 2 ARCTRIG = X * ARCOS[C]
    out = math.asin(s)  # 1 ARCTRIG = ARSIN[S]
    if c < 0:  # IF (C) 4, 3, 3
        out = x * 3.141592654 - out  # 4 ARCTRIG = X * 3.141592654 - ARCTRIG
    return out


def test_arctrig_matches_the_fortran_line_by_line(rng):
    s = rng.uniform(-1, 1, 4000)
    c = rng.uniform(-1, 1, 4000)  # not unit pairs: every branch as written, on any input
    a = rng.uniform(-np.pi, np.pi, 4000)
    s = np.concatenate([s, np.sin(a), [0.0, -0.0, 0.7072, -0.7072]])
    c = np.concatenate([c, np.cos(a), [-1.0, -1.0, 0.5, -0.5]])
    want = np.array([fortran_arctrig(float(x), float(y)) for x, y in zip(s, c, strict=True)])
    # The Fortran's 3.141592654 is pi to 10 digits; the library uses pi itself.
    np.testing.assert_allclose(arctrig(s, c), want, rtol=0, atol=1e-9)
    exact_pi = np.where(
        np.abs(s) < 0.7072, np.where(c < 0, np.sign(want) * (np.pi - 3.141592654), 0), 0
    )
    np.testing.assert_allclose(arctrig(s, c), want + exact_pi, rtol=0, atol=5e-16)


def test_sin_cos_from_the_quarter_angle_tangent_is_numpy_to_a_few_ulp(rng):
    from solver.gimbals import sin_cos

    x = np.concatenate(
        [
            rng.uniform(-2 * np.pi, 2 * np.pi, 200_000),
            rng.uniform(-1e4, 1e4, 10_000),
            rng.uniform(-1e7, 1e7, 10_000),
            [0.0, -0.0, np.pi, -np.pi, np.pi / 2, -np.pi / 2, 2 * np.pi, 1e-300, 3 * np.pi],
            [np.nextafter(np.pi, 0), np.nextafter(-np.pi, 0), 1e-9, -1e-9],
        ]
    )
    s, c = sin_cos(x)
    np.testing.assert_allclose(s, np.sin(x), rtol=0, atol=4 * 2.2e-16)
    np.testing.assert_allclose(c, np.cos(x), rtol=0, atol=4 * 2.2e-16)
    small = np.abs(x) < 1e-6  # and relative accuracy where the sine is tiny
    np.testing.assert_allclose(s[small], np.sin(x[small]), rtol=1e-15)
    assert np.isfinite(s).all() and np.isfinite(c).all()
