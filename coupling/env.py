"""A PettingZoo Parallel environment: walkers as agents for multi-agent research.

    from entrain.coupling.env import parallel_env
    env = parallel_env(coupling="on")          # or pettingzoo.make("parallel", "entrain/two_walkers-v0")
    obs, infos = env.reset(seed=0)
    obs, rewards, terminations, truncations, infos = env.step({a: env.action_space(a).sample() for a in env.agents})

Agents ``walker_0`` … ``walker_{N-1}``, each a full body + CPG. Each environment step advances
the physics by ``control_period`` (default 10 ms = 40 RK4 steps); the built-in coupling of
``coupling.system`` acts at every physics step underneath.

**Actions** (float32 Box of 4, per agent): supraspinal inputs added to the tonic drive,
  [0] Δu0 of the hip neurons 1–4, [1] Δu0 of the knee neurons 5–8, [2] Δu0 of the ankle
  neurons 9–12, each in [−2, 2]; [3] a hip pulse in [−2, 2]: positive adds it to y2 and y3
  (the right-stance pair), negative adds its size to y4 and y1 (the left-stance pair).
**Observations** (float32 Box of 33, per agent; values are clipped to the bounds):
  [0:4] own thigh and shank angles − π/2 (x5, x8, x11, x14; ±π), [4:8] their rates (±30 rad/s),
  [8:10] own contact flags (0/1), [10:22] own neural outputs y1..y12 (0..20),
  [22] hip height above the floor (−2..3 m), [23:25] hip velocity (±10 m/s),
  [25:27] partner's hip position relative to own (±50 m), [27:29] partner's hip velocity
  relative to own (±10 m/s), [29:31] partner's contact flags, [31:33] seconds since the
  partner's last right / left touchdown (0..5, 5 if none). The partner of walker i is walker
  i + 1 (mod N).
  ``OBS_NAMES`` names the 33 entries in this order (``OBS_LOW``/``OBS_HIGH`` are their bounds).
**State** (``state()``): all agents' observations concatenated (for centralized critics).
**Rewards** per step, weights in ``reward_weights`` (defaults): progress (1.0 per metre the hip
  moved forward), abreast (−1.0 per metre of |Δx| to the partner, per second), phase (0.5 ×
  cos of the relative phase, at each own right touchdown), alive (0.1 per second walking),
  effort (−0.01 × |action|² per second), fall (−10 once).
**Ends**: a fall terminates that agent, and the episode for all when ``terminate_on_fall`` is
  "all" (default); ``max_cycles`` steps (default 3000 = 30 s) truncate it.
**Seeding**: ``reset(seed)`` draws, within ``randomize`` ranges (defaults below): each walker's
  start spread, its start offset behind walker_0, its leg-length scale and u0. Same seed, same
  episode. ``randomize=None`` keeps the given ``params``/``starts`` exactly.
**Recording**: ``rerun_path="run.rrd"`` writes every episode as its own Rerun recording,
  run-0001.rrd, run-0002.rrd, ... (each with a fresh recording id; open them together with
  ``rerun run-*.rrd``); ``recorder`` takes any callable (episode number, [(agent, Trajectory)],
  terrain, coupling signals) instead. ``render_fps`` is the control rate (100 at 10 ms).
**First use**: the first ``reset()`` compiles the simulation kernel when it is not cached yet
  (up to a minute, said on stderr), so that no ``step()`` stalls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from gymnasium import spaces
from numba import njit
from pettingzoo import ParallelEnv
from pettingzoo.utils import wrappers
from pettingzoo.utils.conversions import parallel_to_aec

import numbers
import sys
from pathlib import Path

from entrain.walkers import Start, Walker, WalkerParams
from entrain.walkers import terrain
from entrain.walkers import jitcache
from entrain.walkers.layout import HIP_VX, HIP_X, HIP_Y, NNEURON, RUNNING, STATUS_NAMES, THIGH_R, THIGH_R_RATE, U
from entrain.walkers.terrain import Flat, terrain_height

from .system import CoupledBatch, CoupledSystem, Coupling

jitcache.watch(__file__, terrain.__file__)

N_OBS = 33
OBS_NAMES = (("R thigh angle", "L thigh angle", "R shank angle", "L shank angle")  # x5, x8, x11, x14 − π/2 (rad)
             + ("R thigh rate", "L thigh rate", "R shank rate", "L shank rate")  # rad/s
             + ("R foot contact", "L foot contact")  # 0/1
             + tuple(f"{side} {joint} {role} y{2 * k + r + 1}"  # neural outputs y1..y12
                     for k, (side, joint) in enumerate([("R", "hip"), ("L", "hip"), ("R", "knee"), ("L", "knee"),
                                                        ("R", "ankle"), ("L", "ankle")])
                     for r, role in enumerate(("flexor", "extensor")))
             + ("hip height", "hip vx", "hip vy")  # m above the floor, m/s
             + ("partner dx", "partner dy", "partner dvx", "partner dvy")  # partner's hip relative to own (m, m/s)
             + ("partner R contact", "partner L contact")
             + ("s since partner R touchdown", "s since partner L touchdown"))  # 0..5 s
assert len(OBS_NAMES) == N_OBS
OBS_LOW = np.array([-math.pi] * 4 + [-30.0] * 4 + [0.0] * 2 + [0.0] * 12 + [-2.0] + [-10.0] * 2
                   + [-50.0] * 2 + [-10.0] * 2 + [0.0] * 2 + [0.0] * 2, dtype=np.float32)
OBS_HIGH = np.array([math.pi] * 4 + [30.0] * 4 + [1.0] * 2 + [20.0] * 12 + [3.0] + [10.0] * 2
                    + [50.0] * 2 + [10.0] * 2 + [1.0] * 2 + [5.0] * 2, dtype=np.float32)
ACT_BOUND = (-2.0, 2.0)
ACT_LOW = np.full(4, ACT_BOUND[0], dtype=np.float32)
ACT_HIGH = np.full(4, ACT_BOUND[1], dtype=np.float32)

DEFAULT_REWARDS = {"progress": 1.0, "abreast": 1.0, "phase": 0.5, "alive": 0.1, "effort": 0.01, "fall": 10.0}
REWARD_ORDER = ("progress", "abreast", "phase", "alive", "effort", "fall")  # as ``_score`` reads them
DEFAULT_RANDOMIZE = {"spread": (0.25, 0.3), "x_offset": (-0.5, 0.0), "leg_scale": (1.0, 1.04), "u0": (5.4, 5.6)}


FLOOR = Flat()  # the environment's walkers walk on level ground


@dataclass
class _Episodes:
    """The running episodes of P copies of the environment (one for ``EntrainEnv``, one per
    pair for the vector environment), as arrays over (copy, walker): what a step reads and
    updates, so that it is computed for all copies at once."""

    last_td: np.ndarray  # (P, N, 2) last touchdown times
    prev_td: np.ndarray  # (P, N) the right touchdown before the last
    n_events: np.ndarray  # (P, N) events already seen
    alive: np.ndarray  # (P, N) bool: the agent is still in the episode
    cycles: np.ndarray  # (P,) steps taken
    supraspinal: np.ndarray  # (P, N, 12) the walkers' supraspinal inputs (their ``supraspinal`` are these rows)

    @classmethod
    def new(cls, copies: int, n: int) -> "_Episodes":
        return cls(np.full((copies, n, 2), -1e9), np.full((copies, n), np.nan), np.zeros((copies, n), dtype=np.int64),
                   np.zeros((copies, n), dtype=bool), np.zeros(copies, dtype=np.int64), np.zeros((copies, n, 12)))

    def start(self, p: int) -> None:
        self.last_td[p], self.prev_td[p], self.n_events[p] = -1e9, np.nan, 0
        self.alive[p], self.cycles[p], self.supraspinal[p] = True, 0, 0.0


@njit(cache=True, error_model="numpy")
def _inputs(actions, given, supraspinal, effort):
    """Supraspinal inputs (K, 12) and |action|² (K,) of actions (K, 4), clamped to the action
    bounds; rows not ``given`` (no action, or the walker is down) get zeros."""
    lo, hi = ACT_BOUND
    for k in range(actions.shape[0]):
        s = supraspinal[k]
        if not given[k]:
            s[:] = 0.0
            effort[k] = 0.0
            continue
        hip = min(max(actions[k, 0], lo), hi)
        knee = min(max(actions[k, 1], lo), hi)
        ankle = min(max(actions[k, 2], lo), hi)
        turn = min(max(actions[k, 3], lo), hi)
        for c in range(4):
            s[c], s[4 + c], s[8 + c] = hip, knee, ankle
        if turn >= 0:  # extensor of the right hip, flexor of the left
            s[1] += turn
            s[2] += turn
        else:
            s[3] -= turn
            s[0] -= turn
        effort[k] = hip * hip + knee * knee + ankle * ankle + turn * turn


@njit(cache=True, error_model="numpy")
def _observe(Y, C, T, n, last_td, code, tp, px, py, low, high, obs):
    """Observations obs (K, N_OBS) of K walkers in groups of n (walker k's partner: the next in
    its group) from their states Y (K, NSTATE), contact flags C (K, 2), clocks T (K,) and last
    touchdown times (K, 2), on the floor (code, tp, px, py); within the bounds low, high."""
    for k in range(obs.shape[0]):
        j = k - k % n + (k % n + 1) % n
        y, yp, o = Y[k], Y[j], obs[k]
        for c in range(4):
            o[c] = y[THIGH_R + c] - math.pi / 2
            o[4 + c] = y[THIGH_R_RATE + c]
        for f in range(2):
            o[8 + f] = C[k, f]
            o[29 + f] = C[j, f]
        for c in range(NNEURON):
            o[10 + c] = max(y[U + c], 0.0)
        o[22] = y[HIP_Y] - terrain_height(y[HIP_X], code, tp, px, py)
        for c in range(2):
            o[23 + c] = y[HIP_VX + c]
            o[25 + c] = yp[HIP_X + c] - y[HIP_X + c]
            o[27 + c] = yp[HIP_VX + c] - y[HIP_VX + c]
            o[31 + c] = min(T[k] - last_td[j, c], 5.0)
        for c in range(N_OBS):  # a diverged walker reports zeros, not NaN; then the bounds
            v = o[c]
            if v != v:
                v = 0.0
            o[c] = min(max(v, low[c]), high[c])


@njit(cache=True, error_model="numpy")
def _score(x, status, n, x_before, effort, was_running, alive, phase, w, period, terminate_all, term):
    """Rewards (K,) of K walkers in groups of n after a step, from their hip x before and now,
    statuses, |action|², phase rewards (weights w: progress, abreast, phase, alive, effort, fall;
    per ``period`` s); term (K,) receives whether each agent is terminated (its walker is down,
    or, with ``terminate_all``, an agent in its group still in went down)."""
    K = x.shape[0]
    r = np.empty(K)
    for k in range(K):
        j = k - k % n + (k % n + 1) % n
        running = status[k] == RUNNING
        v = w[0] * (x[k] - x_before[k])
        v = v - w[1] * abs(x[j] - x[k]) * period
        v = v + w[2] * phase[k]
        v = v + (w[3] * period if running else 0.0)
        v = v - w[4] * effort[k] * period
        v = v - (w[5] if was_running[k] and not running else 0.0)
        r[k] = v
        term[k] = not running
    if terminate_all:
        for g in range(0, K, n):
            down = False
            for k in range(g, g + n):
                down |= alive[k] and term[k]
            if down:
                term[g:g + n] = True
    return r


def _observations(Y, C, T, n, last_td) -> np.ndarray:
    """``_observe`` of K walkers (arrays as there): (K, N_OBS) float32."""
    obs = np.empty((len(Y), N_OBS), dtype=np.float32)
    _observe(Y, C, T, n, last_td, *FLOOR.packed(), OBS_LOW, OBS_HIGH, obs)
    return obs


def _touchdowns(batch, eps: _Episodes) -> np.ndarray:
    """Update touchdown times from new events; the phase reward (P, N) of each walker's new
    right touchdowns: cos of its phase within the partner's current stride."""
    P, N = eps.n_events.shape
    out = np.zeros((P, N))
    counts = batch.event_count().reshape(P, N)
    for k in np.flatnonzero(counts > eps.n_events):  # walker k = p * N + i, in order
        p, i = divmod(int(k), N)
        new = batch.events_since(k, eps.n_events[p, i])
        eps.n_events[p, i] = counts[p, i]
        last_td, prev_td = eps.last_td[p], eps.prev_td[p]
        for t, foot, kind in new[:, :3]:
            if kind != 1.0:
                continue
            foot = int(foot)
            if foot == 0:
                j = (i + 1) % N
                t_p, t_pp = last_td[j, 0], prev_td[j]
                if t_pp == t_pp and t_p > 0:  # partner's stride known
                    out[p, i] += math.cos(2 * math.pi * (t - t_p) / (t_p - t_pp))
                prev_td[i] = last_td[i, 0]
            last_td[i, foot] = t
    return out


def _step(cfg: "EntrainEnv", cb: CoupledBatch, eps: _Episodes, actions: np.ndarray):
    """One step of P copies of the environment whose walkers are the batch ``cb``'s (copy p:
    walkers p * N ...): actions (P, N, 4) of the agents still in (``eps.alive``). Returns
    observations (P, N, N_OBS), rewards, terminations, truncations (P, N; meaningful where an
    agent was in), and the walkers' clocks and statuses (P, N)."""
    P, N = eps.alive.shape
    b = cb.batch
    alive = eps.alive.ravel()
    was_running = b.statuses() == RUNNING
    effort = np.empty(P * N)
    _inputs(actions.reshape(P * N, 4), alive & was_running, eps.supraspinal.reshape(P * N, 12), effort)
    x_before = b.states()[:, HIP_X]
    cb.run(cfg.control_period)
    eps.cycles += 1
    phase = _touchdowns(b, eps)
    Y, T, status = b.states(), b.times(), b.statuses()
    obs = _observations(Y, b.contacts(), T, N, eps.last_td.reshape(P * N, 2))
    term = np.empty(P * N, dtype=np.bool_)
    r = _score(Y[:, HIP_X], status, N, x_before, effort, was_running, alive, phase.ravel(), cfg._weights,
               cfg.control_period, cfg.terminate_on_fall == "all", term)
    trunc = (eps.cycles >= cfg.max_cycles)[:, None].repeat(N, axis=1)
    return obs.reshape(P, N, N_OBS), r.reshape(P, N), term.reshape(P, N), trunc, T.reshape(P, N), status.reshape(P, N)


def _infos(walkers, T, status) -> list[dict]:
    """Each walker's info: status ("ok", "fell", "diverged"), clock, and why it stopped."""
    return [{"status": STATUS_NAMES[s], "t": float(t), **({"reason": w.trajectory.reason} if s != RUNNING else {})}
            for w, t, s in zip(walkers, T, status)]


class EntrainEnv(ParallelEnv):
    metadata = {"name": "entrain/two_walkers-v0", "render_modes": ["rgb_array"], "render_fps": 25,
                "is_parallelizable": True}

    def __init__(self, n_walkers: int = 2, control_period: float = 0.01, max_cycles: int = 3000,
                 coupling: str | Coupling | None = "on", params: list[WalkerParams] | None = None,
                 starts: list[Start] | None = None, randomize: dict | None = DEFAULT_RANDOMIZE,
                 reward_weights: dict | None = None, terminate_on_fall: str = "all", dt: float = 2.5e-4,
                 render_mode: str | None = None, rerun_path: str | None = None, recorder=None):
        if isinstance(n_walkers, bool) or not isinstance(n_walkers, numbers.Integral) or n_walkers < 2:
            raise ValueError(f"n_walkers must be an integer >= 2, got {n_walkers!r}")
        if isinstance(max_cycles, bool) or not isinstance(max_cycles, numbers.Integral) or max_cycles < 1:
            raise ValueError(f"max_cycles must be an integer >= 1, got {max_cycles!r}")
        for name, v in (("control_period", control_period), ("dt", dt)):
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) or v <= 0:
                raise ValueError(f"{name} must be a positive finite number, got {v!r}")
        for name, given in (("params", params), ("starts", starts)):
            if given is not None and len(given) != n_walkers:
                raise ValueError(f"{name} must have one entry per walker ({n_walkers}), got {len(given)}")
        unknown = set(randomize or {}) - set(DEFAULT_RANDOMIZE)
        if unknown:
            raise ValueError(f"randomize: unknown keys {sorted(unknown)}; known: {sorted(DEFAULT_RANDOMIZE)}")
        for k, w in (reward_weights or {}).items():
            if isinstance(w, bool) or not isinstance(w, numbers.Real) or not math.isfinite(w):
                raise ValueError(f"reward_weights[{k!r}] must be a finite number, got {w!r}")
        if recorder is not None and rerun_path is not None:
            raise ValueError("give rerun_path or recorder, not both")
        if recorder is not None and not callable(recorder):
            raise ValueError(f"recorder must be callable (episode, runs, terrain, coupling signals), got {recorder!r}")
        steps = control_period / dt
        if control_period <= 0 or abs(steps - round(steps)) > 1e-9:
            raise ValueError(f"control_period ({control_period}) must be a positive multiple of dt ({dt})")
        if terminate_on_fall not in ("all", "agent"):
            raise ValueError("terminate_on_fall must be 'all' or 'agent'")
        if render_mode not in (None, "rgb_array", "human"):
            raise ValueError(f"render_mode must be None, 'rgb_array' or 'human', got {render_mode!r}")
        unknown = set(reward_weights or {}) - set(DEFAULT_REWARDS)
        if unknown:
            raise ValueError(f"unknown reward weights {sorted(unknown)}; known: {sorted(DEFAULT_REWARDS)}")
        self.n_walkers, self.control_period, self.max_cycles, self.dt = n_walkers, control_period, max_cycles, dt
        self.coupling = Coupling() if coupling == "on" else (None if coupling in ("off", None) else coupling)
        self.base_params = list(params) if params else [WalkerParams()] * n_walkers
        self.base_starts = list(starts) if starts else [Start(x=-0.4 * i) for i in range(n_walkers)]
        self.randomize = None if randomize is None else {**DEFAULT_RANDOMIZE, **randomize}
        self.weights = {**DEFAULT_REWARDS, **(reward_weights or {})}
        self._weights = np.array([float(self.weights[k]) for k in REWARD_ORDER])
        self.terminate_on_fall = terminate_on_fall
        self.render_mode, self.rerun_path = render_mode, rerun_path
        self.metadata = {**self.metadata, "render_fps": round(1.0 / control_period)}  # one frame per step
        if rerun_path is not None:
            from entrain.recording.rerun import EpisodeRecordings

            recorder = EpisodeRecordings(rerun_path)
        self.recorder = recorder
        self.episode = 0  # episodes begun (reset calls)
        self._recorded = True  # the current episode's recording is written (or there is none)
        self.possible_agents = [f"walker_{i}" for i in range(n_walkers)]
        self.agents: list[str] = []
        self._obs_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        self._act_space = spaces.Box(ACT_LOW, ACT_HIGH, dtype=np.float32)
        self.state_space = spaces.Box(np.tile(OBS_LOW, n_walkers), np.tile(OBS_HIGH, n_walkers), dtype=np.float32)
        self._rng = np.random.default_rng()
        self.system: CoupledSystem | None = None
        self._eps, self._row = _Episodes.new(1, n_walkers), 0  # a vector environment gives each pair a row of its own

    @property
    def cycles(self) -> int:
        """Steps taken in this episode."""
        return int(self._eps.cycles[self._row])

    def observation_space(self, agent):
        return self._obs_space

    def action_space(self, agent):
        return self._act_space

    # --- episode ----------------------------------------------------------------------------
    def reset(self, seed=None, options=None):
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0):
            raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"options must be a dict or None, got {type(options).__name__}")
        if options:  # PettingZoo's API test passes {"options": 1} and requires reset to accept it
            import warnings

            warnings.warn(f"reset(options=...): unknown keys {sorted(map(str, options))} ignored; reset takes none "
                          "(set randomize, params and starts on the environment)", stacklevel=2)
        _warm_up(self.dt)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
            for i, a in enumerate(self.possible_agents):
                self._act_space.seed(seed + i)
        self._write_recording()
        params, starts = list(self.base_params), list(self.base_starts)
        if self.randomize is not None:
            r = self.randomize
            for i in range(self.n_walkers):
                scale = self._rng.uniform(*r["leg_scale"]) if i else 1.0
                p = params[i].with_overrides(l1=params[i].body.l1 * scale, l2=params[i].body.l2 * scale,
                                             u0=self._rng.uniform(*r["u0"]))
                params[i] = p
                x = 0.0 if i == 0 else starts[i].x + self._rng.uniform(*r["x_offset"])
                starts[i] = replace(starts[i], x=x, spread=self._rng.uniform(*r["spread"]))
        walkers = [Walker(p, FLOOR, s, dt=self.dt, record_interval=self.control_period, name=a)
                   for p, s, a in zip(params, starts, self.possible_agents)]
        self._eps.start(self._row)
        for w, s in zip(walkers, self._eps.supraspinal[self._row]):
            w.supraspinal = s  # the episode's row: a step writes every walker's input at once
        self.system = CoupledSystem(walkers, self.coupling)
        self.agents = list(self.possible_agents)
        self.episode += 1
        self._recorded = False
        obs = self._observe()
        return {a: obs[i] for i, a in enumerate(self.agents)}, {a: {} for a in self.agents}

    def step(self, actions):
        if not self.agents:
            raise RuntimeError("step() called on a finished episode; call reset()")
        if not isinstance(actions, dict):
            raise ValueError(f"actions must be a dict agent -> action, got {type(actions).__name__}")
        unknown = [a for a in actions if a not in self.possible_agents]
        if unknown:
            raise ValueError(f"actions: unknown agent {unknown[0]!r}; agents are {self.possible_agents}")
        A = np.zeros((1, self.n_walkers, 4))
        for i, agent in enumerate(self.possible_agents):
            a = actions.get(agent)
            if a is not None and self.system.walkers[i].running:
                A[0, i] = _checked_action(agent, a)
        alive = self._eps.alive[self._row].tolist()
        obs, r, term, trunc, T, status = _step(self, self.system.batch(), self._eps, A)
        idx = [i for i, live in enumerate(alive) if live]
        agents = [self.possible_agents[i] for i in idx]
        infos = _infos([self.system.walkers[i] for i in idx], T[0, idx], status[0, idx])
        r, term, trunc = r[0].tolist(), term[0].tolist(), trunc[0].tolist()
        observations = {a: obs[0, i] for a, i in zip(agents, idx)}
        rewards = {a: r[i] for a, i in zip(agents, idx)}
        terminations = {a: term[i] for a, i in zip(agents, idx)}
        truncations = {a: trunc[i] for a, i in zip(agents, idx)}
        out = [i for i in idx if term[i] or trunc[i]]
        if out:
            self._eps.alive[self._row, out] = False
            self.agents = [a for a, i in zip(agents, idx) if not (term[i] or trunc[i])]
            if not self.agents:
                self._write_recording()
        return observations, rewards, terminations, truncations, dict(zip(agents, infos))

    def _observe(self):
        """Observations (N, N_OBS) now, from the walkers' states."""
        walkers = self.system.walkers
        states = [w.state for w in walkers]
        return _observations(np.array([s.y for s in states]), np.array([s.active for s in states], dtype=float),
                             np.array([s.t for s in states]), self.n_walkers, self._eps.last_td[self._row])

    def state(self):
        return self._observe().ravel()

    # --- output -------------------------------------------------------------------------------
    def render(self):
        """rgb_array: the walkers' stick figures as an image. "human" has no window here (it is
        accepted, as PettingZoo's tools construct it, and warns); use rgb_array or rerun_path."""
        if self.render_mode == "human":
            import warnings

            warnings.warn("entrain has no window for render_mode='human'; use 'rgb_array' or rerun_path", stacklevel=2)
            return None
        if self.render_mode != "rgb_array" or self.system is None:
            return None
        return render_rgb(self.system.walkers)

    def _write_recording(self):
        """Hand the episode to the recorder once (at its end, or at reset/close if cut short)."""
        if self.recorder is not None and self.system is not None and self.cycles and not self._recorded:
            self._recorded = True
            runs = [(w.name, w.trajectory) for w in self.system.walkers]
            self.recorder(self.episode, runs, self.system.walkers[0].terrain, self.system.signals)

    def close(self):
        self._write_recording()
        self.recorder = None


_WARM = set()  # dt values whose compiled code is loaded in this process


def _warm_up(dt: float) -> None:
    """Load (or, the first time on a machine, compile) the coupled kernel and the step's own
    compiled functions with a one-step episode of a throwaway environment, so that the
    first step() does not stall; say so when it compiles."""
    if dt in _WARM:
        return
    _WARM.add(dt)
    cache = Path(__file__).resolve().parent / "__pycache__"
    if not list(cache.glob("system.simulate_coupled-*.nbi")):
        print("entrain: compiling the simulation kernel (first use on this machine, up to a minute; later runs load it "
              "from the cache)", file=sys.stderr, flush=True)
    env = EntrainEnv(dt=dt, control_period=dt, randomize=None)
    env.reset()
    env.step({a: np.zeros(4, dtype=np.float32) for a in env.possible_agents})


def render_rgb(walkers, width=640, height=240) -> np.ndarray:
    """Stick figures of the walkers (one row each), as an (H, W, 3) uint8 image."""
    from entrain.walkers.kinematics import joints

    img = np.full((height, width, 3), 255, dtype=np.uint8)
    n = len(walkers)
    row_h = height // n
    x_mid = np.mean([w.state.y[0] for w in walkers])
    scale = row_h / 1.3  # pixels per metre
    colors = [(210, 60, 40), (40, 90, 210)]

    def to_px(p, row):
        return (width / 2 + (p[0] - x_mid) * scale, row_h * (row + 1) - 4 - p[1] * scale)

    for row, w in enumerate(walkers):
        y0 = row_h * (row + 1) - 4
        img[min(height - 1, y0), :] = (120, 120, 120)
        hip, kr, ar, kl, al = joints(w.state.y[:6], w.params.body)
        for (knee, ank), c in zip(((kr, ar), (kl, al)), colors):
            for a, b in ((hip, knee), (knee, ank)):
                pa, pb = to_px(a, row), to_px(b, row)
                for s in np.linspace(0, 1, 60):
                    px = int(round(pa[0] + s * (pb[0] - pa[0])))
                    py = int(round(pa[1] + s * (pb[1] - pa[1])))
                    if 0 <= px < width and 0 <= py < height:
                        img[max(0, py - 1):py + 2, max(0, px - 1):px + 2] = c
    return img


def _checked_action(agent: str, a) -> np.ndarray:
    """An agent's action as 4 finite floats, or a ValueError naming the agent."""
    if not (isinstance(a, np.ndarray) and a.shape == (4,) and a.dtype.kind == "f"):  # (the usual: checked fast)
        if np.size(a) != 4:
            raise ValueError(f"action of {agent} must be 4 numbers (hip, knee, ankle, turn), got {np.size(a)}")
        try:
            a = np.asarray(a, dtype=float).ravel()
        except (TypeError, ValueError):
            raise ValueError(f"action of {agent} must be 4 numbers, got {a!r}") from None
    if not math.isfinite(a.sum()) and not np.isfinite(a).all():
        raise ValueError(f"action of {agent} must be finite, got {a.astype(float).tolist()}")
    return a


def parallel_env(**kwargs) -> EntrainEnv:
    """The Parallel API environment (see the module docstring for its spaces and rewards)."""
    return EntrainEnv(**kwargs)


def env(**kwargs):
    """The AEC view of ``parallel_env``, with PettingZoo's usual wrappers."""
    aec = parallel_to_aec(parallel_env(**kwargs))
    return wrappers.OrderEnforcingWrapper(wrappers.ClipOutOfBoundsWrapper(aec))
