"""The batch engine: vectorisable sin/cos against libm, and lanes of a batch equal to the same
walkers run alone (different parameters, terrains, pushes, schedules and starts; a lane that
falls; more lanes than one block; threads)."""

import math

import numpy as np
import pytest
from numba import njit

from entrain.walkers import (Flat, ParamChange, Profile, Push, Sinusoid, Slope, Start, Walker,
                             WalkerParams, run_batch, trig)
from entrain.walkers.layout import LANES


@njit(cache=True)
def _sincos_all(x, s, c):
    for i in range(x.shape[0]):
        s[i], c[i] = trig.sincos(x[i])


def _ulp_error(got, want):
    return np.abs(got - want) / np.spacing(np.maximum(np.abs(want), np.finfo(float).tiny))


def test_sincos_within_two_ulp_of_libm():
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.uniform(-r, r, 200_000) for r in (1.0, 4.0, 50.0, 1e3, 1e5)]
                       + [np.arange(-400, 401) * (math.pi / 4), np.arange(-400, 401) * (math.pi / 4) + 1e-9,
                          [0.0, -0.0, 1e-300, -1e-20, 1e-8, math.pi / 2, math.pi, 1e5]])
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_all(x, s, c)
    want_s, want_c = np.sin(x), np.cos(x)
    # within 1e-6 of a zero of sin or cos the reduction's absolute error (< 1e-21 for |x| up
    # to 1e5) is more than an ulp of the tiny value: compare there absolutely
    for got, want in ((s, want_s), (c, want_c)):
        tiny = np.abs(want) < 1e-6
        assert _ulp_error(got[~tiny], want[~tiny]).max() <= 2.0
        assert np.abs(got[tiny] - want[tiny]).max() < 1e-21
    assert (s != want_s).mean() < 0.1  # mostly the correctly rounded value itself


def test_sincos_of_non_finite_is_nan():
    x = np.array([np.inf, -np.inf, np.nan])
    s, c = np.empty(3), np.empty(3)
    _sincos_all(x, s, c)
    assert np.isnan(s).all() and np.isnan(c).all()


def _walkers():
    """Walkers that differ in every input a lane has: 19 (one block of 16 and a partial one)."""
    base = WalkerParams()
    floors = [Flat(), Slope(0.01, start=2.0), Sinusoid(0.004, 1.3), Profile(((-1.0, 0.0), (3.0, 0.0), (8.0, 0.05))),
              Sinusoid(0.003, 0.9, start=1.0)]
    out = []
    for i in range(LANES + 3):
        kw = {}
        if i % 4 == 1:
            kw["pushes"] = [Push("trunk", (40.0, 0.0), start=3.0 + 0.1 * i, duration=0.1)]
        if i % 4 == 2:
            kw["pushes"] = [Push("swing_shank", (0.0, 15.0), start=4.0, duration=0.05)]
        if i % 5 == 3:
            kw["schedule"] = [ParamChange(time=5.0, set={"u0": 5.8}, ramp=0.5)]
        params = base.with_overrides(u0=5.3 + 0.02 * i, l1=base.body.l1 * (1.0 + 0.002 * (i % 3)))
        start = Start(x=-0.1 * i, lead="left" if i % 2 else "right", spread=0.28 + 0.001 * (i % 4))
        out.append(Walker(params, floors[i % len(floors)], start, locate_events=True, name=f"w{i}", **kw))
    # one that falls (a spread of 0.4 rad falls within a few seconds)
    out[7] = Walker(base, Flat(), Start(spread=0.45), locate_events=True, name="faller")
    return out


def _assert_same(batch_w, alone_w):
    a, b = batch_w.trajectory, alone_w.trajectory
    assert a.status == b.status and a.fall_time == b.fall_time, (batch_w.name, a.status, b.status)
    assert a.rows.shape == b.rows.shape
    np.testing.assert_allclose(a.rows, b.rows, rtol=0, atol=1e-9)
    assert a.event_rows.shape == b.event_rows.shape
    np.testing.assert_array_equal(a.event_rows[:, :3], b.event_rows[:, :3])  # times, feet, kinds
    np.testing.assert_allclose(a.event_rows, b.event_rows, rtol=0, atol=1e-9)


@pytest.mark.parametrize("threads", [False, True])
def test_lanes_equal_walkers_run_alone(threads):
    """19 walkers as one batch, each equal over 10 s to the same walker run alone (1e-9, the
    same event times), whatever its neighbours do; the faller ends only its own lane."""
    together, alone = _walkers(), _walkers()
    run_batch(together, 10.0, threads=threads)
    for w in alone:
        w.run(10.0)
    statuses = {w.trajectory.status for w in together}
    assert statuses == {"ok", "fell"}  # the faller fell; the rest walked
    assert together[7].trajectory.status == "fell" and together[7].trajectory.fall_time < 5.0
    for a, b in zip(together, alone):
        _assert_same(a, b)
        assert a.state.t == pytest.approx(10.0 if a.running else a.trajectory.fall_time)


def test_lanes_equal_alone_without_event_location():
    together = [Walker(WalkerParams(u0=5.4 + 0.05 * i), Sinusoid(0.003, 1.1 + 0.1 * i), Start(x=0.05 * i),
) for i in range(5)]
    alone = [Walker(w.params, w.terrain, w.start) for w in together]
    run_batch(together, 6.0)
    for w in alone:
        w.run(6.0)
    for a, b in zip(together, alone):
        _assert_same(a, b)
        assert np.allclose(a.trajectory.events()[:, 0] / 2.5e-4, np.round(a.trajectory.events()[:, 0] / 2.5e-4))


def test_a_full_block_without_event_location_equals_its_walkers_alone():
    """Without event location a full block is stepped, copied and checked in loops over all its
    lanes (lanes.copy_live, lanes.state_sums): 16 + 4 walkers, one that falls and one whose state
    is NaN from the start, each equal to the same walker run alone; the diverged lane ends at the end of
    its first step, and only its own lane."""
    def make():
        ws = [Walker(WalkerParams(u0=5.3 + 0.03 * i), Slope(0.01, start=1.0) if i % 2 else Flat(),
                     Start(x=0.02 * i), name=f"w{i}") for i in range(LANES + 4)]
        ws[3] = Walker(start=Start(spread=0.45), name="faller")
        ws[11].state.y[20] = np.nan
        return ws
    together, alone = make(), make()
    run_batch(together, 4.0, threads=False)
    for w in alone:
        w.run(4.0)
    diverged = together[11].trajectory
    assert diverged.status == "diverged" and diverged.fall_time == 2.5e-4  # (the check follows the step)
    assert together[3].trajectory.status == "fell"
    assert sum(w.trajectory.status == "ok" for w in together) == LANES + 2
    for a, b in zip(together, alone):
        _assert_same(a, b)


def test_batch_groups_walkers_by_integration_settings():
    """Walkers with different dt or method are batched separately, each as it would run alone."""
    ws = [Walker(dt=2.5e-4), Walker(dt=1e-4), Walker(method="gill"), Walker(dt=2.5e-4, start=Start(x=1.0))]
    alone = [Walker(dt=w.dt, method=w.method, start=w.start) for w in ws]
    run_batch(ws, 2.0)
    for w in alone:
        w.run(2.0)
    for a, b in zip(ws, alone):
        _assert_same(a, b)
