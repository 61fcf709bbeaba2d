"""Synchrony of walkers with a moving floor, and the response of a lively bridge.

Floor phase θ(t): for a prescribed sinusoid z = A sin θ, θ = 2π f t + φ; for any other floor
signal (a table, a bridge deck) the phase of its analytic signal, shifted by 90° so that both
conventions agree (0° = floor passing upward through its mean, 90° = at its top).

n:m locking: n floor cycles per m gait events (steps or strides). The n:m relative phase at
event k is ψ_k = m·θ(t_k) (mod 360°): constant when locked. One floor cycle per step is 1:1
with steps (equivalently 2:1 with strides); one per stride is 1:1 with strides (1:2 with steps).

Locked bouts ("phase plateaus", ``analysis.locking``): maximal runs of consecutive events whose
unwrapped ψ stays within a band; the locked fraction is the share of events inside long enough
bouts.

Crowd: the Kuramoto order parameter r(t) = |mean_i exp(iθ_i(t))| of the walkers' stride
phases θ_i (2π per stride between right touchdowns), and of their step phases (2θ_i).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import gait
from .locking import BAND_DEG, MIN_BOUT, near_bouts, plateau_bouts
from .summaries import Block, figure
from .sync import HUMAN_BAND_DEG, HUMAN_MIN_BOUT, circular_stats

LOCK_PLV = 0.9  # a whole-window lock: PLV and locked fraction both at least this
LOCK_FRACTION = 0.9


@dataclass
class FloorLock(Block):
    """n:m synchrony of a walker's gait events with the floor (``locking``, ``walker_floor_sync``)."""
    locked: bool = figure(f"a whole-window lock: PLV ≥ {LOCK_PLV} and locked fraction ≥ {LOCK_FRACTION}",
                          required=True, default=False)
    plv: float | None = figure("phase-locking value of the n:m relative phase (0–1)")
    locked_fraction: float | None = figure("share of events inside locked bouts (phase plateaus)")
    longest_locked_bout: int = figure("longest locked bout", "events", default=0)
    relative_phase_deg: float | None = figure("circular mean n:m relative phase (0: floor rising through its "
                                              "mean, 90: at its top)", "°")
    ratio: str = figure("n:m, floor cycles per gait events", row=False, default="1:1")
    events: str | None = figure("steps or strides", row=False)
    n_events: int = figure("gait events in the window", row=False, default=0)
    phase_spread_deg: float | None = figure("circular standard deviation of the relative phase", "°", row=False)
    mean_bout: float | None = figure("mean locked bout", "events", row=False)


@dataclass
class FloorSteps(Block):
    """A walker's steps with the floor as oscillating-treadmill studies count them (``human_floor_sync``)."""
    n_events: int = figure("steps in the window", default=0, row=False)
    relative_phase_deg: float | None = figure("the phase the walker holds (circular mean)", "°", row=False)
    locked_fraction: float | None = figure("share of steps inside synchronized runs", row=False)
    mean_bout: float | None = figure("mean synchronized run", "steps", row=False)
    longest_locked_bout: int = figure("longest synchronized run", "steps", default=0, row=False)


def wrap_deg(a):
    """Angles in degrees wrapped to (−180, 180]."""
    return 180.0 - (180.0 - np.asarray(a, dtype=float)) % 360.0


def analytic_phase(t, z):
    """Unwrapped phase (rad) of a floor signal z(t) from its analytic signal (FFT Hilbert
    transform of z minus its mean), 0 where z rises through the mean, π/2 at its top."""
    z = np.asarray(z, dtype=float) - np.mean(z)
    n = len(z)
    spec = np.fft.fft(z)
    h = np.zeros(n)
    h[0] = 1.0
    if n % 2 == 0:
        h[n // 2] = 1.0
        h[1:n // 2] = 2.0
    else:
        h[1:(n + 1) // 2] = 2.0
    a = np.fft.ifft(spec * h)
    return np.unwrap(np.angle(a)) + 0.5 * math.pi


def floor_phase_at(times, *, frequency=None, phase=0.0, t=None, z=None):
    """Floor phase θ (rad, unwrapped) at the given times: from a sinusoid's frequency (Hz) and
    phase (rad) if given, else from the recorded signal (t, z) by its analytic signal."""
    times = np.asarray(times, dtype=float)
    if frequency is not None:
        return 2.0 * math.pi * frequency * times + phase
    if t is None or z is None or len(t) < 8:
        raise ValueError("floor phase needs a frequency or a recorded floor signal (t, z) of at least 8 samples")
    return np.interp(times, t, analytic_phase(t, z))


def nm_phase(theta_at_events, m: int = 1):
    """n:m relative phase (degrees, wrapped) of events at floor phases θ: ψ_k = m θ_k."""
    return wrap_deg(np.degrees(m * np.asarray(theta_at_events, dtype=float)))


def locking(event_times, theta_at_events, n: int = 1, m: int = 1, band_deg: float = BAND_DEG,
            min_bout: int = MIN_BOUT) -> FloorLock:
    """n:m synchrony of gait events with the floor: mean relative phase, spread, PLV, locked
    fraction, longest and mean locked bout (in events), and whether it is a whole-window lock."""
    if n < 1 or m < 1:
        raise ValueError(f"n:m locking needs positive integers, got {n}:{m}")
    psi = nm_phase(theta_at_events, m) if len(theta_at_events) else np.zeros(0)
    # n floor cycles per m events: m θ advances by 2π n per m events, a multiple of 2π
    mean, std, plv = circular_stats(psi)
    bouts = [b for b in plateau_bouts(psi, band_deg) if b >= min_bout] if len(psi) else []
    frac = float(sum(bouts) / len(psi)) if len(psi) else math.nan
    return FloorLock(
        ratio=f"{n}:{m}", n_events=int(len(psi)), relative_phase_deg=mean, phase_spread_deg=std, plv=plv,
        locked_fraction=frac, longest_locked_bout=int(max(bouts)) if bouts else 0,
        mean_bout=float(np.mean(bouts)) if bouts else 0.0,
        locked=bool(len(psi) >= min_bout and plv >= LOCK_PLV and frac >= LOCK_FRACTION))


def step_times(tr):
    """Touchdown times of every step (either foot), sorted."""
    return gait.steps(tr)[:, 0]


def stride_times(tr, foot: int = 0):
    """Touchdown times (s) of one foot's contacts (0: the right foot), the stride starts; a contact already
    down at the start, with no touchdown, is left out."""
    c = gait.contacts(tr, foot)
    return c[np.isfinite(c[:, 0]), 0]


def human_floor_sync(tr, t_from: float, t_to: float, *, frequency=None, phase=0.0, floor_t=None,
                     floor_z=None) -> FloorSteps:
    """Steps with the floor as human oscillating-treadmill studies count them (as analysis.sync
    counts a pair's): a step is synchronized within ±HUMAN_BAND_DEG of the phase the walker
    holds (the window's circular mean: a platform entrains at its own phase, not at 0), in runs
    of at least HUMAN_MIN_BOUT steps. ``locked_fraction`` and ``mean_bout`` (steps) as in ``locking``."""
    _, theta = _events_at_floor_phase(tr, t_from, t_to, "steps", frequency, phase, floor_t, floor_z)
    psi = nm_phase(theta) if len(theta) else theta
    mean = circular_stats(psi)[0] if len(psi) else 0.0
    found = near_bouts(psi, mean, HUMAN_BAND_DEG, HUMAN_MIN_BOUT) if len(psi) else []
    lengths = [n for _, n in found]
    return FloorSteps(n_events=int(len(psi)), relative_phase_deg=mean,
                      locked_fraction=float(sum(lengths) / len(psi)) if len(psi) else math.nan,
                      mean_bout=float(np.mean(lengths)) if lengths else 0.0,
                      longest_locked_bout=int(max(lengths)) if lengths else 0)


def walker_floor_sync(tr, t_from: float, t_to: float, *, frequency=None, phase=0.0, floor_t=None,
                      floor_z=None, events: str = "steps", n: int = 1, m: int = 1, **kw) -> FloorLock:
    """``locking`` of one walker's steps or strides in [t_from, t_to] with the floor."""
    if events not in ("steps", "strides"):
        raise ValueError(f"events must be 'steps' or 'strides', got {events!r}")
    te, theta = _events_at_floor_phase(tr, t_from, t_to, events, frequency, phase, floor_t, floor_z)
    out = locking(te, theta, n, m, **kw)
    out.events = events
    return out


def _events_at_floor_phase(tr, t_from, t_to, events, frequency, phase, floor_t, floor_z):
    """(times, floor phase θ there) of a walker's steps or strides in [t_from, t_to]."""
    te = step_times(tr) if events == "steps" else stride_times(tr)
    te = te[(te >= t_from) & (te <= t_to)]
    return te, (floor_phase_at(te, frequency=frequency, phase=phase, t=floor_t, z=floor_z) if len(te) else te)


def stride_phase(times, t_grid):
    """Stride phase (rad, unwrapped, 2π per stride) at t_grid from touchdown times; NaN outside."""
    times = np.asarray(times, dtype=float)
    out = np.full(len(t_grid), np.nan)
    if len(times) < 2:
        return out
    inside = (t_grid >= times[0]) & (t_grid <= times[-1])
    k = np.clip(np.searchsorted(times, t_grid[inside], side="right") - 1, 0, len(times) - 2)
    out[inside] = 2.0 * math.pi * (k + (t_grid[inside] - times[k]) / (times[k + 1] - times[k]))
    return out


def order_parameter(touchdown_lists, t_grid, harmonic: int = 1):
    """Kuramoto r(t) = |mean_i exp(i·harmonic·θ_i(t))| of stride phases (harmonic 2: step
    phases) on t_grid, over the walkers whose phase is defined there (NaN where none is)."""
    phases = np.array([stride_phase(ts, t_grid) for ts in touchdown_lists])
    z = np.exp(1j * harmonic * phases)
    ok = np.isfinite(phases)
    cnt = ok.sum(axis=0)
    s = np.where(ok, z, 0.0).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(cnt > 0, np.abs(s) / np.maximum(cnt, 1), np.nan)


def crowd_order(trajectories, t_from: float, t_to: float, dt: float = 0.01) -> dict:
    """Mean order parameter of the crowd's stride and step phases over [t_from, t_to]."""
    grid = np.arange(t_from, t_to, dt)
    tds = [stride_times(tr) for tr in trajectories]
    r1 = order_parameter(tds, grid, 1)
    r2 = order_parameter(tds, grid, 2)
    return {"stride_order": float(np.nanmean(r1)) if np.isfinite(r1).any() else math.nan,
            "step_order": float(np.nanmean(r2)) if np.isfinite(r2).any() else math.nan}


def response(t, disp, acc, t_from: float | None = None, t_to: float | None = None) -> dict:
    """RMS and peak of a floor point's displacement (m) and acceleration (m/s²) over a window
    (default: all), the displacement about its mean (the static sag is reported apart)."""
    t = np.asarray(t, dtype=float)
    sel = np.ones(len(t), dtype=bool)
    if t_from is not None:
        sel &= t >= t_from
    if t_to is not None:
        sel &= t <= t_to
    if not sel.any():
        return {k: math.nan for k in ("mean_displacement", "rms_displacement", "peak_displacement",
                                       "rms_acceleration", "peak_acceleration")}
    d = np.asarray(disp, dtype=float)[sel]
    a = np.asarray(acc, dtype=float)[sel]
    dm = d.mean()
    return {
        "mean_displacement": float(dm),
        "rms_displacement": float(np.sqrt(np.mean((d - dm) ** 2))),
        "peak_displacement": float(np.abs(d - dm).max()),
        "rms_acceleration": float(np.sqrt(np.mean(a ** 2))),
        "peak_acceleration": float(np.abs(a).max()),
    }


def damping_from_ringdown(t, z) -> tuple[float, float]:
    """(frequency Hz, damping ratio) of a free decay from the log decrement of its peaks."""
    z = np.asarray(z, dtype=float)
    t = np.asarray(t, dtype=float)
    i = np.where((z[1:-1] > z[:-2]) & (z[1:-1] >= z[2:]) & (z[1:-1] > 0))[0] + 1
    if len(i) < 3:
        raise ValueError("a ringdown needs at least three positive peaks")
    # parabolic peak refinement
    y0, y1, y2 = z[i - 1], z[i], z[i + 1]
    off = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    tp = t[i] + off * (t[1] - t[0])
    zp = y1 - 0.25 * (y0 - y2) * off
    period = float(np.mean(np.diff(tp)))
    delta = float(np.polyfit(np.arange(len(zp)), np.log(zp), 1)[0]) * -1.0
    zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    fd = 1.0 / period
    return fd / math.sqrt(1.0 - zeta ** 2), zeta


def floor_point(floor) -> float | None:
    """x of the floor point whose motion is reported: mid-span of a bridge, the middle of a
    platform's stretch (None: a platform moving everywhere, where every point moves alike)."""
    start = getattr(floor, "start", None)
    if start is None:
        return None
    return float(start + 0.5 * floor.length)


def point_motion(floor, floor_record, x: float | None):
    """(t, displacement, acceleration) of the floor at x from a floor record (rows t, z_j, z_j',
    z_j'' per degree of freedom); x None: the shape weight 1."""
    nd = floor.n_dof
    phi = np.ones(nd) if x is None else np.array([floor.shape(x, j) for j in range(nd)])
    return floor_record[:, 0], floor_record[:, 1:1 + nd] @ phi, floor_record[:, 1 + 2 * nd:1 + 3 * nd] @ phi


@dataclass
class FloorWalker(Block):
    """One walker's synchrony with the floor: 1:1 with its steps and with its strides, and its
    steps as human studies count them."""
    steps: FloorLock | None = figure("1:1 locking of its steps (either foot) with the floor", row=False)
    strides: FloorLock | None = figure("1:1 locking of its strides (right foot) with the floor", row=False)
    steps_human: FloorSteps | None = figure("its steps with the floor as oscillating-treadmill studies count them", row=False)


@dataclass
class FloorSummary(Block):
    """The floor's response at its most moving point and the walkers' synchrony with it (``floor_summary``)."""
    kind: str | None = figure("the floor's kind (platform, bridge, ...)", row=False)
    point_x: float | None = figure("x of the point whose motion is reported (None: a platform moving everywhere)", "m", row=False)
    response: dict[str, float | None] = figure("displacement (m) and acceleration (m/s²) of that point: mean, RMS, "
                                               "peak", default={}, row=False)
    phase_from: str | None = figure("how the floor's phase was found: its prescribed sine or its analytic signal", row=False)
    walkers: dict[str, FloorWalker | None] = figure("per walker (None: no phase to measure against)", default={}, row=False)
    crowd: dict[str, float | None] | None = figure("the crowd's Kuramoto order parameters of stride and step phases", row=False)


def floor_summary(floor, floor_record, runs, t_from: float, t_to: float) -> FloorSummary:
    """The response of the floor's most moving point and each walker's synchrony with it over
    [t_from, t_to] (1:1 with steps and with strides), and the crowd's order parameters.
    runs: list of (walker name, Trajectory)."""
    x = floor_point(floor)
    t, d, a = point_motion(floor, floor_record, x)
    motion = getattr(floor, "motion", None)
    freq = motion.frequency_hint() if motion is not None else None
    phase = motion.phase if freq is not None else 0.0
    out = FloorSummary(kind=type(floor).__name__.lower(), point_x=x, response=response(t, d, a, t_from, t_to),
                       phase_from="prescribed sine" if freq is not None else "analytic signal of the displacement")
    usable = freq is not None or (len(t) >= 8 and np.ptp(d) > 0)
    for name, tr in runs:
        if not usable or not len(tr.t):
            out.walkers[name] = None
            continue
        kw = dict(frequency=freq, phase=phase) if freq is not None else dict(floor_t=t, floor_z=d)
        out.walkers[name] = FloorWalker(**{ev: walker_floor_sync(tr, t_from, t_to, events=ev, **kw)
                                           for ev in ("steps", "strides")},
                                        steps_human=human_floor_sync(tr, t_from, t_to, **kw))
    ok = [tr for _, tr in runs if tr.status == "ok"]
    if len(ok) > 1:
        out.crowd = crowd_order(ok, t_from, t_to)
    return out


def steady_from(t, acc, window: float = 10.0, tol: float = 0.15, min_windows: int = 3) -> float | None:
    """Start (s) of a floor response's steady state: the first boundary of consecutive
    ``window``-second windows from which every later window's RMS acceleration is within
    ``tol`` (relative) of their mean, with at least ``min_windows`` of them; None when the run
    never settles so. A crowd on a lively deck builds up over tens of seconds (at 0.5%
    damping the deck's own time constant is 1/(2π·0.005·1.78 Hz) = 18 s), so a window that
    starts at 10 s measures a transient."""
    t = np.asarray(t, dtype=float)
    a = np.asarray(acc, dtype=float)
    edges = np.arange(t[0], t[-1] - window + 1e-9, window)
    rms = np.array([np.sqrt(np.mean(a[(t >= e) & (t < e + window)] ** 2)) for e in edges])
    for k in range(len(rms) - min_windows + 1):
        tail = rms[k:]
        if np.all(np.abs(tail / tail.mean() - 1.0) <= tol):
            return float(edges[k])
    return None
