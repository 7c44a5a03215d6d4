"""Throughput of the docked solver, side by side in one run.

Four ways through the same batch of CDU-quantized docked cases (mode 1):

- **batch API**: ``solver.docked_torquing_angles`` on the whole batch (chunks
  on every core);
- **API per case**: the same function called once per case;
- **scipy per case**: the TRIAD a user would otherwise write with
  ``scipy.spatial.transform``: ``Rotation.from_euler`` for each reading, the
  eigen axes, then ``Rotation.align_vectors`` with one infinite weight;
- **trig floor**: ``np.sin`` plus ``np.cos`` of all 18 gimbal angles of every
  case, single-threaded: the bare trigonometry the method needs.

Each is timed several times, interleaved, and the best time is kept.  Prints
solutions per second and the ratios.  ``--smoke`` runs a tiny batch, to check
that it works.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections.abc import Callable

import numpy as np
from scipy.spatial.transform import Rotation

import solver
from solver import DEG
from solver import simulate as sim
from solver.rotations import random_rotations


def cases(n: int, seed: int = 2) -> sim.DockedReadings:
    rng = np.random.default_rng(seed)
    axes = sim.axes_at_angle(rng, rng.uniform(40, 140, n) * DEG, (n,))
    att = sim.maneuver(random_rotations(rng, (n,)), axes, rng.uniform(40, 140, (n, 2)) * DEG)
    return sim.simulate_docked(
        att,
        refsmmat_csm=random_rotations(rng, (n,)),
        refsmmat_lm=random_rotations(rng, (n,)),
        misalignment=rng.normal(0, 2 * DEG, (n, 3)),
        quantize_readings=True,
    )


def scipy_triad(csm: np.ndarray, lm: np.ndarray) -> np.ndarray:
    """One case the scipy way: (x, y, z) torquing angles, radians."""
    axes = []
    for g in (csm, lm):
        s = Rotation.from_euler("YZX", g).as_matrix().transpose(0, 2, 1)  # SMNB of each reading
        rv = []
        for a, b in ((0, 1), (1, 2)):
            r = s[a].T @ s[b]
            v = np.array([r[1, 2] - r[2, 1], r[2, 0] - r[0, 2], r[0, 1] - r[1, 0]])
            rv.append(v / np.linalg.norm(v))
        axes.append(np.array(rv))
    # A = the rotation taking LM-platform vectors to CSM-platform vectors, RV1 held exactly;
    # A = Q3(x) Q2(z) Q1(y), the transpose of scipy's intrinsic YZX matrix.
    rot, _ = Rotation.align_vectors(axes[0], axes[1], weights=[np.inf, 1.0])
    y, z, x = rot.inv().as_euler("YZX")
    return np.array([x, y, z])


def best_of(repeats: int, fn: Callable[[], object]) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=400_000)
    parser.add_argument("--loop-cases", type=int, default=300, help="cases for the per-case loops")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--smoke", action="store_true")
    args = parser.parse_args()
    n, n_loop, repeats = (
        (2_000, 20, 1) if args.smoke else (args.cases, args.loop_cases, args.repeats)
    )

    r = cases(n)
    csm, lm = r.csm_gimbals, r.lm_gimbals
    angles = np.concatenate([csm, lm], axis=-2)  # (n, 6, 3): the 18 gimbal angles of each case

    # The answers agree (scipy's TRIAD differs from the note's frame only in rounding).
    batch = solver.docked_torquing_angles(csm, lm)
    for i in range(min(n_loop, 20)):
        t = scipy_triad(csm[i], lm[i])
        assert np.allclose(
            solver.torquing_matrix(t), solver.torquing_matrix(batch.torquing[i]), atol=1e-9
        )

    def floor() -> None:
        np.sin(angles)
        np.cos(angles)

    def floor_chunked() -> None:
        step = 4096
        for a in range(0, n, step):
            np.sin(angles[a : a + step])
            np.cos(angles[a : a + step])

    def api_loop() -> None:
        for i in range(n_loop):
            solver.docked_torquing_angles(csm[i], lm[i])

    def scipy_loop() -> None:
        for i in range(n_loop):
            scipy_triad(csm[i], lm[i])

    t_batch, t_floor, t_floor_c, t_api, t_scipy = [], [], [], [], []
    for _ in range(repeats):  # interleaved, so that drifts of the machine hit all alike
        t_batch.append(best_of(1, lambda: solver.docked_torquing_angles(csm, lm)))
        t_floor.append(best_of(1, floor))
        t_floor_c.append(best_of(1, floor_chunked))
        t_api.append(best_of(1, api_loop))
        t_scipy.append(best_of(1, scipy_loop))
    rate = {
        "batch API": n / min(t_batch),
        "API per case": n_loop / min(t_api),
        "scipy per case": n_loop / min(t_scipy),
        "trig floor": n / min(min(t_floor), min(t_floor_c)),
    }
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
        f"numpy {np.__version__}; batch {n} cases, loops {n_loop} cases, best of {repeats}"
    )
    for name, value in rate.items():
        print(f"  {name:15s} {value:14,.0f} solutions/s")
    print(f"  batch / trig floor      {rate['batch API'] / rate['trig floor']:8.2f}  (target >= 1)")
    print(
        f"  batch / scipy per case  {rate['batch API'] / rate['scipy per case']:8.0f}  (target >= 300)"
    )
    print(f"  batch / API per case    {rate['batch API'] / rate['API per case']:8.0f}")


if __name__ == "__main__":
    main()
