"""Several walkers advanced in lockstep on one clock, with coupling inputs computed from the
partners' states at every step.

The walkers are ordinary ``walkers.Walker`` instances: this layer only writes their tonic
drive before each step (``simulate_coupled`` steps them with the batch engine's own
``batch.step_block``, all N walkers as one batch) and reads their touchdown events after it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
from numba import njit

from entrain.walkers import batch, floor_kernel, kernel, terrain, trig
from entrain.walkers.fields import ParameterError, param
from entrain.walkers import jitcache
from entrain.walkers.layout import EV_FOOT, EV_KIND, EV_T, HIP_VX, HIP_X, IN_DRIVE, LANES, NNEURON, RUNNING, TOUCHDOWN
from entrain.walkers.trajectory import joined
from entrain.walkers.walker import Walker, run_lockstep

from . import rules
from .graph import Edge, mutual
from .rules import RECT, SHAPES, PulseRule, TonicRule, pulse_value, ramp_factor

jitcache.watch(__file__, batch.__file__, floor_kernel.__file__, kernel.__file__, terrain.__file__, trig.__file__, rules.__file__)

NCSIG = 3  # coupling signals recorded per walker: pulse input, u0 adjustment, smoothed speed

# packed coupling parameters
(C_START, C_PULSE_ON, C_AMP, C_LAT, C_DUR, C_SHAPE, C_TONIC_ON, C_KX, C_KV, C_TAU_V, C_RAMP,
 C_U0_MIN, C_U0_MAX, C_TARGET_ALL) = range(14)
NCPARAM = 14


@dataclass(frozen=True)
class Coupling:
    """Coupling switched on at ``start`` (s): a contact pulse rule and/or a tonic rule (None
    = that mechanism off), applied along ``edges`` (default: everyone listens to everyone).

    The default start, 3 s, is after the start transient: with both mechanisms on from t = 0,
    two identical walkers 0.4 m apart make one of them fall at 2.1 s (either alone is fine).
    """

    pulse: PulseRule | None = field(default_factory=PulseRule)
    tonic: TonicRule | None = field(default_factory=TonicRule)
    edges: tuple[Edge, ...] | None = None
    start: float = param(3.0, ge=0, doc="s at which the coupling is switched on (after the start transient)")

    def __post_init__(self):
        if not isinstance(self.start, (int, float)) or isinstance(self.start, bool) or not math.isfinite(self.start) \
                or self.start < 0:
            raise ParameterError(f"coupling start must be a finite number >= 0, got {self.start!r}")

    def packed(self) -> np.ndarray:
        c = np.zeros(NCPARAM)
        c[C_START] = self.start
        if self.pulse is not None:
            p = self.pulse
            c[[C_PULSE_ON, C_AMP, C_LAT, C_DUR, C_SHAPE]] = 1.0, p.amplitude, p.latency, p.duration, SHAPES.index(p.shape)
        if self.tonic is not None:
            r = self.tonic
            c[[C_TONIC_ON, C_KX, C_KV, C_TAU_V, C_RAMP, C_U0_MIN, C_U0_MAX, C_TARGET_ALL]] = (
                1.0, r.kx, r.kv, r.speed_tau, r.ramp, r.u0_min, r.u0_max, 1.0 if r.target == "all" else 0.0)
        return c


@njit(cache=True, error_model="numpy")
def _coupling_inputs(dt, st, BASE, LAST_TD, VS, listener, source, pulse_gain, tonic_gain, offset,
                     targets, cp, sig):
    """Write every walker's drive for this step into its lane inputs: base u0, tonic adjustment
    (clamped), pulses, at the walker's own time (coupled walkers share a clock; independent
    groups in one batch need not). sig (N, NCSIG) receives the pulse input and the u0
    adjustment. Walker w is lane w % LANES of block w // LANES."""
    nw = BASE.shape[0]
    for w in range(nw):
        b, l = w // LANES, w % LANES
        for i in range(NNEURON):
            st.x[b, (IN_DRIVE + i) * LANES + l] = BASE[w, i]
        sig[w, 0] = 0.0
        sig[w, 1] = 0.0
        sig[w, 2] = VS[w]
    if cp[C_TONIC_ON] != 0.0:
        for e in range(listener.shape[0]):
            i, j = listener[e], source[e]
            if st.step[i // LANES, i % LANES] * dt < cp[C_START]:
                continue
            if st.status[j // LANES, j % LANES] != RUNNING:
                continue  # a fallen partner sends nothing
            xi = st.y[i // LANES, HIP_X * LANES + i % LANES]
            xj = st.y[j // LANES, HIP_X * LANES + j % LANES]
            sig[i, 1] += tonic_gain[e] * (cp[C_KX] * (xj - xi - offset[e]) + cp[C_KV] * (VS[j] - VS[i]))
        n_target = NNEURON if cp[C_TARGET_ALL] != 0.0 else 4
        for w in range(nw):
            b, l = w // LANES, w % LANES
            t = st.step[b, l] * dt
            if t < cp[C_START]:
                continue
            r = ramp_factor(t, cp[C_START], cp[C_RAMP])
            u_adj = 0.0
            for n in range(n_target):
                u = BASE[w, n] + r * sig[w, 1]
                u = min(max(u, cp[C_U0_MIN]), cp[C_U0_MAX])
                st.x[b, (IN_DRIVE + n) * LANES + l] = u
                u_adj = u - BASE[w, n]
            sig[w, 1] = u_adj  # the adjustment actually applied (after ramp and clamp)
    if cp[C_PULSE_ON] != 0.0:
        shape = RECT if cp[C_SHAPE] == 0.0 else 1
        for e in range(listener.shape[0]):
            i, j = listener[e], source[e]
            b, l = i // LANES, i % LANES
            t = st.step[b, l] * dt
            if t < cp[C_START] or st.status[j // LANES, j % LANES] != RUNNING:
                continue
            for foot in range(2):
                v = pulse_value(t - LAST_TD[j, foot], cp[C_LAT], cp[C_DUR], shape)
                if v != 0.0:
                    a = cp[C_AMP] * pulse_gain[e] * v
                    st.x[b, (IN_DRIVE + targets[foot, 0]) * LANES + l] += a
                    st.x[b, (IN_DRIVE + targets[foot, 1]) * LANES + l] += a
                    sig[i, 0] += a


@njit(cache=True, error_model="numpy")
def simulate_coupled(opts, st, fl, rec, work, nw, listener, source, pulse_gain, tonic_gain, offset,
                     targets, cp, LAST_TD, VS, CREC, n_crec, floor=None):
    """``batch.simulate`` for nw walkers with coupling: before each step every walker's drive
    is computed from the partners' states; after it, touchdowns update LAST_TD (N, 2) and the
    speed estimates VS (N,). CREC (N, rows, 1 + NCSIG) records time and the coupling signals on
    the walkers' record steps. The drive rows hold the base drive on entry and are restored on
    return. Stops early (all walkers after the same step) when an event buffer is nearly full."""
    BASE = np.empty((nw, NNEURON))
    for w in range(nw):
        b, l = w // LANES, w % LANES
        for i in range(NNEURON):
            BASE[w, i] = st.x[b, (IN_DRIVE + i) * LANES + l]
    sig = np.zeros((nw, NCSIG))
    before = np.zeros(nw, dtype=np.int64)  # each walker's step and event count before the step
    before_ev = np.zeros(nw, dtype=np.int64)
    alpha = opts.dt / cp[C_TAU_V] if cp[C_TAU_V] > 0.0 else 1.0
    solo = batch.new_solo()
    ev_cap = rec.events.shape[2] - batch.EVENT_MARGIN
    while True:
        live = False
        for w in range(nw):
            b, l = w // LANES, w % LANES
            if st.status[b, l] == RUNNING and st.step[b, l] < st.end[b, l]:
                live = True
                if rec.n_events[b, l] >= ev_cap:
                    live = False  # return; the caller empties the buffers and calls again
                    break
        if not live:
            break
        _coupling_inputs(opts.dt, st, BASE, LAST_TD, VS, listener, source, pulse_gain, tonic_gain, offset,
                         targets, cp, sig)
        for w in range(nw):
            b, l = w // LANES, w % LANES
            before[w] = st.step[b, l]
            before_ev[w] = rec.n_events[b, l]
            if (st.status[b, l] == RUNNING and st.step[b, l] < st.end[b, l] and st.step[b, l] % opts.record_every == 0
                    and n_crec[w] < CREC.shape[1]):
                CREC[w, n_crec[w], 0] = st.step[b, l] * opts.dt  # from the step count: the same whatever the chunking
                for c in range(NCSIG):
                    CREC[w, n_crec[w], 1 + c] = sig[w, c]
                n_crec[w] += 1
        if floor is None:
            for b in range(st.y.shape[0]):
                batch.step_block(b, opts, st, fl, rec, work, solo)
        else:  # walkers and their moving floor in one step (floor_kernel.FloorArgs)
            floor_kernel.floor_step(opts, st, fl, rec, work, floor)
        for w in range(nw):
            b, l = w // LANES, w % LANES
            if st.step[b, l] == before[w]:
                continue  # not advanced (stopped, or at its end)
            for e in range(before_ev[w], rec.n_events[b, l]):
                if rec.events[b, l, e, EV_KIND] == TOUCHDOWN:
                    LAST_TD[w, int(rec.events[b, l, e, EV_FOOT])] = rec.events[b, l, e, EV_T]
            VS[w] += alpha * (st.y[b, HIP_VX * LANES + l] - VS[w])
    for w in range(nw):
        b, l = w // LANES, w % LANES
        for i in range(NNEURON):
            st.x[b, (IN_DRIVE + i) * LANES + l] = BASE[w, i]


class CoupledSystem:
    """Walkers (all on one terrain, same dt) coupled by ``coupling``; ``run`` advances them in
    lockstep. ``signals[name]`` holds the coupling signals of each walker: columns time,
    pulse input (sum over the hip neurons' added input), u0 adjustment, smoothed speed."""

    def __init__(self, walkers: Sequence[Walker], coupling: Coupling | None):
        self.walkers = list(walkers)
        names = [w.name for w in self.walkers]
        if len(set(names)) != len(names):
            raise ValueError(f"walker names must be unique, got {names}")
        self.coupling = coupling
        edges = [] if coupling is None else list(coupling.edges if coupling.edges is not None else mutual(names))
        for e in edges:
            for n in (e.listener, e.source):
                if n not in names:
                    raise ValueError(f"coupling edge names walker {n!r}, not one of {names}")
        self.edges = edges
        idx = {n: i for i, n in enumerate(names)}
        self._listener = np.array([idx[e.listener] for e in edges], dtype=np.int64)
        self._source = np.array([idx[e.source] for e in edges], dtype=np.int64)
        self._pulse_gain = np.array([e.pulse_gain for e in edges], dtype=float)
        self._tonic_gain = np.array([e.tonic_gain for e in edges], dtype=float)
        self._offset = np.array([e.offset for e in edges], dtype=float)
        self._cp = coupling.packed() if coupling is not None else np.zeros(NCPARAM)
        if coupling is None or coupling.tonic is None:
            self._cp[C_TAU_V] = 1.0  # speed estimate still kept, for the record
        else:
            self._cp[C_TAU_V] = coupling.tonic.speed_tau
        pulse = coupling.pulse if coupling is not None and coupling.pulse is not None else PulseRule()
        self._targets = pulse.targets
        self._last_td = np.full((len(names), 2), -1e9)
        self._vs = np.array([w.state.y[6] for w in self.walkers])
        self._signal_chunks = {n: [] for n in names}

    @property
    def signals(self) -> dict:
        """Coupling signals per walker (chunks joined on first use: appending is O(1))."""
        return {n: joined(chunks, 1 + NCSIG) for n, chunks in self._signal_chunks.items()}

    @property
    def names(self):
        return [w.name for w in self.walkers]

    def run(self, duration: float, progress: Callable | None = None) -> None:
        run_together([self], duration, progress)


def run_together(systems: Sequence[CoupledSystem], duration: float, progress: Callable | None = None,
                 floor=None) -> None:
    """Advance several coupled systems (each its own walkers, edges and coupling state, e.g. the
    pairs of a vector environment) by ``duration`` as one batch: one kernel call per chunk for
    all. Their couplings must have the same rules (edges and gains may differ); their walkers the
    same dt, method, event location and sampling. ``floor``: a moving floor under all of them
    (``floor.FloorSystem``: ``floor_args(rows)`` gives its kernel arrays for a call,
    ``keep_floor_record`` takes them back), stepped with the walkers (``floor_kernel``)."""
    walkers = [w for s in systems for w in s.walkers]
    cp, targets = systems[0]._cp, systems[0]._targets
    for s in systems[1:]:
        if not (np.array_equal(s._cp, cp) and np.array_equal(s._targets, targets)):
            raise ValueError("coupled systems run together must share their coupling rules")
    first = np.cumsum([0] + [len(s.walkers) for s in systems])
    listener = np.concatenate([s._listener + k for s, k in zip(systems, first)])
    source = np.concatenate([s._source + k for s, k in zip(systems, first)])
    pulse_gain = np.concatenate([s._pulse_gain for s in systems])
    tonic_gain = np.concatenate([s._tonic_gain for s in systems])
    offset = np.concatenate([s._offset for s in systems])
    last_td = np.concatenate([s._last_td for s in systems])
    vs = np.concatenate([s._vs for s in systems])
    chunks = [c for s in systems for c in s._signal_chunks.values()]
    nw = len(walkers)

    def stepper(opts, st, fl, rec, work):
        CREC = np.empty((nw, rec.rows.shape[2], 1 + NCSIG))
        n_crec = np.zeros(nw, dtype=np.int64)
        fa = None if floor is None else floor.floor_args(rec.rows.shape[2])
        simulate_coupled(opts, st, fl, rec, work, nw, listener, source, pulse_gain, tonic_gain, offset,
                         targets, cp, last_td, vs, CREC, n_crec, fa)
        if floor is not None:
            floor.keep_floor_record(fa)
        for i in range(nw):
            if n_crec[i]:
                chunks[i].append(CREC[i, :n_crec[i]])

    run_lockstep(walkers, duration, progress, stepper=stepper)
    for s, k in zip(systems, first):
        s._last_td[:] = last_td[k:k + len(s.walkers)]
        s._vs[:] = vs[k:k + len(s.walkers)]
