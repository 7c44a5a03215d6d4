"""Least squares over k attitudes against mode 1: Monte Carlo of the simulator.

Cases: random start attitudes, platforms, docking indexes and navigation-base
misalignments up to 10 deg; the stack turns about random inertial axes by
random angles (uniform in 30-150 deg) between consecutive attitudes; readings
quantized to whole CDU counts.  Reported, on the same cases:

- RMS residual platform error of mode 1 on the first three attitudes, of least
  squares on the same three, and of least squares on all five (targets: lsq 5
  at most 0.6x mode 1; lsq 3 no worse than mode 1);
- predicted (RMS of ``predicted_error``) over observed RMS, and the RMS of each
  case's residual over its own prediction, for k = 3 to 6 and on a small grid
  (target within 20%);
- solutions per second of both, measured side by side.

``uv run python benchmarks/least_squares.py [--cases N] [--smoke]``.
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
from solver.rotations import random_rotations, random_unit_vectors


def draw(
    rng: np.random.Generator,
    n: int,
    k: int,
    phi_deg: tuple[float, float],
    theta_deg: float | None = None,
) -> sim.DockedReadings:
    """n random cases of k attitudes; ``theta_deg`` (k = 3 only) fixes the angle of the axes."""
    if theta_deg is None:
        axes = random_unit_vectors(rng, (n, k - 1))
    else:
        axes = sim.axes_at_angle(rng, theta_deg * DEG, (n,))
    att = sim.maneuver(random_rotations(rng, (n,)), axes, rng.uniform(*phi_deg, (n, k - 1)) * DEG)
    return sim.simulate_docked(
        att,
        refsmmat_csm=random_rotations(rng, (n,)),
        refsmmat_lm=random_rotations(rng, (n,)),
        misalignment=random_unit_vectors(rng, (n,)) * rng.uniform(0, 10 * DEG, (n, 1)),
        docking_index=rng.uniform(-np.pi, np.pi, n),
        quantize_readings=True,
    )


def residual(torquing: np.ndarray, r: sim.DockedReadings) -> np.ndarray:
    return solver.platform_error(
        solver.torque_platform(r.refsmmat_lm, torquing), r.refsmmat_lm_desired
    )


def rms(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x**2))) / ARCSEC


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=200_000)
    parser.add_argument("--seed", type=int, default=1969)
    parser.add_argument("--smoke", action="store_true", help="a small run, to check it works")
    args = parser.parse_args()
    n = 3000 if args.smoke else args.cases
    rng = np.random.default_rng(args.seed)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, numpy {np.__version__}; {n:,} cases of 5 attitudes, "
        "random axes, phi uniform 30-150 deg, CDU-quantized"
    )
    r = draw(rng, n, 5, (30.0, 150.0))
    c3, l3 = r.csm_gimbals[:, :3], r.lm_gimbals[:, :3]
    t0 = time.perf_counter()
    m1 = solver.docked_torquing_angles(c3, l3, on_invalid="nan")
    t_m1 = time.perf_counter() - t0
    t0 = time.perf_counter()
    s3 = solver.docked_least_squares(c3, l3, on_invalid="nan")
    t_s3 = time.perf_counter() - t0
    t0 = time.perf_counter()
    s5 = solver.docked_least_squares(r.csm_gimbals, r.lm_gimbals, on_invalid="nan")
    t_s5 = time.perf_counter() - t0
    ok = m1.valid & s3.valid & s5.valid
    e_m1 = residual(m1.torquing, r)[ok]
    e_s3 = residual(s3.torquing, r)[ok]
    e_s5 = residual(s5.torquing, r)[ok]
    print(f"cases solved by all three: {int(ok.sum()):,} of {n:,}")
    print("\nRMS residual platform error (arcsec), same cases:")
    print(f"  mode 1, attitudes 1-3          {rms(e_m1):7.1f}")
    print(f"  least squares, attitudes 1-3   {rms(e_s3):7.1f}")
    print(f"  least squares, attitudes 1-5   {rms(e_s5):7.1f}")
    print(f"lsq5 / mode1 = {rms(e_s5) / rms(e_m1):.3f} (target <= 0.6)")
    print(f"lsq3 / mode1 = {rms(e_s3) / rms(e_m1):.3f} (target <= 1)")
    worst = 1.0
    print(
        "\npredicted / observed: pooled RMS ratio, and the RMS of each case's residual over its"
        "\nown prediction (observed RMS arcsec in brackets):"
    )

    def report(label: str, sol: solver.LeastSquaresSolution, e: np.ndarray) -> None:
        nonlocal worst
        ok = np.isfinite(e)
        pooled = rms(sol.predicted_error[ok]) / rms(e[ok])
        normalized = float(np.sqrt(np.mean((e[ok] / sol.predicted_error[ok]) ** 2)))
        worst = max(worst, pooled, 1 / pooled, normalized, 1 / normalized)
        print(f"  {label:34s} {pooled:5.3f}  {normalized:5.3f}  ({rms(e):6.1f})")

    report("k = 3, phi 30-150, random axes", s3, e_s3)
    report("k = 5, phi 30-150, random axes", s5, e_s5)
    per = max(n // 8, 500)
    for k in (4, 6):
        rk = draw(rng, per, k, (30.0, 150.0))
        sol = solver.docked_least_squares(rk.csm_gimbals, rk.lm_gimbals, on_invalid="nan")
        report(f"k = {k}, phi 30-150, random axes", sol, residual(sol.torquing, rk))
    # Three attitudes about uniformly random axes have a heavy tail (the error grows as
    # 1/sin theta, and E[1/sin^2 theta] diverges for random axes), so the fixed-phi cells of
    # k = 3 fix theta too, as the accuracy study does; k = 5 keeps random axes.
    for k, theta in ((3, 60.0), (3, 90.0), (5, None)):
        for phi in (30.0, 60.0, 90.0, 150.0):
            rk = draw(rng, per, k, (phi, phi), theta_deg=theta)
            sol = solver.docked_least_squares(rk.csm_gimbals, rk.lm_gimbals, on_invalid="nan")
            axes = "random axes" if theta is None else f"theta {theta:g}"
            report(f"k = {k}, phi {phi:g}, {axes}", sol, residual(sol.torquing, rk))
    print(f"worst predicted/observed ratio: {worst:.3f} (target <= 1.2)")
    print("\nsolutions per second (same batch, one call each):")
    print(f"  mode 1 (3 attitudes)          {n / t_m1:12,.0f}")
    print(f"  least squares (3 attitudes)   {n / t_s3:12,.0f}")
    print(f"  least squares (5 attitudes)   {n / t_s5:12,.0f}")


if __name__ == "__main__":
    main()
