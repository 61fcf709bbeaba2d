"""Walkers sharing a moving floor: an oscillating platform or a lively bridge, with or without
the neural coupling rules, advanced in lockstep (the floor's state is part of the system's
state, advanced by the same Runge–Kutta step as the walkers: ``walkers.floor_kernel``)."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from entrain.walkers import floor_kernel
from entrain.walkers.floor import Bridge, Floor
from entrain.walkers.layout import LANES
from entrain.walkers.snapshot import Snapshot
from entrain.walkers.trajectory import joined, stop_time
from entrain.walkers.walker import Walker

from .system import CoupledSystem, Coupling


class FloorSystem(CoupledSystem):
    """Walkers on one moving ``floor`` (a ``Platform`` or a ``Bridge``) over their shared static
    terrain, optionally coupled by ``coupling`` (None: only through the floor).

    ``floor_record`` holds the floor's degrees of freedom every record interval: columns time,
    then z_j, z_j', z_j'' of each (m, m/s, m/s²). The floor is stepped by the walkers'
    integrator; walkers must run without event location (contact changes are taken at step
    ends)."""

    def __init__(self, walkers: Sequence[Walker], floor: Floor, coupling: Coupling | None = None):
        if not isinstance(floor, Floor):
            raise ValueError(f"floor must be a Platform or a Bridge, got {type(floor).__name__}")
        for w in walkers:
            if w.locate_events:
                raise ValueError(f"walker {w.name!r}: event location is not available on a moving floor "
                                 "(contact changes are taken at step ends); set locate_events off")
        super().__init__(walkers, coupling)
        self.floor = floor
        self.floor_state = floor.initial_state() if isinstance(floor, Bridge) else np.zeros((2, 1))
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

    def floor_args(self, rows: int) -> floor_kernel.FloorArgs:
        """The floor's kernel arrays for one call of ``rows`` record rows (``CoupledBatch``)."""
        n_lanes = -(-len(self.walkers) // LANES) * LANES
        return floor_kernel.floor_args(self.floor, self.floor_state, n_lanes, rows)

    def keep_floor_record(self, fa: floor_kernel.FloorArgs) -> None:
        """Keep the floor record rows a kernel call wrote into ``fa`` (``floor_args``), if it wrote any."""
        if fa.n_frec[0]:
            self._floor_chunks.append(fa.FREC[:fa.n_frec[0]].copy())

    def snapshot(self) -> Snapshot:
        """The system's snapshot (``CoupledSystem.snapshot``) and the floor's state (its degrees
        of freedom and their velocities; a platform's motion is a function of time)."""
        snap = super().snapshot()
        return Snapshot({**snap.arrays, "floor_state": self.floor_state.copy()}, snap.meta)

    def restore(self, snap: Snapshot) -> None:
        """Go on from ``snap``; the floor record starts anew, like the walkers' trajectories."""
        super().restore(snap)  # (checks that every array fits, the floor's included)
        self.floor_state[:] = snap.arrays["floor_state"]
        self._floor_chunks = []

    def run(self, duration: float, progress: Callable | None = None) -> None:
        """Advance walkers and floor by ``duration`` s (the run ends early when every walker has
        stopped: the floor is not advanced alone)."""
        fallen = {w.name for w in self.walkers if w.trajectory.status == "fell"}
        self.batch(floor=self).run(duration, progress)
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
                     f"at t = {stop_time(tr.fall_time)} s")
