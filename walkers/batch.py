"""The batch engine: B walkers (lanes) advanced in lockstep by one compiled step, vectorised
across lanes and threaded across blocks of lanes.

Lanes are independent walkers, each with its own parameters, terrain, inputs, start, clock
and end: a fall or divergence ends a lane, not the batch. Data is laid out as structure of
arrays in blocks of ``LANES`` lanes (``layout``): row r of lane l of block b is
``A[b, r * LANES + l]``, so the loop over a block's lanes is one vectorised loop (on an AVX-512 machine
the right-hand side costs ~60 ns per lane in a block against ~160 ns alone). ``step`` is the
one step every caller takes:

1. the live lanes (``lanes.live``) and their inputs for the step: a new noise interval
   (``noise``), and, on a moving floor, its anchors (``floor_kernel``);
2. ``stages``: the Runge–Kutta stages of the integrator (``integrators``) over the live lanes
   of its blocks (no branches on a lane's values: selects; sin/cos from ``trig``), a moving
   floor's degrees of freedom stepped with them;
3. per lane: record a sample when due; then the step taken (``lanes.copy_live``) and its
   contact changes, from every lane's ankles at once (``lanes.ankle_rows``). With event
   location, the few lanes with a change take the located path instead: that lane alone is
   copied into a one-lane block and split at the contact by the Illinois method, with the very
   same stage code (so its numbers are those the lane would have had alone), then copied back
   (no location on a moving floor: contacts change at step ends);
4. per lane: the fall and divergence checks (a lane whose state sum, ``lanes.state_sums``, is
   not finite diverged).

The input stages are chosen at compile time: ``floor`` is None or a moving floor's arrays
(numba compiles each once); the coupling layer writes its inputs between steps. The step is a
pure function of the arrays it is given (state, lane inputs, floors, recorder, work rows):
another backend (e.g. a GPU) could take the same layout. ``simulate`` runs the blocks one after
the other; ``simulate_threads`` runs them on numba's thread pool (``prange`` over blocks; the
number of threads is ``numba.set_num_threads(n)`` or the environment variable
``NUMBA_NUM_THREADS``, see docs/performance.md). Blocks share nothing while they run, so
threads meet only when the call returns; ``simulate_floor`` steps all blocks and their moving
floor together.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit, prange

from . import floor_kernel, integrators, jitcache, kernel, lanes, layout, noise, terrain, trig
from .integrators import NSTAGE
from .layout import IN_ACT, IN_ANC, LANES, NAUX, NEVCOL, NIN, NNEURON, NSTATE, NTERRAIN_PARAM

jitcache.watch(__file__, kernel.__file__, lanes.__file__, floor_kernel.__file__, terrain.__file__, trig.__file__,
              layout.__file__, noise.__file__, integrators.__file__)

W = LANES
PADDING = -1  # status of the unused lanes of the last block
# LIT: a call from compiled code with a constant argument (stages(..., 0, ...)) or with a
# variable first set to one (n = 0) compiles the callee once more for that literal value;
# stages takes ~15 s CPU to compile, so its callers pass typed integers (np.int64): one compile.
# LINK: numba links a compiled callee's code into its caller and optimises and generates the
# machine code of all of it again: ~2-3 s for each function that calls step. So the chain from
# an entry point down to step is short (the entry calls step itself), and a function called from
# one place only (the located path, the coupled loop) is expanded there by numba
# (inline="always": typed once, at that place) rather than compiled, linked and generated twice.
# The step, its stages and the located path allocate nothing: compiled without reference
# counting (``kernel.lane_code``), their views of the batch's arrays cost nothing (with it,
# the atomic updates of every view were a fifth of a one-walker step).
lane_code = kernel.lane_code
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
# work: scratch rows per block: k (blocks, NSTAGE, (NSTATE + NAUX) * W) the stages' derivatives
#   and aux, tmp a stage's input state, y1 the step's result (blocks, NSTATE * W); nlive (blocks,)
#   1 + the last live lane of each block and live (blocks, W) which lanes take this step; solo_*
#   the located path's one-lane blocks, one per block (``solo_block``): their y, x, k, tmp, y1 as
#   in Blocks, nlive (blocks, 1) and live (blocks, 1, W). Allocated by ``new_work``, not in
#   compiled code (numba's array constructors took ~1.3 s of the first walk's compile); flat
#   fields, because numba's threads (prange) take no tuple nested in a tuple.
Work = namedtuple("Work", ["k", "tmp", "y1", "nlive", "live",
                           "solo_y", "solo_x", "solo_k", "solo_tmp", "solo_y1", "solo_nlive", "solo_live"])
# options shared by all lanes: step, the integrator (how its tableau is evaluated:
# integrators.GENERIC or a fused form, and the packed tableau (NTAB, NSTAGE)), event location,
# steps between samples.
Options = namedtuple("Options", ["dt", "method", "tableau", "locate", "record_every"])
# what ``stages`` steps: blocks of states y, inputs x, derivatives k, a stage's input tmp and the
# result y1 (the batch's own, or the one-lane block of the located path)
Blocks = namedtuple("Blocks", ["y", "x", "k", "tmp", "y1"])


# ---------------------------------------------------------------------------------------
# the stages


@lane_code
def stages(h, t, step0, opts, bl, b0, b1, nlive, live, s0, floor):
    """The Runge–Kutta step of size h (the integrator of ``opts``) of lanes 0..nlive[b]-1 of
    blocks b0..b1-1 of ``bl`` from y into y1, at time t (step0: its step, for the floor's record).
    k[b] (NSTAGE, (NSTATE + NAUX) * W) receives each stage's derivative rows, then its aux rows
    (stage 0's: the ground forces and torques at y); s0 = 1: stage 0 is already in k (same y
    and contacts). ``floor``: None, or a moving floor's ``floor_kernel.FloorArgs``, whose
    degrees of freedom are stepped by the same stages and whose anchors the lanes feel. The
    stage loop around the lane loop lets the compiler vectorise the latter (alone in a
    function it did not)."""
    method, tab = opts.method, opts.tableau
    if floor is None:  # the blocks are independent: block by block
        for b in range(b0, b1):
            n = nlive[b]
            if n == 0:
                continue
            y, x, k, tmp = bl.y[b], bl.x[b], bl.k[b], bl.tmp[b]
            for s in range(s0, NSTAGE):
                src = y
                if s > 0:
                    lanes.combine(n, lanes.stage_kind(method, s), h, y, k, tmp, tab)
                    src = tmp
                d = k[s]
                for l in range(n):
                    kernel.rhs_lane(src, x, d, l)
            lanes.combine(n, lanes.result_kind(method), h, y, k, bl.y1[b], tab)
        return
    for s in range(s0, NSTAGE):  # on a moving floor: stage by stage over all blocks and the floor
        floor_kernel.stage_begin(s, h, t, opts, floor)
        for b in range(b0, b1):
            n = nlive[b]
            if n == 0:
                continue
            y, x, k = bl.y[b], bl.x[b], bl.k[b]
            src = y
            if s > 0:
                src = bl.tmp[b]
                lanes.combine(n, lanes.stage_kind(method, s), h, y, k, src, tab)
            d = k[s]
            floor_kernel.stage_anchors(b, n, live, x, floor)
            for l in range(n):
                kernel.rhs_lane_moving(src, x, d, l)
            floor_kernel.stage_forces(b, n, live, s, x, d, floor)
        floor_kernel.stage_end(s, t, step0 % opts.record_every == 0, floor)
    for b in range(b0, b1):
        if nlive[b]:
            lanes.combine(nlive[b], lanes.result_kind(method), h, bl.y[b], bl.k[b], bl.y1[b], tab)


@njit(cache=True, error_model="numpy", _nrt=False, inline="always")
def _located(solo, t, opts, f, fl, events, n_ev):
    """Advance lane 0 of the one-lane block ``solo`` by dt, its y1 already holding its unsplit step,
    splitting the step where an ankle crosses the floor; returns the event count.

    The split point is found by the Illinois (regula falsi) method on the sub-step length, so
    that RK4 never steps across a contact change and event times are exact to ~1e-12 s. Inside
    a step the contact mode is fixed (see kernel.rhs_lanes), so the stride map is smooth: a
    period-1 walk at dt = 2.5e-4 repeats its stride period to 7e-7 s (5e-8 s at 1e-4); without
    location, to 5e-4 s (events snap to the grid).
    """
    bl, nlive, live = solo
    y, x, y1 = bl.y[0], bl.x[0], bl.y1[0]
    LANE0 = np.int64(0)  # lane 0 of block 0 of a block of one (not literals: see LIT)
    ONE = np.int64(1)
    dt = opts.dt
    remaining = dt
    tt = t
    fresh = True  # y1 holds the step of length `remaining` from y
    s0 = np.int64(0)  # 1: stage 0 at y (with the current contacts) is in k
    for _ in range(MAX_SPLITS):
        if not fresh:
            stages(remaining, t, LANE0, opts, bl, LANE0, ONE, nlive, live, s0, None)
            s0 = 1
        fresh = False
        which, frac = lanes.first_contact_change(y, y1, LANE0, x, f, fl)
        if which < 0:
            lanes.copy_lane(y, y1, LANE0)
            return n_ev
        if frac == 0.0:
            h = 0.0  # already across at the start (a contact due now)
        else:
            g_a = lanes.gap(y, LANE0, which, x, f, fl)
            g_b = lanes.gap(y1, LANE0, which, x, f, fl)
            far = 1.0 if g_b > 0.0 else -1.0  # sign of the function past the surface
            ha, hb = 0.0, remaining
            for _it in range(60):
                h = hb - g_b * (hb - ha) / (g_b - g_a) if g_b != g_a else 0.5 * (ha + hb)
                if not (ha < h < hb or hb < h < ha):  # (not min/max: a compile of their own each)
                    h = 0.5 * (ha + hb)
                stages(h, t, LANE0, opts, bl, LANE0, ONE, nlive, live, s0, None)
                s0 = 1
                g_h = lanes.gap(y1, LANE0, which, x, f, fl)
                if g_h * g_b < 0.0:
                    ha, g_a = hb, g_b
                else:
                    g_a *= 0.5  # Illinois: the end kept twice has its value halved
                hb, g_b = h, g_h
                if abs(hb - ha) < 1e-12 or (abs(g_b) < 1e-12 and g_b * far >= 0.0):
                    break
            h = hb if g_b * far >= 0.0 else ha  # the bracket end past the surface
            stages(h, t, LANE0, opts, bl, LANE0, ONE, nlive, live, s0, None)
            lanes.copy_lane(y, y1, LANE0)
        tt += h
        remaining -= h
        n_ev = lanes.toggle(y, LANE0, which, tt, x, f, fl, events, n_ev)
        s0 = 0  # a new state or new contacts
        if remaining <= 1e-9 * dt:
            return n_ev
    stages(remaining, t, LANE0, opts, bl, LANE0, ONE, nlive, live, s0, None)
    lanes.copy_lane(y, y1, LANE0)
    return lanes.update_contacts(y, LANE0, tt + remaining, x, f, fl, events, n_ev)


# ---------------------------------------------------------------------------------------
# the step


@lane_code
def step(opts, st, fl, rec, work, b0, b1, floor):
    """One step of every live lane (``lanes.live``) of blocks b0..b1-1, with ``floor`` (None,
    or a moving floor's ``floor_kernel.FloorArgs``: then b0..b1-1 are every block on it, and
    they share one clock). Returns the number of live lanes (0: none)."""
    ev_cap = rec.events.shape[2] - EVENT_MARGIN
    nlive, live = work.nlive, work.live
    count = 0
    step0 = np.int64(-1)
    status, clock, end, n_events = st.status, st.step, st.end, rec.n_events
    TO_SOLO = np.bool_(True)  # (not the literal True: see LIT)
    for b in range(b0, b1):
        nlive[b] = 0
        for l in range(W):
            live[b, l] = lanes.live(status, clock, end, n_events, b, l, ev_cap)
            if live[b, l]:
                nlive[b] = l + 1
                count += 1
                if step0 < 0:
                    step0 = clock[b, l]
                noise.advance_due(st.x[b], l, clock[b, l])  # a new noise interval begins now (walkers.noise)
    if count == 0:
        return 0
    dt, every = opts.dt, opts.record_every
    t = step0 * dt
    if floor is not None:
        floor_kernel.step_begin(st, fl, b0, b1, nlive, live, floor)
    stages(dt, t, step0, opts, Blocks(st.y, st.x, work.k, work.tmp, work.y1), b0, b1, nlive, live,
           np.int64(0), floor)
    if floor is not None:
        floor_kernel.step_end(t, dt, opts, floor)
    floors = (fl.code, fl.tp, fl.px, fl.py, fl.offset)  # (unpacked once: see lanes.floor_at)
    n_rows, events, rows = rec.n_rows, rec.events, rec.rows
    for b in range(b0, b1):
        n = nlive[b]
        if n == 0:
            continue
        y, x, y1, aux, lv = st.y[b], st.x[b], work.y1[b], work.k[b, 0], live[b]
        for l in range(n):  # a sample of the state before the step, when due
            r = n_rows[b, l]
            if lv[l] and clock[b, l] % every == 0 and r < rows.shape[2]:
                lanes.record_sample(rows[b, l, r], clock[b, l] * dt, y, aux, x, l)
                n_rows[b, l] = r + 1
        # the step taken and its contact changes (copy_live, ankle_rows and state_sums are loops
        # over rows and lanes, vectorised; the loops over lanes here only test and branch)
        scratch = work.tmp[b]  # (free once the step is taken: the ankles, then the state sums)
        ankles = scratch
        if floor is None and opts.locate:
            solo = solo_block(work, b)
            for l in range(n):
                if not lv[l]:
                    continue
                f = fl.index[b, l]
                if lanes.first_contact_change(y, y1, l, x, f, floors)[0] < 0:
                    lanes.copy_lane(y, y1, l)
                else:
                    lanes.swap_lane(y, x, y1, l, solo[0], TO_SOLO)
                    n_events[b, l] = _located(solo, clock[b, l] * dt, opts, f, floors, events[b, l], n_events[b, l])
                    lanes.swap_lane(y, x, y1, l, solo[0], not TO_SOLO)
        else:
            lanes.copy_live(n, lv, y, y1)
            if floor is None:
                lanes.ankle_rows(n, y, x, ankles)
            for l in range(n):
                if not lv[l]:
                    continue
                tl1 = clock[b, l] * dt + dt  # the step's end, from the lane's step count
                f = fl.index[b, l]
                if floor is not None:
                    n_events[b, l] = floor_kernel.contacts(y, l, tl1, x, f, floors, floor, events[b, l], n_events[b, l])
                elif lanes.contact_due(ankles, l, x, f, floors):  # (rare: the call and its view of events are not)
                    n_events[b, l] = lanes.update_contacts(y, l, tl1, x, f, floors, events[b, l], n_events[b, l])
        # the checks: a lane whose state sum is not finite diverged
        totals = scratch[4 * W:5 * W]  # (past the ankles' four rows)
        lanes.state_sums(n, y, totals)
        for l in range(n):
            if not lv[l]:
                continue
            clock[b, l] += 1
            f = fl.index[b, l]
            if floor is None:
                status[b, l] = lanes.check(totals[l], y, l, st.fall[b, l], f, floors)
            else:
                status[b, l] = floor_kernel.check(totals[l], y, l, st.fall[b, l], f, floors, floor)
    return count


@kernel.lane_expand
def solo_block(work, b):
    """Block b's one-lane block for the located path (``Work``'s solo_* rows): (Blocks of one
    block, its nlive, its live mask), views."""
    return (Blocks(work.solo_y[b:b + 1], work.solo_x[b:b + 1], work.solo_k[b:b + 1], work.solo_tmp[b:b + 1],
                   work.solo_y1[b:b + 1]), work.solo_nlive[b], work.solo_live[b])


# simulate and simulate_threads call step themselves (see LINK: a run_block between them cost
# 2.7 s more of the first walk's compile).
@njit(cache=True, error_model="numpy")
def simulate(opts, st, fl, rec, work):
    """Advance every lane to its end (or its fall, divergence or full event buffer), block
    after block on this thread."""
    for b in range(st.y.shape[0]):
        while step(opts, st, fl, rec, work, b, b + 1, None):
            pass


@njit(cache=True, error_model="numpy", parallel=True)
def simulate_threads(opts, st, fl, rec, work):
    """``simulate`` with the blocks spread over numba's threads (``numba.set_num_threads``)."""
    for b in prange(st.y.shape[0]):
        while step(opts, st, fl, rec, work, b, b + 1, None):
            pass


@njit(cache=True, error_model="numpy")
def simulate_floor(opts, st, fl, rec, work, floor):
    """``simulate`` of every block on one moving floor (``floor_kernel.FloorArgs``), stepped
    together: the lanes share the floor's clock."""
    b1 = st.y.shape[0]
    b0 = b1 - b1  # (not the literal 0: see LIT)
    while step(opts, st, fl, rec, work, b0, b1, floor):
        pass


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
    def rows(*shape, dtype=np.float64):
        return np.zeros((n_blocks, *shape), dtype=dtype)

    solo_live = rows(1, W, dtype=np.bool_)
    solo_live[:, 0, 0] = True  # (lane 0 of each one-lane block: the lane being located)
    return Work(k=rows(NSTAGE, (NSTATE + NAUX) * W), tmp=rows(NSTATE * W), y1=rows(NSTATE * W),
                nlive=rows(dtype=np.int64), live=rows(W, dtype=np.bool_),
                solo_y=rows(NSTATE * W), solo_x=rows(NIN * W), solo_k=rows(NSTAGE, (NSTATE + NAUX) * W),
                solo_tmp=rows(NSTATE * W), solo_y1=rows(NSTATE * W), solo_nlive=np.ones((n_blocks, 1), dtype=np.int64),
                solo_live=solo_live)


def update_contacts_one(y, t, anchors, active, p, terrain) -> None:
    """``update_contacts`` for one walker given as vectors: y (NSTATE), anchors (4) and active
    (2, updated in place), packed parameters p, on a Terrain (the reference formulation's step)."""
    jitcache.refresh()
    code, tp, px, py = terrain.packed()
    tp4 = np.zeros(NTERRAIN_PARAM)
    tp4[:len(tp)] = tp
    floors = (np.array([code], dtype=np.int64), tp4, px, py, np.array([0, len(px)], dtype=np.int64))
    x = kernel.lane_inputs(p, np.zeros(NNEURON), np.zeros(10), anchors, active)
    lanes.update_contacts(kernel.lane_state(y), 0, t, x, 0, floors, np.zeros((0, NEVCOL)), 0)
    anchors[:] = x[IN_ANC * W:(IN_ANC + 4) * W:W]
    active[:] = x[IN_ACT * W:(IN_ACT + 2) * W:W]
