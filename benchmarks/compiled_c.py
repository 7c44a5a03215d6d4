"""The eigen vector method's per-case math compiled from C, as a reference for the batch.

``benchmarks/eigen_mode1.c`` is ``solver.eigen.kernel``'s mode-1 math (eqs 1-18 and the
refusal tests; not the consistency warnings) one case at a time, with glibc's scalar sin and
cos.  :func:`build` compiles it with the system's ``cc -O2`` into a temporary shared library
and loads it through ctypes; where there is no ``cc`` (or it fails) it returns None and the
reason, and the caller says the reference was skipped: nothing in the project needs a
compiler.  ``benchmarks/throughput.py`` times it beside the project, one thread, and checks
every answer against the project's to 1e-12 rad.

``uv run python benchmarks/compiled_c.py [--cases N]`` runs it on its own.
"""

from __future__ import annotations

import argparse
import ctypes
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import numpy.typing as npt

SOURCE = Path(__file__).resolve().parent / "eigen_mode1.c"
FLAGS = ("-O2",)
"""The compiler's options: plain optimization, no fast-math (the answers are checked to 1e-12)."""
TOLERANCE = 1e-12
"""Largest difference allowed between the C's and the project's angles, radians."""

FloatArray = npt.NDArray[np.float64]
Solve = Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray, int]]


def build(into: Path) -> tuple[Solve | None, str]:
    """``(solve, how)``: ``solve(csm, lm)`` with batch-first ``(n, 3, 3)`` readings returns
    ``(torquing and theta (n, 4), phi (n, 2), refused cases)``; ``how`` names the compiler.
    ``(None, why)`` where there is no ``cc`` or it fails."""
    cc = shutil.which("cc")
    if cc is None:
        return None, "no cc on PATH"
    lib = into / "eigen_mode1.so"
    try:
        subprocess.run(
            [cc, *FLAGS, "-fPIC", "-shared", "-o", str(lib), str(SOURCE), "-lm"],
            check=True,
            capture_output=True,
            text=True,
            timeout=120,
        )
        version = subprocess.run(
            [cc, "--version"], check=True, capture_output=True, text=True, timeout=30
        ).stdout.splitlines()[0]
    except (OSError, subprocess.SubprocessError) as e:
        return None, f"cc failed: {e}"
    c_lib = ctypes.CDLL(str(lib))
    f = c_lib.solve_mode1
    doubles = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
    f.argtypes = [ctypes.c_long, doubles, doubles, doubles, doubles]
    f.restype = ctypes.c_long

    def solve(csm: FloatArray, lm: FloatArray) -> tuple[FloatArray, FloatArray, int]:
        csm = np.ascontiguousarray(csm, dtype=np.float64)
        lm = np.ascontiguousarray(lm, dtype=np.float64)
        assert csm.shape == lm.shape and csm.shape[1:] == (3, 3), csm.shape
        n = csm.shape[0]
        out, phi = np.empty((n, 4)), np.empty((n, 2))
        refused = int(f(n, csm, lm, out, phi))
        return out, phi, refused

    return solve, f"{version} {' '.join(FLAGS)}"


def cpu_time(solve: Solve, csm: FloatArray, lm: FloatArray) -> float:
    """CPU seconds of one call (one thread)."""
    t = time.process_time()
    solve(csm, lm)
    return time.process_time() - t


def largest_difference(solve: Solve, csm: FloatArray, lm: FloatArray) -> float:
    """Largest |C - project| over the torquing angles, phi1, phi2 and theta, radians: the
    project's ``docked_torquing_angles`` on the same readings."""
    import solver

    out, phi, _ = solve(csm, lm)
    sol = solver.docked_torquing_angles(csm, lm)
    mine = np.concatenate(
        [sol.torquing, np.stack([sol.theta, sol.phi1, sol.phi2], axis=-1)], axis=-1
    )
    theirs = np.concatenate([out, phi], axis=-1)
    return float(np.max(np.abs(mine - theirs)))


def main() -> None:
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import throughput

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=400_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        solve, how = build(Path(tmp))
        if solve is None:
            print(f"C reference: skipped ({how})")
            return
        r = throughput.cases(args.cases)
        diff = largest_difference(solve, r.csm_gimbals, r.lm_gimbals)
        best = min(cpu_time(solve, r.csm_gimbals, r.lm_gimbals) for _ in range(args.repeats))
        print(f"C reference ({how}): {args.cases / best:,.0f} solutions per CPU-second")
        print(f"  largest difference from the project: {diff:.1e} rad (at most {TOLERANCE:g})")


if __name__ == "__main__":
    main()
