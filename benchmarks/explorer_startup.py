"""Start-up of ``imu-explorer``: from the command to the address it prints.

Each run starts ``python -m explorer --port 0`` in a fresh interpreter, times it until the
line ``imu-explorer: serving at ...`` is on its stdout, and stops it.  ``--against COMMIT``
takes that commit's code out of git (``old_code.py``) and starts it and today's
alternately, ``--runs`` times each.  Run:
``uv run python benchmarks/explorer_startup.py [--against 61180c9] [--runs N] [--smoke]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SERVING = "imu-explorer: serving at "


def start_up(tree: Path) -> float:
    """Seconds from starting the explorer of ``tree`` to its printed address."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-m", "explorer", "--host", "127.0.0.1", "--port", "0"],
        cwd=tree,
        env={**os.environ, "PYTHONPATH": str(tree), "PYTHONUNBUFFERED": "1"},
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            if line.startswith(SERVING):
                return time.perf_counter() - t0
        raise RuntimeError(f"{tree}: the explorer exited with {proc.wait()} before serving")
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", metavar="COMMIT", help="start COMMIT's code beside today's")
    parser.add_argument("--runs", type=int, default=5, help="starts of each")
    parser.add_argument("--smoke", action="store_true", help="one start, to check it runs")
    args = parser.parse_args()
    runs = 1 if args.smoke else args.runs
    print(f"machine: {platform.machine()} python {platform.python_version()}, {runs} starts each")
    with tempfile.TemporaryDirectory(prefix="explorer-old-") as tmp:
        trees = {"today": ROOT}
        if args.against:
            sys.path.insert(0, str(Path(__file__).resolve().parent))
            import old_code

            if not old_code.extract(Path(tmp), args.against, old_code.EXPLORER_PATHS):
                raise SystemExit(f"--against: cannot take {args.against} out of git here")
            trees = {args.against: Path(tmp), "today": ROOT}
        seconds: dict[str, list[float]] = {who: [] for who in trees}
        for r in range(runs):
            order = list(trees) if r % 2 == 0 else list(reversed(trees))
            for who in order:
                seconds[who].append(start_up(trees[who]))
    for who, times in seconds.items():
        print(
            f"start-up to the printed address, {who:>8s}: median {statistics.median(times):.2f} s "
            f"(min {min(times):.2f}, max {max(times):.2f})"
        )
    if args.against:
        ratio = statistics.median(seconds["today"]) / statistics.median(seconds[args.against])
        print(f"today / {args.against}: {ratio:.2f}")


if __name__ == "__main__":
    main()
