"""Sweep wall time through the command line: N independent 10 s walks, and the shipped
``entrainment_map`` (70 coupled pairs x 35 s), for this checkout with each worker setting and,
side by side in the same run, another installation (e.g. the previous revision). Medians.

    python benchmarks/bench_sweeps.py [--other /work/main/.venv/bin/python] [--runs 1000]
                                      [--repeats 3] [--workers 2,1]

Each measurement is ``python -m entrain run SWEEP --out DIR --workers W`` in a fresh process
from a temporary folder (interpreter start, compile-cache load and the figure included: what
the user waits for), the interpreters interleaved so that drifts in machine load hit both.
``--workers 2``: two processes with one thread each; ``--workers 1``: one process on numba's
threads (``executors.run_points``).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml


def walks(n: int) -> dict:
    """A sweep of n independent 10 s walks (u0 from 5.2 to 6.4)."""
    return {"name": "walks", "kind": "sweep", "base": {"name": "b", "duration": 10.0, "walkers": [{"name": "a"}]},
            "vary": [{"path": "walkers.0.u0", "values": np.round(np.linspace(5.2, 6.4, n), 6).tolist()}]}


def warm() -> dict:
    """A short sweep of coupled pairs, to load (or fill) the compile caches before measuring."""
    pair = [{"name": "a"}, {"name": "b", "start": {"x": -0.4}}]
    return {"name": "warm", "kind": "sweep",
            "base": {"name": "p", "duration": 0.5, "walkers": pair, "coupling": {"pulse": {"amplitude": 1.0}}},
            "vary": [{"path": "walkers.0.u0", "values": [5.5, 5.6, 5.7, 5.8]}]}


def cli_seconds(python: str, sweep: str, workers: int, folder: Path) -> float:
    """Wall seconds of one ``entrain run`` of ``sweep`` (a file or a shipped example's name)."""
    out = Path(tempfile.mkdtemp(dir=folder))
    t = time.perf_counter()
    proc = subprocess.run([python, "-m", "entrain", "run", sweep, "--out", str(out / "o"), "--workers", str(workers)],
                          cwd=folder, capture_output=True, text=True)
    el = time.perf_counter() - t
    if proc.returncode:
        raise RuntimeError(f"{python} entrain run {sweep}: {proc.stderr[-800:]}")
    return el


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--other", help="another installation's python, measured side by side (e.g. main's)")
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workers", default="2,1", help="this checkout's worker settings to measure")
    ap.add_argument("--only", default="", help="run only the sweeps whose name contains this")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as d:
        folder = Path(d)
        (folder / "walks.yaml").write_text(yaml.safe_dump(walks(args.runs)))
        (folder / "warm.yaml").write_text(yaml.safe_dump(warm()))
        cases = [(f"this, --workers {w}", sys.executable, int(w)) for w in args.workers.split(",")]
        if args.other:
            cases.append(("other, --workers 2", args.other, 2))
        for _, py, w in cases:  # warm every compile cache
            cli_seconds(py, "warm.yaml", w, folder)
        sweeps = [(f"{args.runs} independent 10 s walks", "walks.yaml"),
                  ("entrainment_map (70 coupled pairs x 35 s)", "entrainment_map")]
        print(f"sweep wall time through `entrain run`, medians of {args.repeats} (s)")
        for name, sweep in sweeps:
            if args.only not in name:
                continue
            times = {label: [] for label, _, _ in cases}
            for _ in range(args.repeats):
                for label, py, w in cases:
                    times[label].append(cli_seconds(py, sweep, w, folder))
            print(f"  {name}")
            base = statistics.median(times[cases[-1][0]]) if args.other else None
            for label, _, _ in cases:
                m = statistics.median(times[label])
                ratio = f"  {base / m:5.2f}x faster than other" if base and not label.startswith("other") else ""
                print(f"    {label:<22} {m:8.1f}   (runs: {', '.join(f'{t:.1f}' for t in times[label])}){ratio}",
                      flush=True)


if __name__ == "__main__":
    main()
