"""Sweep throughput: N independent 10 s walks through the sweep engine, with 1 and 2 local
worker processes (and Dask's local cluster), measured in one run.

    python benchmarks/bench_sweeps.py [--runs 1000] [--runs-one-worker 200]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from entrain.scenarios.load import parse_scenario
from entrain.scenarios.sweep import run_sweep


def _sweep(n):
    u0 = np.round(np.linspace(5.2, 6.4, n), 6).tolist()
    return parse_scenario(yaml.safe_dump({
        "name": "bench", "kind": "sweep",
        "base": {"name": "b", "duration": 10.0, "walkers": [{"name": "a"}]},
        "vary": [{"path": "walkers.0.u0", "values": u0}]}))


def _time(n, **kw):
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        s = run_sweep(_sweep(n), Path(d), **kw)
        el = time.perf_counter() - t
    assert s["complete"]
    return el


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--runs-one-worker", type=int, default=200)
    ap.add_argument("--dask-runs", type=int, default=200)
    args = ap.parse_args(argv)
    _time(4, workers=2)  # warm the compile cache
    t1 = _time(args.runs_one_worker, workers=1)
    t2 = _time(args.runs, workers=2)
    td = _time(args.dask_runs, workers=2, dask=True)
    per1, per2, perd = t1 / args.runs_one_worker, t2 / args.runs, td / args.dask_runs
    rows = [
        (f"1 worker: {args.runs_one_worker} walks of 10 s", f"{t1:.1f} s", f"{1e3 * per1:.0f} ms/run"),
        (f"2 workers: {args.runs} walks of 10 s", f"{t2:.1f} s", f"{1e3 * per2:.0f} ms/run"),
        (f"Dask local cluster, 2 workers: {args.dask_runs} walks", f"{td:.1f} s", f"{1e3 * perd:.0f} ms/run"),
        ("speed-up 2 workers / 1 worker (per run)", f"{per1 / per2:.2f}x", ""),
        ("1,000 walks at the 2-worker rate", f"{1000 * per2:.0f} s", "(target < 180 s, goal 60 s)"),
    ]
    print("sweep benchmark — independent 10 s walks, dt = 2.5e-4")
    for a, b, c in rows:
        print(f"  {a:<46} {b:>9}  {c}")


if __name__ == "__main__":
    main()
