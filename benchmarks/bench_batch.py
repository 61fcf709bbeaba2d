"""The batch engine: walker-simulated seconds per wall second for one walker and for batches
on one thread and on all threads, 1,000 independent ten-second walks, and the vector
environment beside the single env and PettingZoo's multiwalker_v10, in one run (medians).

    python benchmarks/bench_batch.py [--repeats 3] [--walks 1000]

Threads: numba's default (all cores), or NUMBA_NUM_THREADS=n in the environment.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numba
import numpy as np

from common import median_seconds, print_table
from entrain.walkers import Start, Walker, WalkerParams, run_batch


def _walkers(n, record_interval=0.005):
    """n walkers that differ (u0 and start), as a map's points would."""
    return [Walker(WalkerParams(u0=5.3 + 0.4 * i / max(1, n - 1)), start=Start(x=0.01 * i),
                   record_interval=record_interval) for i in range(n)]


def _rate(n, duration, threads, repeats):
    t = median_seconds(lambda: run_batch(_walkers(n), duration, threads=threads), repeats)
    return n * duration / t


def _env_rate(make, steps, repeats, agents_per_step=None):
    """Env steps per second; for a vector env, one step of all its pairs counts num_pairs."""
    rates = []
    for r in range(repeats):
        env = make()
        rng = np.random.default_rng(r)
        if agents_per_step is None:  # PettingZoo parallel API
            env.reset(seed=r)
            t = time.perf_counter()
            for _ in range(steps):
                if not env.agents:
                    env.reset()
                env.step({a: rng.uniform(-0.3, 0.3, env.action_space(a).shape).astype(np.float32) for a in env.agents})
            rates.append(steps / (time.perf_counter() - t))
        else:
            env.reset(seed=r)
            shape = env.action_space.shape
            n = max(1, steps // agents_per_step)
            t = time.perf_counter()
            for _ in range(n):
                env.step(rng.uniform(-0.3, 0.3, shape).astype(np.float32))
            rates.append(n * agents_per_step / (time.perf_counter() - t))
    return statistics.median(rates)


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

    from entrain.coupling.env import parallel_env
    from entrain.coupling.vector_env import PairsVectorEnv

    env_rows = []
    _env_rate(parallel_env, 20, 1)
    env_rows.append(("entrain two_walkers-v0 (one pair), coupling on", _env_rate(parallel_env, args.env_steps, args.repeats)))
    for pairs in (1, 16, 64):
        _env_rate(lambda: PairsVectorEnv(pairs), pairs, 1, pairs)
        env_rows.append((f"entrain PairsVectorEnv, {pairs} pairs (steps = pairs x calls)",
                         _env_rate(lambda: PairsVectorEnv(pairs), args.env_steps, args.repeats, pairs)))
    try:
        from pettingzoo.sisl import multiwalker_v10

        env_rows.append(("pettingzoo multiwalker_v10, n_walkers=2",
                         _env_rate(lambda: multiwalker_v10.parallel_env(n_walkers=2), args.env_steps, args.repeats)))
    except ImportError as e:
        env_rows.append((f"pettingzoo multiwalker_v10 not available ({e}): pip install 'pettingzoo[sisl]'", float("nan")))
    print_table(f"environments — env steps per s (one step = all agents of one pair), random actions, "
                f"median of {args.repeats}", [(n, f"{r:.0f}") for n, r in env_rows], 8)


if __name__ == "__main__":
    main()
