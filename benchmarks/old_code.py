"""The solver of an earlier commit, taken out of git: by default 13a08f6, before issue 17's layers.

``benchmarks/layers_speed.py`` times 13a08f6 beside today's code, and
``tests/test_reference.py`` has it make its reference outputs on the machine that compares
them (numpy's SIMD sin and cos differ in the last bit between AVX2 and AVX-512 builds, so a
file made elsewhere cannot be compared bit for bit).  ``benchmarks/throughput.py`` times the
batch solver beside :data:`BATCH_OLD`'s.
"""

from __future__ import annotations

import subprocess
import tarfile
from io import BytesIO
from pathlib import Path

OLD = "13a08f6"
"""The commit before the layers were split."""
BATCH_OLD = "61180c9"
"""The commit before issue 29's batch work (the count table, memory kept between chunks)."""
ROOT = Path(__file__).resolve().parents[1]


def extract(into: Path, commit: str = OLD) -> bool:
    """Write ``commit``'s ``solver/`` into ``into``; False where git or the commit is missing
    (an sdist, a shallow clone)."""
    try:
        tar = subprocess.run(
            ["git", "-C", str(ROOT), "archive", commit, "solver"],
            capture_output=True,
            check=True,
            timeout=60,
        ).stdout
    except (OSError, subprocess.SubprocessError):
        return False
    with tarfile.open(fileobj=BytesIO(tar)) as t:
        if hasattr(tarfile, "data_filter"):  # Python >= 3.11.4
            t.extractall(into, filter="data")
        else:
            t.extractall(into)  # this repository's own archive
    return True
