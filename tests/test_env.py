"""The PettingZoo environment: PettingZoo's own API tests, multi-step determinism, and the
physics it wraps (zero actions reproduce the coupled walk; coupling off drifts apart)."""

import numpy as np
import pettingzoo
import pytest
from pettingzoo.test import api_test, max_cycles_test, parallel_api_test, parallel_seed_test, render_test, state_test

import entrain.coupling
from entrain.analysis import sync
from entrain.coupling import CoupledSystem, Coupling
from entrain.coupling import env as entrain_env
from entrain.walkers import Start, Walker, WalkerParams

LONG_LEGS = WalkerParams().with_overrides(l1=0.52, l2=0.624)


def test_pettingzoo_parallel_api():
    parallel_api_test(entrain_env.parallel_env(), num_cycles=400)


def test_pettingzoo_aec_api_catches_out_of_space_observations():
    api_test(entrain_env.env(), num_cycles=400)


def test_pettingzoo_seed_max_cycles_render_state():
    parallel_seed_test(entrain_env.parallel_env, num_cycles=100)
    max_cycles_test(entrain_env)
    render_test(lambda render_mode=None: entrain_env.env(render_mode=render_mode))
    state_test(entrain_env.env(), entrain_env.parallel_env())


def test_registered_with_pettingzoo():
    assert entrain.coupling.register_env() == "entrain/two_walkers-v0"
    entrain.coupling.register_env()  # a second call is harmless
    env = pettingzoo.make("parallel", "entrain/two_walkers-v0", max_cycles=5)
    env.reset(seed=0)
    assert env.possible_agents == ["walker_0", "walker_1"] and env.max_cycles == 5
    assert entrain.coupling is not None


def test_same_seed_same_500_steps():
    envs = [entrain_env.parallel_env(), entrain_env.parallel_env()]
    outs = [e.reset(seed=7)[0] for e in envs]
    np.testing.assert_array_equal(outs[0]["walker_0"], outs[1]["walker_0"])
    rng = np.random.default_rng(3)
    for _ in range(500):
        if not envs[0].agents:
            break
        actions = {a: rng.uniform(-0.5, 0.5, 4).astype(np.float32) for a in envs[0].agents}
        r = [e.step(actions) for e in envs]
        for a in actions:
            np.testing.assert_array_equal(r[0][0][a], r[1][0][a])
            assert r[0][1][a] == r[1][1][a]
    other = entrain_env.parallel_env()
    assert not np.array_equal(other.reset(seed=8)[0]["walker_1"], outs[0]["walker_1"])


def _episode(coup, steps):
    env = entrain_env.parallel_env(coupling=coup, params=[WalkerParams(), LONG_LEGS],
                                   starts=[Start(), Start(x=-0.4)], randomize=None, max_cycles=steps)
    env.reset(seed=0)
    zero = np.zeros(4, dtype=np.float32)
    while env.agents:
        env.step({a: zero for a in env.agents})
    return env.system.walkers


def test_zero_actions_with_coupling_reproduce_the_coupled_walk():
    coup = Coupling(start=5.0)
    w_env = _episode(coup, 3000)
    a, b = Walker(name="a", record_interval=0.01), Walker(LONG_LEGS, start=Start(x=-0.4), name="b", record_interval=0.01)
    CoupledSystem([a, b], coup).run(30.0)
    for we, wd in zip(w_env, (a, b)):
        np.testing.assert_array_equal(we.trajectory.event_rows, wd.trajectory.event_rows)
    s_env = sync.pair_sync(w_env[0].trajectory, w_env[1].trajectory, t_from=20.0)
    s_direct = sync.pair_sync(a.trajectory, b.trajectory, t_from=20.0)
    assert s_env == s_direct and s_env["locked"] and s_env["dx_max_late"] < 0.05


def test_zero_actions_without_coupling_drift_apart():
    w = _episode("off", 3000)
    s = sync.pair_sync(w[0].trajectory, w[1].trajectory, t_from=15.0)
    assert not s["locked"] and abs(s["period_ratio"] - 1) > 0.005


def test_fall_terminates_and_is_penalized():
    env = entrain_env.parallel_env(randomize=None, starts=[Start(), Start(x=-0.4, spread=0.45)])
    env.reset(seed=0)
    zero = np.zeros(4, dtype=np.float32)
    for _ in range(1000):
        obs, rew, term, trunc, info = env.step({a: zero for a in env.agents})
        if any(term.values()):
            break
    assert all(term.values()) and not env.agents  # the episode ends for all by default
    assert rew["walker_1"] < -5 and "hip" in info["walker_1"]["reason"]


def test_bad_arguments():
    with pytest.raises(ValueError, match="control_period"):
        entrain_env.parallel_env(control_period=0.0101)
    with pytest.raises(ValueError, match="unknown reward weights"):
        entrain_env.parallel_env(reward_weights={"speed": 1.0})
    with pytest.raises(ValueError, match="n_walkers"):
        entrain_env.parallel_env(n_walkers=1)


def test_three_walkers_and_rerun_recording(tmp_path):
    import rerun.chunk as rc

    path = tmp_path / "episode.rrd"
    env = entrain_env.parallel_env(n_walkers=3, max_cycles=50, rerun_path=str(path))
    env.reset(seed=1)
    while env.agents:
        env.step({a: np.zeros(4, dtype=np.float32) for a in env.agents})
    assert env.state().shape == (3 * entrain_env.N_OBS,)
    ents = {c.entity_path for c in rc.RrdReader(str(path)).store().stream()}
    assert {"/world/walker_2/trunk", "/signals/coupling/walker_0/pulse"} <= ents


def test_training_example_improves_synchronization():
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(
        "train", Path(__file__).resolve().parents[1] / "examples" / "train_coupling_gains.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    best, best_ret, history = mod.train(iterations=4, seconds=20.0, seed=0, log=lambda m: None)
    assert history[-1] > history[0] + 5.0
    _, env = mod.episode_return(best, 20.0)
    ws = env.system.walkers
    assert sync.pair_sync(ws[0].trajectory, ws[1].trajectory, t_from=14.0)["plv"] > 0.95


def test_bad_action_named():
    env = entrain_env.parallel_env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action of walker_0 must be 4 numbers"):
        env.step({"walker_0": np.zeros(3), "walker_1": np.zeros(4)})
