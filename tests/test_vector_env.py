"""The vector environment: num_pairs copies of the two-walker env in one call, each pair
behaving exactly as the single env with the same seed, autoreset included."""

import numpy as np
import pytest

from entrain.coupling.env import parallel_env
from entrain.coupling.vector_env import PairsVectorEnv


def test_pairs_equal_single_envs_with_the_same_seeds_through_autoreset():
    kw = dict(max_cycles=40)  # 0.4 s episodes: 100 steps cross two autoresets
    venv = PairsVectorEnv(num_pairs=3, **kw)
    singles = [parallel_env(**kw) for _ in range(3)]
    obs, _ = venv.reset(seed=7)
    assert obs.shape == (6, 33) and obs.dtype == np.float32
    for p, env in enumerate(singles):
        o, _ = env.reset(seed=7 + p)
        np.testing.assert_array_equal(obs[2 * p:2 * p + 2], np.stack([o[a] for a in env.possible_agents]))
    rng = np.random.default_rng(0)
    resets = 0
    for _ in range(100):
        actions = rng.uniform(-0.5, 0.5, (6, 4)).astype(np.float32)
        obs, rew, term, trunc, infos = venv.step(actions)
        for p, env in enumerate(singles):
            o, r, te, tr, _ = env.step({a: actions[2 * p + i] for i, a in enumerate(env.possible_agents)})
            s = slice(2 * p, 2 * p + 2)
            np.testing.assert_allclose(rew[s], [r[a] for a in env.possible_agents], rtol=0, atol=1e-9)
            assert list(trunc[s]) == [tr[a] for a in env.possible_agents]
            assert list(term[s]) == [te[a] for a in env.possible_agents]
            last = np.stack([o[a] for a in env.possible_agents])
            if not env.agents:  # episode over: the vector env reset this pair in the same step
                resets += 1
                assert infos["_final_obs"][s].all()
                np.testing.assert_allclose(np.stack(infos["final_obs"][s]), last, rtol=0, atol=1e-6)
                o, _ = env.reset()
                last = np.stack([o[a] for a in env.possible_agents])
            np.testing.assert_allclose(obs[s], last, rtol=0, atol=1e-6)
    assert resets == 3 * 2


def test_vector_env_spaces_and_bad_input():
    venv = PairsVectorEnv(num_pairs=2)
    assert venv.num_envs == 4 and venv.action_space.shape == (4, 4) and venv.observation_space.shape == (4, 33)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions must have shape \(4, 4\)"):
        venv.step(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="num_pairs"):
        PairsVectorEnv(num_pairs=0)
