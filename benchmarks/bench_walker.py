"""Walker speed: µs per RK4 step, simulated seconds per wall second, compile and load times,
and the fast kernel against the readable Newton–Euler reference, measured side by side.

    python benchmarks/bench_walker.py [--repeats 5]

Medians over repeats (machines here are noisy).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile

from common import median_seconds, print_table

_SNIPPET = "import time; t=time.perf_counter(); from walkers import Walker; Walker().run(0.01); print(time.perf_counter()-t)"


def _child_seconds(cache_dir: str) -> float:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    out = subprocess.run([sys.executable, "-c", _SNIPPET], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--duration", type=float, default=10.0, help="simulated seconds per timed walk")
    args = ap.parse_args(argv)

    with tempfile.TemporaryDirectory() as cache:
        cold = _child_seconds(cache)
        warm = statistics.median(_child_seconds(cache) for _ in range(3))

    from entrain.walkers import Flat, Start, Walker, WalkerParams, reference

    Walker().run(2.0)  # warm up (caches, clock) before timing
    Walker(locate_events=True).run(2.0)
    dur = args.duration
    t_plain = median_seconds(lambda: Walker().run(dur), args.repeats)
    t_loc = median_seconds(lambda: Walker(locate_events=True).run(dur), args.repeats)
    dt = 2.5e-4
    n_steps = dur / dt
    us_step = 1e6 * t_plain / n_steps

    # the readable reference (numpy eq. 3 + Baumgarte), RK4 at the same dt, a short stretch
    ref_dur = 0.1
    reference.simulate_reference(WalkerParams(), Flat(), Start(), 0.001, dt)  # warm-up (compiles rhs for it)
    t_ref = median_seconds(lambda: reference.simulate_reference(WalkerParams(), Flat(), Start(), ref_dur, dt),
                         max(1, args.repeats // 2))
    us_step_ref = 1e6 * t_ref / (ref_dur / dt)

    rows = [
        ("fast kernel: µs per RK4 step (one walker)", f"{us_step:.2f}"),
        ("fast kernel: simulated s per wall s", f"{dur / t_plain:.0f}"),
        ("fast kernel + event location: simulated s per wall s", f"{dur / t_loc:.0f}"),
        ("event location cost ratio", f"{t_loc / t_plain:.2f}x"),
        ("reference (Newton–Euler, numpy): µs per RK4 step", f"{us_step_ref:.0f}"),
        ("speed-up fast kernel / reference", f"{us_step_ref / us_step:.0f}x"),
        ("compile, cold cache (new process: import + compile + 0.01 s)", f"{cold:.2f} s"),
        ("load, warm cache (new process: import + load + 0.01 s)", f"{warm:.2f} s"),
    ]
    print_table(f"walker benchmark — dt = {dt}, {dur:g} s walks, median of {args.repeats}", rows, 10)


if __name__ == "__main__":
    main()
