"""The batch engine: walker-simulated seconds per wall second for one walker and for batches
on one thread and on all threads, 1,000 independent ten-second walks, and the vector
environment beside the single env and PettingZoo's multiwalker_v10, in one run (medians).

    python benchmarks/bench_batch.py [--repeats 3] [--walks 1000]

Threads: numba's default (all cores), or NUMBA_NUM_THREADS=n in the environment.
"""

from __future__ import annotations

import argparse
import numba

from bench_env import env_rows
from common import median_seconds, print_table
from entrain.walkers import Start, Walker, WalkerParams, run_batch


def _walkers(n, record_interval=0.005):
    """n walkers that differ (u0 and start), as a map's points would."""
    return [Walker(WalkerParams(u0=5.3 + 0.4 * i / max(1, n - 1)), start=Start(x=0.01 * i),
                   record_interval=record_interval) for i in range(n)]


def _rate(n, duration, threads, repeats):
    t = median_seconds(lambda: run_batch(_walkers(n), duration, threads=threads), repeats)
    return n * duration / t


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--walks", type=int, default=1000)
    ap.add_argument("--env-steps", type=int, default=2000)
    args = ap.parse_args(argv)
    threads = numba.get_num_threads()
    run_batch(_walkers(20), 0.05, threads=True)  # compile / load both engines
    run_batch(_walkers(20), 0.05, threads=False)
    rows = [("one walker (batch of one), 10 s", f"{_rate(1, 10.0, False, args.repeats):.0f}")]
    for n, dur in ((8, 5.0), (64, 2.0), (512, 1.0)):
        rows.append((f"batch of {n}, one thread, {dur:g} s", f"{_rate(n, dur, False, args.repeats):.0f}"))
    for n, dur in ((64, 2.0), (512, 1.0)):
        r = _rate(n, dur, True, args.repeats)
        rows.append((f"batch of {n}, {threads} threads, {dur:g} s", f"{r:.0f} ({r / threads:.0f} per thread)"))
    print_table("batch engine — walker-simulated s per wall s, dt = 2.5e-4, median of "
                f"{args.repeats}", rows, 26)

    # 1,000 independent 10 s walks through the batch API (in batches of 128: each walker keeps
    # its 2,000-row trajectory, ~1 MB)
    def walks():
        for k in range(0, args.walks, 128):
            run_batch(_walkers(min(128, args.walks - k)), 10.0, threads=True)
    t = median_seconds(walks, 1)
    print_table(f"sweep — {args.walks} independent 10 s walks, run_batch in batches of 128, {threads} threads",
                [("wall time", f"{t:.1f} s"), ("walker-sim-s per wall s", f"{args.walks * 10 / t:.0f}")], 12)

    print_table(f"environments — env steps per s (one step = all agents of one pair), random actions, "
                f"median of {args.repeats}", [(n, f"{r:.0f}") for n, r in env_rows(args.env_steps, args.repeats)], 8)


if __name__ == "__main__":
    main()
