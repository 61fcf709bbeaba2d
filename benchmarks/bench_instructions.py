"""Instructions the engine executes, counted by valgrind's callgrind: a measure of a kernel change
that does not move with the machine's load (on a shared machine, timings of the same code scatter
by +-40% from one minute to the next; these counts repeat to 0.1%).

    python benchmarks/bench_instructions.py [--baseline ../other-checkout] [--cases single batch64 pair platform vector]

Each case runs in a fresh process under ``valgrind --tool=callgrind`` with counting off while
Python starts and the compiled code loads, on for the measured run only. Needs valgrind
(``apt-get install valgrind``); about 6 minutes a case (valgrind runs the interpreter's start
~50x slower), so the cases of both checkouts run two at a time. Fewer instructions is not always
faster (a vectorised loop can be both), but a loop that stopped vectorising, a call that is no
longer inlined or work added to every step shows up here at once.

Run it twice and keep the second table: valgrind shows numba another CPU, so the first run under
it compiles the kernels anew (cached for the next), and a run whose kernels were compiled in the
same process counts more than one that loaded them (a batch of 64: 199.7 M, then 176.6 M in
every later run of the same installation).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

CASES = {
    "one walker, 1 s": "single",
    "batch of 64, one thread, 0.2 s": "batch64",
    "coupled pair, 1 s": "pair",
    "pair on a moving platform, 0.5 s": "platform",
    "vector env, 16 pairs, 20 steps": "vector",
}

ROUND = """
import os, subprocess, sys
import numba
numba.set_num_threads(1)
from entrain.walkers import Start, Walker, WalkerParams, run_batch
case = sys.argv[1]
warm = 0.05  # simulated seconds before counting
if case in ("single", "batch64"):
    n = 1 if case == "single" else 64
    obj = [Walker(WalkerParams().with_overrides(u0=5.3 + 0.4 * i / 63), start=Start(x=0.01 * i)) for i in range(n)]
    run = lambda d: run_batch(obj, d, threads=False)
    duration = 1.0 if case == "single" else 0.2
elif case == "pair":
    from entrain.coupling import CoupledSystem, Coupling
    obj = CoupledSystem([Walker(name="a"), Walker(name="b", start=Start(x=0.4))], Coupling())
    run = obj.run
    duration = 1.0
elif case == "vector":
    import numpy as np
    from entrain.coupling.vector_env import PairsVectorEnv
    obj = PairsVectorEnv(16)
    obj.reset(seed=0)
    zeros = np.zeros(obj.action_space.shape, dtype=np.float32)
    def run(steps):
        for _ in range(steps):
            obj.step(zeros)
    warm, duration = 5, 20  # vector steps
else:
    from entrain.coupling.floor import FloorSystem
    from entrain.walkers.floor import Platform, SineMotion
    obj = FloorSystem([Walker(name="a"), Walker(name="b", start=Start(x=0.4))], Platform(SineMotion(0.005, 1.8)))
    run = obj.run
    duration = 0.5
run(warm)  # compiled code loaded (or compiled), the first chunk taken
toggle = lambda on: subprocess.run(["callgrind_control", "-i", on, str(os.getpid())], capture_output=True)
toggle("on")
run(duration)
toggle("off")
"""


def _count(python: str, case: str, cwd: str | None) -> int:
    """Instructions of one case's measured run in a fresh process of ``python``."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(["valgrind", "--tool=callgrind", "--trace-children=yes", "--instr-atstart=no",
                              "--smc-check=all", f"--callgrind-out-file={tmp}/cg.%p", python, "-c", ROUND, case],
                             cwd=cwd, capture_output=True, text=True)
    counts = [int(m.replace(",", "")) for m in re.findall(r"I\s+refs:\s+([\d,]+)", out.stderr)]
    if out.returncode or not counts:
        raise SystemExit(f"{case} ({python}): {out.stderr.strip().splitlines()[-1:]}")
    return max(counts)  # (the interpreter's process; valgrind also reports each child it traced)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", type=Path, help="another checkout (with its .venv) to count beside this one")
    ap.add_argument("--cases", nargs="+", choices=list(CASES.values()), default=list(CASES.values()))
    args = ap.parse_args(argv)
    runs = [(label, c, "this", sys.executable, None) for label, c in CASES.items() if c in args.cases]
    if args.baseline is not None:
        runs += [(label, c, "base", str(args.baseline / ".venv" / "bin" / "python"), str(args.baseline))
                 for label, c, *_ in list(runs)]
    with ThreadPoolExecutor(2) as pool:
        counts = dict(zip([(c, who) for _, c, who, _, _ in runs],
                          pool.map(lambda r: _count(r[3], r[1], r[4]), runs)))
    base = args.baseline is not None
    print("| case | this checkout |" + (" baseline | change |" if base else ""))
    print("|---|---|" + ("---|---|" if base else ""))
    for label, c in CASES.items():
        if c not in args.cases:
            continue
        row = f"| {label} | {counts[c, 'this'] / 1e6:,.1f} M |"
        if base:
            row += f" {counts[c, 'base'] / 1e6:,.1f} M | {100 * (counts[c, 'this'] / counts[c, 'base'] - 1):+.2f}% |"
        print(row)
    print("(instructions of the measured run, callgrind; one process each)")


if __name__ == "__main__":
    main()
