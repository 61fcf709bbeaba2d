"""The fast compiled kernel: reduced-coordinate dynamics of body + CPG, RK4 stepping,
contact events and recording, for one or many walkers at once.

State of one walker, a float64 vector of length ``NSTATE`` = 36:
  [0:6]   q  = hip x, hip y, right thigh x5, left thigh x8, right shank x11, left shank x14
  [6:12]  q' (their rates)
  [12:24] neural u1..u12,  [24:36] neural v1..v12
The 14 paper coordinates are functions of q (see ``kinematics``), so the joint constraints
hold exactly and there is no drift to stabilise. ``tests/test_physics.py`` checks that the
accelerations equal those of the paper's Newton–Euler elimination (``reference.py``).

Parameters come packed in a flat array (``pack_params``) so that the kernel is one small
set of pure functions over arrays.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

from . import terrain
from .jitcache import drop_stale
from .params import KNEE_STOP_READINGS, HIP_VISCOSITY_FORMS, WalkerParams
from .terrain import terrain_height

drop_stale(__file__, terrain.__file__)

NSTATE = 36
NAUX = 10  # ground forces Fg1..Fg4, then torques Tr1..Tr6
NEVCOL = 5 + NSTATE  # time, foot (0 right, 1 left), kind (1 touchdown, 0 lift-off), anchor x, anchor y, state
NRECCOL = 1 + NSTATE + NAUX + 12  # time, state, aux, tonic drive

# status codes returned by the kernel
RUNNING, FELL, DIVERGED = 0, 1, 2
RK4, GILL = 0, 1

# packed parameter layout
(P_M, P_m1, P_l1, P_I1, P_m2, P_l2, P_I2, P_g, P_b1, P_b2, P_bk, P_kk, P_kg, P_bg,
 P_pfh, P_peh, P_pfk, P_pek, P_pfa, P_pea, P_beta) = range(21)
P_A = 21  # a1..a8 at 21..28
P_KNEE = 29  # 0 = reading (b), 1 = (a), 2 = printed
P_HIPV = 30  # 0 = angle-dependent, 1 = linear, 2 = off
P_TAU = 31  # tau_1..tau_12
P_TAUP = 43  # tau'_1..tau'_12
P_W_FE, P_W_RL, P_W_HKA = 55, 56, 57  # the three weights (docs/model.md, Neural rhythm generator)
NPARAM = 58

HALF_PI = 0.5 * math.pi


def weight_matrix(p: WalkerParams) -> np.ndarray:
    """w[i, j], the weight from neuron j to neuron i (0-based), as listed in docs/model.md (Neural rhythm generator).
    (The kernel applies the same sparse structure written out; a test checks they agree.)"""
    n = p.neural
    w = np.zeros((12, 12))
    for a in range(0, 12, 2):  # flexor-extensor pairs (1,2), (3,4), ... (11,12)
        w[a, a + 1] = w[a + 1, a] = n.w_fe
    w[0, 2] = w[2, 0] = w[1, 3] = w[3, 1] = n.w_rl
    for ext, hips in ((5, (0, 1)), (7, (2, 3)), (9, (0, 1)), (11, (2, 3))):
        for h in hips:  # hip neurons -> knee and ankle extensors of the same leg
            w[ext, h] = n.w_hka
    return w


@functools.lru_cache(maxsize=1024)
def pack_params(p: WalkerParams) -> np.ndarray:
    """Flatten a WalkerParams into the kernel's parameter vector (cached; read-only)."""
    b, j, gr, t, n, f = p.body, p.joints, p.ground, p.torques, p.neural, p.feedback
    out = np.zeros(NPARAM)
    out[:21] = (b.M, b.m1, b.l1, b.I1, b.m2, b.l2, b.I2, b.g, j.b1, j.b2, j.bk, j.kk, gr.kg, gr.bg,
                t.pfh, t.peh, t.pfk, t.pek, t.pfa, t.pea, n.beta)
    out[P_A:P_A + 8] = (f.a1, f.a2, f.a3, f.a4, f.a5, f.a6, f.a7, f.a8)
    out[P_KNEE] = KNEE_STOP_READINGS.index(j.knee_stop)
    out[P_HIPV] = HIP_VISCOSITY_FORMS.index(j.hip_viscosity)
    out[P_TAU:P_TAU + 4] = n.tau_hip
    out[P_TAU + 4:P_TAU + 12] = n.tau_knee_ankle
    out[P_TAUP:P_TAUP + 4] = n.tau_prime_hip
    out[P_TAUP + 4:P_TAUP + 12] = n.tau_prime_knee_ankle
    out[P_W_FE], out[P_W_RL], out[P_W_HKA] = n.w_fe, n.w_rl, n.w_hka
    out.flags.writeable = False
    return out


# ---------------------------------------------------------------------------------------
# mechanics


@njit(cache=True, error_model="numpy", inline="always")
def _passive(t, s, td, sd, p):
    """Hip viscosity and knee stop torques of one leg (docs/model.md, Passive joints)."""
    hv = p[P_HIPV]
    if hv == 0.0:
        hip = p[P_b1] * abs(t - HALF_PI) * td
    elif hv == 1.0:
        hip = p[P_b1] * td
    else:
        hip = 0.0
    q = t - s
    qd = td - sd
    fq = q if q > 0.0 else 0.0
    hq = 1.0 if q > 0.0 else 0.0
    reading = p[P_KNEE]
    if reading == 0.0:
        knee = (p[P_b2] + p[P_bk] * fq) * qd + p[P_kk] * fq
    elif reading == 1.0:
        knee = (p[P_b2] + p[P_bk] * hq) * qd + p[P_kk] * fq
    else:
        knee = (p[P_b2] + p[P_bk] * fq) * qd + p[P_kk] * hq
    return hip, knee


@njit(cache=True, error_model="numpy", inline="always")
def _leg(ct, st, cs, ss, td, sd, tau_t, tau_s, fgx, fgy, etx, ety, esx, esy, p):
    """One leg's blocks of the reduced mass matrix and generalized forces.

    Returns the inverse of the leg's 2x2 angle block (a11, a12, a22), its coupling block B
    to (hip x, hip y) (bxt, bxs, byt, bys), the angle forces (ft, fs) and the leg's force on
    the hip coordinates (fx, fy). Velocity-product (centripetal) terms are moved to the force
    side: f = J^T (F - m J' q').
    """
    m1, l1, I1, m2, l2, I2, g = p[P_m1], p[P_l1], p[P_I1], p[P_m2], p[P_l2], p[P_I2], p[P_g]
    h1, h2 = 0.5 * l1, 0.5 * l2
    td2, sd2 = td * td, sd * sd
    # effective forces on thigh and shank centres of mass
    gtx = etx + m1 * h1 * ct * td2
    gty = ety - m1 * g - m1 * h1 * st * td2
    gsx = esx + m2 * (l1 * ct * td2 + h2 * cs * sd2)
    gsy = esy - m2 * g - m2 * (l1 * st * td2 + h2 * ss * sd2)
    fx = gtx + gsx + fgx
    fy = gty + gsy + fgy
    ft = -h1 * (st * gtx + ct * gty) - l1 * (st * (gsx + fgx) + ct * (gsy + fgy)) + tau_t
    fs = -h2 * (ss * gsx + cs * gsy) - l2 * (ss * fgx + cs * fgy) + tau_s
    mtt = m1 * h1 * h1 + I1 + m2 * l1 * l1
    mss = m2 * h2 * h2 + I2
    mts = m2 * l1 * h2 * (ct * cs + st * ss)
    inv_det = 1.0 / (mtt * mss - mts * mts)
    c1 = m1 * h1 + m2 * l1
    c2 = m2 * h2
    return (mss * inv_det, -mts * inv_det, mtt * inv_det,
            -c1 * st, -c2 * ss, -c1 * ct, -c2 * cs, ft, fs, fx, fy)


@njit(cache=True, error_model="numpy")
def body_accelerations(y, aux, ext, p):
    """Generalized accelerations q'' (6-tuple) of the body.

    y: state (only q, q' are read); aux: Fg1..Fg4 then Tr1..Tr6; ext: external forces on the
    centres of mass, (fx, fy) for trunk, right thigh, left thigh, right shank, left shank.
    """
    return _body_accelerations(y, math.cos(y[2]), math.sin(y[2]), math.cos(y[3]), math.sin(y[3]),
                               math.cos(y[4]), math.sin(y[4]), math.cos(y[5]), math.sin(y[5]), aux, ext, p)


@njit(cache=True, error_model="numpy", inline="always")
def _body_accelerations(y, ctR, stR, ctL, stL, csR, ssR, csL, ssL, aux, ext, p):
    """body_accelerations with the angles' cosines and sines given. The 6x6 mass matrix is
    solved by eliminating each leg's 2x2 angle block (Schur complement onto the hip
    coordinates), which is exact and allocation-free."""
    tR, tL, sR, sL = y[2], y[3], y[4], y[5]
    tRd, tLd, sRd, sLd = y[8], y[9], y[10], y[11]
    hipR, kneeR = _passive(tR, sR, tRd, sRd, p)
    hipL, kneeL = _passive(tL, sL, tLd, sLd, p)
    tr1, tr2, tr3, tr4, tr5, tr6 = aux[4], aux[5], aux[6], aux[7], aux[8], aux[9]
    R = _leg(ctR, stR, csR, ssR, tRd, sRd, -hipR - kneeR + tr1 + tr3, kneeR - tr3 - tr5,
             aux[0], aux[1], ext[2], ext[3], ext[6], ext[7], p)
    L = _leg(ctL, stL, csL, ssL, tLd, sLd, -hipL - kneeL + tr2 + tr4, kneeL - tr4 - tr6,
             aux[2], aux[3], ext[4], ext[5], ext[8], ext[9], p)
    mtot = p[P_M] + 2.0 * (p[P_m1] + p[P_m2])
    s11 = mtot
    s12 = 0.0
    s22 = mtot
    r1 = ext[0] + R[9] + L[9]
    r2 = ext[1] - p[P_M] * p[P_g] + R[10] + L[10]
    for leg in (R, L):
        a11, a12, a22, bxt, bxs, byt, bys, ft, fs = leg[0], leg[1], leg[2], leg[3], leg[4], leg[5], leg[6], leg[7], leg[8]
        # K = B A^-1
        kxt = bxt * a11 + bxs * a12
        kxs = bxt * a12 + bxs * a22
        kyt = byt * a11 + bys * a12
        kys = byt * a12 + bys * a22
        s11 -= kxt * bxt + kxs * bxs
        s12 -= kxt * byt + kxs * bys
        s22 -= kyt * byt + kys * bys
        r1 -= kxt * ft + kxs * fs
        r2 -= kyt * ft + kys * fs
    inv = 1.0 / (s11 * s22 - s12 * s12)
    xdd = (s22 * r1 - s12 * r2) * inv
    ydd = (s11 * r2 - s12 * r1) * inv
    tRdd, sRdd = _leg_angles(R, xdd, ydd)
    tLdd, sLdd = _leg_angles(L, xdd, ydd)
    return xdd, ydd, tRdd, tLdd, sRdd, sLdd


@njit(cache=True, error_model="numpy", inline="always")
def _leg_angles(leg, xdd, ydd):
    """Back-substitution: a leg's angle accelerations given the hip acceleration."""
    gt = leg[7] - leg[3] * xdd - leg[5] * ydd
    gs = leg[8] - leg[4] * xdd - leg[6] * ydd
    return leg[0] * gt + leg[1] * gs, leg[1] * gt + leg[2] * gs


@njit(cache=True, error_model="numpy", inline="always")
def ankle(y, foot, p):
    """Ankle position and velocity (x, y, x', y') of foot 0 (right) or 1 (left)."""
    l1, l2 = p[P_l1], p[P_l2]
    t, s, td, sd = y[2 + foot], y[4 + foot], y[8 + foot], y[10 + foot]
    ct, st, cs, ss = math.cos(t), math.sin(t), math.cos(s), math.sin(s)
    return (y[0] + l1 * ct + l2 * cs, y[1] - l1 * st - l2 * ss,
            y[6] - l1 * st * td - l2 * ss * sd, y[7] - l1 * ct * td - l2 * cs * sd)


_STILL = np.zeros(4)  # anchor velocities of a static floor


@njit(cache=True, error_model="numpy")
def rhs(y, p, drive, ext, anc, active, tcode, tp, px, py, dy, aux):
    """dy/dt of one walker; also writes ground forces and torques into aux (NAUX)."""
    _rhs(y, p, drive, ext, anc, _STILL, active, dy, aux, False)


@njit(cache=True, error_model="numpy")
def rhs_moving(y, p, drive, ext, anc, anc_rate, active, dy, aux):
    """``rhs`` with contact anchors moving at anc_rate (4,: right x', y', left x', y'), as on a
    moving floor (``floor_kernel``): the ground damping acts on the ankle's velocity relative
    to its anchor, with the same one-sided rule."""
    _rhs(y, p, drive, ext, anc, anc_rate, active, dy, aux, True)


@njit(cache=True, error_model="numpy", inline="always")
def _rhs(y, p, drive, ext, anc, anc_rate, active, dy, aux, moving):
    """The right-hand side, written once for a still and a moving floor (``moving`` is a
    constant at each call, so the still floor's code has no anchor-rate terms)."""
    l1, l2, kg, bg = p[P_l1], p[P_l2], p[P_kg], p[P_bg]
    ctR, stR, ctL, stL = math.cos(y[2]), math.sin(y[2]), math.cos(y[3]), math.sin(y[3])
    csR, ssR, csL, ssL = math.cos(y[4]), math.sin(y[4]), math.cos(y[5]), math.sin(y[5])
    # ground reaction on each ankle (docs/model.md, Ground). Contact is a discrete mode: the force and
    # the CPG gates gR, gL follow the foot's flag, which changes only between steps (or at a
    # located event), never inside one. (Testing the gap at every RK stage instead made the
    # stage that ends a located lift-off sub-step feel the ground or not by rounding: the
    # stride map then jumped by ~1e-3 at random.)
    for foot in range(2):
        fx = 0.0
        fy = 0.0
        if active[foot]:
            if foot == 0:
                ct, st, cs, ss, td, sd = ctR, stR, csR, ssR, y[8], y[10]
            else:
                ct, st, cs, ss, td, sd = ctL, stL, csL, ssL, y[9], y[11]
            xa = y[0] + l1 * ct + l2 * cs
            ya = y[1] - l1 * st - l2 * ss
            vxa = y[6] - l1 * st * td - l2 * ss * sd
            vya = y[7] - l1 * ct * td - l2 * cs * sd
            if moving:
                vxa -= anc_rate[2 * foot]
                vya -= anc_rate[2 * foot + 1]
            fx = -kg * (xa - anc[2 * foot]) - bg * vxa
            fy = -kg * (ya - anc[2 * foot + 1]) + (bg * -vya if vya < 0.0 else 0.0)
        aux[2 * foot] = fx
        aux[2 * foot + 1] = fy
    gR = 1.0 if active[0] else 0.0
    gL = 1.0 if active[1] else 0.0
    # neuron outputs y_i = f(u_i), kept in dy's v-slots until the v-derivatives overwrite them
    yo = dy[24:36]
    for i in range(12):
        ui = y[12 + i]
        yo[i] = ui if ui > 0.0 else 0.0
    # joint torques (docs/model.md, Joint torques)
    aux[4] = p[P_peh] * yo[1] - p[P_pfh] * yo[0]
    aux[5] = p[P_peh] * yo[3] - p[P_pfh] * yo[2]
    aux[6] = p[P_pek] * yo[5] - p[P_pfk] * yo[4]
    aux[7] = p[P_pek] * yo[7] - p[P_pfk] * yo[6]
    aux[8] = (p[P_pea] * yo[9] - p[P_pfa] * yo[8]) * gR
    aux[9] = (p[P_pea] * yo[11] - p[P_pfa] * yo[10]) * gL
    # sensory feedback (docs/model.md, Sensory feedback), one value per flexor; the extensor gets its negative
    a1, a2, a3, a4, a5, a6, a7, a8 = (p[P_A], p[P_A + 1], p[P_A + 2], p[P_A + 3],
                                      p[P_A + 4], p[P_A + 5], p[P_A + 6], p[P_A + 7])
    dtR, dtL, dsR, dsL = y[2] - HALF_PI, y[3] - HALF_PI, y[4] - HALF_PI, y[5] - HALF_PI
    feed0 = a1 * dtR - a2 * dtL + a3 * dsR * gR + a4 * gL
    feed2 = a1 * dtL - a2 * dtR + a3 * dsL * gL + a4 * gR
    feed4 = -a5 * dsL * gL
    feed6 = -a5 * dsR * gR
    feed8 = -a6 * dsR * gR - a7 * dsL * gL - a8 * y[10] * gR
    feed10 = -a6 * dsL * gL - a7 * dsR * gR - a8 * y[11] * gL
    # synaptic input sum_j w_ij y_j with the weights of docs/model.md (Neural rhythm generator)
    w_fe, w_rl, w_hka = p[P_W_FE], p[P_W_RL], p[P_W_HKA]
    hip_r = w_hka * (yo[0] + yo[1])  # right hip neurons -> right knee/ankle extensors
    hip_l = w_hka * (yo[2] + yo[3])
    syn0 = w_fe * yo[1] + w_rl * yo[2]
    syn1 = w_fe * yo[0] + w_rl * yo[3]
    syn2 = w_fe * yo[3] + w_rl * yo[0]
    syn3 = w_fe * yo[2] + w_rl * yo[1]
    beta = p[P_beta]
    for i in range(12):
        pair = i >> 1
        if pair == 0:
            fb = feed0
        elif pair == 1:
            fb = feed2
        elif pair == 2:
            fb = feed4
        elif pair == 3:
            fb = feed6
        elif pair == 4:
            fb = feed8
        else:
            fb = feed10
        if i & 1:
            fb = -fb
        if i == 0:
            syn = syn0
        elif i == 1:
            syn = syn1
        elif i == 2:
            syn = syn2
        elif i == 3:
            syn = syn3
        else:
            syn = w_fe * yo[i ^ 1]  # the pair partner
            if i == 5 or i == 9:
                syn += hip_r
            elif i == 7 or i == 11:
                syn += hip_l
        dy[12 + i] = (-y[12 + i] + syn - beta * y[24 + i] + drive[i] + fb) / p[P_TAU + i]
    for i in range(12):
        dy[24 + i] = (-y[24 + i] + yo[i]) / p[P_TAUP + i]
    # body
    a = _body_accelerations(y, ctR, stR, ctL, stL, csR, ssR, csL, ssL, aux, ext, p)
    for i in range(6):
        dy[i] = y[6 + i]
        dy[6 + i] = a[i]


# (Tried: inlining rhs into the stages makes one walker ~15% faster but the coupled loop ~30%
# slower and the cold compile 2.5x longer; kept as calls.)
@njit(cache=True, error_model="numpy")
def step(y, h, method, p, drive, ext, anc, active, tcode, tp, px, py, out, k, tmp, aux):
    """One Runge–Kutta step of size h from y into out. k: (4, NSTATE) scratch, tmp: NSTATE."""
    n = y.shape[0]
    rhs(y, p, drive, ext, anc, active, tcode, tp, px, py, k[0], aux)
    if method == RK4:
        for i in range(n):
            tmp[i] = y[i] + 0.5 * h * k[0, i]
        rhs(tmp, p, drive, ext, anc, active, tcode, tp, px, py, k[1], aux)
        for i in range(n):
            tmp[i] = y[i] + 0.5 * h * k[1, i]
        rhs(tmp, p, drive, ext, anc, active, tcode, tp, px, py, k[2], aux)
        for i in range(n):
            tmp[i] = y[i] + h * k[2, i]
        rhs(tmp, p, drive, ext, anc, active, tcode, tp, px, py, k[3], aux)
        for i in range(n):
            out[i] = y[i] + h * (k[0, i] + 2.0 * (k[1, i] + k[2, i]) + k[3, i]) / 6.0
    else:  # Runge–Kutta–Gill
        r = 1.0 / math.sqrt(2.0)
        for i in range(n):
            tmp[i] = y[i] + 0.5 * h * k[0, i]
        rhs(tmp, p, drive, ext, anc, active, tcode, tp, px, py, k[1], aux)
        for i in range(n):
            tmp[i] = y[i] + h * ((r - 0.5) * k[0, i] + (1.0 - r) * k[1, i])
        rhs(tmp, p, drive, ext, anc, active, tcode, tp, px, py, k[2], aux)
        for i in range(n):
            tmp[i] = y[i] + h * (-r * k[1, i] + (1.0 + r) * k[2, i])
        rhs(tmp, p, drive, ext, anc, active, tcode, tp, px, py, k[3], aux)
        for i in range(n):
            out[i] = y[i] + h * (k[0, i] + 2.0 * (1.0 - r) * k[1, i] + 2.0 * (1.0 + r) * k[2, i] + k[3, i]) / 6.0


# ---------------------------------------------------------------------------------------
# contact events


@njit(cache=True, error_model="numpy", inline="always")
def _gap(y, foot, p, tcode, tp, px, py):
    """Ankle height above the floor (negative: below) and the ankle x."""
    xa, ya, _, _ = ankle(y, foot, p)
    return ya - terrain_height(xa, tcode, tp, px, py), xa


@njit(cache=True, error_model="numpy")
def _contact_changed(g, active_foot):
    return (active_foot == 0 and g < 0.0) or (active_foot == 1 and g > 0.0)


@njit(cache=True, error_model="numpy")
def _first_contact_change(y0, y1, active, p, tcode, tp, px, py):
    """The foot whose contact changes first between y0 and y1 (-1 if none) and the fraction
    of the step at which it does (linear interpolation of the gap; 0 if already due)."""
    best = -1
    best_frac = 2.0
    for foot in range(2):
        g1, _ = _gap(y1, foot, p, tcode, tp, px, py)
        if _contact_changed(g1, active[foot]):
            g0, _ = _gap(y0, foot, p, tcode, tp, px, py)
            frac = g0 / (g0 - g1) if g0 * g1 < 0.0 else 0.0
            if frac < best_frac:
                best_frac = frac
                best = foot
    return best, best_frac


@njit(cache=True, error_model="numpy")
def _toggle(y, foot, t, anc, active, p, tcode, tp, px, py, events, n_ev):
    """Set or clear a foot's anchor and log the event. Returns the new event count."""
    xa, ya, _, _ = ankle(y, foot, p)
    if active[foot] == 0:
        active[foot] = 1
        anc[2 * foot] = xa
        anc[2 * foot + 1] = terrain_height(xa, tcode, tp, px, py)
        kind = 1.0
    else:
        active[foot] = 0
        kind = 0.0
    if n_ev < events.shape[0]:
        row = events[n_ev]
        row[0] = t
        row[1] = foot
        row[2] = kind
        row[3] = anc[2 * foot] if kind == 1.0 else xa
        row[4] = anc[2 * foot + 1] if kind == 1.0 else ya
        for i in range(NSTATE):
            row[5 + i] = y[i]
    return n_ev + 1


@njit(cache=True, error_model="numpy")
def update_contacts(y, t, anc, active, p, tcode, tp, px, py, events, n_ev):
    """At a step boundary: set the anchor of every foot that went below the floor, clear it for
    every foot that rose above. Returns the new event count."""
    for foot in range(2):
        g, _ = _gap(y, foot, p, tcode, tp, px, py)
        if _contact_changed(g, active[foot]):
            n_ev = _toggle(y, foot, t, anc, active, p, tcode, tp, px, py, events, n_ev)
    return n_ev


MAX_SPLITS = 8  # sub-steps per step at most; past that the step finishes unsplit


@njit(cache=True, error_model="numpy")
def advance(y, t, dt, method, locate, p, drive, ext, anc, active, tcode, tp, px, py,
            events, n_ev, k, tmp, y1, aux):
    """Advance one walker by dt in place, handling contact changes; returns the event count.

    Without ``locate`` a contact change found at the end of the step takes effect there
    (event times are multiples of dt). With ``locate`` the step is split where an ankle
    crosses the floor, found by the Illinois (regula falsi) method on the sub-step length, so
    that RK4 never steps across a contact change and event times are exact to ~1e-12 s.
    Inside a step the contact mode is fixed (see rhs), so the stride map is smooth: a period-1
    walk at dt = 2.5e-4 repeats its stride period to 7e-7 s (5e-8 s at 1e-4); without
    location, to 5e-4 s (events snap to the grid).
    """
    remaining = dt
    tt = t
    if locate:
        for _ in range(MAX_SPLITS):
            step(y, remaining, method, p, drive, ext, anc, active, tcode, tp, px, py, y1, k, tmp, aux)
            which, frac = _first_contact_change(y, y1, active, p, tcode, tp, px, py)
            if which < 0:
                for i in range(NSTATE):
                    y[i] = y1[i]
                return n_ev
            if frac == 0.0:
                h = 0.0  # already across at the start (a contact due now)
            else:
                g_a, _ = _gap(y, which, p, tcode, tp, px, py)
                g_b, _ = _gap(y1, which, p, tcode, tp, px, py)
                far = 1.0 if g_b > 0.0 else -1.0  # sign of the function past the surface
                ha, hb = 0.0, remaining
                for _it in range(60):
                    h = hb - g_b * (hb - ha) / (g_b - g_a) if g_b != g_a else 0.5 * (ha + hb)
                    if not (min(ha, hb) < h < max(ha, hb)):
                        h = 0.5 * (ha + hb)
                    step(y, h, method, p, drive, ext, anc, active, tcode, tp, px, py, y1, k, tmp, aux)
                    g_h, _ = _gap(y1, which, p, tcode, tp, px, py)
                    if g_h * g_b < 0.0:
                        ha, g_a = hb, g_b
                    else:
                        g_a *= 0.5  # Illinois: the end kept twice has its value halved
                    hb, g_b = h, g_h
                    if abs(hb - ha) < 1e-12 or (abs(g_b) < 1e-12 and g_b * far >= 0.0):
                        break
                h = hb if g_b * far >= 0.0 else ha  # the bracket end past the surface
                step(y, h, method, p, drive, ext, anc, active, tcode, tp, px, py, y1, k, tmp, aux)
                for i in range(NSTATE):
                    y[i] = y1[i]
            tt += h
            remaining -= h
            n_ev = _toggle(y, which, tt, anc, active, p, tcode, tp, px, py, events, n_ev)
            if remaining <= 1e-9 * dt:
                return n_ev
    step(y, remaining, method, p, drive, ext, anc, active, tcode, tp, px, py, y1, k, tmp, aux)
    for i in range(NSTATE):
        y[i] = y1[i]
    return update_contacts(y, tt + remaining, anc, active, p, tcode, tp, px, py, events, n_ev)


@njit(cache=True, error_model="numpy")
def check(y, p, fall_height, tcode, tp, px, py):
    """RUNNING, FELL (hip lower than fall_height above the floor) or DIVERGED (non-finite)."""
    s = 0.0
    for i in range(NSTATE):
        s += y[i]
    if not math.isfinite(s):
        return DIVERGED
    if y[1] - terrain_height(y[0], tcode, tp, px, py) < fall_height:
        return FELL
    return RUNNING


@njit(cache=True, error_model="numpy")
def record_row(row, t, y, p, drive, ext, anc, active, tcode, tp, px, py, scratch, aux):
    """Fill one trajectory row: time, state, ground forces and torques, tonic drive."""
    rhs(y, p, drive, ext, anc, active, tcode, tp, px, py, scratch, aux)
    row[0] = t
    for i in range(NSTATE):
        row[1 + i] = y[i]
    for i in range(NAUX):
        row[1 + NSTATE + i] = aux[i]
    for i in range(12):
        row[1 + NSTATE + NAUX + i] = drive[i]


@njit(cache=True, error_model="numpy")
def walker_step(w, s, t, dt, step0, record_every, method, locate, fall_height,
                Y, ANC, ACT, P, DRIVE, EXT, status, n_events, T, tcode, tp, px, py, EVENTS, REC, n_rec,
                k, tmp, y1, aux):
    """One step of walker w in a batch: record if due, advance, check for a fall. Returns
    True when its event buffer is nearly full (the caller must return and empty it)."""
    if (step0 + s) % record_every == 0 and n_rec[w] < REC.shape[1]:
        record_row(REC[w, n_rec[w]], t, Y[w], P[w], DRIVE[w], EXT[w], ANC[w], ACT[w],
                   tcode, tp, px, py, tmp, aux)
        n_rec[w] += 1
    n_events[w] = advance(Y[w], t, dt, method, locate, P[w], DRIVE[w], EXT[w], ANC[w], ACT[w],
                          tcode, tp, px, py, EVENTS[w], n_events[w], k, tmp, y1, aux)
    T[w] = t + dt
    status[w] = check(Y[w], P[w], fall_height, tcode, tp, px, py)
    return n_events[w] >= EVENTS.shape[1] - 4


@njit(cache=True, error_model="numpy")
def simulate(Y, ANC, ACT, P, DRIVE, EXT, status, n_events, T, dt, n_steps, step0, record_every,
             method, locate, fall_height, tcode, tp, px, py, EVENTS, REC, n_rec):
    """Advance N independent walkers in lockstep by n_steps steps of dt.

    Y (N, NSTATE), ANC (N, 4), ACT (N, 2) int, P (N, NPARAM), DRIVE (N, 12), EXT (N, 10) are
    updated in place; status (N,), n_events (N,) and each walker's clock T (N,) too. A walker
    whose status is not RUNNING is left as it is. Rows are recorded every ``record_every``
    global steps (counted from step0) into REC (N, rows, NRECCOL), n_rec (N,) counting them.
    Returns the number of steps taken (fewer than n_steps only if an event buffer filled up).
    """
    k = np.empty((4, NSTATE))
    tmp = np.empty(NSTATE)
    y1 = np.empty(NSTATE)
    aux = np.empty(NAUX)
    for s in range(n_steps):
        t = (step0 + s) * dt  # from the global step: the same whatever the chunking
        full = False
        for w in range(Y.shape[0]):
            if status[w] == RUNNING:
                full |= walker_step(w, s, t, dt, step0, record_every, method, locate, fall_height,
                                    Y, ANC, ACT, P, DRIVE, EXT, status, n_events, T, tcode, tp, px, py,
                                    EVENTS, REC, n_rec, k, tmp, y1, aux)
        if full:  # return early; the caller empties the buffers and calls again
            return s + 1
    return n_steps
