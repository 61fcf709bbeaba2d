"""The coupling rules (the paper's §6-6 mechanisms), as parameter dataclasses registered in
``COUPLING_RULES``, and the pure compiled functions the lockstep system applies at every step.

1. Contact pulse (``PulseRule``): when a partner's foot touches down, a pulse is added to the
   input of one's own hip neurons, to pull one's leg phase toward the partner's. For in-phase
   locking (same leg), the partner's *right* touchdown excites one's right hip extensor (y2)
   and left hip flexor (y3) — the neurons active just after one's own right touchdown — and
   the partner's left touchdown excites y4 and y1. For anti-phase locking the legs swap.
2. Tonic adjustment (``TonicRule``): one's hip u0 becomes
   clamp(u0 + r(t)·Σ_partners g·(kx·(x_partner − x_own − offset) + kv·(v_partner − v_own)),
   u0_min, u0_max), with v a low-pass filtered hip speed and r(t) a ramp from 0 to 1 over
   ``ramp`` seconds after the coupling is switched on (switching on at full gain can throw a
   walker against the clamp).

Each rule is one entry of ``COUPLING_RULES`` (its name: its key in ``Coupling`` and in the
scenario's ``coupling`` block, whose model is generated from the registry): a parameter
dataclass that packs itself into its own slots of the packed coupling parameters
(``layout.C_*``); the compiled system reads them there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numba import njit

from entrain.walkers.fields import ParameterError, check, param
from entrain.walkers.layout import (C_AMP, C_DUR, C_KV, C_KX, C_LAT, C_PULSE_ON, C_RAMP, C_SHAPE, C_TARGET_ALL,
                                    C_TAU_V, C_TONIC_ON, C_U0_MAX, C_U0_MIN)

RECT, HANN = 0, 1
SHAPES = ("rect", "hann")
LOCKING = ("in_phase", "anti_phase")
TARGETS = ("hip", "all")

# the own hip neurons (0-based) excited by a partner's right / left touchdown
IN_PHASE_TARGETS = np.array([[1, 2], [3, 0]], dtype=np.int64)
ANTI_PHASE_TARGETS = np.array([[3, 0], [1, 2]], dtype=np.int64)


class CouplingRule:
    """Base of the coupling rules: a subclass names itself (``NAME``, its key in a coupling),
    says what it is (``TITLE``; ``SUMMARY``: one sentence for the scenario schema), declares the
    packed coupling parameter slots it writes (``SLOTS``, ``layout.C_*``; the first is its
    on-flag) and gives their values (``slot_values()``, in ``SLOTS`` order)."""

    NAME: ClassVar[str]
    TITLE: ClassVar[str]
    SUMMARY: ClassVar[str]
    SLOTS: ClassVar[tuple[int, ...]]

    def slot_values(self) -> tuple:
        """The values of this rule's ``SLOTS``, in order (each rule gives its own)."""
        raise NotImplementedError

    def pack_into(self, c: np.ndarray) -> None:
        """Write this rule's slots of the packed coupling parameters c (and no others)."""
        values = self.slot_values()
        if len(values) != len(self.SLOTS):
            raise ValueError(f"coupling rule {self.NAME}: {len(values)} values for its {len(self.SLOTS)} slots")
        c[list(self.SLOTS)] = values


@dataclass(frozen=True)
class PulseRule(CouplingRule):
    """amplitude: peak added input (units of u); latency: delay after the partner's
    touchdown (s); duration (s); shape: "rect" or "hann" (raised cosine, same peak);
    locking: "in_phase" (same leg) or "anti_phase" (opposite leg)."""

    amplitude: float = param(1.5, doc="peak input added to the target hip neurons (units of u)")
    latency: float = param(0.2, ge=0, doc="s after the partner's touchdown")
    duration: float = param(0.05, gt=0, doc="s")
    shape: str = param("rect", choices=SHAPES, doc="rect, or hann: a raised cosine of the same peak")
    locking: str = param("in_phase", choices=LOCKING, doc="in_phase (same leg) or anti_phase (opposite leg)")

    NAME = "pulse"
    TITLE = "contact pulse"
    SUMMARY = "Contact pulse: a partner's touchdown excites one's hip neurons."
    SLOTS = (C_PULSE_ON, C_AMP, C_LAT, C_DUR, C_SHAPE)

    def __post_init__(self):
        check(self, "pulse")

    def slot_values(self) -> tuple:
        """On-flag 1, amplitude, latency, duration and shape index (0 rect, 1 hann), in ``SLOTS`` order."""
        return 1.0, self.amplitude, self.latency, self.duration, SHAPES.index(self.shape)

    @property
    def targets(self) -> np.ndarray:
        """The own hip neurons (0-based) a partner's right / left touchdown excites, one row each, as
        ``locking`` asks (same leg or opposite leg)."""
        return IN_PHASE_TARGETS if self.locking == "in_phase" else ANTI_PHASE_TARGETS


@dataclass(frozen=True)
class TonicRule(CouplingRule):
    """kx: u0 change per metre the partner is ahead (1/m); kv: per m/s it is faster (s/m);
    speed_tau: low-pass time constant of the speed estimate (s); ramp: gain ramp-in after
    switch-on (s); u0_min, u0_max: clamp of the adjusted u0; target: neurons adjusted, "hip"
    (1–4) or "all"; offset: desired lead of the partner (m; 0 = abreast)."""

    kx: float = param(6.0, doc="u0 change per metre the partner is ahead (1/m)")
    kv: float = param(0.0, doc="u0 change per m/s the partner is faster (s/m)")
    speed_tau: float = param(1.0, gt=0, doc="low-pass time constant of the speed estimate (s)")
    ramp: float = param(5.0, ge=0, doc="gain ramp-in after switch-on (s)")
    u0_min: float = param(4.5, doc="lower clamp of the adjusted u0")
    u0_max: float = param(7.5, doc="upper clamp of the adjusted u0")
    target: str = param("hip", choices=TARGETS, doc="neurons adjusted: hip (1-4) or all")

    NAME = "tonic"
    TITLE = "tonic adjustment"
    SUMMARY = "Tonic u0 adjustment toward the partner's position and speed."
    SLOTS = (C_TONIC_ON, C_KX, C_KV, C_TAU_V, C_RAMP, C_U0_MIN, C_U0_MAX, C_TARGET_ALL)

    def __post_init__(self):
        check(self, "tonic")
        if not self.u0_min <= self.u0_max:
            raise ParameterError(f"tonic u0_min must be <= u0_max, got {self.u0_min} > {self.u0_max}")

    def slot_values(self) -> tuple:
        """On-flag 1, kx, kv, speed_tau, ramp, u0_min, u0_max and the target (1.0 all, 0.0 hip), in
        ``SLOTS`` order."""
        return (1.0, self.kx, self.kv, self.speed_tau, self.ramp, self.u0_min, self.u0_max,
                1.0 if self.target == "all" else 0.0)


# The coupling rules, by name: a new rule is a class above (its compiled application in
# coupling.system) and an entry here; ``Coupling``'s field of that name, the scenario's block
# and the parameter reference follow from it.
COUPLING_RULES: dict[str, type[CouplingRule]] = {cls.NAME: cls for cls in (PulseRule, TonicRule)}


@njit(cache=True, error_model="numpy")
def pulse_value(age, latency, duration, shape):
    """Pulse envelope (0..1) at ``age`` seconds after a touchdown."""
    x = (age - latency) / duration
    if x < 0.0 or x >= 1.0:
        return 0.0
    if shape == RECT:
        return 1.0
    return 0.5 * (1.0 - math.cos(2.0 * math.pi * x))


@njit(cache=True, error_model="numpy")
def ramp_factor(t, start, ramp):
    """0 before the coupling starts, rising linearly to 1 over ``ramp`` seconds."""
    if t < start:
        return 0.0
    if ramp <= 0.0:
        return 1.0
    return min(1.0, (t - start) / ramp)
