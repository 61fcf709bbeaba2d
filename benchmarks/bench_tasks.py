"""The task suite's reference rows: for every task (``coupling.tasks``), zero actions (the
walkers left alone, as the task configures them) and the built-in coupling switched on with
zero actions (the paper's mechanism), over ``--episodes`` 30-s episodes seeded 0, 1, ...:
success rate (the task's own verdict, ``tasks.success``), falls, mean return per agent, each
weighted reward term summed over an episode (mean per agent), the mean relative phase, and the
wall time of the row. A learner's row belongs beside these.

    python benchmarks/bench_tasks.py [--episodes 8] [--markdown] [--tasks NAME ...] [--out benchmarks/results/tasks.json]

``--out`` writes the rows as JSON (``ppo_report.py`` puts them beside the PPO runs); with
``--tasks`` only those tasks' rows are measured and the file's other rows are kept.

Takes ~1.5 min on a busy 2-core machine (8 pairs per row, one vector env each).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from common import episode_verdict, vector_episodes
from entrain.coupling import tasks

ROWS = (("zero actions", {}), ("built-in coupling", {"coupling": "on"}))


def reference_row(name: str, overrides: dict, episodes: int) -> dict:
    """One row: ``episodes`` pairs for one full episode each, zero actions."""
    verdicts = []

    def judge(episode, runs, terrain, signals):
        verdicts.append(episode_verdict(name, runs))

    venv = tasks.vector_env(name, episodes, **overrides, recorder=judge)
    t0 = time.perf_counter()
    obs, _ = venv.reset(seed=0)
    zero = np.zeros(venv.action_space.shape, dtype=np.float32)
    ret, terms = vector_episodes(venv, obs, lambda o: zero)
    wall = time.perf_counter() - t0
    verdicts = verdicts[:episodes]
    phases = [v["phase"] for v in verdicts]
    return {"task": name, "success": np.mean([v["success"] for v in verdicts]),
            "falls": int(sum(v["fell"] for v in verdicts)), "return": float(ret.mean()),
            "terms": {k: float(v.mean()) for k, v in terms.items()}, "phase": float(np.nanmean(np.abs(phases))),
            "wall": wall}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--markdown", action="store_true", help="print the rows as the docs' table")
    ap.add_argument("--tasks", nargs="+", choices=list(tasks.TASKS), default=list(tasks.TASKS))
    ap.add_argument("--out", type=Path, default=None, help="JSON file of the rows (others' rows kept)")
    args = ap.parse_args()
    rows = [(label, reference_row(name, over, args.episodes)) for name in args.tasks for label, over in ROWS]
    if args.out:
        kept = [r for r in json.loads(args.out.read_text()) if r["task"] not in args.tasks] if args.out.exists() else []
        new = [{**r, "row": label, "success": float(r["success"]), "episodes": args.episodes} for label, r in rows]
        order = list(tasks.TASKS)
        args.out.write_text(json.dumps(sorted(kept + new, key=lambda r: order.index(r["task"])), indent=1))
    if args.markdown:
        print(f"| task | row | success ({args.episodes} episodes) | falls | return per agent | reward terms "
              "(per agent, summed over the episode) | mean abs. relative phase | wall |")
        print("|---|---|---|---|---|---|---|---|")
    for label, r in rows:
        terms = ", ".join(f"{k} {v:+.1f}" for k, v in r["terms"].items())
        if args.markdown:
            print(f"| `{r['task']}` | {label} | {r['success']:.0%} | {r['falls']} | {r['return']:.1f} | {terms} | "
                  f"{r['phase']:.0f}° | {r['wall']:.1f} s |")
        else:
            print(f"{r['task']:24} {label:18} success {r['success']:4.0%}  falls {r['falls']}  return "
                  f"{r['return']:6.1f}  |phase| {r['phase']:5.1f}  {r['wall']:5.1f} s  [{terms}]")


if __name__ == "__main__":
    main()
