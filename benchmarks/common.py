"""What the benchmark scripts share: median wall time of a call, the printed table, a vector
env's episode loop and a task's verdict on an episode."""

from __future__ import annotations

import statistics
import time

import numpy as np


def median_seconds(fn, repeats: int) -> float:
    """Median wall-clock seconds of ``repeats`` calls of fn (machines here are noisy)."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def print_table(title: str, rows, value_width: int = 12) -> None:
    """A title line, then one '  name  value' line per (name, value) row."""
    width = max(len(r[0]) for r in rows)
    print(title)
    for name, value in rows:
        print(f"  {name:<{width}}  {value:>{value_width}}")


def vector_episodes(venv, first_obs, policy):
    """Run every slot of a vector env through one episode with ``policy(obs) -> actions``:
    (return per slot, {reward term: sum per slot}) from the ``reward/<term>`` infos."""
    obs = first_obs
    done = np.zeros(venv.num_envs, dtype=bool)
    ret = np.zeros(venv.num_envs)
    terms: dict[str, np.ndarray] = {}
    while not done.all():
        obs, rew, term, trunc, infos = venv.step(policy(obs))
        live = ~done
        ret[live] += rew[live]
        for k, v in infos.items():
            if k.startswith("reward/"):
                terms.setdefault(k[7:], np.zeros(venv.num_envs))[live] += v[live]
        done |= term | trunc
    return ret, terms


def episode_verdict(task_name: str, runs) -> dict:
    """A task's verdict on one episode, runs = [(agent, Trajectory)] of its two walkers (what an
    env's recorder gets; entrain's own
    analysis over the second half: ``sync.pair_sync``, or on a floor task each walker's
    ``floor.walker_floor_sync`` with the task's floor): success, fell, |relative phase| of the pair."""
    from entrain.analysis import floor as floor_sync
    from entrain.analysis import sync
    from entrain.coupling import tasks

    (_, a), (_, b) = runs
    s = sync.pair_sync(a, b)
    block = s
    if tasks.task(task_name).judged_on == "floor":
        motion = tasks.task(task_name).options["floor"].motion
        t_end = float(min(a.t[-1], b.t[-1]))
        block = {agent: floor_sync.walker_floor_sync(tr, 0.5 * t_end, t_end, frequency=motion.frequency,
                                                     phase=motion.phase) for agent, tr in runs}
    fell = a.status != "ok" or b.status != "ok"
    return {"success": tasks.success(task_name, block, fell), "fell": fell, "phase": abs(s.relative_phase_deg),
            "sync": s, "block": block}
