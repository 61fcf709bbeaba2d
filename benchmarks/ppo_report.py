"""The PPO baselines' table and learning curves in docs/environment.md, generated from the run
files (``benchmarks/results/ppo/*.json``, written by ``bench_ppo.py`` / ``ppo_queue.py``) and
the reference rows (``benchmarks/results/tasks.json``, ``bench_tasks.py --out``): per task the
zero-action and built-in-coupling rows, then every PPO run (path, budget, seed), and every job
of ``ppo_queue.txt`` without a result listed as not run. One PNG of learning curves per task
(``docs/images/ppo_<task>.png``, a line per path and seed). Rewrites the text between
``<!-- ppo:results -->`` and ``<!-- /ppo:results -->``.

    python benchmarks/ppo_report.py [--doc docs/environment.md] [--no-figures]
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

from entrain.coupling import tasks

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
IMAGES = ROOT / "docs" / "images"
START, END = "<!-- ppo:results -->", "<!-- /ppo:results -->"
PATH_NAMES = {"adapter": "adapter (`sb3_vec_env`)", "supersuit": "SuperSuit"}


QUEUE = ROOT / "benchmarks" / "ppo_queue.txt"


def runs(results: Path = RESULTS) -> list[dict]:
    """Every finished run's JSON (not the failed ones), by task, budget, path, seed."""
    return sorted((json.loads(p.read_text()) for p in (results / "ppo").glob("*.json")
                   if not p.name.endswith(".failed.json")), key=lambda r: (r["task"], r["budget"], r["path"], r["seed"]))


def queued(queue: Path = QUEUE) -> list[tuple[str, str, int, int]]:
    """The jobs of the queue file: (task, path, seed, steps)."""
    out = []
    for line in queue.read_text().splitlines():
        f = line.split("#")[0].split()
        if f:
            out.append((f[0], f[1], int(f[2]), int(f[3])))
    return out


def failed(results: Path = RESULTS) -> set:
    """The jobs that failed (their .failed.json)."""
    return {tuple(json.loads(p.read_text())["job"]) for p in (results / "ppo").glob("*.failed.json")}


def _terms(terms: dict) -> str:
    return ", ".join(f"{k} {v:+.1f}" for k, v in terms.items())


def split(r: dict) -> str:
    """env / policy / update µs per agent step; runs made before the first reset was timed apart
    counted it (and any compile in it) as env time: their split is not shown."""
    if "first_reset_s" not in r:
        return "(first reset not timed apart)"
    return (f"{r['env_us_per_agent_step']:.0f} / {r['policy_us_per_agent_step']:.0f} / "
            f"{r['update_us_per_agent_step']:.0f}")


def table(refs: list[dict], done: list[dict], jobs: list[tuple], bad: set) -> str:
    """The baseline table: per task its reference rows, its runs, and its queued jobs without a
    result (not run, or failed) — never a number that is not in a file."""
    lines = ["| task | row | success (8 episodes) | falls | return per agent | reward terms (per agent, summed "
             "over the episode) | mean abs. relative phase | wall (train) | µs per agent step: env / policy / update |",
             "|---|---|---|---|---|---|---|---|---|"]
    have = {(r["task"], r["path"], r["seed"], r["budget"]) for r in done}
    for name in tasks.TASKS:
        for r in (r for r in refs if r["task"] == name):
            lines.append(f"| `{name}` | {r['row']} | {r['success']:.0%} | {r['falls']} | {r['return']:.1f} | "
                         f"{_terms(r['terms'])} | {r['phase']:.0f}° | {r['wall']:.0f} s (8 episodes) | — |")
        if not any(r["task"] == name for r in refs):
            lines.append(f"| `{name}` | zero actions, built-in coupling | not run | | | | | | |")
        for r in (r for r in done if r["task"] == name):
            lines.append(f"| `{name}` | PPO, {PATH_NAMES[r['path']]}, {r['budget']:,} agent steps, seed {r['seed']} | "
                         f"{r['success']:.0%} | {r['falls']} | {r['return']:.1f} | {_terms(r['terms'])} | "
                         f"{r['phase']:.0f}° | {r['train_wall_s']:.0f} s | {split(r)} |")
        missing = {}  # (path, budget, failed?) -> seeds queued without a result
        for job in jobs:
            if job[0] == name and job not in have:
                missing.setdefault((job[1], job[3], job in bad), []).append(str(job[2]))
        for (path, budget, broke), seeds in missing.items():
            lines.append(f"| `{name}` | PPO, {PATH_NAMES[path]}, {budget:,} agent steps, seed{'s' * (len(seeds) > 1)} "
                         f"{', '.join(seeds)} | {'failed (see its .failed.json)' if broke else 'not run'} | | | | | | |")
    return "\n".join(lines)


def at_a_glance(refs: list[dict], done: list[dict]) -> str:
    """Success per task at a glance: the reference rows, then per path and budget the success of
    each seed's evaluation (seed order) and their mean; "—" where nothing ran."""
    cells = sorted({(r["path"], r["budget"]) for r in done}, key=lambda c: (c[1], c[0] != "adapter", c[0]))
    head = ["task", "zero actions", "built-in coupling"] + [f"PPO {PATH_NAMES[p]}, {b / 1e6:g}M" for p, b in cells]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name in tasks.TASKS:
        ref = {r["row"]: f"{r['success']:.0%}" for r in refs if r["task"] == name}
        row = [f"`{name}`", ref.get("zero actions", "—"), ref.get("built-in coupling", "—")]
        for path, budget in cells:
            mine = sorted((r for r in done if (r["task"], r["path"], r["budget"]) == (name, path, budget)),
                          key=lambda r: r["seed"])
            seeds = ", ".join(format(r["success"], ".0%") for r in mine)
            row.append("—" if not mine else f"{sum(r['success'] for r in mine) / len(mine):.0%} "
                       f"({seeds}; {len(mine)} seed{'s' * (len(mine) > 1)})")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def figure(name: str, refs: list[dict], done: list[dict]) -> str | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mine = [r for r in done if r["task"] == name and r["curve"]]
    if not mine:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    styles = {"adapter": "-", "supersuit": "--"}
    for r in mine:
        x, y = zip(*r["curve"])
        ax.plot(x, y, styles[r["path"]], lw=1.2,
                label=f"{r['path']}, seed {r['seed']}" + (f", {r['budget'] // 10**6}M" if r["budget"] != 10**6 else ""))
    for r, color in zip((r for r in refs if r["task"] == name), ("0.5", "k")):
        ax.axhline(r["return"], color=color, lw=0.8, ls=":", label=f"{r['row']} ({r['return']:.1f})")
    ax.set_xlabel("agent steps")
    ax.set_ylabel("episode return per agent")
    ax.set_title(f"{name}: PPO (SB3), 16 pairs, training episodes", fontsize=10)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    out = IMAGES / f"ppo_{name}.png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out.name


def section(refs: list[dict], done: list[dict], figures: bool) -> str:
    jobs = queued()
    budgets = sorted({j[3] for j in jobs})
    text = [f"Budgets: {', '.join(f'{b:,}' for b in budgets)} agent steps per run (16 pairs = 32 agent slots; "
            "PPO updates every 8,192). Generated by `python benchmarks/ppo_report.py` from "
            "`benchmarks/results/ppo/*.json` and `benchmarks/results/tasks.json`; rows not yet run are listed as such.",
            "", "Success at a glance (the mean over seeds, then each seed's, in seed order):", "",
            at_a_glance(refs, done), "", "Every run:", "", table(refs, done, jobs, failed()), "",
            "The curves are the training episodes' mean return per agent (stochastic actions; VecMonitor's last "
            "100 finished episodes at each update). Early on many episodes end in a fall, shorter than the 30-s "
            "episodes of the evaluation and of the dotted reference lines (zero actions, built-in coupling), "
            "which are there for scale; the table's rows are the evaluation. The relative phase is the pair's "
            "(on `lock_to_floor` too, where the verdict is each walker's lock with the floor).", ""]
    for name in tasks.TASKS:
        png = figure(name, refs, done) if figures else (f"ppo_{name}.png" if (IMAGES / f"ppo_{name}.png").exists()
                                                        and any(r["task"] == name for r in done) else None)
        if png:
            text += [f"![PPO learning curves on {name}](images/{png})", ""]
    return "\n".join(text).rstrip()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--doc", type=Path, default=ROOT / "docs" / "environment.md")
    ap.add_argument("--no-figures", action="store_true")
    args = ap.parse_args()
    ref_file = RESULTS / "tasks.json"
    refs = json.loads(ref_file.read_text()) if ref_file.exists() else []
    doc = args.doc.read_text()
    if START not in doc or END not in doc:
        raise SystemExit(f"{args.doc} has no {START} ... {END} markers")
    body = section(refs, runs(), not args.no_figures)
    doc = re.sub(re.escape(START) + r".*?" + re.escape(END), lambda m: f"{START}\n{body}\n{END}", doc, flags=re.S)
    args.doc.write_text(doc)
    print(f"wrote {args.doc}")


if __name__ == "__main__":
    main()
