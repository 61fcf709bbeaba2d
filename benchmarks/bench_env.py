"""Environment throughput in one run: entrain's two-walker PettingZoo env (coupling on and
off), the vector environment at 1, 16 and 64 pairs bare, through the SB3 adapter
(``coupling.sb3``) and through SuperSuit's path (``pettingzoo_env_to_vec_env_v1`` +
``concat_vec_envs_v1`` over the parallel env, needs the extra ``rl``), and PettingZoo's
multiwalker_v10 (two walkers, Box2D) on the same machine. One env step = all agents of one pair; a vector step of
P pairs counts P. Random actions in [-0.3, 0.3]; medians of --repeats.

    python benchmarks/bench_env.py [--steps 3000] [--repeats 3]

multiwalker needs ``pip install 'pettingzoo[sisl]'`` (extra ``bench``). Last, a training
rollout's split of time per env step between the env and a policy (a numpy MLP of SB3's
default MlpPolicy shape, 64-64) on the single env and on PairsVectorEnv at 16 pairs. Threads: numba's
default (all cores), or NUMBA_NUM_THREADS=n in the environment.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

PAIRS = (1, 16, 64)


def parallel_rate(make, steps: int, repeats: int) -> float:
    """Env steps per second of a PettingZoo Parallel env (reset when an episode ends)."""
    rates = []
    for r in range(repeats):
        env = make()
        env.reset(seed=r)
        rng = np.random.default_rng(r)
        t = time.perf_counter()
        for _ in range(steps):
            if not env.agents:
                env.reset()
            env.step({a: rng.uniform(-0.3, 0.3, env.action_space(a).shape).astype(np.float32) for a in env.agents})
        rates.append(steps / (time.perf_counter() - t))
    return statistics.median(rates)


def vector_rate(pairs: int, steps: int, repeats: int, threads: bool = False) -> float:
    """Env steps per second of ``PairsVectorEnv(pairs, threads)`` (autoreset inside): steps //
    pairs vector steps (at least 20), each counting ``pairs`` env steps."""
    from entrain.coupling.vector_env import PairsVectorEnv

    rates = []
    for r in range(repeats):
        venv = PairsVectorEnv(pairs, **({'threads': True} if threads else {}))
        venv.reset(seed=r)
        rng = np.random.default_rng(r)
        n = max(20, steps // pairs)
        shape = venv.action_space.shape
        t = time.perf_counter()
        for _ in range(n):
            venv.step(rng.uniform(-0.3, 0.3, shape).astype(np.float32))
        rates.append(n * pairs / (time.perf_counter() - t))
    return statistics.median(rates)


def _random_action_rate(make, pairs: int, steps: int, repeats: int) -> float:
    """Pair-steps per second of the SB3-style vector env ``make(r)`` (made and reset for round r)
    under random actions in [-0.3, 0.3], the median of ``repeats`` rounds."""
    rates = []
    for r in range(repeats):
        venv = make(r)
        rng = np.random.default_rng(r)
        n = max(20, steps // pairs)
        t = time.perf_counter()
        for _ in range(n):
            venv.step(rng.uniform(-0.3, 0.3, (2 * pairs, 4)).astype(np.float32))
        rates.append(n * pairs / (time.perf_counter() - t))
    return statistics.median(rates)


def adapter_rate(pairs: int, steps: int, repeats: int) -> float:
    """Env steps per second of ``sb3.PairsSB3(PairsVectorEnv(pairs))`` (SB3's VecEnv contract,
    without SB3 itself): the path ``bench_ppo.py --path adapter`` trains on."""
    from entrain.coupling.sb3 import PairsSB3
    from entrain.coupling.vector_env import PairsVectorEnv

    def make(r):
        venv = PairsSB3(PairsVectorEnv(pairs))
        venv.seed(r)
        venv.reset()
        return venv

    return _random_action_rate(make, pairs, steps, repeats)


def supersuit_rate(pairs: int, steps: int, repeats: int) -> float:
    """Env steps per second of SuperSuit's vector env of ``pairs`` copies of the parallel env
    (its SB3 base class, the path ``bench_ppo.py --path supersuit`` trains on)."""
    import supersuit as ss

    from entrain.coupling.env import parallel_env

    def make(r):
        venv = ss.concat_vec_envs_v1(ss.pettingzoo_env_to_vec_env_v1(parallel_env()), pairs, num_cpus=0,
                                     base_class="stable_baselines3")
        venv.venv.reset(seed=r)
        return venv

    return _random_action_rate(make, pairs, steps, repeats)


def mlp_policy(rng, sizes=(33, 64, 64, 4)):
    """A numpy MLP with tanh layers, SB3's default MlpPolicy shape (64, 64): a policy's cost per
    forward pass without a learning library."""
    layers = [(rng.standard_normal((a, b)) / np.sqrt(a), np.zeros(b)) for a, b in zip(sizes[:-1], sizes[1:])]

    def act(obs):
        x = obs
        for k, (w, b) in enumerate(layers):
            x = x @ w + b
            x = np.tanh(x) if k < len(layers) - 1 else x
        return np.clip(x, -2.0, 2.0).astype(np.float32)
    return act


def training_split(steps: int) -> list[tuple[str, float, float]]:
    """(path, env µs per env step, policy µs per env step) of a training loop's rollout with
    ``mlp_policy``: the single env (Parallel API, one pair per step) and PairsVectorEnv at 16
    pairs (one vector step = 16 env steps)."""
    from entrain.coupling.env import parallel_env
    from entrain.coupling.vector_env import PairsVectorEnv

    rng = np.random.default_rng(0)
    policy = mlp_policy(rng)
    out = []
    env = parallel_env()
    obs, _ = env.reset(seed=0)
    t_env = t_pol = 0.0
    for _ in range(steps):
        if not env.agents:
            obs, _ = env.reset()
        t0 = time.perf_counter()
        act = policy(np.stack([obs[a] for a in env.agents]))
        t1 = time.perf_counter()
        obs = env.step(dict(zip(env.agents, act)))[0]
        t_pol, t_env = t_pol + t1 - t0, t_env + time.perf_counter() - t1
    out.append(("single env (Parallel API), 1 pair", 1e6 * t_env / steps, 1e6 * t_pol / steps))
    venv = PairsVectorEnv(16)
    obs, _ = venv.reset(seed=0)
    n = max(20, steps // 16)
    t_env = t_pol = 0.0
    for _ in range(n):
        t0 = time.perf_counter()
        act = policy(obs)
        t1 = time.perf_counter()
        obs = venv.step(act)[0]
        t_pol, t_env = t_pol + t1 - t0, t_env + time.perf_counter() - t1
    out.append(("PairsVectorEnv, 16 pairs", 1e6 * t_env / (16 * n), 1e6 * t_pol / (16 * n)))
    return out


def env_rows(steps: int, repeats: int) -> list[tuple[str, float]]:
    """(name, env steps per s) of every environment measured here, warmed up first."""
    from entrain.coupling.env import parallel_env

    parallel_rate(parallel_env, 20, 1)
    for p in PAIRS:
        vector_rate(p, 20 * p, 1)
    rows = [("entrain two_walkers-v0, coupling on (10 ms control period)", parallel_rate(parallel_env, steps, repeats)),
            ("entrain two_walkers-v0, coupling off",
             parallel_rate(lambda: parallel_env(coupling="off"), steps, repeats))]
    rows += [(f"entrain PairsVectorEnv, {p} pair{'s' if p > 1 else ''}", vector_rate(p, steps, repeats)) for p in PAIRS]
    rows += [(f"entrain SB3 adapter (sb3.PairsSB3), {p} pair{'s' if p > 1 else ''}", adapter_rate(p, steps, repeats))
             for p in PAIRS]
    try:
        import supersuit  # noqa: F401
    except ImportError as e:
        rows.append((f"SuperSuit path unavailable ({e}): pip install 'entrain-walkers[rl]'", float("nan")))
    else:
        rows += [(f"SuperSuit concat_vec_envs_v1, {p} cop{'ies' if p > 1 else 'y'}", supersuit_rate(p, steps, repeats))
                 for p in PAIRS]
    for p in PAIRS[1:]:
        try:
            rows.append((f"entrain PairsVectorEnv, {p} pairs, threads=True", vector_rate(p, steps, repeats, True)))
        except TypeError:  # an older revision (benchmarked side by side) without the option
            rows.append((f"entrain PairsVectorEnv, {p} pairs, threads=True (not in this revision)", float("nan")))
    try:  # multiwalker_v9 is deprecated: importing it raises, which once skipped it silently
        from pettingzoo.sisl import multiwalker_v10
    except ImportError as e:
        rows.append((f"pettingzoo multiwalker_v10 unavailable ({e}): pip install 'pettingzoo[sisl]'", float("nan")))
    else:
        parallel_rate(lambda: multiwalker_v10.parallel_env(n_walkers=2), 20, 1)
        rows.append(("pettingzoo multiwalker_v10, n_walkers=2",
                     parallel_rate(lambda: multiwalker_v10.parallel_env(n_walkers=2), steps, repeats)))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    import numba

    rows = env_rows(args.steps, args.repeats)
    print(f"environments — env steps per s (one step = all agents of one pair), random actions, "
          f"{numba.get_num_threads()} threads, median of {args.repeats}")
    for name, rate in rows:
        print(f"  {name:<62} {rate:8.0f}")
    mw = rows[-1][1]  # (nan when multiwalker is not installed)
    if mw == mw:
        print(f"  {'ratio entrain single env (coupling on) / multiwalker':<62} {rows[0][1] / mw:8.2f}x")
    print("training rollout with a numpy MLP policy (33-64-64-4, tanh) — µs per env step (one pair)")
    for name, env_us, pol_us in training_split(args.steps):
        print(f"  {name:<40} env {env_us:8.1f}   policy {pol_us:8.1f}")


if __name__ == "__main__":
    main()
