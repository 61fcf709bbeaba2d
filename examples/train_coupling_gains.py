"""Train nothing fancy: a (1+1) evolution strategy on two coupling gains (contact-pulse
amplitude and tonic kx) that maximizes the environment's synchronization reward, to show the
PettingZoo loop works end to end.

    python examples/train_coupling_gains.py [--iterations 12] [--seconds 20] [--seed 0]
"""

from __future__ import annotations

import argparse

import numpy as np

from entrain.coupling import Coupling, PulseRule, TonicRule
from entrain.coupling.env import parallel_env
from entrain.walkers import Start, WalkerParams

SYNC_ONLY = {"progress": 0.0, "alive": 0.0, "effort": 0.0, "fall": 10.0, "abreast": 1.0, "phase": 1.0}


def episode_return(gains, seconds, seed=0):
    """Total synchronization reward of one zero-action episode with the given gains."""
    amplitude, kx = np.maximum(gains, 0.0)
    env = parallel_env(
        coupling=Coupling(pulse=PulseRule(amplitude=float(amplitude)), tonic=TonicRule(kx=float(kx)), start=3.0),
        params=[WalkerParams(), WalkerParams().with_overrides(l1=0.52, l2=0.624)],
        starts=[Start(), Start(x=-0.4)], randomize=None, reward_weights=SYNC_ONLY,
        max_cycles=int(seconds / 0.01))
    env.reset(seed=seed)
    zero = np.zeros(4, dtype=np.float32)
    total = 0.0
    while env.agents:
        _, rewards, _, _, _ = env.step({a: zero for a in env.agents})
        total += sum(rewards.values())
    return total, env


def train(iterations=12, seconds=20.0, seed=0, start=(0.0, 0.0), sigma=1.0, log=print):
    rng = np.random.default_rng(seed)
    best = np.array(start, dtype=float)
    best_ret, _ = episode_return(best, seconds)
    history = [best_ret]
    log(f"start: pulse amplitude {best[0]:.2f}, kx {best[1]:.2f} -> return {best_ret:.2f}")
    for it in range(iterations):
        cand = np.maximum(best + sigma * rng.normal(size=2) * np.array([1.0, 4.0]), 0.0)
        ret, _ = episode_return(cand, seconds)
        if ret > best_ret:
            best, best_ret = cand, ret
            sigma *= 1.5
        else:
            sigma *= 0.8
        history.append(best_ret)
        log(f"iteration {it + 1}: tried ({cand[0]:.2f}, {cand[1]:.2f}) -> {ret:.2f}; "
            f"best ({best[0]:.2f}, {best[1]:.2f}) -> {best_ret:.2f}")
    return best, best_ret, history


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--iterations", type=int, default=12)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    train(args.iterations, args.seconds, args.seed)


if __name__ == "__main__":
    main()
