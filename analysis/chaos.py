"""Stride-to-stride dynamics: Poincaré section at right touchdowns, recurrence, Floquet
multipliers of the stride map, the largest Lyapunov exponent, and a gait classification that
asks the three to agree.

The section: the moment the right ankle touches the floor (event-located). The section state
is the walker's state plus the left contact anchor relative to the hip — the hybrid system's
full state there; on flat ground hip x is left out (the floor is invariant under translation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from entrain.walkers.kinematics import ankles
from entrain.walkers.layout import (EV_FOOT, EV_KIND, EV_STATE, EV_T, EV_X, EV_Y, HIP_X, HIP_Y, LEFT, NSTATE, Q_SLOTS,
                                    RIGHT, THIGH_R, THIGH_R_RATE, TOUCHDOWN)
from entrain.walkers.start import WalkerState

from .summaries import Block, figure


# --- observables -----------------------------------------------------------------------------
OBSERVABLES = ("time", "stride_length", "stride_period", "hip_height", "thigh_angle", "thigh_rate", "touchdown_x")
OB_TIME, OB_LENGTH, OB_PERIOD, OB_HIP_Y, OB_THIGH, OB_THIGH_RATE, OB_TOUCHDOWN_X = range(len(OBSERVABLES))


def stride_observables(tr):
    """(n, 7) per right touchdown (columns OBSERVABLES): time, stride length (to the next),
    stride period, hip height, right thigh angle x5 and its rate, and where the foot landed —
    from event-located touchdowns."""
    e = tr.events("touchdown", RIGHT)
    if len(e) < 2:
        return np.zeros((0, len(OBSERVABLES)))
    t, ax = e[:, EV_T], e[:, EV_X]
    st = e[:, EV_STATE:]
    return np.column_stack([t[:-1], np.diff(ax), np.diff(t), st[:-1, HIP_Y], st[:-1, THIGH_R], st[:-1, THIGH_R_RATE],
                            ax[:-1]])


def _repeats(s, k, rtol):
    """Whether s repeats with period k over the whole window: for each residue j the values
    s[j], s[j+k], s[j+2k], ... lie within rtol·mean|s| of each other."""
    return len(s) > 2 * k and max(np.ptp(s[j::k]) for j in range(k)) <= rtol * np.abs(s).mean()


def recurrence_period(series, rtol=2e-3, max_period=16):
    """Smallest k with which the series repeats over the whole window (``_repeats``), or None
    up to max_period. (Comparing only neighbours, |s[n+k] − s[n]|, let a slow drift pass as
    periodic: a gait slipping 1 mm per k strides along a torus near a k:1 resonance.)"""
    s = np.asarray(series, dtype=float)
    return next((k for k in range(1, max_period + 1) if _repeats(s, k, rtol)), None)


def gait_period(obs, terrain, rtol=2e-3, max_period=16):
    """The gait's period in strides from its stride observables (``stride_observables`` rows):
    the smallest k with which the stride length and the stride period both repeat, and on a
    periodic floor the floor phase at touchdown too (within rtol of a wavelength) — a gait
    sliding slowly along the floor is not periodic even where its stride lengths barely change.
    (The thigh rate at touchdown is left out: it changes fast at impact, so a converged
    period-2 gait still scatters it by 0.25%.) None if no k up to max_period does."""
    series = [np.asarray(obs[:, c], dtype=float) for c in (OB_LENGTH, OB_PERIOD)]
    phase = terrain.phase(obs[:, OB_TOUCHDOWN_X]) if terrain.period is not None else None

    def phase_repeats(k):
        if phase is None:
            return True
        return all(np.ptp((phase[j::k] - phase[j] + 0.5) % 1.0 - 0.5) <= rtol for j in range(k))

    return next((k for k in range(1, max_period + 1)
                 if all(_repeats(x, k, rtol) for x in series) and phase_repeats(k)), None)


# --- section states ----------------------------------------------------------------------------
# the section vector: the state, the left anchor (x relative to hip x, y), then its contact flag
SEC_LEFT_X, SEC_LEFT_Y = NSTATE, NSTATE + 1
NSEC = NSTATE + 2  # the continuous coordinates (the flag at NSEC)
SEC_FLAG = NSEC


def section_state(y, anchors, active):
    """The 39-vector of the section: the state, the left anchor relative to the hip (x, y) and
    its active flag."""
    out = np.empty(NSEC + 1)
    out[:NSTATE] = y
    out[SEC_LEFT_X] = anchors[2 * LEFT] - y[HIP_X]
    out[SEC_LEFT_Y] = anchors[2 * LEFT + 1]
    out[SEC_FLAG] = active[LEFT]
    return out


def continuous_coordinates(walker):
    """Indices of the section coordinates that are compared and perturbed: all but the
    contact flag, and on a translation-invariant floor (flat ground) not hip x either."""
    first = HIP_X + 1 if walker.terrain.translation_invariant else HIP_X
    return np.arange(first, NSEC)


SECTION_DEPTH = 1e-10  # m below the floor: in contact for the first step without doubt


def _walker_state(z, walker):
    """Back from a section vector to a WalkerState, the right foot just down (on a
    translation-invariant floor at hip x = 0)."""
    y = np.array(z[:NSTATE], dtype=float)
    if walker.terrain.translation_invariant:
        y[HIP_X] = 0.0
    feet = ankles(y[Q_SLOTS], walker.params.body)
    xr = feet[RIGHT, 0]
    # on the section: the right ankle a hair below the floor, as a located touchdown leaves it.
    # Exactly on it, rounding decides whether the first RK stage feels the ground's damping
    # (~300 N), which made the stride map jump by ~5e-4 at random (the old Lyapunov bias).
    y[HIP_Y] -= feet[RIGHT, 1] - walker.terrain.height(xr) + SECTION_DEPTH
    anchors = np.array([xr, walker.terrain.height(xr), y[HIP_X] + z[SEC_LEFT_X], z[SEC_LEFT_Y]])
    active = np.array([1, int(round(z[SEC_FLAG]))], dtype=np.int64)
    return WalkerState(y, anchors, active, 0.0)


MIN_STRIDE = 0.3  # s; a right touchdown sooner than this after the section is a bounce


def _next_section(walker, state, k=1, horizon=3.0):
    """Advance a copy of ``walker`` from ``state`` to its k-th next right touchdown; the section
    vector there and the time taken, or (None, None) if it fell."""
    w = walker.clone(state)
    found = []
    t_limit = horizon * k
    while len(found) < k and w.running and w.state.t < t_limit:
        w.run(0.25)
        ev = w.trajectory.events("touchdown", RIGHT)
        found = ev[ev[:, EV_T] > MIN_STRIDE]
    if len(found) < k:
        return None, None
    return _section_at(w.trajectory.event_rows, found[k - 1]), float(found[k - 1][EV_T])


def _section_at(event_rows, row):
    """Section vector at the right touchdown ``row``; the left foot's contact and anchor come
    from its last event before it."""
    left = event_rows[(event_rows[:, EV_FOOT] == LEFT) & (event_rows[:, EV_T] <= row[EV_T])]
    active_l = 1 if len(left) and left[-1, EV_KIND] == TOUCHDOWN else 0
    anchors = np.array([row[EV_X], row[EV_Y], left[-1, EV_X] if len(left) else 0.0,
                        left[-1, EV_Y] if len(left) else 0.0])
    return section_state(row[EV_STATE:], anchors, [1, active_l])


def section_at_last_touchdown(tr):
    """Section vector at the trajectory's last right touchdown (time along the stride map then
    starts from 0 there)."""
    return _section_at(tr.event_rows, tr.events("touchdown", RIGHT)[-1])


ANALYSIS_DT = 1e-4  # s; the copies that measure the dynamics run at this step, events located
FD_EPS = 1e-5  # finite-difference step of the multipliers (1e-4..1e-6 agree to 1e-3)
LYAPUNOV_D0 = 1e-6  # Benettin's separation (1e-4 and 1e-6 agree to 1e-4 /s)


def floquet_multipliers(walker, z0, k=1, eps=FD_EPS):
    """Eigenvalues of the k-stride map's Jacobian at section state z0 (central differences in
    each of the continuous section coordinates), largest modulus first. One eigenvalue near 0
    belongs to the direction along the flow (it only shifts the time of arrival).

    The stride map is smooth to below 1e-9 (tests/test_chaos.py): contact is a discrete mode
    inside the kernel and the section state starts just past the floor, so neither a located
    lift-off nor the section's own touchdown lets rounding decide whether the ground acts."""
    idx = continuous_coordinates(walker)
    J = np.zeros((len(idx), len(idx)))
    for col, j in enumerate(idx):
        h = eps * max(1.0, abs(z0[j])) if j != HIP_X else eps
        zp, zm = z0.copy(), z0.copy()
        zp[j] += h
        zm[j] -= h
        fp, _ = _next_section(walker, _walker_state(zp, walker), k)
        fm, _ = _next_section(walker, _walker_state(zm, walker), k)
        if fp is None or fm is None:
            raise RuntimeError("a perturbed stride fell: the gait is not on a stable cycle here")
        J[:, col] = (fp[idx] - fm[idx]) / (2 * h)
    mu = np.linalg.eigvals(J)
    return mu[np.argsort(-np.abs(mu))]


# --- Lyapunov exponents -------------------------------------------------------------------------
def largest_lyapunov(advance, perturb, separation, state, dim, d0=1e-6, n_iter=200, transient=0, seed=0,
                     align=0, report=None):
    """Benettin's method: follow a companion d0 away and renormalize after every iteration.
    advance(state) -> (state, elapsed time); perturb(state, d) -> a state at separation d;
    separation(a, b) -> vector of length dim (with neutral directions projected out).
    ``transient`` iterations move the state alone first; the first ``align`` renormalized
    iterations are not counted (the separation turns toward the leading direction then; a
    random start can grow or shrink many-fold in one iteration, non-normally). ``report(i, n,
    estimate)`` is called every 100 counted iterations (for progress lines).
    Returns (exponent per unit time, running estimates over the counted iterations)."""
    for _ in range(transient):
        state, _ = advance(state)
    d = np.random.default_rng(seed).normal(size=dim)
    companion = perturb(state, d0 * d / np.linalg.norm(d))
    total, elapsed, estimates = 0.0, 0.0, []
    for i in range(align + n_iter):
        start = np.linalg.norm(separation(state, companion))  # = d0 unless perturb projects
        state, dt = advance(state)
        companion, _ = advance(companion)
        d = separation(state, companion)
        dist = np.linalg.norm(d)
        if i >= align:
            total += math.log(dist / start)
            elapsed += dt
            estimates.append(total / elapsed)
            if report is not None and len(estimates) % 100 == 0:
                report(len(estimates), n_iter, estimates[-1])
        companion = perturb(state, d0 * d / dist)
    return estimates[-1], np.array(estimates)


LYAPUNOV_ALIGN = 10  # strides before the walker's exponent is accumulated


def walker_lyapunov(walker, z0, d0=LYAPUNOV_D0, n_strides=100, align=LYAPUNOV_ALIGN, seed=0, report=None):
    """Largest non-trivial Lyapunov exponent (1/s) of a walker's gait, from section state z0
    (a right touchdown). Both trajectories run in the full hybrid state (body, neurons,
    contact anchors); they are compared, and the companion renormalized, at each one's own
    next right touchdown — on the Poincaré section, which projects out the neutral direction
    along the flow (a shift in time), with hip x (the translation on flat ground) left out.
    (Comparing at equal times instead would measure the separation across contact events a
    few µs apart, where the state's derivative jumps.)"""
    idx = continuous_coordinates(walker)

    def advance(z):
        z1, t = _next_section(walker, _walker_state(z, walker))
        if z1 is None:
            raise RuntimeError("a trajectory fell during the Lyapunov estimate")
        return z1, t

    def perturb(z, d):  # onto the section: the companion's right ankle on the floor too
        out = z.copy()
        out[idx] += d
        st = _walker_state(out, walker)
        return section_state(st.y, st.anchors, st.active)

    return largest_lyapunov(advance, perturb, lambda a, b: (b - a)[idx], z0, len(idx), d0, n_strides,
                            seed=seed, align=align, report=report)


# --- one gait, three signals ----------------------------------------------------------------------
@dataclass
class Dynamics(Block):
    """What kind of gait a walker is on (``gait_dynamics``): periodic, quasi-periodic or chaotic."""
    gait_class: str | None = figure("period-k, quasi-periodic or chaotic (None: not classified, see status)")
    period: int | None = figure("strides after which the gait repeats, by recurrence (None: aperiodic)")
    lyapunov_per_s: float | None = figure("largest Lyapunov exponent of the stride flow", "1/s")
    leading_multiplier: float | None = figure("modulus of the largest Floquet multiplier of the k-stride map")
    status: str = figure("ok; incomplete (a perturbed copy fell); too_few_strides; or the copy's fall",
                         row=False, required=True, default="ok")
    reason: str | None = figure("why it is not ok", row=False)
    floquet_multipliers: list[list[float | None]] = figure("Floquet multipliers [re, im], largest modulus first, "
                                                    "the flow's ~0 left out", row=False, default=[])
    signals_agree: bool | None = figure("whether recurrence, multipliers and exponent agree (None: aperiodic)",
                                        row=False)
    n_strides: int | None = figure("strides the recurrence looked at", row=False)
    stride_length_range: list[float | None] = figure("smallest and largest stride length seen", "m", row=False, default=[])
    stride_observables: list[list[float | None]] = figure("per stride: time, stride length, period, hip height, thigh "
                                                   "angle, its rate (for return maps)", row=False, default=[])


def gait_dynamics(walker, transient=20.0, n_strides=100, dt=ANALYSIS_DT, d0=LYAPUNOV_D0,
                  lyapunov_strides=1000, log=None):
    """Classify the gait a walker is on (from its current state; a copy runs at ``dt`` with
    located events): recurrence over ``n_strides`` after ``transient`` s, Floquet multipliers
    of the k-stride map (k = the period found, else 1) and the largest Lyapunov exponent.
    ``log(message)`` receives progress lines."""
    say = log or (lambda m: None)
    say(f"{walker.name}: classifying the gait (recurrence over {n_strides} strides, Floquet multipliers, "
        f"Lyapunov exponent over {lyapunov_strides} strides; one to two minutes at the defaults)")
    w = walker.clone(dt=dt, locate_events=True)
    w.run(transient)
    if w.running:
        w.trajectory = type(w.trajectory)(w.params, w.dt)
        w.run(n_strides * 1.25)
    tr = w.trajectory
    if not w.running:
        return Dynamics(status=tr.status, reason=tr.reason)
    obs = stride_observables(tr)[-n_strides:]
    if len(obs) < 10:
        return Dynamics(status="too_few_strides", reason=f"{len(obs)} strides in {n_strides * 1.25:g} s: not walking")
    period = gait_period(obs, w.terrain)
    z0 = section_at_last_touchdown(tr)
    say(f"{walker.name}: recurrence period {period}; Floquet multipliers of the {period or 1}-stride map")
    try:
        mu = floquet_multipliers(w, z0, k=period or 1)
        lam, _ = walker_lyapunov(w, z0, d0, lyapunov_strides, report=lambda i, n, est: say(
            f"{walker.name}: Lyapunov exponent {i}/{n} strides, {est:+.4f}/s so far"))
    except RuntimeError as e:  # a perturbed copy fell: the gait is at the edge of its basin
        return Dynamics(status="incomplete", period=period, reason=str(e), n_strides=int(len(obs)),
                        stride_observables=obs.tolist())
    mu = mu[np.abs(mu) > 1e-3]
    cls, agree = classify(period, mu, lam)
    return Dynamics(gait_class=cls, period=period, lyapunov_per_s=float(lam),
                    leading_multiplier=float(np.hypot(mu[0].real, mu[0].imag)) if len(mu) else None,
                    floquet_multipliers=[[float(m.real), float(m.imag)] for m in mu[:8]], signals_agree=agree,
                    n_strides=int(len(obs)),
                    stride_length_range=[float(obs[:, OB_LENGTH].min()), float(obs[:, OB_LENGTH].max())],
                    stride_observables=obs.tolist())


# --- classification -------------------------------------------------------------------------------
LYAP_ZERO = 0.05  # 1/s: |exponent| below this counts as zero (1000 strides resolve ~0.01/s)
UNIT_CIRCLE_TOL = 1e-3  # finite-difference multipliers this close to 1 count as on the circle


def classify(period, multipliers, lyapunov_per_s, lyap_tol=LYAP_ZERO):
    """Gait class from the signals. Periodic: recurrence finds k, and the signals agree when
    every multiplier of the k-stride map but the flow's is inside the unit circle (up to the
    differences' accuracy) and the exponent is not positive (a weakly attracting cycle has an
    exponent ≈ 0 that the estimate cannot sign; it counts as agreeing). Aperiodic (no k):
    quasi-periodic when the exponent is within ±lyap_tol of 0, chaotic above. The multipliers
    at one touchdown of an aperiodic orbit are not invariants (along a chaotic orbit the
    one-stride map contracts at some touchdowns and stretches ~30-fold at others), so an
    aperiodic class rests on recurrence and the exponent, and agreement is None (not
    applicable). Returns (class, agreement)."""
    mods = np.sort(np.abs(multipliers))[::-1]
    lead = mods[0] if len(mods) else math.nan  # the caller leaves out the flow's ~0
    if period is not None:
        agree = lead < 1.0 + UNIT_CIRCLE_TOL and lyapunov_per_s < lyap_tol
        return f"period-{period}", bool(agree)
    return ("chaotic" if lyapunov_per_s > lyap_tol else "quasi-periodic"), None
