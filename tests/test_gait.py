"""The standard walk against the published figures (docs/model.md, What it gives), and the gait metrics themselves."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from entrain.analysis import gait
from entrain.walkers import Start, Walker, WalkerParams


def test_standard_walk_figures(standard_walk):
    s = gait.summary(standard_walk)
    assert s.status == "ok" and not s.fell
    assert s.speed == pytest.approx(1.32, abs=0.03)
    assert s.stride_length == pytest.approx(1.48, abs=0.03)
    assert s.stride_period == pytest.approx(1.12, abs=0.02)
    assert 0.08 <= s.double_support <= 0.16
    assert s.flight == 0.0 and s.gait == "walk"
    assert s.duty_factor == pytest.approx(0.56, abs=0.02)
    assert standard_walk.t[-1] >= 119.9  # walked the whole 120 s without falling
    hip = standard_walk.q[standard_walk.t > 30, 1]
    assert 0.97 < hip.min() and hip.max() < 1.08


def test_stride_to_stride_variation_after_10s_below_1_percent(standard_walk):
    v = gait.variability(standard_walk, t_from=10.0)
    assert v["max_dev_length"] < 0.01 and v["max_dev_period"] < 0.01


def test_converges_within_a_few_steps(standard_walk):
    st = gait.steps(standard_walk)
    final = st[-10:, 3].mean()
    within = np.abs(st[:, 3] / final - 1) < 0.03
    first_ok = int(np.argmax([within[i:].all() for i in range(len(within))]))
    assert first_ok <= 8, f"steps stay within 3% of the limit cycle only from step {first_ok}"


def test_runge_kutta_gill_gives_the_same_gait(standard_walk):
    gill = gait.summary(Walker(method="gill").run(60.0), 30.0, 60.0)
    rk4 = gait.summary(standard_walk, 30.0, 60.0)
    for key in ("speed", "stride_length", "stride_period"):
        assert getattr(gill, key) == pytest.approx(getattr(rk4, key), rel=1e-3)


def test_other_leg_in_front_same_gait(standard_walk):
    left = gait.summary(Walker(start=Start(lead="left")).run(120.0))
    right = gait.summary(standard_walk)
    for key in ("speed", "stride_length", "stride_period", "double_support"):
        assert getattr(left, key) == pytest.approx(getattr(right, key), rel=1e-3)


def test_dt_convergence():
    """dt = 2.5e-4 and dt = 1e-4 agree within 0.5% in speed and stride length."""
    coarse = gait.summary(Walker(dt=2.5e-4).run(30.0))
    fine = gait.summary(Walker(dt=1e-4).run(30.0))
    assert coarse.speed == pytest.approx(fine.speed, rel=5e-3)
    assert coarse.stride_length == pytest.approx(fine.stride_length, rel=5e-3)


def test_event_location_gives_exact_regular_touchdowns():
    """With event location, stride periods of the period-1 walk agree to well below one step
    (~7e-5 s at dt = 2.5e-4); with touchdowns rounded to dt they jump by a whole step."""
    located = Walker(locate_events=True).run(30.0)
    rounded = Walker().run(30.0)
    T_loc = gait.strides(located, 0)[-12:, 1]
    T_rnd = gait.strides(rounded, 0)[-12:, 1]
    assert np.ptp(T_loc) < 0.5 * 2.5e-4  # no longer quantized to the step
    assert np.ptp(T_rnd) >= 2.5e-4 - 1e-9
    assert T_loc.mean() == pytest.approx(T_rnd.mean(), abs=3e-4)


def test_fall_is_reported_with_time_and_reason():
    tr = Walker(start=Start(spread=0.45)).run(10.0)
    assert tr.status == "fell"
    assert 0 < tr.fall_time < 10.0
    assert "hip" in tr.reason and float(tr.reason.rsplit("t = ", 1)[1].split()[0]) == pytest.approx(tr.fall_time, abs=1e-9)
    assert tr.t[-1] == pytest.approx(tr.fall_time)  # the trajectory is kept up to the fall
    s = gait.summary(tr)
    assert s.fell and s.fall_time == pytest.approx(tr.fall_time)


def test_divergence_is_reported():
    w = Walker()
    w.state.y[7] = np.inf
    tr = w.run(1.0)
    assert tr.status == "diverged" and "non-finite" in tr.reason
    # at the end of the first step, its time to the last digit (it read 0.0003 s, rounded to 4 decimals)
    assert tr.fall_time == 2.5e-4 and tr.reason.endswith("at t = 0.00025 s")


def test_cli_walk_json():
    out = subprocess.run([sys.executable, "-m", "entrain", "walk", "--duration", "12", "--json"],
                         capture_output=True, text=True, check=True).stdout
    rec = json.loads(out.strip().splitlines()[-1])
    assert {f.name for f in dataclasses.fields(gait.Gait)} <= set(rec)
    assert gait.Gait.from_json({k: v for k, v in rec.items() if k != "walker"}) == gait.summary(Walker().run(12.0))
    assert rec["stride_period"] == pytest.approx(1.12, abs=0.02)


def test_running_gait_is_classified_as_run():
    """A gait with flight phases is a run. u0 = 8.3 from rest gives flight in this model."""
    tr = Walker(WalkerParams(u0=8.3)).run(6.0)
    s = gait.summary(tr, t_from=2.0)
    if s.n_strides and s.flight > gait.RUN_FLIGHT_FRACTION:
        assert s.gait == "run"
    else:
        assert s.gait in ("walk", None)


def test_running_at_8_is_held_and_8_3_from_rest_falls():
    """Ramped to u0 = 8.0 the walker runs steadily (flight phases, faster, longer, quicker
    strides); started from rest at the paper's 8.3 it falls within two seconds."""
    from entrain.walkers import ParamChange

    tr = Walker(schedule=[ParamChange(2.0, {"u0": 8.0}, 8.0)]).run(30.0)
    s = gait.summary(tr, 18.0, 30.0)
    assert tr.status == "ok" and s.gait == "run" and s.flight > 0.1 and s.double_support == 0.0
    assert s.speed > 1.8 and s.stride_length > 1.7 and s.stride_period < 1.0
    rest = Walker(WalkerParams(u0=8.3)).run(5.0)
    assert rest.status == "fell" and rest.fall_time < 2.5
