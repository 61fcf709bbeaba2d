"""What a walker is given from outside while it runs: pushes and parameter schedules."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .params import WalkerParams

BODIES = ("trunk", "right_thigh", "left_thigh", "right_shank", "left_shank")
# a push may also name the swing leg's segment, resolved when the push starts
PUSH_TARGETS = BODIES + ("swing_thigh", "swing_shank")


@dataclass(frozen=True)
class Push:
    """An external force (fx, fy) in N on a body's centre of mass (the hip for the trunk),
    from ``start`` for ``duration`` seconds. ``swing_thigh``/``swing_shank`` mean the leg that
    is in swing when the push starts (the foot off the floor; with both feet down or none,
    the leg whose ankle is further back)."""

    body: str
    force: tuple[float, float]
    start: float
    duration: float

    def __post_init__(self):
        if self.body not in PUSH_TARGETS:
            raise ValueError(f"push body must be one of {PUSH_TARGETS}, got {self.body!r}")
        if not self.duration > 0:
            raise ValueError(f"push duration must be > 0, got {self.duration}")
        if len(self.force) != 2:
            raise ValueError(f"push force must be [fx, fy], got {self.force!r}")
        object.__setattr__(self, "force", (float(self.force[0]), float(self.force[1])))

    @property
    def end(self) -> float:
        return self.start + self.duration


@dataclass(frozen=True)
class ParamChange:
    """From ``time`` on, parameters take the values in ``set`` (names as in docs/model.md, e.g.
    {"u0": 6.0}); with ``ramp`` > 0 they move linearly from their previous values over
    ``ramp`` seconds instead of jumping."""

    time: float
    set: dict = field(default_factory=dict)
    ramp: float = 0.0

    def __post_init__(self):
        if self.ramp < 0:
            raise ValueError(f"schedule ramp must be >= 0, got {self.ramp}")


RAMP_UPDATE = 0.01  # s between parameter updates during a ramp


def params_at(base: WalkerParams, schedule, t: float) -> WalkerParams:
    """The parameters in force at time t (schedule entries applied in time order)."""
    current = base
    for ch in sorted(schedule, key=lambda c: c.time):
        if t < ch.time:
            break
        if ch.ramp > 0 and t < ch.time + ch.ramp:
            w = (t - ch.time) / ch.ramp
            values = {k: current.get(k) + w * (v - current.get(k)) for k, v in ch.set.items()}
        else:
            values = ch.set
        current = current.with_overrides(values)
    return current


def push_forces(pushes, t: float, resolve=lambda i, p: p.body) -> np.ndarray:
    """External forces on the five bodies at time t, laid out as the kernel's ``ext``;
    ``resolve(i, push)`` names the body of push i (for the swing-leg targets)."""
    ext = np.zeros(2 * len(BODIES))
    for i, p in enumerate(pushes):
        if p.start <= t < p.end:
            k = BODIES.index(resolve(i, p))
            ext[2 * k] += p.force[0]
            ext[2 * k + 1] += p.force[1]
    return ext


def breakpoints(pushes, schedule) -> list[float]:
    """Times at which the inputs change (the runner splits kernel calls there)."""
    times = []
    for p in pushes:
        times += [p.start, p.end]
    for ch in schedule:
        times.append(ch.time)
        if ch.ramp > 0:
            times += list(ch.time + np.arange(RAMP_UPDATE, ch.ramp + 1e-12, RAMP_UPDATE))
    return sorted(times)
