"""Old code taken out of git, to run beside today's: the solver before issue 17's layers
(commit 13a08f6), the batch before issue 29's work (61180c9), and the explorer before issue
25's floors (commit 61180c9).

``benchmarks/layers_speed.py`` times the old solver beside today's code, and
``tests/test_reference.py`` has it make its reference outputs on the machine that compares
them (numpy's SIMD sin and cos differ in the last bit between AVX2 and AVX-512 builds, so a
file made elsewhere cannot be compared bit for bit); ``benchmarks/throughput.py`` times the
batch solver beside :data:`BATCH_OLD`'s; ``benchmarks/explorer_latency.py`` and
``benchmarks/explorer_startup.py`` run the old explorer beside today's (``--against``).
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
OLD_EXPLORER = "61180c9"
"""The commit before the explorer's floors (issue 25)."""
EXPLORER_PATHS = ("explorer", "solver", "assets", "tests", "benchmarks")
"""What the old explorer and its benchmarks need to run."""
ROOT = Path(__file__).resolve().parents[1]


def extract(into: Path, commit: str = OLD, paths: tuple[str, ...] = ("solver",)) -> bool:
    """Write ``commit``'s ``paths`` (by default 13a08f6's ``solver/``) into ``into``; False
    where git or the commit is missing (an sdist, a shallow clone)."""
    try:
        tar = subprocess.run(
            ["git", "-C", str(ROOT), "archive", commit, *paths],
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
