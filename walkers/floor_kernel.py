"""The compiled lockstep of walkers on a moving floor: one Runge–Kutta step advances every
walker and the floor's degrees of freedom together.

Floor height ``H(x, t) = y_g(x) + sum_j phi_j(x) z_j``. A foot's contact anchor keeps its x
and rides with the floor under it: its height is ``y_g(x0) + sum_j phi_j(x0) z_j`` and its rate
``sum_j phi_j(x0) z_j'``, evaluated at every Runge–Kutta stage, so the ground spring follows the
floor and the ground damping acts on the ankle's velocity relative to the floor
(``kernel.rhs_moving``). A platform's z_j(t) is prescribed (evaluated at the stage time); a
bridge's modal coordinates are integrated by the same stages, driven by the ground forces
of every foot on the span: ``M_j (q_j'' + 2 ζ_j ω_j q_j' + ω_j² q_j) = sum_feet phi_j(x0)·(−Fy)``.

Contact changes are taken at step ends (no event location on a moving floor): touchdown
when the ankle is below H(x_ankle, t), lift-off when above it.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from . import floor, kernel, terrain
from .floor import BRIDGE, floor_shape, prescribed_motion
from .jitcache import drop_stale
from .terrain import terrain_height

drop_stale(__file__, kernel.__file__, terrain.__file__, floor.__file__)

NFLOORREC = 3  # per degree of freedom: z, z', z''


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
def _floor_height(x, shape, zv, tcode, tp, px, py):
    h = terrain_height(x, tcode, tp, px, py)
    for j in range(zv.shape[1]):
        h += floor_shape(x, shape, j) * zv[0, j]
    return h


@njit(cache=True, error_model="numpy")
def floor_height(x, shape, zv, tcode, tp, px, py):
    """H(x) with the floor's degrees of freedom at zv[0]."""
    return _floor_height(x, shape, zv, tcode, tp, px, py)


@njit(cache=True, error_model="numpy")
def anchor_weights(ANC, ACT, shape, tcode, tp, px, py, BASE, WT):
    """Static height BASE (N, 2) and floor weights WT (N, 2, ndof) under each anchored foot."""
    for w in range(ANC.shape[0]):
        for f in range(2):
            if ACT[w, f]:
                x0 = ANC[w, 2 * f]
                BASE[w, f] = terrain_height(x0, tcode, tp, px, py)
                for j in range(WT.shape[2]):
                    WT[w, f, j] = floor_shape(x0, shape, j)
            else:
                BASE[w, f] = 0.0
                for j in range(WT.shape[2]):
                    WT[w, f, j] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _walker_rhs(w, y, P, DRIVE, EXT, ANC, ACT, BASE, WT, zv, anc, ancv, dy, aux):
    """dy/dt of walker w with its anchors riding the floor at zv; anc, ancv, aux scratch."""
    for f in range(2):
        anc[2 * f] = ANC[w, 2 * f]
        ancv[2 * f] = 0.0
        h = BASE[w, f]
        v = 0.0
        for j in range(zv.shape[1]):
            h += WT[w, f, j] * zv[0, j]
            v += WT[w, f, j] * zv[1, j]
        anc[2 * f + 1] = h
        ancv[2 * f + 1] = v
    kernel.rhs_moving(y, P[w], DRIVE[w], EXT[w], anc, ancv, ACT[w], dy, aux)


@njit(cache=True, error_model="numpy")
def _stage(t, YS, FSS, kind, Y, status, P, DRIVE, EXT, ANC, ACT, BASE, WT, modal, mcode, mp, mt, mz, ms,
           K, KF, s, zv, anc, ancv, aux):
    """Derivatives of every running walker (into K[w, s]) and of the bridge (KF[s]) at stage
    time t, walker states YS (N, NSTATE), bridge state FSS (2, ndof)."""
    floor_values(t, kind, FSS, mcode, mp, mt, mz, ms, zv)
    nd = zv.shape[1]
    for j in range(nd):
        KF[s, 0, j] = 0.0  # the modal forces, accumulated
    for w in range(Y.shape[0]):
        if status[w] != kernel.RUNNING:
            continue
        _walker_rhs(w, YS[w], P, DRIVE, EXT, ANC, ACT, BASE, WT, zv, anc, ancv, K[w, s], aux)
        if kind == BRIDGE:
            for f in range(2):
                if ACT[w, f]:
                    for j in range(nd):
                        KF[s, 0, j] -= WT[w, f, j] * aux[2 * f + 1]
    if kind == BRIDGE:
        for j in range(nd):
            m, om, ze = modal[j, 0], modal[j, 1], modal[j, 2]
            acc = KF[s, 0, j] / m - 2.0 * ze * om * FSS[1, j] - om * om * FSS[0, j]
            KF[s, 0, j] = FSS[1, j]
            KF[s, 1, j] = acc
            zv[2, j] = acc


@njit(cache=True, error_model="numpy")
def floor_rk4(Y, FS, t, h, kind, status, P, DRIVE, EXT, ANC, ACT, BASE, WT, modal, mcode, mp, mt, mz, ms,
              K, KF, YS, FSS, zv, anc, ancv, aux):
    """One classical RK4 step of size h of every running walker and the bridge, in place."""
    nw = Y.shape[0]
    nd = FS.shape[1]
    ns = Y.shape[1]
    for stage in range(4):
        c = 0.0 if stage == 0 else (0.5 if stage < 3 else 1.0)
        if stage == 0:
            for w in range(nw):
                for i in range(ns):
                    YS[w, i] = Y[w, i]
            for a in range(2):
                for j in range(nd):
                    FSS[a, j] = FS[a, j]
        else:
            for w in range(nw):
                if status[w] != kernel.RUNNING:
                    continue
                for i in range(ns):
                    YS[w, i] = Y[w, i] + c * h * K[w, stage - 1, i]
            for a in range(2):
                for j in range(nd):
                    FSS[a, j] = FS[a, j] + c * h * KF[stage - 1, a, j]
        _stage(t + c * h, YS, FSS, kind, Y, status, P, DRIVE, EXT, ANC, ACT, BASE, WT, modal,
               mcode, mp, mt, mz, ms, K, KF, stage, zv, anc, ancv, aux)
    for w in range(nw):
        if status[w] != kernel.RUNNING:
            continue
        for i in range(ns):
            Y[w, i] += h * (K[w, 0, i] + 2.0 * (K[w, 1, i] + K[w, 2, i]) + K[w, 3, i]) / 6.0
    if kind == BRIDGE:
        for a in range(2):
            for j in range(nd):
                FS[a, j] += h * (KF[0, a, j] + 2.0 * (KF[1, a, j] + KF[2, a, j]) + KF[3, a, j]) / 6.0


@njit(cache=True, error_model="numpy", inline="always")
def _record_row(row, t, y, drive, aux):
    """One trajectory row (the layout of ``kernel.record_row``): time, state, aux, drive."""
    row[0] = t
    for i in range(kernel.NSTATE):
        row[1 + i] = y[i]
    for i in range(kernel.NAUX):
        row[1 + kernel.NSTATE + i] = aux[i]
    for i in range(12):
        row[1 + kernel.NSTATE + kernel.NAUX + i] = drive[i]


@njit(cache=True, error_model="numpy")
def _contacts(w, y, t, ANC, ACT, p, shape, zv, tcode, tp, px, py, EVENTS, n_ev):
    """Set or clear walker w's anchors against the moving floor H(x, t) at zv; log events."""
    for foot in range(2):
        xa, ya, _, _ = kernel.ankle(y, foot, p)
        hf = _floor_height(xa, shape, zv, tcode, tp, px, py)
        g = ya - hf
        if (ACT[w, foot] == 0 and g < 0.0) or (ACT[w, foot] == 1 and g > 0.0):
            if ACT[w, foot] == 0:
                ACT[w, foot] = 1
                ANC[w, 2 * foot] = xa
                ANC[w, 2 * foot + 1] = hf
                kind = 1.0
            else:
                ACT[w, foot] = 0
                kind = 0.0
            if n_ev < EVENTS.shape[1]:
                row = EVENTS[w, n_ev]
                row[0] = t
                row[1] = foot
                row[2] = kind
                row[3] = ANC[w, 2 * foot] if kind == 1.0 else xa
                row[4] = ANC[w, 2 * foot + 1] if kind == 1.0 else ya
                for i in range(kernel.NSTATE):
                    row[5 + i] = y[i]
            n_ev += 1
    return n_ev


@njit(cache=True, error_model="numpy")
def floor_step_all(s, t, dt, step0, record_every, fall_height, Y, ANC, ACT, P, DRIVE, EXT, status,
                   n_events, T, tcode, tp, px, py, EVENTS, REC, n_rec, kind, shape, modal,
                   mcode, mp, mt, mz, ms, FS, FREC, n_frec, BASE, WT, K, KF, YS, FSS, zv, anc, ancv, aux):
    """One step of every walker and the floor: record if due, RK4, contacts, fall check.
    Returns True when an event buffer is nearly full (the caller must return and empty it)."""
    nw = Y.shape[0]
    nd = FS.shape[1]
    anchor_weights(ANC, ACT, shape, tcode, tp, px, py, BASE, WT)
    due = (step0 + s) % record_every == 0
    if due:
        floor_values(t, kind, FS, mcode, mp, mt, mz, ms, zv)
        for w in range(nw):
            if status[w] == kernel.RUNNING and n_rec[w] < REC.shape[1]:
                # the walker's rhs at the record time (ground forces relative to the floor)
                _walker_rhs(w, Y[w], P, DRIVE, EXT, ANC, ACT, BASE, WT, zv, anc, ancv, YS[w], aux)
                _record_row(REC[w, n_rec[w]], t, Y[w], DRIVE[w], aux)
                n_rec[w] += 1
    frow = n_frec[0] if due and n_frec[0] < FREC.shape[0] else -1
    if frow >= 0:
        FREC[frow, 0] = t
        for j in range(nd):
            FREC[frow, 1 + j] = zv[0, j]
            FREC[frow, 1 + nd + j] = zv[1, j]
            FREC[frow, 1 + 2 * nd + j] = zv[2, j]
        n_frec[0] += 1
    floor_rk4(Y, FS, t, dt, kind, status, P, DRIVE, EXT, ANC, ACT, BASE, WT, modal, mcode, mp, mt, mz, ms,
              K, KF, YS, FSS, zv, anc, ancv, aux)
    if frow >= 0 and kind == BRIDGE:
        for j in range(nd):  # stage 1 of the step is the bridge at t: its acceleration
            FREC[frow, 1 + 2 * nd + j] = KF[0, 1, j]
    t1 = t + dt
    floor_values(t1, kind, FS, mcode, mp, mt, mz, ms, zv)
    full = False
    for w in range(nw):
        if status[w] != kernel.RUNNING:
            continue
        n_events[w] = _contacts(w, Y[w], t1, ANC, ACT, P[w], shape, zv, tcode, tp, px, py, EVENTS, n_events[w])
        # keep the stored anchor heights those of the floor now
        for f in range(2):
            if ACT[w, f]:
                x0 = ANC[w, 2 * f]
                ANC[w, 2 * f + 1] = _floor_height(x0, shape, zv, tcode, tp, px, py)
        T[w] = t1
        # divergence from the walker's check; a fall is measured from the moving floor
        st = kernel.check(Y[w], P[w], -np.inf, tcode, tp, px, py)
        if st == kernel.RUNNING and Y[w, 1] - _floor_height(Y[w, 0], shape, zv, tcode, tp, px, py) < fall_height:
            st = kernel.FELL
        status[w] = st
        full |= n_events[w] >= EVENTS.shape[1] - 4
    return full


def work_arrays(nw: int, nd: int):
    """Scratch for floor_step_all: BASE, WT, K, KF, YS, FSS, zv, anc, ancv, aux."""
    return (np.zeros((nw, 2)), np.zeros((nw, 2, nd)), np.zeros((nw, 4, kernel.NSTATE)),
            np.zeros((4, 2, nd)), np.zeros((nw, kernel.NSTATE)), np.zeros((2, nd)), np.zeros((3, nd)),
            np.zeros(4), np.zeros(4), np.zeros(kernel.NAUX))
