"""Snapshot / restore (walkers.snapshot): a run stopped half way, snapshotted, written to a file
and read back, restored into a freshly built system and run on gives the numbers of the
uninterrupted run, bit for bit — for a walker, a noisy walker, a coupled pair and a pair on a
moving floor (platform, bridge). A snapshot is plain data and a foreign one is refused."""

import numpy as np
import pytest

from entrain.coupling import CoupledSystem, Coupling
from entrain.coupling.floor import FloorSystem
from entrain.walkers import ParamChange, Push, Start, Walker, WalkerParams
from entrain.walkers.floor import Bridge, Platform, SineMotion
from entrain.walkers.snapshot import Snapshot

T = 4.0
NOISY = dict(neural_sd=0.05, neural_tau=0.02, drive_sd=0.05, drive_octaves=2, motor_sd=0.5, motor_cv=0.01,
             sense_sd=0.02, sense_jitter=0.003, noise_start=1.0)


def _walkers(noisy, floor=False):
    p = WalkerParams().with_overrides(noise_seed=7, **NOISY) if noisy else WalkerParams()
    q = WalkerParams().with_overrides(u0=5.7, noise_seed=8, **(NOISY if noisy else {}))
    kw = dict(record_interval=0.01, locate_events=not floor)
    return [Walker(p, name="a", **kw), Walker(q, start=Start(x=-0.4, lead="left"), name="b", **kw)]


def _single(noisy):
    return _walkers(noisy)[0]


def _pair(noisy):
    return CoupledSystem(_walkers(noisy), Coupling(start=1.0))


def _platform(noisy):
    return FloorSystem(_walkers(noisy, floor=True), Platform(SineMotion(0.01, 1.8)), Coupling(start=1.0))


def _bridge(noisy):
    return FloorSystem(_walkers(noisy, floor=True), Bridge(start=-1.0, length=20.0, mass=2e3, frequency=1.8, modes=2))


SYSTEMS = {"walker": _single, "pair": _pair, "platform": _platform, "bridge": _bridge}


def _walkers_of(system):
    return [system] if isinstance(system, Walker) else system.walkers


def _through_a_file(snap, tmp_path):
    path = tmp_path / "snap.npz"
    path.write_bytes(Snapshot.to_bytes([snap], {"note": "x"}))
    (back,), extra = Snapshot.from_file(path)
    assert extra == {"note": "x"}
    return back


@pytest.mark.parametrize("noisy", [False, True], ids=["still", "noisy"])
@pytest.mark.parametrize("kind", list(SYSTEMS))
def test_a_run_restored_half_way_goes_on_bit_for_bit(kind, noisy, tmp_path):
    whole = SYSTEMS[kind](noisy)
    whole.run(T)
    half = SYSTEMS[kind](noisy)
    half.run(T / 2)
    snap = _through_a_file(half.snapshot(), tmp_path)
    fresh = SYSTEMS[kind](noisy)
    fresh.restore(snap)
    fresh.run(T / 2)
    for a, b in zip(_walkers_of(whole), _walkers_of(fresh)):
        assert a.trajectory.status == b.trajectory.status == "ok"
        assert b.state.t == a.state.t == T
        for field in ("y", "anchors", "active", "noise"):
            assert np.array_equal(getattr(a.state, field), getattr(b.state, field)), field
        assert bool(np.any(a.state.noise != 0)) == noisy  # the OU states went on
        later = a.trajectory.rows[a.trajectory.rows[:, 0] >= T / 2]
        assert len(later) > 100 and np.array_equal(later, b.trajectory.rows)
        ev = a.trajectory.event_rows
        assert len(b.trajectory.event_rows) > 2 and np.array_equal(ev[ev[:, 0] >= T / 2], b.trajectory.event_rows)
    if kind != "walker":
        assert np.array_equal(whole.snapshot().arrays["last_td"], fresh.snapshot().arrays["last_td"])
        assert np.array_equal(whole.snapshot().arrays["vs"], fresh.snapshot().arrays["vs"])
        for n in whole.names:
            s = whole.signals[n]
            assert np.array_equal(s[s[:, 0] >= T / 2], fresh.signals[n])
    if kind in ("platform", "bridge"):
        assert np.array_equal(whole.floor_state, fresh.floor_state)
        rec = whole.floor_record
        assert np.array_equal(rec[rec[:, 0] >= T / 2], fresh.floor_record)


def test_a_snapshot_is_plain_data():
    snap = _platform(True).snapshot()
    assert all(isinstance(v, np.ndarray) and v.dtype.kind in "fi" for v in snap.arrays.values())
    import json
    assert json.loads(json.dumps(snap.meta)) == snap.meta


def test_a_snapshot_that_does_not_fit_is_refused_before_anything_changes():
    pair = _pair(False)
    pair.run(1.0)
    single = _single(False)
    with pytest.raises(ValueError, match="array 'floor_state' is not one of this system's"):
        pair.restore(_platform(False).snapshot())
    short = pair.snapshot()
    short.arrays["w0_y"] = short.arrays["w0_y"][:3]
    before = pair.walkers[0].state.y.copy()
    with pytest.raises(ValueError, match=r"array 'w0_y' is f\[3\], this system's is f\[\d+\]"):
        pair.restore(short)
    assert np.array_equal(pair.walkers[0].state.y, before)
    with pytest.raises(ValueError, match="array 'noise' is missing"):
        single.restore(Snapshot({k: v for k, v in single.snapshot().arrays.items() if k != "noise"},
                                single.snapshot().meta))


def test_a_restore_takes_the_parameters_and_terrain_of_the_snapshot():
    w = _single(False)
    w.params = w.params.with_overrides(u0=5.9)
    w.run(0.5)
    fresh = _single(False)
    terrain = fresh.terrain
    fresh.restore(w.snapshot())
    assert fresh.params == w.params and fresh.params.u0 == 5.9
    assert fresh.terrain is terrain  # an equal terrain stays the same object


@pytest.mark.parametrize("kind", ["pair", "bridge"])
def test_a_system_rewound_to_its_own_snapshot_goes_on_as_if_it_had_not_run_on(kind):
    """(What a continuation does after a fall: back to the last state that stood.)"""
    whole = SYSTEMS[kind](True)
    whole.run(T)
    system = SYSTEMS[kind](True)
    system.run(T / 2)
    snap = system.snapshot()
    system.run(1.0)
    system.restore(snap)
    assert system.walkers[0].state.t == T / 2 and len(system.walkers[0].trajectory.rows) == 0
    system.run(T / 2)
    for a, b in zip(whole.walkers, system.walkers):
        assert np.array_equal(a.state.y, b.state.y) and np.array_equal(a.state.noise, b.state.noise)
        later = a.trajectory.rows[a.trajectory.rows[:, 0] >= T / 2]
        assert np.array_equal(later, b.trajectory.rows)
    if kind == "bridge":
        assert np.array_equal(whole.floor_state, system.floor_state)


def _pushed():
    """A walker whose inputs straddle the snapshot: a swing-leg push started by a gait event
    before it and acting across it, a clock push after it, a parameter ramp across it."""
    pushes = [Push("swing_shank", (15.0, 0.0), start=1.0, duration=0.8, after="left_toe_off", delay=0.05),
              Push("trunk", (20.0, 0.0), start=2.6, duration=0.1)]
    schedule = [ParamChange(1.0, {"u0": 5.8}, ramp=2.0)]
    w = Walker(WalkerParams(), record_interval=0.01, pushes=pushes, schedule=schedule)
    w.supraspinal[:] = 0.05
    return w


def test_pushes_started_by_the_gait_and_ramps_go_on_across_a_restore():
    whole = _pushed()
    whole.run(T)
    half = _pushed()
    half.run(1.6)  # the gait-started push has begun (its onset found) and acts on past the snapshot
    assert half.push_onsets()[0] is not None and half.push_onsets()[0] < 1.6 < half.push_onsets()[0] + 0.8
    fresh = _pushed()
    fresh.restore(half.snapshot())
    assert fresh.push_onsets() == half.push_onsets()
    fresh.run(T - 1.6)
    assert np.array_equal(whole.state.y, fresh.state.y)
    later = whole.trajectory.rows[whole.trajectory.rows[:, 0] >= 1.6 - 1e-9]
    assert np.array_equal(later, fresh.trajectory.rows)
