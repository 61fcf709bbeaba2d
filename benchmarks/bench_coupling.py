"""Coupled walkers: simulated seconds per wall second for two (and N) coupled walkers, and the
cost of Rerun logging on a 60 s two-walker scenario, measured side by side in one run.

    python benchmarks/bench_coupling.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from common import median_seconds, print_table
from entrain.coupling import CoupledSystem, Coupling, chain
from entrain.scenarios.run import run_scenario
from entrain.scenarios.load import load_scenario
from entrain.walkers import Start, Walker, run_lockstep

ROOT = Path(__file__).resolve().parents[1]


def _coupled(n, duration):
    walkers = [Walker(name=f"w{i}", start=Start(x=-0.4 * i)) for i in range(n)]
    names = [w.name for w in walkers]
    CoupledSystem(walkers, Coupling(edges=tuple(chain(names)))).run(duration)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--rerun-only", action="store_true", help="only the Rerun logging overhead")
    args = ap.parse_args(argv)
    rows = []
    dur = 20.0
    if not args.rerun_only:
        _speeds(args, rows, dur)
    _rerun_overhead(args, rows)
    print_table(f"coupling benchmark — dt = 2.5e-4, {dur:g} s runs, median of {args.repeats}", rows, 14)


def _speeds(args, rows, dur):
    _coupled(2, 0.1)
    run_lockstep([Walker()], 0.01)
    t_one = median_seconds(lambda: Walker().run(dur), args.repeats)
    rows.append(("one walker, uncoupled", f"{dur / t_one:.0f} sim-s/s"))
    t_two_free = median_seconds(lambda: run_lockstep([Walker(name="a"), Walker(name="b")], dur), args.repeats)
    rows.append(("two walkers, uncoupled, lockstep", f"{dur / t_two_free:.0f} sim-s/s"))
    t_two = median_seconds(lambda: _coupled(2, dur), args.repeats)
    rows.append(("two walkers, coupled (pulse + tonic)", f"{dur / t_two:.0f} sim-s/s"))
    rows.append(("coupling overhead vs uncoupled pair", f"{100 * (t_two / t_two_free - 1):+.0f} %"))
    t_four = median_seconds(lambda: _coupled(4, dur), args.repeats)
    rows.append(("four walkers, chain-coupled", f"{dur / t_four:.0f} sim-s/s"))


def _rerun_overhead(args, rows):
    scn = load_scenario(ROOT / "scenarios" / "examples" / "side_by_side.yaml")
    scn.duration = 60.0
    scn.output.figures = False
    with tempfile.TemporaryDirectory() as d:
        def run(rerun):
            scn.output.rerun = rerun
            run_scenario(scn, Path(d) / str(rerun), log=lambda m: None)
        run(True)
        times = {True: [], False: []}
        for _ in range(args.repeats):  # interleaved, so drifts in machine load hit both
            for rerun in (False, True):
                t = time.perf_counter()
                run(rerun)
                times[rerun].append(time.perf_counter() - t)
    t_off, t_on = statistics.median(times[False]), statistics.median(times[True])
    rows.append(("side_by_side, 60 s, Rerun off", f"{t_off:.2f} s"))
    rows.append(("side_by_side, 60 s, Rerun on (log_rate 100 Hz)", f"{t_on:.2f} s"))
    rows.append(("Rerun logging overhead", f"{100 * (t_on / t_off - 1):+.1f} %"))


if __name__ == "__main__":
    main()
