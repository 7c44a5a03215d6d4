"""The accuracy study at full size: predicted versus Monte Carlo on every cell, and its memory.

Runs ``imu-solve accuracy --cases N --json --plot FILE`` under ``/usr/bin/time -v``
and reports:

- for every cell of phi in {10, 30, 60, 90, 150} by theta in {10, 30, 60, 90}
  deg, modes 1 and 2, the ratio of predicted to observed RMS residual (target:
  within 0.8-1.2 everywhere), and the conventional transfer's rows;
- the peak resident memory of the whole run (target: under 500 MB for 10^7
  cases) and its wall time.

``uv run python benchmarks/accuracy.py [--cases N] [--plot docs/accuracy.png] [--smoke]``.
"""

from __future__ import annotations

import argparse
import json
import platform
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000_000)
    parser.add_argument("--noise", default="cdu")
    parser.add_argument("--plot", default=None, help="where to write the heat maps (PNG)")
    parser.add_argument("--smoke", action="store_true", help="a small run, to check it works")
    args = parser.parse_args()
    cases = 4_700 if args.smoke else args.cases
    time_cmd = shutil.which("time") and Path("/usr/bin/time").exists()
    with tempfile.TemporaryDirectory() as tmp:
        plot = args.plot or str(Path(tmp) / "accuracy.png")
        cmd = [
            sys.executable,
            "-m",
            "solver",
            "accuracy",
            "--cases",
            str(cases),
            "--noise",
            args.noise,
            "--json",
            "--plot",
            plot,
        ]
        if time_cmd:
            cmd = ["/usr/bin/time", "-v", *cmd]
        p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"accuracy run failed: {p.stderr.strip().splitlines()[-1:]}")
    doc = json.loads(p.stdout)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", p.stderr)

    print(
        f"machine: {platform.machine()}, Python {platform.python_version()}; "
        f"{cases:,} cases, noise {args.noise}"
    )
    worst = 1.0
    for mode in ("mode1", "mode2"):
        print(f"\n{mode}: predicted / observed RMS (observed RMS arcsec)")
        for c in doc[mode]:
            ratio = c["predicted_arcsec"] / c["rms_arcsec"]
            worst = max(worst, ratio, 1 / ratio)
            print(
                f"  phi {c['phi_deg']:5g} theta {c['theta_deg']:4g}: {ratio:5.3f}  ({c['rms_arcsec']:8.1f})"
            )
    print("\nconventional: misalignment deg, RMS, predicted, max (arcsec)")
    for r in doc["conventional"]:
        print(
            f"  {r['misalignment_deg']:6g} {r['rms_arcsec']:10.1f} {r['predicted_arcsec']:10.1f} {r['max_arcsec']:10.1f}"
        )
    print(f"\nworst predicted/observed ratio over the grid: {worst:.3f} (target <= 1.2)")
    if rss:
        mb = int(rss.group(1)) / 1024
        print(
            f"peak resident memory: {mb:.0f} MB (target < 500 MB for 10^7 cases); wall time {wall.group(1) if wall else '?'}"
        )


if __name__ == "__main__":
    main()
