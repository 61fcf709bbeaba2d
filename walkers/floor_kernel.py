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

This module is the engine's moving-floor input stage: ``batch.step`` calls ``step_begin``,
then in each Runge–Kutta stage ``stage_begin`` (the floor's stage input and its z, z' there),
``stage_anchors`` and ``stage_forces`` for each block and ``stage_end`` (the bridge's
derivative), then ``step_end`` (the floor's step), and per lane ``contacts`` and ``check``.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

from . import floor, integrators, jitcache, kernel, lanes, layout, terrain, trig
from .floor import BRIDGE, floor_shape, prescribed_motion
from .integrators import TAB_C
from .layout import (EV_Y, FELL, FREC_T, FREC_Z, HIP_X, HIP_Y, IN_ACT, IN_ANC, IN_ANC_RATE, LANES, NFLOORREC, NSTATE,
                     RUNNING)

jitcache.watch(__file__, kernel.__file__, lanes.__file__, terrain.__file__, trig.__file__, floor.__file__,
              layout.__file__, integrators.__file__)

W = LANES

# The floor's arrays (one tuple argument): its kind, shape (floor.shape_packed), modal table
# (ndof, 3: mass, ω, ζ), prescribed motion (code, mp, mt, mz, ms), its state FS (2, ndof: z, z'),
# its record FREC (rows, FREC_Z + 3 ndof) with count n_frec (1,), and scratch: BASE (lanes, 2) and
# WT (lanes, 2, ndof) the static height and mode weights under each anchor, KF (4, 2, ndof) the
# stages' derivatives, FSS (2, ndof) a stage's state, zv (3, ndof) z, z', z'' at a stage.
# fs, fss, kf: FS, FSS and KF as flat views (the same memory) for the Runge–Kutta combination.
FloorArgs = namedtuple("FloorArgs", ["kind", "shape", "modal", "mcode", "mp", "mt", "mz", "ms", "FS", "FREC",
                                     "n_frec", "BASE", "WT", "KF", "FSS", "zv", "fs", "fss", "kf"])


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


@njit(cache=True, error_model="numpy", forceinline=True)
def moving_height(x, f, fl, fa):
    """H(x) of the static floor f plus the moving floor with its degrees of freedom at fa.zv[0]."""
    h = lanes.floor_at(x, f, fl)
    zv = fa.zv
    for j in range(zv.shape[1]):
        h += floor_shape(x, fa.shape, j) * zv[0, j]
    return h


@njit(cache=True, error_model="numpy")
def step_begin(st, fl, b0, b1, nlive, live, fa):
    """The static height and the mode weights under each anchor of the live lanes (BASE, WT),
    for the stages' anchors."""
    floors = (fl.code, fl.tp, fl.px, fl.py, fl.offset)
    BASE, WT, nd = fa.BASE, fa.WT, fa.FS.shape[1]
    for b in range(b0, b1):
        x = st.x[b]
        for l in range(nlive[b]):
            w = b * W + l
            for f in range(2):
                on = live[b, l] and x[(IN_ACT + f) * W + l] != 0.0
                x0 = x[(IN_ANC + 2 * f) * W + l]
                BASE[w, f] = lanes.floor_at(x0, fl.index[b, l], floors) if on else 0.0
                for j in range(nd):
                    WT[w, f, j] = floor_shape(x0, fa.shape, j) if on else 0.0


@njit(cache=True, error_model="numpy")
def stage_begin(s, h, t, opts, fa):
    """Stage s of the floor: its stage input (by the walkers' integrator), its z, z' at the
    stage time t + c_s h (zv), and the modal forces to be summed over the lanes set to zero."""
    method, tab = opts.method, opts.tableau
    FSS, KF, zv = fa.FSS, fa.KF, fa.zv
    nd = FSS.shape[1]
    if s == 0:
        for j in range(2 * nd):
            fa.fss[j] = fa.fs[j]
    else:
        lanes.combine_into(2 * nd, lanes.stage_kind(method, s), h, fa.fs, fa.kf, fa.fss, tab)
    floor_values(t + tab[TAB_C, s] * h, fa.kind, FSS, fa.mcode, fa.mp, fa.mt, fa.mz, fa.ms, zv)
    for j in range(nd):
        KF[s, 0, j] = 0.0  # the modal forces, accumulated by stage_forces


@njit(cache=True, error_model="numpy")
def stage_anchors(b, n, live, x, fa):
    """The anchors of block b's live lanes in stance on the floor as it is at the stage: height
    and rate (the ground spring follows the floor, its damping acts on the relative velocity)."""
    BASE, WT, zv = fa.BASE, fa.WT, fa.zv
    nd = zv.shape[1]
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


@njit(cache=True, error_model="numpy")
def stage_forces(b, n, live, s, x, d, fa):
    """A bridge's modal forces of stage s: minus the ground forces of block b's feet in stance,
    weighted by the mode shapes under them (d: the stage's derivative and aux rows)."""
    if fa.kind != BRIDGE:
        return
    KF, WT = fa.KF, fa.WT
    nd = KF.shape[2]
    for l in range(n):
        if live[b, l]:
            w = b * W + l
            for f in range(2):
                if x[(IN_ACT + f) * W + l] != 0.0:
                    fy = d[(NSTATE + 2 * f + 1) * W + l]
                    for j in range(nd):
                        KF[s, 0, j] -= WT[w, f, j] * fy


@njit(cache=True, error_model="numpy")
def stage_end(s, t, record, fa):
    """After stage s of every lane: a bridge's modal derivatives (z', z'' from the summed
    forces); after stage 0, the floor's record row at t if ``record`` (z'' from the forces at t)."""
    FSS, KF, zv = fa.FSS, fa.KF, fa.zv
    nd = FSS.shape[1]
    if fa.kind == BRIDGE:
        modal = fa.modal
        for j in range(nd):
            m, om, ze = modal[j, 0], modal[j, 1], modal[j, 2]
            acc = KF[s, 0, j] / m - 2.0 * ze * om * FSS[1, j] - om * om * FSS[0, j]
            KF[s, 0, j] = FSS[1, j]
            KF[s, 1, j] = acc
            zv[2, j] = acc
    if s == 0 and record and fa.n_frec[0] < fa.FREC.shape[0]:
        row = fa.FREC[fa.n_frec[0]]
        row[FREC_T] = t
        for j in range(nd):
            row[FREC_Z + j], row[FREC_Z + nd + j], row[FREC_Z + 2 * nd + j] = zv[0, j], zv[1, j], zv[2, j]
        fa.n_frec[0] += 1


@njit(cache=True, error_model="numpy")
def step_end(t, dt, opts, fa):
    """The floor's step: a bridge's state by the walkers' integrator; z, z' at t + dt (zv)."""
    nd = fa.FS.shape[1]
    if fa.kind == BRIDGE:
        lanes.combine_into(2 * nd, lanes.result_kind(opts.method), dt, fa.fs, fa.kf, fa.fs, opts.tableau)
    floor_values(t + dt, fa.kind, fa.FS, fa.mcode, fa.mp, fa.mt, fa.mz, fa.ms, fa.zv)


@njit(cache=True, error_model="numpy")
def contacts(y, l, t, x, f, fl, fa, events, n_ev):
    """Set or clear lane l's anchors against the moving floor (``lanes.toggle``, the anchor then
    put on the moving floor's height); keep every anchor on the floor's height now."""
    for foot in range(2):
        xa, ya, _, _ = kernel.ankle_lane(y, l, foot, x)
        hf = moving_height(xa, f, fl, fa)
        a = (IN_ANC + 2 * foot) * W + l
        if lanes.changed(ya - hf, x[(IN_ACT + foot) * W + l]):
            n_ev = lanes.toggle(y, l, foot, t, x, f, fl, events, n_ev)
            if x[(IN_ACT + foot) * W + l] != 0.0 and n_ev <= events.shape[0]:
                events[n_ev - 1, EV_Y] = hf  # a touchdown lands on the moving floor
        if x[(IN_ACT + foot) * W + l] != 0.0:
            x[a + W] = moving_height(x[a], f, fl, fa)
    return n_ev


@njit(cache=True, error_model="numpy")
def check(total, y, l, fall_height, f, fl, fa):
    """``lanes.check`` with the fall measured from the moving floor (divergence from the lane's
    check)."""
    status = lanes.check(total, y, l, -np.inf, f, fl)
    if status == RUNNING and y[HIP_Y * W + l] - moving_height(y[HIP_X * W + l], f, fl, fa) < fall_height:
        status = FELL
    return status


# the floor's entry points the engine calls (code a run without a moving floor never reaches)
STAGE = (step_begin, stage_begin, stage_anchors, stage_forces, stage_end, step_end, contacts, check)


def floor_args(floor_, state: np.ndarray, n_lanes: int, rows: int) -> FloorArgs:
    """The FloorArgs of a Platform or Bridge with state (2, ndof; updated in place) for n_lanes
    lanes and a floor record of ``rows`` rows."""
    nd = floor_.n_dof
    if floor_.kind == BRIDGE:
        modal, motion = floor_.modal_packed(), floor.SineMotion(0.0, 1.0).packed()
    else:
        modal, motion = np.zeros((1, 3)), floor_.motion.packed()
    KF, FSS = np.zeros((4, 2, nd)), np.zeros((2, nd))
    if not state.flags.c_contiguous:
        raise ValueError("a floor's state must be a C-contiguous (2, ndof) array (its flat view is stepped)")
    return FloorArgs(floor_.kind, floor_.shape_packed(), modal, *motion, state,
                     np.empty((rows, FREC_Z + NFLOORREC * nd)), np.zeros(1, dtype=np.int64),
                     np.zeros((n_lanes, 2)), np.zeros((n_lanes, 2, nd)), KF, FSS, np.zeros((3, nd)),
                     state.reshape(2 * nd), FSS.reshape(2 * nd), KF.reshape(4, 2 * nd))
