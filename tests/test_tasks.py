"""The task suite: every task passes PettingZoo's own tests, is registered, carries its reward
and perturbations, and its success verdict tells the paper's coupling from walkers left alone."""

import dataclasses

import numpy as np
import pettingzoo
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test

import entrain.coupling
from entrain.analysis import sync
from entrain.coupling import env as entrain_env
from entrain.coupling import env_core
from entrain.coupling import tasks


@pytest.mark.parametrize("name", list(tasks.TASKS))
def test_every_task_passes_pettingzoos_api_and_seed_tests(name):
    parallel_api_test(tasks.parallel_env(name), num_cycles=100)
    api_test(tasks.env(name), num_cycles=50)
    parallel_seed_test(lambda: tasks.parallel_env(name), num_cycles=50)


@pytest.mark.parametrize("name", list(tasks.TASKS))
def test_every_task_is_registered_with_its_options(name):
    entrain.coupling.register_env()
    env = pettingzoo.make("parallel", f"entrain/{name}-v0", max_cycles=7)
    t = tasks.TASKS[name]
    assert env.coupling is None and env.max_cycles == 7 and env.metadata["name"] == t.env_id
    assert env.weights == {**entrain_env.DEFAULT_REWARDS, **t.options["reward_weights"]}
    assert env.perturb is t.options.get("perturb")
    aec = pettingzoo.make("aec", f"entrain/{name}-v0")
    assert aec.unwrapped.weights == env.weights


def test_unknown_task_is_named():
    with pytest.raises(ValueError, match="task must be one of 'sync_no_builtin'"):
        tasks.parallel_env("sync")


def test_the_success_verdict_tells_the_builtin_coupling_from_walkers_left_alone():
    """sync_no_builtin with zero actions: the walkers drift (not in step); the same episode with
    the paper's coupling switched back on walks in step — the task's two reference rows."""
    verdicts = {}
    for row, over in (("zero actions", {}), ("built-in coupling", {"coupling": "on"})):
        env = tasks.parallel_env("sync_no_builtin", max_cycles=2000, **over)  # 20 s: verdict over 10-20 s
        env.reset(seed=0)
        while env.agents:
            env.step({a: np.zeros(4, dtype=np.float32) for a in env.agents})
        a, b = (w.trajectory for w in env.system.walkers)
        assert a.status == b.status == "ok"
        verdicts[row] = sync.pair_sync(a, b)
    assert not tasks.success("sync_no_builtin", verdicts["zero actions"])
    assert tasks.success("sync_no_builtin", verdicts["built-in coupling"]) and verdicts["built-in coupling"].in_step
    assert not tasks.success("sync_no_builtin", verdicts["built-in coupling"], fell=True)
    assert not tasks.success("anti_phase", verdicts["built-in coupling"])  # in phase is not anti-phase
    mirrored = dataclasses.replace(verdicts["built-in coupling"], relative_phase_deg=178.0)
    assert tasks.success("anti_phase", mirrored) and not tasks.success("sync_no_builtin", dataclasses.replace(mirrored, in_step=False))


def test_the_anti_phase_verdict_uses_the_analysis_bands():
    assert (tasks.PHASE_BAND, tasks.ABREAST_DX) == (sync.IN_STEP_PHASE, sync.ABREAST_DX)


def test_drive_offset_ramps_and_holds():
    changes = [(8.0, 5.8, 2.0), (16.0, 5.3, 0.0)]
    assert tasks_drive(changes, 7.9) == 0.0
    assert tasks_drive(changes, 9.0) == pytest.approx(0.15)  # half way from 5.5 to 5.8
    assert tasks_drive(changes, 12.0) == pytest.approx(0.3)
    assert tasks_drive(changes, 16.0) == pytest.approx(-0.2)


def tasks_drive(changes, t):
    return env_core.drive_offset(5.5, changes, t)


def test_the_changing_drive_reaches_walker_0s_input_rows_only():
    env = tasks.parallel_env("follow_changing_drive", randomize=None, max_cycles=1200)
    env.reset(seed=5)
    (target_t, target_u0, ramp), = env._eps.drive[0][0][:1]
    assert target_t == tasks.DRIVE_EVERY and ramp == tasks.DRIVE_RAMP and env._eps.drive[0][1] == []
    while env.agents:
        env.step({a: np.zeros(4, dtype=np.float32) for a in env.agents})
    w0, w1 = (w.trajectory for w in env.system.walkers)
    late = w0.t >= target_t + ramp + 0.05
    np.testing.assert_allclose(w0.drive[late], target_u0, rtol=0, atol=1e-12)  # every neuron's tonic input
    np.testing.assert_allclose(w1.drive, 5.5, rtol=0, atol=1e-12)


def test_pushes_are_drawn_per_episode_from_the_seed():
    a, b = tasks.parallel_env("in_step_under_pushes"), tasks.parallel_env("in_step_under_pushes")
    a.reset(seed=2)
    b.reset(seed=2)
    pa = [w.pushes for w in a.system.walkers]
    assert pa == [w.pushes for w in b.system.walkers]
    assert all(len(p) == tasks.PUSHES_PER_WALKER for p in pa) and pa[0] != pa[1]
    assert all(tasks.PUSH_FORCE[0] <= abs(p.force[0]) <= tasks.PUSH_FORCE[1] and p.start >= tasks.PUSH_FROM
               for ps in pa for p in ps)
    a.reset()
    assert [w.pushes for w in a.system.walkers] != pa


def test_a_bad_perturbation_is_named():
    env = entrain_env.parallel_env(perturb=lambda rng, n, s: [((), [(1.0, 5.5)])] * n)
    with pytest.raises(ValueError, match="perturb's entry 0 must be"):
        env.reset(seed=0)
    with pytest.raises(ValueError, match="perturb must be callable"):
        entrain_env.parallel_env(perturb="pushes")


def test_the_numpy_learner_beats_its_untrained_start():
    """benchmarks/train_es.py (an evolution strategy on a linear policy, numpy only) on
    sync_no_builtin: a tiny budget (5 iterations of 8 antithetic directions, 5-s episodes)
    improves on W = 0, the zero-action reference row, on the same episode."""
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(
        "train_es", Path(__file__).resolve().parents[1] / "benchmarks" / "train_es.py")
    es = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(es)
    W, history = es.train("sync_no_builtin", iterations=5, seconds=5.0, log=lambda m: None)
    start = history[0]
    trained = es.returns("sync_no_builtin", np.stack([np.zeros_like(W), W]), 5.0)
    assert trained[0] == pytest.approx(start, abs=1e-6)  # W = 0 is the untrained start
    assert trained[1] > start + 0.2, (start, trained[1], history)


def test_the_floor_lock_term_is_one_when_steps_keep_the_floors_phase_and_falls_when_they_drift():
    """A ring of the floor phase at the last FLOOR_LOCK_STEPS steps: 0 until it is full, then cos
    of the change over those steps — 1 when locked at any phase, cos(8 x 18 deg) for steps 5%
    slower than the floor (18 deg of floor cycle lost per step); a touchdown sooner than
    MIN_STEP_INTERVAL after the last step (a chattering contact) is no step."""
    n, f = env_core.FLOOR_LOCK_STEPS, 1.873
    for per_step, expected in ((2 * np.pi, 1.0), (2 * np.pi * 1.05, np.cos(n * 2 * np.pi * 0.05))):
        eps = env_core.Episodes.new(1, 2)
        theta = [0.7 + per_step * k for k in range(n + 5)]
        got = [env_core._floor_step(eps, 0, 1, th / (2 * np.pi * f), th) for th in theta]
        assert got[:n] == [0.0] * n
        np.testing.assert_allclose(got[n:], expected, atol=1e-9)
        assert eps.n_steps[0].tolist() == [0, n + 5]
        t = theta[-1] / (2 * np.pi * f)  # contact chatter: touchdowns 0.013 s apart are no steps, pay nothing
        assert [env_core._floor_step(eps, 0, 1, t + 0.013 * k, theta[-1] + 0.15 * k) for k in (1, 2, 3)] == [0.0] * 3
        assert eps.n_steps[0, 1] == n + 5
        eps.start(0)
        assert env_core._floor_step(eps, 0, 1, 0.0, 0.0) == 0.0  # a new episode starts a new ring


def test_the_floor_task_puts_its_walkers_on_the_oscillating_floor_and_judges_their_lock():
    """lock_to_floor: the pair walks on the task's platform (the floor's record is its sine), the
    floor_lock term is paid only after the fade-in, and the verdict reads each walker's
    analysis.floor block: walkers left alone at 5% detuning do not lock."""
    from entrain.analysis import floor as floor_sync

    t = tasks.task("lock_to_floor")
    motion = t.options["floor"].motion
    env = tasks.parallel_env("lock_to_floor", max_cycles=1500)
    env.reset(seed=0)
    paid = []
    while env.agents:
        _, _, _, _, infos = env.step({a: np.zeros(4, dtype=np.float32) for a in env.agents})
        paid += [(w.state.t, infos[a]["reward/floor_lock"]) for a, w in zip(env.possible_agents, env.system.walkers)
                 if a in infos]
    rec = env.system.floor_record
    late = rec[:, 0] > motion.fade
    np.testing.assert_allclose(rec[late, 1], motion.amplitude * np.sin(2 * np.pi * motion.frequency * rec[late, 0]),
                               atol=1e-9)
    assert all(r == 0.0 for t_, r in paid if t_ < motion.fade) and any(r != 0.0 for _, r in paid)
    a, b = (w.trajectory for w in env.system.walkers)
    assert a.status == b.status == "ok"
    block = {w.name: floor_sync.walker_floor_sync(w.trajectory, 7.5, 15.0, frequency=motion.frequency)
             for w in env.system.walkers}
    assert not tasks.success("lock_to_floor", block)
    assert tasks.success("lock_to_floor", {k: dataclasses.replace(v, locked=True) for k, v in block.items()})
    assert not tasks.success("lock_to_floor", {k: dataclasses.replace(v, locked=True) for k, v in block.items()}, fell=True)
    with pytest.raises(ValueError, match="judged on {agent: analysis.floor.walker_floor_sync"):
        tasks.success("lock_to_floor", sync.pair_sync(a, b))


def test_a_bad_floor_is_named():
    from entrain.walkers.floor import Bridge, Platform, TableMotion

    with pytest.raises(ValueError, match="floor must be a Platform or None: a Bridge"):
        entrain_env.parallel_env(floor=Bridge(start=0.5, length=15.0, mass=4000.0, frequency=1.8))
    with pytest.raises(ValueError, match="floor must be a Platform"):
        entrain_env.parallel_env(floor="sine")
    table = Platform(TableMotion(times=(0.0, 1.0, 2.0), heights=(0.0, 0.01, 0.0)))
    with pytest.raises(ValueError, match=r"reward_weights\['floor_lock'\] needs a floor moving by a SineMotion"):
        entrain_env.parallel_env(floor=table, reward_weights={"floor_lock": 1.0})
    with pytest.raises(ValueError, match="needs a floor"):
        entrain_env.parallel_env(reward_weights={"floor_lock": 1.0})
