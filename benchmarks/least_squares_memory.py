"""Peak memory and time of ``imu-solve docked`` with ``"mode": "lsq"`` against the attitude count.

For each k, a docked input of k CDU-quantized attitudes (the simulator's, rotations of
30-150 deg about random axes) is written to a temporary file, and ``python -m solver
docked FILE --json`` runs in a child process, alone, under an address-space cap
(``--cap-mb``, default 3000, so that a run that grows with k^2 ends with its own
message rather than taking the machine).  Reported per k: the input's size, the exit
status and the first words of stderr, the wall time and the child's peak resident
memory (``resource.getrusage(RUSAGE_CHILDREN).ru_maxrss``, read after each child, which
is alone in its own process so the maximum is its own).

``uv run python benchmarks/least_squares_memory.py [--k 1000 3000 10000] [--cap-mb MB]
[--smoke]``.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from solver import DEG
from solver import simulate as sim
from solver.rotations import random_rotations, random_unit_vectors

ROOT = Path(__file__).resolve().parents[1]

_CHILD = """
import resource, subprocess, sys, time
cap = int(sys.argv[1]) * 2**20
resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
t = time.perf_counter()
p = subprocess.run(sys.argv[2:], capture_output=True, text=True)
wall = time.perf_counter() - t
peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
line = (p.stderr.strip().splitlines() or [''])[0][:90]
print(p.returncode, f"{wall:.2f}", peak_kb, line, sep="\\t")
"""


def write_input(path: Path, k: int, seed: int = 7) -> int:
    """A docked least-squares input of k attitudes at ``path``; returns its size in bytes."""
    rng = np.random.default_rng(seed)
    att = sim.maneuver(
        random_rotations(rng),
        random_unit_vectors(rng, (k - 1,)),
        rng.uniform(30, 150, k - 1) * DEG,
    )
    truth = sim.simulate_docked(
        att, refsmmat_csm=np.eye(3), refsmmat_lm=random_rotations(rng), quantize_readings=True
    )
    doc = {
        "mode": "lsq",
        "csm_gimbals_deg": np.round(np.degrees(truth.csm_gimbals), 4).tolist(),
        "lm_gimbals_deg": np.round(np.degrees(truth.lm_gimbals), 4).tolist(),
    }
    path.write_text(json.dumps(doc))
    return path.stat().st_size


def measure(k: int, cap_mb: int, folder: Path) -> tuple[int, str, str, float, float]:
    """(input bytes, exit status, first stderr words, wall s, peak RSS MB) of one run."""
    path = folder / f"lsq_{k}.json"
    size = write_input(path, k)
    cmd = [sys.executable, "-m", "solver", "docked", str(path), "--json"]
    p = subprocess.run(
        [sys.executable, "-c", _CHILD, str(cap_mb), *cmd],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    status, wall, peak_kb, line = [*p.stdout.rstrip("\n").split("\t"), ""][:4]
    return size, status, line, float(wall), int(peak_kb) / 1024


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k", type=int, nargs="+", default=[1000, 3000, 10000])
    ap.add_argument("--cap-mb", type=int, default=3000)
    ap.add_argument("--smoke", action="store_true", help="tiny sizes, for the tests")
    args = ap.parse_args()
    ks = [5, 50] if args.smoke else args.k
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")
    print(f"address-space cap {args.cap_mb} MB per run")
    print(f"{'k':>7} {'input KiB':>10} {'exit':>5} {'wall s':>8} {'peak RSS MB':>12}  stderr")
    with tempfile.TemporaryDirectory() as tmp:
        for k in ks:
            size, status, line, wall, peak = measure(k, args.cap_mb, Path(tmp))
            print(f"{k:7d} {size / 1024:10.0f} {status:>5} {wall:8.2f} {peak:12.0f}  {line}")


if __name__ == "__main__":
    main()
