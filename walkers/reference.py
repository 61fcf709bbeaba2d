"""The paper's Newton–Euler formulation (appendix, eq. 1–3), kept readable as the reference.

Fourteen coordinates x1..x14 (trunk point, thigh and shank centres and angles), eight joint
constraint forces F1..F8, and the elimination

    x'' = P F + Q                    (eq. 1: Newton–Euler for each segment)
    C x'' = D                        (eq. 2: constraints differentiated twice)
    x'' = P [C P]^-1 (D - C Q) + Q   (eq. 3)

with Baumgarte stabilisation (D - 2α g' - α² g) when integrated. The fast kernel
(``kernel.py``) must give the same accelerations; ``tests/test_physics.py`` checks it.
Indices in comments are the paper's (1-based); arrays are 0-based.
"""

from __future__ import annotations

import numpy as np

from . import kernel
from .params import WalkerParams

# rows of the centre-of-mass coordinates of trunk, right thigh, left thigh, right shank,
# left shank: where the external push forces (fx, fy) enter
_COM_ROWS = ((0, 1), (2, 3), (5, 6), (8, 9), (11, 12))


def passive_torques(x, xd, params: WalkerParams):
    """Hip viscosity and knee-stop torques (docs/model.md, Passive joints): (Hip_R, Hip_L, Knee_R, Knee_L)."""
    j = params.joints

    def hip(angle, rate):
        if j.hip_viscosity == "angle":
            return j.b1 * abs(angle - np.pi / 2) * rate
        return j.b1 * rate if j.hip_viscosity == "linear" else 0.0

    def knee(q, qd):
        f, h = max(q, 0.0), 1.0 if q > 0 else 0.0
        if j.knee_stop == "b":
            return (j.b2 + j.bk * f) * qd + j.kk * f
        if j.knee_stop == "a":
            return (j.b2 + j.bk * h) * qd + j.kk * f
        return (j.b2 + j.bk * f) * qd + j.kk * h

    return (hip(x[4], xd[4]), hip(x[7], xd[7]),
            knee(x[4] - x[10], xd[4] - xd[10]), knee(x[7] - x[13], xd[7] - xd[13]))


def newton_euler_PQ(x, xd, Tr, Fg, ext, params: WalkerParams):
    """P (14x8) and Q (14) of eq. 1: x'' = P F + Q."""
    b = params.body
    M, m1, m2, I1, I2, g = b.M, b.m1, b.m2, b.I1, b.I2, b.g
    h1, h2 = b.l1 / 2, b.l2 / 2
    s5, c5, s8, c8 = np.sin(x[4]), np.cos(x[4]), np.sin(x[7]), np.cos(x[7])
    s11, c11, s14, c14 = np.sin(x[10]), np.cos(x[10]), np.sin(x[13]), np.cos(x[13])
    hip_r, hip_l, knee_r, knee_l = passive_torques(x, xd, params)
    Tr1, Tr2, Tr3, Tr4, Tr5, Tr6 = Tr
    Fg1, Fg2, Fg3, Fg4 = Fg
    P = np.zeros((14, 8))
    Q = np.zeros(14)
    # trunk:   M x1'' = F1 + F3,   M x2'' = F2 + F4 - M g
    P[0, [0, 2]] = 1 / M
    P[1, [1, 3]] = 1 / M
    Q[1] = -g
    # right thigh: m1 x3'' = -F1 + F5,  m1 x4'' = -F2 + F6 - m1 g
    P[2, 0], P[2, 4] = -1 / m1, 1 / m1
    P[3, 1], P[3, 5] = -1 / m1, 1 / m1
    Q[3] = -g
    # I1 x5'' = -(l1/2)[(F1 + F5) sin x5 + (F2 + F6) cos x5] - Hip - Knee_R + Tr1 + Tr3
    P[4, [0, 4]] = -h1 * s5 / I1
    P[4, [1, 5]] = -h1 * c5 / I1
    Q[4] = (-hip_r - knee_r + Tr1 + Tr3) / I1
    # left thigh
    P[5, 2], P[5, 6] = -1 / m1, 1 / m1
    P[6, 3], P[6, 7] = -1 / m1, 1 / m1
    Q[6] = -g
    P[7, [2, 6]] = -h1 * s8 / I1
    P[7, [3, 7]] = -h1 * c8 / I1
    Q[7] = (-hip_l - knee_l + Tr2 + Tr4) / I1
    # right shank: m2 x9'' = -F5 + Fg1,  m2 x10'' = -F6 + Fg2 - m2 g
    P[8, 4] = -1 / m2
    P[9, 5] = -1 / m2
    Q[8] = Fg1 / m2
    Q[9] = Fg2 / m2 - g
    # I2 x11'' = -(l2/2)[(F5 + Fg1) sin x11 + (F6 + Fg2) cos x11] + Knee_R - Tr3 - Tr5
    P[10, 4] = -h2 * s11 / I2
    P[10, 5] = -h2 * c11 / I2
    Q[10] = (-h2 * (Fg1 * s11 + Fg2 * c11) + knee_r - Tr3 - Tr5) / I2
    # left shank
    P[11, 6] = -1 / m2
    P[12, 7] = -1 / m2
    Q[11] = Fg3 / m2
    Q[12] = Fg4 / m2 - g
    P[13, 6] = -h2 * s14 / I2
    P[13, 7] = -h2 * c14 / I2
    Q[13] = (-h2 * (Fg3 * s14 + Fg4 * c14) + knee_l - Tr4 - Tr6) / I2
    # external pushes on the centres of mass
    masses = (M, m1, m1, m2, m2)
    for k, (rx, ry) in enumerate(_COM_ROWS):
        Q[rx] += ext[2 * k] / masses[k]
        Q[ry] += ext[2 * k + 1] / masses[k]
    return P, Q


def constraint_terms(x, xd, params: WalkerParams):
    """C (8x14), D (8) of eq. 2 (C x'' = D) and the residual g (8) whose Jacobian is C."""
    b = params.body
    h1, h2 = b.l1 / 2, b.l2 / 2
    C = np.zeros((8, 14))
    D = np.zeros(8)
    g = np.zeros(8)
    for side, (i_hip_thigh, i_thigh, i_shank) in enumerate(((2, 4, 8), (5, 7, 11))):
        rows = (side * 2, side * 2 + 1, 4 + side * 2, 5 + side * 2)  # hip x, y; knee x, y
        xt, yt, at = i_hip_thigh, i_hip_thigh + 1, i_thigh
        xs, ys, as_ = i_shank, i_shank + 1, i_shank + 2
        st, ct, ss, cs = np.sin(x[at]), np.cos(x[at]), np.sin(x[as_]), np.cos(x[as_])
        wt, ws = xd[at] ** 2, xd[as_] ** 2
        # hip: x1 - x3 + h1 cos x5 = 0,  x2 - x4 - h1 sin x5 = 0
        C[rows[0], [0, xt, at]] = (1, -1, -h1 * st)
        D[rows[0]] = h1 * ct * wt
        g[rows[0]] = x[0] - x[xt] + h1 * ct
        C[rows[1], [1, yt, at]] = (1, -1, -h1 * ct)
        D[rows[1]] = -h1 * st * wt
        g[rows[1]] = x[1] - x[yt] - h1 * st
        # knee: x3 + h1 cos x5 - x9 + h2 cos x11 = 0,  x4 - h1 sin x5 - x10 - h2 sin x11 = 0
        C[rows[2], [xt, at, xs, as_]] = (1, -h1 * st, -1, -h2 * ss)
        D[rows[2]] = h1 * ct * wt + h2 * cs * ws
        g[rows[2]] = x[xt] + h1 * ct - x[xs] + h2 * cs
        C[rows[3], [yt, at, ys, as_]] = (1, -h1 * ct, -1, -h2 * cs)
        D[rows[3]] = -h1 * st * wt - h2 * ss * ws
        g[rows[3]] = x[yt] - h1 * st - x[ys] - h2 * ss
    return C, D, g


def newton_euler_accelerations(x, xd, Tr, Fg, ext, params: WalkerParams, alpha: float = 0.0):
    """x'' (14) and the constraint forces F (8) by eq. 3, with Baumgarte gain alpha (1/s)."""
    P, Q = newton_euler_PQ(x, xd, Tr, Fg, ext, params)
    C, D, g = constraint_terms(x, xd, params)
    if alpha:
        D = D - 2 * alpha * (C @ xd) - alpha**2 * g
    F = np.linalg.solve(C @ P, D - C @ Q)
    return P @ F + Q, F


def reduced_state(z):
    """The kernel's 36-vector (q, q', u, v) from the reference's 52-vector (x, x', u, v)."""
    idx = [0, 1, 4, 7, 10, 13]
    return np.concatenate([z[idx], z[14:28][idx], z[28:52]])


def reference_rhs(z, params: WalkerParams, packed, drive, ext, anc, active, terrain_packed, alpha=20.0):
    """dz/dt for the 52-vector z = (x1..x14, x1'..x14', u, v) of the reference formulation.

    The nervous system, ground contact and torques are those of the kernel (one definition
    of each); only the mechanics are the paper's eq. 3.
    """
    tcode, tp, px, py = terrain_packed
    y = reduced_state(z)
    dy = np.empty(kernel.NSTATE)
    aux = np.empty(kernel.NAUX)
    kernel.rhs(y, packed, drive, ext, anc, active, dy, aux)
    xdd, _ = newton_euler_accelerations(z[:14], z[14:28], aux[4:10], aux[:4], ext, params, alpha)
    return np.concatenate([z[14:28], xdd, dy[12:36]])


def full_state(y, body):
    """The reference's 52-vector (x, x', u, v) from the kernel's 36-vector."""
    from .kinematics import coordinates, rates

    return np.concatenate([coordinates(y[:6], body), rates(y[:6], y[6:12], body), y[12:36]])


def simulate_reference(params: WalkerParams, terrain, start, duration: float, dt: float = 2.5e-4,
                       alpha: float = 20.0):
    """Integrate the 14-coordinate formulation (eq. 3 with Baumgarte gain alpha, classical RK4)
    from a standard start; returns times (n,) and states (n, 52). Slow: for validation only."""
    from .batch import update_contacts_one
    from .start import initial

    st = initial(params, terrain, start)
    packed = kernel.pack_params(params)
    drive = np.full(12, params.u0)
    ext = np.zeros(10)
    tpk = terrain.packed()
    z = full_state(st.y, params.body)
    anc, active = st.anchors.copy(), st.active.copy()
    n = int(round(duration / dt))
    out = np.empty((n + 1, z.size))
    out[0] = z

    def f(zz):
        return reference_rhs(zz, params, packed, drive, ext, anc, active, tpk, alpha)

    for i in range(n):
        k1 = f(z)
        k2 = f(z + 0.5 * dt * k1)
        k3 = f(z + 0.5 * dt * k2)
        k4 = f(z + dt * k3)
        z = z + dt * (k1 + 2 * k2 + 2 * k3 + k4) / 6
        update_contacts_one(reduced_state(z), (i + 1) * dt, anc, active, packed, terrain)
        out[i + 1] = z
    return dt * np.arange(n + 1), out
