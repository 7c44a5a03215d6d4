"""The sines and cosines of whole CDU counts from a table (``solver.gimbals.count_sin_cos``),
against the computed path over every count, and its fallback for readings that are not
whole counts; the eigen vector method's answers the same on either path.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import solver
from solver import eigen, gimbals
from solver import simulate as sim
from solver.gimbals import COUNTS, count_sin_cos, count_table, sin_cos
from solver.rotations import random_rotations
from solver.units import CDU_COUNT, DEG

EVERY_COUNT = np.arange(-(2**15), 2**15)
"""All 65,536 counts of the table, -2^15 to 2^15 - 1: angles from -2 pi to 2 pi."""


def counts_as_read(k: np.ndarray) -> np.ndarray:
    """Readings of whole counts as the simulator quantizes them: the count times CDU_COUNT."""
    return k.astype(np.float64) * CDU_COUNT


def test_the_table_covers_every_count_of_two_turns():
    assert COUNTS == EVERY_COUNT.size == 65_536
    sin, cos = count_table()
    assert sin.shape == cos.shape == (65_536,)
    assert not sin.flags.writeable and not cos.flags.writeable


def test_every_count_from_the_table_is_the_computed_sine_and_cosine_to_the_bit():
    x = counts_as_read(EVERY_COUNT)
    table = count_sin_cos(x)
    assert table is not None
    s, c = sin_cos(x)  # the path every other reading takes
    np.testing.assert_array_equal(table[0], s)
    np.testing.assert_array_equal(table[1], c)
    assert not np.signbit(table[1][x == 0]).any() and not np.signbit(table[0][x == 0]).any()


def test_every_count_from_the_table_is_numpy_and_libm_to_a_few_ulp():
    """Against numpy's sin and cos and, one by one, the C library's (math.sin): the table is
    the computed path's, which is within 4 ulp of either; where numpy's and the table's
    differ, neither is further than that from libm."""
    x = counts_as_read(EVERY_COUNT)
    table = count_sin_cos(x)
    assert table is not None
    s, c = table
    ulp = 4 * 2.0**-52
    np.testing.assert_allclose(s, np.sin(x), rtol=0, atol=ulp)
    np.testing.assert_allclose(c, np.cos(x), rtol=0, atol=ulp)
    libm_s = np.array([math.sin(v) for v in x])
    libm_c = np.array([math.cos(v) for v in x])
    np.testing.assert_allclose(s, libm_s, rtol=0, atol=ulp)
    np.testing.assert_allclose(c, libm_c, rtol=0, atol=ulp)
    # Published values at the quarter turns: 2^13 counts is 90 deg, 2^14 is 180 deg.
    for k, (sin_k, cos_k) in {2**13: (1, 0), 2**14: (0, -1), -(2**13): (-1, 0)}.items():
        i = k + 2**15
        assert abs(s[i] - sin_k) < 1e-15 and abs(c[i] - cos_k) < 1e-15


def test_counts_in_any_shape_and_order_come_back_in_place(rng):
    k = rng.integers(-(2**15), 2**15, (3, 7, 50))
    x = counts_as_read(k)
    table = count_sin_cos(x)
    assert table is not None
    s, c = table
    assert s.shape == c.shape == x.shape
    want_s, want_c = sin_cos(x)
    np.testing.assert_array_equal(s, want_s)
    np.testing.assert_array_equal(c, want_c)


@pytest.mark.parametrize(
    "bad",
    [
        np.nextafter(100 * CDU_COUNT, 1.0),  # one ulp off a whole count
        0.1,  # an angle as read by a resolver, not a CDU
        2**15 * CDU_COUNT,  # a whole count, but a turn up: beyond the table
        -(2**15 + 1) * CDU_COUNT,  # a turn and a count down
        np.nan,
        np.inf,
        -np.inf,
    ],
)
@pytest.mark.parametrize("where", [0, 15, 16, 999])  # among the first looked at, or after
def test_one_reading_that_is_not_a_whole_count_sends_the_batch_to_the_computed_path(bad, where):
    x = counts_as_read(np.arange(-500, 500))
    x[where] = bad
    assert count_sin_cos(x) is None


def test_empty_and_non_count_batches_are_computed(rng):
    assert count_sin_cos(np.empty((3, 0))) is None
    assert count_sin_cos(rng.uniform(-np.pi, np.pi, (3, 100))) is None
    assert count_sin_cos(counts_as_read(np.array([-(2**15), 2**15 - 1]))) is not None


def _cases(rng, n, quantize):
    axes = sim.axes_at_angle(rng, rng.uniform(40, 140, n) * DEG, (n,))
    att = sim.maneuver(random_rotations(rng, (n,)), axes, rng.uniform(40, 140, (n, 2)) * DEG)
    return sim.simulate_docked(
        att,
        refsmmat_csm=random_rotations(rng, (n,)),
        refsmmat_lm=random_rotations(rng, (n,)),
        misalignment=rng.normal(0, 2 * DEG, (n, 3)),
        quantize_readings=quantize,
    )


@pytest.mark.parametrize("mode", [1, 2])
def test_the_eigen_method_gives_the_same_bits_from_the_table_as_computed(rng, monkeypatch, mode):
    """Quantized readings go through the table; the same readings with the table turned off
    (the computed path) give every output to the bit, the warnings too."""
    r = _cases(rng, 40_000, quantize=True)  # several chunks, on both threads
    k = 3 if mode == 1 else 2
    csm, lm = r.csm_gimbals[:, :k], r.lm_gimbals[:, :k]
    csm[7, 1, 0] += 0.01  # one case the LM disagrees with: its warning, from both paths
    csm[7, 1, 0] = np.round(csm[7, 1, 0] / CDU_COUNT) * CDU_COUNT
    used = []

    def spy(x):
        out = gimbals.count_sin_cos(x)
        used.append(out is not None)
        return out

    monkeypatch.setattr(eigen, "count_sin_cos", spy)
    table = solver.docked_torquing_angles(csm, lm, mode=mode, on_invalid="nan", details=True)
    assert used and all(used)
    monkeypatch.setattr(eigen, "count_sin_cos", lambda x: None)
    computed = solver.docked_torquing_angles(csm, lm, mode=mode, on_invalid="nan", details=True)
    assert table.warnings and table.warnings == computed.warnings
    for field in ("torquing", "phi1", "phi2", "theta", "warning_flags", "valid", "reason"):
        np.testing.assert_array_equal(getattr(table, field), getattr(computed, field), field)
    for field in ("rv1_csm", "rv2_csm", "rv1_lm", "rv2_lm", "a1"):
        np.testing.assert_array_equal(getattr(table, field), getattr(computed, field), field)


def test_readings_that_are_not_counts_are_solved_as_before(rng, monkeypatch):
    """Readings as read (not quantized) never reach the table and are solved, right, by the
    computed path: the simulator's truth to rounding."""
    r = _cases(rng, 2_000, quantize=False)
    used = []

    def spy(x):
        out = gimbals.count_sin_cos(x)
        used.append(out is not None)
        return out

    monkeypatch.setattr(eigen, "count_sin_cos", spy)
    sol = solver.docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    assert used and not any(used)
    np.testing.assert_allclose(sol.torquing, r.true_torquing, rtol=0, atol=1e-9)


def test_a_nan_reading_is_still_reported_beside_whole_counts(rng):
    r = _cases(rng, 10, quantize=True)
    csm = r.csm_gimbals.copy()
    csm[3, 2, 1] = np.nan
    sol = solver.docked_torquing_angles(csm, r.lm_gimbals, on_invalid="nan")
    assert not sol.valid[3] and sol.valid[np.arange(10) != 3].all()
    assert np.isnan(sol.torquing[3]).all()
    others = np.arange(10) != 3  # solved as they are without the NaN case, from the table
    alone = solver.docked_torquing_angles(csm[others], r.lm_gimbals[others])
    np.testing.assert_array_equal(sol.torquing[others], alone.torquing)
