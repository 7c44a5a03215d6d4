"""The maneuver planner from random starts: Monte Carlo of each plan, its path, its time.

Starts: IGA and OGA uniform, MGA uniform in [-50, 50] deg, a random CSM
platform, the LM platform estimate within 10 deg of the CSM's, a docking index
within +-10 deg; only starts whose LM |MGA| is also within 50 deg.  For each
plan:

- Monte Carlo of the simulator flying it (each attitude to within 0.5 deg, so that
  the CSM's quantization errors vary too): the actual LM platform within 1 deg of
  the estimate, a navigation-base misalignment up to 1 deg (mode 1 and least
  squares; none in mode 2, which assumes it away), readings quantized to CDU
  counts, solved by the plan's method; the RMS residual platform error (targets
  for mode 1: mean over starts at most 30 arcsec, none above 40);
- its path simulated independently of the planner: each maneuver's rotation
  recovered from the two attitudes, sampled at 721 points, gimbal angles read by
  the simulator (target: |MGA| never above the limit);
- the time to plan (target under a second).

``uv run python benchmarks/planner.py [--starts N] [--cases N] [--smoke]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

import solver
from solver import ARCSEC, DEG
from solver import simulate as sim
from solver.planner import ManeuverPlan, PlanMode, plan_docked_maneuvers
from solver.rotations import random_rotations, random_unit_vectors, rotation_from_vector


def random_start(rng: np.random.Generator) -> dict:
    while True:
        g = np.array([rng.uniform(0, 360), rng.uniform(-50, 50), rng.uniform(0, 360)]) * DEG
        rc = random_rotations(rng)
        rl = rotation_from_vector(random_unit_vectors(rng) * rng.uniform(0, 10) * DEG) @ rc
        index = rng.uniform(-10, 10) * DEG
        b = sim.nav_base_attitudes(g, rc)
        lm = sim.gimbal_angles(sim.nominal_docking(index) @ b @ rl.T)
        if abs(lm[1]) <= 50 * DEG:
            return {"g": g, "rc": rc, "rl": rl, "index": index}


def path_max_mga(plan: ManeuverPlan, start: dict, samples: int = 721) -> float:
    """Largest |MGA| of either IMU along the plan, sampled, from the simulator alone."""
    b = sim.nav_base_attitudes(plan.csm_gimbals, start["rc"])  # (k, 3, 3)
    worst = 0.0
    t = np.linspace(0.0, 1.0, samples)[:, None]
    for j in range(len(b) - 1):
        # B_{j+1} = B_j R^T: R = B_{j+1}^T B_j, the shortest rotation between the two.
        rotvec = solver.rotations.rotation_vector(b[j + 1].T @ b[j])
        path = b[j] @ np.swapaxes(rotation_from_vector(t * rotvec), -1, -2)
        csm = sim.gimbal_angles(path @ start["rc"].T)
        lm = sim.gimbal_angles(sim.nominal_docking(start["index"]) @ path @ start["rl"].T)
        worst = max(worst, float(np.abs(csm[:, 1]).max()), float(np.abs(lm[:, 1]).max()))
    return worst


def monte_carlo(
    rng: np.random.Generator, plan: ManeuverPlan, start: dict, n: int
) -> tuple[float, float]:
    """RMS residual (radians) of the plan flown n times, and the RMS of the prediction."""
    b = sim.nav_base_attitudes(plan.csm_gimbals, start["rc"])
    k = len(b)
    # The crew flies each attitude to within half a degree (so the CSM's quantization
    # errors vary from case to case too, as they would).
    flown = rotation_from_vector(
        random_unit_vectors(rng, (n, k)) * rng.uniform(0, 0.5 * DEG, (n, k, 1))
    )
    offset = random_unit_vectors(rng, (n,)) * rng.uniform(0, 1 * DEG, (n, 1))
    actual_lm = rotation_from_vector(offset) @ start["rl"]
    mode2 = plan.mode is PlanMode.MODE_2
    mis = (
        np.zeros((n, 3)) if mode2 else random_unit_vectors(rng, (n,)) * rng.uniform(0, DEG, (n, 1))
    )
    r = sim.simulate_docked(
        b @ flown,
        refsmmat_csm=start["rc"],
        refsmmat_lm=actual_lm,
        misalignment=mis,
        docking_index=start["index"],
        quantize_readings=True,
    )
    if plan.mode is PlanMode.LSQ:
        sol = solver.docked_least_squares(r.csm_gimbals, r.lm_gimbals, on_invalid="nan")
        torquing, predicted = sol.torquing, sol.predicted_error
    else:
        m = plan.mode.code
        assert isinstance(m, int)
        torquing = solver.docked_torquing_angles(
            r.csm_gimbals, r.lm_gimbals, mode=m, on_invalid="nan"
        ).torquing
        predicted = solver.predicted_docked_error(r.csm_gimbals, r.lm_gimbals, mode=m).total
    e = solver.platform_error(solver.torque_platform(actual_lm, torquing), r.refsmmat_lm_desired)
    return float(np.sqrt(np.nanmean(e**2))), float(np.sqrt(np.mean(predicted**2)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--starts", type=int, default=200)
    parser.add_argument("--cases", type=int, default=2000, help="Monte Carlo cases per plan")
    parser.add_argument("--seed", type=int, default=1969)
    parser.add_argument("--smoke", action="store_true", help="a small run, to check it works")
    args = parser.parse_args()
    starts, cases = (4, 200) if args.smoke else (args.starts, args.cases)
    rng = np.random.default_rng(args.seed)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, numpy {np.__version__}; {starts} random starts "
        f"(|MGA| <= 50 deg), {cases} Monte Carlo cases per plan, max_mga 70 deg"
    )
    print(
        "\nmode     k   MC RMS mean / max   predicted/MC   path |MGA| max   plan time median / max"
    )
    for mode, k in ((1, 3), (2, 2), ("lsq", 3), ("lsq", 4), ("lsq", 6)):
        runs = starts if mode == 1 else max(starts // 4, 2)
        rms, ratio, mga, times = [], [], [], []
        for _ in range(runs):
            start = random_start(rng)
            t0 = time.perf_counter()
            plan = plan_docked_maneuvers(
                start["g"],
                attitudes=k,
                mode=mode,
                docking_index=start["index"],
                refsmmat_csm=start["rc"],
                refsmmat_lm=start["rl"],
            )
            times.append(time.perf_counter() - t0)
            observed, predicted = monte_carlo(rng, plan, start, cases)
            rms.append(observed / ARCSEC)
            ratio.append(predicted / observed)
            mga.append(path_max_mga(plan, start) / DEG)
        print(
            f"{mode!s:6s} {k:3d}   {np.mean(rms):7.1f} / {np.max(rms):5.1f}    "
            f"{np.min(ratio):4.2f}-{np.max(ratio):4.2f}      {np.max(mga):7.3f} deg     "
            f"{np.median(times) * 1000:6.0f} / {np.max(times) * 1000:4.0f} ms   ({runs} starts)"
        )
    print("\ntargets (mode 1): MC RMS mean <= 30, max <= 40 arcsec; |MGA| <= 70 deg; < 1 s a plan")


if __name__ == "__main__":
    main()
