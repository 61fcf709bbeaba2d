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
  (~30 s, said on stderr), so that no ``step()`` stalls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from pettingzoo.utils import wrappers
from pettingzoo.utils.conversions import parallel_to_aec

import numbers
import sys
from pathlib import Path

from entrain.walkers import Start, Walker, WalkerParams
from entrain.walkers.layout import (ANGLE_RATE_SLOTS, ANGLE_SLOTS, HIP_RATE_SLOTS, HIP_SLOTS, HIP_X, HIP_Y,
                                    U_SLOTS)

from .system import CoupledSystem, Coupling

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
DEFAULT_RANDOMIZE = {"spread": (0.25, 0.3), "x_offset": (-0.5, 0.0), "leg_scale": (1.0, 1.04), "u0": (5.4, 5.6)}


@dataclass
class _Episode:
    last_td: np.ndarray  # (N, 2) last touchdown times
    prev_td: np.ndarray  # (N,) the right touchdown before the last
    n_events: np.ndarray  # (N,) events already seen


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
        walkers = [Walker(p, start=s, dt=self.dt, record_interval=self.control_period, name=a)
                   for p, s, a in zip(params, starts, self.possible_agents)]
        self.system = CoupledSystem(walkers, self.coupling)
        self.agents = list(self.possible_agents)
        self.cycles = 0
        self.episode += 1
        self._recorded = False
        n = self.n_walkers
        self._ep = _Episode(np.full((n, 2), -1e9), np.full(n, np.nan), np.zeros(n, dtype=int))
        obs = self._observe()
        return {a: obs[i] for i, a in enumerate(self.agents)}, {a: {} for a in self.agents}

    def step(self, actions):
        prepared = self._prepare(actions)
        self.system.run(self.control_period)
        return self._outcome(*prepared)

    def _apply_actions(self, actions):
        """Write each agent's action into its walker's supraspinal input; returns |action|²."""
        walkers = self.system.walkers
        effort = np.zeros(self.n_walkers)
        for i, w in enumerate(walkers):
            a = actions.get(self.possible_agents[i])
            w.supraspinal[:] = 0.0
            if a is None or not w.running:
                continue
            if np.size(a) != 4:
                raise ValueError(f"action of {self.possible_agents[i]} must be 4 numbers (hip, knee, ankle, "
                                 f"turn), got {np.size(a)}")
            try:
                a = np.asarray(a, dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f"action of {self.possible_agents[i]} must be 4 numbers, got {a!r}") from None
            if not np.isfinite(a).all():
                raise ValueError(f"action of {self.possible_agents[i]} must be finite, got {a.ravel().tolist()}")
            hip, knee, ankle, turn = (min(max(float(v), ACT_BOUND[0]), ACT_BOUND[1]) for v in np.ravel(a))
            s = w.supraspinal
            s[0:4] = hip
            s[4:8] = knee
            s[8:12] = ankle
            if turn >= 0:  # extensor of the right hip, flexor of the left
                s[1] += turn
                s[2] += turn
            else:
                s[3] -= turn
                s[0] -= turn
            effort[i] = hip * hip + knee * knee + ankle * ankle + turn * turn
        return effort

    def _prepare(self, actions):
        """The part of ``step`` before the physics: the actions as supraspinal inputs. Returns
        what ``_outcome`` needs (a vector environment runs many pairs' physics in between)."""
        if not self.agents:
            raise RuntimeError("step() called on a finished episode; call reset()")
        if not isinstance(actions, dict):
            raise ValueError(f"actions must be a dict agent -> action, got {type(actions).__name__}")
        unknown = [a for a in actions if a not in self.possible_agents]
        if unknown:
            raise ValueError(f"actions: unknown agent {unknown[0]!r}; agents are {self.possible_agents}")
        walkers = self.system.walkers
        x_before = np.array([w.state.y[HIP_X] for w in walkers])
        effort = self._apply_actions(actions)
        return x_before, effort, [w.running for w in walkers]

    def _outcome(self, x_before, effort, was_running):
        """The part of ``step`` after the physics: observations, rewards, ends."""
        walkers = self.system.walkers
        self.cycles += 1
        phase_reward = self._touchdowns()
        obs = self._observe()
        T = self.control_period
        rewards, terminations, truncations, infos = {}, {}, {}, {}
        any_fell = False
        for agent in self.agents:
            i = self.possible_agents.index(agent)
            w = walkers[i]
            partner = walkers[(i + 1) % self.n_walkers]
            fell = was_running[i] and not w.running
            any_fell |= not w.running
            r = (self.weights["progress"] * (w.state.y[0] - x_before[i])
                 - self.weights["abreast"] * abs(partner.state.y[0] - w.state.y[0]) * T
                 + self.weights["phase"] * phase_reward[i]
                 + (self.weights["alive"] * T if w.running else 0.0)
                 - self.weights["effort"] * effort[i] * T
                 - (self.weights["fall"] if fell else 0.0))
            rewards[agent] = float(r)
            terminations[agent] = not w.running
            truncations[agent] = self.cycles >= self.max_cycles
            infos[agent] = {"status": w.trajectory.status, "t": w.state.t,
                            **({"reason": w.trajectory.reason} if not w.running else {})}
        if any_fell and self.terminate_on_fall == "all":
            terminations = {a: True for a in terminations}
        observations = {a: obs[self.possible_agents.index(a)] for a in self.agents}
        self.agents = [a for a in self.agents if not (terminations[a] or truncations[a])]
        if not self.agents:
            self._write_recording()
        return observations, rewards, terminations, truncations, infos

    # --- observations, rewards ----------------------------------------------------------------
    def _touchdowns(self):
        """Update touchdown times from new events; the phase reward of each walker's new right
        touchdowns: cos of its phase within the partner's current stride."""
        out = np.zeros(self.n_walkers)
        ep = self._ep
        for i, w in enumerate(self.system.walkers):
            ev = w.trajectory.event_rows
            new = ev[ep.n_events[i]:]
            ep.n_events[i] = len(ev)
            for t, foot, kind in new[:, :3]:
                if kind != 1.0:
                    continue
                foot = int(foot)
                if foot == 0:
                    j = (i + 1) % self.n_walkers
                    t_p, t_pp = ep.last_td[j, 0], ep.prev_td[j]
                    if t_pp == t_pp and t_p > 0:  # partner's stride known
                        out[i] += math.cos(2 * math.pi * (t - t_p) / (t_p - t_pp))
                    ep.prev_td[i] = ep.last_td[i, 0]
                ep.last_td[i, foot] = t
        return out

    def _observe(self):
        walkers = self.system.walkers
        out = np.empty((self.n_walkers, N_OBS), dtype=np.float32)
        for i, w in enumerate(walkers):
            p = walkers[(i + 1) % self.n_walkers]
            y, yp = w.state.y, p.state.y
            t = w.state.t
            o = out[i]
            o[0:4] = y[ANGLE_SLOTS] - math.pi / 2
            o[4:8] = y[ANGLE_RATE_SLOTS]
            o[8:10] = w.state.active
            o[10:22] = np.maximum(y[U_SLOTS], 0.0)
            o[22] = y[HIP_Y] - w.terrain.height(y[HIP_X])
            o[23:25] = y[HIP_RATE_SLOTS]
            o[25:27] = yp[HIP_SLOTS] - y[HIP_SLOTS]
            o[27:29] = yp[HIP_RATE_SLOTS] - y[HIP_RATE_SLOTS]
            o[29:31] = p.state.active
            o[31:33] = np.minimum(t - self._ep.last_td[(i + 1) % self.n_walkers], 5.0)
        if not np.isfinite(out).all():  # a diverged walker: report zeros, not NaN
            np.nan_to_num(out, copy=False, nan=0.0)
        np.clip(out, OBS_LOW, OBS_HIGH, out=out)
        return out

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
    """Load (or, the first time on a machine, compile) the coupled kernel with a 2-step run, so
    that the first step() does not stall; say so when it compiles."""
    if dt in _WARM:
        return
    cache = Path(__file__).resolve().parent / "__pycache__"
    if not list(cache.glob("system.simulate_coupled-*.nbi")):
        print("entrain: compiling the simulation kernel (first use on this machine, ~30 s; later runs load it "
              "from the cache)", file=sys.stderr, flush=True)
    CoupledSystem([Walker(dt=dt, name="a"), Walker(dt=dt, start=Start(x=-0.4), name="b")], Coupling(start=0.0)).run(2 * dt)
    _WARM.add(dt)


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


def parallel_env(**kwargs) -> EntrainEnv:
    """The Parallel API environment (see the module docstring for its spaces and rewards)."""
    return EntrainEnv(**kwargs)


def env(**kwargs):
    """The AEC view of ``parallel_env``, with PettingZoo's usual wrappers."""
    aec = parallel_to_aec(parallel_env(**kwargs))
    return wrappers.OrderEnforcingWrapper(wrappers.ClipOutOfBoundsWrapper(aec))
