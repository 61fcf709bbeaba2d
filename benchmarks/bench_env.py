"""Environment throughput: entrain's two-walker PettingZoo env against PettingZoo's
multiwalker_v10 (two walkers, Box2D) on the same machine in one run.

    python benchmarks/bench_env.py [--steps 3000] [--repeats 3]

multiwalker needs ``pip install 'pettingzoo[sisl]'`` (extra ``bench``).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np


def _rate(make, steps, repeats, seed=0):
    rates = []
    for r in range(repeats):
        env = make()
        env.reset(seed=seed + r)
        rng = np.random.default_rng(r)
        n = 0
        t = time.perf_counter()
        while n < steps:
            if not env.agents:
                env.reset()
            acts = {a: rng.uniform(-0.3, 0.3, env.action_space(a).shape).astype(np.float32) for a in env.agents}
            env.step(acts)
            n += 1
        rates.append(n / (time.perf_counter() - t))
    return statistics.median(rates)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    from entrain.coupling.env import parallel_env

    _rate(lambda: parallel_env(), 20, 1)
    rows = [("entrain two_walkers-v0, coupling on (10 ms control period)", _rate(parallel_env, args.steps, args.repeats)),
            ("entrain two_walkers-v0, coupling off", _rate(lambda: parallel_env(coupling="off"), args.steps, args.repeats))]
    try:  # multiwalker_v9 is deprecated: importing it raises, which once skipped it silently
        from pettingzoo.sisl import multiwalker_v10
    except ImportError as e:
        mw = None
        print(f"  (multiwalker_v10 unavailable: {e})")
    else:
        mw = _rate(lambda: multiwalker_v10.parallel_env(n_walkers=2), args.steps, args.repeats)
        rows.append(("pettingzoo multiwalker_v10, n_walkers=2", mw))
    print(f"environment benchmark — env steps per second, random actions, median of {args.repeats}")
    for name, rate in rows:
        print(f"  {name:<62} {rate:8.0f} steps/s")
    if mw:
        print(f"  {'ratio entrain (coupling on) / multiwalker':<62} {rows[0][1] / mw:8.2f}x")
    else:
        print("  multiwalker_v10 not installed: pip install 'pettingzoo[sisl]'")


if __name__ == "__main__":
    main()
