"""The compiled lockstep of walkers on a moving floor: one Runge–Kutta step advances every
walker (the lanes of the batch engine's blocks) and the floor's degrees of freedom together.

Floor height ``H(x, t) = y_g(x) + sum_j phi_j(x) z_j``. A foot's contact anchor keeps its x
and rides with the floor under it: its height is ``y_g(x0) + sum_j phi_j(x0) z_j`` and its rate
``sum_j phi_j(x0) z_j'``, written into the lane's anchor and anchor-rate rows at every
Runge–Kutta stage, so the ground spring follows the floor and the ground damping acts on the
ankle's velocity relative to the floor (``kernel.rhs_lane_moving``). A platform's z_j(t) is
prescribed (evaluated at the stage time); a bridge's modal coordinates are integrated by the
same stages, driven by the ground forces of every foot on the span (summed over the lanes):
``M_j (q_j'' + 2 ζ_j ω_j q_j' + ω_j² q_j) = sum_feet phi_j(x0)·(−Fy)``.

Contact changes are taken at step ends (no event location on a moving floor): touchdown
when the ankle is below H(x_ankle, t), lift-off when above it.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

from . import batch, floor, integrators, jitcache, kernel, layout, noise, terrain, trig
from .floor import BRIDGE, floor_shape, prescribed_motion
from .integrators import TAB_C
from .layout import (EV_Y, FELL, HIP_X, HIP_Y, IN_ACT, IN_ANC, IN_ANC_RATE, LANES, NSTATE, RUNNING)

jitcache.watch(__file__, kernel.__file__, batch.__file__, terrain.__file__, trig.__file__, floor.__file__,
              layout.__file__, noise.__file__, integrators.__file__)

W = LANES
NFLOORREC = 3  # per degree of freedom: z, z', z''

# The floor's arrays (one tuple argument): its kind, shape (floor.shape_packed), modal table
# (ndof, 3: mass, ω, ζ), prescribed motion (code, mp, mt, mz, ms), its state FS (2, ndof: z, z'),
# its record FREC (rows, 1 + 3 ndof) with count n_frec (1,), and scratch: BASE (lanes, 2) and
# WT (lanes, 2, ndof) the static height and mode weights under each anchor, KF (4, 2, ndof) the
# stages' derivatives, FSS (2, ndof) a stage's state, zv (3, ndof) z, z', z'' at a stage.
FloorArgs = namedtuple("FloorArgs", ["kind", "shape", "modal", "mcode", "mp", "mt", "mz", "ms", "FS", "FREC",
                                     "n_frec", "BASE", "WT", "KF", "FSS", "zv"])


@njit(cache=True, error_model="numpy")
def floor_values(t, kind, FS, mcode, mp, mt, mz, ms, zv):
    """Fill zv (3, ndof) with z, z', z'' of the floor at time t: the prescribed motion, or the
    bridge state FS (2, ndof) (z'' left as is: it needs the forces)."""
    if kind == BRIDGE:
        for j in range(FS.shape[1]):
            zv[0, j] = FS[0, j]
            zv[1, j] = FS[1, j]
    else:
        zv[0, 0], zv[1, 0], zv[2, 0] = prescribed_motion(t, mcode, mp, mt, mz, ms)


@njit(cache=True, error_model="numpy", inline="always")
def _moving_height(x, f, fl, shape, zv):
    """H(x) of the static floor f plus the moving floor with its degrees of freedom at zv[0]."""
    h = batch.floor_at(x, f, fl)
    for j in range(zv.shape[1]):
        h += floor_shape(x, shape, j) * zv[0, j]
    return h


@njit(cache=True, error_model="numpy")
def _stage(s, h, t, opts, st, fl, work, nlive, live, fa):
    """Runge–Kutta stage s of every live lane and of the floor at the stage time t + c h: the
    stage input states, the anchors and their rates from the floor there, the lanes'
    derivatives (work.k[b, s]) and the bridge's (fa.KF[s])."""
    method, tab = opts.method, opts.tableau
    FS, FSS, KF, zv, BASE, WT = fa.FS, fa.FSS, fa.KF, fa.zv, fa.BASE, fa.WT
    nd = FS.shape[1]
    fs, fss, kf = FS.reshape(2 * nd), FSS.reshape(2 * nd), KF.reshape(4, 2 * nd)
    for j in range(2 * nd):  # the floor's stage input, by the walkers' integrator
        fss[j] = fs[j] if s == 0 else batch.combine_value(j, batch.stage_kind(method, s), h, fs, kf, tab)
    floor_values(t + tab[TAB_C, s] * h, fa.kind, FSS, fa.mcode, fa.mp, fa.mt, fa.mz, fa.ms, zv)
    for j in range(nd):
        KF[s, 0, j] = 0.0  # the modal forces, accumulated
    for b in range(st.y.shape[0]):
        n = nlive[b]
        if n == 0:
            continue
        y, x, k, tmp = st.y[b], st.x[b], work.k[b], work.tmp[b]
        src = y
        if s > 0:
            batch.combine(n, batch.stage_kind(method, s), h, y, k, tmp, tab)
            src = tmp
        for l in range(n):
            if not live[b, l]:
                continue
            w = b * W + l
            for f in range(2):
                if x[(IN_ACT + f) * W + l] == 0.0:
                    continue
                hgt = BASE[w, f]
                v = 0.0
                for j in range(nd):
                    hgt += WT[w, f, j] * zv[0, j]
                    v += WT[w, f, j] * zv[1, j]
                x[(IN_ANC + 2 * f + 1) * W + l] = hgt
                x[(IN_ANC_RATE + 2 * f + 1) * W + l] = v
        d = k[s]
        for l in range(n):
            kernel.rhs_lane_moving(src, x, d, l)
        if fa.kind == BRIDGE:
            for l in range(n):
                if live[b, l]:
                    w = b * W + l
                    for f in range(2):
                        if x[(IN_ACT + f) * W + l] != 0.0:
                            fy = d[(NSTATE + 2 * f + 1) * W + l]
                            for j in range(nd):
                                KF[s, 0, j] -= WT[w, f, j] * fy
    if fa.kind == BRIDGE:
        modal = fa.modal
        for j in range(nd):
            m, om, ze = modal[j, 0], modal[j, 1], modal[j, 2]
            acc = KF[s, 0, j] / m - 2.0 * ze * om * FSS[1, j] - om * om * FSS[0, j]
            KF[s, 0, j] = FSS[1, j]
            KF[s, 1, j] = acc
            zv[2, j] = acc


@njit(cache=True, error_model="numpy")
def _contacts(y, l, t, x, f, fl, shape, zv, events, n_ev):
    """Set or clear lane l's anchors against the moving floor at zv (``batch.toggle``, the
    anchor then put on the moving floor's height); keep every anchor on the floor's height now."""
    for foot in range(2):
        xa, ya, _, _ = kernel.ankle_lane(y, l, foot, x)
        hf = _moving_height(xa, f, fl, shape, zv)
        a = (IN_ANC + 2 * foot) * W + l
        if batch.changed(ya - hf, x[(IN_ACT + foot) * W + l]):
            n_ev = batch.toggle(y, l, foot, t, x, f, fl, events, n_ev)
            if x[(IN_ACT + foot) * W + l] != 0.0 and n_ev <= events.shape[0]:
                events[n_ev - 1, EV_Y] = hf  # a touchdown lands on the moving floor
        if x[(IN_ACT + foot) * W + l] != 0.0:
            x[a + W] = _moving_height(x[a], f, fl, shape, zv)
    return n_ev


@njit(cache=True, error_model="numpy")
def floor_step(opts, st, fl, rec, work, fa):
    """One Runge–Kutta step (the walkers' integrator) of every live lane (running, before its end, with room for events) and of
    the floor, from the clock of the first live lane (the walkers on a floor share one): record
    what is due, the four stages, contacts against the moving floor, the checks. Returns the
    number of live lanes."""
    floors = (fl.code, fl.tp, fl.px, fl.py, fl.offset)
    nb = st.y.shape[0]
    ev_cap = rec.events.shape[2] - batch.EVENT_MARGIN
    n_events, n_rows = rec.n_events, rec.n_rows
    live = np.zeros((nb, W), dtype=np.bool_)
    nlive = np.zeros(nb, dtype=np.int64)
    count = 0
    step0 = -1
    for b in range(nb):
        for l in range(W):
            if batch.live(st.status[b], st.step[b], st.end[b], n_events[b], l, ev_cap):
                live[b, l] = True
                nlive[b] = l + 1
                count += 1
                if step0 < 0:
                    step0 = st.step[b, l]
    if count == 0:
        return 0
    dt, every = opts.dt, opts.record_every
    t = step0 * dt
    shape, zv, BASE, WT, nd = fa.shape, fa.zv, fa.BASE, fa.WT, fa.FS.shape[1]
    for b in range(nb):  # the noise of a new interval; the static height and the mode weights under each anchor
        x = st.x[b]
        for l in range(nlive[b]):
            if live[b, l]:
                noise.advance_due(x, l, st.step[b, l])
            w = b * W + l
            for f in range(2):
                on = live[b, l] and x[(IN_ACT + f) * W + l] != 0.0
                x0 = x[(IN_ANC + 2 * f) * W + l]
                BASE[w, f] = batch.floor_at(x0, fl.index[b, l], floors) if on else 0.0
                for j in range(nd):
                    WT[w, f, j] = floor_shape(x0, shape, j) if on else 0.0
    for s in range(4):
        _stage(s, dt, t, opts, st, fl, work, nlive, live, fa)
        if s == 0 and step0 % every == 0 and fa.n_frec[0] < fa.FREC.shape[0]:
            row = fa.FREC[fa.n_frec[0]]  # the floor at t (z'' from stage 0: the forces at t)
            row[0] = t
            for j in range(nd):
                row[1 + j], row[1 + nd + j], row[1 + 2 * nd + j] = zv[0, j], zv[1, j], zv[2, j]
            fa.n_frec[0] += 1
    if fa.kind == BRIDGE:  # the bridge's step, by the walkers' integrator
        fs, kf, result = fa.FS.reshape(2 * nd), fa.KF.reshape(4, 2 * nd), batch.result_kind(opts.method)
        for j in range(2 * nd):
            fs[j] = batch.combine_value(j, result, dt, fs, kf, opts.tableau)
    FS = fa.FS
    t1 = t + dt
    floor_values(t1, fa.kind, FS, fa.mcode, fa.mp, fa.mt, fa.mz, fa.ms, zv)
    for b in range(nb):
        y, x, k, y1 = st.y[b], st.x[b], work.k[b], work.y1[b]
        events, rows = rec.events[b], rec.rows[b]
        if nlive[b]:
            batch.combine(nlive[b], batch.result_kind(opts.method), dt, y, k, y1, opts.tableau)
        for l in range(nlive[b]):
            if not live[b, l]:
                continue
            r = n_rows[b, l]
            if st.step[b, l] % every == 0 and r < rows.shape[1]:  # the state before the step
                batch.record_sample(rows[l, r], t, y, k[0], x, l)
                n_rows[b, l] = r + 1
            batch.copy_lane(y, y1, l)
            f = fl.index[b, l]
            n_events[b, l] = _contacts(y, l, t1, x, f, floors, shape, zv, events[l], n_events[b, l])
            st.step[b, l] += 1
            # divergence from the lane's check; a fall is measured from the moving floor
            status = batch.check(y, l, -np.inf, f, floors)
            if status == RUNNING and y[HIP_Y * W + l] - _moving_height(y[HIP_X * W + l], f, floors, shape,
                                                                        zv) < st.fall[b, l]:
                status = FELL
            st.status[b, l] = status
    return count


def floor_args(floor_, state: np.ndarray, n_lanes: int, rows: int) -> FloorArgs:
    """The FloorArgs of a Platform or Bridge with state (2, ndof; updated in place) for n_lanes
    lanes and a floor record of ``rows`` rows."""
    nd = floor_.n_dof
    if floor_.kind == BRIDGE:
        modal, motion = floor_.modal_packed(), floor.SineMotion(0.0, 1.0).packed()
    else:
        modal, motion = np.zeros((1, 3)), floor_.motion.packed()
    return FloorArgs(floor_.kind, floor_.shape_packed(), modal, *motion, state,
                     np.empty((rows, 1 + NFLOORREC * nd)), np.zeros(1, dtype=np.int64),
                     np.zeros((n_lanes, 2)), np.zeros((n_lanes, 2, nd)), np.zeros((4, 2, nd)),
                     np.zeros((2, nd)), np.zeros((3, nd)))
