"""Reference outputs of the solver before its layers were split (issue 17), for
``tests/test_reference.py``: every answer must stay the same.

Run with the old code first on the path, from a worktree of commit 13a08f6:

    git worktree add --detach /tmp/old-layers 13a08f6
    PYTHONPATH=/tmp/old-layers uv run python tests/data/make_reference.py tests/data/reference_13a08f6.npz

The inputs are drawn here from fixed seeds with the simulator's plain functions; the
outputs are those of the code on the path.
"""

from __future__ import annotations

import sys

import numpy as np

import solver
from solver import DEG
from solver import simulate as sim
from solver.rotations import random_rotations, random_unit_vectors


def readings(rng: np.random.Generator, n: int, k: int) -> sim.DockedReadings:
    axes = random_unit_vectors(rng, (n, k - 1))
    att = sim.maneuver(random_rotations(rng, (n,)), axes, rng.uniform(35, 145, (n, k - 1)) * DEG)
    return sim.simulate_docked(
        att,
        refsmmat_csm=random_rotations(rng, (n,)),
        refsmmat_lm=random_rotations(rng, (n,)),
        misalignment=random_unit_vectors(rng, (n,)) * rng.uniform(0, 2 * DEG, (n, 1)),
        docking_index=rng.uniform(-np.pi, np.pi, n),
        noise_sigma=1e-4,
        rng=rng,
    )


def main(path: str) -> None:
    print("reference outputs of", solver.__file__)
    out: dict[str, np.ndarray] = {}
    rng = np.random.default_rng(17)
    n = 100
    for k in (3, 2, 5):
        r = readings(rng, n, k)
        out[f"csm{k}"], out[f"lm{k}"] = r.csm_gimbals, r.lm_gimbals
        out[f"rc{k}"], out[f"rd{k}"] = r.refsmmat_csm, random_rotations(rng, (n,))
    out["simulated_csm"], out["simulated_lm"] = out["csm5"], out["lm5"]
    for mode, k in ((1, 3), (2, 2)):
        csm, lm = out[f"csm{k}"], out[f"lm{k}"]
        opt = {"refsmmat_csm": out[f"rc{k}"], "refsmmat_lm_desired": out[f"rd{k}"]}
        for tag, kw in (("", {}), ("_opt", opt)):
            p = solver.predicted_docked_error(csm, lm, mode=mode, **kw)
            out[f"pred{mode}{tag}_jacobian"] = p.jacobian
            out[f"pred{mode}{tag}_covariance"] = p.covariance
            out[f"pred{mode}{tag}_total"] = p.total
            s = solver.docked_torquing_angles(csm, lm, mode=mode, on_invalid="nan", **kw)
            out[f"eigen{mode}{tag}_torquing"] = s.torquing
            out[f"eigen{mode}{tag}_flags"] = s.warning_flags
    p = solver.predicted_docked_error(out["csm2"], out["lm2"], mode=2, x_axis_attitude=2)
    out["pred2_x2_jacobian"] = p.jacobian
    for k, x in ((5, ()), (3, ()), (5, (1, 4))):
        csm, lm = out[f"csm{k}"], out[f"lm{k}"]
        tag = f"lsq{k}" + "".join(map(str, x))
        for opt_tag, kw in (
            ("", {}),
            ("_opt", {"refsmmat_csm": out[f"rc{k}"], "refsmmat_lm_desired": out[f"rd{k}"]}),
        ):
            sol = solver.docked_least_squares(csm, lm, x_axis_attitudes=x, on_invalid="nan", **kw)
            for field in ("torquing", "predicted_error", "covariance", "weights", "theta"):
                out[f"{tag}{opt_tag}_{field}"] = getattr(sol, field)
            out[f"{tag}{opt_tag}_flags"] = sol.warning_flags
    # Stars.
    sr = random_unit_vectors(rng, (n, 2))
    m = random_rotations(rng, (n,))
    sp = sim.simulate_stars(sr, random_rotations(rng, (n,)), sigma=1e-4, rng=rng)
    out["stars_present"], out["stars_reference"], out["m_r_ds"] = sp, sr, m
    s = solver.star_torquing_angles(sp, sr, m, on_invalid="nan")
    out["stars_torquing"] = s.torquing
    out["stars_jacobian"] = solver.accuracy.star_jacobian(sp, sr, m)
    out["transfer_torquing"] = solver.transfer_torquing_angles(
        out["csm3"][:, 0], out["lm3"][:, 0], docking_index=0.1, on_invalid="nan"
    ).torquing
    # Plans.
    starts = np.array([[10.0, 5.0, 20.0], [200.0, -30.0, 100.0], [300.0, 40.0, 330.0]]) * DEG
    out["plan_starts"] = starts
    for mode, att in ((1, None), (2, None), ("lsq", 4)):
        for i, g in enumerate(starts):
            plan = solver.plan_docked_maneuvers(g, mode=mode, attitudes=att, docking_index=0.05)
            for field in ("csm_gimbals", "lm_gimbals", "axes", "phi", "predicted_error", "theta"):
                out[f"plan{mode}_{i}_{field}"] = np.asarray(getattr(plan, field))
    np.savez_compressed(path, **out)


if __name__ == "__main__":
    main(sys.argv[1])
