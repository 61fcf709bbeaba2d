"""Stable-Baselines3 PPO on a task of the suite, one run per seed, each written to its own JSON
file as soon as it finishes (so that a long queue's partial results survive). Two paths to SB3:

- ``adapter``: ``entrain.coupling.sb3.sb3_vec_env(tasks.vector_env(task, pairs))`` — every
  agent slot an SB3 environment, all pairs stepped by one kernel call;
- ``supersuit``: PettingZoo's SB3 tutorial, ``pettingzoo_env_to_vec_env_v1`` +
  ``concat_vec_envs_v1(..., base_class="stable_baselines3")`` over the task's parallel env
  (SuperSuit's ``ConcatVecEnv`` has no ``seed``, so the run seeds torch/numpy itself and the
  copies through one seeded ``reset``; later resets go on from the seeded generators).

Both end in a VecMonitor, with one policy shared by every agent slot. A run's JSON holds the
learning curve (mean return per agent of the episodes finished in each rollout, from
VecMonitor), the time split of training (env time in the rollouts' steps, the rest of the
rollouts: the policy's forward passes and the buffer, the gradient updates; the first reset,
which loads or compiles the kernels, apart), the episodes ended by the time limit and by
falls as SB3 saw them (``TimeLimit.truncated``), and after training the task's own evaluation on
8 fresh episodes (seeds 1000-1007, deterministic actions, the same for both paths): success
rate, falls, return per agent, reward terms, mean abs. relative phase; with the wall times.

    pip install 'entrain-walkers[rl]'
    python benchmarks/bench_ppo.py --task sync_no_builtin --path adapter --seeds 0 1 2 --steps 1000000
    python benchmarks/ppo_report.py          # the docs' table and figures from the JSON files

PPO's settings are SB3's defaults except n_steps = 256 per slot (8,192 agent steps per update at
16 pairs) and batch_size = 1024; torch on CPU with one thread. ``benchmarks/ppo_queue.py`` runs
a queue of these, one at a time.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from common import episode_verdict, vector_episodes
from entrain.coupling import sb3, tasks

EVAL_SEED = 1000
EVAL_EPISODES = 8
PATHS = ("adapter", "supersuit")
N_STEPS = 256
BATCH_SIZE = 1024
RESULTS = Path(__file__).parent / "results" / "ppo"


def result_name(task: str, path: str, seed: int, steps: int) -> str:
    """The JSON file name of one run (the queue and the report find runs by it)."""
    return f"{task}__{path}__seed{seed}__{steps}.json"


def evaluate(model, task: str) -> dict:
    """The task's verdict on EVAL_EPISODES fresh episodes (one pair each), deterministic actions."""
    verdicts = []

    def judge(episode, runs, terrain, signals):
        v = episode_verdict(task, runs)
        verdicts.append((v["success"], v["fell"], v["phase"]))

    venv = tasks.vector_env(task, EVAL_EPISODES, recorder=judge)
    obs, _ = venv.reset(seed=EVAL_SEED)
    ret, terms = vector_episodes(venv, obs, lambda o: model.predict(o, deterministic=True)[0].astype(np.float32))
    v = verdicts[:EVAL_EPISODES]
    return {"success": float(np.mean([x[0] for x in v])), "falls": int(sum(x[1] for x in v)),
            "return": float(ret.mean()), "terms": {k: float(t.mean()) for k, t in terms.items()},
            "phase": float(np.nanmean([x[2] for x in v])), "episodes": len(v)}


def make_venv(task: str, path: str, pairs: int, seed: int):
    """The task's training VecEnv on ``path`` (before SB3's VecMonitor)."""
    if path == "adapter":
        return sb3.sb3_vec_env(tasks.vector_env(task, pairs))
    import supersuit as ss

    venv = ss.concat_vec_envs_v1(ss.pettingzoo_env_to_vec_env_v1(tasks.parallel_env(task)), pairs, num_cpus=0,
                                 base_class="stable_baselines3")
    venv.venv.reset(seed=seed)  # ConcatVecEnv: copy i seeded seed + i; SB3's later unseeded resets go on from there
    return venv


def train(task: str, path: str, steps: int, seed: int, pairs: int):
    """(model, curve, timing) of one PPO run."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.utils import set_random_seed
    from stable_baselines3.common.vec_env import VecEnvWrapper, VecMonitor

    torch.set_num_threads(1)
    curve = []
    clock = {"env": 0.0, "reset": 0.0, "rollouts": 0.0, "truncated": 0, "terminated": 0}

    class Timed(VecEnvWrapper):
        """Times the env's steps (SB3's one reset, at the start of learn, apart: it loads or
        compiles the kernels) and counts how SB3 sees the episodes end."""

        def reset(self):
            t = time.perf_counter()
            obs = self.venv.reset()
            clock["reset"] += time.perf_counter() - t
            return obs

        def step_async(self, actions):
            t = time.perf_counter()
            self.venv.step_async(actions)
            clock["env"] += time.perf_counter() - t

        def step_wait(self):
            t = time.perf_counter()
            obs, rew, done, infos = self.venv.step_wait()
            clock["env"] += time.perf_counter() - t
            for i in np.flatnonzero(done):
                clock["truncated" if infos[i].get("TimeLimit.truncated") else "terminated"] += 1
            return obs, rew, done, infos

    class Curve(BaseCallback):
        def _on_rollout_start(self):
            self._t = time.perf_counter()

        def _on_rollout_end(self):
            clock["rollouts"] += time.perf_counter() - self._t
            eps = list(self.model.ep_info_buffer)
            if eps:
                curve.append((self.num_timesteps, float(np.mean([e["r"] for e in eps]))))

        def _on_step(self):
            return True

    set_random_seed(seed)  # torch, numpy, random (what PPO(seed=) does, without VecEnv.seed on SuperSuit's path)
    venv = VecMonitor(Timed(make_venv(task, path, pairs, seed)))
    if path == "adapter":
        venv.seed(seed)
    model = PPO("MlpPolicy", venv, n_steps=N_STEPS, batch_size=BATCH_SIZE, device="cpu", verbose=0)
    model.action_space.seed(seed)
    t0 = time.perf_counter()
    model.learn(steps, callback=Curve())
    wall = time.perf_counter() - t0
    n = model.num_timesteps
    timing = {"train_wall_s": wall, "agent_steps": n, "env_us_per_agent_step": 1e6 * clock["env"] / n,
              "policy_us_per_agent_step": 1e6 * (clock["rollouts"] - clock["env"]) / n,
              "update_us_per_agent_step": 1e6 * (wall - clock["rollouts"] - clock["reset"]) / n,
              "first_reset_s": clock["reset"],
              "episodes_truncated": clock["truncated"], "episodes_terminated": clock["terminated"]}
    return model, curve, timing


def run(task: str, path: str, seed: int, steps: int, pairs: int, out_dir: Path, commit: str | None) -> dict:
    """Train, evaluate and write one run's JSON; returns it."""
    import stable_baselines3
    import torch

    started = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    model, curve, timing = train(task, path, steps, seed, pairs)
    t = time.perf_counter()
    ev = evaluate(model, task)
    out = {"task": task, "path": path, "seed": seed, "budget": steps, "pairs": pairs, "n_steps": N_STEPS,
           "batch_size": BATCH_SIZE, "eval_episodes": EVAL_EPISODES, "eval_seed": EVAL_SEED,
           **ev, **timing, "eval_wall_s": time.perf_counter() - t, "curve": curve, "started_utc": started,
           "finished_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "commit": commit,
           "load_avg_at_end": os.getloadavg(), "cpus": os.cpu_count(), "python": platform.python_version(),
           "torch": torch.__version__, "sb3": stable_baselines3.__version__, "torch_threads": torch.get_num_threads()}
    if path == "supersuit":
        import supersuit

        out["supersuit"] = supersuit.__version__ if hasattr(supersuit, "__version__") else "?"
    out_dir.mkdir(parents=True, exist_ok=True)
    dest = out_dir / result_name(task, path, seed, steps)
    tmp = dest.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(out, indent=1))
    tmp.replace(dest)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--task", default="sync_no_builtin", choices=list(tasks.TASKS))
    ap.add_argument("--path", default="adapter", choices=PATHS)
    ap.add_argument("--steps", type=int, default=1_000_000, help="agent steps per seed")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--pairs", type=int, default=16)
    ap.add_argument("--out-dir", type=Path, default=RESULTS)
    ap.add_argument("--commit", default=None, help="the code's commit, recorded in the JSON")
    args = ap.parse_args()
    for seed in args.seeds:
        r = run(args.task, args.path, seed, args.steps, args.pairs, args.out_dir, args.commit)
        print(f"{r['task']} {r['path']} seed {seed} {r['budget']:,}: success {r['success']:.0%}, falls {r['falls']}, "
              f"return {r['return']:.1f}, phase {r['phase']:.0f} deg, train {r['train_wall_s']:.0f} s", flush=True)


if __name__ == "__main__":
    main()
