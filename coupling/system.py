"""Several walkers advanced in lockstep on one clock, with coupling inputs computed from the
partners' states at every step.

The walkers are ordinary ``walkers.Walker`` instances: this layer only writes their tonic
drive before each step (``simulate_coupled`` calls the walkers' own ``kernel.walker_step``)
and reads their touchdown events after it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
from numba import njit

from entrain.walkers import kernel, terrain
from entrain.walkers.fields import ParameterError, param
from entrain.walkers.jitcache import drop_stale
from entrain.walkers.trajectory import joined
from entrain.walkers.walker import Walker, run_lockstep

from . import rules
from .graph import Edge, mutual
from .rules import RECT, SHAPES, PulseRule, TonicRule, pulse_value, ramp_factor

drop_stale(__file__, kernel.__file__, terrain.__file__, rules.__file__)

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
def _coupling_inputs(t, Y, status, BASE, DRIVE, LAST_TD, VS, listener, source, pulse_gain,
                     tonic_gain, offset, targets, cp, sig):
    """Write every walker's drive for this step: base u0, tonic adjustment (clamped), pulses.
    sig (N, NCSIG) receives the pulse input and the u0 adjustment."""
    nw = Y.shape[0]
    for w in range(nw):
        for i in range(12):
            DRIVE[w, i] = BASE[w, i]
        sig[w, 0] = 0.0
        sig[w, 1] = 0.0
        sig[w, 2] = VS[w]
    r = ramp_factor(t, cp[C_START], cp[C_RAMP])
    if t < cp[C_START]:
        return
    if cp[C_TONIC_ON] != 0.0:
        for e in range(listener.shape[0]):
            i, j = listener[e], source[e]
            if status[j] != kernel.RUNNING:
                continue  # a fallen partner sends nothing
            sig[i, 1] += tonic_gain[e] * (cp[C_KX] * (Y[j, 0] - Y[i, 0] - offset[e]) + cp[C_KV] * (VS[j] - VS[i]))
        n_target = 12 if cp[C_TARGET_ALL] != 0.0 else 4
        for w in range(nw):
            u_adj = 0.0
            for n in range(n_target):
                u = BASE[w, n] + r * sig[w, 1]
                u = min(max(u, cp[C_U0_MIN]), cp[C_U0_MAX])
                DRIVE[w, n] = u
                u_adj = u - BASE[w, n]
            sig[w, 1] = u_adj  # the adjustment actually applied (after ramp and clamp)
    if cp[C_PULSE_ON] != 0.0:
        shape = RECT if cp[C_SHAPE] == 0.0 else 1
        for e in range(listener.shape[0]):
            i, j = listener[e], source[e]
            if status[j] != kernel.RUNNING:
                continue
            for foot in range(2):
                v = pulse_value(t - LAST_TD[j, foot], cp[C_LAT], cp[C_DUR], shape)
                if v != 0.0:
                    a = cp[C_AMP] * pulse_gain[e] * v
                    DRIVE[i, targets[foot, 0]] += a
                    DRIVE[i, targets[foot, 1]] += a
                    sig[i, 0] += a


@njit(cache=True, error_model="numpy")
def simulate_coupled(Y, ANC, ACT, P, DRIVE, EXT, status, n_events, T, dt, n_steps, step0,
                     record_every, method, locate, fall_height, tcode, tp, px, py, EVENTS, REC, n_rec,
                     listener, source, pulse_gain, tonic_gain, offset, targets, cp, LAST_TD, VS,
                     CREC, n_crec):
    """``kernel.simulate`` with coupling: before each step every walker's drive is computed
    from the partners' states; after it, touchdowns update LAST_TD (N, 2) and the speed
    estimates VS (N,). CREC (N, rows, 1 + NCSIG) records time and the coupling signals on the
    walkers' record steps. DRIVE holds the base drive on entry and is restored on return."""
    nw = Y.shape[0]
    k = np.empty((4, kernel.NSTATE))
    tmp = np.empty(kernel.NSTATE)
    y1 = np.empty(kernel.NSTATE)
    aux = np.empty(kernel.NAUX)
    BASE = DRIVE.copy()
    sig = np.zeros((nw, NCSIG))
    alpha = dt / cp[C_TAU_V] if cp[C_TAU_V] > 0.0 else 1.0
    done = n_steps
    for s in range(n_steps):
        t = (step0 + s) * dt  # from the global step: the same whatever the chunking
        _coupling_inputs(t, Y, status, BASE, DRIVE, LAST_TD, VS, listener, source, pulse_gain,
                         tonic_gain, offset, targets, cp, sig)
        full = False
        for w in range(nw):
            if status[w] != kernel.RUNNING:
                continue
            if (step0 + s) % record_every == 0 and n_crec[w] < CREC.shape[1]:
                CREC[w, n_crec[w], 0] = t
                for c in range(NCSIG):
                    CREC[w, n_crec[w], 1 + c] = sig[w, c]
                n_crec[w] += 1
            before = n_events[w]
            full |= kernel.walker_step(w, s, t, dt, step0, record_every, method, locate, fall_height,
                                       Y, ANC, ACT, P, DRIVE, EXT, status, n_events, T, tcode, tp, px, py,
                                       EVENTS, REC, n_rec, k, tmp, y1, aux)
            for e in range(before, n_events[w]):
                if EVENTS[w, e, 2] == 1.0:  # touchdown
                    LAST_TD[w, int(EVENTS[w, e, 1])] = EVENTS[w, e, 0]
            VS[w] += alpha * (Y[w, 6] - VS[w])
        if full:
            done = s + 1
            break
    for w in range(nw):
        for i in range(12):
            DRIVE[w, i] = BASE[w, i]
    return done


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

    def _stepper(self, Y, ANC, ACT, P, DRIVE, EXT, status, n_ev, T, dt, n_steps, step0,
                 record_every, method, locate, fall_height, tcode, tp, px, py, EVENTS, REC, n_rec):
        CREC = np.empty((len(self.walkers), n_steps // record_every + 2, 1 + NCSIG))
        n_crec = np.zeros(len(self.walkers), dtype=np.int64)
        done = simulate_coupled(Y, ANC, ACT, P, DRIVE, EXT, status, n_ev, T, dt, n_steps, step0,
                                record_every, method, locate, fall_height, tcode, tp, px, py, EVENTS,
                                REC, n_rec, self._listener, self._source, self._pulse_gain,
                                self._tonic_gain, self._offset, self._targets, self._cp,
                                self._last_td, self._vs, CREC, n_crec)
        for i, n in enumerate(self.names):
            if n_crec[i]:
                self._signal_chunks[n].append(CREC[i, :n_crec[i]])
        return done

    def run(self, duration: float, progress: Callable | None = None) -> None:
        run_lockstep(self.walkers, duration, progress, stepper=self._stepper)
