"""The task suite: named, registered configurations of the two-walker environment whose optimum
is a research question, each with its reward (named terms and weights, ``env.REWARD_TERMS``)
and a success verdict on entrain's own analysis of the episode: the ``sync`` block of
``analysis.sync.pair_sync`` over the episode's second half (computed by the caller: the
coupling layer does not import analysis, its sibling).

    from entrain.analysis import sync
    from entrain.coupling import tasks
    env = tasks.parallel_env("sync_no_builtin")          # or pettingzoo.make("parallel", "entrain/sync_no_builtin-v0")
    ...                                                   # after register_env()
    a, b = (w.trajectory for w in env.system.walkers)
    ok = tasks.success("sync_no_builtin", sync.pair_sync(a, b), fell=a.status != "ok" or b.status != "ok")

A floor task (``Task.judged_on == "floor"``, ``lock_to_floor``) is judged on each walker's
synchrony with its floor instead, ``analysis.floor.walker_floor_sync`` of its steps over the
second half at the floor's frequency and phase, a block per agent:

    motion = tasks.task("lock_to_floor").options["floor"].motion
    block = {w.name: floor_sync.walker_floor_sync(w.trajectory, t_end / 2, t_end, frequency=motion.frequency,
                                                  phase=motion.phase) for w in env.system.walkers}

In every task the built-in coupling is off: the agents must find the coordination themselves.
Two reference rows come with each (``benchmarks/bench_tasks.py``): zero actions (the walkers
left alone) and the built-in coupling on with zero actions (the paper's mechanism).

Why not the default reward: with it PPO learned to walk faster and lost synchronization
(issue 22), so here progress weighs 0 and the terms that define the task dominate.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from entrain.walkers.fields import ParameterError
from entrain.walkers.floor import Platform, SineMotion
from entrain.walkers.inputs import Push

from .env import EntrainEnv
from .vector_env import PairsVectorEnv

# The perturbations' sizes. Drive: u0 of walker_0 moves to a new value in [5.3, 5.8] every 8 s
# (ramped over 2 s); the published walk holds in 5.4-5.6 unaided, and 0.5 changes its speed by
# ~10%. Pushes: 3 per walker on the trunk, 0.1 s of 40-80 N forward or back at random times from
# 5 s on (a 48 kg trunk: 0.1-0.2 m/s of hip speed, a tenth of the walking speed).
DRIVE_RANGE = (5.3, 5.8)
DRIVE_EVERY = 8.0  # s
DRIVE_RAMP = 2.0  # s
PUSHES_PER_WALKER = 3
PUSH_FORCE = (40.0, 80.0)  # N
PUSH_DURATION = 0.1  # s
PUSH_FROM = 5.0  # s
# analysis.sync's in-step band and abreast distance (IN_STEP_PHASE, ABREAST_DX), here around
# anti-phase; tests/test_tasks.py checks they are the same numbers
PHASE_BAND = 30.0  # degrees
ABREAST_DX = 0.2  # m
# The oscillating floor: the whole floor moves 0.5 cm up and down at 5% above the walker's free
# step frequency (1.784 Hz, docs/moving_floor.md), faded in over the first 3 s. Unaided, a walker
# locks 1:1 with its steps at 0.5 cm only within 0.99-1.01 of its own frequency: at 1.05 it must
# change its step to follow.
FREE_STEP_HZ = 1.784
FLOOR_MOTION = SineMotion(amplitude=0.005, frequency=round(1.05 * FREE_STEP_HZ, 3), fade=3.0)


def changing_drive(rng: np.random.Generator, n_walkers: int, seconds: float) -> list:
    """walker_0's u0 ramps to a new value in DRIVE_RANGE every DRIVE_EVERY s; the others are left alone."""
    changes = [(float(t), float(rng.uniform(*DRIVE_RANGE)), DRIVE_RAMP) for t in np.arange(DRIVE_EVERY, seconds, DRIVE_EVERY)]
    return [((), changes)] + [((), [])] * (n_walkers - 1)


def trunk_pushes(rng: np.random.Generator, n_walkers: int, seconds: float) -> list:
    """PUSHES_PER_WALKER pushes on each trunk, forward or back, at random times from PUSH_FROM s."""
    out = []
    for _ in range(n_walkers):
        times = np.sort(rng.uniform(PUSH_FROM, max(PUSH_FROM, seconds - 1.0), PUSHES_PER_WALKER))
        sizes = rng.uniform(*PUSH_FORCE, PUSHES_PER_WALKER) * rng.choice((-1.0, 1.0), PUSHES_PER_WALKER)
        out.append((tuple(Push("trunk", (float(f), 0.0), float(t), PUSH_DURATION) for t, f in zip(times, sizes)), []))
    return out


def in_step(s) -> bool:
    """``pair_sync``'s in-step verdict: locked 1:1, within 30 deg of in-phase, late |dx| <= 0.2 m."""
    return s.in_step


def floor_locked(s: dict) -> bool:
    """Both walkers' steps locked 1:1 with the floor (``analysis.floor.locking``: PLV >= 0.9 and
    locked fraction >= 0.9, at any phase)."""
    return bool(len(s) == 2 and all(b.locked for b in s.values()))


def anti_phase_abreast(s) -> bool:
    """Locked 1:1 within 30 deg of anti-phase (the in-step band around 180 deg), late |dx| <= 0.2 m."""
    return bool(s.locked and abs(abs(s.relative_phase_deg) - 180.0) <= PHASE_BAND and s.dx_max_late <= ABREAST_DX)


# the weights the sync tasks share: stay abreast, in phase, upright, with little effort; no speed term
SYNC_REWARD = {"progress": 0.0, "abreast": 1.0, "phase": 0.5, "anti_phase": 0.0, "alive": 0.1, "effort": 0.01,
               "fall": 10.0}


@dataclass(frozen=True)
class Task:
    """A named environment configuration: ``options`` for ``EntrainEnv`` (coupling, reward
    weights, perturbations), and ``success``, the verdict on the episode's ``pair_sync`` block."""

    name: str
    about: str
    options: dict = field(default_factory=dict)
    success: Callable[[dict], bool] = in_step
    judged_on: str = "pair"  # "pair": pair_sync's block; "floor": {agent: walker_floor_sync's block}

    @property
    def env_id(self) -> str:
        """The task's environment id, ``entrain/<name>-v0`` (its environment's metadata name)."""
        return f"entrain/{self.name}-v0"


TASKS = {t.name: t for t in (
    Task("sync_no_builtin", "walk in step side by side with the built-in coupling off: can agents learn the "
         "entrainment the paper designed?",
         {"coupling": "off", "reward_weights": SYNC_REWARD}),
    Task("anti_phase", "walk side by side in anti-phase (opposite legs together), built-in coupling off",
         {"coupling": "off", "reward_weights": {**SYNC_REWARD, "phase": 0.0, "anti_phase": 0.5}}, anti_phase_abreast),
    Task("follow_changing_drive", "stay in step while walker_0's drive u0 moves to a new value every 8 s "
         "(5.3-5.8, ramped over 2 s), built-in coupling off",
         {"coupling": "off", "reward_weights": SYNC_REWARD, "perturb": changing_drive}),
    Task("in_step_under_pushes", "stay in step while each trunk gets 3 pushes of 40-80 N for 0.1 s from 5 s on, "
         "built-in coupling off",
         {"coupling": "off", "reward_weights": SYNC_REWARD, "perturb": trunk_pushes}),
    Task("lock_to_floor", "lock the steps 1:1 to a floor oscillating 0.5 cm up and down at 1.873 Hz, 5% above "
         "the free step frequency (faded in over 3 s), built-in coupling off",
         {"coupling": "off", "floor": Platform(FLOOR_MOTION),
          "reward_weights": {"progress": 0.0, "abreast": 0.0, "phase": 0.0, "floor_lock": 1.0, "alive": 0.1,
                             "effort": 0.01, "fall": 10.0}}, floor_locked, "floor"),
)}


def task(name: str) -> Task:
    """The task named ``name`` (``TASKS``); ParameterError listing the tasks otherwise."""
    if not isinstance(name, str) or name not in TASKS:
        raise ParameterError(f"task must be one of {', '.join(map(repr, TASKS))}, got {name!r}")
    return TASKS[name]


def options(name: str, **overrides) -> dict:
    """The task's environment options with ``overrides`` (any ``EntrainEnv`` option) on top."""
    return {**task(name).options, **overrides}


def parallel_env(task: str, **overrides) -> EntrainEnv:
    """The task's PettingZoo Parallel environment (``overrides``: any other option)."""
    env = EntrainEnv(**options(task, **overrides))
    env.metadata = {**env.metadata, "name": TASKS[task].env_id}
    return env


def env(task: str, **overrides):
    """The task's AEC view."""
    from pettingzoo.utils import wrappers
    from pettingzoo.utils.conversions import parallel_to_aec

    return wrappers.OrderEnforcingWrapper(parallel_to_aec(parallel_env(task, **overrides)))


def vector_env(task: str, num_pairs: int = 1, threads: bool = False, **overrides) -> PairsVectorEnv:
    """The task as ``PairsVectorEnv``."""
    return PairsVectorEnv(num_pairs, threads, **options(task, **overrides))


def success(name: str, sync_block, fell: bool = False) -> bool:
    """The verdict on an episode of task ``name`` from ``analysis.sync.pair_sync``'s block of
    its two walkers over the episode's second half (a floor task: {agent:
    ``analysis.floor.walker_floor_sync``'s block}, module docstring); an episode cut short by a
    fall fails."""
    t = task(name)
    if t.judged_on == "floor":
        if not (isinstance(sync_block, dict) and sync_block
                and all(hasattr(b, "locked") and hasattr(b, "locked_fraction") for b in sync_block.values())):
            raise ParameterError(f"task {name!r} is judged on {{agent: analysis.floor.walker_floor_sync's block}}, "
                                 f"got {sync_block!r}")
    elif not (hasattr(sync_block, "locked") and hasattr(sync_block, "in_step")):
        raise ParameterError(f"success takes analysis.sync.pair_sync's block, got {sync_block!r}")
    return bool(not fell and t.success(sync_block))


def tasks_table() -> str:
    """The docs' table of tasks (docs/environment.md): name, what it asks, reward weights, success."""
    from .env import DEFAULT_REWARDS

    lines = ["| task | what the agents must do | reward weights (others 0) | success (second half of the episode) |",
             "|---|---|---|---|"]
    for t in TASKS.values():
        w = {**DEFAULT_REWARDS, **t.options.get("reward_weights", {})}
        weights = ", ".join(f"{k} {v:g}" for k, v in w.items() if v)
        doc = " ".join((t.success.__doc__ or "").split()).replace("``", "`").replace("|", "\\|")
        lines.append(f"| `{t.name}` | {t.about} | {weights} | {doc} |")
    return "\n".join(lines)
