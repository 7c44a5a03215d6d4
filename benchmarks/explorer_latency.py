"""Server-side latency of the explorer: from a slider update to the updated readout and scene.

Two paths are timed:

- in-process: set a slider's value on the server (what viser's websocket handler
  does when a client moves it), then wait until the tab's worker has recomputed
  the scenario and queued the new scene poses and readout;
- websocket: a real client connection sends the slider message; timed from the
  send to the same point (adds the websocket and viser's event loop).

The predicted error line and the accuracy map are drawn once the controls have
rested for 50 ms (a dragged slider keeps the worker on the angles and the
scene); their own cost is reported too.

Each update changes a physical parameter (a gimbal angle or a misalignment), so
every one of them is a full simulate + solve + draw.  Run:
``uv run python benchmarks/explorer_latency.py [--updates N] [--smoke]``.

``--against COMMIT`` takes that commit's code out of git (``old_code.py``) and runs its own
benchmark and this one alternately, ``--rounds`` times each, in fresh interpreters: the
median of each run's median, old beside new, and their ratio.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
from inspect import signature
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

KEYS = ("iga1", "mga2", "oga3", "mis_x", "lmp_y", "flex", "docking_index")


RANGES = {
    "iga1": (10, 40),
    "mga2": (0, 20),
    "oga3": (90, 120),
    "mis_x": (-3, 3),
    "lmp_y": (-5, 5),
    "flex": (0, 0.5),
    "docking_index": (-5, 5),
}


def _value(key: str, i: int, n: int) -> float:
    """The i-th of n distinct values of a control (a repeated value fires no callback)."""
    lo, hi = RANGES[key]
    return lo + (hi - lo) * i / n


def _time_updates(session: Any, updates: int, send: Any) -> tuple[list[float], list[float]]:
    """Send ``updates`` distinct slider values with ``send(key, value)``; return the times to
    the updated readout and scene, and each update's predicted-error-and-map time."""
    out, full = [], []
    for i in range(updates):
        key = KEYS[i % len(KEYS)]
        drawn = session.actions.drawn
        t0 = time.perf_counter()
        send(key, _value(key, i, updates))
        if not session.wait_drawn(drawn):  # a condition wait: polling would steal the GIL
            raise RuntimeError(f"update {i} of {key} was never served")
        out.append(time.perf_counter() - t0)
        session.wait_idle()
        full.append(session.draw.predict_seconds)
    return out, full


def in_process(updates: int) -> tuple[list[float], list[float]]:
    import viser

    from explorer.tab.session import Session

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        # As the app's tabs do; the code before issue 15 (13a08f6, run side by side for
        # docs/speed.md) had no `atomic`.
        kwargs = {"atomic": server.atomic} if "atomic" in signature(Session).parameters else {}
        session = Session(server.gui, server.scene, **kwargs)
        session.wait_idle()

        def send(key: str, value: float) -> None:
            session.controls.handles[key].value = value

        result = _time_updates(session, updates, send)
        session.close()
        return result
    finally:
        server.stop()


def over_websocket(updates: int) -> tuple[list[float], list[float]]:
    from helpers.viser_client import Tab, wait_for

    from explorer import viser_door
    from explorer.server.app import App

    app = App("127.0.0.1", 0)
    try:
        tab = Tab(app.port)
        assert wait_for(lambda: app.sessions)
        session = next(iter(app.sessions.values()))
        session.wait_idle()

        def send(key: str, value: float) -> None:
            tab.set_value(viser_door.uuid(session.controls.handles[key]), value)

        result = _time_updates(session, updates, send)
        tab.close()
        return result
    finally:
        app.stop()


def report(name: str, seconds: list[float]) -> None:
    ms = np.array(seconds) * 1e3
    print(
        f"{name:40s} n={len(ms):4d}  median {statistics.median(ms):6.2f} ms  "
        f"p90 {np.percentile(ms, 90):6.2f} ms  max {ms.max():6.2f} ms"
    )


LINES = ("in-process", "  after the rest (in-process)", "websocket", "  after the rest (websocket)")
"""The four medians a run reports, in order."""


def medians_of(output: str) -> list[float]:
    """The medians (ms) a run of this benchmark printed, in the order of :data:`LINES`."""
    found = [float(m) for m in re.findall(r"median\s+([\d.]+) ms", output)]
    if len(found) != len(LINES):
        raise RuntimeError(f"expected {len(LINES)} medians, got: {output[-500:]}")
    return found


def side_by_side(commit: str, updates: int, rounds: int) -> None:
    """This benchmark on ``commit``'s code and on today's, alternately, in fresh processes."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import old_code

    with tempfile.TemporaryDirectory(prefix="explorer-old-") as tmp:
        old = Path(tmp)
        if not old_code.extract(old, commit, old_code.EXPLORER_PATHS):
            raise SystemExit(f"--against: cannot take {commit} out of git here")
        trees = {"old": old, "new": ROOT}
        got: dict[str, list[list[float]]] = {"old": [], "new": []}
        for r in range(rounds):
            for who in ("new", "old") if r % 2 == 0 else ("old", "new"):
                tree = trees[who]
                script = str(tree / "benchmarks" / "explorer_latency.py")
                run = subprocess.run(
                    [sys.executable, script, "--updates", str(updates)],
                    cwd=tree,
                    env={**os.environ, "PYTHONPATH": str(tree)},
                    capture_output=True,
                    text=True,
                    check=True,
                    timeout=1800,
                )
                got[who].append(medians_of(run.stdout))
                print(f"round {r + 1} {who}: " + ", ".join(f"{m:.2f}" for m in got[who][-1]))
    print(f"\nmedian of {rounds} runs' medians, ms ({updates} updates a run):")
    print(f"{'':32s}{commit:>10s}{'today':>10s}{'today/old':>11s}")
    for i, line in enumerate(LINES):
        o = statistics.median(run[i] for run in got["old"])
        n = statistics.median(run[i] for run in got["new"])
        print(f"{line:32s}{o:10.2f}{n:10.2f}{n / o:11.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--updates", type=int, default=400)
    parser.add_argument("--smoke", action="store_true", help="a few updates, to check it runs")
    parser.add_argument(
        "--against", metavar="COMMIT", help="run COMMIT's code beside today's (e.g. 61180c9)"
    )
    parser.add_argument("--rounds", type=int, default=3, help="runs of each, with --against")
    args = parser.parse_args()
    if args.against:
        side_by_side(
            args.against, 8 if args.smoke else args.updates, 1 if args.smoke else args.rounds
        )
        return
    n = 8 if args.smoke else args.updates
    print(
        f"machine: {platform.machine()} {platform.processor() or ''} "
        f"python {platform.python_version()}, {n} updates per path"
    )
    for name, run in (("in-process", in_process), ("websocket", over_websocket)):
        readout_and_scene, everything = run(n)
        report(name, readout_and_scene)
        report("  predicted error and map, after the rest", everything)


if __name__ == "__main__":
    main()
