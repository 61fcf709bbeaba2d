"""Walkers sharing a moving floor: an oscillating platform or a lively bridge, with or without
the neural coupling rules, advanced in lockstep (the floor's state is part of the system's
state, advanced by the same Runge–Kutta step as the walkers: ``walkers.floor_kernel``)."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np
from numba import njit

from entrain.walkers import floor as floors
from entrain.walkers import floor_kernel, kernel
from entrain.walkers.floor import Bridge, Floor
from entrain.walkers.jitcache import drop_stale
from entrain.walkers.trajectory import joined
from entrain.walkers.walker import Walker

from . import rules, system
from .system import C_TAU_V, NCSIG, CoupledSystem, Coupling, _coupling_inputs

drop_stale(__file__, kernel.__file__, floor_kernel.__file__, floors.__file__, system.__file__, rules.__file__)


@njit(cache=True, error_model="numpy")
def simulate_on_floor(Y, ANC, ACT, P, DRIVE, EXT, status, n_events, T, dt, n_steps, step0, record_every,
                      fall_height, tcode, tp, px, py, EVENTS, REC, n_rec, listener, source, pulse_gain,
                      tonic_gain, offset, targets, cp, LAST_TD, VS, CREC, n_crec, kind, shape, modal,
                      mcode, mp, mt, mz, ms, FS, FREC, n_frec, BASE, WT, K, KF, YS, FSS, zv, anc, ancv, aux):
    """``system.simulate_coupled`` on a moving floor: coupling inputs, then one lockstep step of
    all walkers and the floor. Returns the number of steps taken."""
    nw = Y.shape[0]
    BASED = DRIVE.copy()
    sig = np.zeros((nw, NCSIG))
    alpha = dt / cp[C_TAU_V] if cp[C_TAU_V] > 0.0 else 1.0
    done = n_steps
    before = np.empty(nw, dtype=np.int64)
    for s in range(n_steps):
        t = (step0 + s) * dt
        _coupling_inputs(t, Y, status, BASED, DRIVE, LAST_TD, VS, listener, source, pulse_gain,
                         tonic_gain, offset, targets, cp, sig)
        if (step0 + s) % record_every == 0:
            for w in range(nw):
                if status[w] == kernel.RUNNING and n_crec[w] < CREC.shape[1]:
                    CREC[w, n_crec[w], 0] = t
                    for c in range(NCSIG):
                        CREC[w, n_crec[w], 1 + c] = sig[w, c]
                    n_crec[w] += 1
        for w in range(nw):
            before[w] = n_events[w]
        full = floor_kernel.floor_step_all(s, t, dt, step0, record_every, fall_height, Y, ANC, ACT, P, DRIVE,
                                           EXT, status, n_events, T, tcode, tp, px, py, EVENTS, REC, n_rec,
                                           kind, shape, modal, mcode, mp, mt, mz, ms, FS, FREC, n_frec,
                                           BASE, WT, K, KF, YS, FSS, zv, anc, ancv, aux)
        for w in range(nw):
            for e in range(before[w], min(n_events[w], EVENTS.shape[1])):
                if EVENTS[w, e, 2] == 1.0:
                    LAST_TD[w, int(EVENTS[w, e, 1])] = EVENTS[w, e, 0]
            if status[w] == kernel.RUNNING:
                VS[w] += alpha * (Y[w, 6] - VS[w])
        if full:
            done = s + 1
            break
    for w in range(nw):
        for i in range(12):
            DRIVE[w, i] = BASED[w, i]
    return done


class FloorSystem(CoupledSystem):
    """Walkers on one moving ``floor`` (a ``Platform`` or a ``Bridge``) over their shared static
    terrain, optionally coupled by ``coupling`` (None: only through the floor).

    ``floor_record`` holds the floor's degrees of freedom every record interval: columns time,
    then z_j, z_j', z_j'' of each (m, m/s, m/s²). Walkers must use RK4 without event location
    (contact changes are taken at step ends)."""

    def __init__(self, walkers: Sequence[Walker], floor: Floor, coupling: Coupling | None = None):
        if not isinstance(floor, Floor):
            raise ValueError(f"floor must be a Platform or a Bridge, got {type(floor).__name__}")
        for w in walkers:
            if w.method != "rk4":
                raise ValueError(f"walker {w.name!r}: a moving floor is integrated by RK4, got method {w.method!r}")
            if w.locate_events:
                raise ValueError(f"walker {w.name!r}: event location is not available on a moving floor "
                                 "(contact changes are taken at step ends); set locate_events off")
        super().__init__(walkers, coupling)
        self.floor = floor
        nd = floor.n_dof
        self._kind = floor.kind
        self._shape = floor.shape_packed()
        if isinstance(floor, Bridge):
            self._modal = floor.modal_packed()
            self.floor_state = floor.initial_state()
            self._motion = floors.SineMotion(0.0, 1.0).packed()
        else:
            self._modal = np.zeros((1, 3))
            self.floor_state = np.zeros((2, 1))
            self._motion = floor.motion.packed()
        self._work = floor_kernel.work_arrays(len(self.walkers), nd)
        self._floor_chunks: list = []

    @property
    def floor_record(self) -> np.ndarray:
        """(n, 1 + 3 n_dof): time, z_j, z_j', z_j''."""
        return joined(self._floor_chunks, 1 + 3 * self.floor.n_dof)

    def floor_motion_at(self, x: float):
        """(t, displacement, velocity, acceleration) of the floor point at x over the record."""
        rec = self.floor_record
        nd = self.floor.n_dof
        phi = np.array([self.floor.shape(x, j) for j in range(nd)])
        return rec[:, 0], rec[:, 1:1 + nd] @ phi, rec[:, 1 + nd:1 + 2 * nd] @ phi, rec[:, 1 + 2 * nd:] @ phi

    def _stepper(self, Y, ANC, ACT, P, DRIVE, EXT, status, n_ev, T, dt, n_steps, step0,
                 record_every, method, locate, fall_height, tcode, tp, px, py, EVENTS, REC, n_rec):
        nw = len(self.walkers)
        rows = n_steps // record_every + 2
        CREC = np.empty((nw, rows, 1 + NCSIG))
        n_crec = np.zeros(nw, dtype=np.int64)
        FREC = np.empty((rows, 1 + 3 * self.floor.n_dof))
        n_frec = np.zeros(1, dtype=np.int64)
        if self._work[0].shape[0] != nw:
            self._work = floor_kernel.work_arrays(nw, self.floor.n_dof)
        mcode, mp, mt, mz, ms = self._motion
        done = simulate_on_floor(Y, ANC, ACT, P, DRIVE, EXT, status, n_ev, T, dt, n_steps, step0, record_every,
                                 fall_height, tcode, tp, px, py, EVENTS, REC, n_rec, self._listener, self._source,
                                 self._pulse_gain, self._tonic_gain, self._offset, self._targets, self._cp,
                                 self._last_td, self._vs, CREC, n_crec, self._kind, self._shape, self._modal,
                                 mcode, mp, mt, mz, ms, self.floor_state, FREC, n_frec, *self._work)
        for i, n in enumerate(self.names):
            if n_crec[i]:
                self._signal_chunks[n].append(CREC[i, :n_crec[i]])
        if n_frec[0]:
            self._floor_chunks.append(FREC[:n_frec[0]].copy())
        return done

    def run(self, duration: float, progress: Callable | None = None) -> None:
        """Advance walkers and floor by ``duration`` s (the run ends early when every walker has
        stopped: the floor is not advanced alone)."""
        fallen = {w.name for w in self.walkers if w.trajectory.status == "fell"}
        super().run(duration, progress)
        for w in self.walkers:
            if w.trajectory.status == "fell" and w.name not in fallen:
                self._fall_reason(w)

    def _fall_reason(self, w: Walker) -> None:
        """Say how high the hip was above the moving floor (the walker's own message measures
        from the static terrain)."""
        tr = w.trajectory
        rec = self.floor_record
        nd = self.floor.n_dof
        x, y = w.state.y[0], w.state.y[1]
        z = np.array([np.interp(tr.fall_time, rec[:, 0], rec[:, 1 + j]) for j in range(nd)]) if len(rec) else np.zeros(nd)
        motion = getattr(self.floor, "motion", None)
        if motion is not None:
            z = np.array([motion.at(tr.fall_time)[0]])
        floor_y = w.terrain.height(x) + sum(self.floor.shape(x, j) * z[j] for j in range(nd))
        tr.reason = (f"hip {y - floor_y:.3f} m above the moving floor (limit {w.fall_height} m) "
                     f"at t = {tr.fall_time:.4f} s")
