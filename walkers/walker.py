"""``Walker``: one body + CPG instance with its own parameters, state and contact anchors,
advanced by the compiled kernel; ``run_lockstep`` advances several in one kernel call."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from . import kernel
from .inputs import ParamChange, Push, breakpoints, params_at, push_forces
from .kinematics import ankles
from .params import MAX_STABLE_DT, Integration, ParameterError, WalkerParams, check_run_size
from .start import Start, WalkerState, initial
from .terrain import Flat, Terrain
from .trajectory import Trajectory

METHODS = {"rk4": kernel.RK4, "gill": kernel.GILL}


class Walker:
    """One walker.

    params: WalkerParams (published values by default); terrain: a Terrain; start: a Start.
    dt: RK step (s); method: "rk4" or "gill"; locate_events: split steps at contact changes
    so event times are exact; fall_height: hip height above the floor (m) below which the
    walker has fallen; record_interval: sampling of the trajectory (s).
    """

    def __init__(self, params: WalkerParams | None = None, terrain: Terrain | None = None,
                 start: Start | None = None, *, dt: float = Integration.dt, method: str = Integration.method,
                 locate_events: bool = Integration.locate_events, fall_height: float = Integration.fall_height,
                 record_interval: float = 0.005, pushes: Sequence[Push] = (),
                 schedule: Sequence[ParamChange] = (), name: str = "walker"):
        Integration(dt, method, locate_events, fall_height)  # ParameterError names a bad one
        if not (isinstance(record_interval, (int, float)) and record_interval > 0):
            raise ParameterError(f"parameter record_interval must be > 0, got {record_interval!r}")
        self.name = name
        self.params = params if params is not None else WalkerParams()
        self.terrain = terrain if terrain is not None else Flat()
        self.start = start if start is not None else Start()
        self.dt = float(dt)
        self.method = method
        self.locate_events = bool(locate_events)
        self.fall_height = float(fall_height)
        self.record_every = max(1, int(round(record_interval / dt)))
        self.pushes = tuple(pushes)
        self.schedule = tuple(schedule)
        for ch in self.schedule:
            self.params.with_overrides(ch.set)  # fail now on an unknown parameter name
        self.state: WalkerState = initial(self.params, self.terrain, self.start)
        # input from above the rhythm generator (e.g. an agent's action), added to the tonic
        # drive of each of the 12 neurons
        self.supraspinal = np.zeros(12)
        self._swing_sides: dict[int, str] = {}
        self.status = kernel.RUNNING
        self.trajectory = Trajectory(self.params, self.dt)
        self._packed = (None, None)  # (params, packed vector) last used

    # inputs in force at time t ---------------------------------------------------------------
    def params_at(self, t: float) -> WalkerParams:
        return params_at(self.params, self.schedule, t)

    def packed_params_at(self, t: float) -> np.ndarray:
        """The kernel's parameter vector at time t (kept while the parameters are the same
        object: hashing them for the packing cache at every chunk costs more than the chunk)."""
        p = self.params_at(t)
        if p is not self._packed[0]:
            self._packed = (p, kernel.pack_params(p))
        return self._packed[1]

    def drive_at(self, t: float) -> np.ndarray:
        """Tonic input of each of the 12 neurons: u0 plus the supraspinal input."""
        return self.params_at(t).u0 + self.supraspinal

    def ext_at(self, t: float) -> np.ndarray:
        return push_forces(self.pushes, t, self._push_body)

    def swing_leg(self) -> str:
        """"right" or "left": the leg off the floor now; with both feet down (or none), the
        one whose ankle is further back — the next to swing."""
        active = self.state.active
        if active[0] != active[1]:
            return "right" if active[0] == 0 else "left"
        feet = ankles(self.state.y[:6], self.params.body)
        return "right" if feet[0, 0] < feet[1, 0] else "left"

    def _push_body(self, i, push) -> str:
        if not push.body.startswith("swing_"):
            return push.body
        if i not in self._swing_sides:  # resolved once, when the push starts
            self._swing_sides[i] = self.swing_leg()
        return f"{self._swing_sides[i]}_{push.body.removeprefix('swing_')}"

    def clone(self, state: WalkerState | None = None, record_interval: float = 0.05, dt: float | None = None,
              locate_events: bool | None = None) -> "Walker":
        """An autonomous copy (same parameters, terrain and integration unless dt/locate_events
        are given; no pushes or schedule) starting from ``state`` (default: this walker's), with
        its own empty trajectory."""
        w = Walker(self.params_at(self.state.t), self.terrain, self.start, dt=dt or self.dt, method=self.method,
                   locate_events=self.locate_events if locate_events is None else locate_events,
                   fall_height=self.fall_height, record_interval=record_interval, name=self.name)
        w.state = (state or self.state).copy()
        w.supraspinal = self.supraspinal.copy()
        return w

    @property
    def running(self) -> bool:
        return self.status == kernel.RUNNING

    def run(self, duration: float, progress: Callable | None = None) -> Trajectory:
        """Advance by ``duration`` seconds (or until a fall) and return the whole trajectory."""
        check_run_size(duration, self.dt, self.record_every * self.dt)
        run_lockstep([self], duration, progress)
        return self.trajectory


def _same(walkers, attr):
    value = getattr(walkers[0], attr)
    if any(getattr(w, attr) != value for w in walkers[1:]):
        raise ValueError(f"walkers advanced together must share {attr}, "
                         f"got {sorted({getattr(w, attr) for w in walkers})}")
    return value


def run_lockstep(walkers: Sequence[Walker], duration: float, progress: Callable | None = None,
                 chunk: float = 1.0, stepper: Callable | None = None) -> None:
    """Advance walkers together on one clock (one kernel call per chunk).

    They share dt, method, event location, terrain and sampling. The kernel is called
    between input changes (pushes, schedules) and at most every ``chunk`` seconds;
    ``progress(t_sim, t_end)`` is called after each chunk. ``stepper`` replaces
    ``kernel.simulate`` (same arguments and return value): the coupling layer passes one
    that computes coupling inputs at every step. Walkers that have stopped stay in the
    arrays with their status, so that indices are stable.
    """
    if not duration >= 0:
        raise ParameterError(f"parameter duration must be >= 0, got {duration!r}")
    stepper = stepper or kernel.simulate
    dt = _same(walkers, "dt")
    method = METHODS[_same(walkers, "method")]
    locate = _same(walkers, "locate_events")
    record_every = _same(walkers, "record_every")
    fall_height = _same(walkers, "fall_height")
    terrain = walkers[0].terrain
    if any(w.terrain != terrain for w in walkers):
        raise ValueError("walkers advanced together must share one terrain")
    tcode, tp, px, py = terrain.packed()
    step_now = int(round(walkers[0].state.t / dt))
    step_end = step_now + int(round(duration / dt))
    cuts = {step_end}
    for w in walkers:
        cuts.update(int(round(t / dt)) for t in breakpoints(w.pushes, w.schedule))
    per_chunk = max(1, int(round(chunk / dt)))
    cuts.update(range(step_now + per_chunk, step_end, per_chunk))
    cuts = sorted(c for c in cuts if step_now < c <= step_end)
    nw = len(walkers)
    for cut in cuts:
        if not any(w.running for w in walkers):
            break
        # inputs are read at the middle of the chunk's first step: an input that starts or ends
        # between grid points then acts on exactly the steps its rounded times (the cuts) bound
        t_in = (step_now + 0.5) * dt
        Y, ANC = np.empty((nw, kernel.NSTATE)), np.empty((nw, 4))
        ACT = np.empty((nw, 2), dtype=np.int64)
        P, DRIVE, EXT = np.empty((nw, kernel.NPARAM)), np.empty((nw, 12)), np.empty((nw, 10))
        status, T = np.empty(nw, dtype=np.int64), np.empty(nw)
        for i, w in enumerate(walkers):
            Y[i], ANC[i], ACT[i], T[i], status[i] = w.state.y, w.state.anchors, w.state.active, w.state.t, w.status
            P[i] = w.packed_params_at(t_in)
            DRIVE[i] = w.drive_at(t_in)
            EXT[i] = w.ext_at(t_in)
        n_steps = cut - step_now
        while n_steps > 0:
            REC = np.empty((nw, n_steps // record_every + 2, kernel.NRECCOL))
            EVENTS = np.empty((nw, int(64 * n_steps * dt) + 64, kernel.NEVCOL))
            n_rec = np.zeros(nw, dtype=np.int64)
            n_ev = np.zeros(nw, dtype=np.int64)
            done = stepper(Y, ANC, ACT, P, DRIVE, EXT, status, n_ev, T, dt, n_steps,
                           step_now, record_every, method, locate, fall_height, tcode, tp, px, py,
                           EVENTS, REC, n_rec)
            step_now += done
            n_steps -= done
            for i, w in enumerate(walkers):
                if not w.running:
                    continue
                w.trajectory.append(REC[i, :n_rec[i]].copy(), EVENTS[i, :n_ev[i]].copy())
                w.state = WalkerState(Y[i].copy(), ANC[i].copy(), ACT[i].copy(), float(T[i]))
                if status[i] != kernel.RUNNING:
                    _stop(w, int(status[i]), P[i], DRIVE[i], EXT[i], (tcode, tp, px, py))
            if not any(w.running for w in walkers):
                break
        if progress is not None:
            progress(step_now * dt, step_end * dt)


def _stop(w: Walker, status: int, p, drive, ext, terrain_packed):
    """Mark a walker as fallen or diverged, with the time and the reason, keeping its last state."""
    tcode, tp, px, py = terrain_packed
    w.status = status
    tr = w.trajectory
    t = w.state.t  # the kernel stops a walker right after the step that ended its run
    row = np.empty((1, kernel.NRECCOL))
    kernel.record_row(row[0], t, w.state.y, p, drive, ext, w.state.anchors, w.state.active,
                      tcode, tp, px, py, np.empty(kernel.NSTATE), np.empty(kernel.NAUX))
    tr.append(row, np.zeros((0, kernel.NEVCOL)))
    tr.fall_time = t
    if status == kernel.DIVERGED:
        tr.status, tr.reason = "diverged", f"state became non-finite at t = {t:.4f} s"
    else:
        h = w.state.y[1] - w.terrain.height(w.state.y[0])
        tr.status = "fell"
        tr.reason = f"hip {h:.3f} m above the floor (limit {w.fall_height} m) at t = {t:.4f} s"
