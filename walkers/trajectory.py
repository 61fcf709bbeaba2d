"""A recorded run of one walker: sampled states and the contact events with their times."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .layout import (AUX_FG, AUX_TORQUE, HIP_X, NNEURON, NQ, RATE, U, V, EV_FOOT, EV_KIND, EV_T, NAUX, NEVCOL, NRECCOL, NSTATE, REC_AUX, REC_DRIVE, REC_STATE,
                     REC_T, TOUCHDOWN, LIFTOFF)
from .kinematics import ankles, constraint_residual, coordinates, rates
from .params import WalkerParams

_S, _A, _D = REC_STATE, REC_AUX, REC_DRIVE  # column offsets of state, aux and drive in a record row


def joined(chunks: list, ncol: int) -> np.ndarray:
    """The rows of a list of (n_i, ncol) arrays as one array, joined once and kept in the list
    (recording appends chunks in O(1); the first read after new chunks joins them)."""
    if len(chunks) != 1:
        chunks[:] = [np.concatenate(chunks) if chunks else np.zeros((0, ncol))]
    return chunks[0]


def stop_time(t: float) -> str:
    """The time of a fall or divergence as its reason gives it: every digit of the step's time
    (0.00025 s at dt = 2.5e-4, not 0.0003), without the float's noise (10.658500000000001 s: 10.6585)."""
    return f"{t:.12g}"


@dataclass
class Trajectory:
    """Arrays are sampled every ``record_interval`` seconds; events are exact (or rounded to
    dt when event location is off). ``status`` is "ok", "fell" or "diverged"."""

    params: WalkerParams
    dt: float
    status: str = "ok"
    fall_time: float | None = None
    reason: str = ""
    _row_chunks: list = field(default_factory=list, repr=False)
    _event_chunks: list = field(default_factory=list, repr=False)

    @property
    def rows(self) -> np.ndarray:
        """(n, NRECCOL) samples: time, state, aux, drive (chunks joined on first use)."""
        return self._joined("_row_chunks", NRECCOL)

    @property
    def event_rows(self) -> np.ndarray:
        """(n, NEVCOL) events: time, foot, kind, anchor x, anchor y, state."""
        return self._joined("_event_chunks", NEVCOL)

    def _joined(self, name, ncol):
        return joined(getattr(self, name), ncol)

    # --- sampled signals -----------------------------------------------------------------
    @property
    def t(self):
        """sample times (s)"""
        return self.rows[:, REC_T]

    @property
    def state(self):
        """(n, NSTATE) state at each sample: q, q', u, v"""
        return self.rows[:, _S:_S + NSTATE]

    @property
    def q(self):
        """hip x, hip y, x5, x8, x11, x14"""
        return self.rows[:, _S + HIP_X:_S + NQ]

    @property
    def qd(self):
        """q': rates of hip x, hip y, x5, x8, x11, x14"""
        return self.rows[:, _S + RATE:_S + RATE + NQ]

    @property
    def u(self):
        """neural states u1..u12"""
        return self.rows[:, _S + U:_S + U + NNEURON]

    @property
    def v(self):
        """neural states v1..v12"""
        return self.rows[:, _S + V:_S + V + NNEURON]

    @property
    def neural_output(self):
        """y1..y12 = max(0, u)"""
        return np.maximum(self.u, 0.0)

    @property
    def ground_forces(self):
        """Fg1..Fg4: right x, right y, left x, left y (N)"""
        return self.rows[:, _A + AUX_FG.start:_A + AUX_FG.stop]

    @property
    def torques(self):
        """Tr1..Tr6 (N·m)"""
        return self.rows[:, _A + AUX_TORQUE.start:_A + AUX_TORQUE.stop]

    @property
    def drive(self):
        """tonic input actually applied to each of the 12 neurons"""
        return self.rows[:, _D:_D + NNEURON]

    @property
    def contact(self):
        """(n, 2) bool: Fgy > 0 for right, left (the CPG's gate)"""
        return self.ground_forces[:, [1, 3]] > 0.0

    @property
    def x(self):
        """the paper's 14 coordinates x1..x14"""
        return coordinates(self.q, self.params.body)

    @property
    def xd(self):
        """the rates x1'..x14' of the paper's 14 coordinates"""
        return rates(self.q, self.qd, self.params.body)

    @property
    def ankles(self):
        """(n, 2, 2) ankle positions: right (x, y), left (x, y) (m)"""
        return ankles(self.q, self.params.body)

    @property
    def residual(self):
        """max |joint constraint residual| (m) per sample"""
        return np.abs(constraint_residual(self.x, self.params.body)).max(axis=-1)

    # --- events ----------------------------------------------------------------------------
    def events(self, kind: str | None = None, foot: int | None = None):
        """Event rows filtered by kind ("touchdown"/"liftoff") and foot (0 right, 1 left)."""
        e = self.event_rows
        if kind is not None:
            e = e[e[:, EV_KIND] == (TOUCHDOWN if kind == "touchdown" else LIFTOFF)]
        if foot is not None:
            e = e[e[:, EV_FOOT] == foot]
        return e

    def touchdown_times(self, foot: int):
        """Times (s) of the touchdowns of one foot (0 right, 1 left)."""
        return self.events("touchdown", foot)[:, EV_T]

    # --- building ----------------------------------------------------------------------------
    def append(self, rows, event_rows):
        """Add samples and events (O(1): joined lazily)."""
        if len(rows):
            self._row_chunks.append(rows)
        if len(event_rows):
            self._event_chunks.append(event_rows)

    def sample_at(self, t):
        """Index of the sample nearest to time t."""
        return int(np.clip(np.searchsorted(self.t, t), 0, len(self.t) - 1))
