"""Run the PPO baselines of ``benchmarks/ppo_queue.txt`` one at a time (the machine is shared):
each job is one ``bench_ppo.py`` run (task, path, seed, budget) writing its own JSON file to
``benchmarks/results/ppo/``; a job whose JSON (or ``.failed.json``) exists is skipped, so the
queue can be stopped and started again, and results survive a stop.

    nohup python benchmarks/ppo_queue.py > benchmarks/results/ppo/queue.log 2>&1 &

Each job runs the code of the repository's committed HEAD at the moment it starts, from a
snapshot of that commit (``git archive`` into ``--snapshots``/<commit>; the commit goes into the
JSON), and the queue file is read from that commit too: uncommitted edits never reach a run, and
a job added (committed) while the queue runs is picked up. ``nice -n 5``, one torch, numba and
BLAS thread.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
RESULTS = REPO / "benchmarks" / "results" / "ppo"
PACKAGES = ("walkers", "recording", "coupling", "analysis", "scenarios")


def git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(REPO), *args], check=True, capture_output=True, text=True).stdout


def snapshot(commit: str, root: Path) -> Path:
    """The commit's code as an importable tree: root/<commit>/entrain/{walkers,...} and benchmarks/."""
    dest = root / commit
    if (dest / "ready").exists():
        return dest
    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile(suffix=".tar") as tar:
        subprocess.run(["git", "-C", str(REPO), "archive", "-o", tar.name, commit, "entrain", *PACKAGES, "benchmarks"],
                       check=True)
        with tarfile.open(tar.name) as t:
            t.extractall(dest, filter="data")
    for p in PACKAGES:  # the package-dir mapping of pyproject.toml, as a plain tree
        (dest / p).rename(dest / "entrain" / p)
    keep_compiled(dest, root)
    (dest / "ready").touch()
    return dest


def keep_compiled(dest: Path, root: Path) -> None:
    """Spare a new snapshot numba's compile (minutes on this machine): every file's mtime is
    made a function of its content, and the numba caches of the latest snapshot are copied in,
    so the entries of unchanged files load (numba checks a file's mtime and size; entrain's
    jitcache drops the entries whose dependencies' contents changed)."""
    for f in dest.rglob("*.py"):
        stamp = 1_000_000_000 + int(hashlib.sha256(f.read_bytes()).hexdigest()[:7], 16)
        os.utime(f, (stamp, stamp))
    older = sorted((p for p in root.iterdir() if p != dest and (p / "ready").exists()),
                   key=lambda p: (p / "ready").stat().st_mtime)
    if not older:
        return
    for cache in older[-1].rglob("__pycache__"):
        target = dest / cache.relative_to(older[-1])
        if target.parent.is_dir():
            shutil.copytree(cache, target, dirs_exist_ok=True)


def jobs(commit: str) -> list[tuple[str, str, int, int]]:
    """(task, path, seed, steps) per line of the commit's benchmarks/ppo_queue.txt, in order."""
    out = []
    for line in git("show", f"{commit}:benchmarks/ppo_queue.txt").splitlines():
        line = line.split("#")[0].split()
        if line:
            task, path, seed, steps = line
            out.append((task, path, int(seed), int(steps)))
    return out


def name(task: str, path: str, seed: int, steps: int) -> str:
    return f"{task}__{path}__seed{seed}__{steps}"  # bench_ppo.result_name without the suffix


def next_job(commit: str, results: Path):
    for job in jobs(commit):
        n = name(*job)
        if not (results / f"{n}.json").exists() and not (results / f"{n}.failed.json").exists():
            return job
    return None


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--results", type=Path, default=RESULTS)
    ap.add_argument("--snapshots", type=Path, default=Path(tempfile.gettempdir()) / "entrain_ppo_snapshots")
    ap.add_argument("--pairs", type=int, default=16)
    args = ap.parse_args()
    logs = args.results / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
           "NUMBA_NUM_THREADS": "1"}
    while True:
        commit = git("rev-parse", "HEAD").strip()
        job = next_job(commit, args.results)
        if job is None:
            print("queue done", flush=True)
            return
        task, path, seed, steps = job
        snap = snapshot(commit, args.snapshots)
        n = name(*job)
        print(f"{n} at {commit[:10]}", flush=True)
        with open(logs / f"{n}.log", "w") as log:
            rc = subprocess.run(["nice", "-n", "5", sys.executable, str(snap / "benchmarks" / "bench_ppo.py"),
                                 "--task", task, "--path", path, "--seeds", str(seed), "--steps", str(steps),
                                 "--pairs", str(args.pairs), "--out-dir", str(args.results), "--commit", commit],
                                env={**env, "PYTHONPATH": str(snap)}, cwd=str(snap), stdout=log, stderr=subprocess.STDOUT).returncode
        if rc != 0:
            tail = (logs / f"{n}.log").read_text()[-4000:]
            (args.results / f"{n}.failed.json").write_text(json.dumps({"job": job, "commit": commit, "rc": rc,
                                                                        "log_tail": tail}, indent=1))
            print(f"{n} failed (rc {rc}), see {logs / (n + '.log')}", flush=True)


if __name__ == "__main__":
    main()
