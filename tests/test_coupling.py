"""Coupled walkers (paper §6-6): the figures of the coupling issue, per mismatch kind and
start, and the mechanisms' contracts."""

import numpy as np
import pytest

from entrain.analysis import sync
from entrain.coupling import CoupledSystem, Coupling, Edge, PulseRule, TonicRule, chain, leader_follower, mutual
from entrain.coupling.rules import pulse_value, ramp_factor
from entrain.walkers import Start, Walker, WalkerParams

BASE = WalkerParams()
MISMATCH = {
    "legs_4pct_longer": BASE.with_overrides(l1=0.52, l2=0.624),
    "u0_plus_0.4": BASE.with_overrides(u0=5.9),
    "hip_tau_4pct_longer": BASE.with_overrides(tau_hip=0.052, tau_prime_hip=0.624),
}
SWITCH_ON = 5.0


def _pair(kind, lead, coupling, duration=SWITCH_ON + 25.0):
    a = Walker(BASE, name="a", record_interval=0.01)
    b = Walker(MISMATCH[kind], start=Start(x=-0.4, lead=lead), name="b", record_interval=0.01)
    system = CoupledSystem([a, b], coupling)
    system.run(duration)
    return a.trajectory, b.trajectory, system


@pytest.mark.parametrize("lead", ["right", "left"])
@pytest.mark.parametrize("kind", list(MISMATCH))
def test_uncoupled_drift_apart_out_of_step(kind, lead):
    ta, tb, _ = _pair(kind, lead, None)
    assert ta.status == tb.status == "ok"
    s = sync.pair_sync(ta, tb, t_from=15.0)
    assert abs(s.period_ratio - 1) >= 0.005
    assert not s.locked
    t, dx = ta.t, tb.q[:, 0] - ta.q[:, 0]
    late = [np.mean(dx[(t > t0) & (t < t0 + 3)]) for t0 in (12.0, 18.0, 24.0)]
    assert abs(late[2] - late[1]) > 0.05 and np.sign(late[2] - late[1]) == np.sign(late[1] - late[0])


@pytest.mark.parametrize("lead", ["right", "left"])
@pytest.mark.parametrize("kind", list(MISMATCH))
def test_both_mechanisms_lock_side_by_side_within_15s(kind, lead):
    ta, tb, system = _pair(kind, lead, Coupling(start=SWITCH_ON))
    assert ta.status == tb.status == "ok"
    s = sync.pair_sync(ta, tb, t_from=SWITCH_ON + 15.0)
    assert s.dx_max_late < 0.05
    assert abs(s.period_ratio - 1) < 0.005
    assert s.plv > 0.95
    assert abs(np.radians(s.relative_phase_deg)) < 0.3
    assert s.locked and s.in_step
    sig = system.signals["b"]
    assert sig[:, 1].max() > 0 and np.abs(sig[:, 2]).max() > 0  # pulses and u0 adjustment recorded


def test_pulse_alone_locks_phase_but_drifts_apart():
    ta, tb, _ = _pair("u0_plus_0.4", "right", Coupling(tonic=None, start=SWITCH_ON))
    s = sync.pair_sync(ta, tb, t_from=SWITCH_ON + 15.0)
    assert s.locked and abs(s.relative_phase_deg) < 20
    assert s.dx_max_late > 0.5
    assert not s.in_step  # in phase but not abreast


def test_tonic_alone_holds_position_at_another_phase():
    ta, tb, _ = _pair("legs_4pct_longer", "right", Coupling(pulse=None, start=SWITCH_ON))
    s = sync.pair_sync(ta, tb, t_from=SWITCH_ON + 15.0)
    assert s.dx_max_late < 0.1
    assert abs(s.relative_phase_deg) > 45
    assert not s.in_step  # abreast, perhaps locked, but not in phase


def test_identical_uncoupled_walkers_stay_identical():
    a, b = Walker(name="a"), Walker(name="b")
    CoupledSystem([a, b], None).run(5.0)
    np.testing.assert_array_equal(a.trajectory.rows, b.trajectory.rows)


def test_coupling_before_switch_on_changes_nothing():
    a1, b1 = Walker(name="a"), Walker(MISMATCH["u0_plus_0.4"], name="b")
    CoupledSystem([a1, b1], Coupling(start=4.0)).run(3.0)
    a2, b2 = Walker(name="a"), Walker(MISMATCH["u0_plus_0.4"], name="b")
    CoupledSystem([a2, b2], None).run(3.0)
    np.testing.assert_array_equal(b1.trajectory.rows, b2.trajectory.rows)


def test_one_way_coupling_leaves_the_leader_alone():
    solo = Walker(name="a")
    solo.run(12.0)
    a, b = Walker(name="a"), Walker(MISMATCH["legs_4pct_longer"], start=Start(x=-0.4), name="b")
    system = CoupledSystem([a, b], Coupling(edges=tuple(leader_follower(["a", "b"], "a")), start=2.0))
    system.run(12.0)
    np.testing.assert_array_equal(a.trajectory.rows, solo.trajectory.rows)
    assert np.abs(system.signals["b"][:, 2]).max() > 0
    assert np.abs(system.signals["a"][:, 1:3]).max() == 0


def test_graph_builders():
    assert {(e.listener, e.source) for e in mutual("abc")} == {(x, y) for x in "abc" for y in "abc" if x != y}
    assert [(e.listener, e.source) for e in chain("abc", two_way=False)] == [("b", "a"), ("c", "b")]
    assert len(chain("abcd")) == 6
    with pytest.raises(ValueError, match="leader 'z'"):
        leader_follower("ab", "z")
    with pytest.raises(ValueError, match="itself"):
        Edge("a", "a")
    with pytest.raises(ValueError, match="'q'"):
        CoupledSystem([Walker(name="a"), Walker(name="b")], Coupling(edges=(Edge("a", "q"),)))


def test_rule_shapes():
    assert pulse_value(0.19, 0.2, 0.05, 0) == 0.0
    assert pulse_value(0.2, 0.2, 0.05, 0) == 1.0
    assert pulse_value(0.2501, 0.2, 0.05, 0) == 0.0
    assert pulse_value(0.225, 0.2, 0.05, 1) == pytest.approx(1.0)
    assert ramp_factor(4.0, 5.0, 5.0) == 0.0 and ramp_factor(7.5, 5.0, 5.0) == 0.5 and ramp_factor(20, 5.0, 5.0) == 1.0
    with pytest.raises(ValueError, match="locking"):
        PulseRule(locking="sideways")
    with pytest.raises(ValueError, match="u0_min"):
        TonicRule(u0_min=8.0, u0_max=7.0)


def test_tonic_clamp_is_respected():
    a, b = Walker(name="a"), Walker(start=Start(x=-3.0), name="b")
    system = CoupledSystem([a, b], Coupling(pulse=None, tonic=TonicRule(kx=50.0, ramp=0.0, u0_max=6.5), start=0.0))
    system.run(2.0)
    hip_drive = b.trajectory.drive[:, :4]
    assert hip_drive.max() == pytest.approx(6.5) and b.trajectory.drive[:, 4:].max() == pytest.approx(5.5)


def test_chain_of_four_locks_every_neighbour_pair():
    """A row of four walkers with legs 0, 3, 6, 9% longer, each coupled to its neighbours:
    the lock propagates along the row (all neighbour pairs locked within ±20° and 0.1 m)."""
    from entrain.scenarios.run import simulate_scenario
    from entrain.scenarios.load import load_scenario
    from pathlib import Path

    scn = load_scenario(Path(__file__).resolve().parents[1] / "scenarios" / "examples" / "chain_of_four.yaml")
    summary, _, _ = simulate_scenario(scn)
    assert all(s.status == "ok" for s in summary.walkers.values())
    for pair in ("w0~w1", "w1~w2", "w2~w3"):
        s = summary.sync[pair]
        assert s.locked and abs(s.relative_phase_deg) < 20 and s.dx_max_late < 0.1, (pair, s)


def test_entrainment_map_short(tmp_path):
    """The shipped Arnold-tongue sweep on a 2 x 2 corner: strong coupling locks a 4% leg
    mismatch, no coupling does not."""
    from entrain.scenarios.load import load_scenario
    from entrain.scenarios.sweep import run_sweep
    from pathlib import Path

    sw = load_scenario(Path(__file__).resolve().parents[1] / "scenarios" / "examples" / "entrainment_map.yaml")
    data = sw.model_dump(by_alias=True)
    data["vary"][0]["values"] = [1.04]
    data["vary"][1]["values"] = [0.0, 1.0]
    data["base"]["duration"] = 30.0
    summary = run_sweep(type(sw).model_validate(data), tmp_path, workers=2)
    import csv

    rows = {r["coupling_strength"]: r for r in csv.DictReader(open(tmp_path / "rows.csv"))}
    assert rows["1.0"]["sync.locked"] == "True" and rows["0.0"]["sync.locked"] == "False"
    assert summary.complete and summary.locked_fraction == 0.5


def test_one_way_pulse_latency_sets_the_followers_phase():
    """b follows a (one-way), legs 4% longer: the default 0.2 s latency locks it in step, no
    latency locks it clearly behind (one_way_latency_map.yaml)."""
    phases = {}
    for lat in (0.0, 0.2):
        a = Walker(name="a")
        b = Walker(WalkerParams().with_overrides({"l1": 0.52, "l2": 0.624}), start=Start(x=-0.4), name="b")
        c = Coupling(pulse=PulseRule(latency=lat), tonic=TonicRule(), edges=tuple(leader_follower(["a", "b"], "a")))
        CoupledSystem([a, b], c).run(30.0)
        p = sync.pair_sync(a.trajectory, b.trajectory, 20.0, 30.0)
        assert p.locked and p.dx_max_late < 0.15
        phases[lat] = p.relative_phase_deg
    assert abs(phases[0.2]) < 20 and phases[0.0] < -35
