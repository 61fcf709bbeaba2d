"""The batch engine: B walkers (lanes) advanced in lockstep by one compiled step, vectorised
across lanes and threaded across blocks of lanes.

Lanes are independent walkers, each with its own parameters, terrain, inputs, start, clock
and end: a fall or divergence ends a lane, not the batch. Data is laid out as structure of
arrays in blocks of ``LANES`` lanes (``layout``): row r of lane l of block b is
``A[b, r * LANES + l]``, so the loop over a block's lanes is one vectorised loop (AVX-512 here:
the right-hand side costs ~60 ns per lane in a block against ~160 ns alone). A step is:

1. the four Runge–Kutta stages over all lanes of the block (no branches on a lane's values:
   selects; sin/cos from ``trig``);
2. per lane, scalar: record a sample when due, find contact changes. The few lanes with a
   change take the located path: that lane alone is copied into a one-lane block and split at
   the contact by the Illinois method, with the very same stage code (so its numbers are those
   the lane would have had alone), then copied back;
3. per lane: the fall and divergence checks.

The step is a pure function of the arrays it is given (state, lane inputs, floors, recorder,
work rows): another backend (e.g. a GPU) could take the same layout. ``simulate`` runs the
blocks one after the other; ``simulate_threads`` runs them on numba's thread pool
(``prange`` over blocks; the number of threads is ``numba.set_num_threads(n)`` or the
environment variable ``NUMBA_NUM_THREADS``, see docs/performance.md). Blocks share nothing
while they run, so threads meet only when the call returns.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit, prange

from . import integrators, jitcache, kernel, layout, noise, terrain, trig
from .integrators import FUSED_GILL, FUSED_RK4, NSTAGE, TAB_A, TAB_B
from .layout import (DIVERGED, EV_FOOT, EV_KIND, EV_STATE, EV_T, EV_X, EV_Y, FELL, HIP_X, HIP_Y, IN_ACT, NEVCOL,
                     IN_ANC, IN_DRIVE, LANES, LIFTOFF, NAUX, NIN, NNEURON, NSTATE, NTERRAIN_PARAM, REC_AUX, REC_DRIVE,
                     REC_STATE, REC_T, RUNNING, TOUCHDOWN)
from .terrain import floor_height

lane_code = kernel.lane_code

jitcache.watch(__file__, kernel.__file__, terrain.__file__, trig.__file__, layout.__file__, noise.__file__,
              integrators.__file__)

W = LANES
PADDING = -1  # status of the unused lanes of the last block
# LIT: a call from compiled code with a constant argument (rk_step(1, ...)) or with a variable
# first set to one (n = 0) compiles the callee once more for that literal value; rk_step takes
# ~15 s CPU to compile, so its callers pass typed integers (np.int64): one compile, not four.
MAX_SPLITS = 8  # sub-steps per step at most; past that the step finishes unsplit
EVENT_MARGIN = 4  # a lane pauses when its event buffer has fewer free rows than this

# The arrays of a batch, grouped (numba takes named tuples of arrays as one argument).
# state: y (blocks, NSTATE*W), x lane inputs (blocks, NIN*W), status, step (the lane's clock in
#   steps of dt), end (step to stop at), fall (fall height): (blocks, W) each.
State = namedtuple("State", ["y", "x", "status", "step", "end", "fall"])
# floors: per lane (blocks, W) the index of its floor; per floor f its terrain code, its
#   parameters tp[NTERRAIN_PARAM f:NTERRAIN_PARAM (f + 1)] and its profile px, py[offset[f]:offset[f + 1]].
Floors = namedtuple("Floors", ["index", "code", "tp", "px", "py", "offset"])
# recorder: events (blocks, W, rows, NEVCOL) and samples (blocks, W, rows, NRECCOL), with counts.
Recorder = namedtuple("Recorder", ["events", "n_events", "rows", "n_rows"])
# work: scratch rows per block: k (blocks, 4, (NSTATE + NAUX) * W) the stages' derivatives and
#   aux, tmp a stage's input state, y1 the step's result (blocks, NSTATE * W).
Work = namedtuple("Work", ["k", "tmp", "y1"])
# options shared by all lanes: step, the integrator (how its tableau is evaluated:
# integrators.GENERIC or a fused form, and the packed tableau (NTAB, NSTAGE)), event location,
# steps between samples.
Options = namedtuple("Options", ["dt", "method", "tableau", "locate", "record_every"])

_GILL_R = 1.0 / math.sqrt(2.0)


# ---------------------------------------------------------------------------------------
# Runge–Kutta stages over the first n lanes of a block


@njit(cache=True, error_model="numpy")
def rk_step(n, h, method, tab, y, x, k, tmp, y1, s0):
    """One Runge–Kutta step of size h of lanes 0..n-1 from y into y1 by the integrator
    (method, tab: ``Options``). k (4, (NSTATE + NAUX) * W): each stage's derivative rows, then
    its aux rows (stage 0's are the ground forces and torques at y); tmp: a stage's input
    state. s0 = 1: stage 0 is already in k (same y and contacts). The stage loop around the
    lane loop also lets the compiler vectorise the latter (alone in a function it did not)."""
    for s in range(s0, NSTAGE):
        src = y
        if s > 0:
            combine(n, stage_kind(method, s), h, y, k, tmp, tab)
            src = tmp
        d = k[s]
        for l in range(n):
            kernel.rhs_lane(src, x, d, l)
    combine(n, result_kind(method), h, y, k, y1, tab)


# what combine computes: the input of stage 1, 2 or 3 (kind = the stage: Runge–Kutta's
# y + c·h·k[s-1], also Gill's first), Gill's own stage 2 or 3, the step's result of the fused
# forms; or, from the packed tableau, stage s's input (GENERIC_STAGE + s) or the result
GILL_STAGE_2, GILL_STAGE_3, RK4_RESULT, GILL_RESULT = 4, 5, 6, 7
GENERIC_STAGE = GILL_RESULT  # the generic kinds follow: GENERIC_STAGE + s, s = 1..3
GENERIC_RESULT = GENERIC_STAGE + NSTAGE


@njit(cache=True, error_model="numpy", inline="always")
def stage_kind(method, s):
    """The ``combine`` kind of the input of stage s (1..3) of an integrator."""
    if method == FUSED_RK4 or (method == FUSED_GILL and s == 1):
        return s
    if method == FUSED_GILL:
        return GILL_STAGE_2 + s - 2
    return GENERIC_STAGE + s


@njit(cache=True, error_model="numpy", inline="always")
def result_kind(method):
    """The ``combine`` kind of an integrator's step result."""
    return RK4_RESULT if method == FUSED_RK4 else (GILL_RESULT if method == FUSED_GILL else GENERIC_RESULT)


@lane_code
def combine(n, kind, h, y, k, dst, tab):
    """dst = y + h·(the weighted stage derivatives k that ``kind`` names), on the state rows of
    lanes 0..n-1: row by row over the lanes when most of the block runs (contiguous:
    vectorised), else lane by lane over its rows (a loop over one or two lanes per row cost
    more than it did). The index is i * W + l with W a constant: with a variable stride it
    could have been negative, numba's wraparound fix-up stayed in, and the loop was scalar (a
    third of a 16-lane step)."""
    if n > W // 2:
        for i in range(NSTATE):
            for l in range(n):
                dst[i * W + l] = combine_value(i * W + l, kind, h, y, k, tab)
    else:
        for l in range(n):
            for i in range(NSTATE):
                dst[i * W + l] = combine_value(i * W + l, kind, h, y, k, tab)


@lane_code
def combine_value(j, kind, h, y, k, tab):
    """Element j of ``combine``: the one place a Runge–Kutta combination is written (the
    fused forms, then any tableau's; a generic stage s sums the weights of k[0..s-1] only, so
    rows a lane has not yet computed this step never enter)."""
    if kind <= 3:  # Runge–Kutta stage input (and Gill's first)
        return y[j] + ((1.0 if kind == 3 else 0.5) * h) * k[kind - 1, j]
    if kind == GILL_STAGE_2:
        return y[j] + h * ((_GILL_R - 0.5) * k[0, j] + (1.0 - _GILL_R) * k[1, j])
    if kind == GILL_STAGE_3:
        return y[j] + h * (-_GILL_R * k[1, j] + (1.0 + _GILL_R) * k[2, j])
    if kind == RK4_RESULT:
        return y[j] + h * (k[0, j] + 2.0 * (k[1, j] + k[2, j]) + k[3, j]) / 6.0
    if kind == GILL_RESULT:
        return y[j] + h * (k[0, j] + 2.0 * (1.0 - _GILL_R) * k[1, j] + 2.0 * (1.0 + _GILL_R) * k[2, j]
                           + k[3, j]) / 6.0
    s = kind - GENERIC_STAGE
    r = TAB_B if s == NSTAGE else TAB_A + s
    acc = tab[r, 0] * k[0, j]
    for i in range(1, s):
        acc += tab[r, i] * k[i, j]
    return y[j] + h * acc


# ---------------------------------------------------------------------------------------
# per lane: floor, contacts, events, checks


@lane_code
def floor_at(xa, f, fl):
    """Height of floor f at x. (The per-lane code below takes the floors as a tuple of
    arrays, unpacked once per step: reading a named tuple's field in a loop costs numba a
    reference-count update per array, ~0.3 µs a step per lane.)"""
    code, tp, px, py, offset = fl
    return floor_height(xa, code[f], tp, NTERRAIN_PARAM * f, px, py, offset[f], offset[f + 1])


@lane_code
def _gap(S, l, foot, x, f, fl):
    """Ankle height above floor f (negative: below) of lane l of the state S."""
    xa, ya, _, _ = kernel.ankle_lane(S, l, foot, x)
    return ya - floor_at(xa, f, fl)


@njit(cache=True, error_model="numpy", inline="always")
def live(status, step, end, n_events, l, ev_cap):
    """Whether lane l (of a block's rows) takes the next step: running, before its end, and
    with room for events (``EVENT_MARGIN``): the one test every stepper makes."""
    return status[l] == RUNNING and step[l] < end[l] and n_events[l] < ev_cap


@njit(cache=True, error_model="numpy", inline="always")
def changed(g, on):
    return (on == 0.0 and g < 0.0) or (on != 0.0 and g > 0.0)


@lane_code
def _first_contact_change(y, y1, l, x, f, fl):
    """The foot whose contact changes first between y and y1 (-1 if none) and the fraction of
    the step at which it does (linear interpolation of the gap; 0 if already due)."""
    best = -1
    best_frac = 2.0
    for foot in range(2):
        g1 = _gap(y1, l, foot, x, f, fl)
        if changed(g1, x[(IN_ACT + foot) * W + l]):
            g0 = _gap(y, l, foot, x, f, fl)
            frac = g0 / (g0 - g1) if g0 * g1 < 0.0 else 0.0
            if frac < best_frac:
                best_frac = frac
                best = foot
    return best, best_frac


@njit(cache=True, error_model="numpy")
def toggle(y, l, foot, t, x, f, fl, events, n_ev):
    """Set or clear a foot's anchor and log the event (if there is room). Returns the new
    event count."""
    xa, ya, _, _ = kernel.ankle_lane(y, l, foot, x)
    a = (IN_ANC + 2 * foot) * W + l
    flag = (IN_ACT + foot) * W + l
    if x[flag] == 0.0:
        x[flag] = 1.0
        x[a] = xa
        x[a + W] = floor_at(xa, f, fl)
        kind = TOUCHDOWN
    else:
        x[flag] = 0.0
        kind = LIFTOFF
    if n_ev < events.shape[0]:
        row = events[n_ev]
        row[EV_T] = t
        row[EV_FOOT] = foot
        row[EV_KIND] = kind
        row[EV_X] = x[a] if kind == TOUCHDOWN else xa
        row[EV_Y] = x[a + W] if kind == TOUCHDOWN else ya
        for i in range(NSTATE):
            row[EV_STATE + i] = y[i * W + l]
    return n_ev + 1


@njit(cache=True, error_model="numpy")
def ankle_rows(n, S, X, A):
    """The ankle positions of lanes 0..n-1 of S into rows 0..3 of A (right x, y, left x, y):
    one loop over the lanes, vectorised, so that the per-lane contact check that follows only
    looks up floor heights (its four sin/cos per lane, scalar, were ~12% of a 16-lane step)."""
    for foot in range(2):
        for l in range(n):
            xa, ya, _, _ = kernel.ankle_lane(S, l, foot, X)
            A[2 * foot * W + l] = xa
            A[(2 * foot + 1) * W + l] = ya


@lane_code
def contact_due(A, l, x, f, fl):
    """Whether a foot of lane l, at the ankle positions A (``ankle_rows``), is below the floor
    without its anchor, or above it with one."""
    for foot in range(2):  # (a loop, not the literals 0 and 1: see LIT)
        gap = A[(2 * foot + 1) * W + l] - floor_at(A[2 * foot * W + l], f, fl)
        if changed(gap, x[(IN_ACT + foot) * W + l]):
            return True
    return False


@njit(cache=True, error_model="numpy")
def update_contacts(y, l, t, x, f, fl, events, n_ev):
    """At a step boundary: set the anchor of every foot that went below the floor, clear it for
    every foot that rose above. Returns the new event count."""
    for foot in range(2):
        if changed(_gap(y, l, foot, x, f, fl), x[(IN_ACT + foot) * W + l]):
            n_ev = toggle(y, l, foot, t, x, f, fl, events, n_ev)
    return n_ev


@njit(cache=True, error_model="numpy")
def record_sample(row, t, y, aux, x, l):
    """Write lane l's sample (time, state, ground forces and torques, drive) into a record row."""
    row[REC_T] = t
    for i in range(NSTATE):
        row[REC_STATE + i] = y[i * W + l]
    for i in range(NAUX):
        row[REC_AUX + i] = aux[(NSTATE + i) * W + l]
    for i in range(NNEURON):
        row[REC_DRIVE + i] = x[(IN_DRIVE + i) * W + l]


@lane_code
def copy_lane(dst, src, l):
    for i in range(NSTATE):
        dst[i * W + l] = src[i * W + l]


@njit(cache=True, error_model="numpy")
def _located(y, x, k, tmp, y1, t, dt, method, tab, f, fl, events, n_ev):
    """Advance lane 0 of a one-lane block by dt, y1 already holding its unsplit step,
    splitting the step where an ankle crosses the floor; returns the event count.

    The split point is found by the Illinois (regula falsi) method on the sub-step length, so
    that RK4 never steps across a contact change and event times are exact to ~1e-12 s. Inside
    a step the contact mode is fixed (see kernel.rhs_lanes), so the stride map is smooth: a
    period-1 walk at dt = 2.5e-4 repeats its stride period to 7e-7 s (5e-8 s at 1e-4); without
    location, to 5e-4 s (events snap to the grid).
    """
    ONE = np.int64(1)  # lane 0 of a block of one (not literals: see LIT)
    LANE0 = np.int64(0)
    remaining = dt
    tt = t
    fresh = True  # y1 holds the step of length `remaining` from y
    s0 = np.int64(0)  # 1: stage 0 at y (with the current contacts) is in k
    for _ in range(MAX_SPLITS):
        if not fresh:
            rk_step(ONE, remaining, method, tab, y, x, k, tmp, y1, s0)
            s0 = 1
        fresh = False
        which, frac = _first_contact_change(y, y1, LANE0, x, f, fl)
        if which < 0:
            copy_lane(y, y1, LANE0)
            return n_ev
        if frac == 0.0:
            h = 0.0  # already across at the start (a contact due now)
        else:
            g_a = _gap(y, LANE0, which, x, f, fl)
            g_b = _gap(y1, LANE0, which, x, f, fl)
            far = 1.0 if g_b > 0.0 else -1.0  # sign of the function past the surface
            ha, hb = 0.0, remaining
            for _it in range(60):
                h = hb - g_b * (hb - ha) / (g_b - g_a) if g_b != g_a else 0.5 * (ha + hb)
                if not (min(ha, hb) < h < max(ha, hb)):
                    h = 0.5 * (ha + hb)
                rk_step(ONE, h, method, tab, y, x, k, tmp, y1, s0)
                s0 = 1
                g_h = _gap(y1, LANE0, which, x, f, fl)
                if g_h * g_b < 0.0:
                    ha, g_a = hb, g_b
                else:
                    g_a *= 0.5  # Illinois: the end kept twice has its value halved
                hb, g_b = h, g_h
                if abs(hb - ha) < 1e-12 or (abs(g_b) < 1e-12 and g_b * far >= 0.0):
                    break
            h = hb if g_b * far >= 0.0 else ha  # the bracket end past the surface
            rk_step(ONE, h, method, tab, y, x, k, tmp, y1, s0)
            copy_lane(y, y1, LANE0)
        tt += h
        remaining -= h
        n_ev = toggle(y, LANE0, which, tt, x, f, fl, events, n_ev)
        s0 = 0  # a new state or new contacts
        if remaining <= 1e-9 * dt:
            return n_ev
    rk_step(ONE, remaining, method, tab, y, x, k, tmp, y1, s0)
    copy_lane(y, y1, LANE0)
    return update_contacts(y, LANE0, tt + remaining, x, f, fl, events, n_ev)


@lane_code
def check(y, l, fall_height, f, fl):
    """RUNNING, FELL (hip lower than fall_height above the floor) or DIVERGED (non-finite)."""
    s = 0.0
    for i in range(NSTATE):
        s += y[i * W + l]
    if not math.isfinite(s):
        return DIVERGED
    if y[HIP_Y * W + l] - floor_at(y[HIP_X * W + l], f, fl) < fall_height:
        return FELL
    return RUNNING


@njit(cache=True, error_model="numpy")
def _swap_lane(y, x, y1, l, solo, to_solo):
    """Copy lane l's state, inputs and unsplit step to lane 0 of the one-lane block ``solo``,
    or back (the state and the inputs: contacts may have changed)."""
    ys, xs, _, _, y1s = solo
    if to_solo:
        for i in range(NSTATE):
            ys[i * W] = y[i * W + l]
            y1s[i * W] = y1[i * W + l]
        for i in range(NIN):
            xs[i * W] = x[i * W + l]
    else:
        for i in range(NSTATE):
            y[i * W + l] = ys[i * W]
        for i in range(NIN):
            x[i * W + l] = xs[i * W]


# ---------------------------------------------------------------------------------------
# the step


@njit(cache=True, error_model="numpy", inline="always")
def step_block(b, opts, st, fl, rec, work, solo):
    """One step of every live lane of block b (running, before its end, with room for events).
    Returns 1 + the last live lane (0: none was live). ``solo`` is a one-lane block (y, x, k, tmp, y1)
    for the located path."""
    # every array used per lane is taken out of its tuple once (see floor_at)
    y, x = st.y[b], st.x[b]
    status, step, end, fall = st.status[b], st.step[b], st.end[b], st.fall[b]
    k, tmp, y1 = work.k[b], work.tmp[b], work.y1[b]
    n_events, n_rows = rec.n_events[b], rec.n_rows[b]
    events, rows = rec.events[b], rec.rows[b]
    floors = (fl.code, fl.tp, fl.px, fl.py, fl.offset)
    floor = fl.index[b]
    ev_cap = events.shape[1] - EVENT_MARGIN
    n = np.int64(0)  # (not the literal 0: see LIT)
    for l in range(W):
        if live(status, step, end, n_events, l, ev_cap):
            n = l + 1
            noise.advance_due(x, l, step[l])  # a new noise interval begins now (walkers.noise)
    if n == 0:
        return 0
    dt, method, tab, every = opts.dt, opts.method, opts.tableau, opts.record_every
    rk_step(n, dt, method, tab, y, x, k, tmp, y1, np.int64(0))
    aux = k[0]
    ankles = tmp  # (free once the step is taken)
    if not opts.locate:
        ankle_rows(n, y1, x, ankles)
    for l in range(n):
        if not live(status, step, end, n_events, l, ev_cap):
            continue
        r = n_rows[l]
        if step[l] % every == 0 and r < rows.shape[1]:  # a sample of the state before the step
            record_sample(rows[l, r], step[l] * dt, y, aux, x, l)
            n_rows[l] = r + 1
        t = step[l] * dt  # from the lane's step count: the same whatever the chunking
        f = floor[l]
        if opts.locate:
            if _first_contact_change(y, y1, l, x, f, floors)[0] < 0:
                copy_lane(y, y1, l)
            else:
                _swap_lane(y, x, y1, l, solo, True)
                n_events[l] = _located(solo[0], solo[1], solo[2], solo[3], solo[4], t, dt, method, tab,
                                       f, floors, events[l], n_events[l])
                _swap_lane(y, x, y1, l, solo, False)
        else:
            copy_lane(y, y1, l)
            if contact_due(ankles, l, x, f, floors):  # (rare: the call and its view of events[l] are not)
                n_events[l] = update_contacts(y, l, t + dt, x, f, floors, events[l], n_events[l])
        step[l] += 1
        status[l] = check(y, l, fall[l], f, floors)
    return n


@njit(cache=True, error_model="numpy")
def new_solo():
    """A one-lane block (y, x, k, tmp, y1) for the located path."""
    return (np.zeros(NSTATE * W), np.zeros(NIN * W), np.zeros((4, (NSTATE + NAUX) * W)),
            np.zeros(NSTATE * W), np.zeros(NSTATE * W))


@njit(cache=True, error_model="numpy")
def run_block(b, opts, st, fl, rec, work):
    """Step block b until none of its lanes is live."""
    solo = new_solo()
    while step_block(b, opts, st, fl, rec, work, solo):
        pass


@njit(cache=True, error_model="numpy")
def simulate(opts, st, fl, rec, work):
    """Advance every lane to its end (or its fall, divergence or full event buffer), block
    after block on this thread."""
    for b in range(st.y.shape[0]):
        run_block(b, opts, st, fl, rec, work)


@njit(cache=True, error_model="numpy", parallel=True)
def simulate_threads(opts, st, fl, rec, work):
    """``simulate`` with the blocks spread over numba's threads (``numba.set_num_threads``)."""
    for b in prange(st.y.shape[0]):
        run_block(b, opts, st, fl, rec, work)


class Stepper:
    """What advances a batch's lanes in one kernel call (``walker.Batch(walkers, stepper)``):
    ``stepper(opts, st, fl, rec, work)`` must advance every lane to its end, fall, divergence
    or nearly full event buffer, as ``simulate`` does (the coupling layer's computes coupling
    inputs at every step, and can step a moving floor with the walkers). ``flush()`` is called
    whenever the batch copies its lanes and rows out (``Batch.sync``): a stepper that records
    rows of its own across calls (as many as the recorder's) hands them on there."""

    def __call__(self, opts: Options, st: State, fl: Floors, rec: Recorder, work: Work) -> None:
        raise NotImplementedError

    def flush(self) -> None:
        """Rows and state kept across calls copied out (nothing, for a stepper without any)."""


class Simulate(Stepper):
    """The engine's own stepper: the blocks one after the other (``simulate``) or on numba's
    threads (``simulate_threads``)."""

    def __init__(self, threads: bool):
        self.threads = bool(threads)

    def __call__(self, opts, st, fl, rec, work):
        (simulate_threads if self.threads else simulate)(opts, st, fl, rec, work)


def new_work(n_blocks: int) -> Work:
    """Scratch rows for n_blocks blocks."""
    return Work(np.zeros((n_blocks, 4, (NSTATE + NAUX) * W)), np.zeros((n_blocks, NSTATE * W)),
                np.zeros((n_blocks, NSTATE * W)))


def update_contacts_one(y, t, anchors, active, p, terrain) -> None:
    """``update_contacts`` for one walker given as vectors: y (NSTATE), anchors (4) and active
    (2, updated in place), packed parameters p, on a Terrain (the reference formulation's step)."""
    jitcache.refresh()
    code, tp, px, py = terrain.packed()
    tp4 = np.zeros(NTERRAIN_PARAM)
    tp4[:len(tp)] = tp
    floors = (np.array([code], dtype=np.int64), tp4, px, py, np.array([0, len(px)], dtype=np.int64))
    x = kernel.lane_inputs(p, np.zeros(NNEURON), np.zeros(10), anchors, active)
    update_contacts(kernel.lane_state(y), 0, t, x, 0, floors, np.zeros((0, NEVCOL)), 0)
    anchors[:] = x[IN_ANC * W:(IN_ANC + 4) * W:W]
    active[:] = x[IN_ACT * W:(IN_ACT + 2) * W:W]
