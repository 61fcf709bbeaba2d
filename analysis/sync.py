"""Synchronization of walkers from their touchdown times — the measures of side-by-side
walking studies: relative phase, its circular mean and spread, phase-locking value, fraction
of strides near in-phase or anti-phase, locked bouts, frequency ratio, position difference.

Relative phase of walker b to walker a: for each right touchdown of b at time t, with a's
surrounding right touchdowns t_k <= t < t_{k+1}, φ = 360°·(t − t_k)/(t_{k+1} − t_k), wrapped to
(−180°, 180°]. 0° is in-phase (same leg together), 180° anti-phase.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import gait, locking
from .summaries import Block, figure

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
    """Touchdown times (s) of one foot's contacts (0: the right foot); a contact down from the start is left out."""
    c = gait.contacts(tr, foot)
    return c[np.isfinite(c[:, 0]), 0]


def relative_phase(tr_a, tr_b, foot=0):
    """(times, phases in degrees) of b's touchdowns within a's strides."""
    return _phase_in_cycles(touchdowns(tr_a, foot), touchdowns(tr_b, foot))


def circular_stats(phases_deg):
    """Circular mean (deg), circular standard deviation (deg) and phase-locking value (0–1)."""
    if len(phases_deg) == 0:
        return math.nan, math.nan, math.nan
    z = np.exp(1j * np.radians(phases_deg)).mean()
    plv = float(abs(z))
    plv = min(plv, 1.0)  # |mean| of unit vectors can exceed 1 by rounding (identical phases)
    std = math.degrees(math.sqrt(-2.0 * math.log(plv))) if plv > 0 else math.inf
    return math.degrees(math.atan2(z.imag, z.real)), std, plv


def fraction_near(phases_deg, target_deg, eps_deg=30.0):
    """Share of the phases (degrees) within ±eps_deg of target_deg, wrapped around the circle; NaN if there are none."""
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


@dataclass
class StepSync(Block):
    """Synchronization as human side-by-side studies count it, step by step (``human_sync``)."""
    n_steps: int = figure("b's steps in the window", row=False, required=True, default=0)
    percent_synchronized: float | None = figure("share of b's steps inside locked bouts", "%")
    mean_bout_steps: float | None = figure("mean length of the locked bouts", "steps")
    longest_bout_steps: int | None = figure("longest locked bout", "steps")
    n_bouts: int | None = figure("number of locked bouts")
    in_phase_share: float | None = figure("share of locked steps in in-phase bouts (same foot together)")
    anti_phase_share: float | None = figure("share of locked steps in anti-phase bouts (opposite feet together)")


@dataclass
class PairSync(Block):
    """Two walkers' synchrony over the analysis window (``pair_sync``): a's strides against b's."""
    locked: bool = figure(f"a 1:1 phase lock at any phase: PLV ≥ {LOCK_PLV}, period ratio within "
                          f"{LOCK_PERIOD_RATIO:.1%} of 1, drift ≤ {LOCK_DRIFT}°/stride", table=True, required=True,
                          default=False)
    in_step: bool = figure(f"in step side by side: locked, within ±{IN_STEP_PHASE:g}° of in-phase, late |Δx| "
                           f"≤ {ABREAST_DX} m", table=True, required=True, default=False)
    plv: float | None = figure("phase-locking value of b's right touchdowns in a's strides (0–1)", table=True)
    relative_phase_deg: float | None = figure("circular mean relative phase (0 in-phase, 180 anti-phase)", "°",
                                              table=True)
    period_ratio: float | None = figure("b's mean stride period over a's", table=True)
    dx_max_late: float | None = figure("largest |Δx| of the hips in the window", "m", table=True)
    dx_final: float | None = figure("Δx of the hips (b − a) at the end", "m", row=False, table=True)
    phase_spread_deg: float | None = figure("circular standard deviation of the relative phase", "°", row=False)
    phase_drift_deg_per_stride: float | None = figure("slope of the unwrapped relative phase", "°/stride", row=False)
    in_phase_fraction: float | None = figure("share of strides within 30° of in-phase", row=False)
    anti_phase_fraction: float | None = figure("share of strides within 30° of anti-phase", row=False)
    longest_locked_bout: int = figure("longest run of strides within 20° of the mean phase", "strides", row=False,
                                      default=0)
    n_phases: int = figure("relative phases measured in the window", row=False, default=0)
    steps: StepSync | None = figure("the pair's synchrony as human studies count it", row=False)


def pair_sync(tr_a, tr_b, t_from=None, t_to=None) -> PairSync:
    """Walkers a and b's synchrony over [t_from, t_to] (default:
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
    return PairSync(
        dx_final=float(dx[-1]) if len(dx) else math.nan, dx_max_late=dx_late, period_ratio=ratio,
        relative_phase_deg=mean, phase_spread_deg=std, plv=plv, phase_drift_deg_per_stride=drift,
        in_phase_fraction=fraction_near(phases[sel], 0.0), anti_phase_fraction=fraction_near(phases[sel], 180.0),
        longest_locked_bout=int(max(bouts)) if bouts else 0, n_phases=int(sel.sum()), locked=locked,
        in_step=in_step)


# --- synchronization as human studies measure it ----------------------------------------------
# Side-by-side and oscillating-treadmill studies (Nessler et al., PLOS ONE 2017, e0169924) report
# the percentage of the trial synchronized and the mean length of the periods of phase locking, in
# steps. Here, per step: b's touchdowns (either foot) within a's step cycle (0°: a foot of each
# lands together, whichever feet: in-phase and anti-phase walking both count). A step is
# synchronized when its phase is within ±HUMAN_BAND_DEG of 0 and it is one of at least
# HUMAN_MIN_BOUT such steps in a row; a locked bout is such a run. The paper's methods text was
# not at hand, only its abstract, so both numbers are choices: ±30° of a step (±15% of its
# duration, the band analysis.sync uses for "in step" at the stride level), and 3 steps (its
# mean bout of 5.18 steps side by side cannot come from a minimum of 5). A phase plateau at
# another phase is not stepping together (phase plateaus, analysis.locking.bouts, count a slow
# drift of a few degrees per step as a run of plateaus: 98% "synchronized" for pairs whose PLV
# was 0.15). Each bout is in-phase or anti-phase by its stride-level phase (same foot together
# within ±45°, or the opposite foot), else "other".
HUMAN_BAND_DEG = 30.0
HUMAN_MIN_BOUT = 3
HUMAN_PHASE_CLASS_DEG = 45.0


def _phase_in_cycles(cycle_times, events):
    """(event times, phase in degrees wrapped to (−180, 180]) of events within the cycles that
    consecutive cycle_times bound."""
    times, phases = [], []
    for t in events:
        k = np.searchsorted(cycle_times, t, side="right") - 1
        if 0 <= k < len(cycle_times) - 1:
            phi = 360.0 * (t - cycle_times[k]) / (cycle_times[k + 1] - cycle_times[k])
            times.append(t)
            phases.append((phi + 180.0) % 360.0 - 180.0)
    return np.array(times), np.array(phases)


def step_relative_phase(tr_a, tr_b):
    """(times, phases in degrees) of b's steps (either foot) within a's step cycle."""
    return _phase_in_cycles(gait.steps(tr_a)[:, 0], gait.steps(tr_b)[:, 0])


def stride_relative_phase_of_steps(tr_a, tr_b, times):
    """At each of b's touchdowns at ``times``: its phase within a's stride of the same foot (0°
    in-phase, 180° anti-phase); NaN where a has no such stride."""
    st = gait.steps(tr_b)
    out = np.full(len(times), math.nan)
    for foot in (0, 1):
        t_f, phi = _phase_in_cycles(touchdowns(tr_a, foot), st[st[:, 1] == foot, 0])
        lookup = dict(zip(t_f.tolist(), phi.tolist()))
        for i, t in enumerate(times):
            if t in lookup:
                out[i] = lookup[t]
    return out


def human_sync(tr_a, tr_b, t_from: float, t_to: float, band_deg: float = HUMAN_BAND_DEG,
               min_bout: int = HUMAN_MIN_BOUT) -> StepSync:
    """The percentage of b's steps in [t_from, t_to] inside locked bouts,
    the bouts' mean and longest lengths (steps), how many there are, and the share of locked steps
    in in-phase and in anti-phase bouts."""
    times, psi = step_relative_phase(tr_a, tr_b)
    sel = (times >= t_from) & (times <= t_to)
    times, psi = times[sel], psi[sel]
    found = locking.near_bouts(psi, 0.0, band_deg, min_bout) if len(psi) else []
    stride_phi = stride_relative_phase_of_steps(tr_a, tr_b, times)
    locked = in_phase = anti_phase = 0
    for i, n in found:
        mean, _, _ = circular_stats(stride_phi[i:i + n][np.isfinite(stride_phi[i:i + n])])
        locked += n
        if abs(mean) <= HUMAN_PHASE_CLASS_DEG:
            in_phase += n
        elif abs(mean) >= 180.0 - HUMAN_PHASE_CLASS_DEG:
            anti_phase += n
    lengths = [n for _, n in found]
    n_steps = len(psi)
    return StepSync(
        n_steps=int(n_steps), percent_synchronized=100.0 * locked / n_steps if n_steps else math.nan,
        mean_bout_steps=float(np.mean(lengths)) if lengths else 0.0,
        longest_bout_steps=int(max(lengths)) if lengths else 0, n_bouts=len(lengths),
        in_phase_share=in_phase / locked if locked else math.nan,
        anti_phase_share=anti_phase / locked if locked else math.nan)


def locked_steps_mask(tr_a, tr_b, band_deg: float = HUMAN_BAND_DEG, min_bout: int = HUMAN_MIN_BOUT):
    """(times, phases, locked) of b's steps: which are inside locked bouts (for figures and Rerun)."""
    times, psi = step_relative_phase(tr_a, tr_b)
    mask = np.zeros(len(psi), dtype=bool)
    for i, n in (locking.near_bouts(psi, 0.0, band_deg, min_bout) if len(psi) else []):
        mask[i:i + n] = True
    return times, psi, mask
