"""The dispersion study on threads, local worker processes and a 2-worker Dask LocalCluster.

Each run is a child process (so its peak memory is its own), on the example plan
(``imu-solve plan assets/examples/plan.json``), seed 1969:

- **threads**: ``solver.dispersion(..., executor=ThreadPoolExecutor(cores))``;
- **processes**: the project's own worker processes (``solver._workers.ProcessPool``, one per
  core; what ``imu-solve dispersion`` uses from 400 000 cases on);
- **cluster**: ``distributed.LocalCluster(n_workers=2, threads_per_worker=1)`` through
  ``Client.get_executor()``; its start-up is timed apart from the study.

Printed: cases/s of each (study only), the cluster / processes ratio, whether the three JSON
outputs are identical, and the peak resident memory of the calling process (``ru_maxrss``;
the workers are other processes).  ``--memory-cases N`` then runs one more study of N cases
on the local processes and prints its calling process's peak: flat in N means bounded.

``--methods`` picks the methods (default all that fit the plan); ``--smoke`` runs tiny sizes,
to check that it works.  A machine shared with other work makes the absolute numbers noisy;
the ratio is measured side by side.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PLAN_INPUT = ROOT / "assets" / "examples" / "plan.json"


def one(kind: str, cases: int, methods: list[str]) -> dict[str, object]:
    """One study in this process: its rate, peak memory and JSON."""
    import logging
    from concurrent.futures import ThreadPoolExecutor

    import numpy as np

    import solver
    from solver import DEG, Method, cli
    from solver._batch import workers
    from solver._workers import ProcessPool
    from solver.dispersion import to_json

    plan = json.loads(cli.run(["plan", str(PLAN_INPUT), "--json"]))
    problem = solver.DispersionProblem(
        np.array(plan["csm_gimbals_deg"]) * DEG, methods=tuple(Method(m) for m in methods)
    )
    start_s = 0.0
    cluster = client = None
    if kind == "threads":
        ex = ThreadPoolExecutor(workers())
    elif kind == "processes":
        ex = ProcessPool(workers())
    else:
        import distributed

        t = time.perf_counter()
        cluster = distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            # None would still start the scheduler's HTTP server on 8787 (distributed's
            # default): port 0 on loopback lets the system choose a free one.
            dashboard_address="127.0.0.1:0",
            silence_logs=logging.CRITICAL,
        )
        client = distributed.Client(cluster)
        ex = client.get_executor()
        start_s = time.perf_counter() - t
    t = time.perf_counter()
    result = solver.dispersion(problem, cases=cases, seed=1969, executor=ex, in_flight=8)
    wall = time.perf_counter() - t
    if client is not None and cluster is not None:
        client.close()
        cluster.close()
    else:
        ex.shutdown()
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {
        "kind": kind,
        "cases": cases,
        "rate": cases / wall,
        "wall_s": wall,
        "start_s": start_s,
        "peak_mb": peak_mb,
        "json": json.dumps(to_json(result)),
    }


def child(kind: str, cases: int, methods: list[str]) -> dict[str, object]:
    p = subprocess.run(
        [sys.executable, __file__, "--one", kind, "--cases", str(cases), "--methods", *methods],
        capture_output=True,
        text=True,
        check=False,
        cwd=ROOT,
    )
    if p.returncode != 0:
        raise SystemExit(f"{kind} failed: {p.stderr[-2000:]}")
    out: dict[str, object] = json.loads(p.stdout.strip().splitlines()[-1])
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", type=int, default=10_000_000)
    ap.add_argument("--memory-cases", type=int, default=0)
    ap.add_argument("--methods", nargs="+", default=["mode1", "lsq", "conventional"])
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--one", choices=["threads", "processes", "cluster"])
    args = ap.parse_args()
    if args.one:
        print(json.dumps(one(args.one, args.cases, args.methods)))
        return
    cases = 20_000 if args.smoke else args.cases
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores")
    print(f"plan: {PLAN_INPUT.name} (mode 1), methods {', '.join(args.methods)}, {cases:,} cases")
    runs = {k: child(k, cases, args.methods) for k in ("threads", "processes", "cluster")}
    for k, r in runs.items():
        extra = f"  (cluster start {r['start_s']:.1f} s, not counted)" if k == "cluster" else ""
        print(
            f"{k:>10s}: {r['rate']:>9,.0f} cases/s  {r['wall_s']:7.1f} s  "
            f"calling process peak {r['peak_mb']:6.0f} MB{extra}"
        )
    ratio = float(runs["cluster"]["rate"]) / float(runs["processes"]["rate"])  # type: ignore[arg-type]
    print(f"cluster / processes: {ratio:.2f} (cases/s)")
    same = len({r["json"] for r in runs.values()}) == 1
    print(f"identical JSON on all three: {same}")
    if args.memory_cases or args.smoke:
        n = 60_000 if args.smoke else args.memory_cases
        r = child("processes", n, args.methods)
        print(
            f"peak resident, calling process, {n:,} cases on processes: {r['peak_mb']:.0f} MB "
            f"({r['rate']:,.0f} cases/s)"
        )
    if not same:
        raise SystemExit("the three runs disagree")


if __name__ == "__main__":
    main()
