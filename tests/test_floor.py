"""Moving floors, part 1: the floor classes (shapes, motions, validation) and the synchrony and
response measures of analysis.floor, on synthetic signals with known answers."""

import math

import numpy as np
import pytest

from entrain.analysis import floor as af
from entrain.walkers.floor import Bridge, Platform, SineMotion, TableMotion


# ---------------------------------------------------------------------------------------
# shapes


def test_platform_window_is_one_on_the_stretch_zero_off_it_and_smooth_at_the_edges():
    p = Platform(SineMotion(0.01, 1.8), start=2.0, length=4.0, ramp=0.5)
    assert p.shape(1.99) == 0.0 and p.shape(6.01) == 0.0
    assert p.shape(3.0) == 1.0 and p.shape(5.0) == 1.0
    assert p.shape(2.25) == pytest.approx(0.5) and p.shape(5.75) == pytest.approx(0.5)
    x = np.linspace(1.5, 6.5, 20001)
    w = p.shape(x)
    dw = np.diff(w) / np.diff(x)
    assert np.abs(np.diff(w)).max() < 1e-3  # no jump
    assert np.abs(np.diff(dw)).max() < 0.01  # no kink (the raised cosine has zero slope at its ends)
    assert dw.max() == pytest.approx(math.pi / (2 * 0.5), rel=1e-3)


def test_platform_without_a_start_moves_everywhere():
    p = Platform(SineMotion(0.01, 1.8))
    assert np.all(p.shape(np.array([-100.0, 0.0, 1e3])) == 1.0)


def test_simply_supported_modes_are_sines_over_the_span():
    b = Bridge(start=1.0, length=20.0, mass=1e4, frequency=1.8, modes=3)
    x = np.array([0.0, 1.0, 6.0, 11.0, 16.0, 21.0, 30.0])
    for j in range(3):
        expect = np.where((x > 1.0) & (x < 21.0), np.sin((j + 1) * np.pi * (x - 1.0) / 20.0), 0.0)
        assert np.allclose(b.shape(x, j), expect, atol=1e-12)
    assert np.allclose(b.mode_frequencies(), [1.8, 7.2, 16.2])
    assert b.static_deflection(700.0, 11.0) == pytest.approx(700.0 / (1e4 * (2 * np.pi * 1.8) ** 2))


def test_rigid_deck_has_one_mode_with_ramped_ends():
    b = Bridge(start=0.0, length=10.0, mass=5e3, frequency=2.0, shape_kind="rigid", ramp=0.5)
    assert b.shape(5.0) == 1.0 and b.shape(-0.1) == 0.0 and b.shape(0.25) == pytest.approx(0.5)


# ---------------------------------------------------------------------------------------
# motions


def _check_derivatives(motion, t):
    z, zd, zdd = motion.at(t)
    h = t[1] - t[0]
    assert np.allclose(np.gradient(z, h)[2:-2], zd[2:-2], atol=1e-3 * (np.abs(zd).max() + 1e-9))
    assert np.allclose(np.gradient(zd, h)[2:-2], zdd[2:-2], atol=2e-3 * (np.abs(zdd).max() + 1e-9))


def test_sine_motion_values_and_derivatives():
    m = SineMotion(0.02, 1.5, phase=0.3)
    z, zd, zdd = m.at(0.7)
    w = 2 * np.pi * 1.5
    assert z == pytest.approx(0.02 * math.sin(w * 0.7 + 0.3))
    assert zd == pytest.approx(0.02 * w * math.cos(w * 0.7 + 0.3))
    assert zdd == pytest.approx(-w * w * z)
    _check_derivatives(m, np.linspace(0, 3, 30001))


def test_sine_motion_onset_and_fade_are_continuous():
    m = SineMotion(0.02, 1.5, onset=2.0, fade=1.0)
    t = np.linspace(0, 5, 50001)
    z, zd, _ = m.at(t)
    assert np.all(z[t < 2.0] == 0.0)
    assert np.abs(np.diff(z)).max() < 2e-5 and np.abs(np.diff(zd)).max() < 2e-4
    assert np.allclose(z[t > 3.0], 0.02 * np.sin(2 * np.pi * 1.5 * t[t > 3.0]))
    _check_derivatives(m, t)


def test_table_motion_passes_through_its_points_with_continuous_velocity():
    ts = np.linspace(0, 2, 41)
    m = TableMotion(tuple(ts), tuple(0.01 * np.sin(2 * np.pi * ts)))
    z, _, _ = m.at(ts)
    assert np.allclose(z, 0.01 * np.sin(2 * np.pi * ts), atol=1e-15)
    t = np.linspace(0, 2, 20001)
    z, zd, _ = m.at(t)
    assert np.abs(z - 0.01 * np.sin(2 * np.pi * t)).max() < 2e-5  # cubic accuracy
    assert np.abs(np.diff(zd)).max() < 1e-4
    assert m.at(5.0) == (pytest.approx(z[-1]), 0.0, 0.0)  # at rest after the table


def test_periodic_table_repeats_and_from_function_samples():
    m = TableMotion.from_function(lambda t: 0.01 * math.sin(2 * math.pi * t), 1.0, 0.01, periodic=True)
    assert m.at(3.25)[0] == pytest.approx(0.01, abs=1e-6)
    assert m.at(7.75)[0] == pytest.approx(-0.01, abs=1e-6)


@pytest.mark.parametrize("make, field", [
    (lambda: SineMotion(float("nan"), 1.0), "motion amplitude"),
    (lambda: SineMotion(-0.01, 1.0), "motion amplitude"),
    (lambda: SineMotion(2.0, 1.0), "motion amplitude"),
    (lambda: SineMotion(0.01, 0.0), "motion frequency"),
    (lambda: SineMotion(0.01, 1.0, onset=-1), "motion onset"),
    (lambda: SineMotion(0.01, "1.0"), "motion frequency"),
    (lambda: TableMotion((0.0, 1.0, 1.0), (0, 0, 0)), "motion times"),
    (lambda: TableMotion((0.0, 1.0), (0.0,)), "motion heights"),
    (lambda: TableMotion((0.0, 1.0), (0.0, 0.1), periodic=True), "motion heights"),
    (lambda: Platform(SineMotion(0.01, 1.0), start=0.0, length=1.0, ramp=0.6), "platform ramp"),
    (lambda: Platform(SineMotion(0.01, 1.0), start=0.0), "platform length"),
    (lambda: Platform(SineMotion(0.01, 1.0), length=3.0), "platform length"),
    (lambda: Platform(0.01), "platform motion"),
    (lambda: Bridge(0, 10, mass=0, frequency=2), "bridge mass"),
    (lambda: Bridge(0, 10, mass=1e4, frequency=math.inf), "bridge frequency"),
    (lambda: Bridge(0, 10, mass=1e4, frequency=2, damping_ratio=-0.1), "bridge damping_ratio"),
    (lambda: Bridge(0, 10, mass=1e4, frequency=2, modes=0), "bridge modes"),
    (lambda: Bridge(0, 10, mass=1e4, frequency=2, modes=2, shape_kind="rigid"), "bridge modes"),
    (lambda: Bridge(0, 10, mass=1e4, frequency=2, shape_kind="cable"), "bridge shape_kind"),
    (lambda: Bridge(0, -1, mass=1e4, frequency=2), "bridge length"),
])
def test_bad_floor_values_are_named(make, field):
    with pytest.raises(ValueError, match=field):
        make()


# ---------------------------------------------------------------------------------------
# synchrony measures


def test_analytic_phase_of_a_sinusoid_is_its_argument():
    t = np.arange(0, 20, 0.005)
    f, ph = 1.7, 0.4
    theta = af.analytic_phase(t, 0.01 * np.sin(2 * np.pi * f * t + ph) + 0.003)
    inner = (t > 2) & (t < 18)  # the FFT transform's end effects
    err = af.wrap_deg(np.degrees(theta[inner] - (2 * np.pi * f * t[inner] + ph)))
    assert np.abs(err).max() < 2.0


def test_locked_events_score_full_plv_and_one_long_bout():
    f = 1.8
    tk = 0.2 + np.arange(40) / f + np.random.default_rng(0).normal(0, 0.005, 40)
    s = af.locking(tk, af.floor_phase_at(tk, frequency=f))
    assert s.plv > 0.99 and s.locked_fraction == 1.0 and s.longest_locked_bout == 40 and s.locked
    assert s.relative_phase_deg == pytest.approx(360 * f * 0.2, abs=3)


def test_a_drifting_phase_breaks_into_bouts_of_band_over_drift_events():
    f_floor, f_step = 1.8, 1.8 * (1 + 4 / 360)  # 4 degrees of drift per step
    tk = np.arange(200) / f_step
    s = af.locking(tk, af.floor_phase_at(tk, frequency=f_floor))
    assert s.plv < 0.2 and not s.locked
    assert s.longest_locked_bout in (10, 11)  # a 40-degree band holds 40/4 + 1 events
    assert s.locked_fraction > 0.98  # a drift below band/min_bout = 8 deg per step is a plateau
    tk = np.arange(200) / (1.8 * (1 + 12 / 360))  # 12 degrees per step: bouts of 4 events
    s = af.locking(tk, af.floor_phase_at(tk, frequency=f_floor))
    assert s.longest_locked_bout == 0 and s.locked_fraction == 0.0


def test_random_events_are_not_locked():
    tk = np.sort(np.random.default_rng(1).uniform(0, 100, 180))
    s = af.locking(tk, af.floor_phase_at(tk, frequency=1.8))
    assert s.plv < 0.2 and s.locked_fraction < 0.2 and not s.locked


def test_two_to_one_lock_of_steps_with_a_floor_at_the_stride_frequency():
    f_floor = 0.9  # one floor cycle per two steps: floor phases alternate by 180 degrees
    tk = np.arange(60) / (2 * f_floor)
    theta = af.floor_phase_at(tk, frequency=f_floor)
    assert af.locking(tk, theta, 1, 1).plv < 0.01
    s = af.locking(tk, theta, 1, 2)
    assert s.plv > 0.999 and s.locked and s.ratio == "1:2"


def test_touchdown_phase_from_a_recorded_floor_signal():
    # steps at 1.8 Hz, 0.05 s after each upward crossing of a recorded floor
    t = np.arange(0, 30, 0.005)
    z = 0.01 * np.sin(2 * np.pi * 1.8 * t)
    tk = 0.05 + np.arange(50) / 1.8
    theta = af.floor_phase_at(tk, t=t, z=z)
    s = af.locking(tk[(tk > 3) & (tk < 27)], theta[(tk > 3) & (tk < 27)])
    assert s.relative_phase_deg == pytest.approx(360 * 1.8 * 0.05, abs=2)


def test_order_parameter_one_for_identical_phases_near_zero_for_a_splay():
    grid = np.arange(1, 20, 0.01)
    same = [np.arange(0, 21, 1.1)] * 8
    assert np.allclose(af.order_parameter(same, grid), 1.0)
    splay = [np.arange(0, 21, 1.1) + 1.1 * i / 8 for i in range(8)]
    r = af.order_parameter(splay, grid)
    assert np.nanmax(r) < 1e-9
    # half of the walkers half a stride late: stride order 0, step order 1
    anti = [np.arange(0, 21, 1.1) + 0.55 * (i % 2) for i in range(8)]
    assert np.nanmax(af.order_parameter(anti, grid)) < 1e-9
    assert np.allclose(af.order_parameter(anti, grid, harmonic=2), 1.0)


def test_bridge_response_of_a_sinusoid():
    t = np.arange(0, 10, 0.001)
    w = 2 * np.pi * 2.0
    r = af.response(t, -0.002 + 0.01 * np.sin(w * t), -0.01 * w * w * np.sin(w * t))
    assert r["mean_displacement"] == pytest.approx(-0.002, abs=1e-6)
    assert r["rms_displacement"] == pytest.approx(0.01 / math.sqrt(2), rel=1e-3)
    assert r["peak_displacement"] == pytest.approx(0.01, rel=1e-4)
    assert r["peak_acceleration"] == pytest.approx(0.01 * w * w, rel=1e-4)


def test_ringdown_recovers_frequency_and_damping_ratio():
    t = np.arange(0, 20, 0.001)
    fn, zeta = 1.9, 0.02
    wn = 2 * np.pi * fn
    wd = wn * math.sqrt(1 - zeta ** 2)
    z = 0.01 * np.exp(-zeta * wn * t) * np.cos(wd * t)
    f_est, z_est = af.damping_from_ringdown(t, z)
    assert f_est == pytest.approx(fn, rel=1e-4) and z_est == pytest.approx(zeta, rel=1e-3)
