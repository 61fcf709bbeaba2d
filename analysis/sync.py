"""Synchronization of walkers from their touchdown times — the measures of side-by-side
walking studies: relative phase, its circular mean and spread, phase-locking value, fraction
of strides near in-phase or anti-phase, locked bouts, frequency ratio, position difference.

Relative phase of walker b to walker a: for each right touchdown of b at time t, with a's
surrounding right touchdowns t_k <= t < t_{k+1}, φ = 360°·(t − t_k)/(t_{k+1} − t_k), wrapped to
(−180°, 180°]. 0° is in-phase (same leg together), 180° anti-phase.
"""

from __future__ import annotations

import math

import numpy as np

from . import gait

LOCK_PLV = 0.95
LOCK_PERIOD_RATIO = 0.005
LOCK_DRIFT = 0.5  # degrees per stride
# "Walking in step side by side" (the paper's §6-6 criterion) asks more than a 1:1 lock: the same
# leg down together and the hips level. A lock at any phase is not in step (legs 15% longer
# lock 1:1 at PLV 1.000 but 104 deg apart). In step: locked, the circular mean within 30 deg of
# 0 (a twelfth of the stride, the band fraction_near uses for in-phase) and the late |dx| at most
# 0.2 m (about a seventh of the 1.48 m stride: a hand's reach at the hip).
IN_STEP_PHASE = 30.0  # degrees
ABREAST_DX = 0.2  # m


def touchdowns(tr, foot=0):
    c = gait.contacts(tr, foot)
    return c[np.isfinite(c[:, 0]), 0]


def relative_phase(tr_a, tr_b, foot=0):
    """(times, phases in degrees) of b's touchdowns within a's strides."""
    ta, tb = touchdowns(tr_a, foot), touchdowns(tr_b, foot)
    times, phases = [], []
    for t in tb:
        k = np.searchsorted(ta, t, side="right") - 1
        if 0 <= k < len(ta) - 1:
            phi = 360.0 * (t - ta[k]) / (ta[k + 1] - ta[k])
            times.append(t)
            phases.append((phi + 180.0) % 360.0 - 180.0)
    return np.array(times), np.array(phases)


def circular_stats(phases_deg):
    """Circular mean (deg), circular standard deviation (deg) and phase-locking value (0–1)."""
    if len(phases_deg) == 0:
        return math.nan, math.nan, math.nan
    z = np.exp(1j * np.radians(phases_deg)).mean()
    plv = float(abs(z))
    std = math.degrees(math.sqrt(-2.0 * math.log(plv))) if plv > 0 else math.inf
    return math.degrees(math.atan2(z.imag, z.real)), std, plv


def fraction_near(phases_deg, target_deg, eps_deg=30.0):
    if len(phases_deg) == 0:
        return math.nan
    d = (np.asarray(phases_deg) - target_deg + 180.0) % 360.0 - 180.0
    return float((np.abs(d) <= eps_deg).mean())


def phase_drift(phases_deg):
    """Slope of the unwrapped relative phase against stride number (degrees per stride)."""
    if len(phases_deg) < 3:
        return math.nan
    un = np.degrees(np.unwrap(np.radians(phases_deg)))
    return float(np.polyfit(np.arange(len(un)), un, 1)[0])


def locked_bouts(phases_deg, eps_deg=20.0):
    """Lengths (in strides) of runs of consecutive strides within ±eps of the circular mean."""
    mean, _, _ = circular_stats(phases_deg)
    if not len(phases_deg):
        return []
    d = np.abs((np.asarray(phases_deg) - mean + 180.0) % 360.0 - 180.0) <= eps_deg
    bouts, run = [], 0
    for ok in d:
        if ok:
            run += 1
        elif run:
            bouts.append(run)
            run = 0
    if run:
        bouts.append(run)
    return bouts


def _hip_x_common(tr_a, tr_b):
    n = min(len(tr_a.t), len(tr_b.t))
    return tr_a.t[:n], tr_b.q[:n, 0] - tr_a.q[:n, 0]


def pair_sync(tr_a, tr_b, t_from=None, t_to=None) -> dict:
    """The ``sync`` block of summary.json for walkers a and b over [t_from, t_to] (default:
    the second half). ``locked`` (a 1:1 phase lock at any phase): phase-locking value ≥ 0.95,
    stride-period ratio within 0.5% of 1 and relative phase drifting by at most 0.5° per stride.
    ``in_step`` (walking in step side by side, the paper's criterion): locked, the relative
    phase within ±30° of in-phase and the late |Δx| at most 0.2 m."""
    t, dx = _hip_x_common(tr_a, tr_b)
    t_to = float(t[-1]) if t_to is None else t_to
    t_from = 0.5 * t_to if t_from is None else t_from
    late = (t >= t_from) & (t <= t_to)
    times, phases = relative_phase(tr_a, tr_b)
    sel = (times >= t_from) & (times <= t_to)
    mean, std, plv = circular_stats(phases[sel])
    sa, sb = gait.strides(tr_a, 0), gait.strides(tr_b, 0)
    sa = sa[(sa[:, 0] >= t_from) & (sa[:, 0] <= t_to)]
    sb = sb[(sb[:, 0] >= t_from) & (sb[:, 0] <= t_to)]
    ratio = float(sb[:, 1].mean() / sa[:, 1].mean()) if len(sa) and len(sb) else math.nan
    drift = phase_drift(phases[sel])
    locked = bool(plv >= LOCK_PLV and abs(ratio - 1.0) <= LOCK_PERIOD_RATIO and abs(drift) <= LOCK_DRIFT)
    bouts = locked_bouts(phases[sel])
    dx_late = float(np.abs(dx[late]).max()) if late.any() else math.nan
    in_step = bool(locked and abs(mean) <= IN_STEP_PHASE and dx_late <= ABREAST_DX)
    return {
        "dx_final": float(dx[-1]) if len(dx) else math.nan,
        "dx_max_late": dx_late,
        "period_ratio": ratio,
        "relative_phase_deg": mean,
        "phase_spread_deg": std,
        "plv": plv,
        "phase_drift_deg_per_stride": drift,
        "in_phase_fraction": fraction_near(phases[sel], 0.0),
        "anti_phase_fraction": fraction_near(phases[sel], 180.0),
        "longest_locked_bout": int(max(bouts)) if bouts else 0,
        "n_phases": int(sel.sum()),
        "locked": locked,
        "in_step": in_step,
    }
