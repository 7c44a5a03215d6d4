"""Every answer stays the same across issue 17's refactoring: the outputs of commit 13a08f6
(``tests/data/make_reference.py`` made them, from the old code) against today's.

Solvers bit for bit; least squares and predictions to 1e-12 relative; plans identical.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import solver
from solver import accuracy

REF = np.load(Path(__file__).parent / "data" / "reference_13a08f6.npz")
RTOL = 1e-12


def close(actual: np.ndarray, key: str, rtol: float = RTOL) -> None:
    """Relative to the array's scale: a Jacobian's zero columns are zero to rounding."""
    want = REF[key]
    scale = np.nanmax(np.abs(want)) if want.size else 1.0
    np.testing.assert_allclose(actual, want, rtol=rtol, atol=rtol * scale, err_msg=key)


@pytest.mark.parametrize("mode, k", [(1, 3), (2, 2)])
@pytest.mark.parametrize("option", [False, True])
def test_predicted_docked_error_unchanged(mode: int, k: int, option: bool) -> None:
    tag = "_opt" if option else ""
    kw = {"refsmmat_csm": REF[f"rc{k}"], "refsmmat_lm_desired": REF[f"rd{k}"]} if option else {}
    p = solver.predicted_docked_error(REF[f"csm{k}"], REF[f"lm{k}"], mode=mode, **kw)
    close(p.jacobian, f"pred{mode}{tag}_jacobian")
    close(p.covariance, f"pred{mode}{tag}_covariance")
    np.testing.assert_allclose(p.total, REF[f"pred{mode}{tag}_total"], rtol=RTOL)
    s = solver.docked_torquing_angles(
        REF[f"csm{k}"], REF[f"lm{k}"], mode=mode, on_invalid="nan", **kw
    )
    np.testing.assert_array_equal(s.torquing, REF[f"eigen{mode}{tag}_torquing"])
    np.testing.assert_array_equal(s.warning_flags, REF[f"eigen{mode}{tag}_flags"])


def test_mode_2_x_axis_at_attitude_2_unchanged() -> None:
    p = solver.predicted_docked_error(REF["csm2"], REF["lm2"], mode=2, x_axis_attitude=2)
    close(p.jacobian, "pred2_x2_jacobian")


@pytest.mark.parametrize("k, x", [(5, ()), (3, ()), (5, (1, 4))])
@pytest.mark.parametrize("option", [False, True])
def test_least_squares_unchanged(k: int, x: tuple[int, ...], option: bool) -> None:
    tag = f"lsq{k}" + "".join(map(str, x)) + ("_opt" if option else "")
    kw = {"refsmmat_csm": REF[f"rc{k}"], "refsmmat_lm_desired": REF[f"rd{k}"]} if option else {}
    sol = solver.docked_least_squares(
        REF[f"csm{k}"], REF[f"lm{k}"], x_axis_attitudes=x, on_invalid="nan", **kw
    )
    for field in ("torquing", "predicted_error", "covariance", "weights", "theta"):
        close(getattr(sol, field), f"{tag}_{field}")
    np.testing.assert_array_equal(sol.warning_flags, REF[f"{tag}_flags"])


def test_stars_and_transfer_unchanged() -> None:
    sp, sr, m = REF["stars_present"], REF["stars_reference"], REF["m_r_ds"]
    s = solver.star_torquing_angles(sp, sr, m, on_invalid="nan")
    np.testing.assert_array_equal(s.torquing, REF["stars_torquing"])
    close(accuracy.star_jacobian(sp, sr, m), "stars_jacobian")
    t = solver.transfer_torquing_angles(
        REF["csm3"][:, 0], REF["lm3"][:, 0], docking_index=0.1, on_invalid="nan"
    )
    np.testing.assert_array_equal(t.torquing, REF["transfer_torquing"])


@pytest.mark.parametrize("mode, attitudes", [(1, None), (2, None), ("lsq", 4)])
def test_plans_unchanged(mode: int | str, attitudes: int | None) -> None:
    for i, g in enumerate(REF["plan_starts"]):
        plan = solver.plan_docked_maneuvers(g, mode=mode, attitudes=attitudes, docking_index=0.05)
        for field in ("csm_gimbals", "lm_gimbals", "axes", "phi"):
            np.testing.assert_array_equal(getattr(plan, field), REF[f"plan{mode}_{i}_{field}"])
        close(np.asarray(plan.predicted_error), f"plan{mode}_{i}_predicted_error")
        close(np.asarray(plan.theta), f"plan{mode}_{i}_theta")


def test_unchecked_simulator_reproduces_the_old_readings() -> None:
    """The explorer's simulator without the checks (``docked_readings``) gives 13a08f6's
    readings: the first batch of ``make_reference.py`` (three attitudes), drawn again.  To rounding,
    not bit for bit: the simulator's own refactoring since moved the last bit of 40% of
    them (3.6e-15 rad at most), before this path existed."""
    from solver import DEG
    from solver import simulate as sim
    from solver.rotations import random_rotations, random_unit_vectors

    rng = np.random.default_rng(17)
    n = 100
    for k in (3,):  # the old code drew the noise of the later batches otherwise
        axes = random_unit_vectors(rng, (n, k - 1))
        att = sim.maneuver(
            random_rotations(rng, (n,)), axes, rng.uniform(35, 145, (n, k - 1)) * DEG
        )
        r_csm = random_rotations(rng, (n,))
        r_lm = random_rotations(rng, (n,))
        mis = random_unit_vectors(rng, (n,)) * rng.uniform(0, 2 * DEG, (n, 1))
        index = rng.uniform(-np.pi, np.pi, n)
        r = sim.docked_readings(
            att,
            refsmmat_csm=r_csm,
            refsmmat_lm=r_lm,
            refsmmat_lm_desired=r_csm,
            misalignment=mis,
            docking_index=index,
            flex=None,
            noise_sigma=1e-4,
            quantize_readings=False,
            rng=rng,
        )
        np.testing.assert_allclose(r.csm_gimbals, REF[f"csm{k}"], rtol=0, atol=1e-14)
        np.testing.assert_allclose(r.lm_gimbals, REF[f"lm{k}"], rtol=0, atol=1e-14)
