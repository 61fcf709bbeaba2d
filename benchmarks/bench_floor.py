"""Moving floors: does the floor support slow down walkers on a static floor, and how fast are
walkers on a moving one? Measured side by side in one process, medians.

    python benchmarks/bench_floor.py [--base main] [--repeats 7] [--duration 5]

1. static floor: this tree's ``walkers`` package against ``--base``'s (a git revision,
   extracted to a temporary folder and imported under another name), one walker, interleaved
   runs; the ratio must stay within 3%.
2. the same walk through ``FloorSystem`` on a still platform (the lockstep floor kernel).
3. a 16-walker bridge: simulated seconds per wall second, beside the same 16 walkers advanced
   together on a static floor (``run_lockstep``).
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import print_table

ROOT = Path(__file__).resolve().parents[1]


def _import_base(rev: str, where: Path):
    """The ``walkers`` package of git revision ``rev`` as module ``base_walkers``."""
    tar = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "walkers"], capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(where)], input=tar, check=True)
    pkg = where / "walkers"
    spec = importlib.util.spec_from_file_location("base_walkers", pkg / "__init__.py",
                                                  submodule_search_locations=[str(pkg)])
    mod = importlib.util.module_from_spec(spec)
    sys.modules["base_walkers"] = mod
    spec.loader.exec_module(mod)
    return mod


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", default="main")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--duration", type=float, default=5.0)
    args = ap.parse_args(argv)

    from entrain.coupling.floor import FloorSystem
    from entrain.walkers import Walker
    from entrain.walkers.floor import Platform, SineMotion

    with tempfile.TemporaryDirectory() as tmp:
        base = _import_base(args.base, Path(tmp))
        dur = args.duration
        runs = {
            f"static floor, {args.base}": lambda: base.Walker().run(dur),
            "static floor, this tree": lambda: Walker().run(dur),
            "still platform (floor kernel)": lambda: FloorSystem([Walker()], Platform(SineMotion(0.0, 1.0))).run(dur),
        }
        for fn in runs.values():  # compile / load caches
            fn()
        times = {k: [] for k in runs}
        for _ in range(args.repeats):  # interleaved: the machine's load drifts
            for k, fn in runs.items():
                t = time.perf_counter()
                fn()
                times[k].append(time.perf_counter() - t)
    med = {k: statistics.median(v) for k, v in times.items()}
    ref = med[f"static floor, {args.base}"]
    rows = [(k, f"{dur / v:.0f} sim s/s  ({v / ref:.3f}x)") for k, v in med.items()]

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from floor_studies import population, speed

    from entrain.walkers import run_lockstep
    run_lockstep(population(16), 1.0)  # warm up
    alone = []
    for _ in range(3):
        walkers = population(16)
        t = time.perf_counter()
        run_lockstep(walkers, 10.0)
        alone.append(time.perf_counter() - t)
    rows.append(("16 walkers on a bridge", f"{speed():.1f} sim s/s"))
    rows.append(("the same 16 on a static floor", f"{10.0 / statistics.median(alone):.1f} sim s/s"))
    print_table(f"one walker, {dur:g} s walks, median of {args.repeats} (ratio to {args.base})", rows, 28)


if __name__ == "__main__":
    main()
