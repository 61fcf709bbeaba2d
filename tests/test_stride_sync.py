"""Gait-lab measures on series and event times whose answers are known: DFA on synthetic noise,
stride statistics, and synchronization per step (locked bouts, in-phase and anti-phase)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from entrain.analysis import locking, stride, sync
from entrain.walkers.layout import EV_STATE, LIFTOFF, NEVCOL, TOUCHDOWN


def _pink(n, rng):
    """1/f noise by spectral synthesis: white noise's spectrum shaped by f^(-1/2)."""
    f = np.fft.rfftfreq(n)
    spec = (rng.standard_normal(len(f)) + 1j * rng.standard_normal(len(f)))
    spec[1:] /= np.sqrt(f[1:])
    spec[0] = 0
    return np.fft.irfft(spec, n)


@pytest.mark.parametrize("kind,expected", [("white", 0.5), ("pink", 1.0), ("brown", 1.5)])
def test_dfa_gives_the_known_exponents_of_synthetic_series(kind, expected):
    rng = np.random.default_rng(1)
    alphas = []
    for _ in range(8):
        w = rng.standard_normal(2048)
        x = {"white": w, "pink": _pink(2048, rng), "brown": np.cumsum(w)}[kind]
        alphas.append(stride.dfa(x)[0])
    assert abs(np.mean(alphas) - expected) < 0.1, alphas


def test_dfa_refuses_short_or_broken_series():
    with pytest.raises(ValueError, match="at least 64"):
        stride.dfa(np.ones(10))
    with pytest.raises(ValueError, match="finite"):
        stride.dfa(np.r_[np.ones(100), np.nan])


class _Steps:
    """A trajectory made of touchdown events only (what the gait measures read)."""

    def __init__(self, right, left, t_end):
        rows = []
        for foot, times in ((0, right), (1, left)):
            for t in times:
                for kind, tt in ((TOUCHDOWN, t), (LIFTOFF, t + 0.3)):
                    r = np.zeros(NEVCOL)
                    r[:EV_STATE] = (tt, foot, kind, 1.4 * tt, 0.0)
                    rows.append(r)
        rows.sort(key=lambda r: r[0])
        self.event_rows = np.array(rows)
        self.t = np.array([0.0, t_end])


def _walker(period, phase=0.0, n=200, jitter=None):
    right = phase + period * np.arange(n)
    if jitter is not None:
        right = right + jitter
    return _Steps(right, right + period / 2, right[-1] + period)


def test_stride_statistics_of_a_known_series():
    rng = np.random.default_rng(3)
    jitter = np.cumsum(rng.normal(0, 0.01, 200))  # stride times 1.1 + N(0, 0.01) (differences)
    tr = _walker(1.1, jitter=jitter)
    out = stride.stride_dynamics(tr)
    assert out.n_strides == 199
    assert abs(out.stride_time_mean - 1.1) < 0.003
    assert abs(out.stride_time_sd - 0.01) < 0.002
    assert abs(out.dfa_alpha - 0.5) < 0.2


def test_a_pair_stepping_together_is_synchronized_the_whole_trial_in_one_bout():
    a, b = _walker(1.1), _walker(1.1, phase=0.03)  # 20° of a 0.55 s step
    out = sync.human_sync(a, b, 0.0, 200.0)
    assert out.percent_synchronized == 100.0 and out.n_bouts == 1
    assert out.in_phase_share == 1.0 and out.anti_phase_share == 0.0


def test_anti_phase_is_synchronized_and_classified_as_such():
    a, b = _walker(1.1), _walker(1.1, phase=0.55 + 0.02)  # b's right lands with a's left
    out = sync.human_sync(a, b, 0.0, 200.0)
    assert out.percent_synchronized == 100.0
    assert out.anti_phase_share == 1.0 and out.in_phase_share == 0.0


def test_a_drifting_pair_is_synchronized_only_while_its_phase_passes_zero():
    """Step periods 0.55 and 0.56 s: the step phase slips by ~6.5° a step, through the ±30°
    band (60° of 360°) in ~9 steps of every ~55: about a sixth of the steps are synchronized,
    in bouts of ~9 steps — a slow drift is not a lock (phase plateaus would count it all)."""
    a, b = _walker(1.1), _walker(1.12)
    out = sync.human_sync(a, b, 0.0, 200.0)
    assert 10.0 < out.percent_synchronized < 25.0
    assert 7 <= out.mean_bout_steps <= 11
    assert sum(n for _, n in locking.bouts(sync.step_relative_phase(a, b)[1], 40.0, 3)) > 0.9 * out.n_steps


def test_near_bouts_are_runs_inside_the_band_around_a_phase():
    psi = [0, 10, -20, 40, 5, 5, 5, 5, 170, 175, 179, -178, 0]
    assert locking.near_bouts(psi, 0.0, 30.0, 3) == [(0, 3), (4, 4)]
    assert locking.near_bouts(psi, 180.0, 30.0, 3) == [(8, 4)]  # wraps through ±180


def test_bouts_are_plateaus_of_at_least_the_minimum_length():
    psi = [0, 1, 2, 3, 4, 5, 100, 101, 102, 200, 201, 202, 203, 204, 205, 206, 300, 301]
    assert locking.bouts(psi, 40.0, 3) == [(0, 6), (6, 3), (9, 7)]
    assert locking.bouts(psi, 40.0, 5) == [(0, 6), (9, 7)]
    assert sum(locking.plateau_bouts(psi, 40.0)) == len(psi)
