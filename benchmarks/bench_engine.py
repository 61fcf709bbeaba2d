"""The engine's speed on every path it has: one walker, a batch of 64 on one thread, a coupled
pair, two walkers on a moving platform and on a bridge, and the vector environment (16 pairs),
each in a fresh process, in interleaved rounds (medians).

    python benchmarks/bench_engine.py [--repeats 3] [--baseline ../other-checkout]

``--baseline DIR``: the same cases with DIR's checkout (its .venv), interleaved with this one's
rounds: a kernel change side by side with the revision before it. Rates are walker-simulated
seconds per wall second (the vector env: pair-steps per second).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
from pathlib import Path

CASES = {
    "one walker, 20 s": "single",
    "batch of 64, one thread, 20 s": "batch64",
    "coupled pair, 20 s": "pair",
    "pair on a moving platform, 10 s": "platform",
    "pair on a bridge, 10 s": "bridge",
    "vector env, 16 pairs, 300 steps (pair-steps/s)": "vector",
}

# one round of one case in a fresh process of the checkout under test: prints its rate
ROUND = """
import sys, time
import numba
import numpy as np
numba.set_num_threads(1)
from entrain.walkers import Start, Walker, WalkerParams, run_batch
case = sys.argv[1]

def walkers(n):
    return [Walker(WalkerParams().with_overrides(u0=5.3 + 0.4 * i / max(1, n - 1)), start=Start(x=0.01 * i))
            for i in range(n)]

def floor_system(kind):
    from entrain.coupling.floor import FloorSystem
    from entrain.walkers.floor import Bridge, Platform, SineMotion
    fl = (Platform(SineMotion(0.005, 1.8)) if kind == "platform"
          else Bridge(start=-5.0, length=30.0, mass=4000.0, frequency=1.8, damping_ratio=0.01))
    return FloorSystem([Walker(name="a"), Walker(name="b", start=Start(x=0.4))], fl)

def timed(make, run, units):
    run(make(), short=True)  # compiled code loaded
    obj = make()
    t = time.perf_counter()
    run(obj, short=False)
    return units / (time.perf_counter() - t)

if case == "single":
    rate = timed(lambda: walkers(1), lambda ws, short: run_batch(ws, 0.05 if short else 20.0, threads=False), 20.0)
elif case == "batch64":
    rate = timed(lambda: walkers(64), lambda ws, short: run_batch(ws, 0.05 if short else 20.0, threads=False),
                 64 * 20.0)
elif case == "pair":
    from entrain.coupling.system import Coupling, CoupledSystem
    rate = timed(lambda: CoupledSystem([Walker(name="a"), Walker(name="b", start=Start(x=0.4))], Coupling()),
                 lambda s, short: s.run(0.05 if short else 20.0), 2 * 20.0)
elif case in ("platform", "bridge"):
    rate = timed(lambda: floor_system(case), lambda s, short: s.run(0.05 if short else 10.0), 2 * 10.0)
elif case == "vector":
    from entrain.coupling.vector_env import PairsVectorEnv
    def run(env, short):
        env.reset(seed=0)
        a = np.zeros(env.action_space.shape, dtype=np.float32)
        for _ in range(5 if short else 300):
            env.step(a)
    rate = timed(lambda: PairsVectorEnv(16), run, 16 * 300)
print(rate)
"""


def _rate(python: str, case: str, cwd: str | None = None) -> float:
    out = subprocess.run([python, "-c", ROUND, case], cwd=cwd, capture_output=True, text=True)
    if out.returncode:
        raise SystemExit(f"{case} ({python}): {out.stderr.strip().splitlines()[-1]}")
    return float(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--baseline", type=Path, help="another checkout (with its .venv) to measure beside this one")
    ap.add_argument("--cases", nargs="+", choices=list(CASES.values()), default=list(CASES.values()))
    args = ap.parse_args(argv)
    here = sys.executable
    base = None if args.baseline is None else str(args.baseline / ".venv" / "bin" / "python")
    cases = [(label, c) for label, c in CASES.items() if c in args.cases]
    rates = {c: {"this": [], "base": []} for _, c in cases}
    for _ in range(args.repeats):
        for _, c in cases:
            rates[c]["this"].append(_rate(here, c))
            if base:
                rates[c]["base"].append(_rate(base, c, cwd=str(args.baseline)))
    head = "| case | this checkout |" + (" baseline | change |" if base else "")
    print(head)
    print("|---|---|" + ("---|---|" if base else ""))
    for label, c in cases:
        this = statistics.median(rates[c]["this"])
        row = f"| {label} | {this:,.0f} |"
        if base:
            b = statistics.median(rates[c]["base"])
            row += f" {b:,.0f} | {100 * (this / b - 1):+.1f}% |"
        print(row)
    print(f"(medians of {args.repeats} interleaved rounds, each case in a fresh process, one thread)")


if __name__ == "__main__":
    main()
