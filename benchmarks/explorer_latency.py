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

``--against COMMIT`` takes that commit's code out of git (``old_code.py``) and times it
beside today's in one run: two processes, each an in-process tab of its own code, take
turns at batches of 20 updates, so that both see the same machine at the same minutes (a
shared machine's load swings run to run by more than the codes differ); the medians, old
beside new, and their ratio.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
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


def _time_updates(
    session: Any, updates: int, send: Any, start: int = 0, total: int | None = None
) -> tuple[list[float], list[float]]:
    """Send ``updates`` distinct slider values with ``send(key, value)`` (the ``start``-th on,
    of ``total``); return the times to the updated readout and scene, and each update's
    predicted-error-and-map time."""
    out, full = [], []
    for i in range(start, start + updates):
        key = KEYS[i % len(KEYS)]
        drawn = session.actions.drawn
        t0 = time.perf_counter()
        send(key, _value(key, i, total or updates))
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


BATCH = 20
"""Updates per turn in a side-by-side run."""


def serve_batches(total: int) -> None:
    """``--batches TOTAL``: an in-process tab of whatever ``explorer`` is on the path (today's,
    or an older commit's: only names both have are used) that times the batches of updates
    asked on stdin, a count a line, and answers each with a JSON line of its times."""
    import viser

    try:
        from explorer.tab.session import Session
    except ImportError:  # before issue 25's floors
        from explorer.session import Session  # type: ignore[no-redef]

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    session = Session(server.gui, server.scene, atomic=server.atomic)
    session.wait_idle()

    def send(key: str, value: float) -> None:
        session.controls.handles[key].value = value

    done = 0
    print("ready", flush=True)
    for line in sys.stdin:
        n = int(line)
        times = _time_updates(session, n, send, start=done, total=total)
        done += n
        print(json.dumps(times), flush=True)
    session.close()
    server.stop()


def _answer(stdout: Any) -> str:
    """The next JSON line on ``stdout`` (viser says things of its own there)."""
    for line in stdout:
        if line.startswith("["):
            return str(line)
    raise RuntimeError("a side-by-side tab stopped answering")


def side_by_side(commit: str, updates: int) -> None:
    """``commit``'s code and today's, in-process, taking turns at batches of updates."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import old_code

    with tempfile.TemporaryDirectory(prefix="explorer-old-") as tmp:
        old = Path(tmp)
        if not old_code.extract(old, commit, old_code.EXPLORER_PATHS):
            raise SystemExit(f"--against: cannot take {commit} out of git here")
        procs = {
            who: subprocess.Popen(
                [sys.executable, __file__, "--batches", str(updates)],
                cwd=tree,
                env={**os.environ, "PYTHONPATH": str(tree)},
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
            )
            for who, tree in ((commit, old), ("today", ROOT))
        }
        got: dict[str, tuple[list[float], list[float]]] = {who: ([], []) for who in procs}
        try:
            for who, p in procs.items():
                assert p.stdout is not None
                line = "-"
                while line and line.strip() != "ready":  # past viser's own banner
                    line = p.stdout.readline()
                if not line:
                    raise RuntimeError(f"{who}'s tab did not start (exit {p.wait()})")
            for b in range(max(1, updates // BATCH)):
                order = list(procs) if b % 2 == 0 else list(reversed(procs))
                for who in order:
                    p = procs[who]
                    assert p.stdin is not None and p.stdout is not None
                    p.stdin.write(f"{min(BATCH, updates)}\n")
                    p.stdin.flush()
                    drawn, rest = json.loads(_answer(p.stdout))
                    got[who][0].extend(drawn)
                    got[who][1].extend(rest)
        finally:
            for p in procs.values():
                if p.stdin is not None:
                    p.stdin.close()
                p.wait(60)
    print(f"in-process, {len(got['today'][0])} updates each, in turns of {BATCH}:")
    print(f"{'median, ms':40s}{commit:>10s}{'today':>10s}{'today/old':>11s}")
    for i, line in enumerate(("readout and scene", "predicted error and map, after the rest")):
        o = statistics.median(got[commit][i]) * 1e3
        n = statistics.median(got["today"][i]) * 1e3
        print(f"{line:40s}{o:10.2f}{n:10.2f}{n / o:11.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--updates", type=int, default=400)
    parser.add_argument("--smoke", action="store_true", help="a few updates, to check it runs")
    parser.add_argument(
        "--against", metavar="COMMIT", help="time COMMIT's code beside today's (e.g. 61180c9)"
    )
    parser.add_argument("--batches", type=int, help=argparse.SUPPRESS)  # one side of --against
    args = parser.parse_args()
    if args.batches:
        serve_batches(args.batches)
        return
    if args.against:
        side_by_side(args.against, 8 if args.smoke else args.updates)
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
