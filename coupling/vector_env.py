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
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .env import EntrainEnv, N_OBS
from .system import run_together


class PairsVectorEnv(VectorEnv):
    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_pairs: int = 1, **env_kwargs):
        if not (isinstance(num_pairs, int) and num_pairs >= 1):
            raise ValueError(f"num_pairs must be an integer >= 1, got {num_pairs!r}")
        if env_kwargs.get("n_walkers", 2) != 2:
            raise ValueError("the vector environment holds pairs: n_walkers must be 2")
        self.envs = [EntrainEnv(n_walkers=2, **env_kwargs) for _ in range(num_pairs)]
        self.num_pairs = num_pairs
        self.num_envs = 2 * num_pairs
        e = self.envs[0]
        self.agents_per_pair = e.possible_agents
        self.single_observation_space = e.observation_space(e.possible_agents[0])
        self.single_action_space = e.action_space(e.possible_agents[0])
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def _slots(self, p, per_agent: dict, fill):
        return [per_agent.get(a, fill) for a in self.agents_per_pair]

    def reset(self, *, seed=None, options=None):
        obs = np.zeros((self.num_envs, N_OBS), dtype=np.float32)
        for p, env in enumerate(self.envs):
            o, _ = env.reset(seed=None if seed is None else seed + p, options=options)
            obs[2 * p:2 * p + 2] = self._slots(p, o, np.zeros(N_OBS, dtype=np.float32))
        return obs, {}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float32)
        if actions.shape != (self.num_envs,) + self.single_action_space.shape:
            raise ValueError(f"actions must have shape {(self.num_envs,) + self.single_action_space.shape}, "
                             f"got {actions.shape}")
        prepared = []
        for p, env in enumerate(self.envs):
            acts = {a: actions[2 * p + i] for i, a in enumerate(self.agents_per_pair) if a in env.agents}
            prepared.append(env._prepare(acts))
        run_together([env.system for env in self.envs], self.envs[0].control_period)
        obs = np.zeros((self.num_envs, N_OBS), dtype=np.float32)
        rewards = np.zeros(self.num_envs)
        terms = np.ones(self.num_envs, dtype=bool)
        truncs = np.zeros(self.num_envs, dtype=bool)
        final_obs = np.full(self.num_envs, None, dtype=object)
        final_info = np.full(self.num_envs, None, dtype=object)
        done = np.zeros(self.num_envs, dtype=bool)
        zeros = np.zeros(N_OBS, dtype=np.float32)
        for p, (env, prep) in enumerate(zip(self.envs, prepared)):
            o, r, te, tr, inf = env._outcome(*prep)
            s = slice(2 * p, 2 * p + 2)
            obs[s] = self._slots(p, o, zeros)
            rewards[s] = self._slots(p, r, 0.0)
            terms[s] = self._slots(p, te, True)
            truncs[s] = self._slots(p, tr, False)
            if not env.agents:  # the pair's episode is over: autoreset
                done[s] = True
                for i, a in enumerate(self.agents_per_pair):
                    final_obs[2 * p + i], final_info[2 * p + i] = obs[2 * p + i].copy(), inf.get(a, {})
                o, _ = env.reset()
                obs[s] = self._slots(p, o, zeros)
        infos = {"final_obs": final_obs, "_final_obs": done, "final_info": final_info, "_final_info": done} \
            if done.any() else {}
        return obs, rewards, terms, truncs, infos

    def close(self, **kwargs):
        for env in self.envs:
            env.close()
