"""This checkout against another installation (e.g. the previous revision), interleaved in one
run so that drifts in machine load hit both: one walker, coupled pairs and fours, the
environment, the cold compile. Medians of --repeats.

    python benchmarks/side_by_side.py /path/to/other/venv/bin/python [--repeats 5]

Each measurement is a fresh process of each interpreter in turn (the same snippet, through the
public API both have), so the two never share a numba cache or a CPU at the same moment.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile

SNIPPETS = {
    "one walker, 10 s: sim-s per wall s": (
        "from entrain.walkers import Walker\nWalker().run(0.5)\nt=time.perf_counter(); Walker().run(10.0)\n"
        "print(10.0 / (time.perf_counter() - t))"),
    "one walker, event location, 10 s: sim-s per wall s": (
        "from entrain.walkers import Walker\nWalker(locate_events=True).run(0.5)\n"
        "t=time.perf_counter(); Walker(locate_events=True).run(10.0)\nprint(10.0 / (time.perf_counter() - t))"),
    "two coupled walkers, 10 s: sim-s per wall s": (
        "from entrain.coupling import CoupledSystem, Coupling, chain\nfrom entrain.walkers import Start, Walker\n"
        "def go(n, d):\n    ws = [Walker(name=f'w{i}', start=Start(x=-0.4 * i)) for i in range(n)]\n"
        "    CoupledSystem(ws, Coupling(edges=tuple(chain([w.name for w in ws])))).run(d)\n"
        "go(2, 0.2)\nt=time.perf_counter(); go(2, 10.0)\nprint(10.0 / (time.perf_counter() - t))"),
    "four chain-coupled walkers, 10 s: sim-s per wall s": (
        "from entrain.coupling import CoupledSystem, Coupling, chain\nfrom entrain.walkers import Start, Walker\n"
        "def go(n, d):\n    ws = [Walker(name=f'w{i}', start=Start(x=-0.4 * i)) for i in range(n)]\n"
        "    CoupledSystem(ws, Coupling(edges=tuple(chain([w.name for w in ws])))).run(d)\n"
        "go(4, 0.2)\nt=time.perf_counter(); go(4, 10.0)\nprint(10.0 / (time.perf_counter() - t))"),
    "env two_walkers-v0: steps per s (random actions)": (
        "import numpy as np\nfrom entrain.coupling.env import parallel_env\nenv = parallel_env()\n"
        "env.reset(seed=0)\nrng = np.random.default_rng(0)\n"
        "def run(n):\n    for _ in range(n):\n        if not env.agents: env.reset()\n"
        "        env.step({a: rng.uniform(-0.3, 0.3, 4).astype(np.float32) for a in env.agents})\n"
        "run(20)\nt=time.perf_counter(); run(2000)\nprint(2000 / (time.perf_counter() - t))"),
    "cold compile + first 0.01 s walk: s": (
        "t=time.perf_counter()\nfrom entrain.walkers import Walker\nWalker().run(0.01)\n"
        "print(time.perf_counter() - t)"),
    "cold compile + first coupled 0.01 s: s": (
        "t=time.perf_counter()\nfrom entrain.coupling import CoupledSystem, Coupling\nfrom entrain.walkers import Start, Walker\n"
        "CoupledSystem([Walker(name='a'), Walker(name='b', start=Start(x=-0.4))], Coupling()).run(0.01)\n"
        "print(time.perf_counter() - t)"),
}


def _measure(python: str, snippet: str, cold: bool) -> float:
    env = dict(os.environ)
    with tempfile.TemporaryDirectory() as cache:
        if cold:
            env["NUMBA_CACHE_DIR"] = cache
        out = subprocess.run([python, "-c", "import time\n" + snippet], env=env, capture_output=True, text=True,
                             cwd=tempfile.gettempdir())
    if out.returncode:
        raise RuntimeError(f"{python}: {out.stderr[-500:]}")
    return float(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("other", help="the other installation's python")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--cold-repeats", type=int, default=1)
    ap.add_argument("--only", default="", help="run only the rows whose name contains this")
    ap.add_argument("--no-cold", action="store_true", help="leave out the cold-compile rows (minutes each)")
    args = ap.parse_args(argv)
    pythons = {"this": sys.executable, "other": args.other}
    for py in pythons.values():  # warm both caches
        _measure(py, SNIPPETS["one walker, 10 s: sim-s per wall s"], cold=False)
    print(f"side by side — this: {sys.executable}  other: {args.other}  (medians)")
    print(f"  {'':<56} {'this':>10} {'other':>10} {'this/other':>11}")
    for name, snippet in SNIPPETS.items():
        if args.only not in name:
            continue
        cold = name.startswith("cold")
        if cold and args.no_cold:
            continue
        res = {k: [] for k in pythons}
        for _ in range(args.cold_repeats if cold else args.repeats):
            for k, py in pythons.items():
                res[k].append(_measure(py, snippet, cold))
        a, b = statistics.median(res["this"]), statistics.median(res["other"])
        print(f"  {name:<56} {a:>10.1f} {b:>10.1f} {a / b:>10.2f}x", flush=True)


if __name__ == "__main__":
    main()
