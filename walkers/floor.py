"""Moving floors: a platform whose height follows a prescribed motion z(t), and a lively bridge
whose vertical modes are driven by the walkers on it.

Floor height under x at time t: ``H(x, t) = y_g(x) + sum_j phi_j(x) z_j(t)``, with y_g the static
terrain, phi_j the shape of floor degree of freedom j and z_j its displacement. A platform has
one degree of freedom with a prescribed z(t) and a window phi(x) (1 on the moving stretch, 0
off it, raised-cosine ramps at its edges so that a foot crossing an edge feels no jump); a
bridge has one or more modes, each a modal coordinate integrated with the walkers.

Each floor is a frozen dataclass that validates itself (``ValueError`` naming the field) and
packs itself into arrays for the compiled kernel; ``shape``/``motion`` evaluate the very same
compiled functions the kernel uses, so Python and the kernel never disagree about the floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
from numba import njit

# motion codes
SINE, TABLE = 0, 1
# shape codes
WINDOW, SINE_MODES = 0, 1
# floor kinds
PRESCRIBED, BRIDGE = 1, 2
# packed shape: kind, x0, length (inf: everywhere), ramp, n modes
(S_KIND, S_X0, S_LEN, S_RAMP, S_NMODE) = range(5)
NSHAPE = 5
MAX_MODES = 4
MAX_AMPLITUDE = 0.5  # m: a platform stroke beyond this is a typo, not an experiment
MAX_FREQUENCY = 50.0  # Hz: far above gait frequencies; RK4 at dt = 2e-3 is stable to ~200 Hz


def _number(owner: str, name: str, value, *, low=None, high=None, low_open=False, high_open=False):
    """A finite float within [low, high] (or open ends), else ValueError naming owner.name."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")
    v = float(value)
    if low is not None and (v <= low if low_open else v < low):
        raise ValueError(f"{owner}.{name} must be {'>' if low_open else '>='} {low}, got {value!r}")
    if high is not None and (v >= high if high_open else v > high):
        raise ValueError(f"{owner}.{name} must be {'<' if high_open else '<='} {high}, got {value!r}")
    return v


# ---------------------------------------------------------------------------------------
# compiled evaluation


@njit(cache=True, inline="always")
def _ramp(s):
    """Raised cosine from 0 (s <= 0) to 1 (s >= 1), with zero slope at both ends."""
    if s <= 0.0:
        return 0.0
    if s >= 1.0:
        return 1.0
    return 0.5 * (1.0 - math.cos(math.pi * s))


@njit(cache=True, inline="always")
def floor_shape(x, shape, j):
    """phi_j(x): the weight of floor degree of freedom j at x (0 off the moving stretch)."""
    if shape[S_KIND] == WINDOW:
        if j != 0:
            return 0.0
        length = shape[S_LEN]
        if not math.isfinite(length):
            return 1.0
        s = x - shape[S_X0]
        if s <= 0.0 or s >= length:
            return 0.0
        ramp = shape[S_RAMP]
        if ramp <= 0.0:
            return 1.0
        return _ramp(min(s, length - s) / ramp)
    s = (x - shape[S_X0]) / shape[S_LEN]
    if s <= 0.0 or s >= 1.0:
        return 0.0
    return math.sin((j + 1) * math.pi * s)


@njit(cache=True, inline="always")
def prescribed_motion(t, code, mp, mt, mz, ms):
    """(z, z', z'') of a prescribed motion at time t. mp = (onset, fade, ...): at rest before
    ``onset`` (s), then faded in over ``fade`` s by a raised cosine. SINE: mp[2:5] =
    (amplitude, frequency, phase); TABLE: cubic Hermite through (mt, mz) with slopes ms, at rest
    at its end values outside the table unless mp[2] (periodic) is 1."""
    onset, fade = mp[0], mp[1]
    if t < onset:
        return 0.0, 0.0, 0.0
    if code == SINE:
        a, f, ph = mp[2], mp[3], mp[4]
        w = 2.0 * math.pi * f
        arg = w * t + ph
        z, zd, zdd = a * math.sin(arg), a * w * math.cos(arg), -a * w * w * math.sin(arg)
    else:
        n = mt.shape[0]
        tt = t
        if mp[2] != 0.0:
            tt = mt[0] + (t - mt[0]) % (mt[n - 1] - mt[0])
        if tt < mt[0]:
            z, zd, zdd = mz[0], 0.0, 0.0
        elif tt > mt[n - 1]:
            z, zd, zdd = mz[n - 1], 0.0, 0.0
        else:
            lo, hi = 0, n - 1
            while hi - lo > 1:
                mid = (lo + hi) >> 1
                if mt[mid] <= tt:
                    lo = mid
                else:
                    hi = mid
            h = mt[hi] - mt[lo]
            s = (tt - mt[lo]) / h
            p0, p1, m0, m1 = mz[lo], mz[hi], ms[lo] * h, ms[hi] * h
            s2, s3 = s * s, s * s * s
            z = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1
            zd = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1
                  + (3 * s2 - 2 * s) * m1) / h
            zdd = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h)
    if t < onset + fade:
        # (g z)' = g' z + g z', (g z)'' = g'' z + 2 g' z' + g z'' with g a raised cosine 0 -> 1
        c = math.pi / fade
        s = c * (t - onset)
        g, gd, gdd = 0.5 * (1.0 - math.cos(s)), 0.5 * c * math.sin(s), 0.5 * c * c * math.cos(s)
        return g * z, gd * z + g * zd, gdd * z + 2.0 * gd * zd + g * zdd
    return z, zd, zdd


@njit(cache=True)
def _shapes(xs, shape, j):
    out = np.empty(xs.shape[0])
    for i in range(xs.shape[0]):
        out[i] = floor_shape(xs[i], shape, j)
    return out


@njit(cache=True)
def _motions(ts, code, mp, mt, mz, ms):
    out = np.empty((ts.shape[0], 3))
    for i in range(ts.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = prescribed_motion(ts[i], code, mp, mt, mz, ms)
    return out


# ---------------------------------------------------------------------------------------
# prescribed motions


class Motion:
    """A prescribed vertical motion z(t) (m); subclasses define ``_pack()`` → (code, mp, mt, mz, ms)."""

    def packed(self):
        cached = self.__dict__.get("_packed")
        if cached is None:
            cached = self._pack()
            for a in cached[1:]:
                a.flags.writeable = False
            self.__dict__["_packed"] = cached  # frozen dataclass: bypass __setattr__
        return cached

    def at(self, t):
        """(z, z', z'') at time t: scalars for a scalar t, else arrays of t's shape."""
        code, mp, mt, mz, ms = self.packed()
        ts = np.atleast_1d(np.asarray(t, dtype=float))
        out = _motions(ts.ravel(), code, mp, mt, mz, ms)
        if np.ndim(t) == 0:
            return float(out[0, 0]), float(out[0, 1]), float(out[0, 2])
        return tuple(out[:, i].reshape(ts.shape) for i in range(3))

    def frequency_hint(self) -> float | None:
        """The oscillation frequency (Hz) when the motion has one (the synchrony analysis uses it)."""
        return None


@dataclass(frozen=True)
class SineMotion(Motion):
    """z(t) = amplitude·sin(2π·frequency·t + phase) (m, Hz, rad); at rest before ``onset`` (s),
    then faded in over ``fade`` s (so that the walker's start is not shaken)."""

    amplitude: float
    frequency: float
    phase: float = 0.0
    onset: float = 0.0
    fade: float = 0.0

    def __post_init__(self):
        _number("motion", "amplitude", self.amplitude, low=0.0, high=MAX_AMPLITUDE)
        _number("motion", "frequency", self.frequency, low=0.0, low_open=True, high=MAX_FREQUENCY)
        _number("motion", "phase", self.phase)
        _number("motion", "onset", self.onset, low=0.0)
        _number("motion", "fade", self.fade, low=0.0)

    def _pack(self):
        return (SINE, np.array([self.onset, self.fade, self.amplitude, self.frequency, self.phase], dtype=float),
                np.zeros(2), np.zeros(2), np.zeros(2))

    def frequency_hint(self):
        return self.frequency


@dataclass(frozen=True)
class TableMotion(Motion):
    """z(t) through the points ``times`` (s, strictly increasing), ``heights`` (m): a cubic Hermite
    curve (slopes by finite differences, so z and z' are continuous inside the table). Outside
    it the platform rests at the end height, unless ``periodic`` (the table is one period; its
    first and last heights must agree): start and end a table at rest, or the floor's velocity
    jumps there."""

    times: tuple
    heights: tuple
    periodic: bool = False
    onset: float = 0.0
    fade: float = 0.0

    def __post_init__(self):
        t = np.asarray(self.times, dtype=float)
        z = np.asarray(self.heights, dtype=float)
        if t.ndim != 1 or t.shape[0] < 2:
            raise ValueError("motion.times must be a list of at least two times")
        if z.shape != t.shape:
            raise ValueError(f"motion.heights must have one value per time ({t.shape[0]}), got {z.shape[0] if z.ndim else 0}")
        if not (np.isfinite(t).all() and np.isfinite(z).all()):
            raise ValueError("motion.times and motion.heights must be finite numbers")
        if np.any(np.diff(t) <= 0):
            raise ValueError("motion.times must be strictly increasing")
        if np.abs(z).max() > MAX_AMPLITUDE:
            raise ValueError(f"motion.heights must stay within ±{MAX_AMPLITUDE} m, got {np.abs(z).max():g}")
        if self.periodic and abs(z[0] - z[-1]) > 1e-9:
            raise ValueError("motion.heights must end where they start when periodic")
        _number("motion", "onset", self.onset, low=0.0)
        _number("motion", "fade", self.fade, low=0.0)
        if not isinstance(self.periodic, bool):
            raise ValueError(f"motion.periodic must be true or false, got {self.periodic!r}")
        object.__setattr__(self, "times", tuple(t.tolist()))
        object.__setattr__(self, "heights", tuple(z.tolist()))

    @classmethod
    def from_function(cls, fn: Callable[[float], float], duration: float, step: float = 1e-3, **kw) -> "TableMotion":
        """Sample z = fn(t) over [0, duration] every ``step`` s (the kernel cannot call Python)."""
        _number("motion", "duration", duration, low=0.0, low_open=True)
        _number("motion", "step", step, low=0.0, low_open=True)
        t = np.linspace(0.0, duration, int(math.ceil(duration / step)) + 1)
        return cls(tuple(t), tuple(float(fn(x)) for x in t), **kw)

    def _pack(self):
        t = np.asarray(self.times)
        z = np.asarray(self.heights)
        s = np.gradient(z, t)
        if self.periodic:
            s[0] = s[-1] = 0.5 * ((z[1] - z[0]) / (t[1] - t[0]) + (z[-1] - z[-2]) / (t[-1] - t[-2]))
        return (TABLE, np.array([self.onset, self.fade, 1.0 if self.periodic else 0.0]), np.ascontiguousarray(t),
                np.ascontiguousarray(z), np.ascontiguousarray(s))


# ---------------------------------------------------------------------------------------
# floors


class Floor:
    """A moving floor: ``n_dof`` degrees of freedom z_j with shapes phi_j(x)."""

    kind: int
    n_dof: int

    def shape_packed(self) -> np.ndarray:
        raise NotImplementedError

    def shape(self, x, j: int = 0):
        """phi_j(x) for a scalar or an array of x (m)."""
        xs = np.atleast_1d(np.asarray(x, dtype=float))
        out = _shapes(xs.ravel(), self.shape_packed(), j).reshape(xs.shape)
        return float(out[0]) if np.ndim(x) == 0 else out

    def spans(self, x) -> bool:
        """True where the floor moves (any shape nonzero)."""
        return any(np.any(self.shape(x, j) != 0.0) for j in range(self.n_dof))


def _stretch(owner, start, length, ramp):
    if start is None:
        if length is not None:
            raise ValueError(f"{owner}.length needs a start (without start the whole floor moves)")
        return
    _number(owner, "start", start)
    _number(owner, "length", length if length is not None else float("nan"), low=0.0, low_open=True)
    _number(owner, "ramp", ramp, low=0.0)
    if 2.0 * ramp > length:
        raise ValueError(f"{owner}.ramp must be at most half the length ({length / 2:g} m), got {ramp!r}")


@dataclass(frozen=True)
class Platform(Floor):
    """A stretch of floor moving vertically by ``motion`` over [start, start + length] (m), with
    raised-cosine ``ramp``s (m) inside each edge; with no start, the whole floor moves (a
    vertically oscillating treadmill)."""

    motion: Motion
    start: float | None = None
    length: float | None = None
    ramp: float = 0.2

    kind = PRESCRIBED
    n_dof = 1

    def __post_init__(self):
        if not isinstance(self.motion, Motion):
            raise ValueError(f"platform.motion must be a SineMotion or TableMotion, got {type(self.motion).__name__}")
        _stretch("platform", self.start, self.length, self.ramp)

    def shape_packed(self):
        length = math.inf if self.start is None else self.length
        return np.array([WINDOW, self.start or 0.0, length, self.ramp, 1.0])


BRIDGE_SHAPES = ("simply_supported", "rigid")


@dataclass(frozen=True)
class Bridge(Floor):
    """A lively footbridge over [start, start + length] (m) with ``modes`` vertical modes.

    ``mass`` (kg), ``frequency`` (Hz) and ``damping_ratio`` are those of the first mode. With
    ``shape`` "simply_supported" mode n has the shape sin(nπ(x − start)/length), the same modal
    mass and the frequency n²·frequency (a uniform beam); "rigid" is one deck on springs
    (shape 1 on the span, raised-cosine ``ramp``s at its ends, one mode). ``displacement`` and
    ``velocity`` set the first mode's initial state (m, m/s; positive up)."""

    start: float
    length: float
    mass: float
    frequency: float
    damping_ratio: float = 0.005
    modes: int = 1
    shape_kind: str = "simply_supported"
    ramp: float = 0.2
    displacement: float = 0.0
    velocity: float = 0.0

    kind = BRIDGE

    def __post_init__(self):
        _number("bridge", "start", self.start)
        _number("bridge", "length", self.length, low=0.0, low_open=True)
        _number("bridge", "mass", self.mass, low=0.0, low_open=True)
        _number("bridge", "frequency", self.frequency, low=0.0, low_open=True, high=MAX_FREQUENCY)
        _number("bridge", "damping_ratio", self.damping_ratio, low=0.0, high=1.0)
        if isinstance(self.modes, bool) or not isinstance(self.modes, int) or not 1 <= self.modes <= MAX_MODES:
            raise ValueError(f"bridge.modes must be an integer from 1 to {MAX_MODES}, got {self.modes!r}")
        if self.shape_kind not in BRIDGE_SHAPES:
            raise ValueError(f"bridge.shape_kind must be one of {BRIDGE_SHAPES}, got {self.shape_kind!r}")
        if self.shape_kind == "rigid":
            if self.modes != 1:
                raise ValueError(f"bridge.modes must be 1 for a rigid deck, got {self.modes}")
            _stretch("bridge", self.start, self.length, self.ramp)
        if self.modes * self.modes * self.frequency > MAX_FREQUENCY:
            raise ValueError(f"bridge.frequency: mode {self.modes} would be at "
                             f"{self.modes ** 2 * self.frequency:g} Hz (max {MAX_FREQUENCY})")
        _number("bridge", "displacement", self.displacement, low=-MAX_AMPLITUDE, high=MAX_AMPLITUDE)
        _number("bridge", "velocity", self.velocity)

    @property
    def n_dof(self) -> int:
        return self.modes

    def shape_packed(self):
        kind = WINDOW if self.shape_kind == "rigid" else SINE_MODES
        return np.array([kind, self.start, self.length, self.ramp, float(self.modes)])

    def mode_frequencies(self) -> np.ndarray:
        """Hz of each mode (n² f1 for a simply supported uniform span)."""
        return self.frequency * np.arange(1, self.modes + 1) ** 2.0

    def modal_packed(self) -> np.ndarray:
        """(modes, 3): modal mass, angular frequency, damping ratio of each mode."""
        out = np.empty((self.modes, 3))
        out[:, 0] = self.mass
        out[:, 1] = 2.0 * math.pi * self.mode_frequencies()
        out[:, 2] = self.damping_ratio
        return out

    def initial_state(self) -> np.ndarray:
        """(2, modes): displacements, then velocities."""
        s = np.zeros((2, self.modes))
        s[0, 0], s[1, 0] = self.displacement, self.velocity
        return s

    def static_deflection(self, weight: float, x: float) -> float:
        """First-mode deflection (m, positive down) under a weight (N) standing at x, from
        weight·phi(x)/(M ω²) (higher modes add their own share)."""
        phi = self.shape(x, 0)
        return weight * phi / (self.mass * (2.0 * math.pi * self.frequency) ** 2)


FLOOR_KINDS = {"platform": Platform, "bridge": Bridge}
MOTION_KINDS = {"sine": SineMotion, "table": TableMotion}
