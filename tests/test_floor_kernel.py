"""Moving floors, part 2: the lockstep kernel. A still platform changes nothing; anchors ride
the floor; the ground damping acts on the relative velocity; walkers cross a moving stretch;
energy bookkeeping of bodies + ground springs + bridge (conserved without damping and
torques; lost = dissipated with damping); a bare bridge rings down at its damping ratio; the
static deflection under standing walkers."""

import math

import numpy as np
import pytest

from entrain.analysis import floor as af
from entrain.analysis import gait
from entrain.coupling import Coupling
from entrain.coupling.floor import FloorSystem
from entrain.walkers import Start, Walker, WalkerParams, kernel
from entrain.walkers.floor import Bridge, Platform, SineMotion, TableMotion
from entrain.walkers.kinematics import ankles, coordinates, rates

DT = 2.5e-4


def test_a_still_platform_walks_exactly_like_a_static_floor():
    plain = Walker()
    plain.run(4.0)
    w = Walker()
    FloorSystem([w], Platform(SineMotion(0.0, 1.8))).run(4.0)
    assert np.array_equal(w.trajectory.rows, plain.trajectory.rows)
    assert np.array_equal(w.trajectory.event_rows, plain.trajectory.event_rows)


def test_ground_damping_acts_on_the_velocity_relative_to_the_anchor():
    p = kernel.pack_params(WalkerParams())
    w = Walker()
    y = w.state.y.copy()
    y[7] = -0.3  # hip (and the straight stance leg's ankle) moving down at 0.3 m/s
    drive, ext, act = np.full(12, 5.5), np.zeros(10), w.state.active.copy()
    foot = int(np.argmax(act))
    X = kernel.lane_inputs(p, drive, ext, np.zeros(4), act)
    _, ya, _, vya = kernel.ankle_lane(kernel.lane_state(y), 0, foot, X)
    anc = w.state.anchors.copy()
    anc[2 * foot + 1] = ya + 0.001  # 1 mm into the floor
    out = {}
    for name, vf in (("still", 0.0), ("with", vya), ("faster", vya - 0.1)):
        rate = np.zeros(4)
        rate[2 * foot + 1] = vf
        dy, aux = np.zeros(kernel.NSTATE), np.zeros(kernel.NAUX)
        kernel.rhs_moving(y, p, drive, ext, anc, rate, act, dy, aux)
        out[name] = aux[2 * foot + 1]
    spring = 1e4 * 0.001
    assert out["still"] == pytest.approx(spring + 1000 * -vya)  # damper pushes against the fall
    assert out["with"] == pytest.approx(spring)  # the floor sinks with the foot: no damping
    assert out["faster"] == pytest.approx(spring)  # floor sinking faster: the damper does not pull


def test_anchors_ride_the_floor_and_touchdowns_land_on_its_moving_height():
    motion = SineMotion(0.015, 1.3, onset=1.0, fade=1.0)
    fl = Platform(motion)
    w = Walker()
    sys_ = FloorSystem([w], fl)
    sys_.run(8.0)
    tr = w.trajectory
    assert tr.status == "ok"
    td = tr.events("touchdown")
    z = motion.at(td[:, 0])[0]
    assert np.abs(td[:, 4] - z).max() < 1e-12  # anchor y = floor height at the touchdown
    # the stored anchor height is the floor's now
    for f in range(2):
        if w.state.active[f]:
            assert w.state.anchors[2 * f + 1] == pytest.approx(motion.at(w.state.t)[0], abs=1e-12)
    rec = sys_.floor_record
    assert np.allclose(rec[:, 1], motion.at(rec[:, 0])[0]) and np.allclose(rec[:, 3], motion.at(rec[:, 0])[2])


def test_walking_onto_and_off_a_moving_stretch():
    fl = Platform(SineMotion(0.02, 1.78), start=3.0, length=6.0, ramp=0.5)
    w = Walker()
    FloorSystem([w], fl).run(14.0)
    tr = w.trajectory
    assert tr.status == "ok" and w.state.y[0] > 12.0  # crossed the whole stretch
    td = tr.events("touchdown")
    on = fl.shape(td[:, 3]) == 1.0
    off = fl.shape(td[:, 3]) == 0.0
    assert on.sum() >= 6 and off.sum() >= 6
    assert np.all(td[off, 4] == 0.0)  # off the stretch the floor is still
    assert np.abs(td[on, 4]).max() > 0.005  # on it the anchors land on the moving floor


def test_a_bridge_run_in_pieces_equals_one_run():
    def make():
        walkers = [Walker(name="a"), Walker(start=Start(x=-0.5, lead="left"), name="b")]
        return walkers, FloorSystem(walkers, Bridge(start=0.5, length=15.0, mass=4000.0, frequency=1.8,
                                                     damping_ratio=0.01, modes=2))
    wa, one = make()
    one.run(5.0)
    wb, pieces = make()
    pieces.run(1.7)
    pieces.run(3.3)
    assert np.array_equal(one.floor_record, pieces.floor_record)
    for a, b in zip(wa, wb):
        assert np.array_equal(a.trajectory.rows, b.trajectory.rows)
        assert np.array_equal(a.trajectory.event_rows, b.trajectory.event_rows)


def test_a_fall_is_measured_from_the_moving_floor():
    # a 0.5 m stroke at 50 Hz throws the walker at once; the reason gives the hip's height
    # above the moving floor, not above the static terrain
    fl = Platform(SineMotion(0.5, 50.0))
    w = Walker()
    FloorSystem([w], fl).run(1.0)
    tr = w.trajectory
    assert tr.status == "fell" and "above the moving floor" in tr.reason
    h = w.state.y[1] - fl.motion.at(tr.fall_time)[0]
    assert h < w.fall_height < w.state.y[1]  # fell relative to the floor, still high above y = 0
    assert f"hip {h:.3f} m" in tr.reason


def test_bad_system_settings_are_named():
    with pytest.raises(ValueError, match="event location"):
        FloorSystem([Walker(locate_events=True)], Platform(SineMotion(0.01, 1.0)))
    with pytest.raises(ValueError, match="floor must be"):
        FloorSystem([Walker()], SineMotion(0.01, 1.0))


# ---------------------------------------------------------------------------------------
# energy


def _passive(damped: bool) -> WalkerParams:
    ov = dict(pfh=0, peh=0, pfk=0, pek=0, pfa=0, pea=0)  # no torques
    if not damped:
        ov.update(b2=0.0, bk=0.0, bg=0.0, hip_viscosity="off")
    return WalkerParams().with_overrides(ov)


def _contact_table(tr, anchors0):
    """Per foot: list of (t_on, t_off, x0) of its contacts from the raw events (bounces kept
    apart; an initial contact starts at -inf)."""
    out = []
    for foot in (0, 1):
        rows = []
        ev = tr.events(foot=foot)
        on = (-math.inf, anchors0[2 * foot]) if (len(ev) == 0 or ev[0, 2] == 0.0) else None
        for t_e, _, kind, xe, _ in ev[:, :5]:
            if kind == 1.0:
                on = (t_e, xe)
            elif on is not None:
                rows.append((on[0], t_e, on[1]))
                on = None
        if on is not None:
            rows.append((on[0], math.inf, on[1]))
        out.append(rows)
    return out


def _energies(system, w, bridge, anchors0):
    """Mechanical energy of body (+ knee stop spring), ground springs, bridge at each record
    (records every step) and the energy released at contact changes up to each record."""
    tr = w.trajectory
    p = tr.params
    b = p.body
    x, xd = coordinates(tr.q, b), rates(tr.q, tr.qd, b)
    body = 0.5 * b.M * (xd[:, 0] ** 2 + xd[:, 1] ** 2) + b.M * b.g * x[:, 1]
    for i, (m, inertia) in zip((2, 5, 8, 11), ((b.m1, b.I1), (b.m1, b.I1), (b.m2, b.I2), (b.m2, b.I2))):
        body += 0.5 * m * (xd[:, i] ** 2 + xd[:, i + 1] ** 2) + 0.5 * inertia * xd[:, i + 2] ** 2 + m * b.g * x[:, i + 1]
    knee = np.maximum(tr.q[:, 2:4] - tr.q[:, 4:6], 0.0)
    body += 0.5 * p.joints.kk * (knee ** 2).sum(axis=1)
    rec = system.floor_record
    assert np.allclose(rec[:, 0], tr.t)
    z, zd, zdd = rec[:, 1], rec[:, 2], rec[:, 3]
    om = 2 * math.pi * bridge.frequency
    deck = 0.5 * bridge.mass * (zd ** 2 + om ** 2 * z ** 2)
    an = ankles(tr.q, b)
    springs = np.zeros(len(tr.t))
    table = _contact_table(tr, anchors0)
    jumps = []  # (time, energy released)
    kg = p.ground.kg
    for foot in (0, 1):
        for t_on, t_off, x0 in table[foot]:
            sel = (tr.t >= t_on) & (tr.t < t_off)
            ya0 = bridge.shape(x0) * z[sel]
            springs[sel] += 0.5 * kg * ((an[sel, foot, 0] - x0) ** 2 + (an[sel, foot, 1] - ya0) ** 2)
            for te, sign in ((t_on, -1.0), (t_off, 1.0)):
                if np.isfinite(te) and te <= tr.t[-1]:
                    k = int(np.argmin(np.abs(tr.t - te)))  # the record at the event (state there)
                    e = 0.5 * kg * ((an[k, foot, 0] - x0) ** 2 + (an[k, foot, 1] - bridge.shape(x0) * z[k]) ** 2)
                    jumps.append((te, sign * e))
    released = np.zeros(len(tr.t))
    for te, e in jumps:
        released[tr.t >= te] += e
    return tr.t, body, springs, deck, released, (x, xd, an, z, zd, table)


def _bridge_walker(damped):
    bridge = Bridge(start=-5.0, length=10.0, mass=2000.0, frequency=2.0,
                    damping_ratio=0.02 if damped else 0.0, displacement=0.01)
    w = Walker(_passive(damped), fall_height=-5.0, record_interval=DT)
    anchors0 = w.state.anchors.copy()
    system = FloorSystem([w], bridge)
    system.run(0.6)
    return system, w, bridge, anchors0


def test_energy_is_conserved_without_damping_or_torques():
    system, w, bridge, anchors0 = _bridge_walker(damped=False)
    t, body, springs, deck, released, _ = _energies(system, w, bridge, anchors0)
    assert len(w.trajectory.event_rows) >= 3  # contact changes happen, and are booked
    total = body + springs + deck + released
    assert np.ptp(deck) > 10.0 and np.ptp(body) > 50.0  # energy does flow between them
    assert np.abs(total - total[0]).max() < 1e-4 * np.ptp(body)


def test_energy_lost_equals_the_dissipated_work():
    system, w, bridge, anchors0 = _bridge_walker(damped=True)
    t, body, springs, deck, released, (x, xd, an, z, zd, table) = _energies(system, w, bridge, anchors0)
    p = w.trajectory.params
    q = w.trajectory.q
    qd = w.trajectory.qd
    power = 2 * bridge.damping_ratio * 2 * math.pi * bridge.frequency * bridge.mass * zd ** 2
    for i in (0, 1):  # hips (angle-dependent viscosity) and knees
        power += p.joints.b1 * np.abs(q[:, 2 + i] - math.pi / 2) * qd[:, 2 + i] ** 2
        kq = q[:, 2 + i] - q[:, 4 + i]
        kqd = qd[:, 2 + i] - qd[:, 4 + i]
        power += (p.joints.b2 + p.joints.bk * np.maximum(kq, 0.0)) * kqd ** 2
    # ankle velocities by differentiating the recorded positions would be inexact; use rates
    b = p.body
    for foot in (0, 1):
        th, sh = q[:, 2 + foot], q[:, 4 + foot]
        vx = qd[:, 0] - b.l1 * np.sin(th) * qd[:, 2 + foot] - b.l2 * np.sin(sh) * qd[:, 4 + foot]
        vy = qd[:, 1] - b.l1 * np.cos(th) * qd[:, 2 + foot] - b.l2 * np.cos(sh) * qd[:, 4 + foot]
        for t_on, t_off, x0 in table[foot]:
            sel = (t >= t_on) & (t < t_off)
            vrel = vy[sel] - bridge.shape(x0) * zd[sel]
            power[sel] += p.ground.bg * (vx[sel] ** 2 + np.where(vrel < 0.0, vrel ** 2, 0.0))
    dissipated = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    total = body + springs + deck + released
    lost = total[0] - total
    assert lost[-1] > 20.0  # damping takes a good share of the energy
    assert np.abs(lost - dissipated).max() < 0.01 * lost[-1]


def test_a_bridge_without_walkers_on_it_rings_down_at_its_damping_ratio():
    # the walker stands off the span: the deck rings alone
    bridge = Bridge(start=20.0, length=15.0, mass=3000.0, frequency=1.9, damping_ratio=0.03,
                    modes=2, displacement=0.01)
    w = Walker(record_interval=0.002)
    system = FloorSystem([w], bridge)
    system.run(8.0)
    rec = system.floor_record
    f, zeta = af.damping_from_ringdown(rec[:, 0], rec[:, 1])
    assert f == pytest.approx(1.9, rel=1e-3) and zeta == pytest.approx(0.03, rel=1e-2)
    assert rec[0, 1] == 0.01 and w.state.y[0] < 19.0  # rang from 1 cm; the walker never reached it
    assert np.abs(rec[:, 2]).max() < 1e-12 and np.abs(rec[:, 4]).max() < 1e-12  # mode 2 never excited


@pytest.mark.parametrize("xs, mass", [((3.0, 6.0), 4000.0),
                                      # 18 walkers: two blocks of lanes push the same deck
                                      (tuple(np.linspace(1.0, 11.0, 18)), 36000.0)])
def test_static_deflection_under_standing_walkers(xs, mass):
    # walkers standing on straight, vertical legs (an equilibrium) on a heavily damped deck
    stand = WalkerParams().with_overrides(pfh=0, peh=0, pfk=0, pek=0, pfa=0, pea=0)
    walkers = [Walker(stand, start=Start(x=x, spread=0.0), name=f"w{i}", fall_height=0.3)
               for i, x in enumerate(xs)]
    bridge = Bridge(start=0.0, length=12.0, mass=mass, frequency=2.5, damping_ratio=0.7)
    system = FloorSystem(walkers, bridge)
    system.run(3.0)
    assert all(w.running for w in walkers)
    rec = system.floor_record
    weight = walkers[0].params.body.M + 2 * (walkers[0].params.body.m1 + walkers[0].params.body.m2)
    weight *= walkers[0].params.body.g
    expect = sum(bridge.static_deflection(weight, x) for x in xs)
    assert -rec[-1, 1] == pytest.approx(expect, rel=2e-3)


def test_two_coupled_walkers_on_a_bridge_run_with_the_neural_rules():
    bridge = Bridge(start=1.0, length=20.0, mass=8000.0, frequency=1.8, damping_ratio=0.01)
    walkers = [Walker(name="a"), Walker(start=Start(x=-0.5, lead="left"), name="b")]
    system = FloorSystem(walkers, bridge, Coupling(start=2.0))
    system.run(6.0)
    assert all(w.running for w in walkers)
    assert len(system.signals["a"]) == len(walkers[0].trajectory.t)
    assert np.abs(system.signals["b"][system.signals["b"][:, 0] > 2.5, 1]).max() > 0  # pulses arrived
    t, d, v, a = system.floor_motion_at(11.0)
    assert np.abs(d).max() > 1e-4 and len(t) == len(walkers[0].trajectory.t)


@pytest.mark.parametrize("method", ["gill", "rk38"])
def test_a_bridge_is_stepped_by_the_walkers_integrator(method):
    """Any registered integrator steps the walkers and the deck together: the same walk and the
    same deck motion as RK4 to a small fraction (fourth-order methods at dt = 2.5e-4)."""
    def run(m):
        walkers = [Walker(name="a", method=m), Walker(name="b", method=m, start=Start(x=0.4))]
        fs = FloorSystem(walkers, Bridge(start=-5.0, length=30.0, mass=4000.0, frequency=1.8, damping_ratio=0.01))
        fs.run(8.0)
        return walkers, fs.floor_record
    (a4, b4), rec4 = run("rk4")
    (a, b), rec = run(method)
    assert a.running and b.running
    assert abs(a.state.y[0] - a4.state.y[0]) < 1e-3 and abs(b.state.y[0] - b4.state.y[0]) < 1e-3
    z4, z = rec4[:, 1], rec[:, 1]
    assert np.abs(z4).max() > 1e-4  # the deck moves
    assert np.abs(z - z4).max() < 0.02 * np.abs(z4).max()
