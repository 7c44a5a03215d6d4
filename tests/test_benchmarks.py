"""The benchmark scripts run (smoke mode, tiny sizes); no timing is asserted."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    ("script", "expect"),
    [
        (
            "throughput.py",
            [
                "batch API",
                "scipy per case",
                "trig floor",
                "batch / trig floor",
                "per CPU-second",
                "C reference",
            ],
        ),
        ("accuracy.py", ["worst predicted/observed ratio", "mode1:", "conventional:"]),
        (
            "study_pipeline.py",
            ["batch solver", "study end to end", "study / batch solver", "peak resident"],
        ),
        ("explorer_latency.py", ["in-process", "websocket", "predicted error and map"]),
        ("explorer_startup.py", ["start-up to the printed address"]),
        ("least_squares.py", ["lsq5 / mode1", "lsq3 / mode1", "worst predicted/observed"]),
        ("least_squares_memory.py", ["peak RSS MB", "address-space cap"]),
        ("planner.py", ["MC RMS mean / max", "path |MGA| max", "targets (mode 1)"]),
        (
            "dispersion.py",
            [
                "threads:",
                "processes:",
                "cluster:",
                "cluster / processes",
                "JSON on all three: True",
            ],
        ),
        (
            "layers_speed.py",
            ["least squares, 5 attitudes", "mode-1 plan", "predicted_docked_error"],
        ),
    ],
)
@pytest.mark.slow  # each script starts an interpreter and runs: 3 to 13 s
def test_benchmark_smoke(script, expect):
    p = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / script), "--smoke"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stderr[-2000:]
    for text in expect:
        assert text in p.stdout
