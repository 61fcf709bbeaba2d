"""``num_pairs`` independent copies of the two-walker environment stepped in one call, as a
gymnasium ``VectorEnv`` over agent slots — what MARL training code gets from SuperSuit's
``pettingzoo_env_to_vec_env_v1`` + ``concat_vec_envs_v1`` on ``parallel_env()``:

    from entrain.coupling.vector_env import PairsVectorEnv
    venv = PairsVectorEnv(num_pairs=16)                  # 32 agent slots
    obs, infos = venv.reset(seed=0)                        # (32, 33) float32
    obs, rew, term, trunc, infos = venv.step(venv.action_space.sample())   # actions (32, 4)

Slot 2p + i is agent ``walker_i`` of pair p. Each pair is an ``EntrainEnv`` (its seeding,
randomisation, rewards and observations, so a pair behaves exactly like the single env: pair p
after ``reset(seed=s)`` is ``parallel_env().reset(seed=s + p)``); the physics of all pairs is
advanced by one batch-engine call per step (``system.run_together``). Autoreset (gymnasium's
same-step mode, as SuperSuit): when a pair's episode ends, its slots return the first
observation of the next episode and ``infos["final_obs"]`` / ``infos["final_info"]`` (masked
by ``infos["_final_obs"]``) hold the last ones. An agent that is out while its pair runs on
(``terminate_on_fall="agent"``) gets zero observations and rewards.

Speed: one kernel call per step for all pairs, and observations, rewards and ends computed for
all pairs at once (the single env's code, over arrays). The pairs' blocks of 16 walkers run
one after the other; ``threads=True`` spreads them over numba's threads (faster on idle cores,
much slower on busy ones: see docs/performance.md).
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .env import N_OBS, EntrainEnv, _Episodes, _infos, _step
from .system import CoupledBatch


class PairsVectorEnv(VectorEnv):
    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_pairs: int = 1, threads: bool = False, **env_kwargs):
        if isinstance(num_pairs, bool) or not (isinstance(num_pairs, int) and num_pairs >= 1):
            raise ValueError(f"num_pairs must be an integer >= 1, got {num_pairs!r}")
        if env_kwargs.get("n_walkers", 2) != 2:
            raise ValueError("the vector environment holds pairs: n_walkers must be 2")
        self.envs = [EntrainEnv(n_walkers=2, **env_kwargs) for _ in range(num_pairs)]
        self._eps = _Episodes.new(num_pairs, 2)  # every pair's episode, a row each
        for p, env in enumerate(self.envs):
            env._eps, env._row = self._eps, p
        self._batch: CoupledBatch | None = None  # all pairs' walkers: one batch, pairs replaced at their resets
        self.threads = bool(threads)
        self.num_pairs = num_pairs
        self.num_envs = 2 * num_pairs
        e = self.envs[0]
        self.agents_per_pair = e.possible_agents
        self.single_observation_space = e.observation_space(e.possible_agents[0])
        self.single_action_space = e.action_space(e.possible_agents[0])
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def _reset_pair(self, p: int, seed=None, options=None) -> np.ndarray:
        """Pair p's next episode; its first observations (2, N_OBS)."""
        env = self.envs[p]
        o, _ = env.reset(seed=seed, options=options)
        if self._batch is not None:
            self._batch.replace(p, env.system)
        return np.stack([o[a] for a in self.agents_per_pair])

    def reset(self, *, seed=None, options=None):
        self._batch = None
        obs = np.concatenate([self._reset_pair(p, None if seed is None else seed + p, options)
                              for p in range(self.num_pairs)])
        self._batch = CoupledBatch([env.system for env in self.envs], threads=self.threads)
        return obs, {}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float32)
        if actions.shape != (self.num_envs,) + self.single_action_space.shape:
            raise ValueError(f"actions must have shape {(self.num_envs,) + self.single_action_space.shape}, "
                             f"got {actions.shape}")
        if self._batch is None:
            raise RuntimeError("step() called before reset()")
        if not np.isfinite(actions).all():
            slot = int(np.flatnonzero(~np.isfinite(actions).all(axis=1))[0])
            raise ValueError(f"actions of slot {slot} must be finite, got {actions[slot].tolist()}")
        P = self.num_pairs
        alive = self._eps.alive.copy()
        obs, r, term, trunc, T, status = _step(self.envs[0], self._batch, self._eps,
                                               actions.astype(float).reshape(P, 2, 4))
        # slots of agents already out: zero observations and rewards, terminated
        obs[~alive] = 0.0
        rewards = np.where(alive, r, 0.0).ravel()
        terms = np.where(alive, term, True).ravel()
        truncs = np.where(alive, trunc, False).ravel()
        obs = obs.reshape(self.num_envs, N_OBS)
        self._eps.alive &= ~(term | trunc)
        done = np.zeros(self.num_envs, dtype=bool)
        final_obs = np.full(self.num_envs, None, dtype=object)
        final_info = np.full(self.num_envs, None, dtype=object)
        for p in np.flatnonzero((alive != self._eps.alive).any(axis=1)):  # pairs with an agent just out
            env = self.envs[p]
            env.agents = [a for a, live in zip(self.agents_per_pair, self._eps.alive[p]) if live]
            if env.agents:
                continue
            env._write_recording()  # the pair's episode is over: autoreset
            s = slice(2 * p, 2 * p + 2)
            done[s] = True
            info = _infos(env.system.walkers, T[p], status[p])
            for i in range(2):
                final_obs[2 * p + i] = obs[2 * p + i].copy()
                final_info[2 * p + i] = info[i] if alive[p, i] else {}
            obs[s] = self._reset_pair(p)
        infos = {"final_obs": final_obs, "_final_obs": done, "final_info": final_info, "_final_info": done} \
            if done.any() else {}
        return obs, rewards, terms, truncs, infos

    def close(self, **kwargs):
        for env in self.envs:
            env.close()
