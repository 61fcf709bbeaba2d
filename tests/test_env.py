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
from entrain.walkers.floor import Platform, SineMotion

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
    assert s_env == s_direct and s_env.locked and s_env.dx_max_late < 0.05


def test_zero_actions_without_coupling_drift_apart():
    w = _episode("off", 3000)
    s = sync.pair_sync(w[0].trajectory, w[1].trajectory, t_from=15.0)
    assert not s.locked and abs(s.period_ratio - 1) > 0.005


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


def test_three_walkers_and_every_episode_recorded(tmp_path):
    import rerun.chunk as rc

    path = tmp_path / "episode.rrd"
    env = entrain_env.parallel_env(n_walkers=3, max_cycles=50, rerun_path=str(path))
    for seed in (1, 2):
        env.reset(seed=seed)
        while env.agents:
            env.step({a: np.zeros(4, dtype=np.float32) for a in env.agents})
    env.reset(seed=3)
    env.step({a: np.zeros(4, dtype=np.float32) for a in env.agents})
    env.close()  # the third episode, cut short, is recorded too
    assert env.state().shape == (3 * entrain_env.N_OBS,)
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == ["episode-0001.rrd", "episode-0002.rrd", "episode-0003.rrd"]
    ids = set()
    for f in files:
        reader = rc.RrdReader(str(tmp_path / f))
        ids.add(reader.recordings()[0].recording_id)
        ents = {c.entity_path for c in reader.stream()}
        assert {"/world/walker_2/trunk", "/signals/coupling/walker_0/pulse", "/pairs/walker_0/walker_1/dx"} <= ents
    assert len(ids) == 3


def test_spaces_named_and_render_fps_is_the_control_rate():
    assert len(entrain_env.OBS_NAMES) == entrain_env.N_OBS == entrain_env.OBS_LOW.size
    assert entrain_env.OBS_NAMES[10] == "R hip flexor y1" and entrain_env.OBS_NAMES[22] == "hip height"
    assert entrain_env.parallel_env().metadata["render_fps"] == 100
    assert entrain_env.parallel_env(control_period=0.02).metadata["render_fps"] == 50


@pytest.mark.parametrize("make, call, words", [
    ({}, lambda e: e.step({"walker_0": np.array([np.nan, 0, 0, 0]), "walker_1": np.zeros(4)}),
     "action of walker_0 must be finite"),
    ({}, lambda e: e.step({"walker_0": np.array([np.inf, 0, 0, 0])}), "must be finite"),
    ({}, lambda e: e.step({"walker_9": np.zeros(4)}), "unknown agent 'walker_9'"),
    ({}, lambda e: e.step({"walker_0": ["a", "b", "c", "d"]}), "action of walker_0 must be 4 real numbers"),
    ({}, lambda e: e.step([np.zeros(4)] * 2), "actions must be a dict"),
    ({}, lambda e: e.reset(seed=-1), "seed must be a non-negative integer"),
    ({}, lambda e: e.reset(seed=1.5), "seed must be a non-negative integer"),
    ({}, lambda e: e.reset(seed="7"), "seed must be a non-negative integer"),
    ({}, lambda e: e.reset(options=[1]), "options must be a dict"),
])
def test_bad_input_is_a_value_error_naming_the_argument(make, call, words):
    env = entrain_env.parallel_env(**make)
    env.reset(seed=0)
    with pytest.raises(ValueError) as e:
        call(env)
    assert words in str(e.value)


def test_unknown_reset_options_are_named_in_a_warning():
    env = entrain_env.parallel_env()
    with pytest.warns(UserWarning, match="unknown keys"):
        env.reset(seed=0, options={"level": 3})


@pytest.mark.parametrize("kwargs, words", [
    ({"n_walkers": 2.5}, "n_walkers must be an integer"),
    ({"max_cycles": 0}, "max_cycles must be >= 1"),
    ({"dt": float("nan")}, "dt must be a finite number"),
    ({"randomize": {"speed": (1, 2)}}, "randomize: unknown keys ['speed']"),
    ({"reward_weights": {"progress": float("nan")}}, "reward_weights['progress'] must be a finite number"),
    ({"params": [WalkerParams()]}, "params must have one entry per walker"),
    ({"recorder": "file.rrd"}, "recorder must be callable"),
])
def test_bad_construction_is_a_value_error_naming_the_argument(kwargs, words):
    with pytest.raises(ValueError) as e:
        entrain_env.parallel_env(**kwargs)
    assert words in str(e.value)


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
    assert sync.pair_sync(ws[0].trajectory, ws[1].trajectory, t_from=14.0).plv > 0.95


def test_bad_action_named():
    env = entrain_env.parallel_env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action of walker_0 must be 4 numbers"):
        env.step({"walker_0": np.zeros(3), "walker_1": np.zeros(4)})


# --- issue 22: copies, seeding, compiled paths, out-of-range actions -----------------------------

def _clone(env, how):
    import copy
    import pickle

    import cloudpickle

    if how == "deepcopy":
        return copy.deepcopy(env)
    if how == "pickle":
        return pickle.loads(pickle.dumps(env))
    return cloudpickle.loads(cloudpickle.dumps(env))  # what SuperSuit's concat_vec_envs_v1 does (vec_env_args)


def test_copies_of_a_new_env_draw_independent_episodes_seeded_or_not():
    """SuperSuit's concat_vec_envs_v1 clones the env with cloudpickle before any reset: unseeded,
    the clones must not replay one generator's draws; seeded as ConcatVecEnv.reset(seed) does
    (seed + i), each clone is its own reproducible episode."""
    proto = entrain_env.parallel_env()
    firsts = [_clone(proto, "cloudpickle").reset()[0]["walker_1"] for _ in range(4)]
    assert len({o.tobytes() for o in firsts}) == 4
    seeded = [_clone(proto, "cloudpickle").reset(seed=10 + i)[0]["walker_1"] for i in range(3)]
    again = [entrain_env.parallel_env().reset(seed=10 + i)[0]["walker_1"] for i in range(3)]
    assert len({o.tobytes() for o in seeded}) == 3
    for a, b in zip(seeded, again):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("how", ["deepcopy", "pickle", "cloudpickle"])
def test_a_copy_made_mid_episode_continues_exactly_as_the_original(how):
    env = entrain_env.parallel_env(coupling="on")
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(20):
        env.step({a: rng.uniform(-1, 1, 4).astype(np.float32) for a in env.agents})
    twin = _clone(env, how)
    np.testing.assert_array_equal(twin.state(), env.state())
    for _ in range(100):
        act = {a: rng.uniform(-1, 1, 4).astype(np.float32) for a in env.agents}
        (o1, r1, *_), (o2, r2, *_) = env.step(act), twin.step(act)
        for a in act:
            np.testing.assert_array_equal(o1[a], o2[a])
            assert r1[a] == r2[a]
    z = np.zeros(4, dtype=np.float32)  # zero actions too (the copy once lost its input rows)
    for _ in range(50):
        o1, o2 = env.step({a: z for a in env.agents})[0], twin.step({a: z for a in env.agents})[0]
    np.testing.assert_array_equal(o1["walker_0"], o2["walker_0"])


def test_the_first_reset_readies_every_compiled_path_even_the_first_fall():
    """In a fresh process, no compiled function gains a signature after the first reset, through
    an episode that ends with a fall (the fall's record once compiled a further kernel entry on
    that step: a 37 s stall on a cold cache)."""
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent("""
        import sys, numba, numpy as np
        from entrain.coupling import env as E
        from entrain.walkers import Start
        def signatures():
            return {(m, k): len(v.signatures) for m in list(sys.modules) if m.startswith("entrain")
                    for k, v in vars(sys.modules[m]).items() if isinstance(v, numba.core.registry.CPUDispatcher)}
        env = E.parallel_env(randomize=None, starts=[Start(), Start(x=-0.4, spread=0.45)], terminate_on_fall="agent")
        env.reset(seed=0)
        before = signatures()
        fell = False
        while env.agents:
            info = env.step({a: np.zeros(4, dtype=np.float32) for a in env.agents})[4]
            fell |= any(i["status"] == "fell" for i in info.values())
        after = signatures()
        print(fell, sorted(k for k in after if after[k] != before.get(k)))
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split(None, 1) == ["True", "[]\n"]


def test_out_of_range_actions_are_clamped_alike_in_both_views_without_a_warning():
    import warnings

    wild = np.array([5.0, -7.0, 2.5, -9.0], dtype=np.float32)
    clamped = np.clip(wild, -2, 2)
    par, ref = entrain_env.parallel_env(), entrain_env.parallel_env()
    aec = entrain_env.env()
    for e in (par, ref, aec):
        e.reset(seed=4)
    from pettingzoo.utils.env_logger import EnvLogger

    EnvLogger.flush()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for _ in range(20):
            o_par = par.step({a: wild for a in par.agents})[0]
            o_ref = ref.step({a: clamped for a in ref.agents})[0]
            for a in aec.agents:
                aec.step(wild)
    assert EnvLogger.mqueue == []  # PettingZoo's own warnings (ClipOutOfBoundsWrapper's) go there, not to warnings
    for a in par.possible_agents:
        np.testing.assert_array_equal(o_par[a], o_ref[a])
        np.testing.assert_array_equal(aec.observe(a), o_par[a])


def test_rewards_are_float32_values():
    env = entrain_env.parallel_env()
    env.reset(seed=0)
    r = env.step({a: np.full(4, 0.3, dtype=np.float32) for a in env.agents})[1]
    assert all(float(np.float32(v)) == v for v in r.values())


# --- issue 25: every argument checked at the call, a ValueError naming it ------------------------

@pytest.mark.parametrize("kwargs, words", [
    ({"coupling": "maybe"}, "coupling must be 'on', 'off', None or a Coupling, got 'maybe'"),
    ({"params": [1, 2]}, "params[0] must be a WalkerParams, got 1"),
    ({"params": WalkerParams()}, "params must be a list of WalkerParams"),
    ({"starts": [Start(), "behind"]}, "starts[1] must be a Start, got 'behind'"),
    ({"reward_weights": [1.0, 2.0]}, "reward_weights must be a dict term -> weight"),
    ({"reward_weights": {"phase": "high"}}, "reward_weights['phase'] must be a number, got 'high'"),
    ({"randomize": {"u0": (5.6, 5.4)}}, "randomize['u0'] must be a range (low, high) with low <= high, got (5.6, 5.4)"),
    ({"randomize": {"spread": (float("nan"), 0.3)}}, "randomize['spread'] entry 0 must be a finite number, got nan"),
    ({"randomize": {"x_offset": 0.5}}, "randomize['x_offset'] must be a list, got 0.5"),
    ({"randomize": {"leg_scale": (1.0, 1.1, 1.2)}}, "randomize['leg_scale'] must have 2 entries, got 3"),
    ({"randomize": [0, 1]}, "randomize must be a dict of ranges or None"),
    ({"n_walkers": 10**7}, "n_walkers must be <= 64"),
    ({"n_walkers": True}, "n_walkers must be an integer, got True"),
    ({"max_cycles": 10**12}, "max_cycles must be <= 1e+06"),
    ({"terminate_on_fall": "some"}, "terminate_on_fall must be one of 'all', 'agent', got 'some'"),
    ({"dt": 0.1, "control_period": 0.1}, "dt must be <= 0.002"),
    ({"rerun_path": "/no/such/folder/run.rrd"}, "rerun_path '/no/such/folder/run.rrd': folder '/no/such/folder' does not exist"),
    ({"rerun_path": 3}, "rerun_path must be a file path, got 3"),
])
def test_bad_options_are_refused_at_construction_naming_the_option(kwargs, words):
    with pytest.raises(ValueError) as e:
        entrain_env.parallel_env(**kwargs)
    assert words in str(e.value)


@pytest.mark.parametrize("action, words", [
    ("1234", "must be 4 real numbers"),
    (np.array(["1", "2", "3", "4"]), "must be 4 real numbers"),
    (np.array([1j, 0, 0, 0]), "must be 4 real numbers"),
    ([1j, 0, 0, 0], "must be 4 real numbers"),
    (np.array([True, False, True, False]), "must be 4 real numbers"),
    ([True, 0.0, 0.0, 0.0], "must be 4 real numbers"),
    (np.zeros((2, 2)), "shape (4,), got shape (2, 2)"),
    (0.5, "must be 4 real numbers"),
])
def test_actions_that_are_not_four_real_numbers_are_refused(action, words):
    env = entrain_env.parallel_env()
    env.reset(seed=0)
    with pytest.raises(ValueError) as e:
        env.step({"walker_0": action, "walker_1": np.zeros(4)})
    assert "action of walker_0" in str(e.value) and words in str(e.value)


def test_state_before_reset_and_numpy_seeds():
    env = entrain_env.parallel_env()
    with pytest.raises(RuntimeError, match=r"state\(\) called before reset\(\)"):
        env.state()
    a = env.reset(seed=np.int64(3))[0]
    b = entrain_env.parallel_env().reset(seed=3)[0]
    np.testing.assert_array_equal(a["walker_1"], b["walker_1"])
    with pytest.raises(ValueError, match="seed must be a non-negative integer"):
        env.reset(seed=np.bool_(True))


def test_options_are_explicit_and_documented():
    """parallel_env / env / EntrainEnv show every option with its default, and each has a line
    in OPTIONS (the docs' options table is made from them)."""
    import inspect

    params = inspect.signature(entrain_env.parallel_env).parameters
    assert list(params) == list(entrain_env.OPTIONS)
    assert inspect.signature(entrain_env.env).parameters.keys() == params.keys()
    assert params["max_cycles"].default == 3000 and params["randomize"].default == entrain_env.DEFAULT_RANDOMIZE
    assert entrain_env.EntrainEnv.__doc__ and "OPTIONS" in entrain_env.EntrainEnv.__doc__


def test_the_reward_is_the_sum_of_its_named_terms_each_reported():
    env = entrain_env.parallel_env(coupling="off", reward_weights={"anti_phase": 0.25})
    env.reset(seed=1)
    seen_phase = False
    for _ in range(150):
        _, rew, _, _, info = env.step({a: np.full(4, 0.2, dtype=np.float32) for a in env.agents})
        for a, r in rew.items():
            parts = {k[7:]: v for k, v in info[a].items() if k.startswith("reward/")}
            assert set(parts) == {k for k, w in env.weights.items() if w}
            assert abs(sum(parts.values()) - r) < 1e-5
            if parts["phase"]:
                seen_phase = True
                assert parts["anti_phase"] == pytest.approx(-parts["phase"] / 2, rel=1e-6)  # weights 0.25 vs 0.5
    assert seen_phase


def test_the_docs_reward_table_is_generated_from_the_registry():
    """Every entry of REWARDS — name, default weight, doc — is a row of the docs' table, in the
    registry's order, and the options' defaults are the registry's weights."""
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("docs_hooks", Path(__file__).resolve().parents[1] / "docs" / "hooks.py")
    hooks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hooks)
    for table in (hooks._generate("rewards"), entrain_env.rewards_table()):
        rows = [line for line in table.splitlines() if line.startswith("| `")]
        assert [r.split("`")[1] for r in rows] == list(entrain_env.REWARDS)
        for row, (name, term) in zip(rows, entrain_env.REWARDS.items()):
            cells = [c.strip() for c in row.strip("|").split(" | ")]
            assert float(cells[1]) == term.weight and cells[2].replace("\\|", "|") == term.doc
    assert entrain_env.DEFAULT_REWARDS == {k: t.weight for k, t in entrain_env.REWARDS.items()}
    assert all(callable(t.term) and t.doc for t in entrain_env.REWARDS.values())


# --- hostile input, generated: nothing but a ValueError, at the call -------------------------------

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

_anything = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12), st.floats(allow_nan=True),
                      st.text(max_size=5), st.complex_numbers(), st.lists(st.floats(), max_size=5),
                      st.dictionaries(st.text(max_size=8), st.floats(), max_size=3),
                      st.tuples(st.floats(), st.floats()))
_OPTION_VALUES = {
    "n_walkers": st.one_of(_anything, st.integers(0, 100)), "control_period": _anything, "max_cycles": _anything,
    "coupling": st.one_of(_anything, st.sampled_from(["on", "off"])),
    "params": st.one_of(_anything, st.lists(st.just(WalkerParams()), max_size=3)),
    "starts": st.one_of(_anything, st.lists(st.just(Start()), max_size=3)),
    "randomize": st.one_of(_anything, st.dictionaries(st.sampled_from(sorted(entrain_env.DEFAULT_RANDOMIZE)),
                                                      st.one_of(_anything, st.tuples(st.floats(), st.floats())),
                                                      max_size=4)),
    "reward_weights": st.one_of(_anything, st.dictionaries(st.sampled_from(sorted(entrain_env.DEFAULT_REWARDS)),
                                                           _anything, max_size=3)),
    "terminate_on_fall": _anything, "dt": _anything, "render_mode": _anything, "rerun_path": _anything,
    "recorder": _anything, "perturb": _anything,
    "floor": st.one_of(_anything, st.just(Platform(SineMotion(0.01, 1.8)))),
}


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.fixed_dictionaries({}, optional=_OPTION_VALUES))
def test_any_options_construct_or_raise_a_value_error(kwargs):
    try:
        entrain_env.EntrainEnv(**kwargs)
    except ValueError:
        pass


_ENV = {}


@settings(max_examples=80, deadline=None)
@given(st.one_of(_anything, st.lists(_anything, min_size=4, max_size=4)))
def test_any_action_steps_or_raises_a_value_error(action):
    if "env" not in _ENV or not _ENV["env"].agents:
        _ENV["env"] = entrain_env.parallel_env(max_cycles=10**6)
        _ENV["env"].reset(seed=0)
    env = _ENV["env"]
    try:
        env.step({"walker_0": action, "walker_1": np.zeros(4)})
    except ValueError:
        return
    if action is None:
        return  # no action: the agent's inputs are zero (as for an agent that is out)
    a = np.asarray(action)  # accepted: 4 finite real numbers, nothing else
    assert a.shape == (4,) and a.dtype.kind in "fiu" and np.isfinite(a).all()


def test_noisy_walkers_each_draw_their_own_noise_per_episode_seeded_by_reset():
    """The same noisy params for both walkers must not mean the same noise: each walker gets a
    noise seed drawn per episode from the env's generator (a seeded reset repeats it)."""
    noisy = WalkerParams(neural_sd=0.1, drive_sd=0.3, motor_sd=1.0)
    env = entrain_env.parallel_env(params=[noisy, noisy], randomize=None)
    env.reset(seed=3)
    first = [w.params.noise.noise_seed for w in env.system.walkers]
    env.reset(seed=3)
    again = [w.params.noise.noise_seed for w in env.system.walkers]
    env.reset(seed=4)
    other = [w.params.noise.noise_seed for w in env.system.walkers]
    assert first[0] != first[1] and first == again and other != first
    quiet = entrain_env.parallel_env(randomize=None)
    quiet.reset(seed=3)
    assert [w.params.noise.noise_seed for w in quiet.system.walkers] == [0, 0]  # noise off: nothing drawn
