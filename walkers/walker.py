"""``Walker``: one body + CPG instance with its own parameters, state and contact anchors,
advanced by the batch engine; ``run_batch`` advances many independent walkers in one kernel
call per chunk, ``run_lockstep`` walkers that share a clock (one walker is a batch of one)."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from . import batch, jitcache, kernel
from .batch import Floors, Options, Recorder, State
from .layout import (DIVERGED, GILL, IN_ACT, IN_ANC, IN_DRIVE, IN_EXT, IN_P, LANES, NAUX, NEVCOL, NIN,
                     NPARAM, NRECCOL, NSTATE, RK4, RUNNING)
from .inputs import ParamChange, Push, breakpoints, params_at, push_forces
from .kinematics import ankles
from .params import MAX_STABLE_DT, Integration, ParameterError, WalkerParams, check_run_size
from .start import Start, WalkerState, initial
from .terrain import Flat, Terrain
from .trajectory import Trajectory

METHODS = {"rk4": RK4, "gill": GILL}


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
        self.status = RUNNING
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
        return self.status == RUNNING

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


def run_batch(walkers: Sequence[Walker], duration: float, progress: Callable | None = None,
              chunk: float = 1.0, threads: bool | None = None) -> None:
    """Advance independent walkers by ``duration`` seconds each (or until each falls), as
    batches: each walker keeps its own parameters, terrain, pushes, schedule, start and clock.

    Walkers that share dt, method, event location and sampling form one batch (one kernel call
    per chunk of ``chunk`` simulated seconds, or less where a walker's inputs change);
    ``threads``: spread the batch over numba's threads (default: when it has more than one
    block of LANES walkers; choose the count with ``numba.set_num_threads``). ``progress(t,
    t_end)`` is called after each kernel call with the least advanced walker's time.
    """
    groups: dict = {}
    for w in walkers:
        groups.setdefault((w.dt, w.method, w.locate_events, w.record_every), []).append(w)
    for group in groups.values():
        _run(group, duration, progress, chunk, threads, shared_cuts=False, stepper=None)


def run_lockstep(walkers: Sequence[Walker], duration: float, progress: Callable | None = None,
                 chunk: float = 1.0, stepper: Callable | None = None, threads: bool | None = None) -> None:
    """Advance walkers together: one batch whose kernel calls end, for all, at every walker's
    input changes (pushes, schedules; counted from each walker's own start) and at most every
    ``chunk`` seconds.

    They share dt, method, event location and sampling. ``stepper(opts, state, floors,
    recorder, work)`` replaces ``batch.simulate``: the coupling layer passes one that computes
    coupling inputs at every step (it must advance every lane to its end, as simulate does).
    Walkers that have stopped stay in the arrays with their status, so that indices are stable.
    """
    for attr in ("dt", "method", "locate_events", "record_every"):
        _same(walkers, attr)
    _run(walkers, duration, progress, chunk, threads, shared_cuts=True, stepper=stepper)


def _floors(walkers):
    """The kernel's floors of the walkers' terrains (each distinct terrain packed once): each
    walker's floor index, and per floor its code, parameters (4 each) and profile points."""
    index, found = [], {}
    for w in walkers:
        index.append(found.setdefault(w.terrain, len(found)))
    packed = [t.packed() for t in found]
    offset = np.cumsum([0] + [len(px) for _, _, px, _ in packed])
    tp = np.zeros(4 * len(packed))
    for f, (_, p, _, _) in enumerate(packed):
        tp[4 * f:4 * f + len(p)] = p
    return (np.array(index, dtype=np.int64), np.array([c for c, _, _, _ in packed], dtype=np.int64), tp,
            np.concatenate([px for _, _, px, _ in packed]), np.concatenate([py for _, _, _, py in packed]),
            offset.astype(np.int64))


def _cuts(w: Walker, start: int, end: int, per_chunk: int) -> list[int]:
    """The steps in (start, end] at which a walker's kernel calls end: its input changes, every
    per_chunk steps, and the end."""
    dt = w.dt
    cuts = {end, *range(start + per_chunk, end, per_chunk)}
    cuts.update(int(round(t / dt)) for t in breakpoints(w.pushes, w.schedule))
    return sorted(c for c in cuts if start < c <= end)


def _run(walkers, duration, progress, chunk, threads, shared_cuts, stepper):
    if not duration >= 0:
        raise ParameterError(f"parameter duration must be >= 0, got {duration!r}")
    jitcache.refresh()  # before the first call into compiled code: no stale machine code
    w0 = walkers[0]
    dt, every = w0.dt, w0.record_every
    opts = Options(dt, METHODS[w0.method], w0.locate_events, every)
    nw = len(walkers)
    nb = -(-nw // LANES)
    y = np.zeros((nb, NSTATE * LANES))
    x = np.zeros((nb, NIN * LANES))
    status = np.full((nb, LANES), batch.PADDING, dtype=np.int64)
    step = np.zeros((nb, LANES), dtype=np.int64)
    end = np.zeros((nb, LANES), dtype=np.int64)
    fall = np.zeros((nb, LANES))
    # the same arrays as (block, row, lane), for filling and reading lanes from Python
    Y3, X3 = y.reshape(nb, NSTATE, LANES), x.reshape(nb, NIN, LANES)
    index, code, tp, px, py, offset = _floors(walkers)
    lane_floor = np.zeros((nb, LANES), dtype=np.int64)
    lane_floor.ravel()[:nw] = index
    floors = Floors(lane_floor, code, tp, px, py, offset)
    work = batch.new_work(nb)
    st = State(y, x, status, step, end, fall)
    per_chunk = max(1, int(round(chunk / dt)))
    start = [int(round(w.state.t / dt)) for w in walkers]
    stop = [s + int(round(duration / dt)) for s in start]
    if shared_cuts:  # every walker's cuts, counted from each one's own start (clocks may differ)
        offsets = sorted(set().union(*({c - s for c in _cuts(w, s, e, per_chunk)}
                                       for w, s, e in zip(walkers, start, stop))))
        cuts = [[s + o for o in offsets] for s in start]
    else:
        cuts = [_cuts(w, s, e, per_chunk) for w, s, e in zip(walkers, start, stop)]
    nxt = [0] * nw  # index of each walker's next cut
    lanes = [divmod(i, LANES) for i in range(nw)]

    def load(i, w):  # a walker's state and its inputs in force from its current step on
        b, l = lanes[i]
        Y3[b, :, l] = w.state.y
        X3[b, IN_ANC:IN_ANC + 4, l] = w.state.anchors
        X3[b, IN_ACT:IN_ACT + 2, l] = w.state.active
        # inputs are read at the middle of the call's first step: an input that starts or ends
        # between grid points then acts on exactly the steps its rounded times (the cuts) bound
        t_in = (step[b, l] + 0.5) * dt
        X3[b, IN_P:IN_P + NPARAM, l] = w.packed_params_at(t_in)
        X3[b, IN_DRIVE:IN_DRIVE + 12, l] = w.drive_at(t_in)
        X3[b, IN_EXT:IN_EXT + 10, l] = w.ext_at(t_in)

    todo = []
    for i, w in enumerate(walkers):
        b, l = lanes[i]
        status[b, l], step[b, l], fall[b, l] = w.status, start[i], w.fall_height
        if w.running and cuts[i]:
            end[b, l] = cuts[i][0]
            load(i, w)
            todo.append(i)
    simulate = stepper or (batch.simulate_threads if (threads if threads is not None else nb > 1)
                           else batch.simulate)
    while todo:
        n_steps = max(end[lanes[i]] - step[lanes[i]] for i in todo)
        rec = Recorder(np.empty((nb, LANES, int(64 * n_steps * dt) + 64, NEVCOL)), np.zeros((nb, LANES), dtype=np.int64),
                       np.empty((nb, LANES, n_steps // every + 2, NRECCOL)), np.zeros((nb, LANES), dtype=np.int64))
        simulate(opts, st, floors, rec, work)
        still = []
        for i in todo:
            w, (b, l) = walkers[i], lanes[i]
            w.trajectory.append(rec.rows[b, l, :rec.n_rows[b, l]].copy(), rec.events[b, l, :rec.n_events[b, l]].copy())
            w.state = WalkerState(Y3[b, :, l].copy(), X3[b, IN_ANC:IN_ANC + 4, l].copy(),
                                  X3[b, IN_ACT:IN_ACT + 2, l].astype(np.int64), float(step[b, l] * dt))
            if status[b, l] != RUNNING:
                _stop(w, int(status[b, l]), X3[b, :, l])
                continue
            if step[b, l] == end[b, l]:  # at a cut: the next stretch, with its inputs
                nxt[i] += 1
                if nxt[i] == len(cuts[i]):
                    continue
                end[b, l] = cuts[i][nxt[i]]
                load(i, w)
            still.append(i)  # (or it paused with a full event buffer: continue as it is)
        todo = still
        if progress is not None:
            t_now = min((step[lanes[i]] for i in todo), default=max(stop)) * dt
            progress(t_now, max(stop) * dt)


def record_row(t, y, x_lane) -> np.ndarray:
    """One trajectory row (time, state, ground forces and torques, drive) of a walker's state y
    with the lane inputs x_lane (NIN)."""
    dy, aux = np.empty(NSTATE), np.empty(NAUX)
    kernel.rhs(y, x_lane[IN_P:IN_P + NPARAM], x_lane[IN_DRIVE:IN_DRIVE + 12], x_lane[IN_EXT:IN_EXT + 10],
               x_lane[IN_ANC:IN_ANC + 4], x_lane[IN_ACT:IN_ACT + 2], dy, aux)
    return np.concatenate([[t], y, aux, x_lane[IN_DRIVE:IN_DRIVE + 12]])


def _stop(w: Walker, status: int, x_lane):
    """Mark a walker as fallen or diverged, with the time and the reason, keeping its last state."""
    w.status = status
    tr = w.trajectory
    t = w.state.t  # the kernel stops a walker right after the step that ended its run
    tr.append(record_row(t, w.state.y, x_lane)[None, :], np.zeros((0, NEVCOL)))
    tr.fall_time = t
    if status == DIVERGED:
        tr.status, tr.reason = "diverged", f"state became non-finite at t = {t:.4f} s"
    else:
        h = w.state.y[1] - w.terrain.height(w.state.y[0])
        tr.status = "fell"
        tr.reason = f"hip {h:.3f} m above the floor (limit {w.fall_height} m) at t = {t:.4f} s"
