"""Several walkers advanced in lockstep on one clock, with coupling inputs computed from the
partners' states at every step.

The walkers are ordinary ``walkers.Walker`` instances: this layer only writes their tonic
drive before each step (``simulate_coupled`` steps them with the batch engine's own
``batch.step``, all N walkers as one batch) and reads their touchdown events after it.
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
from numba import njit, prange

from entrain.walkers import batch, floor_kernel, kernel, lanes, layout, noise, terrain, trig
from entrain.walkers.fields import ParameterError, check_argument, param
from entrain.walkers import jitcache
from entrain.walkers.layout import (C_AMP, C_DUR, C_KV, C_KX, C_LAT, C_PULSE_ON, C_RAMP, C_SHAPE, C_START,
                                   C_TARGET_ALL, C_TAU_V, C_TONIC_ON, C_U0_MAX, C_U0_MIN, CREC_T, CREC_SIG, EV_FOOT,
                                   EV_KIND, EV_T, HIP_VX, HIP_X, IN_DRIVE, IN_NZ_COEF, IN_NZ_X, LANES, NCPARAM, NCSIG,
                                   NNEURON, NZ_SEED, RUNNING, TOUCHDOWN)
from entrain.walkers.snapshot import Snapshot
from entrain.walkers.trajectory import joined
from entrain.walkers.walker import Batch, Walker

from . import rules
from .graph import Edge, mutual
from .rules import COUPLING_RULES, RECT, PulseRule, TonicRule, pulse_value, ramp_factor

jitcache.watch(__file__, batch.__file__, floor_kernel.__file__, kernel.__file__, terrain.__file__, trig.__file__,
              rules.__file__, layout.__file__, noise.__file__)



@dataclass(frozen=True)
class Coupling:
    """Coupling switched on at ``start`` (s): a contact pulse rule and/or a tonic rule (None
    = that mechanism off), applied along ``edges`` (default: everyone listens to everyone).
    There is one rule field per entry of ``rules.COUPLING_RULES``, named by it; each rule packs
    itself into its own slots of ``packed()``.

    The default start, 3 s, is after the start transient: with both mechanisms on from t = 0,
    two identical walkers 0.4 m apart make one of them fall at 2.1 s (either alone is fine).
    """

    pulse: PulseRule | None = field(default_factory=PulseRule)
    tonic: TonicRule | None = field(default_factory=TonicRule)
    edges: tuple[Edge, ...] | None = None
    start: float = param(3.0, ge=0, doc="s at which the coupling is switched on (after the start transient)")

    def __post_init__(self):
        for name, rule in COUPLING_RULES.items():
            check_argument(name, getattr(self, name), rule, optional=True)
        if self.edges is not None:
            object.__setattr__(self, "edges", check_argument("edges", self.edges, "sequence", items=Edge))
        try:
            start = check_argument("start", self.start, float, ge=0)
        except ParameterError as e:
            raise ParameterError(f"coupling start must be a finite number >= 0, got {self.start!r}") from e
        object.__setattr__(self, "start", start)

    def packed(self) -> np.ndarray:
        """The packed coupling parameters (layout.C_*): the start, then each rule present in its
        own slots (a rule that is off leaves its slots, its on-flag among them, at 0)."""
        c = np.zeros(NCPARAM)
        c[C_START] = self.start
        for name in COUPLING_RULES:
            rule = getattr(self, name)
            if rule is not None:
                rule.pack_into(c)
        return c


# The coupling data of a batch of N walkers (one tuple argument of the compiled loop): per edge
# its listener and source (walker indices), pulse and tonic gains and position offset; the rules
# (the pulse's target neurons (2, 2) and the packed parameters cp, ``layout.C_*``); the coupling
# state (each walker's last touchdown of each foot, last_td (N, 2), and smoothed speed vs (N,));
# and the coupling record crec (N, rows, CREC_SIG + NCSIG) with its counts n_crec (N,).
CouplingArgs = namedtuple("CouplingArgs", ["listener", "source", "pulse_gain", "tonic_gain", "offset", "targets", "cp",
                                           "last_td", "vs", "crec", "n_crec"])


@njit(cache=True, error_model="numpy")
def _coupling_inputs(dt, st, ca, w0, w1, e0, e1, BASE, sig):
    """Write the drive for this step of walkers w0..w1-1 (listeners of edges e0..e1-1) into
    their lane inputs: base u0, tonic adjustment (clamped), pulses, at the walker's own time
    (coupled walkers share a clock; independent groups in one batch need not). sig (N, NCSIG)
    receives the pulse input and the u0 adjustment. Walker w is lane w % LANES of block
    w // LANES."""
    listener, source, pulse_gain, tonic_gain, offset = ca.listener, ca.source, ca.pulse_gain, ca.tonic_gain, ca.offset
    targets, cp, LAST_TD, VS = ca.targets, ca.cp, ca.last_td, ca.vs
    for w in range(w0, w1):
        b, l = w // LANES, w % LANES
        for i in range(NNEURON):
            st.x[b, (IN_DRIVE + i) * LANES + l] = BASE[w, i]
        sig[w, 0] = 0.0
        sig[w, 1] = 0.0
        sig[w, 2] = VS[w]
    if cp[C_TONIC_ON] != 0.0:
        for e in range(e0, e1):
            i, j = listener[e], source[e]
            if st.step[i // LANES, i % LANES] * dt < cp[C_START]:
                continue
            if st.status[j // LANES, j % LANES] != RUNNING:
                continue  # a fallen partner sends nothing
            xi = st.y[i // LANES, HIP_X * LANES + i % LANES]
            xj = st.y[j // LANES, HIP_X * LANES + j % LANES]
            sensed = xj - xi + st.x[i // LANES, IN_NZ_X * LANES + i % LANES]  # + the listener's sensing error
            sig[i, 1] += tonic_gain[e] * (cp[C_KX] * (sensed - offset[e]) + cp[C_KV] * (VS[j] - VS[i]))
        n_target = NNEURON if cp[C_TARGET_ALL] != 0.0 else 4
        for w in range(w0, w1):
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
        for e in range(e0, e1):
            i, j = listener[e], source[e]
            b, l = i // LANES, i % LANES
            t = st.step[b, l] * dt
            if t < cp[C_START] or st.status[j // LANES, j % LANES] != RUNNING:
                continue
            seed_j = st.x[j // LANES, (IN_NZ_COEF + NZ_SEED) * LANES + j % LANES]
            for foot in range(2):
                td = LAST_TD[j, foot]
                late = noise.touchdown_jitter(st.x[b], l, seed_j, np.int64(round(td / dt)), foot)
                v = pulse_value(t - td - late, cp[C_LAT], cp[C_DUR], shape)
                if v != 0.0:
                    a = cp[C_AMP] * pulse_gain[e] * v
                    st.x[b, (IN_DRIVE + targets[foot, 0]) * LANES + l] += a
                    st.x[b, (IN_DRIVE + targets[foot, 1]) * LANES + l] += a
                    sig[i, 0] += a


@njit(cache=True, error_model="numpy", inline="always")  # (expanded in its two callers: batch.py's LINK)
def _run_coupled(opts, st, fl, rec, work, ca, w0, w1, e0, e1, BASE, sig, floor):
    """The coupled loop of walkers w0..w1-1 (whole blocks; their coupling edges e0..e1-1 and
    the sources these name are among them): until none is live, or an event buffer is nearly
    full (all stop after the same step), every step: drives, coupling record, the step (of
    their blocks, or of every walker and the floor), touchdowns and speed estimates."""
    LAST_TD, VS, CREC, n_crec = ca.last_td, ca.vs, ca.crec, ca.n_crec
    before = np.zeros(w1 - w0, dtype=np.int64)  # each walker's step and event count before the step
    before_ev = np.zeros(w1 - w0, dtype=np.int64)
    alpha = opts.dt / ca.cp[C_TAU_V] if ca.cp[C_TAU_V] > 0.0 else 1.0
    ev_cap = rec.events.shape[2] - batch.EVENT_MARGIN
    b0, b1 = w0 // LANES, (w1 - 1) // LANES + 1
    while True:
        live = full = False
        for w in range(w0, w1):
            b, l = w // LANES, w % LANES
            if lanes.live(st.status, st.step, st.end, rec.n_events, b, l, ev_cap):
                live = True
            elif st.status[b, l] == RUNNING and st.step[b, l] < st.end[b, l]:
                full = True  # its event buffer: return; the caller empties the buffers and calls again
        if full or not live:
            break
        _coupling_inputs(opts.dt, st, ca, w0, w1, e0, e1, BASE, sig)
        for w in range(w0, w1):
            b, l = w // LANES, w % LANES
            before[w - w0] = st.step[b, l]
            before_ev[w - w0] = rec.n_events[b, l]
            if (lanes.live(st.status, st.step, st.end, rec.n_events, b, l, ev_cap)
                    and st.step[b, l] % opts.record_every == 0 and n_crec[w] < CREC.shape[1]):
                CREC[w, n_crec[w], CREC_T] = st.step[b, l] * opts.dt  # from the step count: the same whatever the chunking
                for c in range(NCSIG):
                    CREC[w, n_crec[w], CREC_SIG + c] = sig[w, c]
                n_crec[w] += 1
        batch.step(opts, st, fl, rec, work, b0, b1, floor)  # (with a floor: every block, and the floor)
        for w in range(w0, w1):
            b, l = w // LANES, w % LANES
            if st.step[b, l] == before[w - w0]:
                continue  # not advanced (stopped, or at its end)
            for e in range(before_ev[w - w0], rec.n_events[b, l]):
                if rec.events[b, l, e, EV_KIND] == TOUCHDOWN:
                    LAST_TD[w, int(rec.events[b, l, e, EV_FOOT])] = rec.events[b, l, e, EV_T]
            VS[w] += alpha * (st.y[b, HIP_VX * LANES + l] - VS[w])


@njit(cache=True, error_model="numpy")
def _base_drive(st, nw):
    """The drive rows of nw walkers (N, NNEURON): the base drive the coupling adds to."""
    BASE = np.empty((nw, NNEURON))
    for w in range(nw):
        b, l = w // LANES, w % LANES
        for i in range(NNEURON):
            BASE[w, i] = st.x[b, (IN_DRIVE + i) * LANES + l]
    return BASE


@njit(cache=True, error_model="numpy")
def _restore_drive(st, BASE):
    for w in range(BASE.shape[0]):
        b, l = w // LANES, w % LANES
        for i in range(NNEURON):
            st.x[b, (IN_DRIVE + i) * LANES + l] = BASE[w, i]


@njit(cache=True, error_model="numpy")
def simulate_coupled(opts, st, fl, rec, work, ca, floor=None):
    """``batch.simulate`` for the N walkers of the coupling data ``ca`` (``CouplingArgs``):
    before each step every walker's drive is computed from the partners' states; after it,
    touchdowns update ca.last_td and the speed estimates ca.vs; ca.crec records time and the
    coupling signals on the walkers' record steps. The drive rows hold the base drive on entry
    and are restored on return. Stops early (all walkers after the same step) when an event
    buffer is nearly full. ``floor``: a moving floor's ``floor_kernel.FloorArgs``, stepped with
    the walkers."""
    nw = ca.vs.shape[0]
    BASE = _base_drive(st, nw)
    sig = np.zeros((nw, NCSIG))
    _run_coupled(opts, st, fl, rec, work, ca, 0, nw, 0, ca.listener.shape[0], BASE, sig, floor)
    _restore_drive(st, BASE)


@njit(cache=True, error_model="numpy", parallel=True)
def simulate_coupled_threads(opts, st, fl, rec, work, ca, block_edges):
    """``simulate_coupled`` with each block of lanes on a thread of its own (``prange``; count:
    ``numba.set_num_threads``), for coupling that stays within blocks: the edges of block b are
    block_edges[b]..block_edges[b + 1] - 1 and name only its walkers. The same numbers (a block
    stops on its own when one of its event buffers is nearly full)."""
    nw = ca.vs.shape[0]
    BASE = _base_drive(st, nw)
    sig = np.zeros((nw, NCSIG))
    for b in prange(st.y.shape[0]):
        _run_coupled(opts, st, fl, rec, work, ca, b * LANES, min(nw, (b + 1) * LANES), block_edges[b],
                     block_edges[b + 1], BASE, sig, None)
    _restore_drive(st, BASE)


class CoupledSystem:
    """Walkers (all on one terrain, same dt) coupled by ``coupling``; ``run`` advances them in
    lockstep. ``signals[name]`` holds the coupling signals of each walker: columns time,
    pulse input (sum over the hip neurons' added input), u0 adjustment, smoothed speed."""

    def __init__(self, walkers: Sequence[Walker], coupling: Coupling | None):
        walkers = check_argument("walkers", walkers, "sequence", items=Walker)
        if not walkers:
            raise ParameterError("argument walkers must hold at least one Walker, got an empty list")
        check_argument("coupling", coupling, Coupling, optional=True)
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
        self._owner: CoupledBatch | None = None  # the batch that holds the latest coupling state
        self._own: CoupledBatch | None = None  # this system's own batch (kept across runs)

    @property
    def signals(self) -> dict:
        """Coupling signals per walker (chunks joined on first use: appending is O(1))."""
        if self._owner is not None:
            self._owner.sync()
        return {n: joined(chunks, CREC_SIG + NCSIG) for n, chunks in self._signal_chunks.items()}

    @property
    def names(self):
        """The walkers' names, in order."""
        return [w.name for w in self.walkers]

    def run(self, duration: float, progress: Callable | None = None) -> None:
        """Advance the walkers in lockstep by ``duration`` s, coupled at every step, on the system's own
        batch; ``progress(t, t_end)``, if given, is told how far the run is."""
        duration = check_argument("duration", duration, float, ge=0)
        if progress is not None and not callable(progress):
            raise ParameterError(f"argument progress must be a function (t, t_end) or None, got {progress!r}")
        self.batch().run(duration, progress)

    def batch(self, floor=None) -> "CoupledBatch":
        """This system's own batch, kept across runs (``floor``: see ``CoupledBatch``)."""
        if self._own is None or self._own.floor is not floor:
            self._own = CoupledBatch([self], floor)
        return self._own

    def snapshot(self) -> Snapshot:
        """What the system's run goes on from (copies): each walker's (``Walker.snapshot``,
        arrays under ``w<i>_``) and the coupling state: the partners' last touchdowns and the
        smoothed speed estimates."""
        if self._owner is not None:
            self._owner.sync()
        parts = {f"w{i}_": w.snapshot() for i, w in enumerate(self.walkers)}
        return Snapshot.of_parts(parts, {"last_td": self._last_td.copy(), "vs": self._vs.copy()},
                                 {"walkers": [p.meta for p in parts.values()]})

    def restore(self, snap: Snapshot) -> None:
        """Go on from ``snap`` (of this system or one built the same way); the walkers'
        trajectories and the coupling signals start anew. One that does not fit raises ValueError
        (or KeyError, TypeError): before anything is changed when its arrays do not fit, else
        perhaps with some walkers restored (build the system again)."""
        snap.check_fits(self.snapshot(), "system snapshot")
        if not isinstance(snap.meta.get("walkers"), list) or len(snap.meta["walkers"]) != len(self.walkers):
            raise ValueError(f"system snapshot: its walkers are not this system's {len(self.walkers)}")
        parts = [snap.part(f"w{i}_", "walkers", i) for i in range(len(self.walkers))]
        for w, p in zip(self.walkers, parts):
            p.check_fits(w.snapshot(), f"walker {w.name!r}")
        for w, p in zip(self.walkers, parts):
            w.restore(p)
        self._last_td[:] = snap.arrays["last_td"]
        self._vs[:] = snap.arrays["vs"]
        self._signal_chunks = {n: [] for n in self._signal_chunks}
        self._owner = None  # the batch takes the coupling state from the system at its next run


class CoupledBatch(batch.Stepper):
    """Coupled systems (each its own walkers, edges and coupling state, e.g. the pairs of a
    vector environment) as one batch kept across runs (``walkers.walker.Batch``): one kernel
    call per chunk for all, with the coupling computed at every step (``simulate_coupled``).

    Their couplings must have the same rules (edges and gains may differ); their walkers the
    same dt, method, event location and sampling. ``floor``: a moving floor under all of them
    (``floor.FloorSystem``: ``floor_args(rows)`` gives its kernel arrays for a call,
    ``keep_floor_record`` takes them back), stepped with the walkers (``floor_kernel``).
    The coupling signals are recorded across calls like the walkers' rows and copied out to
    the systems on ``sync`` (reading ``signals`` or a walker's state or trajectory does it).

    ``threads=True``: when every coupling edge stays within a block of LANES walkers (e.g.
    pairs), run the blocks on numba's threads (``simulate_coupled_threads``): for idle cores;
    on a machine whose cores are busy it is several times slower (a block waits for a
    descheduled thread), so it is off by default.
    """

    def __init__(self, systems: Sequence[CoupledSystem], floor=None, threads: bool = False):
        self.systems = list(systems)
        cp, targets = self.systems[0]._cp, self.systems[0]._targets
        for s in self.systems[1:]:
            if not (np.array_equal(s._cp, cp) and np.array_equal(s._targets, targets)):
                raise ValueError("coupled systems run together must share their coupling rules")
        self.cp, self.targets, self.floor = cp, targets, floor
        self.first = np.cumsum([0] + [len(s.walkers) for s in self.systems])
        self.edge_first = np.cumsum([0] + [len(s._listener) for s in self.systems])
        self.listener = np.concatenate([s._listener + k for s, k in zip(self.systems, self.first)])
        self.source = np.concatenate([s._source + k for s, k in zip(self.systems, self.first)])
        self.pulse_gain = np.concatenate([s._pulse_gain for s in self.systems])
        self.tonic_gain = np.concatenate([s._tonic_gain for s in self.systems])
        self.offset = np.concatenate([s._offset for s in self.systems])
        nw = int(self.first[-1])
        self.threads = bool(threads)
        self.block_edges = self._block_edges()
        self.last_td = np.zeros((nw, 2))
        self.vs = np.zeros(nw)
        self.CREC: np.ndarray | None = None
        self.n_crec = np.zeros(nw, dtype=np.int64)
        self.batch = Batch([w for s in self.systems for w in s.walkers], stepper=self)
        for k, s in enumerate(self.systems):
            self._take(k, s)

    def _block_edges(self):
        """Where each block's edges begin (nb + 1), if threads were asked for and the blocks
        can run on threads of their own: no floor, every edge within a block, edges in block
        order (the order of a listener's edges is kept, and with it its sums); else None."""
        nw = int(self.first[-1])
        nb = -(-nw // LANES)
        if not self.threads or self.floor is not None or nb < 2:
            return None
        lb, sb = self.listener // LANES, self.source // LANES
        if np.any(lb != sb) or np.any(np.diff(lb) < 0):
            return None
        return np.searchsorted(lb, np.arange(nb + 1)).astype(np.int64)

    def _take(self, k: int, s: CoupledSystem) -> None:
        """System k's coupling state (the latest: from the batch that had it) into the arrays."""
        if s._owner is not None and s._owner is not self:
            s._owner.sync()
        a, b = self.first[k], self.first[k + 1]
        self.last_td[a:b] = s._last_td
        self.vs[a:b] = s._vs
        s._owner = self

    def replace(self, k: int, system: CoupledSystem) -> None:
        """Put ``system`` in place k (same number of walkers and edges, same rules) instead of
        the system there, which keeps its state and records."""
        old = self.systems[k]
        if (len(system.walkers), len(system._listener)) != (len(old.walkers), len(old._listener)) \
                or not (np.array_equal(system._cp, self.cp) and np.array_equal(system._targets, self.targets)):
            raise ValueError("a coupled system replaced in a batch must have the same walkers, edges and rules")
        self.sync()
        if old._owner is self:
            old._owner = None
        self.systems[k] = system
        e0, e1, w0 = self.edge_first[k], self.edge_first[k + 1], self.first[k]
        self.listener[e0:e1] = system._listener + w0
        self.source[e0:e1] = system._source + w0
        self.block_edges = self._block_edges()
        self.pulse_gain[e0:e1] = system._pulse_gain
        self.tonic_gain[e0:e1] = system._tonic_gain
        self.offset[e0:e1] = system._offset
        for i, w in enumerate(system.walkers):
            self.batch.replace(w0 + i, w)
        self._take(k, system)

    def run(self, duration: float, progress: Callable | None = None) -> "CoupledBatch":
        """Advance every system by ``duration`` s (each one's coupling state taken first where another
        batch held it); returns the batch."""
        for k, s in enumerate(self.systems):
            if s._owner is not self:
                self._take(k, s)
        self.batch.run(duration, progress)
        return self

    def sync(self) -> None:
        """Walkers' states and rows, and the coupling signals and state, copied out."""
        self.batch.sync()

    def close(self) -> None:
        """Sync and let the walkers go; no system takes its coupling state from this batch any more."""
        self.batch.close()
        for s in self.systems:
            if s._owner is self:
                s._owner = None

    # the batch's stepper -------------------------------------------------------------------
    def __call__(self, opts, st, fl, rec, work):
        rows = rec.rows.shape[2]
        if self.CREC is None or self.CREC.shape[1] != rows:  # (the batch syncs before a new recorder)
            self.CREC = np.empty((len(self.vs), rows, CREC_SIG + NCSIG))
        ca = CouplingArgs(self.listener, self.source, self.pulse_gain, self.tonic_gain, self.offset, self.targets,
                          self.cp, self.last_td, self.vs, self.CREC, self.n_crec)
        if self.block_edges is not None:
            simulate_coupled_threads(opts, st, fl, rec, work, ca, self.block_edges)
            return
        fa = None if self.floor is None else self.floor.floor_args(rows)
        simulate_coupled(opts, st, fl, rec, work, ca, fa)
        if self.floor is not None:
            self.floor.keep_floor_record(fa)

    def flush(self) -> None:
        """(``batch.Stepper``: called by the batch's sync.) Coupling signals and state out to the
        systems."""
        for k, s in enumerate(self.systems):
            if s._owner is not self:
                continue
            a = self.first[k]
            for i, chunks in enumerate(s._signal_chunks.values()):
                if self.n_crec[a + i]:
                    chunks.append(self.CREC[a + i, :self.n_crec[a + i]].copy())
            s._last_td[:] = self.last_td[a:self.first[k + 1]]
            s._vs[:] = self.vs[a:self.first[k + 1]]
        self.n_crec[:] = 0


def run_together(systems: Sequence[CoupledSystem], duration: float, progress: Callable | None = None,
                 floor=None) -> None:
    """Advance several coupled systems by ``duration`` as one batch (``CoupledBatch``, made for
    this run): one kernel call per chunk for all."""
    CoupledBatch(systems, floor).run(duration, progress).close()
