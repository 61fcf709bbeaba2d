"""Terrain: the floor height y_g(x) and its slope.

Each terrain is a frozen dataclass that packs itself into a (code, params, profile) triple
for the compiled kernel; ``height`` and ``slope`` evaluate the very same compiled function,
so Python and the kernel never disagree about the floor.

A terrain declares the kernel parameter slots its code reads (``SLOTS``, names in slot order):
a batch keeps ``layout.NTERRAIN_PARAM`` slots per floor, so a class that declares more is
refused when it is defined, and a pack that gives other than its declared slots is refused
when it is packed. What analyses ask of a floor they ask through its capabilities
(``period``, ``phase``, ``translation_invariant``), never by its class.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np
from numba import njit

from .fields import ParameterError, check, param
from .layout import NTERRAIN_PARAM

SLOPE, SINUSOID, PROFILE = 0, 1, 2  # the kernel's floor codes
# the parameter slots each code reads, tp[t0 + slot]
SLOPE_SLOTS = ("grade", "start", "flat_before", "entry")
SINUSOID_SLOTS = ("amplitude", "wavelength", "start", "flat_before")
PROFILE_SLOTS = ()
SL_GRADE, SL_START, SL_FLAT, SL_ENTRY = range(len(SLOPE_SLOTS))
SN_AMP, SN_LENGTH, SN_START, SN_FLAT = range(len(SINUSOID_SLOTS))
MAX_TERRAIN_SAMPLES = 1_000_000  # floor points the kernel holds (16 per bump); 16 MB of arrays


@njit(cache=True, forceinline=True)
def bracket(xs, x, lo, hi):
    """(a, a + 1) with xs[a] <= x < xs[a + 1], by bisection of the sorted xs[lo:hi + 1]
    (xs[lo] <= x < xs[hi])."""
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, hi


@njit(cache=True, forceinline=True)
def floor_height(x, code, tp, t0, px, py, lo, hi):
    """Floor height at x of a floor given by its code, its parameters tp[t0:] and its profile
    points px[lo:hi], py[lo:hi] (the batch engine keeps all its floors in shared arrays)."""
    if code == SLOPE:
        d = x - tp[t0 + SL_START]
        if tp[t0 + SL_FLAT] == 0.0:
            return tp[t0 + SL_GRADE] * d
        if d < 0.0:
            return 0.0
        L = tp[t0 + SL_ENTRY]  # the entry's length: the grade grows linearly over it (a parabola)
        return tp[t0 + SL_GRADE] * d * d / (2.0 * L) if d < L else tp[t0 + SL_GRADE] * (d - 0.5 * L)
    if code == SINUSOID:
        d = x - tp[t0 + SN_START]
        return 0.0 if (d < 0.0 and tp[t0 + SN_FLAT] != 0.0) else \
            tp[t0 + SN_AMP] * math.sin(2.0 * math.pi * d / tp[t0 + SN_LENGTH])
    if x <= px[lo]:
        return py[lo]
    if x >= px[hi - 1]:
        return py[hi - 1]
    a, b = bracket(px, x, lo, hi - 1)
    w = (x - px[a]) / (px[b] - px[a])
    return py[a] + w * (py[b] - py[a])


@njit(cache=True, forceinline=True)
def terrain_height(x, code, tp, px, py):
    """Floor height at x. code SLOPE: tp = SLOPE_SLOTS (grade, start, flat_before, entry);
    SINUSOID: tp = SINUSOID_SLOTS (amplitude, wavelength, start, flat_before); the shape is
    measured from x = start and, if flat_before is 1, the floor is flat (y = 0) before it (a slope's grade then grows linearly
    from 0 over its first ``entry`` metres). PROFILE: piecewise linear through
    (px, py), flat beyond the ends."""
    return floor_height(x, code, tp, 0, px, py, 0, px.shape[0])


@njit(cache=True)
def _heights(xs, code, tp, px, py):
    out = np.empty(xs.shape[0])
    for i in range(xs.shape[0]):
        out[i] = terrain_height(xs[i], code, tp, px, py)
    return out


class PackedOnce:
    """Base of the frozen dataclasses that hand the kernel a (code, arrays...) tuple: subclasses
    define ``_pack()``; ``packed()`` computes it once, checks it (``_check_pack``) and makes
    the arrays read-only."""

    def _pack(self):
        raise NotImplementedError

    def _check_pack(self, packed) -> None:
        """Raise if a pack breaks the class's contract (nothing to check here)."""

    def packed(self):
        """The kernel's (code, arrays...) tuple: ``_pack()`` computed on first use, checked, its arrays
        made read-only, and kept on the instance."""
        cached = self.__dict__.get("_packed")
        if cached is None:
            cached = self._pack()
            self._check_pack(cached)
            for a in cached[1:]:
                a.flags.writeable = False
            self.__dict__["_packed"] = cached  # frozen dataclass: bypass __setattr__
        return cached


class Terrain(PackedOnce):
    """Base class: subclasses declare ``SLOTS`` (the names of the kernel parameter slots their
    code reads, at most ``NTERRAIN_PARAM``) and define ``_pack()`` → (code, tp, px, py) with
    tp holding exactly those slots; they answer ``period`` / ``phase`` and
    ``translation_invariant`` where the default (not periodic, not invariant) is wrong."""

    SLOTS: ClassVar[tuple[str, ...]] = ()
    # the floor is the same seen from every x (a gait's hip x is then not part of its state)
    translation_invariant: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if len(cls.SLOTS) > NTERRAIN_PARAM:
            raise TypeError(f"terrain {cls.__name__} declares {len(cls.SLOTS)} kernel parameter slots "
                            f"{cls.SLOTS}; a batch keeps {NTERRAIN_PARAM} per floor (layout.NTERRAIN_PARAM): "
                            "a fifth would overwrite the next floor's")

    def _check_pack(self, packed) -> None:
        tp = packed[1]
        if tp.shape != (len(self.SLOTS),):
            raise ValueError(f"terrain {type(self).__name__} packs {tp.size} kernel parameters but declares "
                             f"{len(self.SLOTS)} slots {self.SLOTS}: its pack and its SLOTS must agree")

    @property
    def period(self) -> float | None:
        """The floor's spatial period (m) where it repeats, or None: it is not periodic."""
        return None

    def phase(self, x):
        """The floor phase at x (fraction of a period, in [0, 1)) of a periodic floor."""
        raise ValueError(f"terrain {type(self).__name__} is not periodic: it has no floor phase")

    def height(self, x):
        """y_g(x) for a scalar or an array of x (m)."""
        code, tp, px, py = self.packed()
        if np.ndim(x) == 0:
            return float(terrain_height(float(x), code, tp, px, py))
        xs = np.atleast_1d(np.asarray(x, dtype=float))
        h = _heights(xs.ravel(), code, tp, px, py).reshape(xs.shape)
        return float(h[0]) if np.ndim(x) == 0 else h

    def continued(self, field: str, value: float, x: float) -> "Terrain":
        """This floor with ``field`` set to ``value``, for a continuation that changes it under
        a walker standing at x: subclasses keep the floor's phase at x where that matters."""
        if field not in self.continued_fields():
            raise ValueError(f"terrain {type(self).__name__} has no parameter {field!r} to continue")
        return replace(self, **{field: value})

    @classmethod
    def continued_fields(cls) -> tuple:
        """The fields a continuation may change under a walker (not where the shape begins, nor
        the random seed)."""
        return tuple(f for f in cls.__dataclass_fields__ if f not in ("start", "seed"))

    def slope(self, x, dx=1e-6):
        """dy_g/dx by central difference (exact for the piecewise-linear shapes away from kinks)."""
        return (np.asarray(self.height(np.asarray(x) + dx)) - np.asarray(self.height(np.asarray(x) - dx))) / (2 * dx)


@dataclass(frozen=True)
class Flat(Terrain):
    """Level floor at y = 0."""

    SLOTS = SLOPE_SLOTS  # a slope of grade 0 everywhere
    translation_invariant = True

    def _pack(self):
        return SLOPE, np.zeros(len(SLOPE_SLOTS)), np.zeros(2), np.zeros(2)


@dataclass(frozen=True)
class Slope(Terrain):
    """Constant grade (rise/run, 0.05 = 5% uphill) beyond x = start (m), flat before it; with
    no start, the slope holds everywhere (through y = 0 at x = 0).

    ``entry`` > 0 rounds the corner at ``start``: the grade grows linearly from 0 to ``grade``
    over ``entry`` metres (height g·d²/2L there, g·(d − L/2) beyond; height and slope are
    continuous). With entry 0 the floor has a corner, which the walker meets in one step: on
    the default walker the downhill limit is then −13%, with a 3 m entry every grade to −30%
    is walked (docs/studies/terrain.md)."""

    grade: float = param(ge=-1.0, le=1.0, hint="100%", doc="rise over run; 0.05 = 5% uphill, negative downhill")
    start: float | None = param(None, doc="x (m) where the slope begins; none: everywhere")
    entry: float = param(0.0, ge=0.0, le=1000.0, hint="1 km",
                         doc="m over which the grade grows from 0 to its value after start; 0: a corner")

    SLOTS = SLOPE_SLOTS

    def __post_init__(self):
        check(self, "terrain")
        if self.entry > 0 and self.start is None:
            raise ParameterError("terrain entry needs a start: a slope that holds everywhere has no corner to round")

    def _pack(self):
        flat_before = 0.0 if self.start is None else 1.0
        return SLOPE, np.array([self.grade, self.start or 0.0, flat_before, self.entry]), np.zeros(2), np.zeros(2)


@dataclass(frozen=True)
class Sinusoid(Terrain):
    """y = amplitude·sin(2π(x − start)/wavelength) beyond x = start (m), flat before it; with no
    start, the waves hold everywhere (phase 0 at x = 0)."""

    amplitude: float = param(ge=0, doc="m")
    wavelength: float = param(gt=0, doc="m")
    start: float | None = param(None, doc="x (m) where the waves begin; none: everywhere")

    SLOTS = SINUSOID_SLOTS

    def __post_init__(self):
        check(self, "terrain")

    @property
    def period(self) -> float:
        """``wavelength`` (m)."""
        return self.wavelength

    def phase(self, x):
        """(x − start)/wavelength mod 1: 0 where a wave begins (flat floor before start is
        given the phase it would have)."""
        return ((x - (self.start or 0.0)) / self.wavelength) % 1.0

    def _pack(self):
        flat_before = 0.0 if self.start is None else 1.0
        return SINUSOID, np.array([self.amplitude, self.wavelength, self.start or 0.0, flat_before]), np.zeros(2), np.zeros(2)

    def continued(self, field, value, x):
        """A new wavelength keeps the wave's phase at x (the floor under the walker stays put;
        the waves ahead stretch), by moving ``start``: flat floor appears only behind x."""
        if field != "wavelength":
            return super().continued(field, value, x)
        origin = self.start or 0.0
        return replace(self, wavelength=value, start=x - (x - origin) * value / self.wavelength)


@dataclass(frozen=True)
class Profile(Terrain):
    """Piecewise-linear floor through points [(x, y), ...] with increasing x; flat beyond."""

    points: tuple[tuple[float, float], ...] = param(doc="[[x, y], ...], x increasing (m)")

    SLOTS = PROFILE_SLOTS

    def __post_init__(self):
        check(self, "terrain")
        pts = np.asarray(self.points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2:
            raise ParameterError("terrain points must be a list of at least two [x, y] pairs")
        if pts.shape[0] > MAX_TERRAIN_SAMPLES:
            raise ParameterError(f"terrain points: {pts.shape[0]} points; the limit is {MAX_TERRAIN_SAMPLES} "
                                 "(MAX_TERRAIN_SAMPLES)")
        if np.any(np.diff(pts[:, 0]) <= 0):
            raise ParameterError("terrain points must have strictly increasing x values")
        object.__setattr__(self, "points", tuple(map(tuple, pts.tolist())))

    def _pack(self):
        pts = np.asarray(self.points, dtype=float)
        return PROFILE, np.zeros(len(PROFILE_SLOTS)), np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1])


@dataclass(frozen=True)
class Bumps(Terrain):
    """Seeded random bumps: raised-cosine bumps of random height in [0, height] (m), one per
    ``width`` (m), on flat ground from x = start over ``length`` metres."""

    height_max: float = param(ge=0, key="height", doc="largest bump height (m)")
    width: float = param(gt=0, doc="bump width (m)")
    seed: int = param(0, ge=0, le=2**63 - 1, doc="of the random heights")
    start: float = param(1.0, doc="x (m) where the bumps begin")
    length: float = param(400.0, gt=0, doc="m of bumpy floor")

    SLOTS = PROFILE_SLOTS

    def __post_init__(self):
        check(self, "terrain")
        samples = BUMP_SAMPLES * (self.length / self.width + 1) + 1  # (inf when it overflows)
        if not samples <= MAX_TERRAIN_SAMPLES:
            raise ParameterError(f"terrain length {self.length:g} m of bumps {self.width:g} m wide is {samples:.3g} "
                                 f"floor points; the limit is {MAX_TERRAIN_SAMPLES} (MAX_TERRAIN_SAMPLES)")

    def _pack(self):
        n = max(1, int(math.ceil(self.length / self.width)))
        amps = np.random.default_rng(self.seed).uniform(0.0, self.height_max, n)
        per = BUMP_SAMPLES
        s = (np.arange(n * per + 1) / per)  # bump coordinate
        k = np.minimum((s).astype(int), n - 1)
        y = amps[k] * 0.5 * (1.0 - np.cos(2.0 * np.pi * (s - k)))
        x = self.start + s * self.width
        return PROFILE, np.zeros(len(PROFILE_SLOTS)), np.ascontiguousarray(x), np.ascontiguousarray(y)


BUMP_SAMPLES = 16  # floor points per bump


@dataclass(frozen=True)
class Steps(Terrain):
    """A staircase: ``count`` steps of ``rise`` (m; negative: down) every ``run`` (m) from
    x = start, flat before the first and after the last. Each riser is a steep ramp ``edge``
    metres long rather than a jump: the ankle is a point, and a floor that jumps under it
    would anchor a touchdown inside the step's face."""

    rise: float = param(ge=-0.5, le=0.5, hint="half a leg", doc="height of each step (m); negative: down")
    run: float = param(gt=0, doc="tread length (m)")
    count: int = param(10, ge=1, le=100_000, doc="number of steps")
    start: float = param(1.0, doc="x (m) where the first riser ends (the first tread begins)")
    edge: float = param(0.01, gt=0, doc="horizontal length of each riser (m)")

    SLOTS = PROFILE_SLOTS

    def __post_init__(self):
        check(self, "terrain")
        if not self.edge < self.run:
            raise ParameterError(f"terrain edge must be < run ({self.run:g} m), got {self.edge!r}")

    def _pack(self):
        k = np.arange(self.count)  # riser k climbs from k·rise to (k+1)·rise, ending at start + k·run
        top = self.start + k * self.run
        x = np.column_stack([top - self.edge, top]).ravel()
        y = np.column_stack([k * self.rise, (k + 1) * self.rise]).ravel()
        return PROFILE, np.zeros(len(PROFILE_SLOTS)), x, y

# The terrains a scenario can name (``terrain: {type: NAME, ...}``): a new terrain is a class
# above and an entry here; the scenario schema follows from its fields.
TERRAINS = {"flat": Flat, "slope": Slope, "sinusoid": Sinusoid, "profile": Profile, "bumps": Bumps, "steps": Steps}
