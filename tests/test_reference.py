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
