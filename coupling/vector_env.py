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
advanced by one batch-engine call per step (``system.run_together``). Every step's
``infos["reward/<term>"]`` hold the weighted reward terms per slot (masked by
``infos["_reward/<term>"]``: the slots whose agent was in). Autoreset (gymnasium's same-step
mode, as SuperSuit): when a pair's episode ends, its slots return the first observation of the
next episode and ``infos["final_obs"]`` / ``infos["final_info"]`` (masked by
``infos["_final_obs"]``) hold the last ones.

An agent that falls while its partner walks on (``terminate_on_fall="agent"``) follows
SuperSuit's black-death convention: on the step it falls its slot reports the real
observation and reward (the fall penalty) and ``terminated=False``; from then on zero
observations and rewards, still not done; when the pair's episode ends, every slot of the pair
is done at once, ``terminated`` for an agent that fell and ``truncated`` for one still walking
at ``max_cycles`` (its ``final_info`` is that of its fall). So every slot sees one episode per
pair episode (a VecMonitor counts episodes right) and the terminal flag marks a real end.

Speed: one kernel call per step for all pairs, and observations, rewards and ends computed for
all pairs at once (the single env's code, over arrays). The pairs' blocks of 16 walkers run
one after the other; ``threads=True`` spreads them over numba's threads (faster on idle cores,
much slower on busy ones: see docs/performance.md).
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from entrain.walkers.fields import ParameterError

from .env import MAX_PAIRS, EntrainEnv, check_option, checked_seed, warm_up
from .env_core import N_ACT, N_OBS, Episodes, step_copies, walker_infos
from .system import CoupledBatch


class PairBatches:
    """Pairs on moving floors as what a step reads of one ``CoupledBatch`` (``run``, and
    ``batch``'s states, contacts, clocks, statuses, events), each pair its own batch: the walkers
    on a floor share one clock, and pairs start their episodes at different times. One kernel
    call per pair per step (a single batch of all pairs is one call)."""

    def __init__(self, envs):
        self.envs = envs
        self.systems = [env.system for env in envs]
        self.batches = [env.own_batch(s) for env, s in zip(envs, self.systems)]
        self.batch = self

    def replace(self, p: int, system) -> None:
        """Put pair p's new ``system`` (its next episode) in its place, with a batch of its own."""
        self.systems[p] = system
        self.batches[p] = self.envs[p].own_batch(system)

    def run(self, duration: float) -> None:
        """Advance every pair's batch by ``duration`` s, one after the other."""
        for b in self.batches:
            b.run(duration)

    def _joined(self, method: str) -> np.ndarray:
        return np.concatenate([getattr(b.batch, method)() for b in self.batches])

    def states(self):
        """(walkers, NSTATE): every walker's state now, pairs in order."""
        return self._joined("states")

    def contacts(self):
        """(walkers, 2): every walker's contact flags now (1.0: foot on the floor), pairs in order."""
        return self._joined("contacts")

    def times(self):
        """(walkers,): every walker's clock (s), pairs in order."""
        return self._joined("times")

    def statuses(self):
        """Every walker's status in its batch, pairs in order."""
        return self._joined("statuses")

    def event_count(self):
        """Every walker's number of events so far, pairs in order."""
        return self._joined("event_count")

    def events_since(self, k: int, n: int):
        """Walker k's events (k = 2 pair + agent) from its n-th on, from its pair's batch."""
        p, i = divmod(k, 2)
        return self.batches[p].batch.events_since(i, n)

    def sync(self) -> None:
        """Copy every pair's batch out to its walkers and coupling signals."""
        for b in self.batches:
            b.sync()


class PairsVectorEnv(VectorEnv):
    """``num_pairs`` two-walker environments (any ``EntrainEnv`` option, ``env.OPTIONS``, applies
    to every pair) as one gymnasium VectorEnv of 2 * num_pairs agent slots (module docstring:
    slots, seeding, autoreset, black death). ``num_pairs`` <= ``env.MAX_PAIRS``."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_pairs: int = 1, threads: bool = False, **env_kwargs):
        check_option("num_pairs", num_pairs, int, ge=1, le=MAX_PAIRS, hint="MAX_PAIRS")
        check_option("threads", threads, bool)
        if env_kwargs.get("n_walkers", 2) != 2:
            raise ParameterError("the vector environment holds pairs: n_walkers must be 2")
        env_kwargs.pop("n_walkers", None)
        first = EntrainEnv(n_walkers=2, **env_kwargs)  # checks the options once, before the other pairs are built
        self.envs = [first] + [EntrainEnv(n_walkers=2, **env_kwargs) for _ in range(num_pairs - 1)]
        self._eps = Episodes.new(num_pairs, 2)  # every pair's episode, a row each
        for p, env in enumerate(self.envs):
            env.share_episodes(self._eps, p)
        self._batch: CoupledBatch | None = None  # all pairs' walkers: one batch, pairs replaced at their resets
        self._fell = np.zeros((num_pairs, 2), dtype=bool)  # agents terminated while their pair goes on
        self._fall_info = [[{}, {}] for _ in range(num_pairs)]
        self.threads = bool(threads)
        self.num_pairs = num_pairs
        self.num_envs = 2 * num_pairs
        e = self.envs[0]
        self.agents_per_pair = e.possible_agents
        self.single_observation_space = e.observation_space(e.possible_agents[0])
        self.single_action_space = e.action_space(e.possible_agents[0])
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def __getstate__(self):
        if self._batch is not None:
            self._batch.sync()
        return self.__dict__.copy()

    def __setstate__(self, state):
        """(A copy: its pairs' walkers left the copied batch, see ``EntrainEnv.__setstate__``;
        they get a batch of their own again.)"""
        self.__dict__.update(state)
        if self._batch is not None:
            self._batch = self._new_batch()

    def _new_batch(self):
        """All pairs' walkers as one batch; each pair its own on a moving floor (``PairBatches``)."""
        if self.envs[0].floor is not None:
            return PairBatches(self.envs)
        return CoupledBatch([env.system for env in self.envs], threads=self.threads)

    def _reset_pair(self, p: int, seed=None, options=None) -> np.ndarray:
        """Pair p's next episode; its first observations (2, N_OBS)."""
        env = self.envs[p]
        o, _ = env.reset(seed=seed, options=options)
        self._fell[p] = False
        self._fall_info[p] = [{}, {}]
        if self._batch is not None:
            self._batch.replace(p, env.system)
        return np.stack([o[a] for a in self.agents_per_pair])

    def reset(self, *, seed=None, options=None):
        """Reset every pair (pair p seeded ``seed + p``) and batch their walkers anew; the slots' first
        observations (2 num_pairs, 33) and an empty info dict."""
        seed = checked_seed(seed)
        warm_up(self.envs[0].dt, self.threads, self.envs[0].floor)
        self._batch = None
        obs = np.concatenate([self._reset_pair(p, None if seed is None else seed + p, options)
                              for p in range(self.num_pairs)])
        self._batch = self._new_batch()
        return obs, {}

    def step(self, actions):
        """Step every pair with the slots' actions (2 num_pairs, 4), the physics in the batch engine: observations,
        rewards, terminations, truncations and infos per slot, with autoreset and black death (module docstring)."""
        if self._batch is None:
            raise RuntimeError("step() called before reset()")
        shape = (self.num_envs,) + self.single_action_space.shape
        if not (isinstance(actions, np.ndarray) and actions.dtype.kind == "f"):
            arr = np.asarray(actions)
            if arr.dtype.kind not in "fiu":
                raise ParameterError(f"actions must be real numbers of shape {shape}, got dtype {arr.dtype}")
            actions = arr
        if actions.shape != shape:
            raise ParameterError(f"actions must have shape {shape}, got {actions.shape}")
        if not np.isfinite(actions).all():
            slot = int(np.flatnonzero(~np.isfinite(actions).all(axis=1))[0])
            raise ParameterError(f"actions of slot {slot} must be finite, got {actions[slot].tolist()}")
        P = self.num_pairs
        alive = self._eps.alive.copy()
        obs, r, term, trunc, T, status, parts = step_copies(self.envs[0], self._batch, self._eps,
                                               actions.astype(float).reshape(P, 2, N_ACT))
        ended = alive & (term | trunc)
        self._eps.alive &= ~(term | trunc)
        pair_done = ~self._eps.alive.any(axis=1)  # (P,)
        going_on = ended & ~pair_done[:, None]  # out now, the partner still walking: black death from here
        for p, i in zip(*np.nonzero(going_on)):
            self._fell[p, i] = True
            self._fall_info[p][i] = walker_infos([self.envs[p].system.walkers[i]], T[p, [i]], status[p, [i]])[0]
        obs[~alive] = 0.0  # slots out before this step: zero observations and rewards
        rewards = np.where(alive, r, np.float32(0.0)).ravel()
        terms = (pair_done[:, None] & (self._fell | (alive & term))).ravel()
        truncs = (pair_done[:, None] & alive & trunc & ~term).ravel()
        obs = obs.reshape(self.num_envs, N_OBS)
        done = np.repeat(pair_done, 2)
        final_obs = np.full(self.num_envs, None, dtype=object)
        final_info = np.full(self.num_envs, None, dtype=object)
        for p in np.flatnonzero(going_on.any(axis=1) & ~pair_done):
            env = self.envs[p]
            env.agents = [a for a, live in zip(self.agents_per_pair, self._eps.alive[p]) if live]
        for p in np.flatnonzero(pair_done):  # the pair's episode is over: autoreset
            env = self.envs[p]
            env.agents = []
            env.write_recording()
            info = walker_infos(env.system.walkers, T[p], status[p])
            for i in range(2):
                final_obs[2 * p + i] = obs[2 * p + i].copy()
                final_info[2 * p + i] = info[i] if alive[p, i] else self._fall_info[p][i]
            obs[2 * p:2 * p + 2] = self._reset_pair(p)
        infos = {"final_obs": final_obs, "_final_obs": done, "final_info": final_info, "_final_info": done} \
            if done.any() else {}
        live = alive.ravel()
        for name, v in parts.items():  # every weighted term, as a metric (slots in the episode: masked)
            infos[f"reward/{name}"] = np.where(alive, v, np.float32(0.0)).ravel()
            infos[f"_reward/{name}"] = live
        return obs, rewards, terms, truncs, infos

    def close(self, **kwargs):
        """Close every pair's environment (its recording written)."""
        for env in self.envs:
            env.close()
