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
solutions per second and the ratios.

Then the batch API side by side with the code before issue 29's batch work (commit
61180c9's ``solver/``, taken out of git by ``benchmarks/old_code.py``; ``--old`` points
at a worktree instead): each is timed in fresh interpreters of its own, old and new
alternately (``--runs`` each), since glibc's malloc settings, which the new code changes,
are the process's; solutions per second and per CPU-second (all threads' CPU time), on
CDU-quantized readings (whole counts: the new code's table) and on readings that are not
whole counts (its fallback), and whether both give the same answers to the bit.  Last, the
same per-case math compiled from C (``benchmarks/compiled_c.py``, with the system's ``cc``;
skipped, saying so, where there is none), one thread, every answer checked to 1e-12 rad,
and the project's rate per CPU-second over the C's.

``--smoke`` runs a tiny batch, to check that it works (without the old code if git has no
history).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

import solver
from solver import DEG
from solver import simulate as sim
from solver.rotations import random_rotations

sys.path.insert(0, str(Path(__file__).resolve().parent))

import compiled_c
import old_code

HERE = Path(__file__).resolve().parent


def cases(n: int, seed: int = 2, quantize: bool = True) -> sim.DockedReadings:
    """Mode-1 docked cases; ``quantize``: readings in whole CDU counts, else as read."""
    rng = np.random.default_rng(seed)
    axes = sim.axes_at_angle(rng, rng.uniform(40, 140, n) * DEG, (n,))
    att = sim.maneuver(random_rotations(rng, (n,)), axes, rng.uniform(40, 140, (n, 2)) * DEG)
    return sim.simulate_docked(
        att,
        refsmmat_csm=random_rotations(rng, (n,)),
        refsmmat_lm=random_rotations(rng, (n,)),
        misalignment=rng.normal(0, 2 * DEG, (n, 3)),
        quantize_readings=quantize,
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


def cpu_model() -> str:
    """The CPU's model name and whether it has AVX2 and AVX-512, from /proc/cpuinfo."""
    try:
        info = Path("/proc/cpuinfo").read_text()
    except OSError:
        return platform.processor() or "unknown CPU"
    model = next(
        (ln.split(":", 1)[1].strip() for ln in info.splitlines() if "model name" in ln), "?"
    )
    flags = set(
        next(
            (ln.split(":", 1)[1].split() for ln in info.splitlines() if ln.startswith("flags")), []
        )
    )
    simd = ", ".join(f for f in ("avx2", "avx512f") if f in flags) or "no AVX2"
    return f"{model} ({simd})"


def best_of(repeats: int, fn: Callable[[], object]) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def child(readings: Path, answers: Path, repeats: int) -> None:
    """In a fresh interpreter: time ``docked_torquing_angles`` on the readings (one call to
    warm up, then ``repeats``), print the best wall and CPU seconds and the minor page
    faults of a call as JSON, and save the torquing angles."""
    with np.load(readings) as z:
        csm, lm = z["csm"], z["lm"]
    # on_invalid="nan": a few of the cases as read (not quantized) are degenerate.
    np.save(answers, solver.docked_torquing_angles(csm, lm, on_invalid="nan").torquing)
    wall, cpu, faults = [], [], []
    for _ in range(repeats):
        f = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        t, c = time.perf_counter(), time.process_time()
        solver.docked_torquing_angles(csm, lm, on_invalid="nan")
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
        faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f)
    print(
        json.dumps(
            {"solver": solver.__file__, "wall": min(wall), "cpu": min(cpu), "faults": min(faults)}
        )
    )


def timed_child(code: Path, readings: Path, answers: Path, repeats: int) -> dict[str, float | str]:
    """:func:`child` in a new interpreter that imports ``code``'s ``solver``."""
    env = {**os.environ, "PYTHONPATH": str(code)}
    run = subprocess.run(
        [sys.executable, __file__, "--child", str(readings), str(answers), str(repeats)],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    if run.returncode:
        raise SystemExit(f"the timing interpreter for {code} failed:\n{run.stderr[-3000:]}")
    out: dict[str, float | str] = json.loads(run.stdout.splitlines()[-1])
    assert Path(str(out["solver"])).is_relative_to(code), (out["solver"], code)
    return out


def side_by_side(old: Path | None, tmp: Path, n: int, runs: int, repeats: int) -> dict[str, float]:
    """The old and the new batch API in alternate fresh interpreters on the two kinds of
    readings; prints the rates and ratios; returns the new code's best rates per
    CPU-second by kind."""
    codes = {"new": HERE.parent} | ({f"old ({old_code.BATCH_OLD})": old} if old else {})
    best: dict[str, float] = {}
    for kind, quantize in (("CDU counts", True), ("not whole counts", False)):
        r = cases(n, quantize=quantize)
        readings = tmp / f"readings-{quantize}.npz"
        np.savez(readings, csm=r.csm_gimbals, lm=r.lm_gimbals)
        got: dict[str, list[dict[str, float | str]]] = {name: [] for name in codes}
        for _ in range(runs):  # alternately, so that a drift of the machine hits both alike
            for name, code in codes.items():
                answers = tmp / f"answers-{name[:3]}.npy"
                got[name].append(timed_child(code, readings, answers, repeats))
        print(f"  {kind}, {n:,} cases, {runs} interpreters each, best of {repeats} calls in each:")
        rates = {}
        for name, runs_of in got.items():
            wall = [n / float(g["wall"]) for g in runs_of]
            cpu = [n / float(g["cpu"]) for g in runs_of]
            faults = statistics.median(float(g["faults"]) for g in runs_of)
            rates[name] = cpu
            print(
                f"    {name:15s} {max(wall):12,.0f} solutions/s ({min(wall):,.0f} to {max(wall):,.0f}), "
                f"{max(cpu):12,.0f} per CPU-second ({min(cpu):,.0f} to {max(cpu):,.0f}), "
                f"{faults:,.0f} minor page faults a call"
            )
        best[kind] = max(rates["new"])
        if old:
            old_rates = rates[f"old ({old_code.BATCH_OLD})"]
            pairs = [a / b for a, b in zip(rates["new"], old_rates, strict=True)]
            same = np.array_equal(
                np.load(tmp / "answers-new.npy"), np.load(tmp / "answers-old.npy"), equal_nan=True
            )
            print(
                f"    new / {old_code.BATCH_OLD} per CPU-second: best {max(rates['new']) / max(old_rates):.3f}, "
                f"run by run {min(pairs):.3f} to {max(pairs):.3f} "
                f"(target >= {1.3 if quantize else 0.98}); the same answers to the bit: {same}"
            )
    return best


def c_reference(tmp: Path, n: int, repeats: int, project: float) -> None:
    """The per-case math compiled from C, checked and timed; the project's ratio to it."""
    solve, how = compiled_c.build(tmp)
    if solve is None:
        print(f"C reference: skipped ({how})")
        return
    r = cases(n)
    diff = compiled_c.largest_difference(solve, r.csm_gimbals, r.lm_gimbals)
    assert diff <= compiled_c.TOLERANCE, diff
    rate = n / min(compiled_c.cpu_time(solve, r.csm_gimbals, r.lm_gimbals) for _ in range(repeats))
    print(f"C reference ({how}), one thread, CDU counts, {n:,} cases:")
    print(f"  {rate:14,.0f} solutions per CPU-second; every answer within {diff:.1e} rad")
    print(f"  project / C per CPU-second   {project / rate:8.2f}")


def main() -> None:
    if sys.argv[1:2] == ["--child"]:
        child(Path(sys.argv[2]), Path(sys.argv[3]), int(sys.argv[4]))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=400_000)
    parser.add_argument("--loop-cases", type=int, default=300, help="cases for the per-case loops")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--runs", type=int, default=5, help="interpreters each, old and new")
    parser.add_argument(
        "--old", type=Path, help=f"worktree of commit {old_code.BATCH_OLD} (default: out of git)"
    )
    parser.add_argument("--smoke", action="store_true")
    args = parser.parse_args()
    n, n_loop, repeats = (
        (2_000, 20, 1) if args.smoke else (args.cases, args.loop_cases, args.repeats)
    )
    runs = 1 if args.smoke else args.runs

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
        f"machine: {cpu_model()}, {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, numpy {np.__version__}; batch {n} cases, loops "
        f"{n_loop} cases, best of {repeats}"
    )
    for name, value in rate.items():
        print(f"  {name:15s} {value:14,.0f} solutions/s")
    print(f"  batch / trig floor      {rate['batch API'] / rate['trig floor']:8.2f}  (target >= 1)")
    print(
        f"  batch / scipy per case  {rate['batch API'] / rate['scipy per case']:8.0f}  (target >= 300)"
    )
    print(f"  batch / API per case    {rate['batch API'] / rate['API per case']:8.0f}")

    with tempfile.TemporaryDirectory() as tmp_dir:
        tmp = Path(tmp_dir)
        old = args.old
        if old is None and old_code.extract(tmp, old_code.BATCH_OLD):
            old = tmp
        if old is None and not args.smoke:
            raise SystemExit(
                f"no commit {old_code.BATCH_OLD} in git: give --old WORKTREE (or --smoke)"
            )
        print(f"batch API side by side, old code: {old or 'not found (new code only, --smoke)'}")
        best = side_by_side(old, tmp, n, runs, repeats)
        c_reference(tmp, n, repeats, best["CDU counts"])


if __name__ == "__main__":
    main()
